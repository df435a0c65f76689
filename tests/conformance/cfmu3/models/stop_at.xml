<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="stop_at"
    instantiationToken="{c41d9e27-5b3a-4f08-8e6d-2a7b9c1f0e33}"
    description="Ramp x = r (t - t_start) whose doStep asks to terminate the simulation at t_stop"
    generationTool="fmu-course conformance suite">
  <CoSimulation modelIdentifier="stop_at" canHandleVariableCommunicationStepSize="true"
      mightReturnEarlyFromDoStep="true" canGetAndSetFMUState="true" canSerializeFMUState="false"/>
  <LogCategories>
    <Category name="logStatusError" description="Refused calls"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="2" stepSize="0.1"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <Float64 name="x" valueReference="1" causality="output" variability="continuous" initial="exact" start="0" description="ramp"/>
    <Float64 name="r" valueReference="2" causality="parameter" variability="fixed" initial="exact" start="2" description="slope"/>
    <Float64 name="t_stop" valueReference="3" causality="parameter" variability="fixed" initial="exact" start="0.75" description="time at which the FMU ends the simulation"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="1" dependencies=""/>
  </ModelStructure>
</fmiModelDescription>
