"""`python -m pcvalve.ssp --out target/report/rig`: writes the rig's SSP file
(`target/ssp/PCFlowControlValveRig.ssp`, the full sweep), checks it against the SSP 1.0
schemas, runs it in fmpy's SSP runner and libcosim's SSP loader against the fmpy master on a
time-compressed sweep (`ENGINE_SWEEP`), runs the ECCO comparison (`ssp.ecco`), and writes
`ssp_engines.md`, `ecco.md` and `ecco.csv` into the output directory, and both tables into its
rig report `report.md`. Prints the tables."""

from __future__ import annotations

import argparse
import csv
import sys
import time
from pathlib import Path

import numpy as np

from ..rig.analysis import volume_balance
from ..rig.study import H_REF
from ..rig.system import Sweep
from . import ecco, engines, rig
from .validate import schema_errors

#: The sweep of the engine comparison: the rig's schedule 25 times faster (the pressure then
#: lags the schedule above the precharge and peaks lower, which does not matter for comparing
#: engines on one schedule; the full sweep takes fmpy's runner about 15 minutes at 20 us).
ENGINE_SWEEP = Sweep(t_settle=0.05, t_ramp=1.0, t_hold=0.2, t_end_hold=0.05)
#: From when on fmpy's run is compared (its zero-input first step has decayed), s.
T_SETTLED = 5e-3


def engine_comparison(out: Path, plan: Sweep = ENGINE_SWEEP, h: float = rig.STEP) -> str:
    """The three engines on `plan`; returns the Markdown table."""
    path = rig.write(out / "ssp_engines" / rig.SSP_NAME, plan=plan)
    values = engines.bound_parameter_set(path)
    master = engines.run_master(values, rig.configurations()[0], plan.duration, h)
    ref = {k: v[1:] for k, v in master.data.items()}
    ref["wall_s"] = master.wall_s
    runs = {
        "fmpy master (zoh-lc)": ref,
        "fmpy SSP runner": engines.run_fmpy(path, plan.duration, h),
        "libcosim SSP loader": engines.run_libcosim(path, plan.duration, h),
    }
    lines = [
        f"Sweep {plan.duration:g} s (ramps of {plan.t_ramp:g} s to "
        f"{plan.p_peak_gauge / 1e6:g} MPa gauge), Jacobi zero-order hold at {h * 1e6:g} us; "
        f"differences relative to the master's largest value (fmpy's from {T_SETTLED * 1e3:g} ms "
        "on); volume balance relative to the volume pumped.",
        "",
        "| engine | wall time | peak p (MPa gauge) | max diff p | max diff q_u | max diff q_d | "
        "volume balance |",
        "|---|---|---|---|---|---|---|",
    ]
    for name, d in runs.items():
        keep = ref["t"] >= (T_SETTLED if "runner" in name else 0.0)
        diff = {
            s: float(np.abs(d[s][keep] - ref[s][keep]).max() / np.abs(ref[s]).max())
            for s in ("p", "q_u", "q_d")
        }
        r = volume_balance(d)
        if "runner" in name:
            r = r - h * d["q_pump"][0]
        balance = float(np.abs(r).max() / d["vol_pump"][-1])
        lines.append(
            f"| {name} | {float(d['wall_s']):.1f} s | {(d['p'].max() - 101325) / 1e6:.2f} | "
            f"{diff['p']:.1e} | {diff['q_u']:.1e} | {diff['q_d']:.1e} | {balance:.1e} |"
        )
    return "\n".join(lines) + "\n"


BEGIN, END = "<!-- ssp:begin -->", "<!-- ssp:end -->"


def _into_rig_report(report: Path, engines_md: str, ecco_md: str, h_ref: float) -> None:
    """Puts both tables into the rig's `report.md` (written by `python -m pcvalve.rig`), between
    markers, replacing what an earlier run put there; a missing report gets only this section."""
    section = (
        f"{BEGIN}\n## The rig's SSP file in three engines\n\n{engines_md}\n"
        f"## ECCO against fixed-step libcosim and the Jacobian coupling\n\n"
        f"The coupling study's scenario, 0.2 s, reference the Jacobian coupling at "
        f"{h_ref * 1e6:g} us.\n\n{ecco_md}{END}\n"
    )
    text = report.read_text() if report.is_file() else ""
    if BEGIN in text and END in text:
        head, rest = text.split(BEGIN, 1)
        text = head + section + rest.split(END, 1)[1].lstrip("\n")
    else:
        text = text + ("\n" if text else "") + section
    report.write_text(text)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m pcvalve.ssp", description=__doc__)
    ap.add_argument("--out", type=Path, default=Path("target/report/rig"))
    ap.add_argument("--ssp", type=Path, default=None, help="default: target/ssp/<name>.ssp")
    ap.add_argument("--h-ref", type=float, default=H_REF, help="ECCO table's reference step, s")
    ap.add_argument("--no-runs", action="store_true", help="only write and check the file")
    args = ap.parse_args(argv)
    t0 = time.perf_counter()
    path = rig.write(args.ssp)
    errors = schema_errors(path)
    if errors:
        print("\n".join(errors), file=sys.stderr)
        return 1
    print(f"wrote {path} (valid SSP 1.0)")
    if args.no_runs:
        return 0
    args.out.mkdir(parents=True, exist_ok=True)
    engines_md = engine_comparison(args.out)
    (args.out / "ssp_engines.md").write_text(
        "# The rig's SSP file in three engines\n\n" + engines_md
    )
    print(engines_md)
    rows, _ = ecco.compare(h_ref=args.h_ref)
    table = ecco.table(rows, args.h_ref)
    (args.out / "ecco.md").write_text(
        "# ECCO against fixed-step libcosim and the Jacobian coupling\n\n"
        "The coupling study's scenario (`rig.study.Scenario`), 0.2 s.\n\n" + table
    )
    with (args.out / "ecco.csv").open("w", newline="") as f:
        wr = csv.writer(f)
        wr.writerow(["engine", "step", "steps", "wall_s", "p_rms_pa", "energy_j", "energy_rel"])
        for r in rows:
            wr.writerow([r.engine, r.step, r.steps, r.wall_s, r.p_rms_pa, r.energy_j, r.energy_rel])
    print(table)
    _into_rig_report(args.out / "report.md", engines_md, table, args.h_ref)
    print(f"done in {time.perf_counter() - t0:.0f} s; tables in {args.out}")
    return 0
