<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="ball_me3"
    instantiationToken="{2a4c6e8f-1b3d-4f5a-8c7e-9d0b1a2c3e50}" description="bouncing ball with restitution e"
    generationTool="fmu-course conformance suite">
  <ModelExchange modelIdentifier="ball_me3" canGetAndSetFMUState="true"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <DefaultExperiment startTime="0" stopTime="3" stepSize="0.01" tolerance="1e-10"/>
  <ModelVariables>
    <Float64 name="time" valueReference="100" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="h" valueReference="0" causality="output" variability="continuous" unit="m"/>
    <Float64 name="v" valueReference="1" causality="output" variability="continuous" unit="m/s"/>
    <Float64 name="der(h)" valueReference="2" causality="local" variability="continuous" unit="m/s" derivative="0"/>
    <Float64 name="der(v)" valueReference="3" causality="local" variability="continuous" unit="m/s2" derivative="1"/>
    <Float64 name="g" valueReference="4" causality="parameter" variability="fixed" unit="m/s2" start="9.81"/>
    <Float64 name="e" valueReference="5" causality="parameter" variability="fixed" start="0.7"/>
    <Float64 name="h0" valueReference="6" causality="parameter" variability="fixed" unit="m" start="1"/>
    <Float64 name="v_min" valueReference="7" causality="parameter" variability="fixed" unit="m/s" start="0.1"/>
    <Float64 name="t_impact" valueReference="8" causality="output" variability="discrete" initial="exact" unit="s" start="-1"/>
    <Int32 name="impacts" valueReference="9" causality="output" variability="discrete" initial="exact" start="0"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="0" dependencies=""/>
    <Output valueReference="1" dependencies=""/>
    <Output valueReference="8" dependencies=""/>
    <Output valueReference="9" dependencies=""/>
    <ContinuousStateDerivative valueReference="2"/>
    <ContinuousStateDerivative valueReference="3"/>
    <InitialUnknown valueReference="0"/>
    <InitialUnknown valueReference="1"/>
    <InitialUnknown valueReference="2"/>
    <InitialUnknown valueReference="3"/>
    <EventIndicator valueReference="0"/>
  </ModelStructure>
</fmiModelDescription>
