"""Command line of the study runner.

    .venv/bin/python -m pcvalve.study studies/tolerance.toml --out target/study/tolerance \\
        [--samples N] [--scheduler tcp://HOST:PORT] [--workers N] [--serial] [--fmu PATH]

`make study STUDY=... OUT=... [SAMPLES=...] [SCHEDULER=...]` calls this. Everything is
checked before any work starts (the study file against the FMU's model description, the
scheduler, the output folder); then the samples not yet in `<OUT>/results/` are computed, and
the plots and `report.md` are written to `<OUT>`.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from fmpy import read_model_description

from ..paths import fmu_path, require_fmu
from ..report.fmu import ValveFMU
from ..report.run import provenance
from . import engine, report, spec


def parse(argv):
    p = argparse.ArgumentParser(prog="python -m pcvalve.study", description=__doc__.split("\n")[0])
    p.add_argument("study", type=Path, help="the study file (TOML), e.g. studies/tolerance.toml")
    p.add_argument("--out", type=Path, required=True, help="output folder (results/, report.md)")
    p.add_argument("--samples", type=int, default=None, help="override the study's sample count")
    p.add_argument("--scheduler", default=None, help="address of a running Dask scheduler")
    p.add_argument(
        "--workers", type=int, default=None, help="LocalCluster workers (default: 1/core)"
    )
    p.add_argument("--serial", action="store_true", help="no Dask: every sample in this process")
    p.add_argument("--fmu", type=Path, default=None, help=f"the FMU (default: {fmu_path()})")
    p.add_argument("--timeout", type=float, default=10.0, help="scheduler connect timeout, s")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--no-report", action="store_true", help="results only, no plots or report.md")
    return p.parse_args(argv)


def main(argv=None):
    args = parse(argv)
    try:
        path = require_fmu(args.fmu or fmu_path())
        study = spec.load(args.study, read_model_description(str(path)), samples=args.samples)
        if args.serial and args.scheduler:
            raise spec.StudyError("--serial and --scheduler exclude each other")
        client = cluster = None
        if not args.serial:
            client, cluster = engine.connect(args.scheduler, args.workers, args.timeout)
    except (spec.StudyError, FileNotFoundError) as e:
        print(f"pcvalve.study: error: {e}", file=sys.stderr)
        return 2
    try:
        with ValveFMU(path, instance_name="study-driver") as fmu:
            prov = provenance(fmu)
            summary = engine.run_study(
                study,
                args.out,
                path,
                prov,
                serial=args.serial,
                client=client,
                progress=not args.no_progress,
            )
            print(
                f"pcvalve.study: {study.name}: {summary.computed_samples} samples computed in "
                f"{summary.batches} batches, {summary.skipped_samples} already done; "
                f"{summary.wall_s:.1f} s on {summary.workers} worker(s), {summary.where}"
            )
            if not args.no_report:
                written = report.write(study, args.out, fmu, summary)
                print(f"pcvalve.study: report {written}")
    except spec.StudyError as e:
        print(f"pcvalve.study: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        done = len(engine.done_samples(args.out))
        print(
            f"pcvalve.study: interrupted; {done} samples are kept in {args.out}/results, the same "
            "command resumes",
            file=sys.stderr,
        )
        return 130
    finally:
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()
    return 0
