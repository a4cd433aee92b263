<?xml version="1.0" encoding="UTF-8"?>
<!--
  PCFlowControlValve: the single source of the FMU's variables, value references, units and
  start values (defaults). build.rs generates the Rust accessors from this file
  (crates/fmi2-build); fmu-pack packs it and renders the documentation from it.

  The guid is a hash of this file: after editing, run fmu-pack with the argument update-guid
  (the exact command is in docs/INTERFACE.md and in the build error).

  Value references are stable and grouped; add new variables inside their group's range:
     1..    inputs
   100..    outputs of the interface (docs/INTERFACE.md)
   120..    flows through the single restrictors (Eq. 1-5)
   130..    flow forces (Eq. 9, 10)
   140..    volume balance
   150..    contact state
  1000..    pc.       compensator spool     1300..  fluid.
  1100..    damper.   viscous damper        1400..  solver.
  1200..    meter.    metering needle       1500..  model.   1600..  init.

  ModelStructure refers to variables by their position in ModelVariables (1-based); the
  positions are written in a comment before each variable. Keep them in step.
-->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="PCFlowControlValve"
  guid="{dbcb286b-3dd2-861f-b257-55426d759b96}"
  description="Water-hydraulic two-way pressure-compensated flow control valve: a compensator (PC) valve with two serial throttles, a flow-force compensation ring and a viscous damper, upstream of a needle metering orifice (Suzuki and Urata, Section 3, Eq. 1-14)"
  author="pc-flow-control-valve developers"
  version="0.1.0"
  license="MIT OR Apache-2.0"
  generationTool="hand-written, checked by fmi2-build"
  generationDateAndTime="2026-12-13T00:00:00Z"
  variableNamingConvention="structured"
  numberOfEventIndicators="6">

  <ModelExchange
    modelIdentifier="PCFlowControlValve"
    needsExecutionTool="false"
    completedIntegratorStepNotNeeded="true"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="true"/>

  <CoSimulation
    modelIdentifier="PCFlowControlValve"
    needsExecutionTool="false"
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="true"
    maxOutputDerivativeOrder="1"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="true"/>

  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
      <DisplayUnit name="MPa" factor="1e-6"/>
      <DisplayUnit name="bar" factor="1e-5"/>
      <DisplayUnit name="kPa" factor="1e-3"/>
      <DisplayUnit name="GPa" factor="1e-9"/>
    </Unit>
    <Unit name="m3/s">
      <BaseUnit m="3" s="-1"/>
      <DisplayUnit name="L/min" factor="60000"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="1000"/>
      <DisplayUnit name="um" factor="1e6"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="m3">
      <BaseUnit m="3"/>
      <DisplayUnit name="cm3" factor="1e6"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
      <DisplayUnit name="g" factor="1000"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
      <DisplayUnit name="N/mm" factor="1e-3"/>
    </Unit>
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
    </Unit>
    <Unit name="Pa.s">
      <BaseUnit kg="1" m="-1" s="-1"/>
      <DisplayUnit name="mPa.s" factor="1000"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
      <DisplayUnit name="ms" factor="1000"/>
      <DisplayUnit name="us" factor="1e6"/>
    </Unit>
    <Unit name="Pa/s">
      <BaseUnit kg="1" m="-1" s="-3"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
      <DisplayUnit name="mm/s" factor="1000"/>
    </Unit>
    <Unit name="K">
      <BaseUnit K="1"/>
      <DisplayUnit name="degC" offset="-273.15"/>
    </Unit>
  </UnitDefinitions>

  <TypeDefinitions>
    <SimpleType name="Pressure" description="Absolute pressure, or a pressure difference">
      <Real quantity="Pressure" unit="Pa" displayUnit="MPa" nominal="1e6"/>
    </SimpleType>
    <SimpleType name="VolumeFlowRate">
      <Real quantity="VolumeFlowRate" unit="m3/s" displayUnit="L/min" nominal="1e-4"/>
    </SimpleType>
    <SimpleType name="Length">
      <Real quantity="Length" unit="m" displayUnit="mm" nominal="1e-3"/>
    </SimpleType>
    <SimpleType name="Angle">
      <Real quantity="Angle" unit="rad" displayUnit="deg" nominal="1"/>
    </SimpleType>
    <SimpleType name="Volume">
      <Real quantity="Volume" unit="m3" displayUnit="cm3" nominal="1e-6"/>
    </SimpleType>
    <SimpleType name="Mass">
      <Real quantity="Mass" unit="kg" displayUnit="g" nominal="1e-2"/>
    </SimpleType>
    <SimpleType name="Force">
      <Real quantity="Force" unit="N" nominal="10"/>
    </SimpleType>
    <SimpleType name="TranslationalSpringConstant">
      <Real quantity="TranslationalSpringConstant" unit="N/m" displayUnit="N/mm" nominal="1e4"/>
    </SimpleType>
    <SimpleType name="Density">
      <Real quantity="Density" unit="kg/m3" nominal="1e3"/>
    </SimpleType>
    <SimpleType name="DynamicViscosity">
      <Real quantity="DynamicViscosity" unit="Pa.s" displayUnit="mPa.s" nominal="1e-3"/>
    </SimpleType>
    <SimpleType name="BulkModulus">
      <Real quantity="BulkModulus" unit="Pa" displayUnit="GPa" nominal="1e9"/>
    </SimpleType>
    <SimpleType name="Time">
      <Real quantity="Time" unit="s" displayUnit="ms" nominal="1e-3"/>
    </SimpleType>
    <SimpleType name="Velocity">
      <Real quantity="Velocity" unit="m/s" displayUnit="mm/s" nominal="0.1"/>
    </SimpleType>
    <SimpleType name="ThermodynamicTemperature">
      <Real quantity="ThermodynamicTemperature" unit="K" displayUnit="degC" nominal="300"/>
    </SimpleType>
    <SimpleType name="Dimensionless">
      <Real unit="1" nominal="1"/>
    </SimpleType>
  </TypeDefinitions>

  <LogCategories>
    <Category name="logStatusWarning" description="Calls that return fmi2Warning, with the reason"/>
    <Category name="logStatusDiscard" description="Steps that return fmi2Discard: the integrator could not meet its tolerance, or an input ramp would leave its range; the state is as before the step"/>
    <Category name="logStatusError" description="Calls that return fmi2Error: invalid arguments, calls in the wrong state, failed steps"/>
    <Category name="logStatusFatal" description="Calls that return fmi2Fatal (the instance is unusable)"/>
    <Category name="logAll" description="Every message of every category"/>
    <Category name="logEvents" description="Spool events: arrival at and departure from the stops, stick and slip under Coulomb friction, chamber cavitation starting or ending"/>
    <Category name="logSolver" description="Integrator: statistics of each communication step, rejected steps, Newton failures, initialization"/>
  </LogCategories>

  <!-- The paper's Fig. 6 run: 30 ms, inlet pressure step at 0 and 15 ms. -->
  <DefaultExperiment startTime="0" stopTime="0.03" stepSize="1e-4" tolerance="1e-6"/>

  <ModelVariables>
    <!-- ================= inputs (1..) ================= -->
    <!-- 1 -->
    <ScalarVariable name="p_u" valueReference="1" causality="input" variability="continuous"
        description="Inlet (upstream) pressure p_u, absolute">
      <Real declaredType="Pressure" start="101325" min="0" max="4e7"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="p_d" valueReference="2" causality="input" variability="continuous"
        description="Outlet (downstream) pressure p_d, absolute">
      <Real declaredType="Pressure" start="101325" min="0" max="4e7"/>
    </ScalarVariable>
    <!-- 3 -->
    <!-- start: the steady-state opening that gives 15 L/min at 2 MPa inlet-outlet difference,
         outlet at atmosphere, with the default parameters (docs/MODEL.md, defaults); computed by the steady-state
         solver, checked by tests/model_physics.rs (default_h_c_gives_15_lpm_at_2_mpa). -->
    <ScalarVariable name="h_c" valueReference="3" causality="input" variability="continuous"
        description="Opening of the metering needle h_c (Eq. 3): sets the reference flow">
      <Real declaredType="Length" start="2.58121137e-3" min="0" max="4e-3"/>
    </ScalarVariable>

    <!-- ================= outputs of the interface contract (100..) ================= -->
    <!-- 4 -->
    <ScalarVariable name="q_d" valueReference="100" causality="output" variability="continuous" initial="calculated"
        description="Flow out of the outlet port q_d (Eq. 14, volume-conserving form q_c + q_p + A_d dx/dt)">
      <Real declaredType="VolumeFlowRate"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="q_u" valueReference="101" causality="output" variability="continuous" initial="calculated"
        description="Flow into the inlet port q_u = q_1 - A_u dx/dt">
      <Real declaredType="VolumeFlowRate"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="x" valueReference="102" causality="output" variability="continuous" initial="calculated"
        description="PC valve displacement x (0: left stop, open; positive closes the throttles, Eq. 6)">
      <Real declaredType="Length"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="v" valueReference="103" causality="output" variability="continuous" initial="calculated"
        description="PC valve velocity dx/dt">
      <Real declaredType="Velocity"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="p_m" valueReference="104" causality="output" variability="continuous" initial="calculated"
        description="Intermediate pressure p_m between the two throttles (Eq. 11)">
      <Real declaredType="Pressure"/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="p_c" valueReference="105" causality="output" variability="continuous" initial="calculated"
        description="Valve-chamber pressure p_c upstream of the metering orifice (Eq. 12)">
      <Real declaredType="Pressure"/>
    </ScalarVariable>
    <!-- 10 -->
    <ScalarVariable name="p_p" valueReference="106" causality="output" variability="continuous" initial="calculated"
        description="Damping-chamber pressure p_p (Eq. 13)">
      <Real declaredType="Pressure"/>
    </ScalarVariable>
    <!-- 11 -->
    <ScalarVariable name="dp_c" valueReference="107" causality="output" variability="continuous" initial="calculated"
        description="Pressure drop across the metering orifice p_c - p_d (paper Fig. 14)">
      <Real declaredType="Pressure"/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="r_m" valueReference="108" causality="output" variability="continuous" initial="calculated"
        description="Dimensionless intermediate pressure (p_m - p_c)/(p_u - p_c) (paper Fig. 13); 0.5 where p_u - p_c is below 1 kPa">
      <Real declaredType="Dimensionless"/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="sigma_1" valueReference="109" causality="output" variability="continuous" initial="calculated"
        description="Cavitation index of throttle 1, (p_m - p_vap)/(p_u - p_m), capped at 1000 where the drop is below 1 kPa or reversed">
      <Real declaredType="Dimensionless"/>
    </ScalarVariable>
    <!-- 14 -->
    <ScalarVariable name="sigma_2" valueReference="110" causality="output" variability="continuous" initial="calculated"
        description="Cavitation index of throttle 2, (p_c - p_vap)/(p_m - p_c), capped at 1000 where the drop is below 1 kPa or reversed">
      <Real declaredType="Dimensionless"/>
    </ScalarVariable>
    <!-- 15 -->
    <ScalarVariable name="sigma_c" valueReference="111" causality="output" variability="continuous" initial="calculated"
        description="Cavitation index of the metering orifice, (p_d - p_vap)/(p_c - p_d), capped at 1000 where the drop is below 1 kPa or reversed">
      <Real declaredType="Dimensionless"/>
    </ScalarVariable>

    <!-- ================= flows through the restrictors (120..) ================= -->
    <!-- 16 -->
    <ScalarVariable name="q_1" valueReference="120" causality="output" variability="continuous" initial="calculated"
        description="Flow through PC throttle 1, q_1 (Eq. 1)">
      <Real declaredType="VolumeFlowRate"/>
    </ScalarVariable>
    <!-- 17 -->
    <ScalarVariable name="q_2" valueReference="121" causality="output" variability="continuous" initial="calculated"
        description="Flow through PC throttle 2, q_2 (Eq. 2)">
      <Real declaredType="VolumeFlowRate"/>
    </ScalarVariable>
    <!-- 18 -->
    <ScalarVariable name="q_c" valueReference="122" causality="output" variability="continuous" initial="calculated"
        description="Flow through the metering orifice, q_c (Eq. 3)">
      <Real declaredType="VolumeFlowRate"/>
    </ScalarVariable>
    <!-- 19 -->
    <ScalarVariable name="q_t" valueReference="123" causality="output" variability="continuous" initial="calculated"
        description="Leakage from the valve chamber into the damping chamber through the clearance d_t, q_t (Eq. 4)">
      <Real declaredType="VolumeFlowRate" nominal="1e-6"/>
    </ScalarVariable>
    <!-- 20 -->
    <ScalarVariable name="q_p" valueReference="124" causality="output" variability="continuous" initial="calculated"
        description="Leakage from the damping chamber to the outlet through the clearance d_p, q_p (Eq. 5)">
      <Real declaredType="VolumeFlowRate" nominal="1e-6"/>
    </ScalarVariable>

    <!-- ================= flow forces (130..) ================= -->
    <!-- 21 -->
    <ScalarVariable name="F_s" valueReference="130" causality="output" variability="continuous" initial="calculated"
        description="Steady flow force on the spool F_s (Eq. 9; throttle 2 drop p_m - p_c unless model.eq9_literal)">
      <Real declaredType="Force"/>
    </ScalarVariable>
    <!-- 22 -->
    <ScalarVariable name="F_d" valueReference="131" causality="output" variability="continuous" initial="calculated"
        description="Transient flow force on the spool F_d (Eq. 10; along dx/dt for positive damping lengths)">
      <Real declaredType="Force" nominal="1"/>
    </ScalarVariable>

    <!-- ================= volume balance (140..) ================= -->
    <!-- 23 -->
    <ScalarVariable name="vol_u" valueReference="140" causality="output" variability="continuous" initial="calculated"
        description="Volume that has entered the inlet port since initialization (integral of q_u)">
      <Real declaredType="Volume" nominal="1e-5"/>
    </ScalarVariable>
    <!-- 24 -->
    <ScalarVariable name="vol_d" valueReference="141" causality="output" variability="continuous" initial="calculated"
        description="Volume that has left the outlet port since initialization (integral of q_d)">
      <Real declaredType="Volume" nominal="1e-5"/>
    </ScalarVariable>
    <!-- 25 -->
    <ScalarVariable name="vol_stored" valueReference="142" causality="output" variability="continuous" initial="calculated"
        description="Liquid volume stored by compressibility since initialization, sum of V/beta dp over the chambers, minus vapour; equals vol_u - vol_d with the default Eq. 14">
      <Real declaredType="Volume" nominal="1e-8"/>
    </ScalarVariable>

    <!-- ================= contact state (150..) ================= -->
    <!-- 26 -->
    <ScalarVariable name="contact" valueReference="150" causality="output" variability="discrete" initial="calculated"
        description="Spool contact state: 0 moving, 1 on the left stop (x = 0), 2 on the right stop (x = pc.x_max), 3 stuck by Coulomb friction">
      <Integer min="0" max="3"/>
    </ScalarVariable>

    <!-- ================= pc.: compensator spool (1000..), paper Table 1 and Fig. 3 ================= -->
    <!-- 27 -->
    <ScalarVariable name="pc.D1" valueReference="1000" causality="parameter" variability="fixed" initial="exact"
        description="Sleeve bore at throttle 1, D_1 (Table 1); radial clearance delta_1 = (D_1 - d_1)/2 (Eq. 6)">
      <Real declaredType="Length" start="10.01e-3" min="0"/>
    </ScalarVariable>
    <!-- 28 -->
    <ScalarVariable name="pc.d1" valueReference="1001" causality="parameter" variability="fixed" initial="exact"
        description="Spool land diameter at throttle 1, d_1 (Table 1; Eq. 1, 8)">
      <Real declaredType="Length" start="9.985e-3" min="0"/>
    </ScalarVariable>
    <!-- 29 -->
    <ScalarVariable name="pc.h01" valueReference="1002" causality="parameter" variability="fixed" initial="exact"
        description="Axial opening of throttle 1 at x = 0, h_01 (Table 1); h_x1 = h_01 - x (Eq. 6)">
      <Real declaredType="Length" start="1e-3" min="0"/>
    </ScalarVariable>
    <!-- 30 -->
    <ScalarVariable name="pc.D2" valueReference="1003" causality="parameter" variability="fixed" initial="exact"
        description="Sleeve bore at throttle 2, D_2 (Table 1); delta_2 = (D_2 - d_2)/2 (Eq. 6)">
      <Real declaredType="Length" start="10.01e-3" min="0"/>
    </ScalarVariable>
    <!-- 31 -->
    <ScalarVariable name="pc.d2" valueReference="1004" causality="parameter" variability="fixed" initial="exact"
        description="Spool land diameter at throttle 2, d_2 (Table 1; Eq. 2, 8); d_2 = d_1 makes A_m = 0">
      <Real declaredType="Length" start="9.985e-3" min="0"/>
    </ScalarVariable>
    <!-- 32 -->
    <ScalarVariable name="pc.h02" valueReference="1005" causality="parameter" variability="fixed" initial="exact"
        description="Axial opening of throttle 2 at x = 0, h_02 (Table 1); h_x2 = h_02 - x (Eq. 6)">
      <Real declaredType="Length" start="1e-3" min="0"/>
    </ScalarVariable>
    <!-- 33 -->
    <ScalarVariable name="pc.D0" valueReference="1006" causality="parameter" variability="fixed" initial="exact"
        description="Sleeve bore of the flow-force compensation ring, D_0 (Table 1; A_c, A_u in Eq. 8); D_0 = d_1 means no compensation">
      <Real declaredType="Length" start="10.01e-3" min="0"/>
    </ScalarVariable>
    <!-- 34 -->
    <ScalarVariable name="pc.k" valueReference="1007" causality="parameter" variability="fixed" initial="exact"
        description="Bias spring rate k (Table 1: 17.4 N/mm; Eq. 7)">
      <Real declaredType="TranslationalSpringConstant" start="17400" min="0"/>
    </ScalarVariable>
    <!-- 35 -->
    <ScalarVariable name="pc.x0" valueReference="1008" causality="parameter" variability="fixed" initial="exact"
        description="Spring precompression at x = 0, x_0 (Table 1; Eq. 7)">
      <Real declaredType="Length" start="4.7e-3" min="0"/>
    </ScalarVariable>
    <!-- 36 -->
    <ScalarVariable name="pc.m" valueReference="1009" causality="parameter" variability="fixed" initial="exact"
        description="Equivalent spool mass m, including 1/3 of the spring (Table 1: 41 g; Eq. 7)">
      <Real declaredType="Mass" start="41e-3" min="0"/>
    </ScalarVariable>
    <!-- 37 -->
    <ScalarVariable name="pc.m_f" valueReference="1010" causality="parameter" variability="fixed" initial="exact"
        description="Water mass moving with the spool, m_f (Eq. 7; not in the paper: 4 g, about 10 % of m)">
      <Real declaredType="Mass" start="4e-3" min="0"/>
    </ScalarVariable>
    <!-- 38 -->
    <ScalarVariable name="pc.V_m" valueReference="1011" causality="parameter" variability="fixed" initial="exact"
        description="Volume of the intermediate chamber between the throttles at x = 0, V_m (Table 1: 1 cm3; Eq. 11)">
      <Real declaredType="Volume" start="1e-6" min="0"/>
    </ScalarVariable>
    <!-- 39 -->
    <ScalarVariable name="pc.c_d1" valueReference="1012" causality="parameter" variability="fixed" initial="exact"
        description="Discharge coefficient of throttle 1, c_d1 (Eq. 1, 9, 10; not in the paper: 0.61, sharp edge)">
      <Real declaredType="Dimensionless" start="0.61" min="0" max="1"/>
    </ScalarVariable>
    <!-- 40 -->
    <ScalarVariable name="pc.c_d2" valueReference="1013" causality="parameter" variability="fixed" initial="exact"
        description="Discharge coefficient of throttle 2, c_d2 (Eq. 2, 9, 10; not in the paper: 0.61, sharp edge)">
      <Real declaredType="Dimensionless" start="0.61" min="0" max="1"/>
    </ScalarVariable>
    <!-- 41 -->
    <ScalarVariable name="pc.theta_f" valueReference="1014" causality="parameter" variability="fixed" initial="exact"
        description="Jet angle of the flow through the PC throttles, theta_f (Eq. 9; 69 deg, Section 3 assumptions)">
      <Real declaredType="Angle" start="1.2042771838760873" min="0" max="1.5707963267948966"/>
    </ScalarVariable>
    <!-- 42 -->
    <ScalarVariable name="pc.l_1" valueReference="1015" causality="parameter" variability="fixed" initial="exact"
        description="Damping length of throttle 1, l_1 (Eq. 10; not in the paper: 8 mm). Positive gives the paper's negative damping; the sign is kept">
      <Real declaredType="Length" start="8e-3"/>
    </ScalarVariable>
    <!-- 43 -->
    <ScalarVariable name="pc.l_2" valueReference="1016" causality="parameter" variability="fixed" initial="exact"
        description="Damping length of throttle 2, l_2 (Eq. 10; not in the paper: 8 mm). Positive gives the paper's negative damping; the sign is kept">
      <Real declaredType="Length" start="8e-3"/>
    </ScalarVariable>
    <!-- 44 -->
    <ScalarVariable name="pc.F_c" valueReference="1017" causality="parameter" variability="fixed" initial="exact"
        description="Coulomb friction force on the spool, F_c (Eq. 7; 0 as in the paper's damper study); above 0 the spool sticks while the net force is below F_c">
      <Real declaredType="Force" start="0" min="0"/>
    </ScalarVariable>
    <!-- 45 -->
    <ScalarVariable name="pc.x_max" valueReference="1018" causality="parameter" variability="fixed" initial="exact"
        description="Right stop of the spool travel, x_max (not in the paper: 0.98 mm, leaving 20 um of throttle opening)">
      <Real declaredType="Length" start="0.98e-3" min="0"/>
    </ScalarVariable>

    <!-- ================= damper.: viscous damper (1100..), paper Table 1 ================= -->
    <!-- 46 -->
    <ScalarVariable name="damper.d_t" valueReference="1100" causality="parameter" variability="fixed" initial="exact"
        description="Diameter of the annular clearance between valve chamber and damping chamber, d_t (Table 1; Eq. 4, 8)">
      <Real declaredType="Length" start="13.95e-3" min="0"/>
    </ScalarVariable>
    <!-- 47 -->
    <ScalarVariable name="damper.l_t" valueReference="1101" causality="parameter" variability="fixed" initial="exact"
        description="Length of the clearance d_t, l_t (Table 1; Eq. 4)">
      <Real declaredType="Length" start="8e-3" min="0"/>
    </ScalarVariable>
    <!-- 48 -->
    <ScalarVariable name="damper.delta_t" valueReference="1102" causality="parameter" variability="fixed" initial="exact"
        description="Radial height of the clearance d_t, delta_t (Table 1: 30 um; Fig. 6 varies it 20 to 40 um; Eq. 4)">
      <Real declaredType="Length" displayUnit="um" nominal="1e-5" start="30e-6" min="0"/>
    </ScalarVariable>
    <!-- 49 -->
    <ScalarVariable name="damper.d_p" valueReference="1103" causality="parameter" variability="fixed" initial="exact"
        description="Diameter of the annular clearance between damping chamber and outlet, d_p (Table 1; Eq. 5, 8)">
      <Real declaredType="Length" start="19.95e-3" min="0"/>
    </ScalarVariable>
    <!-- 50 -->
    <ScalarVariable name="damper.l_p" valueReference="1104" causality="parameter" variability="fixed" initial="exact"
        description="Length of the clearance d_p, l_p (Table 1; Eq. 5)">
      <Real declaredType="Length" start="12e-3" min="0"/>
    </ScalarVariable>
    <!-- 51 -->
    <ScalarVariable name="damper.delta_p" valueReference="1105" causality="parameter" variability="fixed" initial="exact"
        description="Radial height of the clearance d_p, delta_p (Table 1: 30 um; Fig. 6 varies it 20 to 40 um; Eq. 5)">
      <Real declaredType="Length" displayUnit="um" nominal="1e-5" start="30e-6" min="0"/>
    </ScalarVariable>
    <!-- 52 -->
    <ScalarVariable name="damper.V_p0" valueReference="1106" causality="parameter" variability="fixed" initial="exact"
        description="Damping-chamber volume at x = 0, V_p0 (Table 1: 0.4 cm3; Eq. 13)">
      <Real declaredType="Volume" start="0.4e-6" min="0"/>
    </ScalarVariable>

    <!-- ================= meter.: metering needle (1200..), paper Table 1 ================= -->
    <!-- 53 -->
    <ScalarVariable name="meter.d_c" valueReference="1200" causality="parameter" variability="fixed" initial="exact"
        description="Seat diameter of the metering orifice, d_c (Table 1; Eq. 3)">
      <Real declaredType="Length" start="5.5e-3" min="0"/>
    </ScalarVariable>
    <!-- 54 -->
    <ScalarVariable name="meter.theta_c" valueReference="1201" causality="parameter" variability="fixed" initial="exact"
        description="Half cone angle of the metering needle, theta_c (Table 1: 20 deg; Eq. 3)">
      <Real declaredType="Angle" start="0.3490658503988659" min="0" max="1.5707963267948966"/>
    </ScalarVariable>
    <!-- 55 -->
    <ScalarVariable name="meter.V_c0" valueReference="1202" causality="parameter" variability="fixed" initial="exact"
        description="Valve-chamber volume at x = 0, V_c0 (Table 1: 4 cm3; Eq. 12)">
      <Real declaredType="Volume" start="4e-6" min="0"/>
    </ScalarVariable>
    <!-- 56 -->
    <ScalarVariable name="meter.c_dc" valueReference="1203" causality="parameter" variability="fixed" initial="exact"
        description="Discharge coefficient of the metering orifice, c_dc (Eq. 3; not in the paper: 0.70, conical needle seat)">
      <Real declaredType="Dimensionless" start="0.70" min="0" max="1"/>
    </ScalarVariable>

    <!-- ================= fluid.: water at 27.5 degC (1300..) ================= -->
    <!-- 57 -->
    <ScalarVariable name="fluid.rho" valueReference="1300" causality="parameter" variability="fixed" initial="exact"
        description="Density of the water, rho (Eq. 1-3, 10; water at 27.5 degC, the rig ran at 25 to 30 degC); used with fluid.properties = 0">
      <Real declaredType="Density" start="996.4" min="0"/>
    </ScalarVariable>
    <!-- 58 -->
    <ScalarVariable name="fluid.mu" valueReference="1301" causality="parameter" variability="fixed" initial="exact"
        description="Dynamic viscosity of the water, mu (Eq. 4, 5; water at 27.5 degC); used with fluid.properties = 0">
      <Real declaredType="DynamicViscosity" start="0.841e-3" min="0"/>
    </ScalarVariable>
    <!-- 59 -->
    <ScalarVariable name="fluid.beta" valueReference="1302" causality="parameter" variability="fixed" initial="exact"
        description="Bulk modulus of the water, beta (Eq. 11-13; water at 27.5 degC, no entrained air); used with fluid.properties = 0">
      <Real declaredType="BulkModulus" start="2.2e9" min="0"/>
    </ScalarVariable>
    <!-- 60 -->
    <ScalarVariable name="fluid.p_vap" valueReference="1303" causality="parameter" variability="fixed" initial="exact"
        description="Vapour pressure of the water, absolute, p_vap (cavitation indices; floor of the chamber pressures with model.chamber_cavitation); used with fluid.properties = 0">
      <Real declaredType="Pressure" displayUnit="kPa" nominal="1e3" start="3700" min="0"/>
    </ScalarVariable>

    <!-- ================= solver. (1400..) ================= -->
    <!-- 61 -->
    <ScalarVariable name="solver.rtol" valueReference="1400" causality="parameter" variability="fixed" initial="exact"
        description="Relative tolerance of the adaptive implicit integrator (solver.method = 1)">
      <Real declaredType="Dimensionless" nominal="1e-6" start="1e-6" min="1e-12" max="1e-2"/>
    </ScalarVariable>
    <!-- 62 -->
    <ScalarVariable name="solver.method" valueReference="1401" causality="parameter" variability="fixed" initial="exact"
        description="Integrator: 1 adaptive implicit (L-stable Radau IIA), 2 fixed-step classical Runge-Kutta of order 4 as in the paper">
      <Integer start="1" min="1" max="2"/>
    </ScalarVariable>
    <!-- 63 -->
    <ScalarVariable name="solver.h_fixed" valueReference="1402" causality="parameter" variability="fixed" initial="exact"
        description="Step of the fixed-step Runge-Kutta integrator (solver.method = 2; the paper used 1 us)">
      <Real declaredType="Time" displayUnit="us" nominal="1e-6" start="1e-6" min="1e-9" max="1e-3"/>
    </ScalarVariable>
    <!-- 64 -->
    <ScalarVariable name="solver.p_tr" valueReference="1403" causality="parameter" variability="fixed" initial="exact"
        description="Transition pressure of the regularised signed square root of the orifice laws, S(dp) = dp/(dp^2 + p_tr^2)^(1/4) (Eq. 1-3, 10)">
      <Real declaredType="Pressure" displayUnit="kPa" nominal="1e3" start="1000" min="1e-3"/>
    </ScalarVariable>

    <!-- ================= model.: equation switches (1500..) ================= -->
    <!-- 65 -->
    <ScalarVariable name="model.eq9_literal" valueReference="1500" causality="parameter" variability="fixed" initial="exact"
        description="Eq. 9 as printed, with throttle 2 drop p_m - p_d; false: p_m - p_c, consistent with Eq. 2 and 10">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- 66 -->
    <ScalarVariable name="model.eq14_literal" valueReference="1501" causality="parameter" variability="fixed" initial="exact"
        description="Eq. 14 as printed, q_d = q_c + q_p + A_p dx/dt; false: A_d dx/dt, which conserves volume">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- 67 -->
    <ScalarVariable name="model.chamber_cavitation" valueReference="1502" causality="parameter" variability="fixed" initial="exact"
        description="Keep every chamber pressure at or above fluid.p_vap, the missing volume being vapour that collapses again; false: Eq. 11-13 as printed">
      <Boolean start="false"/>
    </ScalarVariable>

    <!-- ================= init. (1600..) ================= -->
    <!-- 68 -->
    <ScalarVariable name="init.steady" valueReference="1600" causality="parameter" variability="fixed" initial="exact"
        description="Start from the steady state for the inputs at start time; false: spool at rest on the left stop, all chamber pressures equal to p_d">
      <Boolean start="true"/>
    </ScalarVariable>

    <!-- ================= fluid.: water properties from its temperature (1300..) =================
         Appended after the other variables so that the positions ModelStructure refers to stay. -->
    <!-- 69 -->
    <ScalarVariable name="fluid.properties" valueReference="1304" causality="parameter" variability="fixed" initial="exact"
        description="Source of the water properties: 0 the constants fluid.rho, fluid.mu, fluid.beta and fluid.p_vap (the paper's, default); 1 liquid water at fluid.T and fluid.p_ref from IAPWS-IF97 (density, isentropic bulk modulus, vapour pressure) and the IAPWS 2008 viscosity formulation">
      <Integer start="0" min="0" max="1"/>
    </ScalarVariable>
    <!-- 70 -->
    <ScalarVariable name="fluid.T" valueReference="1305" causality="parameter" variability="fixed" initial="exact"
        description="Water temperature for fluid.properties = 1 (IF97 region 1: 273.15 to 623.15 K, liquid at fluid.p_ref); start 27.5 degC, the middle of the rig's 25 to 30 degC">
      <Real declaredType="ThermodynamicTemperature" start="300.65" min="273.15" max="623.15"/>
    </ScalarVariable>
    <!-- 71 -->
    <ScalarVariable name="fluid.p_ref" valueReference="1306" causality="parameter" variability="fixed" initial="exact"
        description="Absolute pressure at which fluid.properties = 1 evaluates the water properties, constant over the run (from 1 to 14 MPa the bulk modulus rises by 3.4 %, the density by 0.6 %)">
      <Real declaredType="Pressure" start="1e6" min="0" max="1e8"/>
    </ScalarVariable>
    <!-- ================= continuous states (160..) and their derivatives (170..) ================= -->
    <!-- The state vector of Model Exchange: x, v, psi_m, psi_c, psi_p, then the volume
         integrals vol_u, vol_d, vol_work. -->
    <!-- 72 -->
    <ScalarVariable name="psi_m" valueReference="160" causality="local" variability="continuous" initial="calculated"
        description="State of the intermediate chamber: its pressure while it holds liquid; below fluid.p_vap while cavitating, the vapour volume scaled as a pressure (docs/MODEL.md)">
      <Real declaredType="Pressure"/>
    </ScalarVariable>
    <!-- 73 -->
    <ScalarVariable name="psi_c" valueReference="161" causality="local" variability="continuous" initial="calculated"
        description="State of the valve chamber (as psi_m)">
      <Real declaredType="Pressure"/>
    </ScalarVariable>
    <!-- 74 -->
    <ScalarVariable name="psi_p" valueReference="162" causality="local" variability="continuous" initial="calculated"
        description="State of the damping chamber (as psi_m)">
      <Real declaredType="Pressure"/>
    </ScalarVariable>
    <!-- 75 -->
    <ScalarVariable name="vol_work" valueReference="163" causality="local" variability="continuous" initial="calculated"
        description="Integral of the chambers' volume-change term sum A_i psi_i v / beta since initialization (the part of d/dt(V psi / beta) that is not compression); vol_stored subtracts it">
      <Real declaredType="Volume" nominal="1e-8"/>
    </ScalarVariable>
    <!-- 76 -->
    <ScalarVariable name="der(x)" valueReference="170" causality="local" variability="continuous" initial="calculated"
        description="dx/dt">
      <Real declaredType="Velocity" derivative="6"/>
    </ScalarVariable>
    <!-- 77 -->
    <ScalarVariable name="der(v)" valueReference="171" causality="local" variability="continuous" initial="calculated"
        description="dv/dt (Eq. 6)">
      <Real unit="m/s2" derivative="7"/>
    </ScalarVariable>
    <!-- 78 -->
    <ScalarVariable name="der(psi_m)" valueReference="172" causality="local" variability="continuous" initial="calculated"
        description="dpsi_m/dt (Eq. 11)">
      <Real unit="Pa/s" nominal="1e9" derivative="72"/>
    </ScalarVariable>
    <!-- 79 -->
    <ScalarVariable name="der(psi_c)" valueReference="173" causality="local" variability="continuous" initial="calculated"
        description="dpsi_c/dt (Eq. 12)">
      <Real unit="Pa/s" nominal="1e9" derivative="73"/>
    </ScalarVariable>
    <!-- 80 -->
    <ScalarVariable name="der(psi_p)" valueReference="174" causality="local" variability="continuous" initial="calculated"
        description="dpsi_p/dt (Eq. 13)">
      <Real unit="Pa/s" nominal="1e9" derivative="74"/>
    </ScalarVariable>
    <!-- 81 -->
    <ScalarVariable name="der(vol_u)" valueReference="175" causality="local" variability="continuous" initial="calculated"
        description="dvol_u/dt = q_u">
      <Real declaredType="VolumeFlowRate" derivative="23"/>
    </ScalarVariable>
    <!-- 82 -->
    <ScalarVariable name="der(vol_d)" valueReference="176" causality="local" variability="continuous" initial="calculated"
        description="dvol_d/dt = q_d">
      <Real declaredType="VolumeFlowRate" derivative="24"/>
    </ScalarVariable>
    <!-- 83 -->
    <ScalarVariable name="der(vol_work)" valueReference="177" causality="local" variability="continuous" initial="calculated"
        description="dvol_work/dt">
      <Real declaredType="VolumeFlowRate" derivative="75"/>
    </ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <!-- dependencies: the knowns each unknown depends on, by ScalarVariable index. In
         continuous time: the inputs 1 p_u, 2 p_d, 3 h_c and the states 6 x, 7 v, 72 psi_m,
         73 psi_c, 74 psi_p, 23 vol_u, 24 vol_d, 75 vol_work. In initialization (init.steady
         solves for the steady state): the inputs and the parameters 27 to 71 that change the
         initial values; the spool starts at rest, so v, the volume integrals and the
         derivatives that are zero at rest depend on none. Each list is the union over the
         modes (moving, on either stop, stuck; the printed Eq. 9 and 14; water from the
         temperature) and over equal and unequal throttle overlaps (equal ones cancel psi_m
         from F_s and make r_m 0.5); tests/fmu_model_exchange.rs detects the lists by
         perturbing each known through the C API, counting moves beyond round-off
         (fmus/common/me_checks.rs), and requires exactly these. -->
    <Outputs>
      <Unknown index="4" dependencies="2 3 7 73 74" dependenciesKind="dependent dependent dependent dependent dependent"/> <!-- q_d -->
      <Unknown index="5" dependencies="1 6 7 72" dependenciesKind="dependent dependent dependent dependent"/> <!-- q_u -->
      <Unknown index="6" dependencies="6" dependenciesKind="dependent"/> <!-- x -->
      <Unknown index="7" dependencies="7" dependenciesKind="dependent"/> <!-- v -->
      <Unknown index="8" dependencies="72" dependenciesKind="dependent"/> <!-- p_m -->
      <Unknown index="9" dependencies="73" dependenciesKind="dependent"/> <!-- p_c -->
      <Unknown index="10" dependencies="74" dependenciesKind="dependent"/> <!-- p_p -->
      <Unknown index="11" dependencies="2 73" dependenciesKind="constant dependent"/> <!-- dp_c -->
      <Unknown index="12" dependencies="1 72 73" dependenciesKind="dependent dependent dependent"/> <!-- r_m -->
      <Unknown index="13" dependencies="1 72" dependenciesKind="dependent dependent"/> <!-- sigma_1 -->
      <Unknown index="14" dependencies="72 73" dependenciesKind="dependent dependent"/> <!-- sigma_2 -->
      <Unknown index="15" dependencies="2 73" dependenciesKind="dependent dependent"/> <!-- sigma_c -->
      <Unknown index="16" dependencies="1 6 72" dependenciesKind="dependent dependent dependent"/> <!-- q_1 -->
      <Unknown index="17" dependencies="6 72 73" dependenciesKind="dependent dependent dependent"/> <!-- q_2 -->
      <Unknown index="18" dependencies="2 3 73" dependenciesKind="dependent dependent dependent"/> <!-- q_c -->
      <Unknown index="19" dependencies="73 74" dependenciesKind="dependent dependent"/> <!-- q_t -->
      <Unknown index="20" dependencies="2 74" dependenciesKind="fixed dependent"/> <!-- q_p -->
      <Unknown index="21" dependencies="1 2 6 72 73" dependenciesKind="dependent dependent dependent dependent dependent"/> <!-- F_s -->
      <Unknown index="22" dependencies="7" dependenciesKind="dependent"/> <!-- F_d -->
      <Unknown index="23" dependencies="23" dependenciesKind="dependent"/> <!-- vol_u -->
      <Unknown index="24" dependencies="24" dependenciesKind="dependent"/> <!-- vol_d -->
      <Unknown index="25" dependencies="6 72 73 74 75" dependenciesKind="dependent dependent dependent dependent dependent"/> <!-- vol_stored -->
      <Unknown index="26" dependencies=""/> <!-- contact -->
    </Outputs>
    <Derivatives>
      <Unknown index="76" dependencies="7"/> <!-- der(x) -->
      <Unknown index="77" dependencies="1 2 6 7 72 73 74"/> <!-- der(v) -->
      <Unknown index="78" dependencies="1 6 72 73"/> <!-- der(psi_m) -->
      <Unknown index="79" dependencies="2 3 6 7 72 73 74"/> <!-- der(psi_c) -->
      <Unknown index="80" dependencies="2 6 7 73 74"/> <!-- der(psi_p) -->
      <Unknown index="81" dependencies="1 6 7 72"/> <!-- der(vol_u) -->
      <Unknown index="82" dependencies="2 3 7 73 74"/> <!-- der(vol_d) -->
      <Unknown index="83" dependencies="7"/> <!-- der(vol_work) -->
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="4" dependencies="1 2 3 27 28 29 30 31 32 33 34 35 39 40 41 45 46 47 48 49 50 51 53 54 56 57 58 64 65 68 69 70 71"/> <!-- q_d -->
      <Unknown index="5" dependencies="1 2 3 27 28 29 30 31 32 33 34 35 39 40 41 45 46 47 48 49 50 51 53 54 56 57 58 64 65 68 69 70 71"/> <!-- q_u -->
      <Unknown index="6" dependencies="1 2 3 27 28 29 30 31 32 33 34 35 39 40 41 45 46 47 48 49 50 51 53 54 56 57 58 64 65 68 69 70 71"/> <!-- x -->
      <Unknown index="7" dependencies=""/> <!-- v -->
      <Unknown index="8" dependencies="1 2 3 27 28 29 30 31 32 33 34 35 39 40 41 45 46 47 48 49 50 51 53 54 56 57 58 64 65 68 69 70 71"/> <!-- p_m -->
      <Unknown index="9" dependencies="1 2 3 27 28 29 30 31 32 33 34 35 39 40 41 45 46 47 48 49 50 51 53 54 56 57 58 64 65 68 69 70 71"/> <!-- p_c -->
      <Unknown index="10" dependencies="1 2 3 27 28 29 30 31 32 33 34 35 39 40 41 45 46 47 48 49 50 51 53 54 56 57 58 64 65 68 69 70 71"/> <!-- p_p -->
      <Unknown index="11" dependencies="1 2 3 27 28 29 30 31 32 33 34 35 39 40 41 45 46 47 48 49 50 51 53 54 56 57 58 64 65 68 69 70 71"/> <!-- dp_c -->
      <Unknown index="12" dependencies="1 2 3 27 28 29 30 31 32 33 34 35 39 40 41 45 46 47 48 49 50 51 53 54 56 57 58 64 65 68 69 70 71"/> <!-- r_m -->
      <Unknown index="13" dependencies="1 2 3 27 28 29 30 31 32 33 34 35 39 40 41 45 46 47 48 49 50 51 53 54 56 57 58 60 64 65 68 69 70 71"/> <!-- sigma_1 -->
      <Unknown index="14" dependencies="1 2 3 27 28 29 30 31 32 33 34 35 39 40 41 45 46 47 48 49 50 51 53 54 56 57 58 60 64 65 68 69 70 71"/> <!-- sigma_2 -->
      <Unknown index="15" dependencies="1 2 3 27 28 29 30 31 32 33 34 35 39 40 41 45 46 47 48 49 50 51 53 54 56 57 58 60 64 65 68 69 70 71"/> <!-- sigma_c -->
      <Unknown index="16" dependencies="1 2 3 27 28 29 30 31 32 33 34 35 39 40 41 45 46 47 48 49 50 51 53 54 56 57 58 64 65 68 69 70 71"/> <!-- q_1 -->
      <Unknown index="17" dependencies="1 2 3 27 28 29 30 31 32 33 34 35 39 40 41 45 46 47 48 49 50 51 53 54 56 57 58 64 65 68 69 70 71"/> <!-- q_2 -->
      <Unknown index="18" dependencies="1 2 3 27 28 29 30 31 32 33 34 35 39 40 41 45 46 47 48 49 50 51 53 54 56 57 58 64 65 68 69 70 71"/> <!-- q_c -->
      <Unknown index="19" dependencies="1 2 3 27 28 29 30 31 32 33 34 35 39 40 41 45 46 47 48 49 50 51 53 54 56 57 58 64 65 68 69 70 71"/> <!-- q_t -->
      <Unknown index="20" dependencies="1 2 3 27 28 29 30 31 32 33 34 35 39 40 41 45 46 47 48 49 50 51 53 54 56 57 58 64 65 68 69 70 71"/> <!-- q_p -->
      <Unknown index="21" dependencies="1 2 3 27 28 29 30 31 32 33 34 35 39 40 41 45 46 47 48 49 50 51 53 54 56 57 58 64 65 68 69 70 71"/> <!-- F_s -->
      <Unknown index="22" dependencies=""/> <!-- F_d -->
      <Unknown index="23" dependencies=""/> <!-- vol_u -->
      <Unknown index="24" dependencies=""/> <!-- vol_d -->
      <Unknown index="25" dependencies=""/> <!-- vol_stored -->
      <Unknown index="26" dependencies=""/> <!-- contact -->
      <Unknown index="72" dependencies="1 2 3 27 28 29 30 31 32 33 34 35 39 40 41 45 46 47 48 49 50 51 53 54 56 57 58 64 65 68 69 70 71"/> <!-- psi_m -->
      <Unknown index="73" dependencies="1 2 3 27 28 29 30 31 32 33 34 35 39 40 41 45 46 47 48 49 50 51 53 54 56 57 58 64 65 68 69 70 71"/> <!-- psi_c -->
      <Unknown index="74" dependencies="1 2 3 27 28 29 30 31 32 33 34 35 39 40 41 45 46 47 48 49 50 51 53 54 56 57 58 64 65 68 69 70 71"/> <!-- psi_p -->
      <Unknown index="75" dependencies=""/> <!-- vol_work -->
      <Unknown index="76" dependencies=""/> <!-- der(x) -->
      <Unknown index="77" dependencies="1 2 3 27 28 29 30 31 32 33 34 35 36 37 39 40 41 44 45 46 47 48 49 50 51 53 54 56 57 58 64 65 68 69 70 71"/> <!-- der(v) -->
      <Unknown index="78" dependencies="1 2 3 27 28 29 30 31 32 33 34 35 38 39 40 41 45 46 47 48 49 50 51 53 54 56 57 58 59 64 65 68 69 70 71"/> <!-- der(psi_m) -->
      <Unknown index="79" dependencies="1 2 3 27 28 29 30 31 32 33 34 35 39 40 41 45 46 47 48 49 50 51 53 54 55 56 57 58 59 64 65 68 69 70 71"/> <!-- der(psi_c) -->
      <Unknown index="80" dependencies="1 2 3 27 28 29 30 31 32 33 34 35 39 40 41 45 46 47 48 49 50 51 52 53 54 56 57 58 59 64 65 68 69 70 71"/> <!-- der(psi_p) -->
      <Unknown index="81" dependencies="1 2 3 27 28 29 30 31 32 33 34 35 39 40 41 45 46 47 48 49 50 51 53 54 56 57 58 64 65 68 69 70 71"/> <!-- der(vol_u) -->
      <Unknown index="82" dependencies="1 2 3 27 28 29 30 31 32 33 34 35 39 40 41 45 46 47 48 49 50 51 53 54 56 57 58 64 65 68 69 70 71"/> <!-- der(vol_d) -->
      <Unknown index="83" dependencies=""/> <!-- der(vol_work) -->
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
