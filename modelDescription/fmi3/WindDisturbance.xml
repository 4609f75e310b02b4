<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="WindDisturbance" instantiationToken="{bf1a968c-2e92-5da5-b75c-704d30a9825e}"
  description="Wind in the world frame (x, y, z up): steady wind, Dryden turbulence in the low-altitude forms of MIL-F-8785C / MIL-HDBK-1797 (scale lengths and intensities from the altitude input z and the wind speed at 6 m, W20; light/moderate/severe = W20 of 15/30/45 kn; seeded ChaCha8 white noise, exact sampled discretisation) and discrete 1-cos gusts per axis. Samples on a fixed grid of sample_period from the start time; the outputs after a step are the sample at its end. Gust start times count from the start time."
  author="The mixing-adaptive contributors" version="0.1.0"
  copyright="Copyright The mixing-adaptive contributors" license="MIT OR Apache-2.0"
  generationTool="mixing-adaptive 0.1.0"
  variableNamingConvention="flat">
  <CoSimulation modelIdentifier="WindDisturbance" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" hasEventMode="false" providesIntermediateUpdate="false" canReturnEarlyAfterIntermediateUpdate="false" providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <Float64Type name="Length" quantity="Length" unit="m"/>
    <Float64Type name="Velocity" quantity="Velocity" unit="m/s"/>
    <Float64Type name="Angle" quantity="Angle" unit="rad"/>
    <Float64Type name="Time" quantity="Time" unit="s"/>
  </TypeDefinitions>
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
    <Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous"/>
    <Float64 name="z" valueReference="1" description="altitude of the vehicle (the plant output z): sets the Dryden scales, held in [10, 1000] ft" causality="input" variability="continuous" declaredType="Length" min="-10000" max="10000" start="0.0"/>
    <Float64 name="wind_x" valueReference="2" description="air velocity along x (world frame)" causality="output" variability="continuous" initial="calculated" declaredType="Velocity"/>
    <Float64 name="wind_y" valueReference="3" description="air velocity along y (world frame)" causality="output" variability="continuous" initial="calculated" declaredType="Velocity"/>
    <Float64 name="wind_z" valueReference="4" description="air velocity along z (world frame)" causality="output" variability="continuous" initial="calculated" declaredType="Velocity"/>
    <Float64 name="steady_x" valueReference="5" description="steady wind along x" causality="parameter" variability="fixed" initial="exact" declaredType="Velocity" min="-100" max="100" start="0.0"/>
    <Float64 name="steady_y" valueReference="6" description="steady wind along y" causality="parameter" variability="fixed" initial="exact" declaredType="Velocity" min="-100" max="100" start="0.0"/>
    <Float64 name="steady_z" valueReference="7" description="steady wind along z" causality="parameter" variability="fixed" initial="exact" declaredType="Velocity" min="-100" max="100" start="0.0"/>
    <Int32 name="turbulence_level" valueReference="8" description="0: W20 = w20; 1, 2, 3: light, moderate, severe (W20 = 15, 30, 45 kn)" causality="parameter" variability="fixed" initial="exact" min="0" max="3" start="0"/>
    <Float64 name="w20" valueReference="9" description="wind speed at 6 m for turbulence_level = 0 (0 = no turbulence)" causality="parameter" variability="fixed" initial="exact" declaredType="Velocity" min="0" max="100" start="0.0"/>
    <Float64 name="heading" valueReference="10" description="direction of the turbulence longitudinal axis in the x-y plane, from +x" causality="parameter" variability="fixed" initial="exact" declaredType="Angle" min="-1000" max="1000" start="0.0"/>
    <Int32 name="seed" valueReference="11" description="seed of the turbulence white noise" causality="parameter" variability="fixed" initial="exact" start="0"/>
    <Float64 name="sample_period" valueReference="12" description="sample period of the wind" causality="parameter" variability="fixed" initial="exact" declaredType="Time" min="1e-05" max="0.1" start="0.001"/>
    <Float64 name="gust_x_amplitude" valueReference="13" description="peak of the 1-cos gust along x (0 = none)" causality="parameter" variability="fixed" initial="exact" declaredType="Velocity" min="-100" max="100" start="0.0"/>
    <Float64 name="gust_x_duration" valueReference="14" description="duration of the 1-cos gust along x" causality="parameter" variability="fixed" initial="exact" declaredType="Time" min="0.001" max="1000000" start="1.0"/>
    <Float64 name="gust_x_start" valueReference="15" description="start of the 1-cos gust along x, from the start time" causality="parameter" variability="fixed" initial="exact" declaredType="Time" min="0" max="1000000" start="0.0"/>
    <Float64 name="gust_y_amplitude" valueReference="16" description="peak of the 1-cos gust along y (0 = none)" causality="parameter" variability="fixed" initial="exact" declaredType="Velocity" min="-100" max="100" start="0.0"/>
    <Float64 name="gust_y_duration" valueReference="17" description="duration of the 1-cos gust along y" causality="parameter" variability="fixed" initial="exact" declaredType="Time" min="0.001" max="1000000" start="1.0"/>
    <Float64 name="gust_y_start" valueReference="18" description="start of the 1-cos gust along y, from the start time" causality="parameter" variability="fixed" initial="exact" declaredType="Time" min="0" max="1000000" start="0.0"/>
    <Float64 name="gust_z_amplitude" valueReference="19" description="peak of the 1-cos gust along z (0 = none)" causality="parameter" variability="fixed" initial="exact" declaredType="Velocity" min="-100" max="100" start="0.0"/>
    <Float64 name="gust_z_duration" valueReference="20" description="duration of the 1-cos gust along z" causality="parameter" variability="fixed" initial="exact" declaredType="Time" min="0.001" max="1000000" start="1.0"/>
    <Float64 name="gust_z_start" valueReference="21" description="start of the 1-cos gust along z, from the start time" causality="parameter" variability="fixed" initial="exact" declaredType="Time" min="0" max="1000000" start="0.0"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="2" dependencies=""/>
    <Output valueReference="3" dependencies=""/>
    <Output valueReference="4" dependencies=""/>
    <InitialUnknown valueReference="2" dependencies="1 5 8 9 10 11 12 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="3" dependencies="1 6 8 9 10 11 12 16 17 18" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="4" dependencies="1 7 8 9 10 11 12 19 20 21" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
  </ModelStructure>
</fmiModelDescription>
