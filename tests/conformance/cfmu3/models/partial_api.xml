<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="partial_api"
    instantiationToken="{9a6c2e14-7f3b-4d85-b1e0-4c8d2a6f9b07}"
    description="y = 2 u, z = float(u), k = number of steps; fmi3GetInt32, fmi3SetInt32 and the FMU-state functions return fmi3Error"
    generationTool="fmu-course conformance suite">
  <CoSimulation modelIdentifier="partial_api" canHandleVariableCommunicationStepSize="true"
      canGetAndSetFMUState="false" canSerializeFMUState="false"/>
  <LogCategories>
    <Category name="logStatusError" description="Refused calls"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <Float64 name="u" valueReference="1" causality="input" variability="continuous" start="1"/>
    <Float64 name="y" valueReference="2" causality="output" variability="continuous" initial="calculated" description="2 u"/>
    <Float32 name="z" valueReference="3" causality="output" variability="continuous" initial="calculated" description="u as Float32"/>
    <Int32 name="k" valueReference="4" causality="output" variability="discrete" initial="exact" start="0" description="number of doSteps"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="2" dependencies="1" dependenciesKind="constant"/>
    <Output valueReference="3" dependencies="1" dependenciesKind="constant"/>
    <Output valueReference="4" dependencies=""/>
    <InitialUnknown valueReference="2" dependencies="1"/>
    <InitialUnknown valueReference="3" dependencies="1"/>
  </ModelStructure>
</fmiModelDescription>
