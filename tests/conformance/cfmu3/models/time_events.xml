<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="time_events"
    instantiationToken="{3f0b7a52-6d1e-4c2a-9e83-1b5d7c0e4a91}"
    description="Time events: y = LEVEL[k], n = k, k = number of T = {0.3, 0.7, 1.5, 2} s passed, LEVEL = {0, 1.5, -2, 4.25, 0.5}"
    generationTool="fmu-course conformance suite">
  <CoSimulation modelIdentifier="time_events" canHandleVariableCommunicationStepSize="true"
      hasEventMode="true" mightReturnEarlyFromDoStep="true" canGetAndSetFMUState="true"
      canSerializeFMUState="false"/>
  <LogCategories>
    <Category name="logStatusError" description="Refused calls"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="2.5" stepSize="0.1"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <Float64 name="y" valueReference="1" causality="output" variability="discrete" initial="exact" start="0" description="level of the time since start"/>
    <Int32 name="n" valueReference="2" causality="output" variability="discrete" initial="exact" start="0" description="number of events passed"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="1" dependencies=""/>
    <Output valueReference="2" dependencies=""/>
  </ModelStructure>
</fmiModelDescription>
