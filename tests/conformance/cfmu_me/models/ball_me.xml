<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="ball_me"
    guid="{2a4c6e8f-1b3d-4f5a-8c7e-9d0b1a2c3e4f}" description="bouncing ball with restitution e"
    generationTool="fmu-course conformance suite" numberOfEventIndicators="1">
  <ModelExchange modelIdentifier="ball_me" canGetAndSetFMUstate="true" completedIntegratorStepNotNeeded="true"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <DefaultExperiment startTime="0" stopTime="3" stepSize="0.01" tolerance="1e-10"/>
  <ModelVariables>
    <ScalarVariable name="h" valueReference="0" causality="output" variability="continuous" initial="calculated"><Real unit="m"/></ScalarVariable>
    <ScalarVariable name="v" valueReference="1" causality="output" variability="continuous" initial="calculated"><Real unit="m/s"/></ScalarVariable>
    <ScalarVariable name="der(h)" valueReference="2" causality="local" variability="continuous" initial="calculated"><Real unit="m/s" derivative="1"/></ScalarVariable>
    <ScalarVariable name="der(v)" valueReference="3" causality="local" variability="continuous" initial="calculated"><Real unit="m/s2" derivative="2"/></ScalarVariable>
    <ScalarVariable name="g" valueReference="4" causality="parameter" variability="fixed" initial="exact"><Real unit="m/s2" start="9.81"/></ScalarVariable>
    <ScalarVariable name="e" valueReference="5" causality="parameter" variability="fixed" initial="exact"><Real start="0.7"/></ScalarVariable>
    <ScalarVariable name="h0" valueReference="6" causality="parameter" variability="fixed" initial="exact"><Real unit="m" start="1"/></ScalarVariable>
    <ScalarVariable name="v_min" valueReference="7" causality="parameter" variability="fixed" initial="exact"><Real unit="m/s" start="0.1"/></ScalarVariable>
    <ScalarVariable name="t_impact" valueReference="8" causality="output" variability="discrete" initial="exact"><Real unit="s" start="-1"/></ScalarVariable>
    <ScalarVariable name="impacts" valueReference="0" causality="output" variability="discrete" initial="exact"><Integer start="0"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="1" dependencies=""/>
      <Unknown index="2" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
    </Outputs>
    <Derivatives>
      <Unknown index="3" dependencies="2"/>
      <Unknown index="4" dependencies=""/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="1" dependencies="7"/>
      <Unknown index="2" dependencies=""/>
      <Unknown index="3" dependencies=""/>
      <Unknown index="4" dependencies="5"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
