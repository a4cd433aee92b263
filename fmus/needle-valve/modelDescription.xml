<?xml version="1.0" encoding="UTF-8"?>
<!--
  NeedleValve: the single source of the FMU's variables, value references, units and start
  values (defaults). build.rs generates the Rust accessors from this file (crates/fmi2-build);
  fmu-pack packs it and renders the documentation from it.

  The guid is a hash of this file: after editing, run fmu-pack's update-guid command (all
  FMUs, or this one selected with its fmu option and the name NeedleValve; the exact command
  is in docs/RIG.md and in the build error).

  Value references:   1..  inputs     100..  outputs     200..  state derivatives
                   1000..  orifice.   1100..  fluid.

  ModelStructure refers to variables by their position in ModelVariables (1-based); the
  positions are written in a comment before each variable. Keep them in step.
-->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="NeedleValve"
  guid="{fef4486b-d569-8812-824a-953ca92d3164}"
  description="Manually set needle valve (the bypass of the paper's test rig, Section 4.1, Fig. 7): turbulent orifice flow through an open area proportional to the opening, with a regularised signed square root"
  author="pc-flow-control-valve developers"
  version="0.1.0"
  license="MIT OR Apache-2.0"
  generationTool="hand-written, checked by fmi2-build"
  generationDateAndTime="2026-12-13T00:00:00Z"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">

  <ModelExchange
    modelIdentifier="NeedleValve"
    needsExecutionTool="false"
    completedIntegratorStepNotNeeded="true"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="true"/>

  <CoSimulation
    modelIdentifier="NeedleValve"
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
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="1000"/>
    </Unit>
    <Unit name="m2">
      <BaseUnit m="2"/>
      <DisplayUnit name="mm2" factor="1e6"/>
    </Unit>
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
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
      <Real quantity="Volume" unit="m3" displayUnit="L" nominal="1e-3"/>
    </SimpleType>
    <SimpleType name="Length">
      <Real quantity="Length" unit="m" displayUnit="mm" nominal="1e-3"/>
    </SimpleType>
    <SimpleType name="Area">
      <Real quantity="Area" unit="m2" displayUnit="mm2" nominal="1e-6"/>
    </SimpleType>
    <SimpleType name="Density">
      <Real quantity="Density" unit="kg/m3" nominal="1e3"/>
    </SimpleType>
    <SimpleType name="Dimensionless">
      <Real unit="1" nominal="1"/>
    </SimpleType>
  </TypeDefinitions>

  <LogCategories>
    <Category name="logStatusWarning" description="Calls that return fmi2Warning, with the reason"/>
    <Category name="logStatusDiscard" description="Steps that return fmi2Discard (inputs that cannot be used over the step)"/>
    <Category name="logStatusError" description="Calls that return fmi2Error: invalid arguments, calls in the wrong state"/>
    <Category name="logStatusFatal" description="Calls that return fmi2Fatal (the instance is unusable)"/>
    <Category name="logAll" description="Every message of every category"/>
  </LogCategories>

  <DefaultExperiment startTime="0" stopTime="1" stepSize="1e-3"/>

  <ModelVariables>
    <!-- ================= inputs (1..) ================= -->
    <!-- 1 -->
    <ScalarVariable name="p_u" valueReference="1" causality="input" variability="continuous"
        description="Inlet (upstream) pressure, absolute">
      <Real declaredType="Pressure" start="101325" min="0" max="5e7"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="p_d" valueReference="2" causality="input" variability="continuous"
        description="Outlet (downstream) pressure, absolute">
      <Real declaredType="Pressure" start="101325" min="0" max="5e7"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="opening" valueReference="3" causality="input" variability="continuous"
        description="Opening of the needle: 0 closed, 1 fully open; the open area is opening * pi orifice.d^2 / 4 (a ramp that would leave [0, 1] within a step is refused)">
      <Real declaredType="Dimensionless" start="1" min="0" max="1"/>
    </ScalarVariable>

    <!-- ================= outputs (100..) ================= -->
    <!-- 4 -->
    <ScalarVariable name="q" valueReference="100" causality="output" variability="continuous" initial="calculated"
        description="Flow from inlet to outlet, c_d A sqrt(2 / rho) R(p_u - p_d), R the regularised signed square root (negative when reversed)">
      <Real declaredType="VolumeFlowRate"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="vol" valueReference="101" causality="output" variability="continuous" initial="calculated"
        description="Volume passed from inlet to outlet since the start, the integral of q">
      <Real declaredType="Volume"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="A" valueReference="102" causality="output" variability="continuous" initial="calculated"
        description="Open area, opening * pi orifice.d^2 / 4">
      <Real declaredType="Area"/>
    </ScalarVariable>

    <!-- ================= orifice. (1000..) ================= -->
    <!-- 7 -->
    <ScalarVariable name="orifice.d" valueReference="1000" causality="parameter" variability="fixed" initial="exact"
        description="Seat bore: the open area at full opening is pi d^2 / 4 (4 mm: about 0.3 MPa with the rig's flows fully open)">
      <Real declaredType="Length" start="4e-3" min="0"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="orifice.c_d" valueReference="1001" causality="parameter" variability="fixed" initial="exact"
        description="Discharge coefficient of the orifice">
      <Real declaredType="Dimensionless" start="0.7" min="0" max="1"/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="orifice.dp_cubic" valueReference="1002" causality="parameter" variability="fixed" initial="exact"
        description="Transition pressure of the regularised root: exact square root above it, an odd cubic matching value and slope below">
      <Real declaredType="Pressure" displayUnit="kPa" start="1000" min="0"/>
    </ScalarVariable>

    <!-- ================= fluid. (1100..) ================= -->
    <!-- 10 -->
    <ScalarVariable name="fluid.rho" valueReference="1100" causality="parameter" variability="fixed" initial="exact"
        description="Density of the water (27.5 degC, as the PC valve FMU)">
      <Real declaredType="Density" start="996.4" min="0"/>
    </ScalarVariable>

    <!-- ================= state derivatives (200..) ================= -->
    <!-- 11 -->
    <ScalarVariable name="der(vol)" valueReference="200" causality="local" variability="continuous" initial="calculated"
        description="dvol/dt = q (vol is the one continuous state of Model Exchange)">
      <Real declaredType="VolumeFlowRate" derivative="5"/>
    </ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <!-- dependencies: the knowns each unknown depends on, by ScalarVariable index. In
         continuous time: inputs 1 p_u, 2 p_d, 3 opening and the state 5 vol. In
         initialization: the inputs and the parameters 7 orifice.d, 8 orifice.c_d,
         9 orifice.dp_cubic, 10 fluid.rho. tests/model_exchange.rs detects them by perturbing
         each known through the C API and requires exactly these lists. -->
    <Outputs>
      <Unknown index="4" dependencies="1 2 3" dependenciesKind="dependent dependent dependent"/> <!-- q -->
      <Unknown index="5" dependencies="5" dependenciesKind="dependent"/> <!-- vol -->
      <Unknown index="6" dependencies="3" dependenciesKind="dependent"/> <!-- A -->
    </Outputs>
    <Derivatives>
      <Unknown index="11" dependencies="1 2 3"/> <!-- der(vol) = q -->
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="4" dependencies="1 2 3 7 8 9 10"/> <!-- q -->
      <Unknown index="5" dependencies=""/> <!-- vol starts at 0 -->
      <Unknown index="6" dependencies="3 7"/> <!-- A -->
      <Unknown index="11" dependencies="1 2 3 7 8 9 10"/> <!-- der(vol) -->
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
