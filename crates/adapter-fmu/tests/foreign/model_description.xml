<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="PdHover" guid="{5b1c7a2e-0d0e-4c55-9a52-7d0e0f0a0001}" generationTool="mac-adapter-fmu tests" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="PdHover" canHandleVariableCommunicationStepSize="true"/>
  <ModelVariables>
    <ScalarVariable name="x" valueReference="1" causality="input" variability="continuous"><Real unit="m" start="0"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="2" causality="input" variability="continuous"><Real unit="m" start="0"/></ScalarVariable>
    <ScalarVariable name="z" valueReference="3" causality="input" variability="continuous"><Real unit="m" start="0"/></ScalarVariable>
    <ScalarVariable name="vx" valueReference="4" causality="input" variability="continuous"><Real unit="m/s" start="0"/></ScalarVariable>
    <ScalarVariable name="vy" valueReference="5" causality="input" variability="continuous"><Real unit="m/s" start="0"/></ScalarVariable>
    <ScalarVariable name="vz" valueReference="6" causality="input" variability="continuous"><Real unit="m/s" start="0"/></ScalarVariable>
    <ScalarVariable name="theta" valueReference="7" causality="input" variability="continuous"><Real unit="rad" start="0"/></ScalarVariable>
    <ScalarVariable name="phi" valueReference="8" causality="input" variability="continuous"><Real unit="rad" start="0"/></ScalarVariable>
    <ScalarVariable name="psi" valueReference="9" causality="input" variability="continuous"><Real unit="rad" start="0"/></ScalarVariable>
    <ScalarVariable name="theta_dot" valueReference="10" causality="input" variability="continuous"><Real unit="rad/s" start="0"/></ScalarVariable>
    <ScalarVariable name="phi_dot" valueReference="11" causality="input" variability="continuous"><Real unit="rad/s" start="0"/></ScalarVariable>
    <ScalarVariable name="psi_dot" valueReference="12" causality="input" variability="continuous"><Real unit="rad/s" start="0"/></ScalarVariable>
    <ScalarVariable name="x_ref" valueReference="13" causality="input" variability="continuous"><Real unit="m" start="0"/></ScalarVariable>
    <ScalarVariable name="y_ref" valueReference="14" causality="input" variability="continuous"><Real unit="m" start="0"/></ScalarVariable>
    <ScalarVariable name="z_ref" valueReference="15" causality="input" variability="continuous"><Real unit="m" start="0"/></ScalarVariable>
    <ScalarVariable name="psi_ref" valueReference="16" causality="input" variability="continuous"><Real unit="rad" start="0"/></ScalarVariable>
    <ScalarVariable name="vx_ref" valueReference="17" causality="input" variability="continuous"><Real unit="m/s" start="0"/></ScalarVariable>
    <ScalarVariable name="vy_ref" valueReference="18" causality="input" variability="continuous"><Real unit="m/s" start="0"/></ScalarVariable>
    <ScalarVariable name="ax_ref" valueReference="19" causality="input" variability="continuous"><Real unit="m/s2" start="0"/></ScalarVariable>
    <ScalarVariable name="ay_ref" valueReference="20" causality="input" variability="continuous"><Real unit="m/s2" start="0"/></ScalarVariable>
    <ScalarVariable name="u1" valueReference="21" causality="output" variability="discrete" initial="calculated"><Real/></ScalarVariable>
    <ScalarVariable name="u2" valueReference="22" causality="output" variability="discrete" initial="calculated"><Real/></ScalarVariable>
    <ScalarVariable name="u3" valueReference="23" causality="output" variability="discrete" initial="calculated"><Real/></ScalarVariable>
    <!--U4--><ScalarVariable name="u4" valueReference="24" causality="output" variability="discrete" initial="calculated"><Real/></ScalarVariable>
    <ScalarVariable name="saturated" valueReference="25" causality="output" variability="discrete" initial="calculated"><Boolean/></ScalarVariable>
    <ScalarVariable name="hover" valueReference="26" causality="parameter" variability="fixed"><Real start="0.5"/></ScalarVariable>
    <ScalarVariable name="kp_z" valueReference="27" causality="parameter" variability="fixed"><Real start="0.01"/></ScalarVariable>
    <ScalarVariable name="kd_z" valueReference="28" causality="parameter" variability="fixed"><Real start="0.008"/></ScalarVariable>
    <ScalarVariable name="kp_att" valueReference="29" causality="parameter" variability="fixed"><Real start="0.01"/></ScalarVariable>
    <ScalarVariable name="kd_att" valueReference="30" causality="parameter" variability="fixed"><Real start="0.004"/></ScalarVariable>
    <ScalarVariable name="pwm_max" valueReference="31" causality="parameter" variability="fixed"><Real start="1.0"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="21"/>
      <Unknown index="22"/>
      <Unknown index="23"/>
      <Unknown index="24"/>
      <Unknown index="25"/>
    </Outputs>
  </ModelStructure>
</fmiModelDescription>
