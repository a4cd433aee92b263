"""The three FMUs of the test rig (PistonPump, Accumulator, NeedleValve) as packed by fmu-pack:
fmpy's validation, a run through fmpy's high-level simulate_fmu, and their documented
variables. (The C-ABI checks, exports, every variable through the shared library, wrong GUID,
are the Rust tests of each crate: fmus/*/tests/fmu.rs.)"""

from __future__ import annotations

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from pcvalve.paths import fmu_path
from pcvalve.rig.system import BYPASS, NODE, PUMP
from pcvalve.units import M3S_PER_LPM, P_ATM_PA, PA_PER_MPA

RIG_FMUS = (PUMP, NODE, BYPASS)


def simulate(ident, stop_time, step_size, start_values, output, **options):
    """A run of the packed FMU `ident` from time 0 through fmpy's simulate_fmu."""
    return simulate_fmu(
        str(fmu_path(ident)),
        start_time=0.0,
        stop_time=stop_time,
        step_size=step_size,
        start_values=start_values,
        output=output,
        **options,
    )


@pytest.mark.parametrize("ident", (*RIG_FMUS, "TableSource"))
def test_fmpy_validation_passes(ident):
    assert validate_fmu(str(fmu_path(ident))) == []


@pytest.mark.parametrize("ident", RIG_FMUS)
def test_every_variable_is_documented_with_a_unit(ident):
    md = read_model_description(str(fmu_path(ident)))
    assert md.coSimulation.modelIdentifier == ident
    assert md.coSimulation.canInterpolateInputs
    assert md.coSimulation.providesDirectionalDerivative
    for v in md.modelVariables:
        assert v.description and len(v.description) > 10, v.name
        if v.type == "Real" and v.name not in (
            "rated.eta_v",
            "orifice.c_d",
            "gas.n",
            "solver.rtol",
            "opening",
        ):
            assert v.unit or (v.declaredType and v.declaredType.unit), (
                f"{ident}.{v.name} has no unit"
            )


def test_pump_delivers_its_rating_with_the_ripple_of_three_pistons():
    # 21 MPa gauge at the rated speed: the mean delivery is the rated 20 L/min.
    res = simulate(
        PUMP, 0.4, 1e-4, {"p": P_ATM_PA + 21 * PA_PER_MPA}, ["q", "vol"], output_interval=1e-4
    )
    mean = res["vol"][-1] / res["time"][-1]
    # Ten whole revolutions are 0.4138 s; over 0.4 s the mean is within the ripple's share.
    assert mean == pytest.approx(20 * M3S_PER_LPM, rel=0.01)
    # Three half-sines at 120 degrees span cos(30 deg) to 1 of their peak around a mean of 3/pi;
    # against the delivered mean (95 % volumetric efficiency at 21 MPa): 14.8 %.
    q = res["q"]
    expected = (1 - np.cos(np.pi / 6)) / (3 / np.pi) / 0.95
    assert (q.max() - q.min()) / q.mean() == pytest.approx(expected, rel=0.02)


def test_node_integrates_a_net_inflow_through_the_precharge():
    # 10 L/min in, 5 out, from atmosphere: the line fills at once, then the gas takes the liquid.
    res = simulate(
        NODE,
        2.0,
        1e-3,
        {"q_in": 10 * M3S_PER_LPM, "q_out1": 5 * M3S_PER_LPM},
        ["p", "vol_stored", "V_gas"],
        output_interval=1e-2,
    )
    assert res["vol_stored"][-1] == pytest.approx(5 * M3S_PER_LPM * 2.0, rel=1e-9)
    assert res["p"][-1] > 1.1e6  # above the precharge
    assert res["V_gas"][-1] < res["V_gas"][0]


def test_needle_valve_follows_the_orifice_law():
    res = simulate(
        BYPASS, 0.01, 1e-3, {"p_u": P_ATM_PA + 14 * PA_PER_MPA, "opening": 0.25}, ["q", "vol", "A"]
    )
    md = {v.name: v for v in read_model_description(str(fmu_path(BYPASS))).modelVariables}
    d, c_d, rho = (float(md[n].start) for n in ("orifice.d", "orifice.c_d", "fluid.rho"))
    area = 0.25 * np.pi * d**2 / 4
    assert res["A"][-1] == pytest.approx(area, rel=1e-12)
    assert res["q"][-1] == pytest.approx(c_d * area * np.sqrt(2 * 14 * PA_PER_MPA / rho), rel=1e-12)
    assert res["vol"][-1] == pytest.approx(res["q"][-1] * 0.01, rel=1e-9)


@pytest.mark.parametrize(
    "ident, start_values, stop_time, compare",
    [
        # Two and a half revolutions at 21 MPa gauge: every piston kink and two angle wraps.
        (PUMP, {"p": P_ATM_PA + 21 * PA_PER_MPA}, 0.1, ("vol", "theta")),
        # 10 L/min in, 5 out, through the precharge (the gas event).
        (
            NODE,
            {"q_in": 10 * M3S_PER_LPM, "q_out1": 5 * M3S_PER_LPM},
            2.0,
            ("p", "vol_stored", "vol_in"),
        ),
        (BYPASS, {"p_u": P_ATM_PA + 14 * PA_PER_MPA, "opening": 0.25}, 0.01, ("vol",)),
    ],
    ids=RIG_FMUS,
)
def test_model_exchange_agrees_with_co_simulation(ident, start_values, stop_time, compare):
    # fmpy's own integrator (CVode with its event handling) on the Model Exchange interface
    # against the FMU's Co-Simulation step.
    runs = {
        fmi_type: simulate(
            ident,
            stop_time,
            stop_time / 100,
            start_values,
            list(compare),
            fmi_type=fmi_type,
            output_interval=stop_time / 100,
            relative_tolerance=1e-8,
        )
        for fmi_type in ("ModelExchange", "CoSimulation")
    }
    me, cs = runs["ModelExchange"], runs["CoSimulation"]
    for name in compare:
        assert me[name][-1] == pytest.approx(cs[name][-1], rel=1e-5), name
