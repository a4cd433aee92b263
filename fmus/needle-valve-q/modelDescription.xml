<?xml version="1.0" encoding="UTF-8"?>
<!--
  NeedleValveQ: the Q-type (TLM) variant of NeedleValve, derived from
  fmus/needle-valve/modelDescription.xml by crates/q-type (q_type::description): do not edit. `cargo test -p needle-valve-q` checks it;
  with BLESS=1 it rewrites it. Its ports take the wave variable c and the impedance Zc of
  the connected line end and give back the pressure p = c + Zc q and the flow q
  delivered into the line; every other variable is NeedleValve's.
-->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="NeedleValveQ"
  guid="{c70cb0b7-63e4-8648-8173-d7f7aa2da31a}"
  description="Q-type variant for transmission-line (TLM) coupling, the ports solved for p = c + Zc q: Manually set needle valve (the bypass of the paper's test rig, Section 4.1, Fig. 7): turbulent orifice flow through an open area proportional to the opening, with a regularised signed square root"
  author="pc-flow-control-valve developers"
  version="0.1.0"
  license="MIT OR Apache-2.0"
  generationTool="hand-written, checked by fmi2-build"
  generationDateAndTime="2026-12-13T00:00:00Z"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">

  <ModelExchange
    modelIdentifier="NeedleValveQ"
    needsExecutionTool="false"
    completedIntegratorStepNotNeeded="true"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="true"/>

  <CoSimulation
    modelIdentifier="NeedleValveQ"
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
    <ScalarVariable name="p_u" valueReference="1" causality="output" variability="continuous" initial="calculated"
        description="Inlet (upstream) pressure, absolute; at the Q-type port inlet: p = inlet.c + inlet.Zc inlet.q">
      <Real declaredType="Pressure"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="p_d" valueReference="2" causality="output" variability="continuous" initial="calculated"
        description="Outlet (downstream) pressure, absolute; at the Q-type port outlet: p = outlet.c + outlet.Zc outlet.q">
      <Real declaredType="Pressure"/>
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

    <!-- ================= Q-type ports ================= -->
    <!-- 12 -->
    <ScalarVariable name="inlet.c" valueReference="900" causality="input" variability="continuous"
        description="Wave variable of the line end at port inlet (the line from the rig's node): the port's pressure is inlet.c + inlet.Zc inlet.q">
      <Real declaredType="Pressure" start="1.01325e5"/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="inlet.Zc" valueReference="901" causality="input" variability="continuous"
        description="Impedance of the line end at port inlet (0: a pressure source inlet.c)">
      <Real unit="Pa.s/m3" nominal="1e10" start="0" min="0"/>
    </ScalarVariable>
    <!-- 14 -->
    <ScalarVariable name="inlet.q" valueReference="902" causality="output" variability="continuous" initial="calculated"
        description="Flow delivered into the line at port inlet (the flow input of the line end there)">
      <Real declaredType="VolumeFlowRate"/>
    </ScalarVariable>
    <!-- 15 -->
    <ScalarVariable name="outlet.c" valueReference="910" causality="input" variability="continuous"
        description="Wave variable of the line end at port outlet (the tank line): the port's pressure is outlet.c + outlet.Zc outlet.q">
      <Real declaredType="Pressure" start="1.01325e5"/>
    </ScalarVariable>
    <!-- 16 -->
    <ScalarVariable name="outlet.Zc" valueReference="911" causality="input" variability="continuous"
        description="Impedance of the line end at port outlet (0: a pressure source outlet.c)">
      <Real unit="Pa.s/m3" nominal="1e10" start="0" min="0"/>
    </ScalarVariable>
    <!-- 17 -->
    <ScalarVariable name="outlet.q" valueReference="912" causality="output" variability="continuous" initial="calculated"
        description="Flow delivered into the line at port outlet (the flow input of the line end there)">
      <Real declaredType="VolumeFlowRate"/>
    </ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <!-- Dependencies omitted: a port's pressure, and so every output, depends on every input. -->
    <Outputs>
      <Unknown index="1"/>
      <Unknown index="2"/>
      <Unknown index="4"/> <!-- q -->
      <Unknown index="5"/> <!-- vol -->
      <Unknown index="6"/> <!-- A -->
      <Unknown index="14"/>
      <Unknown index="17"/>
    </Outputs>
    <Derivatives>
      <Unknown index="11"/> <!-- der(vol) = q -->
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="1"/>
      <Unknown index="2"/>
      <Unknown index="4"/> <!-- q -->
      <Unknown index="5"/> <!-- vol starts at 0 -->
      <Unknown index="6"/> <!-- A -->
      <Unknown index="11"/> <!-- der(vol) -->
      <Unknown index="14"/>
      <Unknown index="17"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
