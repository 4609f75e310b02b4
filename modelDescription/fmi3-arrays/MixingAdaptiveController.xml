<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="MixingAdaptiveController" instantiationToken="{d577c276-c578-50af-8540-e098c7d6b95f}"
  description="Mixing adaptive controller for the Quanser Qball-X4 quadrotor (Büyükkabasakal et al., ECC 2015): seven LQR candidate pitch/roll controllers blended by bump functions of a least-squares estimate of 1/J, fixed LQR altitude and yaw loops, an outer position loop, PWM outputs u1..u4 (eq. 5). Sample-and-hold on the grid startTime + k*sample_period: a communication step runs every sample inside it on the inputs held at its start. trajectory = 1 flies the paper's square."
  author="The mixing-adaptive contributors" version="0.1.0"
  copyright="Copyright The mixing-adaptive contributors" license="MIT OR Apache-2.0"
  generationTool="mixing-adaptive 0.1.0"
  variableNamingConvention="flat">
  <CoSimulation modelIdentifier="MixingAdaptiveController" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" hasEventMode="false" providesIntermediateUpdate="false" canReturnEarlyAfterIntermediateUpdate="false" providesEvaluateDiscreteStates="false"/>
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
    <Unit name="1/kg.m2"><BaseUnit kg="-1" m="-2"/></Unit>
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
    <Float64Type name="InverseMomentOfInertia" quantity="InverseMomentOfInertia" unit="1/kg.m2"/>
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
    <Float64 name="x" valueReference="1" description="measured x position (world, z up)" causality="input" variability="continuous" declaredType="Length" min="-10000" max="10000" start="-0.5"/>
    <Float64 name="y" valueReference="2" description="measured y position" causality="input" variability="continuous" declaredType="Length" min="-10000" max="10000" start="-0.5"/>
    <Float64 name="z" valueReference="3" description="measured altitude" causality="input" variability="continuous" declaredType="Length" min="-10000" max="10000" start="0.45"/>
    <Float64 name="vx" valueReference="4" description="measured x velocity" causality="input" variability="continuous" declaredType="Velocity" min="-1000" max="1000" start="0.0"/>
    <Float64 name="vy" valueReference="5" description="measured y velocity" causality="input" variability="continuous" declaredType="Velocity" min="-1000" max="1000" start="0.0"/>
    <Float64 name="vz" valueReference="6" description="measured z velocity" causality="input" variability="continuous" declaredType="Velocity" min="-1000" max="1000" start="0.0"/>
    <Float64 name="theta" valueReference="7" description="measured pitch angle" causality="input" variability="continuous" declaredType="Angle" min="-1000" max="1000" start="0.0"/>
    <Float64 name="phi" valueReference="8" description="measured roll angle" causality="input" variability="continuous" declaredType="Angle" min="-1000" max="1000" start="0.0"/>
    <Float64 name="psi" valueReference="9" description="measured yaw angle" causality="input" variability="continuous" declaredType="Angle" min="-1000" max="1000" start="0.0"/>
    <Float64 name="theta_dot" valueReference="10" description="measured pitch rate" causality="input" variability="continuous" declaredType="AngularVelocity" min="-1000" max="1000" start="0.0"/>
    <Float64 name="phi_dot" valueReference="11" description="measured roll rate" causality="input" variability="continuous" declaredType="AngularVelocity" min="-1000" max="1000" start="0.0"/>
    <Float64 name="psi_dot" valueReference="12" description="measured yaw rate" causality="input" variability="continuous" declaredType="AngularVelocity" min="-1000" max="1000" start="0.0"/>
    <Float64 name="x_ref" valueReference="13" description="x position reference (used when trajectory = 0)" causality="input" variability="continuous" declaredType="Length" min="-10000" max="10000" start="-0.5"/>
    <Float64 name="y_ref" valueReference="14" description="y position reference (used when trajectory = 0)" causality="input" variability="continuous" declaredType="Length" min="-10000" max="10000" start="-0.5"/>
    <Float64 name="z_ref" valueReference="15" description="altitude reference (used when trajectory = 0)" causality="input" variability="continuous" declaredType="Length" min="-10000" max="10000" start="0.45"/>
    <Float64 name="psi_ref" valueReference="16" description="yaw reference (used when trajectory = 0)" causality="input" variability="continuous" declaredType="Angle" min="-1000" max="1000" start="0.0"/>
    <Float64 name="vx_ref" valueReference="17" description="x velocity feed-forward (used when trajectory = 0)" causality="input" variability="continuous" declaredType="Velocity" min="-1000" max="1000" start="0.0"/>
    <Float64 name="vy_ref" valueReference="18" description="y velocity feed-forward (used when trajectory = 0)" causality="input" variability="continuous" declaredType="Velocity" min="-1000" max="1000" start="0.0"/>
    <Float64 name="ax_ref" valueReference="19" description="x acceleration feed-forward (used when trajectory = 0)" causality="input" variability="continuous" declaredType="Acceleration" min="-1000" max="1000" start="0.0"/>
    <Float64 name="ay_ref" valueReference="20" description="y acceleration feed-forward (used when trajectory = 0)" causality="input" variability="continuous" declaredType="Acceleration" min="-1000" max="1000" start="0.0"/>
    <Float64 name="u1" valueReference="21" description="PWM command of rotor 1 (eq. 5, saturated)" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="u2" valueReference="22" description="PWM command of rotor 2 (eq. 5, saturated)" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="u3" valueReference="23" description="PWM command of rotor 3 (eq. 5, saturated)" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="u4" valueReference="24" description="PWM command of rotor 4 (eq. 5, saturated)" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="alpha_hat_pitch" valueReference="25" description="estimate of 1/Jx" causality="output" variability="discrete" initial="calculated" declaredType="InverseMomentOfInertia"/>
    <Float64 name="alpha_hat_roll" valueReference="26" description="estimate of 1/Jy" causality="output" variability="discrete" initial="calculated" declaredType="InverseMomentOfInertia"/>
    <Float64 name="theta_ref" valueReference="27" description="pitch reference from the outer loop" causality="output" variability="discrete" initial="calculated" declaredType="Angle"/>
    <Float64 name="phi_ref" valueReference="28" description="roll reference from the outer loop" causality="output" variability="discrete" initial="calculated" declaredType="Angle"/>
    <Float64 name="u_theta" valueReference="29" description="virtual pitch input" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="u_phi" valueReference="30" description="virtual roll input" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="u_z" valueReference="31" description="virtual altitude input" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="u_psi" valueReference="32" description="virtual yaw input" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="x_ref_active" valueReference="33" description="x reference in force" causality="output" variability="discrete" initial="calculated" declaredType="Length"/>
    <Float64 name="y_ref_active" valueReference="34" description="y reference in force" causality="output" variability="discrete" initial="calculated" declaredType="Length"/>
    <Float64 name="z_ref_active" valueReference="35" description="altitude reference in force" causality="output" variability="discrete" initial="calculated" declaredType="Length"/>
    <Float64 name="psi_ref_active" valueReference="36" description="yaw reference in force" causality="output" variability="discrete" initial="calculated" declaredType="Angle"/>
    <Float64 name="beta_pitch" valueReference="37" description="mixing weight of candidate 1..7, pitch" causality="output" variability="discrete" initial="calculated">
      <Dimension start="7"/>
    </Float64>
    <Float64 name="beta_roll" valueReference="44" description="mixing weight of candidate 1..7, roll" causality="output" variability="discrete" initial="calculated">
      <Dimension start="7"/>
    </Float64>
    <Boolean name="saturated" valueReference="51" description="a PWM command hit its limit at the last sample" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="sample_period" valueReference="52" description="controller sample period Ts (communication steps are split into samples on this grid)" causality="parameter" variability="fixed" initial="exact" declaredType="Time" min="1e-05" max="0.1" start="0.0005"/>
    <Float64 name="Jx" valueReference="53" description="nominal pitch inertia (controller design value)" causality="parameter" variability="fixed" initial="exact" declaredType="MomentOfInertia" min="1e-06" max="100" start="0.03"/>
    <Float64 name="Jy" valueReference="54" description="nominal roll inertia (controller design value)" causality="parameter" variability="fixed" initial="exact" declaredType="MomentOfInertia" min="1e-06" max="100" start="0.03"/>
    <Float64 name="Jz" valueReference="55" description="nominal yaw inertia (controller design value)" causality="parameter" variability="fixed" initial="exact" declaredType="MomentOfInertia" min="1e-06" max="100" start="0.04"/>
    <Float64 name="K" valueReference="56" description="actuator gain (N per unit PWM) (controller design value)" causality="parameter" variability="fixed" initial="exact" declaredType="Force" min="0.001" max="100000" start="120.0"/>
    <Float64 name="K_psi" valueReference="57" description="thrust-to-moment gain (controller design value)" causality="parameter" variability="fixed" initial="exact" min="0.0001" max="100" start="4.0"/>
    <Float64 name="w" valueReference="58" description="actuator bandwidth (controller design value)" causality="parameter" variability="fixed" initial="exact" declaredType="AngularVelocity" min="0.01" max="10000" start="15.0"/>
    <Float64 name="l" valueReference="59" description="arm length (controller design value)" causality="parameter" variability="fixed" initial="exact" declaredType="Length" min="0.001" max="10" start="0.2"/>
    <Float64 name="m" valueReference="60" description="mass (controller design value)" causality="parameter" variability="fixed" initial="exact" declaredType="Mass" min="0.001" max="10000" start="1.4"/>
    <Float64 name="g" valueReference="61" description="gravity (controller design value)" causality="parameter" variability="fixed" initial="exact" declaredType="Acceleration" min="0.1" max="100" start="9.81"/>
    <Float64 name="Omega_min" valueReference="62" description="lower bound of subset 1..7 of 1/J" causality="parameter" variability="fixed" initial="exact" declaredType="InverseMomentOfInertia" min="0" max="1000000" start="0.0 7.0 14.0 21.0 28.0 35.0 42.0">
      <Dimension start="7"/>
    </Float64>
    <Float64 name="Omega_max" valueReference="63" description="upper bound of subset 1..7 of 1/J" causality="parameter" variability="fixed" initial="exact" declaredType="InverseMomentOfInertia" min="0" max="1000000" start="10.0 17.0 24.0 31.0 38.0 45.0 50.0">
      <Dimension start="7"/>
    </Float64>
    <Int32 name="candidate_design" valueReference="76" description="0: candidate gains from the k_* parameters (Table I); 1: LQR at each subset centre with candidate_q, candidate_r" causality="parameter" variability="fixed" initial="exact" min="0" max="1" start="0"/>
    <Float64 name="k_int" valueReference="77" description="candidate 1..7 gain on the integral state (Table I, state order)" causality="parameter" variability="fixed" initial="exact" min="-1000000" max="1000000" start="0.0183 0.0183 0.0183 0.0183 0.0183 0.0183 0.0183">
      <Dimension start="7"/>
    </Float64>
    <Float64 name="k_err" valueReference="78" description="candidate 1..7 gain on the error state (Table I, state order)" causality="parameter" variability="fixed" initial="exact" min="-1000000" max="1000000" start="0.0644 0.0636 0.0626 0.062 0.0616 0.0613 0.0611">
      <Dimension start="7"/>
    </Float64>
    <Float64 name="k_rate" valueReference="79" description="candidate 1..7 gain on the rate state (Table I, state order)" causality="parameter" variability="fixed" initial="exact" min="-1000000" max="1000000" start="0.0221 0.0194 0.0162 0.0141 0.0127 0.0117 0.011">
      <Dimension start="7"/>
    </Float64>
    <Float64 name="k_v" valueReference="80" description="candidate 1..7 gain on the actuator state state (Table I, state order)" causality="parameter" variability="fixed" initial="exact" min="-1000000" max="1000000" start="0.7547 0.8188 0.9235 1.02 1.1 1.17 1.24">
      <Dimension start="7"/>
    </Float64>
    <Float64 name="candidate_q" valueReference="105" description="LQR state weight 1..4 for synthesised candidates" causality="parameter" variability="fixed" initial="exact" min="0" max="1000000000000" start="1.0 10.0 0.0 2200.0">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="candidate_r" valueReference="109" description="LQR input weight for synthesised candidates" causality="parameter" variability="fixed" initial="exact" min="1e-06" max="1000000000000" start="3000.0"/>
    <Float64 name="lambda" valueReference="110" description="pole of the estimator filter 1/(s+lambda)" causality="parameter" variability="fixed" initial="exact" declaredType="Frequency" min="0.001" max="10000" start="15.0"/>
    <Float64 name="p0" valueReference="111" description="initial least-squares covariance" causality="parameter" variability="fixed" initial="exact" min="1e-06" max="1000000000000000" start="1000000000.0"/>
    <Float64 name="alpha_hat0" valueReference="112" description="initial estimate of 1/J" causality="parameter" variability="fixed" initial="exact" declaredType="InverseMomentOfInertia" min="0" max="1000000" start="25.0"/>
    <Float64 name="forgetting" valueReference="113" description="forgetting factor beta of eq. 23" causality="parameter" variability="fixed" initial="exact" declaredType="Frequency" min="0" max="100" start="0.0"/>
    <Float64 name="alpha_min" valueReference="114" description="lower projection bound of 1/J" causality="parameter" variability="fixed" initial="exact" declaredType="InverseMomentOfInertia" min="0" max="1000000" start="0.0"/>
    <Float64 name="alpha_max" valueReference="115" description="upper projection bound of 1/J" causality="parameter" variability="fixed" initial="exact" declaredType="InverseMomentOfInertia" min="0" max="1000000" start="50.0"/>
    <Float64 name="altitude_q" valueReference="116" description="altitude LQR state weight 1..4" causality="parameter" variability="fixed" initial="exact" min="0" max="1000000000000" start="180.0 0.0 25000.0 40.0">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="altitude_r" valueReference="120" description="altitude LQR input weight" causality="parameter" variability="fixed" initial="exact" min="1e-06" max="1000000000000" start="12000.0"/>
    <Float64 name="yaw_q" valueReference="121" description="yaw LQR state weight 1..4" causality="parameter" variability="fixed" initial="exact" min="0" max="1000000000000" start="400.0 0.0 15000.0 40.0">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="yaw_r" valueReference="125" description="yaw LQR input weight" causality="parameter" variability="fixed" initial="exact" min="1e-06" max="1000000000000" start="2000.0"/>
    <Float64 name="kp" valueReference="126" description="outer loop position gain" causality="parameter" variability="fixed" initial="exact" min="0" max="1000" start="1.44"/>
    <Float64 name="kd" valueReference="127" description="outer loop velocity gain" causality="parameter" variability="fixed" initial="exact" declaredType="Frequency" min="0" max="1000" start="2.04"/>
    <Float64 name="angle_limit" valueReference="128" description="limit on the pitch and roll references" causality="parameter" variability="fixed" initial="exact" declaredType="Angle" min="0.001" max="1.5" start="0.2"/>
    <Float64 name="pwm_min" valueReference="129" description="lower PWM limit" causality="parameter" variability="fixed" initial="exact" min="-1000" max="1000" start="0.0"/>
    <Float64 name="pwm_max" valueReference="130" description="upper PWM limit" causality="parameter" variability="fixed" initial="exact" min="-1000" max="1000" start="1.0"/>
    <Boolean name="adaptive" valueReference="131" description="true: mixing adaptive; false: fixed candidate fixed_candidate" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Int32 name="fixed_candidate" valueReference="132" description="candidate used when adaptive = false (1-based)" causality="parameter" variability="fixed" initial="exact" min="1" max="7" start="5"/>
    <Int32 name="trajectory" valueReference="133" description="0: follow the reference inputs; 1: built-in paper square" causality="parameter" variability="fixed" initial="exact" min="0" max="1" start="0"/>
    <Float64 name="square_x0" valueReference="134" description="first corner x of the square" causality="parameter" variability="fixed" initial="exact" declaredType="Length" min="-10000" max="10000" start="-0.5"/>
    <Float64 name="square_y0" valueReference="135" description="first corner y of the square" causality="parameter" variability="fixed" initial="exact" declaredType="Length" min="-10000" max="10000" start="-0.5"/>
    <Float64 name="square_side" valueReference="136" description="side of the square" causality="parameter" variability="fixed" initial="exact" declaredType="Length" min="-10000" max="10000" start="1.0"/>
    <Float64 name="square_altitude" valueReference="137" description="altitude reference of the square" causality="parameter" variability="fixed" initial="exact" declaredType="Length" min="-10000" max="10000" start="0.45"/>
    <Float64 name="square_yaw" valueReference="138" description="yaw reference of the square" causality="parameter" variability="fixed" initial="exact" declaredType="Angle" min="-1000" max="1000" start="0.0"/>
    <Float64 name="leg_start" valueReference="139" description="start time of leg 1..4" causality="parameter" variability="fixed" initial="exact" declaredType="Time" min="0" max="1000000" start="5.0 27.0 49.0 71.0">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="leg_duration" valueReference="143" description="duration of each minimum-jerk leg" causality="parameter" variability="fixed" initial="exact" declaredType="Time" min="0.01" max="1000000" start="5.0"/>
    <Int32 name="design" valueReference="144" description="0 (paper): the paper's continuous-time gains run sampled at sample_period, refused where a sampled loop is unstable or barely stable (Ts > ~1 ms); 1 (discrete): every fixed loop and candidate by discrete LQR on its axis sampled at sample_period" causality="parameter" variability="fixed" initial="exact" min="0" max="1" start="0"/>
    <Float64 name="command_delay" valueReference="145" description="time from the measurement a command answers to the command acting on the plant (link, flight stack, ESCs); every loop is designed for it in whole samples, rounded up (0: none)" causality="parameter" variability="fixed" initial="exact" declaredType="Time" min="0" max="1" start="0.0"/>
    <Int32 name="estimator" valueReference="146" description="0: the paper's least squares (eqs. 21-23); 1: instrumental variables, unbiased under sensor noise (instruments from a noise-free model loop on the reference, which must not depend on the measurements)" causality="parameter" variability="fixed" initial="exact" min="0" max="1" start="0"/>
    <Float64 name="delay_margin" valueReference="147" description="the longest command delay, s (whole samples of sample_period), at which every loop of the design is stable, for every delay from none up to it: a host that measures its command delay fails safe beyond it" causality="calculatedParameter" variability="fixed" initial="calculated" declaredType="Time"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="21" dependencies=""/>
    <Output valueReference="22" dependencies=""/>
    <Output valueReference="23" dependencies=""/>
    <Output valueReference="24" dependencies=""/>
    <Output valueReference="25" dependencies=""/>
    <Output valueReference="26" dependencies=""/>
    <Output valueReference="27" dependencies=""/>
    <Output valueReference="28" dependencies=""/>
    <Output valueReference="29" dependencies=""/>
    <Output valueReference="30" dependencies=""/>
    <Output valueReference="31" dependencies=""/>
    <Output valueReference="32" dependencies=""/>
    <Output valueReference="33" dependencies=""/>
    <Output valueReference="34" dependencies=""/>
    <Output valueReference="35" dependencies=""/>
    <Output valueReference="36" dependencies=""/>
    <Output valueReference="37" dependencies=""/>
    <Output valueReference="44" dependencies=""/>
    <Output valueReference="51" dependencies=""/>
    <InitialUnknown valueReference="21" dependencies="56 60 61" dependenciesKind="dependent dependent dependent"/>
    <InitialUnknown valueReference="22" dependencies="56 60 61" dependenciesKind="dependent dependent dependent"/>
    <InitialUnknown valueReference="23" dependencies="56 60 61" dependenciesKind="dependent dependent dependent"/>
    <InitialUnknown valueReference="24" dependencies="56 60 61" dependenciesKind="dependent dependent dependent"/>
    <InitialUnknown valueReference="25" dependencies="112" dependenciesKind="dependent"/>
    <InitialUnknown valueReference="26" dependencies="112" dependenciesKind="dependent"/>
    <InitialUnknown valueReference="27" dependencies="" dependenciesKind=""/>
    <InitialUnknown valueReference="28" dependencies="" dependenciesKind=""/>
    <InitialUnknown valueReference="29" dependencies="" dependenciesKind=""/>
    <InitialUnknown valueReference="30" dependencies="" dependenciesKind=""/>
    <InitialUnknown valueReference="31" dependencies="56 60 61" dependenciesKind="dependent dependent dependent"/>
    <InitialUnknown valueReference="32" dependencies="" dependenciesKind=""/>
    <InitialUnknown valueReference="33" dependencies="13 133 134 136 139 143" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="34" dependencies="14 133 135 136 139 143" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="35" dependencies="15 133 137" dependenciesKind="dependent dependent dependent"/>
    <InitialUnknown valueReference="36" dependencies="16 133 138" dependenciesKind="dependent dependent dependent"/>
    <InitialUnknown valueReference="37" dependencies="62 63 112 131 132" dependenciesKind="dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="44" dependencies="62 63 112 131 132" dependenciesKind="dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="51" dependencies="" dependenciesKind=""/>
    <InitialUnknown valueReference="147"/>
  </ModelStructure>
</fmiModelDescription>
