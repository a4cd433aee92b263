"""Regression tests against the committed golden curves (tests/golden/), through fmpy.

Regenerate the golden files with `python -m pcvalve.report --write-golden` after an intended
change of the model; docs/REPORT-METHOD.md explains the tolerances.
"""

import numpy as np
import pytest

from pcvalve.paper import REFERENCE_FLOWS_LPM
from pcvalve.report import golden
from pcvalve.report.scenarios import dynamic, static

STATIC, DYNAMIC, META = golden.load_golden()


@pytest.fixture(scope="module")
def dynamic_now(fmu):
    """The Fig. 6 pulses of every clearance with the FMU under test, at the golden's rtol."""
    return golden.dynamic_curves(fmu, tolerance=golden.RTOL)


@pytest.mark.parametrize("case_key", ["uncompensated", "compensated"])
@pytest.mark.parametrize("q_ref_lpm", REFERENCE_FLOWS_LPM)
def test_static_curve_matches_golden(fmu, case_key, q_ref_lpm):
    case = next(c for c in static.cases(fmu) if c.key == case_key)
    key = golden.static_key(case_key, q_ref_lpm)
    np.testing.assert_allclose(STATIC["dp_mpa"], golden.STATIC_GRID_PA * 1e-6, rtol=0, atol=1e-12)
    curve = static.static_curve(fmu, case, q_ref_lpm, golden.STATIC_GRID_PA)
    rel_tol = META["static"]["rel_tol"]
    h_ref = META["static"]["h_c_m"][key]
    assert abs(curve.h_c_m - h_ref) <= rel_tol * h_ref, (curve.h_c_m, h_ref)
    err = np.max(np.abs(curve.q_lpm - STATIC[f"q_lpm_{key}"])) / q_ref_lpm
    assert err <= rel_tol, f"{key}: max |dq|/q_ref = {err:.2e} > {rel_tol:.1e}"


@pytest.mark.parametrize("delta_um", dynamic.CLEARANCES_UM)
def test_dynamic_response_matches_golden(dynamic_now, delta_um):
    key = golden.dynamic_key(delta_um)
    cols, h_c = dynamic_now
    np.testing.assert_allclose(cols["t_ms"], DYNAMIC["t_ms"], rtol=0, atol=1e-9)
    h_ref = META["dynamic"]["h_c_m"][key]
    assert abs(h_c[key] - h_ref) <= META["static"]["rel_tol"] * h_ref
    bound = META["dynamic"]["bound"][key]
    dq = np.max(np.abs(cols[f"q_lpm_{key}"] - DYNAMIC[f"q_lpm_{key}"]))
    dx = np.max(np.abs(cols[f"x_mm_{key}"] - DYNAMIC[f"x_mm_{key}"]))
    assert dq <= bound["q_lpm"], f"{key}: max |dq| = {dq:.2e} L/min > {bound['q_lpm']:.2e}"
    assert dx <= bound["x_mm"], f"{key}: max |dx| = {dx:.2e} mm > {bound['x_mm']:.2e}"


def test_golden_bounds_are_tight_enough_to_mean_something():
    """The dynamic bound must stay far below what the figures can show (0.01 L/min, 0.1 um)."""
    for key, b in META["dynamic"]["bound"].items():
        assert b["q_lpm"] < 1e-2 and b["x_mm"] < 1e-4, key
    assert META["static"]["rel_tol"] <= 1e-5
