<?xml version="1.0" encoding="UTF-8"?>
<!-- Test model of crate fmi2: a first-order system with one integer counter. -->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="Toy"
  guid="{b075ea88-2adb-51c3-aaae-05634bdf5d97}"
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
    <Unit name="1/s"><BaseUnit s="-1"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents"/>
    <Category name="logStatusWarning"/>
    <Category name="logStatusDiscard"/>
    <Category name="logStatusError"/>
    <Category name="logStatusFatal"/>
    <Category name="logAll"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.01"/>
  <ModelVariables>
    <ScalarVariable name="gain" valueReference="0" causality="parameter" variability="fixed" description="must be > 0">
      <Real start="2.0"/>
    </ScalarVariable>
    <ScalarVariable name="rate" valueReference="1" causality="parameter" variability="tunable">
      <Real start="0.5" unit="1/s"/>
    </ScalarVariable>
    <ScalarVariable name="u" valueReference="2" causality="input">
      <Real start="0.25"/>
    </ScalarVariable>
    <ScalarVariable name="y" valueReference="3" causality="output">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="twice_gain" valueReference="4" causality="calculatedParameter" variability="fixed">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="count" valueReference="0" causality="output" variability="discrete" initial="exact">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="panic_at" valueReference="1" causality="parameter" variability="tunable" description="do_step panics at this count">
      <Integer start="-1"/>
    </ScalarVariable>
    <ScalarVariable name="enabled" valueReference="0" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="label" valueReference="0" causality="parameter" variability="fixed">
      <String start="toy"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="4" dependencies=""/>
      <Unknown index="6" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="4" dependencies="1 3"/>
      <Unknown index="5" dependencies="1"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
