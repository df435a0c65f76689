<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="gear_selector"
    guid="{6a1c2e7b-93d4-4f0a-b5e8-2c7d9f1a3b64}" description="Enumeration ports: a gear selector"
    generationTool="fmu-course conformance suite" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="gear_selector" canHandleVariableCommunicationStepSize="true"
      canGetAndSetFMUstate="true" canSerializeFMUstate="true"/>
  <TypeDefinitions>
    <SimpleType name="Gear">
      <Enumeration>
        <Item name="low" value="1"/>
        <Item name="mid" value="2"/>
        <Item name="high" value="3"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>
  <ModelVariables>
    <ScalarVariable name="demand" valueReference="0" causality="input" variability="discrete"><Enumeration declaredType="Gear" start="1"/></ScalarVariable>
    <ScalarVariable name="gear" valueReference="1" causality="output" variability="discrete" initial="calculated"><Enumeration declaredType="Gear"/></ScalarVariable>
    <ScalarVariable name="cycle" valueReference="2" causality="output" variability="discrete" initial="exact"><Enumeration declaredType="Gear" start="1"/></ScalarVariable>
    <ScalarVariable name="ratio" valueReference="0" causality="output" variability="discrete" initial="calculated"><Real/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="2" dependencies="1"/>
      <Unknown index="3" dependencies=""/>
      <Unknown index="4" dependencies="1"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="2" dependencies="1"/>
      <Unknown index="4" dependencies="1"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
