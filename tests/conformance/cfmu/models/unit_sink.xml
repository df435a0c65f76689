<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="unit_sink"
    guid="{2c9e7b41-0d3a-4f68-b5e2-7a1c9d8e6f53}" description="SI inputs echoed to outputs"
    generationTool="fmu-course conformance suite" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="unit_sink" canHandleVariableCommunicationStepSize="true"
      canGetAndSetFMUstate="true" canSerializeFMUstate="true"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="K"><BaseUnit K="1"/></Unit>
    <Unit name="rad/s"><BaseUnit s="-1" rad="1"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.125"/>
  <ModelVariables>
    <ScalarVariable name="length" valueReference="0" causality="input" variability="continuous"><Real unit="m" start="0"/></ScalarVariable>
    <ScalarVariable name="temperature" valueReference="1" causality="input" variability="continuous"><Real unit="K" start="0"/></ScalarVariable>
    <ScalarVariable name="speed" valueReference="2" causality="input" variability="continuous"><Real unit="rad/s" start="0"/></ScalarVariable>
    <ScalarVariable name="duration" valueReference="3" causality="input" variability="continuous"><Real unit="s" start="0"/></ScalarVariable>
    <ScalarVariable name="length_seen" valueReference="4" causality="output" variability="continuous" initial="calculated"><Real unit="m"/></ScalarVariable>
    <ScalarVariable name="temperature_seen" valueReference="5" causality="output" variability="continuous" initial="calculated"><Real unit="K"/></ScalarVariable>
    <ScalarVariable name="speed_seen" valueReference="6" causality="output" variability="continuous" initial="calculated"><Real unit="rad/s"/></ScalarVariable>
    <ScalarVariable name="duration_seen" valueReference="7" causality="output" variability="continuous" initial="calculated"><Real unit="s"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="5" dependencies="1"/>
      <Unknown index="6" dependencies="2"/>
      <Unknown index="7" dependencies="3"/>
      <Unknown index="8" dependencies="4"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="5" dependencies="1"/>
      <Unknown index="6" dependencies="2"/>
      <Unknown index="7" dependencies="3"/>
      <Unknown index="8" dependencies="4"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
