"""The rig under libcosim's ECCO algorithm (energy-conservation-based co-simulation: adaptive
steps from the power residual of declared power bonds), against libcosim's fixed-step Jacobi
and the project's Jacobian coupling, on the coupling study's scenario (`rig.study.Scenario`:
the bypass closes from fully open to 30 % between 20 and 60 ms, 0.2 s, below the
accumulator's precharge throughout: the stiff regime of the node).

The system is the SSP file's (`ssp.rig`: the six components and their connections, the
default configuration's start values), built with libcosimpy's calls, with the bypass schedule
of the scenario in the `schedule` table. Two power bonds: node and valve (`node.p` with
`node.q_out1` against `valve.q_u` with `valve.p_u`) and node and bypass (`node.p` with
`node.q_out2` against `bypass.q` with `bypass.p_u`).

**Energy residual.** The volume balance's residual `r` (pump delivery minus the volumes the
valve and the bypass took and the node stored, from the FMUs' own integrals,
`rig.analysis.volume_balance`) grows in a step by the volume the coupling lost or created at
the node's interfaces, the two bonds and the pump's connection. At the node's pressure that is
the energy the coupling lost or created (the hydraulic work `p dV`):

    E = sum_k (p_k + p_{k+1}) / 2 (r_{k+1} - r_k)     (J)

The same measure for every scheme: what each side of an interface integrated comes from the
FMUs, not from a rule of quadrature. The table gives the largest magnitude over the run.
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass

import numpy as np
from libcosimpy.CosimAlgorithm import CosimAlgorithm, EccoParams
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimSlave import CosimLocalSlave

from ..paths import fmu_path
from ..rig.analysis import errors, volume_balance
from ..rig.master import Master
from ..rig.study import H_REF, Scenario
from ..rig.system import Sweep
from . import rig
from .engines import NS, SIGNALS, Recorder, set_initial_values

#: ECCO's settings: the first step, bounds, and the tolerances on the power residual. The
#: first step and the lower bound below the explicit coupling's limit (59 us fully open).
ECCO = EccoParams(
    safety_factor=0.8,
    step_size=1e-5,
    min_step_size=1e-6,
    max_step_size=1e-3,
    min_change_rate=0.2,
    max_change_rate=1.5,
    abs_tolerance=1e-4,
    rel_tolerance=1e-4,
    p_gain=0.2,
    i_gain=0.15,
)
#: ECCO's tolerances in the table (absolute and relative alike).
ECCO_TOLERANCES = (1e-4, 1e-5)
#: Fixed steps of libcosim's Jacobi and of the Jacobian coupling in the table, s.
FIXED_STEPS = (2e-5, 5e-5)
JACOBIAN_STEPS = (1e-4, 1e-3)
#: The two power bonds: (effort side, its output, its input), (flow side, output, input).
BONDS = (
    (("node", "p", "q_out1"), ("valve", "q_u", "p_u")),
    (("node", "p", "q_out2"), ("bypass", "q", "p_u")),
)


def start_values(scenario: Scenario) -> dict:
    """The default configuration's start values with the scenario's bypass schedule."""
    values = {p.name: p.value for p in rig.parameters(rig.configurations()[0], Sweep())}
    values = {k: v for k, v in values.items() if not k.startswith("schedule.")}
    values.update(
        {
            "schedule.n": 2,
            "schedule.t_1": scenario.t0,
            "schedule.y_1": scenario.s0,
            "schedule.t_2": scenario.t1,
            "schedule.y_2": scenario.s1,
            "bypass.opening": scenario.s0,
        }
    )
    return values


def run(values: dict, t_end: float, h: float | None = None, params: EccoParams = ECCO) -> dict:
    """The system in libcosim: fixed-step Jacobi at `h`, or ECCO with `params` if `h` is None.
    Signals (`engines.SIGNALS` names) after every step, `t`, `steps`, `wall_s`."""
    log_output_level(CosimLogLevel.WARNING)
    algorithm = None
    if h is None:
        algorithm = CosimAlgorithm.create_ecco_algorithm(params)
        execution = CosimExecution.from_algorithm(algorithm)
    else:
        execution = CosimExecution.from_step_size(step_size=round(h * NS))
    index, refs = {}, {}
    for name, ident in rig.COMPONENTS.items():
        slave = CosimLocalSlave(fmu_path=str(fmu_path(ident)), instance_name=name)
        index[name] = execution.add_local_slave(local_slave=slave)
        if index[name] < 0:
            raise RuntimeError(f"libcosim refused {ident}")
        refs[name] = {v.name.decode(): v.reference for v in execution.slave_variables(index[name])}
    set_initial_values(execution, index, refs, values)
    for c in rig.connections():
        a, b = (c.start_element, c.start_connector), (c.end_element, c.end_connector)
        status = execution.connect_real_variables(
            index[a[0]], refs[a[0]][a[1]], index[b[0]], refs[b[0]][b[1]]
        )
        if status != 0:
            raise RuntimeError(f"libcosim: cannot connect {c.describe()}")
    if algorithm is not None:
        for (e, e_out, e_in), (f, f_out, f_in) in BONDS:
            status = algorithm.add_power_bond(
                index[e], refs[e][e_out], refs[e][e_in], index[f], refs[f][f_out], refs[f][f_in]
            )
            if status != 0:
                raise RuntimeError(f"libcosim: cannot add the power bond {e}-{f}")
    recorder = Recorder(execution, index, refs, SIGNALS)
    times: list[float] = []
    end_ns = round(t_end * NS)
    wall = time.perf_counter()
    now = 0
    while now < end_ns:
        if not execution.step():
            raise RuntimeError(f"libcosim failed at t = {now / NS} s: {execution.status()}")
        now = execution.status().current_time
        times.append(now / NS)
        recorder.record()
    wall = time.perf_counter() - wall
    out = recorder.arrays()
    out["t"] = np.array(times)
    out["steps"] = np.array(len(times))
    out["wall_s"] = np.array(wall)
    return out


def _with_start(d: dict, start: dict) -> dict:
    """The run's signals with the start point (from the reference) in front."""
    return {
        k: np.concatenate([[start[k]], d[k]]) if np.ndim(d[k]) else d[k]
        for k in d
        if k in start or np.ndim(d[k]) == 0
    }


def energy_residual(d) -> np.ndarray:
    """Running energy residual at the node's interfaces, J (module documentation)."""
    r = volume_balance(d)
    p = d["p"]
    return np.cumsum(0.5 * (p[:-1] + p[1:]) * np.diff(r))


@dataclass
class Row:
    """One run of the comparison."""

    engine: str
    step: str
    steps: int
    wall_s: float
    p_rms_pa: float
    energy_j: float
    #: The energy residual relative to the hydraulic energy the pump delivered.
    energy_rel: float = float("nan")
    ok: bool = True


def compare(
    scenario: Scenario = Scenario(),
    h_ref: float = H_REF,
    fixed_steps=FIXED_STEPS,
    jacobian_steps=JACOBIAN_STEPS,
    tolerances=ECCO_TOLERANCES,
) -> tuple[list[Row], dict]:
    """The table's rows and the runs (by label): ECCO, libcosim's fixed step, the Jacobian
    coupling, each against the Jacobian coupling at `h_ref`."""
    setup = rig.configurations()[0].setup()
    opening = scenario.opening()
    ref = Master(setup, "jacobian", h_ref).run(scenario.t_end, opening)
    if not ref.ok:
        raise RuntimeError(f"the reference failed: {ref.failure}")
    start = {k: v[0] for k, v in ref.data.items()}
    values = start_values(scenario)
    rows, runs = [], {"reference": ref.data}
    for tol in tolerances:
        params = dataclasses.replace(ECCO, abs_tolerance=tol, rel_tolerance=tol)
        d = _with_start(run(values, scenario.t_end, None, params), start)
        runs[f"ecco@{tol:g}"] = d
        median = float(np.median(np.diff(d["t"])))
        step = f"adaptive (tolerance {tol:g}), median {median * 1e6:.0f} us"
        rows.append(_row("libcosim ECCO", step, d, ref))
    for h in fixed_steps:
        try:
            d = _with_start(run(values, scenario.t_end, h), start)
        except RuntimeError:
            rows.append(
                Row("libcosim fixed step", f"{h * 1e6:g} us", 0, 0.0, np.nan, np.nan, ok=False)
            )
            continue
        runs[f"libcosim@{h:g}"] = d
        rows.append(_row("libcosim fixed step", f"{h * 1e6:g} us", d, ref))
    for h in jacobian_steps:
        tr = Master(setup, "jacobian", h).run(scenario.t_end, opening)
        runs[f"jacobian@{h:g}"] = tr.data
        e = energy_residual(tr.data)
        rows.append(
            Row(
                "fmpy master, Jacobian coupling",
                f"{h * 1e6:g} us",
                tr.steps,
                tr.wall_s,
                errors(tr, ref).p_rms if tr.ok else np.nan,
                float(np.abs(e).max()),
                float(np.abs(e).max()) / delivered(tr.data),
                tr.ok,
            )
        )
    return rows, runs


def _row(engine: str, step: str, d: dict, ref) -> Row:
    e = energy_residual(d)
    return Row(
        engine,
        step,
        int(d["steps"]),
        float(d["wall_s"]),
        errors(d, ref).p_rms,
        float(np.abs(e).max()),
        float(np.abs(e).max()) / delivered(d),
    )


def delivered(d) -> float:
    """Hydraulic energy the pump delivered into the node, J (trapezoidal over the points)."""
    return float(np.sum(0.5 * (d["p"][:-1] + d["p"][1:]) * np.diff(d["vol_pump"])))


def table(rows: list[Row], h_ref: float = H_REF) -> str:
    """The comparison as a Markdown table."""
    lines = [
        f"| engine | step | steps | wall time | RMS pressure error vs Jacobian at "
        f"{h_ref * 1e6:g} us | energy residual | of the energy delivered |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        if not r.ok:
            lines.append(f"| {r.engine} | {r.step} | failed | | | | |")
            continue
        lines.append(
            f"| {r.engine} | {r.step} | {r.steps} | {r.wall_s:.2f} s | "
            f"{r.p_rms_pa / 1e3:.3g} kPa | {r.energy_j * 1e3:.3g} mJ | {r.energy_rel:.1e} |"
        )
    return "\n".join(lines) + "\n"
