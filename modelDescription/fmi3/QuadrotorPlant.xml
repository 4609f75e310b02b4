<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="QuadrotorPlant" instantiationToken="{267aeba8-2c9a-5c73-adcf-0552d4bfa0be}"
  description="Nonlinear Qball-X4 quadrotor (eq. 2; eq. 1's coupling and drag terms as options) with first-order actuators (eq. 3), integrated by RK4 sub-steps of at most max_substep. Inputs u1..u4 (PWM) are held over each communication step. Optional seeded measurement noise."
  author="The mixing-adaptive contributors" version="0.1.0"
  copyright="Copyright The mixing-adaptive contributors" license="MIT OR Apache-2.0"
  generationTool="mixing-adaptive 0.1.0"
  variableNamingConvention="flat">
  <CoSimulation modelIdentifier="QuadrotorPlant" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" hasEventMode="false" providesIntermediateUpdate="false" canReturnEarlyAfterIntermediateUpdate="false" providesEvaluateDiscreteStates="false"/>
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
  <TypeDefinitions>
    <Float64Type name="Length" quantity="Length" unit="m"/>
    <Float64Type name="Velocity" quantity="Velocity" unit="m/s"/>
    <Float64Type name="Acceleration" quantity="Acceleration" unit="m/s2"/>
    <Float64Type name="Angle" quantity="Angle" unit="rad"/>
    <Float64Type name="AngularVelocity" quantity="AngularVelocity" unit="rad/s"/>
    <Float64Type name="Time" quantity="Time" unit="s"/>
    <Float64Type name="Mass" quantity="Mass" unit="kg"/>
    <Float64Type name="MomentOfInertia" quantity="MomentOfInertia" unit="kg.m2"/>
    <Float64Type name="Force" quantity="Force" unit="N"/>
    <Float64Type name="Frequency" quantity="Frequency" unit="1/s"/>
  </TypeDefinitions>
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
    <Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous"/>
    <Float64 name="u1" valueReference="1" description="PWM command of rotor 1" causality="input" variability="continuous" min="-1000" max="1000" start="0.0286125"/>
    <Float64 name="u2" valueReference="2" description="PWM command of rotor 2" causality="input" variability="continuous" min="-1000" max="1000" start="0.0286125"/>
    <Float64 name="u3" valueReference="3" description="PWM command of rotor 3" causality="input" variability="continuous" min="-1000" max="1000" start="0.0286125"/>
    <Float64 name="u4" valueReference="4" description="PWM command of rotor 4" causality="input" variability="continuous" min="-1000" max="1000" start="0.0286125"/>
    <Float64 name="x" valueReference="5" description="x position (world, z up)" causality="output" variability="continuous" initial="calculated" declaredType="Length"/>
    <Float64 name="y" valueReference="6" description="y position" causality="output" variability="continuous" initial="calculated" declaredType="Length"/>
    <Float64 name="z" valueReference="7" description="altitude" causality="output" variability="continuous" initial="calculated" declaredType="Length"/>
    <Float64 name="vx" valueReference="8" description="x velocity" causality="output" variability="continuous" initial="calculated" declaredType="Velocity"/>
    <Float64 name="vy" valueReference="9" description="y velocity" causality="output" variability="continuous" initial="calculated" declaredType="Velocity"/>
    <Float64 name="vz" valueReference="10" description="z velocity" causality="output" variability="continuous" initial="calculated" declaredType="Velocity"/>
    <Float64 name="theta" valueReference="11" description="pitch angle" causality="output" variability="continuous" initial="calculated" declaredType="Angle"/>
    <Float64 name="phi" valueReference="12" description="roll angle" causality="output" variability="continuous" initial="calculated" declaredType="Angle"/>
    <Float64 name="psi" valueReference="13" description="yaw angle" causality="output" variability="continuous" initial="calculated" declaredType="Angle"/>
    <Float64 name="theta_dot" valueReference="14" description="pitch rate" causality="output" variability="continuous" initial="calculated" declaredType="AngularVelocity"/>
    <Float64 name="phi_dot" valueReference="15" description="roll rate" causality="output" variability="continuous" initial="calculated" declaredType="AngularVelocity"/>
    <Float64 name="psi_dot" valueReference="16" description="yaw rate" causality="output" variability="continuous" initial="calculated" declaredType="AngularVelocity"/>
    <Float64 name="T1" valueReference="17" description="thrust of rotor 1" causality="output" variability="continuous" initial="calculated" declaredType="Force"/>
    <Float64 name="T2" valueReference="18" description="thrust of rotor 2" causality="output" variability="continuous" initial="calculated" declaredType="Force"/>
    <Float64 name="T3" valueReference="19" description="thrust of rotor 3" causality="output" variability="continuous" initial="calculated" declaredType="Force"/>
    <Float64 name="T4" valueReference="20" description="thrust of rotor 4" causality="output" variability="continuous" initial="calculated" declaredType="Force"/>
    <Float64 name="Jx" valueReference="21" description="true pitch inertia" causality="parameter" variability="fixed" initial="exact" declaredType="MomentOfInertia" min="1e-06" max="100" start="0.03"/>
    <Float64 name="Jy" valueReference="22" description="true roll inertia" causality="parameter" variability="fixed" initial="exact" declaredType="MomentOfInertia" min="1e-06" max="100" start="0.03"/>
    <Float64 name="Jz" valueReference="23" description="true yaw inertia" causality="parameter" variability="fixed" initial="exact" declaredType="MomentOfInertia" min="1e-06" max="100" start="0.04"/>
    <Float64 name="K" valueReference="24" description="actuator gain (N per unit PWM)" causality="parameter" variability="fixed" initial="exact" declaredType="Force" min="0.001" max="100000" start="120.0"/>
    <Float64 name="K_psi" valueReference="25" description="thrust-to-moment gain" causality="parameter" variability="fixed" initial="exact" min="0.0001" max="100" start="4.0"/>
    <Float64 name="w" valueReference="26" description="actuator bandwidth" causality="parameter" variability="fixed" initial="exact" declaredType="AngularVelocity" min="0.01" max="10000" start="15.0"/>
    <Float64 name="l" valueReference="27" description="arm length" causality="parameter" variability="fixed" initial="exact" declaredType="Length" min="0.001" max="10" start="0.2"/>
    <Float64 name="m" valueReference="28" description="mass" causality="parameter" variability="fixed" initial="exact" declaredType="Mass" min="0.001" max="10000" start="1.4"/>
    <Float64 name="g" valueReference="29" description="gravity" causality="parameter" variability="fixed" initial="exact" declaredType="Acceleration" min="0.1" max="100" start="9.81"/>
    <Boolean name="inertial_coupling" valueReference="30" description="include eq. 1's gyroscopic/inertial coupling terms" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="d_theta" valueReference="31" description="drag coefficient on the theta rate (eq. 1; 0 = off)" causality="parameter" variability="fixed" initial="exact" declaredType="Frequency" min="0" max="1000" start="0.0"/>
    <Float64 name="d_phi" valueReference="32" description="drag coefficient on the phi rate (eq. 1; 0 = off)" causality="parameter" variability="fixed" initial="exact" declaredType="Frequency" min="0" max="1000" start="0.0"/>
    <Float64 name="d_psi" valueReference="33" description="drag coefficient on the psi rate (eq. 1; 0 = off)" causality="parameter" variability="fixed" initial="exact" declaredType="Frequency" min="0" max="1000" start="0.0"/>
    <Float64 name="d_x" valueReference="34" description="drag coefficient on the x rate (eq. 1; 0 = off)" causality="parameter" variability="fixed" initial="exact" declaredType="Frequency" min="0" max="1000" start="0.0"/>
    <Float64 name="d_y" valueReference="35" description="drag coefficient on the y rate (eq. 1; 0 = off)" causality="parameter" variability="fixed" initial="exact" declaredType="Frequency" min="0" max="1000" start="0.0"/>
    <Float64 name="d_z" valueReference="36" description="drag coefficient on the z rate (eq. 1; 0 = off)" causality="parameter" variability="fixed" initial="exact" declaredType="Frequency" min="0" max="1000" start="0.0"/>
    <Float64 name="x0" valueReference="37" description="initial x position (world, z up)" causality="parameter" variability="fixed" initial="exact" declaredType="Length" min="-10000" max="10000" start="-0.5"/>
    <Float64 name="y0" valueReference="38" description="initial y position" causality="parameter" variability="fixed" initial="exact" declaredType="Length" min="-10000" max="10000" start="-0.5"/>
    <Float64 name="z0" valueReference="39" description="initial altitude" causality="parameter" variability="fixed" initial="exact" declaredType="Length" min="-10000" max="10000" start="0.45"/>
    <Float64 name="vx0" valueReference="40" description="initial x velocity" causality="parameter" variability="fixed" initial="exact" declaredType="Velocity" min="-1000" max="1000" start="0.0"/>
    <Float64 name="vy0" valueReference="41" description="initial y velocity" causality="parameter" variability="fixed" initial="exact" declaredType="Velocity" min="-1000" max="1000" start="0.0"/>
    <Float64 name="vz0" valueReference="42" description="initial z velocity" causality="parameter" variability="fixed" initial="exact" declaredType="Velocity" min="-1000" max="1000" start="0.0"/>
    <Float64 name="theta0" valueReference="43" description="initial pitch angle" causality="parameter" variability="fixed" initial="exact" declaredType="Angle" min="-1000" max="1000" start="0.0"/>
    <Float64 name="phi0" valueReference="44" description="initial roll angle" causality="parameter" variability="fixed" initial="exact" declaredType="Angle" min="-1000" max="1000" start="0.0"/>
    <Float64 name="psi0" valueReference="45" description="initial yaw angle" causality="parameter" variability="fixed" initial="exact" declaredType="Angle" min="-1000" max="1000" start="0.0"/>
    <Float64 name="theta_dot0" valueReference="46" description="initial pitch rate" causality="parameter" variability="fixed" initial="exact" declaredType="AngularVelocity" min="-1000" max="1000" start="0.0"/>
    <Float64 name="phi_dot0" valueReference="47" description="initial roll rate" causality="parameter" variability="fixed" initial="exact" declaredType="AngularVelocity" min="-1000" max="1000" start="0.0"/>
    <Float64 name="psi_dot0" valueReference="48" description="initial yaw rate" causality="parameter" variability="fixed" initial="exact" declaredType="AngularVelocity" min="-1000" max="1000" start="0.0"/>
    <Boolean name="start_in_hover" valueReference="49" description="true: initial thrusts m g / 4; false: T1_0..T4_0" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Float64 name="T1_0" valueReference="50" description="initial thrust of rotor 1 (when start_in_hover = false)" causality="parameter" variability="fixed" initial="exact" declaredType="Force" min="-1000000" max="1000000" start="3.4335"/>
    <Float64 name="T2_0" valueReference="51" description="initial thrust of rotor 2 (when start_in_hover = false)" causality="parameter" variability="fixed" initial="exact" declaredType="Force" min="-1000000" max="1000000" start="3.4335"/>
    <Float64 name="T3_0" valueReference="52" description="initial thrust of rotor 3 (when start_in_hover = false)" causality="parameter" variability="fixed" initial="exact" declaredType="Force" min="-1000000" max="1000000" start="3.4335"/>
    <Float64 name="T4_0" valueReference="53" description="initial thrust of rotor 4 (when start_in_hover = false)" causality="parameter" variability="fixed" initial="exact" declaredType="Force" min="-1000000" max="1000000" start="3.4335"/>
    <Float64 name="max_substep" valueReference="54" description="longest RK4 sub-step" causality="parameter" variability="fixed" initial="exact" declaredType="Time" min="1e-09" max="1" start="0.0005"/>
    <Int32 name="noise_seed" valueReference="55" description="seed of the measurement noise" causality="parameter" variability="fixed" initial="exact" start="0"/>
    <Float64 name="noise_position_std" valueReference="56" description="standard deviation of the position measurement noise" causality="parameter" variability="fixed" initial="exact" declaredType="Length" min="0" max="10" start="0.0"/>
    <Float64 name="noise_velocity_std" valueReference="57" description="standard deviation of the velocity measurement noise" causality="parameter" variability="fixed" initial="exact" declaredType="Velocity" min="0" max="10" start="0.0"/>
    <Float64 name="noise_angle_std" valueReference="58" description="standard deviation of the angle measurement noise" causality="parameter" variability="fixed" initial="exact" declaredType="Angle" min="0" max="1" start="0.0"/>
    <Float64 name="noise_rate_std" valueReference="59" description="standard deviation of the rate measurement noise" causality="parameter" variability="fixed" initial="exact" declaredType="AngularVelocity" min="0" max="10" start="0.0"/>
    <Float64 name="wind_x" valueReference="60" description="air velocity along x (world frame); the translational drag acts on the airspeed (v - wind)" causality="input" variability="continuous" declaredType="Velocity" min="-1000" max="1000" start="0.0"/>
    <Float64 name="wind_y" valueReference="61" description="air velocity along y (world frame); the translational drag acts on the airspeed (v - wind)" causality="input" variability="continuous" declaredType="Velocity" min="-1000" max="1000" start="0.0"/>
    <Float64 name="wind_z" valueReference="62" description="air velocity along z (world frame); the translational drag acts on the airspeed (v - wind)" causality="input" variability="continuous" declaredType="Velocity" min="-1000" max="1000" start="0.0"/>
    <Float64 name="command_delay" valueReference="63" description="each PWM command acts this long after it is given (link, flight stack, ESCs), from the first communication step that starts then; hover until the first arrives (0: at once)" causality="parameter" variability="fixed" initial="exact" declaredType="Time" min="0" max="1" start="0.0"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="5" dependencies=""/>
    <Output valueReference="6" dependencies=""/>
    <Output valueReference="7" dependencies=""/>
    <Output valueReference="8" dependencies=""/>
    <Output valueReference="9" dependencies=""/>
    <Output valueReference="10" dependencies=""/>
    <Output valueReference="11" dependencies=""/>
    <Output valueReference="12" dependencies=""/>
    <Output valueReference="13" dependencies=""/>
    <Output valueReference="14" dependencies=""/>
    <Output valueReference="15" dependencies=""/>
    <Output valueReference="16" dependencies=""/>
    <Output valueReference="17" dependencies=""/>
    <Output valueReference="18" dependencies=""/>
    <Output valueReference="19" dependencies=""/>
    <Output valueReference="20" dependencies=""/>
    <InitialUnknown valueReference="5" dependencies="37 55 56 57 58 59" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="6" dependencies="38 55 56 57 58 59" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="7" dependencies="39 55 56 57 58 59" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="8" dependencies="40 55 56 57 58 59" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="9" dependencies="41 55 56 57 58 59" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="10" dependencies="42 55 56 57 58 59" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="11" dependencies="43 55 56 57 58 59" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="12" dependencies="44 55 56 57 58 59" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="13" dependencies="45 55 56 57 58 59" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="14" dependencies="46 55 56 57 58 59" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="15" dependencies="47 55 56 57 58 59" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="16" dependencies="48 55 56 57 58 59" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="17" dependencies="28 29 49 50" dependenciesKind="dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="18" dependencies="28 29 49 51" dependenciesKind="dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="19" dependencies="28 29 49 52" dependenciesKind="dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="20" dependencies="28 29 49 53" dependenciesKind="dependent dependent dependent dependent"/>
  </ModelStructure>
</fmiModelDescription>
