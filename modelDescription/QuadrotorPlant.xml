<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="QuadrotorPlant" guid="{267aeba8-2c9a-5c73-adcf-0552d4bfa0be}"
  description="Nonlinear Qball-X4 quadrotor (eq. 2; eq. 1's coupling and drag terms as options) with first-order actuators (eq. 3), integrated by RK4 sub-steps of at most max_substep. Inputs u1..u4 (PWM) are held over each communication step. Optional seeded measurement noise."
  author="The mixing-adaptive contributors" version="0.1.0"
  copyright="Copyright The mixing-adaptive contributors" license="MIT OR Apache-2.0"
  generationTool="mixing-adaptive 0.1.0"
  variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="QuadrotorPlant" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" canNotUseMemoryManagementFunctions="true" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canInterpolateInputs="false" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/></Unit>
    <Unit name="rad/s"><BaseUnit rad="1" s="-1"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="kg"><BaseUnit kg="1"/></Unit>
    <Unit name="kg.m2"><BaseUnit kg="1" m="2"/></Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="1/s"><BaseUnit s="-1"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Events: initialisation, resets, state restores"/>
    <Category name="logStatusWarning" description="Warnings"/>
    <Category name="logStatusDiscard" description="Discarded calls: unsupported status queries"/>
    <Category name="logStatusError" description="Errors: rejected values and calls"/>
    <Category name="logStatusFatal" description="Fatal errors: internal faults contained at the C boundary"/>
    <Category name="logAll" description="Everything, including per-call debug messages"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="93" stepSize="0.001"/>
  <ModelVariables>
    <!-- 1 --><ScalarVariable name="u1" valueReference="1" description="PWM command of rotor 1" causality="input" variability="continuous">
      <Real min="-1000" max="1000" start="0.0286125"/>
    </ScalarVariable>
    <!-- 2 --><ScalarVariable name="u2" valueReference="2" description="PWM command of rotor 2" causality="input" variability="continuous">
      <Real min="-1000" max="1000" start="0.0286125"/>
    </ScalarVariable>
    <!-- 3 --><ScalarVariable name="u3" valueReference="3" description="PWM command of rotor 3" causality="input" variability="continuous">
      <Real min="-1000" max="1000" start="0.0286125"/>
    </ScalarVariable>
    <!-- 4 --><ScalarVariable name="u4" valueReference="4" description="PWM command of rotor 4" causality="input" variability="continuous">
      <Real min="-1000" max="1000" start="0.0286125"/>
    </ScalarVariable>
    <!-- 5 --><ScalarVariable name="x" valueReference="5" description="x position (world, z up)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 6 --><ScalarVariable name="y" valueReference="6" description="y position" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 7 --><ScalarVariable name="z" valueReference="7" description="altitude" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 8 --><ScalarVariable name="vx" valueReference="8" description="x velocity" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 9 --><ScalarVariable name="vy" valueReference="9" description="y velocity" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 10 --><ScalarVariable name="vz" valueReference="10" description="z velocity" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 11 --><ScalarVariable name="theta" valueReference="11" description="pitch angle" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 12 --><ScalarVariable name="phi" valueReference="12" description="roll angle" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 13 --><ScalarVariable name="psi" valueReference="13" description="yaw angle" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 14 --><ScalarVariable name="theta_dot" valueReference="14" description="pitch rate" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 15 --><ScalarVariable name="phi_dot" valueReference="15" description="roll rate" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 16 --><ScalarVariable name="psi_dot" valueReference="16" description="yaw rate" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 17 --><ScalarVariable name="T1" valueReference="17" description="thrust of rotor 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 18 --><ScalarVariable name="T2" valueReference="18" description="thrust of rotor 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 19 --><ScalarVariable name="T3" valueReference="19" description="thrust of rotor 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 20 --><ScalarVariable name="T4" valueReference="20" description="thrust of rotor 4" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 21 --><ScalarVariable name="Jx" valueReference="21" description="true pitch inertia" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-06" max="100" unit="kg.m2" start="0.03"/>
    </ScalarVariable>
    <!-- 22 --><ScalarVariable name="Jy" valueReference="22" description="true roll inertia" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-06" max="100" unit="kg.m2" start="0.03"/>
    </ScalarVariable>
    <!-- 23 --><ScalarVariable name="Jz" valueReference="23" description="true yaw inertia" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-06" max="100" unit="kg.m2" start="0.04"/>
    </ScalarVariable>
    <!-- 24 --><ScalarVariable name="K" valueReference="24" description="actuator gain (N per unit PWM)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.001" max="100000" unit="N" start="120.0"/>
    </ScalarVariable>
    <!-- 25 --><ScalarVariable name="K_psi" valueReference="25" description="thrust-to-moment gain" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0001" max="100" start="4.0"/>
    </ScalarVariable>
    <!-- 26 --><ScalarVariable name="w" valueReference="26" description="actuator bandwidth" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.01" max="10000" unit="rad/s" start="15.0"/>
    </ScalarVariable>
    <!-- 27 --><ScalarVariable name="l" valueReference="27" description="arm length" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.001" max="10" unit="m" start="0.2"/>
    </ScalarVariable>
    <!-- 28 --><ScalarVariable name="m" valueReference="28" description="mass" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.001" max="10000" unit="kg" start="1.4"/>
    </ScalarVariable>
    <!-- 29 --><ScalarVariable name="g" valueReference="29" description="gravity" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.1" max="100" unit="m/s2" start="9.81"/>
    </ScalarVariable>
    <!-- 30 --><ScalarVariable name="inertial_coupling" valueReference="30" description="include eq. 1's gyroscopic/inertial coupling terms" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- 31 --><ScalarVariable name="d_theta" valueReference="31" description="drag coefficient on the theta rate (eq. 1; 0 = off)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000" unit="1/s" start="0.0"/>
    </ScalarVariable>
    <!-- 32 --><ScalarVariable name="d_phi" valueReference="32" description="drag coefficient on the phi rate (eq. 1; 0 = off)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000" unit="1/s" start="0.0"/>
    </ScalarVariable>
    <!-- 33 --><ScalarVariable name="d_psi" valueReference="33" description="drag coefficient on the psi rate (eq. 1; 0 = off)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000" unit="1/s" start="0.0"/>
    </ScalarVariable>
    <!-- 34 --><ScalarVariable name="d_x" valueReference="34" description="drag coefficient on the x rate (eq. 1; 0 = off)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000" unit="1/s" start="0.0"/>
    </ScalarVariable>
    <!-- 35 --><ScalarVariable name="d_y" valueReference="35" description="drag coefficient on the y rate (eq. 1; 0 = off)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000" unit="1/s" start="0.0"/>
    </ScalarVariable>
    <!-- 36 --><ScalarVariable name="d_z" valueReference="36" description="drag coefficient on the z rate (eq. 1; 0 = off)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000" unit="1/s" start="0.0"/>
    </ScalarVariable>
    <!-- 37 --><ScalarVariable name="x0" valueReference="37" description="initial x position (world, z up)" causality="parameter" variability="fixed" initial="exact">
      <Real min="-10000" max="10000" unit="m" start="-0.5"/>
    </ScalarVariable>
    <!-- 38 --><ScalarVariable name="y0" valueReference="38" description="initial y position" causality="parameter" variability="fixed" initial="exact">
      <Real min="-10000" max="10000" unit="m" start="-0.5"/>
    </ScalarVariable>
    <!-- 39 --><ScalarVariable name="z0" valueReference="39" description="initial altitude" causality="parameter" variability="fixed" initial="exact">
      <Real min="-10000" max="10000" unit="m" start="0.45"/>
    </ScalarVariable>
    <!-- 40 --><ScalarVariable name="vx0" valueReference="40" description="initial x velocity" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000" max="1000" unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 41 --><ScalarVariable name="vy0" valueReference="41" description="initial y velocity" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000" max="1000" unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 42 --><ScalarVariable name="vz0" valueReference="42" description="initial z velocity" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000" max="1000" unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 43 --><ScalarVariable name="theta0" valueReference="43" description="initial pitch angle" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000" max="1000" unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 44 --><ScalarVariable name="phi0" valueReference="44" description="initial roll angle" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000" max="1000" unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 45 --><ScalarVariable name="psi0" valueReference="45" description="initial yaw angle" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000" max="1000" unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 46 --><ScalarVariable name="theta_dot0" valueReference="46" description="initial pitch rate" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000" max="1000" unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 47 --><ScalarVariable name="phi_dot0" valueReference="47" description="initial roll rate" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000" max="1000" unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 48 --><ScalarVariable name="psi_dot0" valueReference="48" description="initial yaw rate" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000" max="1000" unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 49 --><ScalarVariable name="start_in_hover" valueReference="49" description="true: initial thrusts m g / 4; false: T1_0..T4_0" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- 50 --><ScalarVariable name="T1_0" valueReference="50" description="initial thrust of rotor 1 (when start_in_hover = false)" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000000" max="1000000" unit="N" start="3.4335"/>
    </ScalarVariable>
    <!-- 51 --><ScalarVariable name="T2_0" valueReference="51" description="initial thrust of rotor 2 (when start_in_hover = false)" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000000" max="1000000" unit="N" start="3.4335"/>
    </ScalarVariable>
    <!-- 52 --><ScalarVariable name="T3_0" valueReference="52" description="initial thrust of rotor 3 (when start_in_hover = false)" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000000" max="1000000" unit="N" start="3.4335"/>
    </ScalarVariable>
    <!-- 53 --><ScalarVariable name="T4_0" valueReference="53" description="initial thrust of rotor 4 (when start_in_hover = false)" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000000" max="1000000" unit="N" start="3.4335"/>
    </ScalarVariable>
    <!-- 54 --><ScalarVariable name="max_substep" valueReference="54" description="longest RK4 sub-step" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-09" max="1" unit="s" start="0.0005"/>
    </ScalarVariable>
    <!-- 55 --><ScalarVariable name="noise_seed" valueReference="55" description="seed of the measurement noise" causality="parameter" variability="fixed" initial="exact">
      <Integer start="0"/>
    </ScalarVariable>
    <!-- 56 --><ScalarVariable name="noise_position_std" valueReference="56" description="standard deviation of the position measurement noise" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="10" unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- 57 --><ScalarVariable name="noise_velocity_std" valueReference="57" description="standard deviation of the velocity measurement noise" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="10" unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 58 --><ScalarVariable name="noise_angle_std" valueReference="58" description="standard deviation of the angle measurement noise" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1" unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 59 --><ScalarVariable name="noise_rate_std" valueReference="59" description="standard deviation of the rate measurement noise" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="10" unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 60 --><ScalarVariable name="wind_x" valueReference="60" description="air velocity along x (world frame); the translational drag acts on the airspeed (v - wind)" causality="input" variability="continuous">
      <Real min="-1000" max="1000" unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 61 --><ScalarVariable name="wind_y" valueReference="61" description="air velocity along y (world frame); the translational drag acts on the airspeed (v - wind)" causality="input" variability="continuous">
      <Real min="-1000" max="1000" unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 62 --><ScalarVariable name="wind_z" valueReference="62" description="air velocity along z (world frame); the translational drag acts on the airspeed (v - wind)" causality="input" variability="continuous">
      <Real min="-1000" max="1000" unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 63 --><ScalarVariable name="command_delay" valueReference="63" description="each PWM command acts this long after it is given (link, flight stack, ESCs), from the first communication step that starts then; hover until the first arrives (0: at once)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1" unit="s" start="0.0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="20" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="5" dependencies="37 55 56 57 58 59"/>
      <Unknown index="6" dependencies="38 55 56 57 58 59"/>
      <Unknown index="7" dependencies="39 55 56 57 58 59"/>
      <Unknown index="8" dependencies="40 55 56 57 58 59"/>
      <Unknown index="9" dependencies="41 55 56 57 58 59"/>
      <Unknown index="10" dependencies="42 55 56 57 58 59"/>
      <Unknown index="11" dependencies="43 55 56 57 58 59"/>
      <Unknown index="12" dependencies="44 55 56 57 58 59"/>
      <Unknown index="13" dependencies="45 55 56 57 58 59"/>
      <Unknown index="14" dependencies="46 55 56 57 58 59"/>
      <Unknown index="15" dependencies="47 55 56 57 58 59"/>
      <Unknown index="16" dependencies="48 55 56 57 58 59"/>
      <Unknown index="17" dependencies="28 29 49 50"/>
      <Unknown index="18" dependencies="28 29 49 51"/>
      <Unknown index="19" dependencies="28 29 49 52"/>
      <Unknown index="20" dependencies="28 29 49 53"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
