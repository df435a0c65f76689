<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="decay_cs"
    guid="{7d3c2b1a-0f9e-4d8c-b7a6-958473625141}" description="dx/dt = -k (x - u), y = x (exact step)"
    generationTool="fmu-course conformance suite" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="decay_cs" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="true"/>
  <UnitDefinitions>
    <Unit name="1/s"><BaseUnit s="-1"/></Unit>
  </UnitDefinitions>
  <DefaultExperiment startTime="0" stopTime="5" stepSize="0.1" tolerance="1e-8"/>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" causality="input" variability="continuous"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="x" valueReference="1" causality="local" variability="continuous" initial="calculated"><Real/></ScalarVariable>
    <ScalarVariable name="der(x)" valueReference="2" causality="local" variability="continuous" initial="calculated"><Real derivative="2"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="3" causality="output" variability="continuous" initial="calculated"><Real/></ScalarVariable>
    <ScalarVariable name="k" valueReference="4" causality="parameter" variability="fixed" initial="exact"><Real unit="1/s" start="1"/></ScalarVariable>
    <ScalarVariable name="x0" valueReference="5" causality="parameter" variability="fixed" initial="exact"><Real start="1"/></ScalarVariable>
    <ScalarVariable name="x_low" valueReference="6" causality="parameter" variability="fixed" initial="exact"><Real start="-1"/></ScalarVariable>
    <ScalarVariable name="low" valueReference="0" causality="output" variability="discrete" initial="exact"><Integer start="0"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="4" dependencies="2"/>
      <Unknown index="8" dependencies=""/>
    </Outputs>
    <Derivatives><Unknown index="3" dependencies="1 2"/></Derivatives>
    <InitialUnknowns>
      <Unknown index="2" dependencies="6"/>
      <Unknown index="3" dependencies="1 5 6"/>
      <Unknown index="4" dependencies="6"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
