<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="all_types"
    instantiationToken="{5e7a1c93-2b4d-4f6e-a0c8-9d3b1e5f7a20}"
    description="Every FMI 3 type as an input fed directly through to an output of the same type, and two Float64 array ports (3 elements, and n elements with n a structural parameter)"
    generationTool="fmu-course conformance suite">
  <CoSimulation modelIdentifier="all_types" canHandleVariableCommunicationStepSize="true"
      canGetAndSetFMUState="true" canSerializeFMUState="false"/>
  <TypeDefinitions>
    <EnumerationType name="Option">
      <Item name="one" value="1" description="first option"/>
      <Item name="two" value="2" description="second option"/>
      <Item name="three" value="3" description="third option"/>
    </EnumerationType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Refused calls"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <Float32 name="Float32_input" valueReference="1" causality="input" variability="continuous" start="0"/>
    <Float32 name="Float32_output" valueReference="2" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="Float64_input" valueReference="3" causality="input" variability="continuous" start="0"/>
    <Float64 name="Float64_output" valueReference="4" causality="output" variability="continuous" initial="calculated"/>
    <Int8 name="Int8_input" valueReference="5" causality="input" variability="discrete" start="0"/>
    <Int8 name="Int8_output" valueReference="6" causality="output" variability="discrete" initial="calculated"/>
    <UInt8 name="UInt8_input" valueReference="7" causality="input" variability="discrete" start="0"/>
    <UInt8 name="UInt8_output" valueReference="8" causality="output" variability="discrete" initial="calculated"/>
    <Int16 name="Int16_input" valueReference="9" causality="input" variability="discrete" start="0"/>
    <Int16 name="Int16_output" valueReference="10" causality="output" variability="discrete" initial="calculated"/>
    <UInt16 name="UInt16_input" valueReference="11" causality="input" variability="discrete" start="0"/>
    <UInt16 name="UInt16_output" valueReference="12" causality="output" variability="discrete" initial="calculated"/>
    <Int32 name="Int32_input" valueReference="13" causality="input" variability="discrete" start="0"/>
    <Int32 name="Int32_output" valueReference="14" causality="output" variability="discrete" initial="calculated"/>
    <UInt32 name="UInt32_input" valueReference="15" causality="input" variability="discrete" start="0"/>
    <UInt32 name="UInt32_output" valueReference="16" causality="output" variability="discrete" initial="calculated"/>
    <Int64 name="Int64_input" valueReference="17" causality="input" variability="discrete" start="0"/>
    <Int64 name="Int64_output" valueReference="18" causality="output" variability="discrete" initial="calculated"/>
    <UInt64 name="UInt64_input" valueReference="19" causality="input" variability="discrete" start="0"/>
    <UInt64 name="UInt64_output" valueReference="20" causality="output" variability="discrete" initial="calculated"/>
    <Boolean name="Boolean_input" valueReference="21" causality="input" variability="discrete" start="false"/>
    <Boolean name="Boolean_output" valueReference="22" causality="output" variability="discrete" initial="calculated"/>
    <String name="String_input" valueReference="23" causality="input" variability="discrete"><Start value="Set me!"/></String>
    <String name="String_output" valueReference="24" causality="output" variability="discrete" initial="calculated"/>
    <Binary name="Binary_input" valueReference="25" causality="input" variability="discrete"><Start value="666f6f"/></Binary>
    <Binary name="Binary_output" valueReference="26" causality="output" variability="discrete" initial="calculated"/>
    <Enumeration name="Enumeration_input" valueReference="27" causality="input" variability="discrete" declaredType="Option" start="1"/>
    <Enumeration name="Enumeration_output" valueReference="28" causality="output" variability="discrete" declaredType="Option" initial="calculated"/>
    <UInt64 name="n" valueReference="29" causality="structuralParameter" variability="fixed" start="4" min="0" max="8" description="size of sized_input and sized_output"/>
    <Float64 name="fixed_input" valueReference="30" causality="input" variability="continuous" start="1 2 3"><Dimension start="3"/></Float64>
    <Float64 name="fixed_output" valueReference="31" causality="output" variability="continuous" initial="calculated" description="fixed_input"><Dimension start="3"/></Float64>
    <Float64 name="sized_input" valueReference="32" causality="input" variability="continuous" start="0"><Dimension valueReference="29"/></Float64>
    <Float64 name="sized_output" valueReference="33" causality="output" variability="continuous" initial="calculated" description="sized_input"><Dimension valueReference="29"/></Float64>
    <Float64 name="sized_sum" valueReference="34" causality="output" variability="continuous" initial="calculated" description="sum of the elements of sized_input"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="2" dependencies="1" dependenciesKind="constant"/>
    <Output valueReference="4" dependencies="3" dependenciesKind="constant"/>
    <Output valueReference="6" dependencies="5" dependenciesKind="constant"/>
    <Output valueReference="8" dependencies="7" dependenciesKind="constant"/>
    <Output valueReference="10" dependencies="9" dependenciesKind="constant"/>
    <Output valueReference="12" dependencies="11" dependenciesKind="constant"/>
    <Output valueReference="14" dependencies="13" dependenciesKind="constant"/>
    <Output valueReference="16" dependencies="15" dependenciesKind="constant"/>
    <Output valueReference="18" dependencies="17" dependenciesKind="constant"/>
    <Output valueReference="20" dependencies="19" dependenciesKind="constant"/>
    <Output valueReference="22" dependencies="21" dependenciesKind="constant"/>
    <Output valueReference="24" dependencies="23" dependenciesKind="constant"/>
    <Output valueReference="26" dependencies="25" dependenciesKind="constant"/>
    <Output valueReference="28" dependencies="27" dependenciesKind="constant"/>
    <Output valueReference="31" dependencies="30" dependenciesKind="constant"/>
    <Output valueReference="33" dependencies="32" dependenciesKind="constant"/>
    <Output valueReference="34" dependencies="32" dependenciesKind="constant"/>
    <InitialUnknown valueReference="2" dependencies="1"/>
    <InitialUnknown valueReference="4" dependencies="3"/>
    <InitialUnknown valueReference="6" dependencies="5"/>
    <InitialUnknown valueReference="8" dependencies="7"/>
    <InitialUnknown valueReference="10" dependencies="9"/>
    <InitialUnknown valueReference="12" dependencies="11"/>
    <InitialUnknown valueReference="14" dependencies="13"/>
    <InitialUnknown valueReference="16" dependencies="15"/>
    <InitialUnknown valueReference="18" dependencies="17"/>
    <InitialUnknown valueReference="20" dependencies="19"/>
    <InitialUnknown valueReference="22" dependencies="21"/>
    <InitialUnknown valueReference="24" dependencies="23"/>
    <InitialUnknown valueReference="26" dependencies="25"/>
    <InitialUnknown valueReference="28" dependencies="27"/>
    <InitialUnknown valueReference="31" dependencies="30"/>
    <InitialUnknown valueReference="33" dependencies="32"/>
    <InitialUnknown valueReference="34" dependencies="32"/>
  </ModelStructure>
</fmiModelDescription>
