<?xml version="1.0" encoding="UTF-8"?>
<!--
  AccumulatorQ: the Q-type (TLM) variant of Accumulator, derived from
  fmus/accumulator/modelDescription.xml by crates/q-type (q_type::description): do not edit. `cargo test -p accumulator-q` checks it;
  with BLESS=1 it rewrites it. Its ports take the wave variable c and the impedance Zc of
  the connected line end and give back the pressure p = c + Zc q and the flow q
  delivered into the line; every other variable is Accumulator's.
-->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="AccumulatorQ"
  guid="{86e19ba7-1ee2-8492-8187-5428c42fcf33}"
  description="Q-type variant for transmission-line (TLM) coupling, the ports solved for p = c + Zc q: Pressure node of the paper's test rig (Section 4.1, Fig. 7): the line between pump, bypass and test valve with the pump's gas-charged accumulator; compressible line volume plus polytropic gas above the precharge pressure, optionally with a linearly implicit outflow"
  author="pc-flow-control-valve developers"
  version="0.1.0"
  license="MIT OR Apache-2.0"
  generationTool="hand-written, checked by fmi2-build"
  generationDateAndTime="2026-12-13T00:00:00Z"
  variableNamingConvention="structured"
  numberOfEventIndicators="1">

  <ModelExchange
    modelIdentifier="AccumulatorQ"
    needsExecutionTool="false"
    completedIntegratorStepNotNeeded="true"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="true"/>

  <CoSimulation
    modelIdentifier="AccumulatorQ"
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
    <Unit name="Pa.s/m3">
      <BaseUnit kg="1" m="-4" s="-1"/>
    </Unit>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
      <DisplayUnit name="MPa" factor="1e-6"/>
      <DisplayUnit name="bar" factor="1e-5"/>
      <DisplayUnit name="GPa" factor="1e-9"/>
    </Unit>
    <Unit name="m3/s">
      <BaseUnit m="3" s="-1"/>
      <DisplayUnit name="L/min" factor="60000"/>
    </Unit>
    <Unit name="m3">
      <BaseUnit m="3"/>
      <DisplayUnit name="cm3" factor="1e6"/>
      <DisplayUnit name="L" factor="1000"/>
    </Unit>
    <Unit name="m3/Pa">
      <BaseUnit m="4" s="2" kg="-1"/>
      <DisplayUnit name="cm3/MPa" factor="1e12"/>
    </Unit>
    <Unit name="m3/(s.Pa)">
      <BaseUnit m="4" s="1" kg="-1"/>
      <DisplayUnit name="L/(min.MPa)" factor="6e10"/>
    </Unit>
  </UnitDefinitions>

  <TypeDefinitions>
    <SimpleType name="Pressure" description="Absolute pressure, or a pressure difference">
      <Real quantity="Pressure" unit="Pa" displayUnit="MPa" nominal="1e6"/>
    </SimpleType>
    <SimpleType name="VolumeFlowRate">
      <Real quantity="VolumeFlowRate" unit="m3/s" displayUnit="L/min" nominal="1e-4"/>
    </SimpleType>
    <SimpleType name="Volume">
      <Real quantity="Volume" unit="m3" displayUnit="L" nominal="1e-4"/>
    </SimpleType>
    <SimpleType name="Compliance" description="Stored volume per pressure">
      <Real unit="m3/Pa" displayUnit="cm3/MPa" nominal="1e-12"/>
    </SimpleType>
    <SimpleType name="Conductance" description="Flow per pressure difference">
      <Real unit="m3/(s.Pa)" displayUnit="L/(min.MPa)" nominal="1e-10"/>
    </SimpleType>
    <SimpleType name="BulkModulus">
      <Real quantity="BulkModulus" unit="Pa" displayUnit="GPa" nominal="1e9"/>
    </SimpleType>
    <SimpleType name="Dimensionless">
      <Real unit="1" nominal="1"/>
    </SimpleType>
  </TypeDefinitions>

  <LogCategories>
    <Category name="logStatusWarning" description="Calls that return fmi2Warning, with the reason"/>
    <Category name="logStatusDiscard" description="Steps that return fmi2Discard: the integrator failed, or the pressure would fall below zero (explicit coupling with a step too large for the node)"/>
    <Category name="logStatusError" description="Calls that return fmi2Error: invalid arguments, calls in the wrong state"/>
    <Category name="logStatusFatal" description="Calls that return fmi2Fatal (the instance is unusable)"/>
    <Category name="logAll" description="Every message of every category"/>
  </LogCategories>

  <DefaultExperiment startTime="0" stopTime="1" stepSize="1e-3" tolerance="1e-6"/>

  <ModelVariables>
    <!-- ================= inputs (1..) ================= -->
    <!-- 1 -->
    <ScalarVariable name="q_in" valueReference="1" causality="output" variability="continuous" initial="calculated"
        description="Flow into the node (the pump's delivery); at the Q-type port pump: the flow from pump.q = (p - pump.c) / pump.Zc">
      <Real declaredType="VolumeFlowRate"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="q_out1" valueReference="2" causality="output" variability="continuous" initial="calculated"
        description="First flow out of the node (the test valve's inlet flow q_u), at the node pressure of the step start; at the Q-type port valve: the flow from valve.q = (p - valve.c) / valve.Zc">
      <Real declaredType="VolumeFlowRate"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="q_out2" valueReference="3" causality="output" variability="continuous" initial="calculated"
        description="Second flow out of the node (the bypass flow), at the node pressure of the step start; at the Q-type port bypass: the flow from bypass.q = (p - bypass.c) / bypass.Zc">
      <Real declaredType="VolumeFlowRate"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="dq_dp" valueReference="4" causality="input" variability="continuous"
        description="Sensitivity d(q_out1 + q_out2)/dp of the outflows to the node pressure, for linearly implicit coupling: within a Co-Simulation step the outflow is q_out1 + q_out2 + dq_dp (p - p_start); 0 holds the outflows as given (explicit). Not used by Model Exchange, where the importer's integrator couples the node">
      <Real declaredType="Conductance" start="0" min="0"/>
    </ScalarVariable>

    <!-- ================= outputs (100..) ================= -->
    <!-- 5 -->
    <ScalarVariable name="p" valueReference="100" causality="output" variability="continuous" initial="calculated"
        description="Node pressure, absolute (its first time derivative is available through fmi2GetRealOutputDerivatives)">
      <Real declaredType="Pressure"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="vol_stored" valueReference="101" causality="output" variability="continuous" initial="calculated"
        description="Liquid stored in the node since the start (line compression and accumulator), S(p) - S(init.p)">
      <Real declaredType="Volume"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="vol_in" valueReference="102" causality="output" variability="continuous" initial="calculated"
        description="Volume taken in through q_in since the start">
      <Real declaredType="Volume"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="vol_out" valueReference="103" causality="output" variability="continuous" initial="calculated"
        description="Volume given out since the start, q_out1 + q_out2 and the linearisation term, so that vol_in - vol_out = vol_stored exactly">
      <Real declaredType="Volume"/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="V_gas" valueReference="104" causality="output" variability="continuous" initial="calculated"
        description="Gas volume of the accumulator, V_0 (p_pre / p)^(1/n) above the precharge pressure, V_0 below">
      <Real declaredType="Volume"/>
    </ScalarVariable>
    <!-- 10 -->
    <ScalarVariable name="C" valueReference="105" causality="output" variability="continuous" initial="calculated"
        description="Compliance of the node dS/dp = line.V / beta + V_gas / (n p) above precharge: with the outflows' dq_dp it sets the explicit coupling's stability limit, step below 2 C / dq_dp">
      <Real declaredType="Compliance"/>
    </ScalarVariable>

    <!-- ================= gas. (1000..) ================= -->
    <!-- 11 -->
    <ScalarVariable name="gas.p_pre" valueReference="1000" causality="parameter" variability="fixed" initial="exact"
        description="Precharge pressure of the accumulator, absolute (1 MPa gauge: the accumulator damps the pump's ripple over the whole test range above it)">
      <Real declaredType="Pressure" start="1.1e6" min="0"/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="gas.V_0" valueReference="1001" causality="parameter" variability="fixed" initial="exact"
        description="Gas volume at the precharge pressure (the accumulator's size; 0: no accumulator)">
      <Real declaredType="Volume" start="1.6e-4" min="0"/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="gas.n" valueReference="1002" causality="parameter" variability="fixed" initial="exact"
        description="Polytropic exponent of the gas, p V^n constant (1 isothermal, 1.4 adiabatic nitrogen)">
      <Real declaredType="Dimensionless" start="1.4" min="1" max="1.7"/>
    </ScalarVariable>

    <!-- ================= line. (1100..) ================= -->
    <!-- 14 -->
    <ScalarVariable name="line.V" valueReference="1100" causality="parameter" variability="fixed" initial="exact"
        description="Liquid volume of the line between pump, bypass and test valve, with the ports (0.1 L: about 1 m of 12 mm bore)">
      <Real declaredType="Volume" start="1e-4" min="0"/>
    </ScalarVariable>

    <!-- ================= fluid. (1200..) ================= -->
    <!-- 15 -->
    <ScalarVariable name="fluid.beta" valueReference="1200" causality="parameter" variability="fixed" initial="exact"
        description="Bulk modulus of the water (as the PC valve FMU)">
      <Real declaredType="BulkModulus" start="2.2e9" min="0"/>
    </ScalarVariable>

    <!-- ================= init. (1300..) ================= -->
    <!-- 16 -->
    <ScalarVariable name="init.p" valueReference="1300" causality="parameter" variability="fixed" initial="exact"
        description="Node pressure at the start, absolute">
      <Real declaredType="Pressure" start="101325" min="0"/>
    </ScalarVariable>

    <!-- ================= solver. (1400..) ================= -->
    <!-- 17 -->
    <ScalarVariable name="solver.rtol" valueReference="1400" causality="parameter" variability="fixed" initial="exact"
        description="Relative tolerance of the Radau IIA integrator (the importer's tolerance replaces it)">
      <Real declaredType="Dimensionless" start="1e-6" min="0" max="1e-2"/>
    </ScalarVariable>

    <!-- ================= the state (200..) and the state derivatives (300..) ================= -->
    <!-- 18 -->
    <ScalarVariable name="S" valueReference="200" causality="local" variability="continuous" initial="calculated"
        description="Stored volume counted from the state at the precharge pressure, S(p) (negative below precharge): the node's continuous state, with vol_in">
      <Real declaredType="Volume" nominal="1e-8"/>
    </ScalarVariable>
    <!-- 19 -->
    <ScalarVariable name="der(S)" valueReference="300" causality="local" variability="continuous" initial="calculated"
        description="dS/dt = q_in - q_out1 - q_out2 (Co-Simulation: minus dq_dp (p - p_start) as well)">
      <Real declaredType="VolumeFlowRate" derivative="18"/>
    </ScalarVariable>
    <!-- 20 -->
    <ScalarVariable name="der(vol_in)" valueReference="301" causality="local" variability="continuous" initial="calculated"
        description="dvol_in/dt = q_in">
      <Real declaredType="VolumeFlowRate" derivative="7"/>
    </ScalarVariable>

    <!-- ================= Q-type ports ================= -->
    <!-- 21 -->
    <ScalarVariable name="pump.c" valueReference="900" causality="input" variability="continuous"
        description="Wave variable of the line end at port pump (the line from the pump): the port's pressure is pump.c + pump.Zc pump.q">
      <Real declaredType="Pressure" start="1.01325e5"/>
    </ScalarVariable>
    <!-- 22 -->
    <ScalarVariable name="pump.Zc" valueReference="901" causality="input" variability="continuous"
        description="Impedance of the line end at port pump (0: a pressure source pump.c)">
      <Real unit="Pa.s/m3" nominal="1e10" start="1.2e10" min="0"/>
    </ScalarVariable>
    <!-- 23 -->
    <ScalarVariable name="pump.q" valueReference="902" causality="output" variability="continuous" initial="calculated"
        description="Flow delivered into the line at port pump (the flow input of the line end there)">
      <Real declaredType="VolumeFlowRate"/>
    </ScalarVariable>
    <!-- 24 -->
    <ScalarVariable name="valve.c" valueReference="910" causality="input" variability="continuous"
        description="Wave variable of the line end at port valve (the line to the test valve): the port's pressure is valve.c + valve.Zc valve.q">
      <Real declaredType="Pressure" start="1.01325e5"/>
    </ScalarVariable>
    <!-- 25 -->
    <ScalarVariable name="valve.Zc" valueReference="911" causality="input" variability="continuous"
        description="Impedance of the line end at port valve (0: a pressure source valve.c)">
      <Real unit="Pa.s/m3" nominal="1e10" start="1.2e10" min="0"/>
    </ScalarVariable>
    <!-- 26 -->
    <ScalarVariable name="valve.q" valueReference="912" causality="output" variability="continuous" initial="calculated"
        description="Flow delivered into the line at port valve (the flow input of the line end there)">
      <Real declaredType="VolumeFlowRate"/>
    </ScalarVariable>
    <!-- 27 -->
    <ScalarVariable name="bypass.c" valueReference="920" causality="input" variability="continuous"
        description="Wave variable of the line end at port bypass (the line to the bypass needle valve): the port's pressure is bypass.c + bypass.Zc bypass.q">
      <Real declaredType="Pressure" start="1.01325e5"/>
    </ScalarVariable>
    <!-- 28 -->
    <ScalarVariable name="bypass.Zc" valueReference="921" causality="input" variability="continuous"
        description="Impedance of the line end at port bypass (0: a pressure source bypass.c)">
      <Real unit="Pa.s/m3" nominal="1e10" start="1.2e10" min="0"/>
    </ScalarVariable>
    <!-- 29 -->
    <ScalarVariable name="bypass.q" valueReference="922" causality="output" variability="continuous" initial="calculated"
        description="Flow delivered into the line at port bypass (the flow input of the line end there)">
      <Real declaredType="VolumeFlowRate"/>
    </ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <!-- Dependencies omitted: a port's pressure, and so every output, depends on every input. -->
    <Outputs>
      <Unknown index="1"/>
      <Unknown index="2"/>
      <Unknown index="3"/>
      <Unknown index="5"/> <!-- p -->
      <Unknown index="6"/> <!-- vol_stored -->
      <Unknown index="7"/> <!-- vol_in -->
      <Unknown index="8"/> <!-- vol_out -->
      <Unknown index="9"/> <!-- V_gas -->
      <Unknown index="10"/> <!-- C -->
      <Unknown index="23"/>
      <Unknown index="26"/>
      <Unknown index="29"/>
    </Outputs>
    <Derivatives>
      <Unknown index="19"/> <!-- der(S) -->
      <Unknown index="20"/> <!-- der(vol_in) -->
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="1"/>
      <Unknown index="2"/>
      <Unknown index="3"/>
      <Unknown index="5"/> <!-- p -->
      <Unknown index="6"/> <!-- vol_stored -->
      <Unknown index="7"/> <!-- vol_in -->
      <Unknown index="8"/> <!-- vol_out -->
      <Unknown index="9"/> <!-- V_gas -->
      <Unknown index="10"/> <!-- C -->
      <Unknown index="18"/> <!-- S -->
      <Unknown index="19"/> <!-- der(S) -->
      <Unknown index="20"/> <!-- der(vol_in) -->
      <Unknown index="23"/>
      <Unknown index="26"/>
      <Unknown index="29"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
