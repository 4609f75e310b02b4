<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="WindDisturbance" guid="{bf1a968c-2e92-5da5-b75c-704d30a9825e}"
  description="Wind in the world frame (x, y, z up): steady wind, Dryden turbulence in the low-altitude forms of MIL-F-8785C / MIL-HDBK-1797 (scale lengths and intensities from the altitude input z and the wind speed at 6 m, W20; light/moderate/severe = W20 of 15/30/45 kn; seeded ChaCha8 white noise, exact sampled discretisation) and discrete 1-cos gusts per axis. Samples on a fixed grid of sample_period from the start time; the outputs after a step are the sample at its end. Gust start times count from the start time."
  author="The mixing-adaptive contributors" version="0.1.0"
  copyright="Copyright The mixing-adaptive contributors" license="MIT OR Apache-2.0"
  generationTool="mixing-adaptive 0.1.0"
  variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="WindDisturbance" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" canNotUseMemoryManagementFunctions="true" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canInterpolateInputs="false" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Events: initialisation, resets, state restores"/>
    <Category name="logStatusWarning" description="Warnings"/>
    <Category name="logStatusDiscard" description="Discarded calls: unsupported status queries"/>
    <Category name="logStatusError" description="Errors: rejected values and calls"/>
    <Category name="logStatusFatal" description="Fatal errors: internal faults contained at the C boundary"/>
    <Category name="logAll" description="Everything, including per-call debug messages"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.001"/>
  <ModelVariables>
    <!-- 1 --><ScalarVariable name="z" valueReference="1" description="altitude of the vehicle (the plant output z): sets the Dryden scales, held in [10, 1000] ft" causality="input" variability="continuous">
      <Real min="-10000" max="10000" unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- 2 --><ScalarVariable name="wind_x" valueReference="2" description="air velocity along x (world frame)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 3 --><ScalarVariable name="wind_y" valueReference="3" description="air velocity along y (world frame)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 4 --><ScalarVariable name="wind_z" valueReference="4" description="air velocity along z (world frame)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 5 --><ScalarVariable name="steady_x" valueReference="5" description="steady wind along x" causality="parameter" variability="fixed" initial="exact">
      <Real min="-100" max="100" unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 6 --><ScalarVariable name="steady_y" valueReference="6" description="steady wind along y" causality="parameter" variability="fixed" initial="exact">
      <Real min="-100" max="100" unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 7 --><ScalarVariable name="steady_z" valueReference="7" description="steady wind along z" causality="parameter" variability="fixed" initial="exact">
      <Real min="-100" max="100" unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 8 --><ScalarVariable name="turbulence_level" valueReference="8" description="0: W20 = w20; 1, 2, 3: light, moderate, severe (W20 = 15, 30, 45 kn)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="3" start="0"/>
    </ScalarVariable>
    <!-- 9 --><ScalarVariable name="w20" valueReference="9" description="wind speed at 6 m for turbulence_level = 0 (0 = no turbulence)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="100" unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 10 --><ScalarVariable name="heading" valueReference="10" description="direction of the turbulence longitudinal axis in the x-y plane, from +x" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000" max="1000" unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 11 --><ScalarVariable name="seed" valueReference="11" description="seed of the turbulence white noise" causality="parameter" variability="fixed" initial="exact">
      <Integer start="0"/>
    </ScalarVariable>
    <!-- 12 --><ScalarVariable name="sample_period" valueReference="12" description="sample period of the wind" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-05" max="0.1" unit="s" start="0.001"/>
    </ScalarVariable>
    <!-- 13 --><ScalarVariable name="gust_x_amplitude" valueReference="13" description="peak of the 1-cos gust along x (0 = none)" causality="parameter" variability="fixed" initial="exact">
      <Real min="-100" max="100" unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 14 --><ScalarVariable name="gust_x_duration" valueReference="14" description="duration of the 1-cos gust along x" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.001" max="1000000" unit="s" start="1.0"/>
    </ScalarVariable>
    <!-- 15 --><ScalarVariable name="gust_x_start" valueReference="15" description="start of the 1-cos gust along x, from the start time" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000000" unit="s" start="0.0"/>
    </ScalarVariable>
    <!-- 16 --><ScalarVariable name="gust_y_amplitude" valueReference="16" description="peak of the 1-cos gust along y (0 = none)" causality="parameter" variability="fixed" initial="exact">
      <Real min="-100" max="100" unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 17 --><ScalarVariable name="gust_y_duration" valueReference="17" description="duration of the 1-cos gust along y" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.001" max="1000000" unit="s" start="1.0"/>
    </ScalarVariable>
    <!-- 18 --><ScalarVariable name="gust_y_start" valueReference="18" description="start of the 1-cos gust along y, from the start time" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000000" unit="s" start="0.0"/>
    </ScalarVariable>
    <!-- 19 --><ScalarVariable name="gust_z_amplitude" valueReference="19" description="peak of the 1-cos gust along z (0 = none)" causality="parameter" variability="fixed" initial="exact">
      <Real min="-100" max="100" unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 20 --><ScalarVariable name="gust_z_duration" valueReference="20" description="duration of the 1-cos gust along z" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.001" max="1000000" unit="s" start="1.0"/>
    </ScalarVariable>
    <!-- 21 --><ScalarVariable name="gust_z_start" valueReference="21" description="start of the 1-cos gust along z, from the start time" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000000" unit="s" start="0.0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="2" dependencies=""/>
      <Unknown index="3" dependencies=""/>
      <Unknown index="4" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="2" dependencies="1 5 8 9 10 11 12 13 14 15"/>
      <Unknown index="3" dependencies="1 6 8 9 10 11 12 16 17 18"/>
      <Unknown index="4" dependencies="1 7 8 9 10 11 12 19 20 21"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
