"""Fig. 6 through the packed valve FMU in fmpy, as an importer runs it, in three ways:

(a) Co-Simulation, the FMU's adaptive Radau IIA, at 1 ms and 0.1 ms communication steps;
(b) Model Exchange, fmpy's CVODE integrating the FMU's states and events (rtol 1e-6);
(c) Co-Simulation with the paper's method, fixed-step RK4 at 1 us (solver.method = 2).

Prints wall time (best of three runs, including fmpy's own work per communication point, which
dominates the fast cases; `cargo bench --bench fig6` gives the integrators' own cost), the
right-hand-side evaluations (Co-Simulation: the FMU's own count from its logSolver messages;
Model Exchange: fmpy's fmi2GetDerivatives calls, which include CVODE's difference Jacobians),
counted in one more run that is not timed, the largest deviation of q_d and x from a tight
reference (Co-Simulation Radau at solver.rtol = 1e-9, 0.1 ms output), and how many times
faster each case is than (b) and (c). Figures only: nothing is asserted. Usage (`make bench`
runs it):

    .venv/bin/python -m pcvalve.bench_interfaces target/fmu/PCFlowControlValve.fmu

The scenario is `pcvalve.fig6_step`'s.
"""

from __future__ import annotations

import re
import sys
import time

import numpy as np
from fmpy import extract, read_model_description, simulate_fmu

from .fig6_step import STEP as OUT
from .fig6_step import T_END, input_signal
from .units import M3S_PER_LPM


def run(fmu_dir, fmi_type, step, start=None, rtol=None):
    """Best wall time of three runs (s), the result, and the rhs evaluations of a fourth run."""
    kw = options(fmu_dir, fmi_type, step, start, rtol)
    best, res = float("inf"), None
    for _ in range(3):
        t0 = time.perf_counter()
        res = simulate_fmu(fmu_dir, **kw)
        best = min(best, time.perf_counter() - t0)
    return best, res, rhs_evaluations(fmu_dir, kw)


def rhs_evaluations(fmu_dir, kw):
    """Right-hand-side evaluations of one run with the options `kw`: Model Exchange counts
    fmpy's fmi2GetDerivatives calls, Co-Simulation sums the `N rhs` of the FMU's logSolver
    messages."""
    count = [0]
    if kw["fmi_type"] == "ModelExchange":

        def on_call(line):
            if line.startswith("fmi2GetDerivatives("):
                count[0] += 1

        simulate_fmu(fmu_dir, fmi_call_logger=on_call, **kw)
    else:
        pattern = re.compile(rb" (\d+) rhs")

        def on_log(_env, _name, _status, _category, message):
            m = pattern.search(message)
            if m:
                count[0] += int(m.group(1))

        simulate_fmu(fmu_dir, debug_logging=True, logger=on_log, **kw)
    return count[0]


def options(fmu_dir, fmi_type, step, start=None, rtol=None):
    h_c = next(
        float(v.start) for v in read_model_description(fmu_dir).modelVariables if v.name == "h_c"
    )
    kw = dict(
        fmi_type=fmi_type,
        start_time=0.0,
        stop_time=T_END,
        output_interval=OUT if fmi_type == "ModelExchange" else step,
        input=input_signal(h_c),
        start_values=start or {},
        output=["q_d", "x"],
    )
    if fmi_type == "CoSimulation":
        kw["step_size"] = step
    else:
        kw["solver"] = "CVode"
        kw["relative_tolerance"] = rtol
    return kw


def deviation(ref, res):
    """Largest deviation at the case's own output points (the reference has all of them)."""
    t = res["time"]
    dq = np.max(np.abs(res["q_d"] - np.interp(t, ref["time"], ref["q_d"]))) / M3S_PER_LPM
    dx = np.max(np.abs(res["x"] - np.interp(t, ref["time"], ref["x"]))) * 1e6
    return dq, dx


def main() -> None:
    fmu_dir = extract(sys.argv[1])
    ref = simulate_fmu(fmu_dir, **options(fmu_dir, "CoSimulation", OUT, {"solver.rtol": 1e-9}))
    cases = [
        ("(a) CS Radau, 1 ms steps", "CoSimulation", 1e-3, None, None),
        ("(a) CS Radau, 0.1 ms steps", "CoSimulation", 1e-4, None, None),
        ("(b) ME fmpy CVODE, rtol 1e-6", "ModelExchange", None, None, 1e-6),
        (
            "(c) CS RK4 at 1 us, 0.1 ms steps",
            "CoSimulation",
            1e-4,
            {"solver.method": 2, "solver.h_fixed": 1e-6},
            None,
        ),
    ]
    rows = []
    for name, kind, step, start, rtol in cases:
        wall, res, rhs = run(fmu_dir, kind, step, start, rtol)
        rows.append((name, wall, rhs, *deviation(ref, res)))
    me, rk4 = rows[2][1], rows[3][1]
    print("Fig. 6 through fmpy (best of 3; deviations against CS Radau at rtol 1e-9)")
    print(
        f"{'case':36s} {'wall s':>9s} {'rhs':>8s} {'max|dq_d| L/min':>16s} {'max|dx| um':>11s} "
        f"{'(b) / case':>11s} {'(c) / case':>11s}"
    )
    for name, wall, rhs, dq, dx in rows:
        print(
            f"{name:36s} {wall:9.4f} {rhs:8d} {dq:16.2e} {dx:11.2e} {me / wall:10.1f}x "
            f"{rk4 / wall:10.1f}x"
        )


if __name__ == "__main__":
    main()
