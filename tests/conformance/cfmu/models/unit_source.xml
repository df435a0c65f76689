<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="unit_source"
    guid="{6a1d3e52-8f0b-4c7e-9a21-5d4b3c2e1f07}" description="outputs in mm, degC and rpm (functions of time)"
    generationTool="fmu-course conformance suite" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="unit_source" canHandleVariableCommunicationStepSize="true"
      canGetAndSetFMUstate="true" canSerializeFMUstate="true"/>
  <UnitDefinitions>
    <Unit name="mm"><BaseUnit m="1" factor="0.001"/></Unit>
    <Unit name="degC"><BaseUnit K="1" offset="273.15"/></Unit>
    <Unit name="rpm"><BaseUnit s="-1" rad="1" factor="0.10471975511965977"/></Unit>
  </UnitDefinitions>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.125"/>
  <ModelVariables>
    <ScalarVariable name="length" valueReference="0" causality="output" variability="continuous" initial="calculated"><Real unit="mm"/></ScalarVariable>
    <ScalarVariable name="temperature" valueReference="1" causality="output" variability="continuous" initial="calculated"><Real unit="degC"/></ScalarVariable>
    <ScalarVariable name="speed" valueReference="2" causality="output" variability="continuous" initial="calculated"><Real unit="rpm"/></ScalarVariable>
    <ScalarVariable name="plain" valueReference="3" causality="output" variability="continuous" initial="calculated"><Real/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="1" dependencies=""/>
      <Unknown index="2" dependencies=""/>
      <Unknown index="3" dependencies=""/>
      <Unknown index="4" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="1" dependencies=""/>
      <Unknown index="2" dependencies=""/>
      <Unknown index="3" dependencies=""/>
      <Unknown index="4" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
