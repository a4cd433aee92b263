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


def _timed_run(study, fmu, prov, client=None, **kw):
    """`(wall s, [(batch wall s, batch CPU s, samples)])` of one run into a fresh folder."""
    if client is not None:
        client.run(engine.batch_times, clear=True)
    engine.batch_times(clear=True)
    with tempfile.TemporaryDirectory(prefix="pcvalve-study-bench-") as out:
        summary = engine.run_study(study, out, fmu.path, prov, progress=False, client=client, **kw)
    if summary.computed_samples != study.samples:
        raise RuntimeError(f"computed {summary.computed_samples} of {study.samples} samples")
    if client is None:
        batches = engine.batch_times(clear=True)
    else:
        batches = [b for times in client.run(engine.batch_times).values() for b in times]
    return summary.wall_s, batches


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
        runs = {"serial loop": (1, *_timed_run(study, fmu, prov, serial=True))}
        for n in (1, 2):
            t0 = time.perf_counter()
            with (
                LocalCluster(
                    n_workers=n, threads_per_worker=1, processes=True, dashboard_address=":0"
                ) as cluster,
                Client(cluster) as client,
            ):
                startup = time.perf_counter() - t0
                runs[f"Dask, {n} worker{'s' if n > 1 else ''}"] = (
                    n,
                    *_timed_run(study, fmu, prov, client=client),
                )
            print(f"  (LocalCluster with {n} worker(s) started in {startup:.1f} s, not counted)")
    serial = runs["serial loop"][1]
    print(
        "\n| run | wall, s | samples/s | wall against ideal scaling of the serial loop | "
        "CPU per sample, ms | workers busy in batches |"
    )
    print("|---|---|---|---|---|---|")
    for name, (workers, wall, batches) in runs.items():
        ideal = serial / workers
        busy = sum(b[0] for b in batches) / (workers * wall)
        cpu = sum(b[1] for b in batches) / study.samples
        against = (
            "-" if workers == 1 and name == "serial loop" else f"{(wall / ideal - 1) * 100:+.1f} %"
        )
        print(
            f"| {name} | {wall:.2f} | {study.samples / wall:.1f} | {against} | {cpu * 1e3:.1f} | "
            f"{busy * 100:.0f} % |"
        )
    print(
        "(workers busy in batches: the batches' wall time over workers x the run's wall time; "
        "the rest is Dask's scheduling, transfer and idle time at the end. On a loaded machine "
        "the batches themselves run slower, which the wall columns show and this does not.)"
    )
    per_sample = serial / study.samples
    cpu_sample = sum(b[1] for b in runs["serial loop"][2]) / study.samples
    _, wall2, batches2 = runs["Dask, 2 workers"]
    busy2 = sum(b[0] for b in batches2) / (2 * wall2)
    eff2 = serial / 2 / wall2
    print(
        f"\nper-sample cost, serial loop: {per_sample * 1e3:.1f} ms wall, "
        f"{cpu_sample * 1e3:.1f} ms CPU"
    )
    print(
        f"Dask with 2 workers: {eff2 * 100:.0f} % of ideal scaling by wall time "
        f"(overhead {(1 / eff2 - 1) * 100:.1f} %); workers busy in batches {busy2 * 100:.1f} % "
        f"(Dask's own overhead {(1 / busy2 - 1) * 100:.1f} %)"
    )
    here = n_full * per_sample / 2 / eff2
    free = n_full * cpu_sample / 2 / busy2
    print(
        f"{n_full} samples on this machine, 2 workers: {here:.0f} s = {here / 60:.1f} min at "
        f"the measured wall rates; {free:.0f} s = {free / 60:.1f} min on two free cores"
    )
    batches = -(-n_full // full_study.batch_size)
    rounds = -(-batches // args.cores)
    t_batch = full_study.batch_size * cpu_sample / busy2
    t = max(n_full * cpu_sample / args.cores / busy2, rounds * t_batch)
    print(
        f"{n_full} samples on {args.cores} free cores: {t:.1f} s plus the cluster's start-up "
        f"({batches} batches of {full_study.batch_size}, {rounds} round(s) of {t_batch:.2f} s; "
        "smaller batches would even out the rounds)"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
