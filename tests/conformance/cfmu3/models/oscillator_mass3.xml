<?xml version="1.0" encoding="UTF-8"?>
<!-- built from oscillator_mass.c with the FMI 3.0 front end (../framework.c) -->
<fmiModelDescription fmiVersion="3.0" modelName="oscillator_mass3"
    instantiationToken="{2c9f4a7e-1d3b-4e58-8f60-7a1b2c3d4e5f}"
    description="One mass of the two-mass oscillator: m x'' = -c x - d v + F_in - F_out, F_out = c_k (x - x_in) + d_k (v - v_in)"
    generationTool="fmu-course conformance suite">
  <CoSimulation modelIdentifier="oscillator_mass3" canHandleVariableCommunicationStepSize="true"
      canGetAndSetFMUState="true" canSerializeFMUState="false"/>
  <UnitDefinitions>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="kg"><BaseUnit kg="1"/></Unit>
    <Unit name="N/m"><BaseUnit kg="1" s="-2"/></Unit>
    <Unit name="N.s/m"><BaseUnit kg="1" s="-1"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Refused calls"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.01"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="F_in" valueReference="1" causality="input" variability="continuous" unit="N" start="0" description="force from the other mass"/>
    <Float64 name="x_in" valueReference="2" causality="input" variability="continuous" unit="m" start="0" description="displacement of the other mass"/>
    <Float64 name="v_in" valueReference="3" causality="input" variability="continuous" unit="m/s" start="0" description="velocity of the other mass"/>
    <Float64 name="x" valueReference="4" causality="output" variability="continuous" initial="calculated" unit="m" description="displacement"/>
    <Float64 name="v" valueReference="5" causality="output" variability="continuous" initial="calculated" unit="m/s" description="velocity"/>
    <Float64 name="F_out" valueReference="6" causality="output" variability="continuous" initial="calculated" unit="N" description="force of the coupling spring and damper on the other mass"/>
    <Float64 name="m" valueReference="7" causality="parameter" variability="fixed" initial="exact" unit="kg" start="1"/>
    <Float64 name="c" valueReference="8" causality="parameter" variability="fixed" initial="exact" unit="N/m" start="1" description="spring to the wall"/>
    <Float64 name="d" valueReference="9" causality="parameter" variability="fixed" initial="exact" unit="N.s/m" start="0" description="damper to the wall"/>
    <Float64 name="c_k" valueReference="10" causality="parameter" variability="fixed" initial="exact" unit="N/m" start="0" description="coupling spring"/>
    <Float64 name="d_k" valueReference="11" causality="parameter" variability="fixed" initial="exact" unit="N.s/m" start="0" description="coupling damper"/>
    <Float64 name="x0" valueReference="12" causality="parameter" variability="fixed" initial="exact" unit="m" start="0"/>
    <Float64 name="v0" valueReference="13" causality="parameter" variability="fixed" initial="exact" unit="m/s" start="0"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="4" dependencies=""/>
    <Output valueReference="5" dependencies=""/>
    <Output valueReference="6" dependencies="2 3" dependenciesKind="constant constant"/>
    <InitialUnknown valueReference="4" dependencies="12"/>
    <InitialUnknown valueReference="5" dependencies="13"/>
    <InitialUnknown valueReference="6" dependencies="2 3 10 11 12 13"/>
  </ModelStructure>
</fmiModelDescription>
