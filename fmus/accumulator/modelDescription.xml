<?xml version="1.0" encoding="UTF-8"?>
<!--
  Accumulator: the single source of the FMU's variables, value references, units and start
  values (defaults). build.rs generates the Rust accessors from this file (crates/fmi2-build);
  fmu-pack packs it and renders the documentation from it.

  The guid is a hash of this file: after editing, run fmu-pack's update-guid command (all
  FMUs, or this one selected with its fmu option and the name Accumulator; the exact command
  is in docs/RIG.md and in the build error).

  Value references:   1..  inputs     100..  outputs
                   1000..  gas.       1100..  line.     1200..  fluid.
                   1300..  init.      1400..  solver.
                    200..  state S    300..  state derivatives

  ModelStructure refers to variables by their position in ModelVariables (1-based); the
  positions are written in a comment before each variable. Keep them in step.
-->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="Accumulator"
  guid="{53cc4afa-1df9-863c-9fe6-9a15f4a91a64}"
  description="Pressure node of the paper's test rig (Section 4.1, Fig. 7): the line between pump, bypass and test valve with the pump's gas-charged accumulator; compressible line volume plus polytropic gas above the precharge pressure, optionally with a linearly implicit outflow"
  author="pc-flow-control-valve developers"
  version="0.1.0"
  license="MIT OR Apache-2.0"
  generationTool="hand-written, checked by fmi2-build"
  generationDateAndTime="2026-12-13T00:00:00Z"
  variableNamingConvention="structured"
  numberOfEventIndicators="1">

  <ModelExchange
    modelIdentifier="Accumulator"
    needsExecutionTool="false"
    completedIntegratorStepNotNeeded="true"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="true"/>

  <CoSimulation
    modelIdentifier="Accumulator"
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
    <ScalarVariable name="q_in" valueReference="1" causality="input" variability="continuous"
        description="Flow into the node (the pump's delivery)">
      <Real declaredType="VolumeFlowRate" start="0"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="q_out1" valueReference="2" causality="input" variability="continuous"
        description="First flow out of the node (the test valve's inlet flow q_u), at the node pressure of the step start">
      <Real declaredType="VolumeFlowRate" start="0"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="q_out2" valueReference="3" causality="input" variability="continuous"
        description="Second flow out of the node (the bypass flow), at the node pressure of the step start">
      <Real declaredType="VolumeFlowRate" start="0"/>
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
  </ModelVariables>

  <ModelStructure>
    <!-- dependencies: the knowns each unknown depends on, by ScalarVariable index. In
         continuous time: the inputs 1 q_in, 2 q_out1, 3 q_out2 (4 dq_dp only shapes the
         Co-Simulation step) and the states 7 vol_in, 18 S. In initialization: the inputs and
         the parameters 11 to 16. The union over the modes (gas compressed, below the
         precharge); tests/model_exchange.rs detects them by perturbing each known through
         the C API and requires exactly these lists. -->
    <Outputs>
      <Unknown index="5" dependencies="18" dependenciesKind="dependent"/> <!-- p -->
      <Unknown index="6" dependencies="18" dependenciesKind="dependent"/> <!-- vol_stored -->
      <Unknown index="7" dependencies="7" dependenciesKind="dependent"/> <!-- vol_in -->
      <Unknown index="8" dependencies="7 18" dependenciesKind="dependent dependent"/> <!-- vol_out -->
      <Unknown index="9" dependencies="18" dependenciesKind="dependent"/> <!-- V_gas -->
      <Unknown index="10" dependencies="18" dependenciesKind="dependent"/> <!-- C -->
    </Outputs>
    <Derivatives>
      <Unknown index="19" dependencies="1 2 3"/> <!-- der(S) -->
      <Unknown index="20" dependencies="1"/> <!-- der(vol_in) -->
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="5" dependencies="16"/> <!-- p -->
      <Unknown index="6" dependencies=""/> <!-- vol_stored -->
      <Unknown index="7" dependencies=""/> <!-- vol_in -->
      <Unknown index="8" dependencies=""/> <!-- vol_out -->
      <Unknown index="9" dependencies="11 12 13 16"/> <!-- V_gas -->
      <Unknown index="10" dependencies="11 12 13 14 15 16"/> <!-- C -->
      <Unknown index="18" dependencies="11 12 13 14 15 16"/> <!-- S -->
      <Unknown index="19" dependencies="1 2 3"/> <!-- der(S) -->
      <Unknown index="20" dependencies="1"/> <!-- der(vol_in) -->
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
