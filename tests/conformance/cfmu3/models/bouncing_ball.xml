<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="bouncing_ball"
    instantiationToken="{8d2e4f61-0a7b-4c3d-b5e9-6f1a2c3d4e57}"
    description="Bouncing ball h' = v, v' = -g, v := e |v| at h = 0 (rest below v_min); bounces at t = 1, 2, 2.5, 2.75 s with the defaults"
    generationTool="fmu-course conformance suite">
  <CoSimulation modelIdentifier="bouncing_ball" canHandleVariableCommunicationStepSize="true"
      hasEventMode="true" mightReturnEarlyFromDoStep="true" canGetAndSetFMUState="true"
      canSerializeFMUState="false"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="1"/>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Refused calls"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="3" stepSize="0.1"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="h" valueReference="1" causality="output" variability="continuous" initial="calculated" unit="m" description="height"/>
    <Float64 name="v" valueReference="2" causality="output" variability="continuous" initial="calculated" unit="m/s" description="velocity"/>
    <Float64 name="g" valueReference="3" causality="parameter" variability="fixed" initial="exact" start="10" unit="m/s2" description="gravity"/>
    <Float64 name="e" valueReference="4" causality="parameter" variability="fixed" initial="exact" start="0.5" unit="1" description="coefficient of restitution"/>
    <Float64 name="h0" valueReference="5" causality="parameter" variability="fixed" initial="exact" start="5" unit="m" description="initial height"/>
    <Float64 name="v_min" valueReference="6" causality="parameter" variability="fixed" initial="exact" start="1" unit="m/s" description="rebound speed below which the ball rests"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="1" dependencies=""/>
    <Output valueReference="2" dependencies=""/>
    <InitialUnknown valueReference="1" dependencies="5"/>
    <InitialUnknown valueReference="2" dependencies=""/>
  </ModelStructure>
</fmiModelDescription>
