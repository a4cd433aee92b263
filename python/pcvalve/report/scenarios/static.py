"""Static characteristic (paper Fig. 5a, 5b and the simulation side of Fig. 8-11).

Flow against the inlet-outlet pressure difference, 0-14 MPa, outlet at atmosphere, for the
reference flows 2.7, 5, 10 and 15 L/min, with the flow-force compensation ring (Table 1,
`pc.D0` = 10.01 mm) and without it (the paper's case `pc.D0 = pc.d1`). For each curve the
needle opening `h_c` is searched so that the static flow is the reference flow at 2 MPa, and
the flow variation index dQ+ (Eq. 15) is taken over the operating range (`metrics`).
"""

import math
from dataclasses import dataclass, field

import numpy as np

from ...paper import DP_MAX_PA, REFERENCE_FLOWS_LPM
from ...units import lpm
from .. import metrics
from ..steady import solve_h_c, steadiness, sweep

#: Pressure grid of the static curves, Pa (0 to 14 MPa in 50 kPa steps).
DP_GRID_PA = np.linspace(0.0, DP_MAX_PA, 281)
#: Pressure differences at which each curve's static point is confirmed by a short run, Pa.
STEADINESS_DP_PA = (1e6, 2e6, 7e6, 14e6)


@dataclass(frozen=True)
class Case:
    """A valve variant: `key` for file names, `label` for legends, parameter overrides."""

    key: str
    label: str
    params: dict = field(default_factory=dict)


def cases(fmu):
    """The two variants of Fig. 5: with compensation (Table 1) and without (`D0 = d1`)."""
    d1_m, d0_m = fmu.start_value("pc.d1"), fmu.start_value("pc.D0")
    return (
        Case("uncompensated", "without flow-force compensation (D0 = d1)", {"pc.D0": d1_m}),
        Case("compensated", f"with flow-force compensation (D0 = {d0_m * 1e3:.2f} mm)", {}),
    )


@dataclass
class StaticCurve:
    """One static characteristic."""

    case: Case
    q_ref_lpm: float
    h_c_m: float
    #: `{output name: array}` along `dp_mpa`, SI values as the FMU gives them, plus `dp_mpa`.
    data: dict
    #: Eq. 15 over the operating range (`metrics.operating_mask`), %.
    dq_plus_pct: float
    #: Eq. 15 over every point off the left stop (no 1 MPa lower bound), %.
    dq_plus_off_stop_pct: float
    #: Eq. 15 over the operating-range points where the spool is off both stops, %.
    dq_plus_regulating_pct: float
    #: Where the spool leaves the left stop / first reaches the right stop, MPa (NaN: never).
    dp_leave_left_mpa: float
    dp_reach_right_mpa: float

    @property
    def q_lpm(self):
        """The static flow `q_d` in L/min."""
        return lpm(self.data["q_d"])


def sensitivity_cases(fmu):
    """What-ifs on the two quantities the flow variation hinges on, at 15 L/min: the jet angle
    of the steady flow force (fixed at 69 deg by the paper) and the compensation annulus
    (`D0 - d1` = 25 um in Table 1). They show how far an unknown would have to move; they are
    not fits and nothing else uses them."""
    d0_m, theta = fmu.start_value("pc.D0"), fmu.start_value("pc.theta_f")
    no_ring = {"pc.D0": fmu.start_value("pc.d1")}
    return (
        Case(
            "uncompensated",
            f"no ring, jet angle {math.degrees(theta) - 9:.0f} deg",
            dict(no_ring, **{"pc.theta_f": theta - math.radians(9)}),
        ),
        Case("compensated", "with ring, D0 - 5 um", {"pc.D0": d0_m - 5e-6}),
        Case("compensated", "with ring, D0 + 5 um", {"pc.D0": d0_m + 5e-6}),
    )


@dataclass
class StaticResult:
    """All static curves, keyed by `(case key, reference flow)`."""

    curves: dict
    #: `sensitivity_cases` at 15 L/min: `[(Case, StaticCurve)]`.
    sensitivity: list
    #: Largest relative `q_d` change and `|v|` (m/s) in 20 ms runs from static points.
    max_drift_rel: float
    max_speed_m_s: float
    n_steadiness_runs: int

    def curve(self, case_key, q_ref_lpm):
        """The curve of one case and reference flow."""
        return self.curves[(case_key, q_ref_lpm)]


def static_curve(fmu, case, q_ref_lpm, dp_grid_pa=DP_GRID_PA, h_c_m=None):
    """Searches `h_c` for `q_ref_lpm` at 2 MPa (unless the needle opening `h_c_m` is given) and
    computes the curve along `dp_grid_pa`."""
    if h_c_m is None:
        h_c_m, _ = solve_h_c(fmu, q_ref_lpm, case.params)
    data = sweep(fmu, case.params, h_c_m, dp_grid_pa)
    dp, contact = data["dp_mpa"], data["contact"]
    q = lpm(data["q_d"])
    operating = metrics.operating_mask(dp, contact)
    regulating = operating & (contact != metrics.CONTACT_RIGHT_STOP)
    return StaticCurve(
        case=case,
        q_ref_lpm=q_ref_lpm,
        h_c_m=h_c_m,
        data=data,
        dq_plus_pct=metrics.flow_variation_index(q, operating),
        dq_plus_off_stop_pct=metrics.flow_variation_index(
            q, metrics.operating_mask(dp, contact, dp_range_pa=None)
        ),
        dq_plus_regulating_pct=metrics.flow_variation_index(q, regulating),
        dp_leave_left_mpa=metrics.first_crossing(dp, contact, metrics.CONTACT_LEFT_STOP),
        dp_reach_right_mpa=metrics.first_crossing(dp, contact, metrics.CONTACT_RIGHT_STOP),
    )


def run(fmu, progress=lambda msg: None, q_refs_lpm=REFERENCE_FLOWS_LPM):
    """All static curves of both cases, and the steadiness check of their static points."""
    curves = {}
    drift, speed, n = 0.0, 0.0, 0
    for case in cases(fmu):
        for q_ref in q_refs_lpm:
            c = static_curve(fmu, case, q_ref)
            curves[(case.key, q_ref)] = c
            for dp in STEADINESS_DP_PA:
                d, v = steadiness(fmu, case.params, c.h_c_m, dp)
                drift, speed, n = max(drift, d), max(speed, v), n + 1
            progress(
                f"static {case.key:>13} {q_ref:>4g} L/min: h_c = {c.h_c_m * 1e3:.5f} mm, "
                f"dQ+ = {c.dq_plus_pct:.2f} %"
            )
    sensitivity = [(c, static_curve(fmu, c, 15.0)) for c in sensitivity_cases(fmu)]
    progress(
        "static what-ifs at 15 L/min: "
        + ", ".join(f"{c.label}: dQ+ = {r.dq_plus_pct:.2f} %" for c, r in sensitivity)
    )
    return StaticResult(curves, sensitivity, drift, speed, n)
