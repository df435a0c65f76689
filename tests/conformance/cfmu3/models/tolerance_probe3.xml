<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="tolerance_probe3"
    instantiationToken="{9a6e2f14-3c8b-4d57-a0e9-5f1b7c2d8e46}"
    description="Reports the relative tolerance fmi3EnterInitializationMode gave it"
    generationTool="fmu-course conformance suite">
  <CoSimulation modelIdentifier="tolerance_probe3" canHandleVariableCommunicationStepSize="true"
      canGetAndSetFMUState="true" canSerializeFMUState="false"/>
  <LogCategories>
    <Category name="logStatusError" description="Refused calls"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.5" tolerance="1e-07"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <Float64 name="tolerance" valueReference="1" causality="output" variability="discrete" initial="calculated" description="the tolerance given, 0 if none"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="1" dependencies=""/>
    <InitialUnknown valueReference="1" dependencies=""/>
  </ModelStructure>
</fmiModelDescription>
