<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="faulty"
    guid="{4f1c2a77-0d3b-4c0e-8e61-2b9a7c5d3e14}"
    description="y = t; a step ending after t_warn returns fmi2Warning, one ending after t_fail fmi2Error"
    generationTool="fmu-course conformance suite" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="faulty" canHandleVariableCommunicationStepSize="true"
      canGetAndSetFMUstate="true" canSerializeFMUstate="true"/>
  <UnitDefinitions>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <DefaultExperiment startTime="0" stopTime="2" stepSize="0.3"/>
  <ModelVariables>
    <ScalarVariable name="y" valueReference="0" causality="output" variability="continuous" initial="calculated"><Real/></ScalarVariable>
    <ScalarVariable name="t_warn" valueReference="1" causality="parameter" variability="fixed" initial="exact"><Real unit="s" start="1e300"/></ScalarVariable>
    <ScalarVariable name="t_fail" valueReference="2" causality="parameter" variability="fixed" initial="exact"><Real unit="s" start="1e300"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="1" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="1" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
