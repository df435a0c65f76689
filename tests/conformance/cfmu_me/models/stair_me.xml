<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="stair_me"
    guid="{5e6f7a8b-9c0d-4e1f-a2b3-c4d5e6f7a8b9}" description="counter stepping at time events"
    generationTool="fmu-course conformance suite" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="stair_me" canGetAndSetFMUstate="true" completedIntegratorStepNotNeeded="true"/>
  <UnitDefinitions>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.25"/>
  <ModelVariables>
    <ScalarVariable name="period" valueReference="0" causality="parameter" variability="fixed" initial="exact"><Real unit="s" start="1"/></ScalarVariable>
    <ScalarVariable name="counter" valueReference="0" causality="output" variability="discrete" initial="exact"><Integer start="0"/></ScalarVariable>
    <ScalarVariable name="doubled" valueReference="1" causality="output" variability="discrete" initial="exact"><Integer start="0"/></ScalarVariable>
    <ScalarVariable name="last" valueReference="2" causality="parameter" variability="fixed" initial="exact"><Integer start="1000"/></ScalarVariable>
    <ScalarVariable name="increment" valueReference="3" causality="input" variability="discrete"><Integer start="1"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="2" dependencies=""/>
      <Unknown index="3" dependencies=""/>
    </Outputs>
  </ModelStructure>
</fmiModelDescription>
