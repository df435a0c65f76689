<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="unit_probe"
    guid="{6a1d3e52-8f0b-4c7e-9a21-5d4b3c2e1f07}" description="outputs in mm, degC and rpm; SI inputs echoed"
    generationTool="fmu-course conformance suite" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="unit_probe" canHandleVariableCommunicationStepSize="true"
      canGetAndSetFMUstate="true" canSerializeFMUstate="true"/>
  <UnitDefinitions>
    <Unit name="mm"><BaseUnit m="1" factor="0.001"/></Unit>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="degC"><BaseUnit K="1" offset="273.15"/></Unit>
    <Unit name="K"><BaseUnit K="1"/></Unit>
    <Unit name="rpm"><BaseUnit s="-1" rad="1" factor="0.10471975511965977"/></Unit>
    <Unit name="rad/s"><BaseUnit s="-1" rad="1"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.125"/>
  <ModelVariables>
    <ScalarVariable name="length" valueReference="0" causality="output" variability="continuous" initial="calculated"><Real unit="mm"/></ScalarVariable>
    <ScalarVariable name="temperature" valueReference="1" causality="output" variability="continuous" initial="calculated"><Real unit="degC"/></ScalarVariable>
    <ScalarVariable name="speed" valueReference="2" causality="output" variability="continuous" initial="calculated"><Real unit="rpm"/></ScalarVariable>
    <ScalarVariable name="plain" valueReference="3" causality="output" variability="continuous" initial="calculated"><Real/></ScalarVariable>
    <ScalarVariable name="length_in" valueReference="4" causality="input" variability="continuous"><Real unit="m" start="0"/></ScalarVariable>
    <ScalarVariable name="temperature_in" valueReference="5" causality="input" variability="continuous"><Real unit="K" start="0"/></ScalarVariable>
    <ScalarVariable name="speed_in" valueReference="6" causality="input" variability="continuous"><Real unit="rad/s" start="0"/></ScalarVariable>
    <ScalarVariable name="duration_in" valueReference="7" causality="input" variability="continuous"><Real unit="s" start="0"/></ScalarVariable>
    <ScalarVariable name="length_seen" valueReference="8" causality="output" variability="continuous" initial="calculated"><Real unit="m"/></ScalarVariable>
    <ScalarVariable name="temperature_seen" valueReference="9" causality="output" variability="continuous" initial="calculated"><Real unit="K"/></ScalarVariable>
    <ScalarVariable name="speed_seen" valueReference="10" causality="output" variability="continuous" initial="calculated"><Real unit="rad/s"/></ScalarVariable>
    <ScalarVariable name="duration_seen" valueReference="11" causality="output" variability="continuous" initial="calculated"><Real unit="s"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="1" dependencies=""/>
      <Unknown index="2" dependencies=""/>
      <Unknown index="3" dependencies=""/>
      <Unknown index="4" dependencies=""/>
      <Unknown index="9" dependencies="5"/>
      <Unknown index="10" dependencies="6"/>
      <Unknown index="11" dependencies="7"/>
      <Unknown index="12" dependencies="8"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="1" dependencies=""/>
      <Unknown index="2" dependencies=""/>
      <Unknown index="3" dependencies=""/>
      <Unknown index="4" dependencies=""/>
      <Unknown index="9" dependencies="5"/>
      <Unknown index="10" dependencies="6"/>
      <Unknown index="11" dependencies="7"/>
      <Unknown index="12" dependencies="8"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
