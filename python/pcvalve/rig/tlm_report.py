"""The rig with lines against the direct rig: accuracy, wall time and the largest stable step of
transmission-line coupling (``rig.tlm``) at 1 ms, with Jacobi and Gauss-Seidel masters, against
the direct rig coupled explicitly (``zoh-lc``, libcosim's order) and with the Jacobian
(``jacobian``) of ``rig.master``. Writes ``tlm.md`` and ``tlm.json`` to ``--out``.

    .venv/bin/python -m pcvalve.rig.tlm_report --out target/report/rig [--quick]

Accuracy is measured on the coupling study's scenario (``rig.study.Scenario``: the bypass
closes to 30 % in 40 ms, below the accumulator's precharge), each rig against its own
fine-step run: the rig with lines is another physical system (its hoses carry waves), so each
coupling is judged against the same system at a fine step. Two errors: of the node pressure at
every communication point (the pump ripple included), and of what the rig's gauge and
flowmeter read (means over one pump revolution, ``analysis.flowmeter``). The wall time is for
the paper's 57 s bypass sweep (``Sweep``) where the coupling runs it at its step, and for the
0.2 s scenario otherwise.
"""

from __future__ import annotations

import argparse
import json
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from ..units import M3S_PER_LPM, P_ATM_PA, PA_PER_MPA
from .analysis import characteristic, flowmeter, pump_revolution_s
from .master import Master, Trace
from .study import Scenario
from .system import RigSetup, Sweep
from .tlm import SCHEMES as TLM_SCHEMES
from .tlm import Hoses, TlmMaster

#: Step of the fine-step runs each coupling is compared with, s.
H_FINE = 1e-5
#: The TLM rig's steps of the step study, s (the shortest hose's delay is 1.41 ms).
TLM_STEPS = (1e-4, 5e-4, 1e-3, 1.4e-3, 1.5e-3)
#: The direct rig's couplings and steps compared.
DIRECT = (("zoh-lc", 5e-5), ("zoh-lc", 1e-4), ("jacobian", 1e-3))


@dataclass
class Accuracy:
    """Errors of a run against the fine-step run of the same rig."""

    #: RMS and largest error of the node pressure at the communication points, Pa.
    p_rms: float
    p_max: float
    #: RMS error of the revolution-mean node pressure (the gauge), Pa.
    p_mean_rms: float
    #: RMS error of the revolution-mean outlet flow of the PC valve (the flowmeter), m3/s.
    q_mean_rms: float


def accuracy(trace: Trace, fine: Trace) -> Accuracy:
    t = trace["t"]
    window = pump_revolution_s()
    p_ref = np.interp(t, fine["t"], fine["p"])
    dp = trace["p"] - p_ref
    # The revolution means from the fine run at its own resolution, sampled at the trace's points.
    p_mean_ref = np.interp(t, fine["t"], flowmeter(fine["t"], fine["p"], window))
    q_mean_ref = np.interp(t, fine["t"], flowmeter(fine["t"], fine["q_d"], window))
    # Compare away from the ends, where the window shrinks.
    inner = (t > window) & (t < t[-1] - window)
    dpm = flowmeter(t, trace["p"], window) - p_mean_ref
    dqm = flowmeter(t, trace["q_d"], window) - q_mean_ref
    return Accuracy(
        p_rms=float(np.sqrt(np.mean(dp**2))),
        p_max=float(np.abs(dp).max()),
        p_mean_rms=float(np.sqrt(np.mean(dpm[inner] ** 2))),
        q_mean_rms=float(np.sqrt(np.mean(dqm[inner] ** 2))),
    )


@dataclass
class Row:
    rig: str
    scheme: str
    h: float
    ok: bool
    failure: str | None
    accuracy: Accuracy | None
    wall_s: float
    steps: int


def tlm_run(scheme: str, h: float, scenario: Scenario, hoses: Hoses | None = None) -> Trace:
    master = TlmMaster(RigSetup(), scheme, h, hoses or Hoses())
    return master.run(scenario.t_end, scenario.opening())


def direct_run(scheme: str, h: float, scenario: Scenario) -> Trace:
    return Master(RigSetup(), scheme, h).run(scenario.t_end, scenario.opening())


def step_study(scenario: Scenario, quick: bool = False) -> tuple[list[Row], dict]:
    """Every TLM master at every step of ``TLM_STEPS`` and the direct couplings of ``DIRECT``,
    against their fine-step runs."""
    rows = []
    traces = {}
    fine_tlm = tlm_run("jacobi", H_FINE, scenario)
    fine_direct = direct_run("jacobian", H_FINE, scenario)
    traces["tlm-fine"] = fine_tlm
    steps = (1e-3, 1.5e-3) if quick else TLM_STEPS
    for scheme in TLM_SCHEMES:
        for h in steps:
            tr = tlm_run(scheme, h, scenario)
            traces[(scheme, h)] = tr
            rows.append(_row("lines (TLM)", scheme, h, tr, fine_tlm))
    for scheme, h in DIRECT if not quick else DIRECT[-1:]:
        tr = direct_run(scheme, h, scenario)
        rows.append(_row("direct", scheme, h, tr, fine_direct))
    return rows, traces


def _row(rig: str, scheme: str, h: float, tr: Trace, fine: Trace) -> Row:
    return Row(
        rig=rig,
        scheme=scheme,
        h=h,
        ok=tr.ok,
        failure=None if tr.ok else str(tr.failure),
        accuracy=accuracy(tr, fine) if tr.ok else None,
        wall_s=tr.wall_s,
        steps=tr.steps,
    )


def sweeps(plan: Sweep = Sweep()) -> dict:
    """The 57 s sweep with the rig with lines (Jacobi at 1 ms) and the direct rig (Jacobian at
    1 ms): wall time and the characteristic the flowmeter reads."""
    setup = RigSetup()
    out = {}
    for name, run in (
        ("lines (TLM), jacobi, 1 ms", lambda: TlmMaster(setup, "jacobi", 1e-3)),
        ("direct, jacobian, 1 ms", lambda: Master(setup, "jacobian", 1e-3)),
    ):
        t0 = time.perf_counter()
        tr = run().run(plan.duration, plan.operator(setup), record_every=1)
        wall = time.perf_counter() - t0
        if not tr.ok:
            out[name] = {"ok": False, "failure": str(tr.failure), "wall_s": wall}
            continue
        ch = characteristic(tr, plan)
        out[name] = {
            "ok": True,
            "wall_s": wall,
            "steps": tr.steps,
            "p_peak_gauge_MPa": float((tr["p"].max() - P_ATM_PA) / PA_PER_MPA),
            "flow_variation_pct": ch.flow_variation(),
            "q_rising_lpm": (ch.q_rising / M3S_PER_LPM).tolist(),
            "bins_MPa": (ch.p_gauge / PA_PER_MPA).tolist(),
        }
    return out


#: The SSP engines' window: the pump's run-up from rest and the fully open rig after it, s.
T_SSP = 0.3
#: The steps the SSP engines run (the shortest hose's delay is 1.41 ms).
SSP_STEPS = (1e-3, 1.4e-3, 1.5e-3)
#: The short window of the 1 us run that checks the 10 us reference, s.
T_FINEST = 0.1


def ssp_engines(quick: bool = False) -> dict:
    """The TLM rig's SSP file (from rest, the sweep's schedule) in fmpy's SSP runner and in
    libcosim at 1 ms, and the repository's masters on the same schedule, against the
    repository's Jacobi at ``H_FINE``; the ``H_FINE`` run against one at 1 us on the first
    ``T_FINEST``; without ``quick`` the whole 57 s sweep in libcosim and the repository's
    Gauss-Seidel master at 1 ms (wall time and the characteristic)."""
    from ..ssp import engines
    from . import tlm_ssp
    from .tlm import run_up

    path = tlm_ssp.write()
    opening = engines.schedule(engines.bound_parameter_set(path))

    def master(scheme: str, h: float, t_end: float):
        m = TlmMaster(RigSetup(), scheme, h, rest=True, pump_speed=run_up)
        return m.run(t_end, opening)

    fine = master("jacobi", H_FINE, T_SSP)
    out: dict = {"t_window": T_SSP, "rows": {}}
    runs = {}
    for h in SSP_STEPS:
        for name, run in (
            ("fmpy SSP runner", engines.run_fmpy),
            ("libcosim", engines.run_libcosim),
        ):
            runs[(name, h)] = lambda run=run, h=h: run(path, T_SSP, h, signals=tlm_ssp.SIGNALS)
    for scheme in TLM_SCHEMES:
        runs[(f"repository, {scheme}", 1e-3)] = lambda s=scheme: master(s, 1e-3, T_SSP)
    for (name, h), run in runs.items():
        t0 = time.perf_counter()
        try:
            r = run()
        except Exception as e:  # noqa: BLE001 - the engine's refusal is the result
            out["rows"][f"{name}|{h}"] = {"failure": str(e)[:120]}
            continue
        out["rows"][f"{name}|{h}"] = {
            "wall_s": time.perf_counter() - t0,
            **asdict(accuracy(r, fine)),
        }
    finest = master("jacobi", 1e-6, T_FINEST)
    ten = master("jacobi", H_FINE, T_FINEST)
    out["fine_vs_1us"] = asdict(accuracy(ten, finest))
    out["finest_wall_s"] = finest.wall_s
    if not quick:
        plan = Sweep()
        sweep = {}
        t0 = time.perf_counter()
        lc = engines.run_libcosim(path, plan.duration, 1e-3, signals=tlm_ssp.SIGNALS)
        sweep["libcosim SSP loader"] = (time.perf_counter() - t0, lc)
        t0 = time.perf_counter()
        gs = master("gauss-seidel", 1e-3, plan.duration)
        sweep["repository, gauss-seidel"] = (time.perf_counter() - t0, gs)
        out["sweep"] = {
            name: {
                "wall_s": wall,
                "p_peak_gauge_MPa": float((np.max(r["p"]) - P_ATM_PA) / PA_PER_MPA),
            }
            for name, (wall, r) in sweep.items()
        }
        d = accuracy(lc, gs)
        out["sweep_libcosim_vs_gauss_seidel"] = asdict(d)
    return out


def _ssp_lines(e: dict) -> list[str]:
    lines = [
        "",
        "## The SSP file in other engines",
        "",
        f"`PCFlowControlValveRig_TLM.ssp` from rest (the pump runs up in 0.2 s) on the sweep's "
        f"schedule, the first {e['t_window']:g} s at 1 ms, against the repository's Jacobi at "
        f"{_fmt_h(H_FINE)} from the same start.",
        "",
        "| engine | step | wall (s) | node p RMS (kPa) | node p max (kPa) | gauge RMS (kPa) | "
        "flowmeter RMS (L/min) |",
        "|---|---|---|---|---|---|---|",
    ]
    for key, r in e["rows"].items():
        name, h = key.split("|")
        if "failure" in r:
            lines.append(f"| {name} | {_fmt_h(float(h))} | no: {r['failure']} | | | | |")
            continue
        lines.append(
            f"| {name} | {_fmt_h(float(h))} | {r['wall_s']:.2f} | {r['p_rms'] / 1e3:.1f} | "
            f"{r['p_max'] / 1e3:.1f} | {r['p_mean_rms'] / 1e3:.2f} | "
            f"{r['q_mean_rms'] / M3S_PER_LPM:.4f} |"
        )
    f = e["fine_vs_1us"]
    lines += [
        "",
        f"The {_fmt_h(H_FINE)} reference against a 1 us run on the first {T_FINEST:g} s "
        f"({e['finest_wall_s']:.0f} s wall): node pressure RMS {f['p_rms'] / 1e3:.2f} kPa, max "
        f"{f['p_max'] / 1e3:.2f} kPa, gauge {f['p_mean_rms'] / 1e3:.3f} kPa, flowmeter "
        f"{f['q_mean_rms'] / M3S_PER_LPM:.5f} L/min.",
    ]
    if "sweep" in e:
        lines += ["", "| the 57 s sweep at 1 ms | wall (s) | peak p (MPa gauge) |", "|---|---|---|"]
        for name, r in e["sweep"].items():
            lines.append(f"| {name} | {r['wall_s']:.1f} | {r['p_peak_gauge_MPa']:.2f} |")
        d = e["sweep_libcosim_vs_gauss_seidel"]
        lines += [
            "",
            f"libcosim against the repository's Gauss-Seidel over the sweep: gauge RMS "
            f"{d['p_mean_rms'] / 1e3:.2f} kPa, flowmeter {d['q_mean_rms'] / M3S_PER_LPM:.4f} "
            "L/min.",
        ]
    return lines


def _fmt_h(h: float) -> str:
    return f"{h * 1e3:.3g} ms" if h >= 1e-3 else f"{h * 1e6:.3g} us"


def write(out: Path, quick: bool = False) -> dict:
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    scenario = Scenario()
    rows, traces = step_study(scenario, quick)
    hoses = Hoses()
    lines = [
        "# The rig with lines (transmission-line coupling)",
        "",
        f"Hoses: pump to accumulator {hoses.l_pump:g} m, accumulator to valve {hoses.l_valve:g} m, "
        f"accumulator to bypass {hoses.l_bypass:g} m; bore {hoses.d * 1e3:g} mm, effective bulk "
        f"modulus {hoses.beta_eff / 1e9:g} GPa, attenuation time constant {hoses.tau * 1e3:g} ms; "
        f"shortest delay {hoses.shortest_delay * 1e3:.3g} ms. Scenario: bypass 1 -> "
        f"{scenario.s1:g} between {scenario.t0 * 1e3:g} and {scenario.t1 * 1e3:g} ms, "
        f"{scenario.t_end:g} s. Each rig against its own run at {_fmt_h(H_FINE)}.",
        "",
        "| rig | master | step | runs | node p RMS (kPa) | node p max (kPa) | gauge RMS (kPa) | "
        "flowmeter RMS (L/min) | wall (s) |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        a = r.accuracy
        if a is None:
            reason = (r.failure or "").split(": ")[-1][:90]
            lines.append(
                f"| {r.rig} | {r.scheme} | {_fmt_h(r.h)} | no ({reason}) | | | | | {r.wall_s:.2f} |"
            )
            continue
        lines.append(
            f"| {r.rig} | {r.scheme} | {_fmt_h(r.h)} | yes | {a.p_rms / 1e3:.2f} | "
            f"{a.p_max / 1e3:.1f} | {a.p_mean_rms / 1e3:.2f} | {a.q_mean_rms / M3S_PER_LPM:.3f} | "
            f"{r.wall_s:.2f} |"
        )
    summary = {
        "hoses": asdict(hoses),
        "h_fine": H_FINE,
        "rows": [
            {**asdict(r), "accuracy": asdict(r.accuracy) if r.accuracy else None} for r in rows
        ],
    }
    # Master independence at 1 ms.
    a, b = traces[("jacobi", 1e-3)], traces[("gauss-seidel", 1e-3)]
    if a.ok and b.ok:
        diff = accuracy(b, a)
        summary["jacobi_vs_gauss_seidel_1ms"] = asdict(diff)
        lines += [
            "",
            f"Jacobi against Gauss-Seidel at 1 ms: node pressure RMS {diff.p_rms / 1e3:.2f} kPa, "
            f"gauge {diff.p_mean_rms / 1e3:.2f} kPa, flowmeter "
            f"{diff.q_mean_rms / M3S_PER_LPM:.3f} L/min.",
        ]
    if not quick:
        sw = sweeps()
        summary["sweeps"] = sw
        lines += [
            "",
            "## The 57 s bypass sweep",
            "",
            "| rig, master, step | runs | wall (s) | peak p (MPa gauge) | flow variation Eq. 15 |",
            "|---|---|---|---|---|",
        ]
        for name, s in sw.items():
            if not s["ok"]:
                lines.append(f"| {name} | no | {s['wall_s']:.1f} | | |")
                continue
            lines.append(
                f"| {name} | yes | {s['wall_s']:.1f} | {s['p_peak_gauge_MPa']:.2f} | "
                f"{s['flow_variation_pct']:.2f} % |"
            )
        ok = [s for s in sw.values() if s["ok"]]
        if len(ok) == 2:
            q = [np.array(s["q_rising_lpm"]) for s in ok]
            d = float(np.nanmax(np.abs(q[0] - q[1])))
            summary["sweep_characteristic_max_diff_lpm"] = d
            lines += [
                "",
                f"The rising characteristics (1 MPa bins, 2 to 12 MPa) differ by at most {d:.3f} "
                "L/min between the two rigs.",
            ]
    summary["ssp_engines"] = ssp_engines(quick)
    lines += _ssp_lines(summary["ssp_engines"])
    summary["wall_s"] = time.perf_counter() - t0
    (out / "tlm.md").write_text("\n".join(lines) + "\n")
    (out / "tlm.json").write_text(json.dumps(summary, indent=2, default=str))
    return summary


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--out", type=Path, default=Path("target/report/rig"))
    parser.add_argument("--quick", action="store_true", help="two steps, no sweep")
    args = parser.parse_args(argv)
    summary = write(args.out, args.quick)
    print(f"TLM rig report written to {args.out}/tlm.md in {summary['wall_s']:.0f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
