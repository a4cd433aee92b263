<?xml version="1.0" encoding="UTF-8"?>
<!--
  PistonPumpQ: the Q-type (TLM) variant of PistonPump, derived from
  fmus/piston-pump/modelDescription.xml by crates/q-type (q_type::description): do not edit. `cargo test -p piston-pump-q` checks it;
  with BLESS=1 it rewrites it. Its ports take the wave variable c and the impedance Zc of
  the connected line end and give back the pressure p = c + Zc q and the flow q
  delivered into the line; every other variable is PistonPump's.
-->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="PistonPumpQ"
  guid="{c4c17617-de5d-893b-9557-5ce46d69a8d4}"
  description="Q-type variant for transmission-line (TLM) coupling, the ports solved for p = c + Zc q: Three-throw piston pump of the test rig (paper Section 4.1, Fig. 7: rated 21 MPa, 20 L/min): displacement flow with the ripple of three pistons at 120 degrees, leakage proportional to pressure, optional relief valve"
  author="pc-flow-control-valve developers"
  version="0.1.0"
  license="MIT OR Apache-2.0"
  generationTool="hand-written, checked by fmi2-build"
  generationDateAndTime="2026-12-13T00:00:00Z"
  variableNamingConvention="structured"
  numberOfEventIndicators="5">

  <ModelExchange
    modelIdentifier="PistonPumpQ"
    needsExecutionTool="false"
    completedIntegratorStepNotNeeded="true"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="true"/>

  <CoSimulation
    modelIdentifier="PistonPumpQ"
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
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit rad="1" s="-1"/>
      <DisplayUnit name="rpm" factor="9.549296585513721"/>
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
      <Real quantity="Volume" unit="m3" displayUnit="L" nominal="1e-3"/>
    </SimpleType>
    <SimpleType name="Angle">
      <Real quantity="Angle" unit="rad" displayUnit="deg" nominal="1"/>
    </SimpleType>
    <SimpleType name="AngularVelocity">
      <Real quantity="AngularVelocity" unit="rad/s" displayUnit="rpm" nominal="100"/>
    </SimpleType>
    <SimpleType name="Conductance" description="Flow per pressure difference">
      <Real unit="m3/(s.Pa)" displayUnit="L/(min.MPa)" nominal="1e-12"/>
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

  <!-- Ten revolutions at the rated speed against 14 MPa gauge. -->
  <DefaultExperiment startTime="0" stopTime="0.4" stepSize="1e-4"/>

  <ModelVariables>
    <!-- ================= inputs (1..) ================= -->
    <!-- 1 -->
    <ScalarVariable name="p" valueReference="1" causality="output" variability="continuous" initial="calculated"
        description="Delivery pressure at the pump outlet, absolute; at the Q-type port outlet: p = outlet.c + outlet.Zc outlet.q">
      <Real declaredType="Pressure"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="n" valueReference="2" causality="input" variability="continuous"
        description="Shaft speed (start: the rated speed, 1450 rpm)">
      <Real declaredType="AngularVelocity" start="151.84364492350667" min="0" max="1000"/>
    </ScalarVariable>

    <!-- ================= outputs (100..) ================= -->
    <!-- 3 -->
    <ScalarVariable name="q" valueReference="100" causality="output" variability="continuous" initial="calculated"
        description="Delivered flow into the line, q = q_disp - q_leak - q_relief">
      <Real declaredType="VolumeFlowRate"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="vol" valueReference="101" causality="output" variability="continuous" initial="calculated"
        description="Volume delivered since the start, the integral of q (a continuous state of Model Exchange)">
      <Real declaredType="Volume"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="theta" valueReference="102" causality="output" variability="continuous" initial="calculated"
        description="Shaft angle in [0, 2 pi), a continuous state (an event at 2 pi takes it back to 0); piston k delivers while sin(theta - 2 pi k / 3) > 0">
      <Real declaredType="Angle"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="q_disp" valueReference="103" causality="output" variability="continuous" initial="calculated"
        description="Displacement flow of the three pistons, n V_disp / 6 * sum_k max(0, sin(theta - 2 pi k / 3))">
      <Real declaredType="VolumeFlowRate"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="q_leak" valueReference="104" causality="output" variability="continuous" initial="calculated"
        description="Internal leakage to the case, k_leak (p - p_case)">
      <Real declaredType="VolumeFlowRate"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="q_relief" valueReference="105" causality="output" variability="continuous" initial="calculated"
        description="Relief-valve flow to the case, relief.k max(0, p - p_case - relief.dp_crack); 0 without relief valve">
      <Real declaredType="VolumeFlowRate"/>
    </ScalarVariable>

    <!-- ================= rated. (1000..) ================= -->
    <!-- 9 -->
    <ScalarVariable name="rated.q" valueReference="1000" causality="parameter" variability="fixed" initial="exact"
        description="Delivered flow at the rated speed and pressure (20 L/min)">
      <Real declaredType="VolumeFlowRate" start="3.3333333333333335e-4" min="0"/>
    </ScalarVariable>
    <!-- 10 -->
    <ScalarVariable name="rated.n" valueReference="1001" causality="parameter" variability="fixed" initial="exact"
        description="Rated shaft speed (1450 rpm, a four-pole motor at 50 Hz)">
      <Real declaredType="AngularVelocity" start="151.84364492350667" min="0"/>
    </ScalarVariable>
    <!-- 11 -->
    <ScalarVariable name="rated.dp" valueReference="1002" causality="parameter" variability="fixed" initial="exact"
        description="Rated pressure rise over the case pressure (21 MPa)">
      <Real declaredType="Pressure" start="2.1e7" min="0"/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="rated.eta_v" valueReference="1003" causality="parameter" variability="fixed" initial="exact"
        description="Volumetric efficiency at the rated speed and pressure: delivered over displaced flow">
      <Real declaredType="Dimensionless" start="0.95" min="0" max="1"/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="p_case" valueReference="1010" causality="parameter" variability="fixed" initial="exact"
        description="Case (suction) pressure that leakage and relief flow return to, absolute">
      <Real declaredType="Pressure" start="101325" min="0"/>
    </ScalarVariable>

    <!-- ================= relief. (1100..) ================= -->
    <!-- 14 -->
    <ScalarVariable name="relief.on" valueReference="1100" causality="parameter" variability="fixed" initial="exact"
        description="Whether the pump has its relief valve">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- 15 -->
    <ScalarVariable name="relief.dp_crack" valueReference="1101" causality="parameter" variability="fixed" initial="exact"
        description="Cracking pressure of the relief valve over the case pressure (22 MPa, above the rated pressure)">
      <Real declaredType="Pressure" start="2.2e7" min="0"/>
    </ScalarVariable>
    <!-- 16 -->
    <ScalarVariable name="relief.k" valueReference="1102" causality="parameter" variability="fixed" initial="exact"
        description="Relief flow per pressure above cracking (the rated flow at 1 MPa above cracking)">
      <Real declaredType="Conductance" start="3.3333333333333335e-10" min="0"/>
    </ScalarVariable>

    <!-- ================= init. (1200..) ================= -->
    <!-- 17 -->
    <ScalarVariable name="init.theta" valueReference="1200" causality="parameter" variability="fixed" initial="exact"
        description="Shaft angle at the start (0: piston 0 begins its delivery stroke)">
      <Real declaredType="Angle" start="0"/>
    </ScalarVariable>

    <!-- ================= calculated parameters (1300..) ================= -->
    <!-- 18 -->
    <ScalarVariable name="V_disp" valueReference="1300" causality="calculatedParameter" variability="fixed" initial="calculated"
        description="Displacement per revolution of all three pistons, 2 pi rated.q / (rated.eta_v rated.n)">
      <Real declaredType="Volume"/>
    </ScalarVariable>
    <!-- 19 -->
    <ScalarVariable name="k_leak" valueReference="1301" causality="calculatedParameter" variability="fixed" initial="calculated"
        description="Leakage coefficient, rated.q (1 - rated.eta_v) / (rated.eta_v rated.dp)">
      <Real declaredType="Conductance"/>
    </ScalarVariable>

    <!-- ================= state derivatives (200..) ================= -->
    <!-- 20 -->
    <ScalarVariable name="der(theta)" valueReference="200" causality="local" variability="continuous" initial="calculated"
        description="dtheta/dt = n">
      <Real declaredType="AngularVelocity" derivative="5"/>
    </ScalarVariable>
    <!-- 21 -->
    <ScalarVariable name="der(vol)" valueReference="201" causality="local" variability="continuous" initial="calculated"
        description="dvol/dt = q">
      <Real declaredType="VolumeFlowRate" derivative="4"/>
    </ScalarVariable>

    <!-- ================= Q-type ports ================= -->
    <!-- 22 -->
    <ScalarVariable name="outlet.c" valueReference="900" causality="input" variability="continuous"
        description="Wave variable of the line end at port outlet (the delivery line): the port's pressure is outlet.c + outlet.Zc outlet.q">
      <Real declaredType="Pressure" start="1.01325e5"/>
    </ScalarVariable>
    <!-- 23 -->
    <ScalarVariable name="outlet.Zc" valueReference="901" causality="input" variability="continuous"
        description="Impedance of the line end at port outlet (0: a pressure source outlet.c)">
      <Real unit="Pa.s/m3" nominal="1e10" start="0" min="0"/>
    </ScalarVariable>
    <!-- 24 -->
    <ScalarVariable name="outlet.q" valueReference="902" causality="output" variability="continuous" initial="calculated"
        description="Flow delivered into the line at port outlet (the flow input of the line end there)">
      <Real declaredType="VolumeFlowRate"/>
    </ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <!-- Dependencies omitted: a port's pressure, and so every output, depends on every input. -->
    <Outputs>
      <Unknown index="1"/>
      <Unknown index="3"/> <!-- q -->
      <Unknown index="4"/> <!-- vol -->
      <Unknown index="5"/> <!-- theta -->
      <Unknown index="6"/> <!-- q_disp -->
      <Unknown index="7"/> <!-- q_leak -->
      <Unknown index="8"/> <!-- q_relief -->
      <Unknown index="24"/>
    </Outputs>
    <Derivatives>
      <Unknown index="20"/> <!-- der(theta) -->
      <Unknown index="21"/> <!-- der(vol) -->
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="1"/>
      <Unknown index="3"/> <!-- q -->
      <Unknown index="4"/> <!-- vol -->
      <Unknown index="5"/> <!-- theta -->
      <Unknown index="6"/> <!-- q_disp -->
      <Unknown index="7"/> <!-- q_leak -->
      <Unknown index="8"/> <!-- q_relief -->
      <Unknown index="18"/> <!-- V_disp -->
      <Unknown index="19"/> <!-- k_leak -->
      <Unknown index="20"/> <!-- der(theta) -->
      <Unknown index="21"/> <!-- der(vol) -->
      <Unknown index="24"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
