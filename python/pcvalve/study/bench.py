"""Benchmark of the study runner: samples per second of the same study run as a plain serial
loop in one process, on Dask with 1 worker and on Dask with 2 workers, the Dask overhead
against ideal scaling, and what the full study would take here and on a larger cluster.

    .venv/bin/python -m pcvalve.study.bench [--study studies/tolerance.toml] [--samples 400]

Prints figures and asserts nothing (`make study-bench`). Every run computes the same samples
into a fresh folder; each Dask cluster is started before its run is timed (its start-up is
printed separately). The machine's load average is printed with the figures: on a shared
machine other work takes cores from the workers.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

from fmpy import read_model_description

from ..paths import REPO_ROOT, fmu_path, require_fmu
from ..report.fmu import ValveFMU
from ..report.run import provenance
from . import engine, spec


def _timed_run(study, fmu, prov, **kw):
    with tempfile.TemporaryDirectory(prefix="pcvalve-study-bench-") as out:
        summary = engine.run_study(study, out, fmu.path, prov, progress=False, **kw)
    if summary.computed_samples != study.samples:
        raise RuntimeError(f"computed {summary.computed_samples} of {study.samples} samples")
    return summary.wall_s


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--study", type=Path, default=REPO_ROOT / "studies" / "tolerance.toml")
    p.add_argument("--samples", type=int, default=400)
    p.add_argument("--full", type=int, default=None, help="samples of the projected full study")
    p.add_argument("--cores", type=int, default=100, help="cores of the projected cluster")
    args = p.parse_args(argv)
    from distributed import Client, LocalCluster

    path = require_fmu(fmu_path())
    full_study = spec.load(args.study, read_model_description(str(path)))
    study = spec.load(args.study, read_model_description(str(path)), samples=args.samples)
    n_full = args.full or full_study.samples
    with ValveFMU(path, instance_name="bench") as fmu:
        prov = provenance(fmu)
        print(
            f"study {study.name} ({args.study}), {study.samples} samples in batches of "
            f"{study.batch_size}; {os.cpu_count()} cores, load average before: "
            f"{', '.join(f'{x:.1f}' for x in os.getloadavg())}"
        )
        times = {"serial loop": _timed_run(study, fmu, prov, serial=True)}
        for n in (1, 2):
            t0 = time.perf_counter()
            with (
                LocalCluster(
                    n_workers=n, threads_per_worker=1, processes=True, dashboard_address=":0"
                ) as cluster,
                Client(cluster) as client,
            ):
                startup = time.perf_counter() - t0
                times[f"Dask, {n} worker{'s' if n > 1 else ''}"] = _timed_run(
                    study, fmu, prov, client=client
                )
            print(f"  (LocalCluster with {n} worker(s) started in {startup:.1f} s, not counted)")
    serial = times["serial loop"]
    print("\n| run | wall, s | samples/s | against ideal scaling of the serial loop |")
    print("|---|---|---|---|")
    for name, t in times.items():
        workers = 2 if "2 workers" in name else 1
        ideal = serial / workers
        print(
            f"| {name} | {t:.2f} | {study.samples / t:.1f} | "
            f"{'-' if name == 'serial loop' else f'{(t / ideal - 1) * 100:+.1f} %'} |"
        )
    per_sample = serial / study.samples
    eff2 = serial / 2 / times["Dask, 2 workers"]
    print(f"\nper-sample cost (serial loop): {per_sample * 1e3:.1f} ms")
    print(
        f"Dask with 2 workers: {eff2 * 100:.0f} % of ideal scaling "
        f"(overhead {(1 / eff2 - 1) * 100:.1f} %)"
    )
    here = n_full * per_sample / 2 / eff2
    print(
        f"{n_full} samples on this machine (2 workers, measured efficiency): "
        f"{here:.0f} s = {here / 60:.1f} min"
    )
    for eff in (1.0, 0.9):
        t = n_full * per_sample / args.cores / eff
        print(
            f"{n_full} samples on {args.cores} cores at {eff * 100:.0f} % efficiency: "
            f"{t:.1f} s (plus the cluster's start-up)"
        )
    batches = -(-n_full // full_study.batch_size)
    print(
        f"  ({batches} batches of {full_study.batch_size}: {batches / args.cores:.1f} per core; "
        f"one batch {full_study.batch_size * per_sample:.2f} s)"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
