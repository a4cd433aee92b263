"""Dynamic response (paper Fig. 6).

The inlet pressure is 2 MPa until 0 ms, 14 MPa from 0 to 15 ms and 2 MPa again afterwards;
the outlet is at atmosphere; Coulomb friction is zero. The run starts at -2 ms in the steady
state at 2 MPa (`init.steady`), with the needle opening re-solved for each damper clearance so
that the initial flow is 15 L/min as in the paper ("initial value of 15 l/min"). The inputs
are held constant over each 20 us communication step and the edges fall on communication
points, so each edge is an ideal step. The response to each edge is measured against the
static flow at the new pressure (`metrics.edge_response`).
"""

from dataclasses import dataclass

import numpy as np

from ...paper import DP_MAX_PA, DP_SETTING_PA
from ...units import M_PER_UM, abs_pa, lpm
from ..metrics import EdgeResponse, edge_response
from ..steady import solve_h_c, steady_point

#: Damper clearances of Fig. 6 (`damper.delta_t = damper.delta_p`), um.
CLEARANCES_UM = (20.0, 30.0, 40.0)
#: The reference clearance (Table 1), um.
REFERENCE_CLEARANCE_UM = 30.0
#: Initial flow, L/min.
Q_INITIAL_LPM = 15.0
#: Time line, s: start of the plot, the rise, the fall, the end.
T_START_S, T_RISE_S, T_FALL_S, T_END_S = -2e-3, 0.0, 15e-3, 30e-3
#: Communication step, s (small enough to resolve the spike at the rise).
COMM_STEP_S = 20e-6
#: The variant that keeps every chamber at or above vapour pressure.
CAVITATION_SWITCH = {"model.chamber_cavitation": True}
#: Outputs recorded along the response.
TRACE_NAMES = ("p_u", "q_d", "x", "v", "p_c", "p_p", "contact")


def clearance_params(delta_um):
    """Parameter overrides for a damper clearance (both annuli, as in the paper)."""
    return {"damper.delta_t": delta_um * M_PER_UM, "damper.delta_p": delta_um * M_PER_UM}


def inlet_pa(t_s, h_s=COMM_STEP_S):
    """The inlet pulse (absolute Pa) for the communication step that starts at `t_s`."""
    high = T_RISE_S - 0.5 * h_s < t_s < T_FALL_S - 0.5 * h_s
    return abs_pa(DP_MAX_PA if high else DP_SETTING_PA)


def pulse_run(fmu, params, h_c_m, tolerance=None, h_s=COMM_STEP_S, names=TRACE_NAMES):
    """Runs the pulse from the steady state at 2 MPa; `(t_s array, {name: array})`."""
    fmu.start(
        params=params,
        inputs={"p_u": inlet_pa(T_START_S, h_s), "p_d": abs_pa(0.0), "h_c": h_c_m},
        t0_s=T_START_S,
        tolerance=tolerance,
    )

    def set_inlet(f):
        f.set_inputs({"p_u": inlet_pa(f.time_s, h_s)})

    t, rows = fmu.run(T_END_S, h_s, names, on_step=set_inlet)
    rows = np.array(rows)
    return np.array(t), {n: rows[:, i] for i, n in enumerate(names)}


@dataclass
class PulseResponse:
    """Fig. 6 for one damper clearance."""

    delta_um: float
    h_c_m: float
    t_s: np.ndarray
    trace: dict
    #: Static flows at 2 and 14 MPa with this opening, L/min.
    q_low_lpm: float
    q_high_lpm: float
    rise: EdgeResponse
    fall: EdgeResponse
    #: Lowest damping-chamber pressure, absolute Pa (below 0: the chamber is in tension).
    p_p_min_pa: float

    @property
    def q_lpm(self):
        """`q_d` in L/min along `t_s`."""
        return lpm(self.trace["q_d"])


@dataclass
class DynamicResult:
    """Fig. 6 for all clearances, and the numerical cross-checks at the reference clearance."""

    responses: list
    #: The same with `model.chamber_cavitation = true` (docs/MODEL.md, "Chamber cavitation").
    cavitating: list
    #: Largest |q_d| difference (L/min) of the rtol 1e-6 run against rtol 1e-8, and against the
    #: paper's fixed-step RK4 (1 us) on the same communication grid.
    dq_rtol_lpm: float
    dx_rtol_m: float
    dq_rk4_lpm: float
    #: The spike at the rise with a 4x finer communication step (5 us), L/min.
    peak_fine_step_lpm: float

    def response(self, delta_um):
        """The response for one clearance."""
        return next(r for r in self.responses if r.delta_um == delta_um)


def pulse_response(fmu, delta_um, extra_params=None):
    """Solves the opening for 15 L/min at 2 MPa with clearance `delta_um` (and parameter
    overrides `extra_params`), runs the pulse and measures both edges."""
    params = dict(clearance_params(delta_um), **(extra_params or {}))
    return measured_pulse(fmu, params, delta_um=delta_um)


def measured_pulse(fmu, params, h_c_m=None, delta_um=None):
    """The pulse with the parameter overrides `params` (the damper clearance included), from the
    needle opening `h_c_m`, or if it is None the one that gives 15 L/min at 2 MPa; both edges
    measured. `delta_um` labels the response (default: `damper.delta_t` in um)."""
    if h_c_m is None:
        h_c_m, _ = solve_h_c(fmu, Q_INITIAL_LPM, params)
    if delta_um is None:
        delta_um = params.get("damper.delta_t", fmu.start_value("damper.delta_t")) / M_PER_UM
    q_low = lpm(steady_point(fmu, params, h_c_m, DP_SETTING_PA, ("q_d",))["q_d"])
    q_high = lpm(steady_point(fmu, params, h_c_m, DP_MAX_PA, ("q_d",))["q_d"])
    t, trace = pulse_run(fmu, params, h_c_m)
    q = lpm(trace["q_d"])
    return PulseResponse(
        delta_um=delta_um,
        h_c_m=h_c_m,
        t_s=t,
        trace=trace,
        q_low_lpm=float(q_low),
        q_high_lpm=float(q_high),
        rise=edge_response(t, q, T_RISE_S, T_FALL_S, q_low, q_high),
        fall=edge_response(t, q, T_FALL_S, T_END_S, q_high, q_low),
        p_p_min_pa=float(np.min(trace["p_p"])),
    )


def run(fmu, progress=lambda msg: None):
    """Fig. 6 for every clearance, the same with chamber cavitation, and the rtol, RK4 and
    step-size cross-checks at 30 um."""
    responses = []
    for delta in CLEARANCES_UM:
        r = pulse_response(fmu, delta)
        responses.append(r)
        progress(
            f"pulse {delta:g} um: spike {r.rise.first_lpm:.1f} L/min, settles in "
            f"{r.rise.t_settle_ms:.2f} ms (rise) / {r.fall.t_settle_ms:.2f} ms (fall)"
        )
    cavitating = [pulse_response(fmu, d, CAVITATION_SWITCH) for d in CLEARANCES_UM]
    progress(
        "pulse with chamber cavitation: settles in "
        + ", ".join(f"{r.rise.t_settle_ms:.2f} ms ({r.delta_um:g} um)" for r in cavitating)
    )
    ref = next(r for r in responses if r.delta_um == REFERENCE_CLEARANCE_UM)
    params = clearance_params(REFERENCE_CLEARANCE_UM)
    _, tight = pulse_run(fmu, params, ref.h_c_m, tolerance=1e-8)
    rk4_params = dict(params, **{"solver.method": 2, "solver.h_fixed": 1e-6})
    _, rk4 = pulse_run(fmu, rk4_params, ref.h_c_m)
    _, fine = pulse_run(fmu, params, ref.h_c_m, h_s=COMM_STEP_S / 4, names=("q_d",))
    result = DynamicResult(
        responses=responses,
        cavitating=cavitating,
        dq_rtol_lpm=float(np.max(np.abs(lpm(tight["q_d"] - ref.trace["q_d"])))),
        dx_rtol_m=float(np.max(np.abs(tight["x"] - ref.trace["x"]))),
        dq_rk4_lpm=float(np.max(np.abs(lpm(rk4["q_d"] - ref.trace["q_d"])))),
        peak_fine_step_lpm=float(np.max(lpm(fine["q_d"]))),
    )
    progress(
        f"pulse cross-checks at 30 um: |dq| vs rtol 1e-8 {result.dq_rtol_lpm:.2e} L/min, "
        f"vs RK4 1 us {result.dq_rk4_lpm:.2e} L/min; spike with 5 us steps "
        f"{result.peak_fine_step_lpm:.2f} L/min"
    )
    return result
