"""The packed FMU against the interface contract (docs/INTERFACE.md) and fmpy's validation.

The expected names, units and causalities are written out here from docs/INTERFACE.md, not read from
the FMU's own modelDescription.xml, so that a change of the XML that breaks the contract fails.
"""

from __future__ import annotations

import ctypes
import math
import shutil
import subprocess
import zipfile

import pytest
from fmpy import read_model_description, supported_platforms
from fmpy.validation import validate_fmu

from pcvalve.units import M3S_PER_LPM, MPA_PER_PA, P_ATM_PA

MODEL_IDENTIFIER = "PCFlowControlValve"
BINARY = f"binaries/linux64/{MODEL_IDENTIFIER}.so"

# docs/INTERFACE.md, "Inputs": name, unit, start.
INPUTS = [
    ("p_u", "Pa", P_ATM_PA),
    ("p_d", "Pa", P_ATM_PA),
    ("h_c", "m", None),  # start: see docs/MODEL.md (checked by the Fig. 6 test: 15 L/min at 2 MPa)
]

# docs/INTERFACE.md, "Outputs": name, unit.
OUTPUTS = [
    ("q_d", "m3/s"),
    ("q_u", "m3/s"),
    ("x", "m"),
    ("v", "m/s"),
    ("p_m", "Pa"),
    ("p_c", "Pa"),
    ("p_p", "Pa"),
    ("dp_c", "Pa"),
    ("r_m", "1"),
    ("sigma_1", "1"),
    ("sigma_2", "1"),
    ("sigma_c", "1"),
]

# docs/INTERFACE.md, "Parameters": group -> names.
PARAMETER_GROUPS = {
    "pc": "D1 d1 h01 D2 d2 h02 D0 k x0 m m_f V_m c_d1 c_d2 theta_f l_1 l_2 F_c x_max",
    "damper": "d_t l_t delta_t d_p l_p delta_p V_p0",
    "meter": "d_c theta_c V_c0 c_dc",
    "fluid": "rho mu beta p_vap",
    "solver": "rtol method h_fixed p_tr",
    "model": "eq9_literal eq14_literal chamber_cavitation",
    "init": "steady",
}
PARAMETERS = [f"{g}.{n}" for g, names in PARAMETER_GROUPS.items() for n in names.split()]

# Types and units docs/INTERFACE.md fixes for parameters (the rest are Real, SI).
PARAMETER_TYPES = {
    "solver.method": "Integer",
    "model.eq9_literal": "Boolean",
    "model.eq14_literal": "Boolean",
    "model.chamber_cavitation": "Boolean",
    "init.steady": "Boolean",
}
PARAMETER_UNITS = {
    "pc.theta_f": "rad",
    "meter.theta_c": "rad",
    "solver.h_fixed": "s",
    "solver.p_tr": "Pa",
    "solver.rtol": "1",
    "fluid.p_vap": "Pa",
}
# Defaults fixed by docs/INTERFACE.md and docs/MODEL.md ("Defaults the paper does not give").
PARAMETER_DEFAULTS = {
    "init.steady": True,
    "model.eq9_literal": False,
    "model.eq14_literal": False,
    "model.chamber_cavitation": False,
    "solver.method": 1,
    "solver.p_tr": 1e3,
    "pc.c_d1": 0.61,
    "pc.c_d2": 0.61,
    "meter.c_dc": 0.70,
    "pc.l_1": 8e-3,
    "pc.l_2": 8e-3,
    "pc.theta_f": math.radians(69.0),
    "pc.m_f": 4e-3,
    "pc.F_c": 0.0,
    "pc.x_max": 0.98e-3,
    "fluid.rho": 996.4,
    "fluid.mu": 0.841e-3,
    "fluid.beta": 2.2e9,
    "fluid.p_vap": 3.7e3,
}

# docs/INTERFACE.md, display units: unit -> {display unit: factor}. "µm" may be spelt "um" (ASCII).
DISPLAY_UNITS = {
    "Pa": {"MPa": MPA_PER_PA, "bar": 1e-5},
    "m3/s": {"L/min": 1.0 / M3S_PER_LPM},
    "m": {"mm": 1e3, ("µm", "um"): 1e6},
    "rad": {"deg": 180.0 / math.pi},
}

# The 25 common and 9 Co-Simulation functions of FMI 2.0: an importer resolves all of them.
FMI2_FUNCTIONS = """
fmi2GetTypesPlatform fmi2GetVersion fmi2SetDebugLogging fmi2Instantiate fmi2FreeInstance
fmi2SetupExperiment fmi2EnterInitializationMode fmi2ExitInitializationMode fmi2Terminate
fmi2Reset fmi2GetReal fmi2GetInteger fmi2GetBoolean fmi2GetString fmi2SetReal fmi2SetInteger
fmi2SetBoolean fmi2SetString fmi2GetFMUstate fmi2SetFMUstate fmi2FreeFMUstate
fmi2SerializedFMUstateSize fmi2SerializeFMUstate fmi2DeSerializeFMUstate
fmi2GetDirectionalDerivative
fmi2SetRealInputDerivatives fmi2GetRealOutputDerivatives fmi2DoStep fmi2CancelStep
fmi2GetStatus fmi2GetRealStatus fmi2GetIntegerStatus fmi2GetBooleanStatus fmi2GetStringStatus
""".split()


def unit_of(variable) -> str | None:
    if variable.unit is not None:
        return variable.unit
    if variable.declaredType is not None:
        return variable.declaredType.unit
    return None


@pytest.fixture(scope="module")
def variables(model_description):
    return {v.name: v for v in model_description.modelVariables}


def test_fmpy_validation_finds_no_problem(fmu_path):
    problems = validate_fmu(str(fmu_path))
    assert problems == [], "fmpy.validation.validate_fmu: " + "; ".join(problems)


def test_archive_layout(fmu_path):
    with zipfile.ZipFile(fmu_path) as z:
        names = set(z.namelist())
    assert "modelDescription.xml" in names
    assert BINARY in names, f"{BINARY} missing; archive holds {sorted(names)}"
    dll = f"binaries/win64/{MODEL_IDENTIFIER}.dll"
    assert dll in names, f"{dll} missing; archive holds {sorted(names)}"
    assert set(supported_platforms(str(fmu_path))) >= {"linux64", "win64"}


def test_identity_and_capabilities(model_description):
    md = model_description
    assert md.fmiVersion == "2.0"
    assert md.modelName == MODEL_IDENTIFIER
    assert md.variableNamingConvention == "structured"
    assert md.coSimulation is not None, "no CoSimulation element"
    cs = md.coSimulation
    assert cs.modelIdentifier == MODEL_IDENTIFIER
    # What the tests in this directory (two instances, state, libcosim) rely on.
    assert not cs.canBeInstantiatedOnlyOncePerProcess
    assert cs.canGetAndSetFMUstate
    assert cs.canSerializeFMUstate
    assert not cs.needsExecutionTool


def declared(variables, name, causality):
    """The variable `name`, which must be declared with `causality`."""
    v = variables.get(name)
    assert v is not None, f"{causality} {name} missing"
    assert v.causality == causality
    return v


@pytest.mark.parametrize("name,unit,start", INPUTS, ids=[i[0] for i in INPUTS])
def test_inputs(variables, name, unit, start):
    v = declared(variables, name, "input")
    assert v.type == "Real"
    assert v.variability == "continuous"
    assert unit_of(v) == unit
    assert v.start is not None, f"{name} needs a start value (inputs in FMI 2.0 do)"
    if start is not None:
        assert float(v.start) == start


def test_h_c_start_is_a_valid_opening(variables):
    v = variables["h_c"]
    h_c = float(v.start)
    assert 0.0 < h_c
    if v.max is not None:
        assert h_c <= float(v.max)


@pytest.mark.parametrize("name,unit", OUTPUTS, ids=[o[0] for o in OUTPUTS])
def test_outputs(variables, model_description, name, unit):
    v = declared(variables, name, "output")
    assert v.type == "Real"
    assert unit_of(v) == unit
    listed = [u.variable.name for u in model_description.outputs]
    assert name in listed, f"{name} not in ModelStructure/Outputs"


@pytest.mark.parametrize("name", PARAMETERS)
def test_parameters(variables, name):
    v = declared(variables, name, "parameter")
    assert v.variability in ("fixed", "tunable")
    assert v.type == PARAMETER_TYPES.get(name, "Real")
    if name in PARAMETER_UNITS:
        assert unit_of(v) == PARAMETER_UNITS[name]
    assert v.start is not None, f"{name} has no default"


@pytest.mark.parametrize("name,default", sorted(PARAMETER_DEFAULTS.items()))
def test_parameter_defaults(variables, name, default):
    v = variables[name]
    if isinstance(default, bool):
        assert v.start.strip().lower() in ("true", "false"), v.start
        assert (v.start.strip().lower() == "true") is default
    elif isinstance(default, int):
        assert int(v.start) == default
    else:
        assert float(v.start) == pytest.approx(default, rel=1e-9)


def test_angles_show_in_degrees(variables):
    for name in ("pc.theta_f", "meter.theta_c"):
        v = variables[name]
        assert unit_of(v) == "rad"
        assert v.displayUnit in (None, "deg")


def test_display_units(model_description):
    units = {u.name: {d.name: d for d in u.displayUnits} for u in model_description.unitDefinitions}
    for unit, wanted in DISPLAY_UNITS.items():
        assert unit in units, f"unit {unit} not in UnitDefinitions"
        for names, factor in wanted.items():
            names = names if isinstance(names, tuple) else (names,)
            found = [units[unit][n] for n in names if n in units[unit]]
            assert found, f"display unit {names[0]} of {unit} missing; have {sorted(units[unit])}"
            assert found[0].factor == pytest.approx(factor, rel=1e-12)
            assert found[0].offset == 0.0


def test_every_used_unit_is_defined(model_description):
    defined = {u.name for u in model_description.unitDefinitions}
    used = {unit_of(v) for v in model_description.modelVariables} - {None}
    assert used <= defined, f"undefined units: {sorted(used - defined)}"


def test_binary_resolves_every_fmi2_function(fmu_dir):
    lib = ctypes.CDLL(str(fmu_dir / BINARY))
    missing = [f for f in FMI2_FUNCTIONS if not hasattr(lib, f)]
    assert missing == [], f"not exported: {missing}"
    lib.fmi2GetVersion.restype = ctypes.c_char_p
    lib.fmi2GetTypesPlatform.restype = ctypes.c_char_p
    assert lib.fmi2GetVersion() == b"2.0"
    assert lib.fmi2GetTypesPlatform() == b"default"


def test_binary_exports_only_fmi2_functions(fmu_dir):
    nm = shutil.which("nm")
    assert nm, "nm (binutils) is needed to list the exported symbols"
    out = subprocess.run(
        [nm, "-D", "--defined-only", str(fmu_dir / BINARY)],
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    # Lines are "address type name"; functions and data (T, D, B, R, ...) all count.
    exported = sorted({line.split()[-1] for line in out.splitlines() if len(line.split()) == 3})
    foreign = [s for s in exported if not s.startswith("fmi2")]
    assert foreign == [], f"symbols exported besides fmi2*: {foreign}"
    assert set(FMI2_FUNCTIONS) <= set(exported)


def test_model_description_in_archive_reads_the_same(fmu_path, model_description):
    # fmpy reads the .fmu directly as well as the extracted directory.
    direct = read_model_description(str(fmu_path))
    assert direct.guid == model_description.guid
    assert [v.name for v in direct.modelVariables] == [
        v.name for v in model_description.modelVariables
    ]
