<?xml version="1.0" encoding="UTF-8"?>
<!--
  HydraulicLine: the single source of the FMU's variables, value references, units and start
  values (defaults). build.rs generates the Rust accessors from this file (crates/fmi2-build);
  fmu-pack packs it and renders the documentation from it.

  The guid is a hash of this file: after editing, run fmu-pack's update-guid command (all
  FMUs, or this one selected with its fmu option and the name HydraulicLine; the exact command
  is in docs/RIG.md and in the build error).

  Value references:   1..  inputs     100..  outputs
                   1000..  line.      1100..  fluid.     1200..  init.    1300..  calculated

  ModelStructure refers to variables by their position in ModelVariables (1-based); the
  positions are written in a comment before each variable. Keep them in step.
-->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="HydraulicLine"
  guid="{30191e87-369c-8805-8200-8331ee139653}"
  description="Hydraulic line (hose or pipe) as a transmission-line (TLM) element: a lossless wave delay T = L / a with the laminar resistance lumped in halves at both ends; C-type ends (outputs the wave variable c and the characteristic impedance Zc, inputs the flow q delivered into the line)"
  author="pc-flow-control-valve developers"
  version="0.1.0"
  license="MIT OR Apache-2.0"
  generationTool="hand-written, checked by fmi2-build"
  generationDateAndTime="2026-12-21T00:00:00Z"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">

  <CoSimulation
    modelIdentifier="HydraulicLine"
    needsExecutionTool="false"
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="false"
    maxOutputDerivativeOrder="0"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="false"/>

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
    <Unit name="Pa.s">
      <BaseUnit kg="1" m="-1" s="-1"/>
      <DisplayUnit name="mPa.s" factor="1e3"/>
    </Unit>
    <Unit name="Pa.s/m3">
      <BaseUnit kg="1" m="-4" s="-1"/>
    </Unit>
    <Unit name="m3/s">
      <BaseUnit m="3" s="-1"/>
      <DisplayUnit name="L/min" factor="60000"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="1000"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
      <DisplayUnit name="ms" factor="1000"/>
    </Unit>
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
    </Unit>
  </UnitDefinitions>

  <TypeDefinitions>
    <SimpleType name="Pressure" description="Absolute pressure, or a pressure wave variable">
      <Real quantity="Pressure" unit="Pa" displayUnit="MPa" nominal="1e6"/>
    </SimpleType>
    <SimpleType name="BulkModulus">
      <Real quantity="Pressure" unit="Pa" displayUnit="GPa" nominal="1e9"/>
    </SimpleType>
    <SimpleType name="Impedance" description="Hydraulic impedance or resistance, pressure per volume flow">
      <Real unit="Pa.s/m3" nominal="1e10"/>
    </SimpleType>
    <SimpleType name="VolumeFlowRate">
      <Real quantity="VolumeFlowRate" unit="m3/s" displayUnit="L/min" nominal="1e-4"/>
    </SimpleType>
    <SimpleType name="Length">
      <Real quantity="Length" unit="m" nominal="1"/>
    </SimpleType>
    <SimpleType name="Diameter">
      <Real quantity="Length" unit="m" displayUnit="mm" nominal="1e-2"/>
    </SimpleType>
    <SimpleType name="Velocity">
      <Real quantity="Velocity" unit="m/s" nominal="1e3"/>
    </SimpleType>
    <SimpleType name="Time">
      <Real quantity="Time" unit="s" displayUnit="ms" nominal="1e-3"/>
    </SimpleType>
    <SimpleType name="Density">
      <Real quantity="Density" unit="kg/m3" nominal="1e3"/>
    </SimpleType>
    <SimpleType name="Viscosity">
      <Real quantity="DynamicViscosity" unit="Pa.s" displayUnit="mPa.s" nominal="1e-3"/>
    </SimpleType>
  </TypeDefinitions>

  <LogCategories>
    <Category name="logStatusWarning" description="Calls that return fmi2Warning, with the reason"/>
    <Category name="logStatusDiscard" description="Steps that return fmi2Discard (a communication step longer than the line's delay T)"/>
    <Category name="logStatusError" description="Calls that return fmi2Error: invalid arguments or parameters, calls in the wrong state"/>
    <Category name="logStatusFatal" description="Calls that return fmi2Fatal (the instance is unusable)"/>
    <Category name="logAll" description="Every message of every category"/>
  </LogCategories>

  <DefaultExperiment startTime="0" stopTime="1" stepSize="1e-3"/>

  <ModelVariables>
    <!-- ================= inputs (1..) ================= -->
    <!-- 1 -->
    <ScalarVariable name="q1" valueReference="1" causality="input" variability="continuous"
        description="Flow delivered into the line at end 1 by the component there (negative when the line delivers to it), held over the communication step">
      <Real declaredType="VolumeFlowRate" start="0" min="-1" max="1"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="q2" valueReference="2" causality="input" variability="continuous"
        description="Flow delivered into the line at end 2 by the component there (negative when the line delivers to it), held over the communication step">
      <Real declaredType="VolumeFlowRate" start="0" min="-1" max="1"/>
    </ScalarVariable>

    <!-- 3 -->
    <ScalarVariable name="p1_port" valueReference="3" causality="input" variability="continuous"
        description="Pressure of the port at end 1 as the component there computed it, p1_port = c + Zc1 q1 with the wave c it was given; with q1 it makes the wave that leaves end 1, w1 = p1_port + (Zc - R/2) q1, so the wave is the one the component sent whichever wave the master gave it">
      <Real declaredType="Pressure" start="101325"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="p2_port" valueReference="4" causality="input" variability="continuous"
        description="Pressure of the port at end 2 as the component there computed it, p2_port = c + Zc2 q2 with the wave c it was given; with q2 it makes the wave that leaves end 2, w2 = p2_port + (Zc - R/2) q2">
      <Real declaredType="Pressure" start="101325"/>
    </ScalarVariable>

    <!-- ================= outputs (100..) ================= -->
    <!-- 5 -->
    <ScalarVariable name="c1" valueReference="100" causality="output" variability="continuous" initial="calculated"
        description="Wave variable at end 1: the pressure there is p1 = c1 + Zc1 q1; c1(t) = c2(t - T) + 2 Zc q2(t - T)">
      <Real declaredType="Pressure"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="Zc1" valueReference="101" causality="output" variability="continuous" initial="calculated"
        description="Impedance seen at end 1: Zc + R / 2 (Zc without friction); constant over the run">
      <Real declaredType="Impedance"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="c2" valueReference="102" causality="output" variability="continuous" initial="calculated"
        description="Wave variable at end 2: the pressure there is p2 = c2 + Zc2 q2; c2(t) = c1(t - T) + 2 Zc q1(t - T)">
      <Real declaredType="Pressure"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="Zc2" valueReference="103" causality="output" variability="continuous" initial="calculated"
        description="Impedance seen at end 2: Zc + R / 2 (Zc without friction); constant over the run">
      <Real declaredType="Impedance"/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="p1" valueReference="104" causality="output" variability="continuous" initial="calculated"
        description="Pressure at end 1, absolute, c1 + Zc1 q1">
      <Real declaredType="Pressure"/>
    </ScalarVariable>
    <!-- 10 -->
    <ScalarVariable name="p2" valueReference="105" causality="output" variability="continuous" initial="calculated"
        description="Pressure at end 2, absolute, c2 + Zc2 q2">
      <Real declaredType="Pressure"/>
    </ScalarVariable>

    <!-- ================= line. (1000..) ================= -->
    <!-- 11 -->
    <ScalarVariable name="line.L" valueReference="1000" causality="parameter" variability="fixed" initial="exact"
        description="Length of the line (must be positive)">
      <Real declaredType="Length" start="1" min="0"/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="line.d" valueReference="1001" causality="parameter" variability="fixed" initial="exact"
        description="Inner diameter of the line (must be positive)">
      <Real declaredType="Diameter" start="0.01" min="0"/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="line.beta_eff" valueReference="1002" causality="parameter" variability="fixed" initial="exact"
        description="Effective bulk modulus of the liquid in the line including the wall's compliance (0.9 GPa: a reinforced hose with water); sets the wave speed a = sqrt(beta_eff / rho) (must be positive)">
      <Real declaredType="BulkModulus" start="0.9e9"/>
    </ScalarVariable>
    <!-- 14 -->
    <ScalarVariable name="line.friction" valueReference="1003" causality="parameter" variability="fixed" initial="exact"
        description="Whether the line has laminar (Hagen-Poiseuille) friction, R = 128 mu L / (pi d^4), lumped in halves at both ends; false: lossless">
      <Boolean start="true"/>
    </ScalarVariable>

    <!-- 15 -->
    <ScalarVariable name="line.tau" valueReference="1004" causality="parameter" variability="fixed" initial="exact"
        description="Time constant of the wave attenuation: each wave passes a first-order low-pass on its way through the line (the hose wall's viscoelastic damping, which grows with frequency; a steady flow is not changed); 0: no attenuation">
      <Real declaredType="Time" start="0" min="0"/>
    </ScalarVariable>

    <!-- ================= fluid. (1100..) ================= -->
    <!-- 16 -->
    <ScalarVariable name="fluid.rho" valueReference="1100" causality="parameter" variability="fixed" initial="exact"
        description="Density of the water (27.5 degC, as the PC valve FMU) (must be positive)">
      <Real declaredType="Density" start="996.4"/>
    </ScalarVariable>
    <!-- 17 -->
    <ScalarVariable name="fluid.mu" valueReference="1101" causality="parameter" variability="fixed" initial="exact"
        description="Dynamic viscosity of the water (27.5 degC, as the PC valve FMU), for the laminar friction">
      <Real declaredType="Viscosity" start="0.841e-3" min="0"/>
    </ScalarVariable>

    <!-- ================= init. (1200..) ================= -->
    <!-- 18 -->
    <ScalarVariable name="init.p" valueReference="1200" causality="parameter" variability="fixed" initial="exact"
        description="Pressure at end 1 at the start, absolute; the line starts in the steady state with the flow init.q">
      <Real declaredType="Pressure" start="101325" min="0"/>
    </ScalarVariable>
    <!-- 19 -->
    <ScalarVariable name="init.q" valueReference="1201" causality="parameter" variability="fixed" initial="exact"
        description="Steady flow from end 1 to end 2 at the start (q1 = -q2 = init.q before the first step)">
      <Real declaredType="VolumeFlowRate" start="0" min="-1" max="1"/>
    </ScalarVariable>

    <!-- ================= calculated parameters (1300..) ================= -->
    <!-- 20 -->
    <ScalarVariable name="a" valueReference="1300" causality="calculatedParameter" variability="fixed" initial="calculated"
        description="Wave speed, sqrt(line.beta_eff / fluid.rho)">
      <Real declaredType="Velocity"/>
    </ScalarVariable>
    <!-- 21 -->
    <ScalarVariable name="T" valueReference="1301" causality="calculatedParameter" variability="fixed" initial="calculated"
        description="Wave delay, line.L / a: the longest communication step the line takes (a longer one is discarded)">
      <Real declaredType="Time"/>
    </ScalarVariable>
    <!-- 22 -->
    <ScalarVariable name="Zc" valueReference="1302" causality="calculatedParameter" variability="fixed" initial="calculated"
        description="Characteristic impedance of the lossless line, rho a / A with A = pi d^2 / 4">
      <Real declaredType="Impedance"/>
    </ScalarVariable>
    <!-- 23 -->
    <ScalarVariable name="R" valueReference="1303" causality="calculatedParameter" variability="fixed" initial="calculated"
        description="Laminar resistance of the whole line, 128 mu L / (pi d^4) (0 without friction)">
      <Real declaredType="Impedance"/>
    </ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <!-- dependencies: inputs 1 q1, 2 q2, 3 p1_port, 4 p2_port; "" = through the line's history only. -->
    <Outputs>
      <Unknown index="5" dependencies=""/> <!-- c1 -->
      <Unknown index="6" dependencies=""/> <!-- Zc1 -->
      <Unknown index="7" dependencies=""/> <!-- c2 -->
      <Unknown index="8" dependencies=""/> <!-- Zc2 -->
      <Unknown index="9" dependencies="1" dependenciesKind="dependent"/> <!-- p1 -->
      <Unknown index="10" dependencies="2" dependenciesKind="dependent"/> <!-- p2 -->
    </Outputs>
    <InitialUnknowns>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="20"/>
      <Unknown index="21"/>
      <Unknown index="22"/>
      <Unknown index="23"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
