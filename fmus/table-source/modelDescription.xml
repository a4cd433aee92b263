<?xml version="1.0" encoding="UTF-8"?>
<!--
  TableSource: the single source of the FMU's variables, value references and start values
  (defaults). build.rs generates the Rust accessors from this file (crates/fmi2-build);
  fmu-pack packs it and renders the documentation from it.

  The guid is a hash of this file: after editing, run fmu-pack's update-guid command (all
  FMUs, or this one selected with its fmu option and the name TableSource; the exact command
  is in docs/RIG.md and in the build error).

  Value references:    100..  outputs    1000  n    1001..  t_i    1101..  y_i

  The table has room for 32 breakpoints; n says how many are used. FMI 2.0 has no arrays, so
  breakpoint i is the pair of parameters t_i, y_i.

  ModelStructure refers to variables by their position in ModelVariables (1-based); the
  positions are written in a comment before each variable. Keep them in step.
-->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="TableSource"
  guid="{05ae6a14-9a69-8f70-af8c-d22c96fffa42}"
  description="Piecewise-linear signal from a table of breakpoints (t_i, y_i) given as parameters, held constant before the first and after the last; a time event at every breakpoint"
  author="pc-flow-control-valve developers"
  version="0.1.0"
  license="MIT OR Apache-2.0"
  generationTool="hand-written, checked by fmi2-build"
  generationDateAndTime="2026-12-21T00:00:00Z"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">

  <ModelExchange
    modelIdentifier="TableSource"
    needsExecutionTool="false"
    completedIntegratorStepNotNeeded="true"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="true"/>

  <CoSimulation
    modelIdentifier="TableSource"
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
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>

  <TypeDefinitions>
    <SimpleType name="Time">
      <Real quantity="Time" unit="s" nominal="1"/>
    </SimpleType>
  </TypeDefinitions>

  <LogCategories>
    <Category name="logStatusWarning" description="Calls that return fmi2Warning, with the reason"/>
    <Category name="logStatusDiscard" description="Steps that return fmi2Discard"/>
    <Category name="logStatusError" description="Calls that return fmi2Error: invalid arguments (a table whose times do not increase), calls in the wrong state"/>
    <Category name="logStatusFatal" description="Calls that return fmi2Fatal (the instance is unusable)"/>
    <Category name="logAll" description="Every message of every category"/>
  </LogCategories>

  <DefaultExperiment startTime="0" stopTime="1" stepSize="1e-3"/>

  <ModelVariables>
    <!-- ================= outputs (100..) ================= -->
    <!-- 1 -->
    <ScalarVariable name="y" valueReference="100" causality="output" variability="continuous" initial="calculated"
        description="The table's value at the current time: y_1 up to t_1, linear between neighbouring breakpoints, y_n from t_n on (unit: that of the table's values)">
      <Real/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="n" valueReference="1000" causality="parameter" variability="fixed" initial="exact"
        description="Number of breakpoints used, 1 to 32: t_1..t_n and y_1..y_n (the others are ignored)">
      <Integer start="2" min="1" max="32"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="t_1" valueReference="1001" causality="parameter" variability="fixed" initial="exact"
        description="Time of the first breakpoint: y = y_1 up to it">
      <Real declaredType="Time" start="0"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="t_2" valueReference="1002" causality="parameter" variability="fixed" initial="exact"
        description="Time of breakpoint 2 (used if 2 &lt;= n; strictly greater than t_1)">
      <Real declaredType="Time" start="1"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="t_3" valueReference="1003" causality="parameter" variability="fixed" initial="exact"
        description="Time of breakpoint 3 (used if 3 &lt;= n; strictly greater than t_2)">
      <Real declaredType="Time" start="2"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="t_4" valueReference="1004" causality="parameter" variability="fixed" initial="exact"
        description="Time of breakpoint 4 (used if 4 &lt;= n; strictly greater than t_3)">
      <Real declaredType="Time" start="3"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="t_5" valueReference="1005" causality="parameter" variability="fixed" initial="exact"
        description="Time of breakpoint 5 (used if 5 &lt;= n; strictly greater than t_4)">
      <Real declaredType="Time" start="4"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="t_6" valueReference="1006" causality="parameter" variability="fixed" initial="exact"
        description="Time of breakpoint 6 (used if 6 &lt;= n; strictly greater than t_5)">
      <Real declaredType="Time" start="5"/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="t_7" valueReference="1007" causality="parameter" variability="fixed" initial="exact"
        description="Time of breakpoint 7 (used if 7 &lt;= n; strictly greater than t_6)">
      <Real declaredType="Time" start="6"/>
    </ScalarVariable>
    <!-- 10 -->
    <ScalarVariable name="t_8" valueReference="1008" causality="parameter" variability="fixed" initial="exact"
        description="Time of breakpoint 8 (used if 8 &lt;= n; strictly greater than t_7)">
      <Real declaredType="Time" start="7"/>
    </ScalarVariable>
    <!-- 11 -->
    <ScalarVariable name="t_9" valueReference="1009" causality="parameter" variability="fixed" initial="exact"
        description="Time of breakpoint 9 (used if 9 &lt;= n; strictly greater than t_8)">
      <Real declaredType="Time" start="8"/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="t_10" valueReference="1010" causality="parameter" variability="fixed" initial="exact"
        description="Time of breakpoint 10 (used if 10 &lt;= n; strictly greater than t_9)">
      <Real declaredType="Time" start="9"/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="t_11" valueReference="1011" causality="parameter" variability="fixed" initial="exact"
        description="Time of breakpoint 11 (used if 11 &lt;= n; strictly greater than t_10)">
      <Real declaredType="Time" start="10"/>
    </ScalarVariable>
    <!-- 14 -->
    <ScalarVariable name="t_12" valueReference="1012" causality="parameter" variability="fixed" initial="exact"
        description="Time of breakpoint 12 (used if 12 &lt;= n; strictly greater than t_11)">
      <Real declaredType="Time" start="11"/>
    </ScalarVariable>
    <!-- 15 -->
    <ScalarVariable name="t_13" valueReference="1013" causality="parameter" variability="fixed" initial="exact"
        description="Time of breakpoint 13 (used if 13 &lt;= n; strictly greater than t_12)">
      <Real declaredType="Time" start="12"/>
    </ScalarVariable>
    <!-- 16 -->
    <ScalarVariable name="t_14" valueReference="1014" causality="parameter" variability="fixed" initial="exact"
        description="Time of breakpoint 14 (used if 14 &lt;= n; strictly greater than t_13)">
      <Real declaredType="Time" start="13"/>
    </ScalarVariable>
    <!-- 17 -->
    <ScalarVariable name="t_15" valueReference="1015" causality="parameter" variability="fixed" initial="exact"
        description="Time of breakpoint 15 (used if 15 &lt;= n; strictly greater than t_14)">
      <Real declaredType="Time" start="14"/>
    </ScalarVariable>
    <!-- 18 -->
    <ScalarVariable name="t_16" valueReference="1016" causality="parameter" variability="fixed" initial="exact"
        description="Time of breakpoint 16 (used if 16 &lt;= n; strictly greater than t_15)">
      <Real declaredType="Time" start="15"/>
    </ScalarVariable>
    <!-- 19 -->
    <ScalarVariable name="t_17" valueReference="1017" causality="parameter" variability="fixed" initial="exact"
        description="Time of breakpoint 17 (used if 17 &lt;= n; strictly greater than t_16)">
      <Real declaredType="Time" start="16"/>
    </ScalarVariable>
    <!-- 20 -->
    <ScalarVariable name="t_18" valueReference="1018" causality="parameter" variability="fixed" initial="exact"
        description="Time of breakpoint 18 (used if 18 &lt;= n; strictly greater than t_17)">
      <Real declaredType="Time" start="17"/>
    </ScalarVariable>
    <!-- 21 -->
    <ScalarVariable name="t_19" valueReference="1019" causality="parameter" variability="fixed" initial="exact"
        description="Time of breakpoint 19 (used if 19 &lt;= n; strictly greater than t_18)">
      <Real declaredType="Time" start="18"/>
    </ScalarVariable>
    <!-- 22 -->
    <ScalarVariable name="t_20" valueReference="1020" causality="parameter" variability="fixed" initial="exact"
        description="Time of breakpoint 20 (used if 20 &lt;= n; strictly greater than t_19)">
      <Real declaredType="Time" start="19"/>
    </ScalarVariable>
    <!-- 23 -->
    <ScalarVariable name="t_21" valueReference="1021" causality="parameter" variability="fixed" initial="exact"
        description="Time of breakpoint 21 (used if 21 &lt;= n; strictly greater than t_20)">
      <Real declaredType="Time" start="20"/>
    </ScalarVariable>
    <!-- 24 -->
    <ScalarVariable name="t_22" valueReference="1022" causality="parameter" variability="fixed" initial="exact"
        description="Time of breakpoint 22 (used if 22 &lt;= n; strictly greater than t_21)">
      <Real declaredType="Time" start="21"/>
    </ScalarVariable>
    <!-- 25 -->
    <ScalarVariable name="t_23" valueReference="1023" causality="parameter" variability="fixed" initial="exact"
        description="Time of breakpoint 23 (used if 23 &lt;= n; strictly greater than t_22)">
      <Real declaredType="Time" start="22"/>
    </ScalarVariable>
    <!-- 26 -->
    <ScalarVariable name="t_24" valueReference="1024" causality="parameter" variability="fixed" initial="exact"
        description="Time of breakpoint 24 (used if 24 &lt;= n; strictly greater than t_23)">
      <Real declaredType="Time" start="23"/>
    </ScalarVariable>
    <!-- 27 -->
    <ScalarVariable name="t_25" valueReference="1025" causality="parameter" variability="fixed" initial="exact"
        description="Time of breakpoint 25 (used if 25 &lt;= n; strictly greater than t_24)">
      <Real declaredType="Time" start="24"/>
    </ScalarVariable>
    <!-- 28 -->
    <ScalarVariable name="t_26" valueReference="1026" causality="parameter" variability="fixed" initial="exact"
        description="Time of breakpoint 26 (used if 26 &lt;= n; strictly greater than t_25)">
      <Real declaredType="Time" start="25"/>
    </ScalarVariable>
    <!-- 29 -->
    <ScalarVariable name="t_27" valueReference="1027" causality="parameter" variability="fixed" initial="exact"
        description="Time of breakpoint 27 (used if 27 &lt;= n; strictly greater than t_26)">
      <Real declaredType="Time" start="26"/>
    </ScalarVariable>
    <!-- 30 -->
    <ScalarVariable name="t_28" valueReference="1028" causality="parameter" variability="fixed" initial="exact"
        description="Time of breakpoint 28 (used if 28 &lt;= n; strictly greater than t_27)">
      <Real declaredType="Time" start="27"/>
    </ScalarVariable>
    <!-- 31 -->
    <ScalarVariable name="t_29" valueReference="1029" causality="parameter" variability="fixed" initial="exact"
        description="Time of breakpoint 29 (used if 29 &lt;= n; strictly greater than t_28)">
      <Real declaredType="Time" start="28"/>
    </ScalarVariable>
    <!-- 32 -->
    <ScalarVariable name="t_30" valueReference="1030" causality="parameter" variability="fixed" initial="exact"
        description="Time of breakpoint 30 (used if 30 &lt;= n; strictly greater than t_29)">
      <Real declaredType="Time" start="29"/>
    </ScalarVariable>
    <!-- 33 -->
    <ScalarVariable name="t_31" valueReference="1031" causality="parameter" variability="fixed" initial="exact"
        description="Time of breakpoint 31 (used if 31 &lt;= n; strictly greater than t_30)">
      <Real declaredType="Time" start="30"/>
    </ScalarVariable>
    <!-- 34 -->
    <ScalarVariable name="t_32" valueReference="1032" causality="parameter" variability="fixed" initial="exact"
        description="Time of breakpoint 32 (used if 32 &lt;= n; strictly greater than t_31)">
      <Real declaredType="Time" start="31"/>
    </ScalarVariable>
    <!-- 35 -->
    <ScalarVariable name="y_1" valueReference="1101" causality="parameter" variability="fixed" initial="exact"
        description="Value at breakpoint 1 (used if 1 &lt;= n)">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 36 -->
    <ScalarVariable name="y_2" valueReference="1102" causality="parameter" variability="fixed" initial="exact"
        description="Value at breakpoint 2 (used if 2 &lt;= n)">
      <Real start="1"/>
    </ScalarVariable>
    <!-- 37 -->
    <ScalarVariable name="y_3" valueReference="1103" causality="parameter" variability="fixed" initial="exact"
        description="Value at breakpoint 3 (used if 3 &lt;= n)">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 38 -->
    <ScalarVariable name="y_4" valueReference="1104" causality="parameter" variability="fixed" initial="exact"
        description="Value at breakpoint 4 (used if 4 &lt;= n)">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 39 -->
    <ScalarVariable name="y_5" valueReference="1105" causality="parameter" variability="fixed" initial="exact"
        description="Value at breakpoint 5 (used if 5 &lt;= n)">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 40 -->
    <ScalarVariable name="y_6" valueReference="1106" causality="parameter" variability="fixed" initial="exact"
        description="Value at breakpoint 6 (used if 6 &lt;= n)">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 41 -->
    <ScalarVariable name="y_7" valueReference="1107" causality="parameter" variability="fixed" initial="exact"
        description="Value at breakpoint 7 (used if 7 &lt;= n)">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 42 -->
    <ScalarVariable name="y_8" valueReference="1108" causality="parameter" variability="fixed" initial="exact"
        description="Value at breakpoint 8 (used if 8 &lt;= n)">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 43 -->
    <ScalarVariable name="y_9" valueReference="1109" causality="parameter" variability="fixed" initial="exact"
        description="Value at breakpoint 9 (used if 9 &lt;= n)">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 44 -->
    <ScalarVariable name="y_10" valueReference="1110" causality="parameter" variability="fixed" initial="exact"
        description="Value at breakpoint 10 (used if 10 &lt;= n)">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 45 -->
    <ScalarVariable name="y_11" valueReference="1111" causality="parameter" variability="fixed" initial="exact"
        description="Value at breakpoint 11 (used if 11 &lt;= n)">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 46 -->
    <ScalarVariable name="y_12" valueReference="1112" causality="parameter" variability="fixed" initial="exact"
        description="Value at breakpoint 12 (used if 12 &lt;= n)">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 47 -->
    <ScalarVariable name="y_13" valueReference="1113" causality="parameter" variability="fixed" initial="exact"
        description="Value at breakpoint 13 (used if 13 &lt;= n)">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 48 -->
    <ScalarVariable name="y_14" valueReference="1114" causality="parameter" variability="fixed" initial="exact"
        description="Value at breakpoint 14 (used if 14 &lt;= n)">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 49 -->
    <ScalarVariable name="y_15" valueReference="1115" causality="parameter" variability="fixed" initial="exact"
        description="Value at breakpoint 15 (used if 15 &lt;= n)">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 50 -->
    <ScalarVariable name="y_16" valueReference="1116" causality="parameter" variability="fixed" initial="exact"
        description="Value at breakpoint 16 (used if 16 &lt;= n)">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 51 -->
    <ScalarVariable name="y_17" valueReference="1117" causality="parameter" variability="fixed" initial="exact"
        description="Value at breakpoint 17 (used if 17 &lt;= n)">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 52 -->
    <ScalarVariable name="y_18" valueReference="1118" causality="parameter" variability="fixed" initial="exact"
        description="Value at breakpoint 18 (used if 18 &lt;= n)">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 53 -->
    <ScalarVariable name="y_19" valueReference="1119" causality="parameter" variability="fixed" initial="exact"
        description="Value at breakpoint 19 (used if 19 &lt;= n)">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 54 -->
    <ScalarVariable name="y_20" valueReference="1120" causality="parameter" variability="fixed" initial="exact"
        description="Value at breakpoint 20 (used if 20 &lt;= n)">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 55 -->
    <ScalarVariable name="y_21" valueReference="1121" causality="parameter" variability="fixed" initial="exact"
        description="Value at breakpoint 21 (used if 21 &lt;= n)">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 56 -->
    <ScalarVariable name="y_22" valueReference="1122" causality="parameter" variability="fixed" initial="exact"
        description="Value at breakpoint 22 (used if 22 &lt;= n)">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 57 -->
    <ScalarVariable name="y_23" valueReference="1123" causality="parameter" variability="fixed" initial="exact"
        description="Value at breakpoint 23 (used if 23 &lt;= n)">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 58 -->
    <ScalarVariable name="y_24" valueReference="1124" causality="parameter" variability="fixed" initial="exact"
        description="Value at breakpoint 24 (used if 24 &lt;= n)">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 59 -->
    <ScalarVariable name="y_25" valueReference="1125" causality="parameter" variability="fixed" initial="exact"
        description="Value at breakpoint 25 (used if 25 &lt;= n)">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 60 -->
    <ScalarVariable name="y_26" valueReference="1126" causality="parameter" variability="fixed" initial="exact"
        description="Value at breakpoint 26 (used if 26 &lt;= n)">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 61 -->
    <ScalarVariable name="y_27" valueReference="1127" causality="parameter" variability="fixed" initial="exact"
        description="Value at breakpoint 27 (used if 27 &lt;= n)">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 62 -->
    <ScalarVariable name="y_28" valueReference="1128" causality="parameter" variability="fixed" initial="exact"
        description="Value at breakpoint 28 (used if 28 &lt;= n)">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 63 -->
    <ScalarVariable name="y_29" valueReference="1129" causality="parameter" variability="fixed" initial="exact"
        description="Value at breakpoint 29 (used if 29 &lt;= n)">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 64 -->
    <ScalarVariable name="y_30" valueReference="1130" causality="parameter" variability="fixed" initial="exact"
        description="Value at breakpoint 30 (used if 30 &lt;= n)">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 65 -->
    <ScalarVariable name="y_31" valueReference="1131" causality="parameter" variability="fixed" initial="exact"
        description="Value at breakpoint 31 (used if 31 &lt;= n)">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 66 -->
    <ScalarVariable name="y_32" valueReference="1132" causality="parameter" variability="fixed" initial="exact"
        description="Value at breakpoint 32 (used if 32 &lt;= n)">
      <Real start="0"/>
    </ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <!-- y depends on time only (no inputs, no states). -->
    <Outputs>
      <Unknown index="1" dependencies=""/> <!-- y -->
    </Outputs>
    <InitialUnknowns>
      <Unknown index="1" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
