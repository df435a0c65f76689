<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="typed_echo"
    guid="{9b4f2a6c-1e7d-4c30-8f95-3d6e0a2b7c18}" description="Real/Integer/Boolean/String inputs echoed, the numbers integrated"
    generationTool="fmu-course conformance suite" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="typed_echo" canHandleVariableCommunicationStepSize="true"
      canGetAndSetFMUstate="true" canSerializeFMUstate="true"/>
  <TypeDefinitions>
    <SimpleType name="Mode"><Enumeration><Item name="off" value="1"/><Item name="slow" value="2"/><Item name="fast" value="3"/></Enumeration></SimpleType>
  </TypeDefinitions>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.125"/>
  <ModelVariables>
    <ScalarVariable name="r_in" valueReference="0" causality="input" variability="continuous"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="r_out" valueReference="1" causality="output" variability="continuous" initial="calculated"><Real/></ScalarVariable>
    <ScalarVariable name="r_sum" valueReference="2" causality="output" variability="continuous" initial="exact"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="i_sum" valueReference="3" causality="output" variability="continuous" initial="exact"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="b_sum" valueReference="4" causality="output" variability="continuous" initial="exact"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="i_in" valueReference="0" causality="input" variability="discrete"><Integer start="0"/></ScalarVariable>
    <ScalarVariable name="i_out" valueReference="1" causality="output" variability="discrete" initial="calculated"><Integer/></ScalarVariable>
    <ScalarVariable name="s_length" valueReference="2" causality="output" variability="discrete" initial="calculated"><Integer/></ScalarVariable>
    <ScalarVariable name="s_first" valueReference="3" causality="output" variability="discrete" initial="calculated"><Integer/></ScalarVariable>
    <ScalarVariable name="b_in" valueReference="0" causality="input" variability="discrete"><Boolean start="false"/></ScalarVariable>
    <ScalarVariable name="b_out" valueReference="1" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <ScalarVariable name="s_in" valueReference="0" causality="input" variability="discrete"><String start=""/></ScalarVariable>
    <ScalarVariable name="mode" valueReference="4" causality="input" variability="discrete"><Enumeration declaredType="Mode" start="1"/></ScalarVariable>
    <ScalarVariable name="mode_out" valueReference="5" causality="output" variability="discrete" initial="calculated"><Integer/></ScalarVariable>
    <ScalarVariable name="s_out" valueReference="1" causality="output" variability="discrete" initial="calculated"><String/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="2" dependencies="1"/>
      <Unknown index="3" dependencies=""/>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="7" dependencies="6"/>
      <Unknown index="8" dependencies="12"/>
      <Unknown index="9" dependencies="12"/>
      <Unknown index="11" dependencies="10"/>
      <Unknown index="14" dependencies="13"/>
      <Unknown index="15" dependencies="12"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="2" dependencies="1"/>
      <Unknown index="7" dependencies="6"/>
      <Unknown index="8" dependencies="12"/>
      <Unknown index="9" dependencies="12"/>
      <Unknown index="11" dependencies="10"/>
      <Unknown index="14" dependencies="13"/>
      <Unknown index="15" dependencies="12"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
