<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="1.0" modelName="lag1" modelIdentifier="lag1"
    guid="{5f3b2a91-c4d7-4e08-a6b1-7d2e9c0f4a35}"
    description="A first-order lag T dy/dt = u - y, y(0) = x0 (FMI 1.0 Co-Simulation)"
    generationTool="fmu-course conformance suite" numberOfContinuousStates="0" numberOfEventIndicators="0">
  <DefaultExperiment startTime="0" stopTime="2"/>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" causality="input" variability="continuous"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="1" causality="output" variability="continuous"><Real/></ScalarVariable>
    <ScalarVariable name="T" valueReference="2" variability="parameter"><Real start="1" fixed="true"/></ScalarVariable>
    <ScalarVariable name="x0" valueReference="3" variability="parameter"><Real start="0" fixed="true"/></ScalarVariable>
    <ScalarVariable name="n" valueReference="0" causality="output" variability="discrete"><Integer/></ScalarVariable>
    <ScalarVariable name="high" valueReference="0" causality="output" variability="discrete"><Boolean/></ScalarVariable>
  </ModelVariables>
  <Implementation>
    <CoSimulation_StandAlone>
      <Capabilities canHandleVariableCommunicationStepSize="true" canHandleEvents="true"
          canRejectSteps="false" canInterpolateInputs="false" maxOutputDerivativeOrder="0"
          canRunAsynchronuously="false" canSignalEvents="false" canBeInstantiatedOnlyOncePerProcess="false"
          canNotUseMemoryManagementFunctions="true"/>
    </CoSimulation_StandAlone>
  </Implementation>
</fmiModelDescription>
