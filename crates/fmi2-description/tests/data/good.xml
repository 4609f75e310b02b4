<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="Toy"
  guid="{6c790513-de99-5609-9b4d-ca28cff49d9e}"
  generationTool="hand"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="toy"
    canHandleVariableCommunicationStepSize="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    canNotUseMemoryManagementFunctions="true"
    needsExecutionTool="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canInterpolateInputs="false"
    providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="m"><BaseUnit m="1"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="instantiate, initialise, reset"/>
    <Category name="logStatusWarning"/>
    <Category name="logStatusDiscard"/>
    <Category name="logStatusError"/>
    <Category name="logStatusFatal"/>
    <Category name="logAll"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.01"/>
  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="gain" valueReference="0" causality="parameter" variability="fixed" description="gain k">
      <Real start="2.0" min="0"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="u" valueReference="1" causality="input" description="input">
      <Real start="0" unit="m"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="y" valueReference="2" causality="output" description="output">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="beta_pitch[1]" valueReference="3" causality="parameter" variability="tunable">
      <Real start="0.5"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="count" valueReference="0" causality="output" variability="discrete" initial="exact">
      <Integer start="0"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="enabled" valueReference="0" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="twice_gain" valueReference="4" causality="calculatedParameter" variability="fixed">
      <Real/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="3" dependencies="2"/>
      <Unknown index="5" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="3" dependencies="1 2"/>
      <Unknown index="7" dependencies="1"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
