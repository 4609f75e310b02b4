<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="MixingAdaptiveController" guid="{d577c276-c578-50af-8540-e098c7d6b95f}"
  description="Mixing adaptive controller for the Quanser Qball-X4 quadrotor (Büyükkabasakal et al., ECC 2015): seven LQR candidate pitch/roll controllers blended by bump functions of a least-squares estimate of 1/J, fixed LQR altitude and yaw loops, an outer position loop, PWM outputs u1..u4 (eq. 5). Sample-and-hold on the grid startTime + k*sample_period: a communication step runs every sample inside it on the inputs held at its start. trajectory = 1 flies the paper's square."
  author="The mixing-adaptive contributors" version="0.1.0"
  copyright="Copyright The mixing-adaptive contributors" license="MIT OR Apache-2.0"
  generationTool="mixing-adaptive 0.1.0"
  variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="MixingAdaptiveController" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" canNotUseMemoryManagementFunctions="true" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canInterpolateInputs="false" providesDirectionalDerivative="false"/>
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
    <!-- 1 --><ScalarVariable name="x" valueReference="1" description="measured x position (world, z up)" causality="input" variability="continuous">
      <Real min="-10000" max="10000" unit="m" start="-0.5"/>
    </ScalarVariable>
    <!-- 2 --><ScalarVariable name="y" valueReference="2" description="measured y position" causality="input" variability="continuous">
      <Real min="-10000" max="10000" unit="m" start="-0.5"/>
    </ScalarVariable>
    <!-- 3 --><ScalarVariable name="z" valueReference="3" description="measured altitude" causality="input" variability="continuous">
      <Real min="-10000" max="10000" unit="m" start="0.45"/>
    </ScalarVariable>
    <!-- 4 --><ScalarVariable name="vx" valueReference="4" description="measured x velocity" causality="input" variability="continuous">
      <Real min="-1000" max="1000" unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 5 --><ScalarVariable name="vy" valueReference="5" description="measured y velocity" causality="input" variability="continuous">
      <Real min="-1000" max="1000" unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 6 --><ScalarVariable name="vz" valueReference="6" description="measured z velocity" causality="input" variability="continuous">
      <Real min="-1000" max="1000" unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 7 --><ScalarVariable name="theta" valueReference="7" description="measured pitch angle" causality="input" variability="continuous">
      <Real min="-1000" max="1000" unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 8 --><ScalarVariable name="phi" valueReference="8" description="measured roll angle" causality="input" variability="continuous">
      <Real min="-1000" max="1000" unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 9 --><ScalarVariable name="psi" valueReference="9" description="measured yaw angle" causality="input" variability="continuous">
      <Real min="-1000" max="1000" unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 10 --><ScalarVariable name="theta_dot" valueReference="10" description="measured pitch rate" causality="input" variability="continuous">
      <Real min="-1000" max="1000" unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 11 --><ScalarVariable name="phi_dot" valueReference="11" description="measured roll rate" causality="input" variability="continuous">
      <Real min="-1000" max="1000" unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 12 --><ScalarVariable name="psi_dot" valueReference="12" description="measured yaw rate" causality="input" variability="continuous">
      <Real min="-1000" max="1000" unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 13 --><ScalarVariable name="x_ref" valueReference="13" description="x position reference (used when trajectory = 0)" causality="input" variability="continuous">
      <Real min="-10000" max="10000" unit="m" start="-0.5"/>
    </ScalarVariable>
    <!-- 14 --><ScalarVariable name="y_ref" valueReference="14" description="y position reference (used when trajectory = 0)" causality="input" variability="continuous">
      <Real min="-10000" max="10000" unit="m" start="-0.5"/>
    </ScalarVariable>
    <!-- 15 --><ScalarVariable name="z_ref" valueReference="15" description="altitude reference (used when trajectory = 0)" causality="input" variability="continuous">
      <Real min="-10000" max="10000" unit="m" start="0.45"/>
    </ScalarVariable>
    <!-- 16 --><ScalarVariable name="psi_ref" valueReference="16" description="yaw reference (used when trajectory = 0)" causality="input" variability="continuous">
      <Real min="-1000" max="1000" unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 17 --><ScalarVariable name="vx_ref" valueReference="17" description="x velocity feed-forward (used when trajectory = 0)" causality="input" variability="continuous">
      <Real min="-1000" max="1000" unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 18 --><ScalarVariable name="vy_ref" valueReference="18" description="y velocity feed-forward (used when trajectory = 0)" causality="input" variability="continuous">
      <Real min="-1000" max="1000" unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 19 --><ScalarVariable name="ax_ref" valueReference="19" description="x acceleration feed-forward (used when trajectory = 0)" causality="input" variability="continuous">
      <Real min="-1000" max="1000" unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <!-- 20 --><ScalarVariable name="ay_ref" valueReference="20" description="y acceleration feed-forward (used when trajectory = 0)" causality="input" variability="continuous">
      <Real min="-1000" max="1000" unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <!-- 21 --><ScalarVariable name="u1" valueReference="21" description="PWM command of rotor 1 (eq. 5, saturated)" causality="output" variability="discrete" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 22 --><ScalarVariable name="u2" valueReference="22" description="PWM command of rotor 2 (eq. 5, saturated)" causality="output" variability="discrete" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 23 --><ScalarVariable name="u3" valueReference="23" description="PWM command of rotor 3 (eq. 5, saturated)" causality="output" variability="discrete" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 24 --><ScalarVariable name="u4" valueReference="24" description="PWM command of rotor 4 (eq. 5, saturated)" causality="output" variability="discrete" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 25 --><ScalarVariable name="alpha_hat_pitch" valueReference="25" description="estimate of 1/Jx" causality="output" variability="discrete" initial="calculated">
      <Real unit="1/kg.m2"/>
    </ScalarVariable>
    <!-- 26 --><ScalarVariable name="alpha_hat_roll" valueReference="26" description="estimate of 1/Jy" causality="output" variability="discrete" initial="calculated">
      <Real unit="1/kg.m2"/>
    </ScalarVariable>
    <!-- 27 --><ScalarVariable name="theta_ref" valueReference="27" description="pitch reference from the outer loop" causality="output" variability="discrete" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 28 --><ScalarVariable name="phi_ref" valueReference="28" description="roll reference from the outer loop" causality="output" variability="discrete" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 29 --><ScalarVariable name="u_theta" valueReference="29" description="virtual pitch input" causality="output" variability="discrete" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 30 --><ScalarVariable name="u_phi" valueReference="30" description="virtual roll input" causality="output" variability="discrete" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 31 --><ScalarVariable name="u_z" valueReference="31" description="virtual altitude input" causality="output" variability="discrete" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 32 --><ScalarVariable name="u_psi" valueReference="32" description="virtual yaw input" causality="output" variability="discrete" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 33 --><ScalarVariable name="x_ref_active" valueReference="33" description="x reference in force" causality="output" variability="discrete" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 34 --><ScalarVariable name="y_ref_active" valueReference="34" description="y reference in force" causality="output" variability="discrete" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 35 --><ScalarVariable name="z_ref_active" valueReference="35" description="altitude reference in force" causality="output" variability="discrete" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 36 --><ScalarVariable name="psi_ref_active" valueReference="36" description="yaw reference in force" causality="output" variability="discrete" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 37 --><ScalarVariable name="beta_pitch[1]" valueReference="37" description="mixing weight of candidate 1, pitch" causality="output" variability="discrete" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 38 --><ScalarVariable name="beta_pitch[2]" valueReference="38" description="mixing weight of candidate 2, pitch" causality="output" variability="discrete" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 39 --><ScalarVariable name="beta_pitch[3]" valueReference="39" description="mixing weight of candidate 3, pitch" causality="output" variability="discrete" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 40 --><ScalarVariable name="beta_pitch[4]" valueReference="40" description="mixing weight of candidate 4, pitch" causality="output" variability="discrete" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 41 --><ScalarVariable name="beta_pitch[5]" valueReference="41" description="mixing weight of candidate 5, pitch" causality="output" variability="discrete" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 42 --><ScalarVariable name="beta_pitch[6]" valueReference="42" description="mixing weight of candidate 6, pitch" causality="output" variability="discrete" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 43 --><ScalarVariable name="beta_pitch[7]" valueReference="43" description="mixing weight of candidate 7, pitch" causality="output" variability="discrete" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 44 --><ScalarVariable name="beta_roll[1]" valueReference="44" description="mixing weight of candidate 1, roll" causality="output" variability="discrete" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 45 --><ScalarVariable name="beta_roll[2]" valueReference="45" description="mixing weight of candidate 2, roll" causality="output" variability="discrete" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 46 --><ScalarVariable name="beta_roll[3]" valueReference="46" description="mixing weight of candidate 3, roll" causality="output" variability="discrete" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 47 --><ScalarVariable name="beta_roll[4]" valueReference="47" description="mixing weight of candidate 4, roll" causality="output" variability="discrete" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 48 --><ScalarVariable name="beta_roll[5]" valueReference="48" description="mixing weight of candidate 5, roll" causality="output" variability="discrete" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 49 --><ScalarVariable name="beta_roll[6]" valueReference="49" description="mixing weight of candidate 6, roll" causality="output" variability="discrete" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 50 --><ScalarVariable name="beta_roll[7]" valueReference="50" description="mixing weight of candidate 7, roll" causality="output" variability="discrete" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- 51 --><ScalarVariable name="saturated" valueReference="51" description="a PWM command hit its limit at the last sample" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- 52 --><ScalarVariable name="sample_period" valueReference="52" description="controller sample period Ts (communication steps are split into samples on this grid)" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-05" max="0.1" unit="s" start="0.0005"/>
    </ScalarVariable>
    <!-- 53 --><ScalarVariable name="Jx" valueReference="53" description="nominal pitch inertia (controller design value)" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-06" max="100" unit="kg.m2" start="0.03"/>
    </ScalarVariable>
    <!-- 54 --><ScalarVariable name="Jy" valueReference="54" description="nominal roll inertia (controller design value)" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-06" max="100" unit="kg.m2" start="0.03"/>
    </ScalarVariable>
    <!-- 55 --><ScalarVariable name="Jz" valueReference="55" description="nominal yaw inertia (controller design value)" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-06" max="100" unit="kg.m2" start="0.04"/>
    </ScalarVariable>
    <!-- 56 --><ScalarVariable name="K" valueReference="56" description="actuator gain (N per unit PWM) (controller design value)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.001" max="100000" unit="N" start="120.0"/>
    </ScalarVariable>
    <!-- 57 --><ScalarVariable name="K_psi" valueReference="57" description="thrust-to-moment gain (controller design value)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0001" max="100" start="4.0"/>
    </ScalarVariable>
    <!-- 58 --><ScalarVariable name="w" valueReference="58" description="actuator bandwidth (controller design value)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.01" max="10000" unit="rad/s" start="15.0"/>
    </ScalarVariable>
    <!-- 59 --><ScalarVariable name="l" valueReference="59" description="arm length (controller design value)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.001" max="10" unit="m" start="0.2"/>
    </ScalarVariable>
    <!-- 60 --><ScalarVariable name="m" valueReference="60" description="mass (controller design value)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.001" max="10000" unit="kg" start="1.4"/>
    </ScalarVariable>
    <!-- 61 --><ScalarVariable name="g" valueReference="61" description="gravity (controller design value)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.1" max="100" unit="m/s2" start="9.81"/>
    </ScalarVariable>
    <!-- 62 --><ScalarVariable name="Omega_min[1]" valueReference="62" description="lower bound of subset 1 of 1/J" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000000" unit="1/kg.m2" start="0.0"/>
    </ScalarVariable>
    <!-- 63 --><ScalarVariable name="Omega_max[1]" valueReference="63" description="upper bound of subset 1 of 1/J" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000000" unit="1/kg.m2" start="10.0"/>
    </ScalarVariable>
    <!-- 64 --><ScalarVariable name="Omega_min[2]" valueReference="64" description="lower bound of subset 2 of 1/J" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000000" unit="1/kg.m2" start="7.0"/>
    </ScalarVariable>
    <!-- 65 --><ScalarVariable name="Omega_max[2]" valueReference="65" description="upper bound of subset 2 of 1/J" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000000" unit="1/kg.m2" start="17.0"/>
    </ScalarVariable>
    <!-- 66 --><ScalarVariable name="Omega_min[3]" valueReference="66" description="lower bound of subset 3 of 1/J" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000000" unit="1/kg.m2" start="14.0"/>
    </ScalarVariable>
    <!-- 67 --><ScalarVariable name="Omega_max[3]" valueReference="67" description="upper bound of subset 3 of 1/J" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000000" unit="1/kg.m2" start="24.0"/>
    </ScalarVariable>
    <!-- 68 --><ScalarVariable name="Omega_min[4]" valueReference="68" description="lower bound of subset 4 of 1/J" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000000" unit="1/kg.m2" start="21.0"/>
    </ScalarVariable>
    <!-- 69 --><ScalarVariable name="Omega_max[4]" valueReference="69" description="upper bound of subset 4 of 1/J" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000000" unit="1/kg.m2" start="31.0"/>
    </ScalarVariable>
    <!-- 70 --><ScalarVariable name="Omega_min[5]" valueReference="70" description="lower bound of subset 5 of 1/J" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000000" unit="1/kg.m2" start="28.0"/>
    </ScalarVariable>
    <!-- 71 --><ScalarVariable name="Omega_max[5]" valueReference="71" description="upper bound of subset 5 of 1/J" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000000" unit="1/kg.m2" start="38.0"/>
    </ScalarVariable>
    <!-- 72 --><ScalarVariable name="Omega_min[6]" valueReference="72" description="lower bound of subset 6 of 1/J" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000000" unit="1/kg.m2" start="35.0"/>
    </ScalarVariable>
    <!-- 73 --><ScalarVariable name="Omega_max[6]" valueReference="73" description="upper bound of subset 6 of 1/J" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000000" unit="1/kg.m2" start="45.0"/>
    </ScalarVariable>
    <!-- 74 --><ScalarVariable name="Omega_min[7]" valueReference="74" description="lower bound of subset 7 of 1/J" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000000" unit="1/kg.m2" start="42.0"/>
    </ScalarVariable>
    <!-- 75 --><ScalarVariable name="Omega_max[7]" valueReference="75" description="upper bound of subset 7 of 1/J" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000000" unit="1/kg.m2" start="50.0"/>
    </ScalarVariable>
    <!-- 76 --><ScalarVariable name="candidate_design" valueReference="76" description="0: candidate gains from the k_* parameters (Table I); 1: LQR at each subset centre with candidate_q, candidate_r" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="1" start="0"/>
    </ScalarVariable>
    <!-- 77 --><ScalarVariable name="k_int[1]" valueReference="77" description="candidate 1 gain on the integral state (Table I, state order)" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000000" max="1000000" start="0.0183"/>
    </ScalarVariable>
    <!-- 78 --><ScalarVariable name="k_err[1]" valueReference="78" description="candidate 1 gain on the error state (Table I, state order)" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000000" max="1000000" start="0.0644"/>
    </ScalarVariable>
    <!-- 79 --><ScalarVariable name="k_rate[1]" valueReference="79" description="candidate 1 gain on the rate state (Table I, state order)" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000000" max="1000000" start="0.0221"/>
    </ScalarVariable>
    <!-- 80 --><ScalarVariable name="k_v[1]" valueReference="80" description="candidate 1 gain on the actuator state state (Table I, state order)" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000000" max="1000000" start="0.7547"/>
    </ScalarVariable>
    <!-- 81 --><ScalarVariable name="k_int[2]" valueReference="81" description="candidate 2 gain on the integral state (Table I, state order)" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000000" max="1000000" start="0.0183"/>
    </ScalarVariable>
    <!-- 82 --><ScalarVariable name="k_err[2]" valueReference="82" description="candidate 2 gain on the error state (Table I, state order)" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000000" max="1000000" start="0.0636"/>
    </ScalarVariable>
    <!-- 83 --><ScalarVariable name="k_rate[2]" valueReference="83" description="candidate 2 gain on the rate state (Table I, state order)" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000000" max="1000000" start="0.0194"/>
    </ScalarVariable>
    <!-- 84 --><ScalarVariable name="k_v[2]" valueReference="84" description="candidate 2 gain on the actuator state state (Table I, state order)" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000000" max="1000000" start="0.8188"/>
    </ScalarVariable>
    <!-- 85 --><ScalarVariable name="k_int[3]" valueReference="85" description="candidate 3 gain on the integral state (Table I, state order)" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000000" max="1000000" start="0.0183"/>
    </ScalarVariable>
    <!-- 86 --><ScalarVariable name="k_err[3]" valueReference="86" description="candidate 3 gain on the error state (Table I, state order)" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000000" max="1000000" start="0.0626"/>
    </ScalarVariable>
    <!-- 87 --><ScalarVariable name="k_rate[3]" valueReference="87" description="candidate 3 gain on the rate state (Table I, state order)" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000000" max="1000000" start="0.0162"/>
    </ScalarVariable>
    <!-- 88 --><ScalarVariable name="k_v[3]" valueReference="88" description="candidate 3 gain on the actuator state state (Table I, state order)" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000000" max="1000000" start="0.9235"/>
    </ScalarVariable>
    <!-- 89 --><ScalarVariable name="k_int[4]" valueReference="89" description="candidate 4 gain on the integral state (Table I, state order)" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000000" max="1000000" start="0.0183"/>
    </ScalarVariable>
    <!-- 90 --><ScalarVariable name="k_err[4]" valueReference="90" description="candidate 4 gain on the error state (Table I, state order)" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000000" max="1000000" start="0.062"/>
    </ScalarVariable>
    <!-- 91 --><ScalarVariable name="k_rate[4]" valueReference="91" description="candidate 4 gain on the rate state (Table I, state order)" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000000" max="1000000" start="0.0141"/>
    </ScalarVariable>
    <!-- 92 --><ScalarVariable name="k_v[4]" valueReference="92" description="candidate 4 gain on the actuator state state (Table I, state order)" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000000" max="1000000" start="1.02"/>
    </ScalarVariable>
    <!-- 93 --><ScalarVariable name="k_int[5]" valueReference="93" description="candidate 5 gain on the integral state (Table I, state order)" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000000" max="1000000" start="0.0183"/>
    </ScalarVariable>
    <!-- 94 --><ScalarVariable name="k_err[5]" valueReference="94" description="candidate 5 gain on the error state (Table I, state order)" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000000" max="1000000" start="0.0616"/>
    </ScalarVariable>
    <!-- 95 --><ScalarVariable name="k_rate[5]" valueReference="95" description="candidate 5 gain on the rate state (Table I, state order)" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000000" max="1000000" start="0.0127"/>
    </ScalarVariable>
    <!-- 96 --><ScalarVariable name="k_v[5]" valueReference="96" description="candidate 5 gain on the actuator state state (Table I, state order)" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000000" max="1000000" start="1.1"/>
    </ScalarVariable>
    <!-- 97 --><ScalarVariable name="k_int[6]" valueReference="97" description="candidate 6 gain on the integral state (Table I, state order)" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000000" max="1000000" start="0.0183"/>
    </ScalarVariable>
    <!-- 98 --><ScalarVariable name="k_err[6]" valueReference="98" description="candidate 6 gain on the error state (Table I, state order)" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000000" max="1000000" start="0.0613"/>
    </ScalarVariable>
    <!-- 99 --><ScalarVariable name="k_rate[6]" valueReference="99" description="candidate 6 gain on the rate state (Table I, state order)" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000000" max="1000000" start="0.0117"/>
    </ScalarVariable>
    <!-- 100 --><ScalarVariable name="k_v[6]" valueReference="100" description="candidate 6 gain on the actuator state state (Table I, state order)" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000000" max="1000000" start="1.17"/>
    </ScalarVariable>
    <!-- 101 --><ScalarVariable name="k_int[7]" valueReference="101" description="candidate 7 gain on the integral state (Table I, state order)" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000000" max="1000000" start="0.0183"/>
    </ScalarVariable>
    <!-- 102 --><ScalarVariable name="k_err[7]" valueReference="102" description="candidate 7 gain on the error state (Table I, state order)" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000000" max="1000000" start="0.0611"/>
    </ScalarVariable>
    <!-- 103 --><ScalarVariable name="k_rate[7]" valueReference="103" description="candidate 7 gain on the rate state (Table I, state order)" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000000" max="1000000" start="0.011"/>
    </ScalarVariable>
    <!-- 104 --><ScalarVariable name="k_v[7]" valueReference="104" description="candidate 7 gain on the actuator state state (Table I, state order)" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000000" max="1000000" start="1.24"/>
    </ScalarVariable>
    <!-- 105 --><ScalarVariable name="candidate_q[1]" valueReference="105" description="LQR state weight 1 for synthesised candidates" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000000000000" start="1.0"/>
    </ScalarVariable>
    <!-- 106 --><ScalarVariable name="candidate_q[2]" valueReference="106" description="LQR state weight 2 for synthesised candidates" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000000000000" start="10.0"/>
    </ScalarVariable>
    <!-- 107 --><ScalarVariable name="candidate_q[3]" valueReference="107" description="LQR state weight 3 for synthesised candidates" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000000000000" start="0.0"/>
    </ScalarVariable>
    <!-- 108 --><ScalarVariable name="candidate_q[4]" valueReference="108" description="LQR state weight 4 for synthesised candidates" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000000000000" start="2200.0"/>
    </ScalarVariable>
    <!-- 109 --><ScalarVariable name="candidate_r" valueReference="109" description="LQR input weight for synthesised candidates" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-06" max="1000000000000" start="3000.0"/>
    </ScalarVariable>
    <!-- 110 --><ScalarVariable name="lambda" valueReference="110" description="pole of the estimator filter 1/(s+lambda)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.001" max="10000" unit="1/s" start="15.0"/>
    </ScalarVariable>
    <!-- 111 --><ScalarVariable name="p0" valueReference="111" description="initial least-squares covariance" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-06" max="1000000000000000" start="1000000000.0"/>
    </ScalarVariable>
    <!-- 112 --><ScalarVariable name="alpha_hat0" valueReference="112" description="initial estimate of 1/J" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000000" unit="1/kg.m2" start="25.0"/>
    </ScalarVariable>
    <!-- 113 --><ScalarVariable name="forgetting" valueReference="113" description="forgetting factor beta of eq. 23" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="100" unit="1/s" start="0.0"/>
    </ScalarVariable>
    <!-- 114 --><ScalarVariable name="alpha_min" valueReference="114" description="lower projection bound of 1/J" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000000" unit="1/kg.m2" start="0.0"/>
    </ScalarVariable>
    <!-- 115 --><ScalarVariable name="alpha_max" valueReference="115" description="upper projection bound of 1/J" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000000" unit="1/kg.m2" start="50.0"/>
    </ScalarVariable>
    <!-- 116 --><ScalarVariable name="altitude_q[1]" valueReference="116" description="altitude LQR state weight 1" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000000000000" start="180.0"/>
    </ScalarVariable>
    <!-- 117 --><ScalarVariable name="altitude_q[2]" valueReference="117" description="altitude LQR state weight 2" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000000000000" start="0.0"/>
    </ScalarVariable>
    <!-- 118 --><ScalarVariable name="altitude_q[3]" valueReference="118" description="altitude LQR state weight 3" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000000000000" start="25000.0"/>
    </ScalarVariable>
    <!-- 119 --><ScalarVariable name="altitude_q[4]" valueReference="119" description="altitude LQR state weight 4" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000000000000" start="40.0"/>
    </ScalarVariable>
    <!-- 120 --><ScalarVariable name="altitude_r" valueReference="120" description="altitude LQR input weight" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-06" max="1000000000000" start="12000.0"/>
    </ScalarVariable>
    <!-- 121 --><ScalarVariable name="yaw_q[1]" valueReference="121" description="yaw LQR state weight 1" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000000000000" start="400.0"/>
    </ScalarVariable>
    <!-- 122 --><ScalarVariable name="yaw_q[2]" valueReference="122" description="yaw LQR state weight 2" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000000000000" start="0.0"/>
    </ScalarVariable>
    <!-- 123 --><ScalarVariable name="yaw_q[3]" valueReference="123" description="yaw LQR state weight 3" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000000000000" start="15000.0"/>
    </ScalarVariable>
    <!-- 124 --><ScalarVariable name="yaw_q[4]" valueReference="124" description="yaw LQR state weight 4" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000000000000" start="40.0"/>
    </ScalarVariable>
    <!-- 125 --><ScalarVariable name="yaw_r" valueReference="125" description="yaw LQR input weight" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-06" max="1000000000000" start="2000.0"/>
    </ScalarVariable>
    <!-- 126 --><ScalarVariable name="kp" valueReference="126" description="outer loop position gain" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000" start="1.44"/>
    </ScalarVariable>
    <!-- 127 --><ScalarVariable name="kd" valueReference="127" description="outer loop velocity gain" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000" unit="1/s" start="2.04"/>
    </ScalarVariable>
    <!-- 128 --><ScalarVariable name="angle_limit" valueReference="128" description="limit on the pitch and roll references" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.001" max="1.5" unit="rad" start="0.2"/>
    </ScalarVariable>
    <!-- 129 --><ScalarVariable name="pwm_min" valueReference="129" description="lower PWM limit" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000" max="1000" start="0.0"/>
    </ScalarVariable>
    <!-- 130 --><ScalarVariable name="pwm_max" valueReference="130" description="upper PWM limit" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000" max="1000" start="1.0"/>
    </ScalarVariable>
    <!-- 131 --><ScalarVariable name="adaptive" valueReference="131" description="true: mixing adaptive; false: fixed candidate fixed_candidate" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- 132 --><ScalarVariable name="fixed_candidate" valueReference="132" description="candidate used when adaptive = false (1-based)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="7" start="5"/>
    </ScalarVariable>
    <!-- 133 --><ScalarVariable name="trajectory" valueReference="133" description="0: follow the reference inputs; 1: built-in paper square" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="1" start="0"/>
    </ScalarVariable>
    <!-- 134 --><ScalarVariable name="square_x0" valueReference="134" description="first corner x of the square" causality="parameter" variability="fixed" initial="exact">
      <Real min="-10000" max="10000" unit="m" start="-0.5"/>
    </ScalarVariable>
    <!-- 135 --><ScalarVariable name="square_y0" valueReference="135" description="first corner y of the square" causality="parameter" variability="fixed" initial="exact">
      <Real min="-10000" max="10000" unit="m" start="-0.5"/>
    </ScalarVariable>
    <!-- 136 --><ScalarVariable name="square_side" valueReference="136" description="side of the square" causality="parameter" variability="fixed" initial="exact">
      <Real min="-10000" max="10000" unit="m" start="1.0"/>
    </ScalarVariable>
    <!-- 137 --><ScalarVariable name="square_altitude" valueReference="137" description="altitude reference of the square" causality="parameter" variability="fixed" initial="exact">
      <Real min="-10000" max="10000" unit="m" start="0.45"/>
    </ScalarVariable>
    <!-- 138 --><ScalarVariable name="square_yaw" valueReference="138" description="yaw reference of the square" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000" max="1000" unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 139 --><ScalarVariable name="leg_start[1]" valueReference="139" description="start time of leg 1" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000000" unit="s" start="5.0"/>
    </ScalarVariable>
    <!-- 140 --><ScalarVariable name="leg_start[2]" valueReference="140" description="start time of leg 2" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000000" unit="s" start="27.0"/>
    </ScalarVariable>
    <!-- 141 --><ScalarVariable name="leg_start[3]" valueReference="141" description="start time of leg 3" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000000" unit="s" start="49.0"/>
    </ScalarVariable>
    <!-- 142 --><ScalarVariable name="leg_start[4]" valueReference="142" description="start time of leg 4" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1000000" unit="s" start="71.0"/>
    </ScalarVariable>
    <!-- 143 --><ScalarVariable name="leg_duration" valueReference="143" description="duration of each minimum-jerk leg" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.01" max="1000000" unit="s" start="5.0"/>
    </ScalarVariable>
    <!-- 144 --><ScalarVariable name="design" valueReference="144" description="0 (paper): the paper's continuous-time gains run sampled at sample_period, refused where a sampled loop is unstable or barely stable (Ts > ~1 ms); 1 (discrete): every fixed loop and candidate by discrete LQR on its axis sampled at sample_period" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="1" start="0"/>
    </ScalarVariable>
    <!-- 145 --><ScalarVariable name="command_delay" valueReference="145" description="time from the measurement a command answers to the command acting on the plant (link, flight stack, ESCs); every loop is designed for it in whole samples, rounded up (0: none)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1" unit="s" start="0.0"/>
    </ScalarVariable>
    <!-- 146 --><ScalarVariable name="estimator" valueReference="146" description="0: the paper's least squares (eqs. 21-23); 1: instrumental variables, unbiased under sensor noise (instruments from a noise-free model loop on the reference, which must not depend on the measurements)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="1" start="0"/>
    </ScalarVariable>
    <!-- 147 --><ScalarVariable name="delay_margin" valueReference="147" description="the longest command delay, s (whole samples of sample_period), at which every loop of the design is stable, for every delay from none up to it: a host that measures its command delay fails safe beyond it" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="s"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="21" dependencies=""/>
      <Unknown index="22" dependencies=""/>
      <Unknown index="23" dependencies=""/>
      <Unknown index="24" dependencies=""/>
      <Unknown index="25" dependencies=""/>
      <Unknown index="26" dependencies=""/>
      <Unknown index="27" dependencies=""/>
      <Unknown index="28" dependencies=""/>
      <Unknown index="29" dependencies=""/>
      <Unknown index="30" dependencies=""/>
      <Unknown index="31" dependencies=""/>
      <Unknown index="32" dependencies=""/>
      <Unknown index="33" dependencies=""/>
      <Unknown index="34" dependencies=""/>
      <Unknown index="35" dependencies=""/>
      <Unknown index="36" dependencies=""/>
      <Unknown index="37" dependencies=""/>
      <Unknown index="38" dependencies=""/>
      <Unknown index="39" dependencies=""/>
      <Unknown index="40" dependencies=""/>
      <Unknown index="41" dependencies=""/>
      <Unknown index="42" dependencies=""/>
      <Unknown index="43" dependencies=""/>
      <Unknown index="44" dependencies=""/>
      <Unknown index="45" dependencies=""/>
      <Unknown index="46" dependencies=""/>
      <Unknown index="47" dependencies=""/>
      <Unknown index="48" dependencies=""/>
      <Unknown index="49" dependencies=""/>
      <Unknown index="50" dependencies=""/>
      <Unknown index="51" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="21" dependencies="56 60 61"/>
      <Unknown index="22" dependencies="56 60 61"/>
      <Unknown index="23" dependencies="56 60 61"/>
      <Unknown index="24" dependencies="56 60 61"/>
      <Unknown index="25" dependencies="112"/>
      <Unknown index="26" dependencies="112"/>
      <Unknown index="27" dependencies=""/>
      <Unknown index="28" dependencies=""/>
      <Unknown index="29" dependencies=""/>
      <Unknown index="30" dependencies=""/>
      <Unknown index="31" dependencies="56 60 61"/>
      <Unknown index="32" dependencies=""/>
      <Unknown index="33" dependencies="13 133 134 136 139 140 141 142 143"/>
      <Unknown index="34" dependencies="14 133 135 136 139 140 141 142 143"/>
      <Unknown index="35" dependencies="15 133 137"/>
      <Unknown index="36" dependencies="16 133 138"/>
      <Unknown index="37" dependencies="62 63 64 65 66 67 68 69 70 71 72 73 74 75 112 131 132"/>
      <Unknown index="38" dependencies="62 63 64 65 66 67 68 69 70 71 72 73 74 75 112 131 132"/>
      <Unknown index="39" dependencies="62 63 64 65 66 67 68 69 70 71 72 73 74 75 112 131 132"/>
      <Unknown index="40" dependencies="62 63 64 65 66 67 68 69 70 71 72 73 74 75 112 131 132"/>
      <Unknown index="41" dependencies="62 63 64 65 66 67 68 69 70 71 72 73 74 75 112 131 132"/>
      <Unknown index="42" dependencies="62 63 64 65 66 67 68 69 70 71 72 73 74 75 112 131 132"/>
      <Unknown index="43" dependencies="62 63 64 65 66 67 68 69 70 71 72 73 74 75 112 131 132"/>
      <Unknown index="44" dependencies="62 63 64 65 66 67 68 69 70 71 72 73 74 75 112 131 132"/>
      <Unknown index="45" dependencies="62 63 64 65 66 67 68 69 70 71 72 73 74 75 112 131 132"/>
      <Unknown index="46" dependencies="62 63 64 65 66 67 68 69 70 71 72 73 74 75 112 131 132"/>
      <Unknown index="47" dependencies="62 63 64 65 66 67 68 69 70 71 72 73 74 75 112 131 132"/>
      <Unknown index="48" dependencies="62 63 64 65 66 67 68 69 70 71 72 73 74 75 112 131 132"/>
      <Unknown index="49" dependencies="62 63 64 65 66 67 68 69 70 71 72 73 74 75 112 131 132"/>
      <Unknown index="50" dependencies="62 63 64 65 66 67 68 69 70 71 72 73 74 75 112 131 132"/>
      <Unknown index="51" dependencies=""/>
      <Unknown index="147"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
