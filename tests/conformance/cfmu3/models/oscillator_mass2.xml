<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="oscillator_mass2"
    guid="{0b7e3d19-4c2a-4e6f-9a85-d1f2c3b4a596}"
    description="One mass of the two-mass oscillator: m x'' = -c x - d v + F_in - F_out, F_out = c_k (x - x_in) + d_k (v - v_in)"
    generationTool="fmu-course conformance suite" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="oscillator_mass2" canHandleVariableCommunicationStepSize="true"
      canGetAndSetFMUstate="true" canSerializeFMUstate="true"/>
  <!-- built from oscillator_mass.c with the FMI 2.0 front end of tests/conformance/cfmu -->
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="kg"><BaseUnit kg="1"/></Unit>
    <Unit name="N/m"><BaseUnit kg="1" s="-2"/></Unit>
    <Unit name="N.s/m"><BaseUnit kg="1" s="-1"/></Unit>
  </UnitDefinitions>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.01"/>
  <ModelVariables>
    <ScalarVariable name="F_in" valueReference="0" causality="input" variability="continuous" description="force from the other mass"><Real unit="N" start="0"/></ScalarVariable>
    <ScalarVariable name="x_in" valueReference="1" causality="input" variability="continuous" description="displacement of the other mass"><Real unit="m" start="0"/></ScalarVariable>
    <ScalarVariable name="v_in" valueReference="2" causality="input" variability="continuous" description="velocity of the other mass"><Real unit="m/s" start="0"/></ScalarVariable>
    <ScalarVariable name="x" valueReference="3" causality="output" variability="continuous" initial="calculated" description="displacement"><Real unit="m"/></ScalarVariable>
    <ScalarVariable name="v" valueReference="4" causality="output" variability="continuous" initial="calculated" description="velocity"><Real unit="m/s"/></ScalarVariable>
    <ScalarVariable name="F_out" valueReference="5" causality="output" variability="continuous" initial="calculated" description="force of the coupling spring and damper on the other mass"><Real unit="N"/></ScalarVariable>
    <ScalarVariable name="m" valueReference="6" causality="parameter" variability="fixed" initial="exact"><Real unit="kg" start="1"/></ScalarVariable>
    <ScalarVariable name="c" valueReference="7" causality="parameter" variability="fixed" initial="exact" description="spring to the wall"><Real unit="N/m" start="1"/></ScalarVariable>
    <ScalarVariable name="d" valueReference="8" causality="parameter" variability="fixed" initial="exact" description="damper to the wall"><Real unit="N.s/m" start="0"/></ScalarVariable>
    <ScalarVariable name="c_k" valueReference="9" causality="parameter" variability="fixed" initial="exact" description="coupling spring"><Real unit="N/m" start="0"/></ScalarVariable>
    <ScalarVariable name="d_k" valueReference="10" causality="parameter" variability="fixed" initial="exact" description="coupling damper"><Real unit="N.s/m" start="0"/></ScalarVariable>
    <ScalarVariable name="x0" valueReference="11" causality="parameter" variability="fixed" initial="exact"><Real unit="m" start="0"/></ScalarVariable>
    <ScalarVariable name="v0" valueReference="12" causality="parameter" variability="fixed" initial="exact"><Real unit="m/s" start="0"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies="2 3"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="4" dependencies="12"/>
      <Unknown index="5" dependencies="13"/>
      <Unknown index="6" dependencies="2 3 10 11 12 13"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
