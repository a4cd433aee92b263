"""Physical checks of the report's scenarios through the packed FMU (fmpy). Each can fail:
they state what the paper reports, or what the physics demands, as an inequality.

The scenario code is the report's own (`demo.scenarios`), so what is tested is what is
reported.
"""

import math

import pytest

from pcvalve.paper import REFERENCE_FLOWS_LPM
from pcvalve.report import run as demo_run
from pcvalve.report.scenarios import dynamic, hysteresis, static
from pcvalve.report.steady import steadiness


@pytest.fixture(scope="module")
def curves(fmu):
    """Static curves of both cases at every reference flow."""
    return {
        (c.key, q): static.static_curve(fmu, c, q)
        for c in static.cases(fmu)
        for q in REFERENCE_FLOWS_LPM
    }


@pytest.fixture(scope="module")
def pulses(fmu):
    """The Fig. 6 pulse for every clearance."""
    return {d: dynamic.pulse_response(fmu, d) for d in dynamic.CLEARANCES_UM}


def _settle(t_ms):
    return math.inf if math.isnan(t_ms) else t_ms


def test_reference_flow_is_met_at_2_mpa(curves):
    for (case, q_ref), c in curves.items():
        i = int(abs(c.data["dp_mpa"] - 2.0).argmin())
        assert c.q_lpm[i] == pytest.approx(q_ref, rel=1e-8), (case, q_ref)


def test_compensation_lowers_flow_variation_at_15_lpm(curves):
    without = curves[("uncompensated", 15.0)].dq_plus_pct
    with_ring = curves[("compensated", 15.0)].dq_plus_pct
    assert with_ring < without, (with_ring, without)
    assert with_ring > 0.0


def test_flow_falls_with_pressure_more_without_compensation(curves):
    """The flow force closes the valve: at 15 L/min the flow at 14 MPa is below the 2 MPa value,
    and more so without the ring (paper Sec. 1 and Fig. 5)."""
    drop = {k: c.q_lpm[-1] - 15.0 for (k, q), c in curves.items() if q == 15.0}
    assert drop["uncompensated"] < drop["compensated"] < 0.0


def test_stops_where_the_paper_puts_them(curves):
    """Left stop only at low pressure difference; the 2.7 L/min setting, and only it, reaches
    the right stop at a high one (paper: above about 10 MPa)."""
    for (case, q), c in curves.items():
        assert c.dp_leave_left_mpa < 1.0, (case, q)
        if q == 2.7:
            assert 8.0 < c.dp_reach_right_mpa < 13.0, (case, c.dp_reach_right_mpa)
        else:
            assert math.isnan(c.dp_reach_right_mpa), (case, q)


def test_static_points_are_steady(fmu, curves):
    c = curves[("compensated", 15.0)]
    for dp in (1e6, 7e6, 14e6):
        drift, speed = steadiness(fmu, c.case.params, c.h_c_m, dp)
        assert drift < 1e-7 and speed < 1e-6, (dp, drift, speed)


def test_flow_returns_within_1pct_a_few_ms_after_the_rise(pulses):
    for delta in (30.0, 40.0):
        r = pulses[delta]
        assert r.rise.first_lpm > 1.5 * r.q_low_lpm, "no spike at the rise"
        assert r.rise.t_settle_ms < 5.0, (delta, r.rise.t_settle_ms)


def test_wider_damper_clearance_settles_faster(pulses):
    for edge in ("rise", "fall"):
        t = [_settle(getattr(pulses[d], edge).t_settle_ms) for d in (20.0, 30.0, 40.0)]
        assert t[0] > t[1] > t[2], (edge, t)


def test_pressure_drop_response_is_slower_than_rise(pulses):
    for d, r in pulses.items():
        assert _settle(r.fall.t_settle_ms) > r.rise.t_settle_ms, d


def test_hysteresis_vanishes_without_friction_and_grows_with_it(fmu, curves):
    c = curves[("compensated", 15.0)]
    h = [hysteresis.loop_run(fmu, c.case.params, c.h_c_m, f_c).h_pct for f_c in (0.0, 1.0, 3.0)]
    assert h[0] < 0.02, f"H = {h[0]:.4f} % at F_c = 0"
    assert h[0] < h[1] < h[2], h


def test_loops_are_quasi_static(fmu, curves):
    """Halving the ramp rate changes H by much less than the fit tolerance of the report."""
    c = curves[("compensated", 15.0)]
    fast = hysteresis.loop_run(fmu, c.case.params, c.h_c_m, 2.0)
    slow = hysteresis.loop_run(fmu, c.case.params, c.h_c_m, 2.0, leg_s=2 * hysteresis.LEG_S)
    assert abs(fast.h_pct - slow.h_pct) < 0.01, (fast.h_pct, slow.h_pct)


def test_demo_writes_figures_csvs_and_report(tmp_path):
    """`pcvalve.report.run` end to end: every figure with its CSV, and the report's header."""
    assert demo_run.main(["--out", str(tmp_path)]) == 0
    pngs = sorted(tmp_path.glob("*.png"))
    assert len(pngs) >= 12
    for png in pngs:
        assert png.with_suffix(".csv").is_file(), png.name
    text = (tmp_path / "report.md").read_text()
    assert "FMU SHA-256" in text and "git commit" in text
    assert "Figures of merit" in text
