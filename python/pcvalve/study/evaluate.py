"""One sample of a study: the valve with the sample's parameters through the report's scenarios,
reduced to figures of merit.

Two evaluations, each optional in a study file's `[evaluate]`:

- `static`: for each reference flow, the static characteristic over a pressure grid
  (`report.scenarios.static.static_curve`, the report's own code: needle opening, Eq. 15 over
  the operating range, stops) and the cavitation indices along it;
- `pulse`: the paper's Fig. 6 inlet pulse 2 -> 14 -> 2 MPa from 15 L/min
  (`report.scenarios.dynamic.measured_pulse`, measured by `report.metrics.edge_response`).

`needle = "per_sample"` (default) sets the needle opening for each sample, as the valve on the
rig is set for its reference flow; `needle = "base"` keeps the opening that gives the reference
flow with the study's base parameters (the temperature study: a valve set once, then used at
another temperature).

Column names: `<fom>@<q>lpm` for a value per reference flow, `<fom>@<q>lpm@<dp>mpa` for a value
at one inlet-outlet pressure difference (gauge) of a curve, `<fom>` for one value per sample.
Every figure of merit here is a pure function of the sample's parameters: an instance is reset
(`fmi2Reset`) before every run and the needle search starts from the same guess.
"""

from __future__ import annotations

import json
import math
import threading

import numpy as np

from ..paper import DP_SETTING_PA, REFERENCE_FLOWS_LPM
from ..report import metrics
from ..report.fmu import ValveFMU
from ..report.scenarios import dynamic, static
from ..report.steady import solve_h_c
from ..units import MPA_PER_PA, PA_PER_MPA, lpm

#: Static figures of merit per reference flow: name -> meaning.
STATIC_PER_FLOW = {
    "h_c_mm": "needle opening, mm",
    "q_set_lpm": "flow at the 2 MPa setting point, L/min",
    "dq_plus_pct": "flow variation index dQ+ (Eq. 15) over the operating range, %",
    "sigma_min": "smallest cavitation index of the two throttles over the operating range",
    "r_m_min": "smallest r_m over the operating range",
    "r_m_max": "largest r_m over the operating range",
    "r_m_mean": "mean r_m over the operating range",
    "dp_leave_left_mpa": "pressure difference at which the spool leaves its left stop, MPa",
    "dp_reach_right_mpa": "pressure difference at which the spool reaches its right stop, MPa",
}
#: Static curves, one value per reference flow and curve pressure.
STATIC_CURVES = {
    "r_m": "dimensionless intermediate pressure (Fig. 13)",
    "q_lpm": "held flow, L/min",
    "sigma": "smaller cavitation index of the two throttles",
}
#: Static figures of merit over all reference flows.
STATIC_OVERALL = {
    "sigma_worst": "smallest throttle cavitation index over all flows and the operating range",
    "dq_plus_max_pct": "largest dQ+ over the reference flows, %",
}
#: Figures of merit of the Fig. 6 pulse.
PULSE = {
    "spike_lpm": "largest flow after the rise, L/min",
    "spike_pct": "spike over the static flow at 14 MPa, %",
    "undershoot_pct": "undershoot after the spike, % of the static flow at 14 MPa",
    "settle_rise_ms": "settling into 1 % after the rise, ms",
    "dip_lpm": "smallest flow after the fall, L/min",
    "dip_pct": "dip below the static flow at 2 MPa, %",
    "fall_overshoot_pct": "overshoot after the dip, % of the static flow at 2 MPa",
    "settle_fall_ms": "settling into 1 % after the fall, ms",
    "p_p_min_mpa": "lowest damping-chamber pressure, absolute MPa",
    "q_low_lpm": "static flow at 2 MPa, L/min",
    "q_high_lpm": "static flow at 14 MPa, L/min",
}
NEEDLE_MODES = ("per_sample", "base")


def _error(where, msg):
    from .spec import StudyError

    return StudyError(f"{where}: {msg}")


def flow_tag(q_lpm):
    return f"{q_lpm:g}lpm"


def pressure_tag(dp_mpa):
    return f"{dp_mpa:g}mpa"


def check_settings(table, variables):
    """Checks `[evaluate]` of a study file; returns `(settings, figure-of-merit columns)`."""
    del variables  # the evaluations take no FMU names of their own
    settings, columns = {}, []
    if not table:
        raise _error("evaluate", "no evaluation (static, pulse)")
    for kind, section in table.items():
        where = f"evaluate.{kind}"
        if kind not in ("static", "pulse"):
            raise _error(where, "unknown evaluation (known: static, pulse)")
        if not isinstance(section, dict):
            raise _error(where, "expected a table")
        allowed = {"figures_of_merit", "needle"}
        if kind == "static":
            allowed |= {"reference_flows_lpm", "dp_grid_mpa", "curve_mpa"}
        for key in section:
            if key not in allowed:
                known = ", ".join(sorted(allowed))
                raise _error(f"{where}.{key}", f"unknown field (known: {known})")
        needle = section.get("needle", "per_sample")
        if needle not in NEEDLE_MODES:
            raise _error(f"{where}.needle", f"{needle!r} is not one of {', '.join(NEEDLE_MODES)}")
        foms = section.get("figures_of_merit")
        if not isinstance(foms, list) or not foms:
            raise _error(f"{where}.figures_of_merit", "missing or empty")
        known = (
            {**STATIC_PER_FLOW, **STATIC_CURVES, **STATIC_OVERALL} if kind == "static" else PULSE
        )
        for i, f in enumerate(foms):
            if f not in known:
                raise _error(
                    f"{where}.figures_of_merit[{i}]",
                    f"{f!r} is not a figure of merit of {kind} (known: {', '.join(known)})",
                )
        s = {"needle": needle, "figures_of_merit": list(foms)}
        if kind == "static":
            flows = section.get("reference_flows_lpm", list(REFERENCE_FLOWS_LPM))
            if not flows or not all(isinstance(q, int | float) and q > 0 for q in flows):
                raise _error(f"{where}.reference_flows_lpm", "expected positive flows")
            g = section.get("dp_grid_mpa", [0.0, 14.0, 0.25])
            if len(g) != 3 or not g[2] > 0 or not g[1] > g[0] or g[0] < 0:
                raise _error(f"{where}.dp_grid_mpa", "expected [start, stop, step] in MPa")
            n = int(round((g[1] - g[0]) / g[2])) + 1
            grid = [round(g[0] + k * g[2], 9) for k in range(n)]
            curve = section.get("curve_mpa", [])
            for i, p in enumerate(curve):
                if not any(abs(p - x) < 1e-9 for x in grid):
                    raise _error(f"{where}.curve_mpa[{i}]", f"{p} MPa is not on dp_grid_mpa")
            s.update(
                reference_flows_lpm=[float(q) for q in flows],
                grid_mpa=grid,
                curve_mpa=[float(p) for p in curve],
            )
            for f in foms:
                if f in STATIC_OVERALL:
                    columns.append(f)
                elif f in STATIC_PER_FLOW:
                    columns.extend(f"{f}@{flow_tag(q)}" for q in flows)
                else:
                    if not curve:
                        raise _error(f"{where}.curve_mpa", f"the curve {f!r} needs pressures")
                    columns.extend(
                        f"{f}@{flow_tag(q)}@{pressure_tag(p)}" for q in flows for p in curve
                    )
        else:
            columns.extend(foms)
        settings[kind] = s
    return settings, columns


# ------------------------------------------------------------------------------ on a worker

_LOCAL = threading.local()


def fmu_for(path):
    """This thread's instance of the FMU at `path`, made once and reused (reset every run)."""
    cache = getattr(_LOCAL, "fmus", None)
    if cache is None:
        cache = _LOCAL.fmus = {}
    fmu = cache.get(str(path))
    if fmu is None:
        fmu = cache[str(path)] = ValveFMU(path, instance_name="study")
    return fmu


def _base_opening(fmu, base, q_lpm):
    """The needle opening for `q_lpm` at 2 MPa with the base parameters (memoized: pure)."""
    memo = getattr(_LOCAL, "openings", None)
    if memo is None:
        memo = _LOCAL.openings = {}
    key = (str(fmu.path), json.dumps(base, sort_keys=True), q_lpm)
    if key not in memo:
        memo[key] = solve_h_c(fmu, q_lpm, dict(base))[0]
    return memo[key]


def _masked(values, mask, fn):
    v = np.asarray(values)[mask]
    return float(fn(v)) if v.size else math.nan


def _finite(fn, values):
    """`fn` of the finite `values`, NaN if there is none."""
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    return float(fn(v)) if v.size else math.nan


def _static(fmu, s, params, base):
    out = {}
    grid_pa = np.array(s["grid_mpa"]) * PA_PER_MPA
    case = static.Case("study", "study sample", params)
    sigma_mins, dq = [], []
    for q in s["reference_flows_lpm"]:
        h_c = _base_opening(fmu, base, q) if s["needle"] == "base" else None
        c = static.static_curve(fmu, case, q, grid_pa, h_c_m=h_c)
        d = c.data
        dp = d["dp_mpa"]
        op = metrics.operating_mask(dp, d["contact"])
        sigma = np.minimum(d["sigma_1"], d["sigma_2"])
        q_lpm = lpm(d["q_d"])
        per_flow = {
            "h_c_mm": c.h_c_m * 1e3,
            "q_set_lpm": float(np.interp(DP_SETTING_PA * MPA_PER_PA, dp, q_lpm)),
            "dq_plus_pct": c.dq_plus_pct,
            "sigma_min": _masked(sigma, op, np.min),
            "r_m_min": _masked(d["r_m"], op, np.min),
            "r_m_max": _masked(d["r_m"], op, np.max),
            "r_m_mean": _masked(d["r_m"], op, np.mean),
            "dp_leave_left_mpa": c.dp_leave_left_mpa,
            "dp_reach_right_mpa": c.dp_reach_right_mpa,
        }
        sigma_mins.append(per_flow["sigma_min"])
        dq.append(c.dq_plus_pct)
        tag = flow_tag(q)
        for f, value in per_flow.items():
            out[f"{f}@{tag}"] = float(value)
        curves = {"r_m": d["r_m"], "q_lpm": q_lpm, "sigma": sigma}
        for p in s["curve_mpa"]:
            i = int(np.argmin(np.abs(dp - p)))
            for f, values in curves.items():
                out[f"{f}@{tag}@{pressure_tag(p)}"] = float(values[i])
    out["sigma_worst"] = _finite(np.min, sigma_mins)
    out["dq_plus_max_pct"] = _finite(np.max, dq)
    return out


def _pulse(fmu, s, params, base):
    h_c = _base_opening(fmu, base, dynamic.Q_INITIAL_LPM) if s["needle"] == "base" else None
    r = dynamic.measured_pulse(fmu, params, h_c_m=h_c)
    return {
        "spike_lpm": r.rise.first_lpm,
        "spike_pct": r.rise.first_pct,
        "undershoot_pct": r.rise.counter_pct,
        "settle_rise_ms": r.rise.t_settle_ms,
        "dip_lpm": r.fall.first_lpm,
        "dip_pct": r.fall.first_pct,
        "fall_overshoot_pct": r.fall.counter_pct,
        "settle_fall_ms": r.fall.t_settle_ms,
        "p_p_min_mpa": r.p_p_min_pa * MPA_PER_PA,
        "q_low_lpm": r.q_low_lpm,
        "q_high_lpm": r.q_high_lpm,
    }


def evaluate_sample(fmu, settings, values):
    """The figure-of-merit columns of one sample: `values` (`{name: SI value}`) over the base
    parameters of `settings` (`Study.settings()`)."""
    base = settings["base"]
    params = dict(base)
    params.update(values)
    out = {}
    ev = settings["evaluate"]
    if "static" in ev:
        out.update(_static(fmu, ev["static"], params, base))
    if "pulse" in ev:
        out.update(_pulse(fmu, ev["pulse"], params, base))
    return out
