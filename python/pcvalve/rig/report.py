"""The rig report: every number of ``docs/RIG.md`` from the experiments, as Markdown tables
(``report.md``) and as data (``summary.json``, ``coupling.csv``), with the figures."""

from __future__ import annotations

import csv
import json
import math
import time
from pathlib import Path

from ..units import M3S_PER_LPM, P_ATM_PA, PA_PER_MPA
from . import experiments, plots
from .analysis import characteristic, volume_balance
from .master import SCHEMES
from .study import STEPS
from .system import Sweep

#: RMS pressure error that counts as "accurate" in the study's summary, Pa (1 % of the
#: scenario's 0.55 MPa pressure rise).
P_RMS_GOOD = 5e3


def _fmt_h(h: float) -> str:
    return f"{h * 1e3:.3g} ms" if h >= 1e-3 else f"{h * 1e6:.3g} us"


def _row(cells) -> str:
    """A row of a Markdown table."""
    return "| " + " | ".join(cells) + " |"


def _head(names: list[str]) -> list[str]:
    """The header row and the rule under it of a Markdown table with columns `names`."""
    return [_row(names), "|" + "---|" * len(names)]


def sweep_section(out: Path, steps_for_convergence=(2e-4, 1e-3, 5e-3)) -> tuple[list[str], dict]:
    plan = Sweep()
    sweeps = {f_c: experiments.sweep(f_c) for f_c in (0.0, 5.0)}
    chars = {f_c: characteristic(tr, plan) for f_c, tr in sweeps.items()}
    plots.sweep_traces(sweeps, out / "sweep.png")
    plots.characteristics(
        sweeps, chars, plan.rising_until, plan.falling_from, out / "characteristic.png"
    )
    plots.balances(sweeps, out / "volume_balance.png")
    lines = [
        "## Bypass sweep",
        "",
        f"Jacobian coupling, h = {_fmt_h(experiments.SWEEP_STEP)}, {plan.duration:g} s: hold "
        f"fully open {plan.t_settle:g} s, close over {plan.t_ramp:g} s, hold {plan.t_hold:g} s at "
        f"{plan.p_peak_gauge / PA_PER_MPA:g} MPa gauge, open over {plan.t_ramp:g} s, hold "
        f"{plan.t_end_hold:g} s. Flow and pressure as a flowmeter and a gauge read them (mean "
        "over one pump revolution), in 1 MPa bins from 2 to 12 MPa gauge.",
        "",
        "| F_c | peak p (MPa gauge) | end p (MPa gauge) | q_d range rising (L/min) | flow "
        "variation Eq. 15 | max hysteresis Eq. 16 | volume balance max (cm3) | of pumped | wall "
        "| valve retries |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    summary = {}
    for f_c, tr in sweeps.items():
        ch = chars[f_c]
        res = abs(volume_balance(tr)).max()
        row = {
            "p_peak_gauge_MPa": float((tr["p"].max() - P_ATM_PA) / PA_PER_MPA),
            "p_end_gauge_MPa": float((tr["p"][-1] - P_ATM_PA) / PA_PER_MPA),
            "q_rising_min_lpm": float(min(ch.q_rising) / M3S_PER_LPM),
            "q_rising_max_lpm": float(max(ch.q_rising) / M3S_PER_LPM),
            "flow_variation_pct": ch.flow_variation(),
            "max_hysteresis_pct": ch.max_hysteresis(),
            "balance_max_cm3": float(res * 1e6),
            "balance_rel": float(res / tr["vol_pump"][-1]),
            "wall_s": tr.wall_s,
            "steps": tr.steps,
            "valve_retries": tr.valve_retries,
            "bins_MPa": (ch.p_gauge / PA_PER_MPA).tolist(),
            "q_rising_lpm": (ch.q_rising / M3S_PER_LPM).tolist(),
            "q_falling_lpm": (ch.q_falling / M3S_PER_LPM).tolist(),
        }
        summary[f"F_c={f_c:g}"] = row
        lines.append(
            f"| {f_c:g} N | {row['p_peak_gauge_MPa']:.2f} | {row['p_end_gauge_MPa']:.2f} | "
            f"{row['q_rising_min_lpm']:.2f} to {row['q_rising_max_lpm']:.2f} | "
            f"{row['flow_variation_pct']:.2f} % | {row['max_hysteresis_pct']:.2f} % | "
            f"{row['balance_max_cm3']:.3f} | {row['balance_rel']:.1e} | {tr.wall_s:.1f} s "
            f"({tr.steps} steps) | {tr.valve_retries} |"
        )
    lines += [
        "",
        "Per bin (L/min), rising / falling:",
        "",
        *_head(["p (MPa gauge)", *(f"{p:g}" for p in chars[0.0].p_gauge / PA_PER_MPA)]),
    ]
    for f_c, ch in chars.items():
        for leg, q_leg in (("rising", ch.q_rising), ("falling", ch.q_falling)):
            lines.append(
                _row([f"F_c = {f_c:g} N, {leg}", *(f"{q / M3S_PER_LPM:.2f}" for q in q_leg)])
            )
    if steps_for_convergence:
        lines += [
            "",
            "The sweep's communication step (F_c = 5 N):",
            "",
            "| h | flow variation | max hysteresis | peak p (MPa gauge) | wall |",
            "|---|---|---|---|---|",
        ]
        summary["step_convergence"] = {}
        for h in steps_for_convergence:
            tr = experiments.sweep(5.0, h)
            ch = characteristic(tr, plan)
            summary["step_convergence"][str(h)] = {
                "flow_variation_pct": ch.flow_variation(),
                "max_hysteresis_pct": ch.max_hysteresis(),
                "p_peak_gauge_MPa": float((tr["p"].max() - P_ATM_PA) / PA_PER_MPA),
                "wall_s": tr.wall_s,
            }
            lines.append(
                f"| {_fmt_h(h)} | {ch.flow_variation():.3f} % | {ch.max_hysteresis():.3f} % | "
                f"{(tr['p'].max() - P_ATM_PA) / PA_PER_MPA:.3f} | {tr.wall_s:.1f} s |"
            )
    return lines, summary


def coupling_section(out: Path, steps=STEPS) -> tuple[list[str], dict]:
    keep = (
        ("zoh-lc", 5e-5),
        ("zoh", 1e-5),
        ("zoh", 5e-5),
        ("extrap", 5e-5),
        ("jacobian", 5e-5),
        ("jacobian", 1e-3),
    )
    study = experiments.coupling_study(steps=tuple(steps), keep=keep)
    lim_open, lim_30 = experiments.limits(1.0), experiments.limits(0.3)
    plots.coupling_errors(
        study, {"zoh-lc": lim_open.h_zoh_lc, "zoh": lim_open.h_zoh}, out / "coupling_error.png"
    )
    plots.coupling_traces(study, out / "coupling_traces.png")
    with open(out / "coupling.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(
            [
                "scheme",
                "h_s",
                "ok",
                "t_fail_s",
                "p_rms_Pa",
                "p_max_Pa",
                "q_d_rms_m3s",
                "vol_d_end_m3",
                "balance_max_m3",
                "wall_s",
            ]
        )
        for r in study.rows:
            e = r.errors
            w.writerow(
                [
                    r.scheme,
                    r.h,
                    r.ok,
                    r.t_fail,
                    e and e.p_rms,
                    e and e.p_max,
                    e and e.q_d_rms,
                    e and e.vol_d_end,
                    r.balance_max,
                    r.wall_s,
                ]
            )
    sc = study.scenario
    lines = [
        "## Coupling study",
        "",
        f"Scenario: bypass {sc.s0:g} -> {sc.s1:g} open between {sc.t0 * 1e3:g} and "
        f"{sc.t1 * 1e3:g} ms, {sc.t_end:g} s; reference: jacobian at {_fmt_h(study.reference.h)} "
        f"({study.reference.wall_s:.1f} s). RMS error of the node pressure (kPa) / of q_d (L/min) "
        "at the run's communication points; FAILED: the node refused a step (pressure below "
        "zero).",
        "",
        *_head(["h", *SCHEMES]),
    ]
    for h in steps:
        cells = []
        for scheme in SCHEMES:
            r = study.row(scheme, h)
            if r.ok:
                cells.append(f"{r.errors.p_rms / 1e3:.3g} / {r.errors.q_d_rms / M3S_PER_LPM:.3g}")
            else:
                cells.append(f"FAILED at {r.t_fail * 1e3:.3g} ms")
        lines.append(_row([_fmt_h(h), *cells]))
    good = {s: study.largest_good_step(s, P_RMS_GOOD) for s in SCHEMES}
    stable = {
        s: max((r.h for r in study.rows if r.scheme == s and r.ok), default=None) for s in SCHEMES
    }
    lines += [
        "",
        f"Largest step that ran / that kept the RMS pressure error below {P_RMS_GOOD / 1e3:g} kPa: "
        + ", ".join(
            f"{s}: {_fmt_h(stable[s]) if stable[s] else '-'} / "
            f"{_fmt_h(good[s]) if good[s] else '-'}"
            for s in SCHEMES
        )
        + ".",
        "",
        "Explicit stability limits from the FMUs' own numbers (node `C`, directional "
        "derivatives, steady-state slope; formulas in `rig.analysis.StabilityLimits`):",
        "",
        "| bypass opening | p (MPa gauge) | C (cm3/MPa) | g_bypass | g_ft valve | g_qs valve | "
        "2C/g_bypass | zoh-lc: C/(g_bp+g_qs) | zoh |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    summary = {"rows": [], "limits": {}, "largest_stable": stable, "largest_good": good}
    for lim in (lim_open, lim_30):
        conv = 6e10  # m3/(s Pa) -> L/(min MPa)
        lines.append(
            f"| {lim.opening:g} | {(lim.p - P_ATM_PA) / PA_PER_MPA:.3f} | {lim.c * 1e12:.4f} | "
            f"{lim.g_bypass * conv:.3g} | {lim.g_ft * conv:.3g} | {lim.g_qs * conv:.3g} | "
            f"{_fmt_h(lim.h_algebraic)} | {_fmt_h(lim.h_zoh_lc)} | {_fmt_h(lim.h_zoh)} |"
        )
        summary["limits"][str(lim.opening)] = {
            "p_Pa": lim.p,
            "C_m3_Pa": lim.c,
            "g_bypass": lim.g_bypass,
            "g_ft": lim.g_ft,
            "g_qs": lim.g_qs,
            "h_algebraic_s": lim.h_algebraic,
            "h_zoh_lc_s": lim.h_zoh_lc,
            "h_zoh_s": lim.h_zoh,
        }
    lines.append("")
    lines.append("Conductances in L/(min MPa).")
    for r in study.rows:
        summary["rows"].append(
            {
                "scheme": r.scheme,
                "h_s": r.h,
                "ok": r.ok,
                "t_fail_s": r.t_fail,
                "p_rms_Pa": r.errors and r.errors.p_rms,
                "q_d_rms_m3s": r.errors and r.errors.q_d_rms,
                "balance_max_m3": r.balance_max,
                "wall_s": r.wall_s,
            }
        )
    summary["reference_wall_s"] = study.reference.wall_s
    return lines, summary


def libcosim_section(out: Path) -> tuple[list[str], dict]:
    cmp = experiments.libcosim_comparison()
    plots.libcosim(cmp, out / "libcosim.png")
    names = ("p", "q_d", "q_u", "q_bp", "q_pump", "vol_d", "vol_node")
    diffs = {n: cmp.max_difference(n) for n in names}
    lines = [
        "## libcosim",
        "",
        "The coupling study's scenario in libcosim (fixed-step algorithm) and in the fmpy master "
        f"with the same scheme (zoh-lc) and step ({_fmt_h(cmp.h)}), {len(cmp.fmpy['t']) - 1} "
        "steps. Largest difference at the common communication points, relative to the largest "
        "value:",
        "",
        *_head(names),
        _row(f"{d:.1e}" for d in diffs.values()),
        "",
        f"Wall time: libcosim {float(cmp.libcosim['wall_s']):.2f} s, fmpy master "
        f"{cmp.fmpy.wall_s:.2f} s.",
    ]
    return lines, {
        "h_s": cmp.h,
        "max_rel_diff": diffs,
        "wall_libcosim_s": float(cmp.libcosim["wall_s"]),
        "wall_fmpy_s": cmp.fmpy.wall_s,
    }


def write(out: Path, quick: bool = False) -> dict:
    """Runs everything and writes the report into ``out``; returns the summary."""
    out.mkdir(parents=True, exist_ok=True)
    started = time.perf_counter()
    summary = {}
    lines = [
        "# Test rig: report",
        "",
        "Written by `python -m pcvalve.rig`; the discussion is in `docs/RIG.md`.",
        "",
    ]
    timings = {}
    for name, section in (
        ("sweep", lambda: sweep_section(out, () if quick else (2e-4, 1e-3, 5e-3))),
        ("coupling", lambda: coupling_section(out, (1e-5, 5e-5, 1e-4, 1e-3) if quick else STEPS)),
        ("libcosim", lambda: libcosim_section(out)),
    ):
        t0 = time.perf_counter()
        sec_lines, sec_summary = section()
        timings[name] = time.perf_counter() - t0
        lines += sec_lines + [""]
        summary[name] = sec_summary
    timings["total"] = time.perf_counter() - started
    summary["timings_s"] = timings
    lines += [
        "## Timings",
        "",
        *_head(list(timings)),
        _row(f"{v:.1f} s" for v in timings.values()),
        "",
    ]
    (out / "report.md").write_text("\n".join(lines))
    (out / "summary.json").write_text(json.dumps(summary, indent=1, default=_json_default))
    return summary


def _json_default(x):
    if isinstance(x, float) and not math.isfinite(x):
        return None
    return float(x)
