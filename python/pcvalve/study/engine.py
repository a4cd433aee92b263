"""Runs a study's samples, in one process or on Dask distributed, into a Parquet dataset.

Where: `serial=True` evaluates every sample in this process (the reference the tests compare
against, and the benchmark's plain loop); otherwise a Dask cluster: the `LocalCluster` of
`workers` processes (default one per core, one thread each), or the running cluster at
`scheduler` (`tcp://HOST:PORT`), whose workers must have this package installed.

The FMU goes to every worker as bytes in a worker plugin (`FMUOnWorker`), which writes it into
the worker's local directory; a worker that joins later, or a worker the nanny restarts, gets
it too. Each worker thread makes one instance (`evaluate.fmu_for`) and resets it for every run.

Work goes out in batches of `batch_size` consecutive samples. A batch is a pure function of its
inputs (the study's settings and the samples' parameter values), so a batch whose worker died
is simply run again elsewhere. Each finished batch is written by this process as one Parquet
file `results/part-<first>-<end>.parquet` (written to a hidden temporary name, then renamed),
so a file exists only for a complete batch. Resuming skips every sample a file already holds:
re-running a finished study computes nothing.
"""

from __future__ import annotations

import json
import os
import time
from dataclasses import dataclass
from pathlib import Path

import pyarrow as pa
import pyarrow.dataset as ds
import pyarrow.parquet as pq
from distributed.diagnostics.plugin import WorkerPlugin

from . import evaluate
from .spec import StudyError

#: Name of the result folder inside the study's output folder, and the provenance sidecar.
RESULTS_DIR = "results"
MANIFEST = "study.json"
#: Key of the provenance in each Parquet file's schema metadata.
METADATA_KEY = b"pcvalve.study"

# The FMU files this process knows, by SHA-256: set by the worker plugin on a worker, by
# `run_study` for a serial run.
_FMU_FILES: dict[str, str] = {}
# `(wall s, CPU s, samples)` of every batch this process evaluated (`batch_times`).
_BATCH_TIMES: list[tuple[float, float, int]] = []


def batch_times(clear=False):
    """The wall and CPU time of every batch this process evaluated (for the benchmark; on a
    worker through `Client.run`)."""
    times = list(_BATCH_TIMES)
    if clear:
        _BATCH_TIMES.clear()
    return times


class FMUOnWorker(WorkerPlugin):
    """Worker plugin that carries the FMU's bytes and writes them once per worker."""

    def __init__(self, data: bytes, sha256: str):
        self.data = data
        self.sha256 = sha256
        self.name = f"pcvalve-fmu-{sha256[:16]}"

    def setup(self, worker):
        path = Path(worker.local_directory) / f"pcvalve-{self.sha256[:16]}.fmu"
        if not path.is_file():
            tmp = path.with_suffix(".tmp")
            tmp.write_bytes(self.data)
            os.replace(tmp, path)
        _FMU_FILES[self.sha256] = str(path)


def evaluate_batch(fmu_sha256, settings, columns, samples):
    """Rows of a batch: `samples` is `[(index, {name: SI value})]`. A sample that fails is a
    row with status `failed`, its error and no figures of merit."""
    path = _FMU_FILES.get(fmu_sha256)
    if path is None:
        raise RuntimeError(f"FMU {fmu_sha256[:16]} is not installed in this process")
    t0, c0 = time.perf_counter(), time.process_time()
    fmu = evaluate.fmu_for(path)
    rows = []
    for index, values in samples:
        row = {"sample": int(index), "status": "ok", "error": None, **values}
        try:
            foms = evaluate.evaluate_sample(fmu, settings, values)
            row.update({c: foms[c] for c in columns})
        except Exception as e:  # noqa: BLE001 - every failure becomes the sample's row
            last = fmu.last_message()
            row["status"] = "failed"
            note = f" (last FMU message: {last})" if last else ""
            row["error"] = f"{type(e).__name__}: {e}{note}"
            row.update(dict.fromkeys(columns))
        rows.append(row)
    _BATCH_TIMES.append((time.perf_counter() - t0, time.process_time() - c0, len(rows)))
    return rows


# -------------------------------------------------------------------------- results on disk


def schema(study, provenance):
    """The Arrow schema of the study's rows, with the provenance as metadata."""
    fields = [
        pa.field("sample", pa.int64()),
        pa.field("status", pa.string()),
        pa.field("error", pa.string()),
    ]
    fields += [pa.field(c, pa.float64()) for c in study.parameter_columns()]
    fields += [pa.field(c, pa.float64()) for c in study.fom_columns]
    return pa.schema(fields, metadata={METADATA_KEY: json.dumps(provenance).encode()})


def part_name(start, stop):
    return f"part-{start:06d}-{stop:06d}.parquet"


def done_samples(out):
    """The sample indices the finished batch files in `out/results` hold."""
    done = set()
    for f in (Path(out) / RESULTS_DIR).glob("part-*.parquet"):
        _, a, b = f.stem.split("-")
        done.update(range(int(a), int(b)))
    return done


def plan_batches(n, done, batch_size):
    """`[(start, stop)]` covering the samples `0..n` that are not `done`, in runs of consecutive
    samples cut into batches of at most `batch_size`."""
    batches, start = [], None
    for i in range(n + 1):
        todo = i < n and i not in done
        if todo and start is None:
            start = i
        if start is not None and (not todo or i - start == batch_size):
            batches.append((start, i))
            start = i if todo else None
    return batches


def write_part(out, rows, table_schema, start, stop):
    """Writes a batch's rows atomically: a hidden temporary file, then a rename."""
    results = Path(out) / RESULTS_DIR
    table = pa.Table.from_pylist(rows, schema=table_schema)
    tmp = results / f".{part_name(start, stop)}.tmp"
    pq.write_table(table, tmp)
    os.replace(tmp, results / part_name(start, stop))


def read_results(out):
    """The study's rows, sorted by sample (a `pyarrow.Table`)."""
    table = ds.dataset(Path(out) / RESULTS_DIR, format="parquet").to_table()
    return table.sort_by("sample")


def check_manifest(out, study, prov):
    """Refuses an output folder that holds another study's results, else (re)writes the
    sidecar `study.json` with the provenance."""
    out = Path(out)
    path = out / MANIFEST
    if path.is_file():
        old = json.loads(path.read_text())
        if old.get("fingerprint") != study.fingerprint():
            raise StudyError(
                f"{out}: holds the results of a different study ({old.get('study_file')}); "
                "use another OUT or remove it"
            )
        if old.get("fmu_sha256") != prov["fmu_sha256"]:
            raise StudyError(
                f"{out}: its results were computed with another FMU (sha256 "
                f"{old.get('fmu_sha256', '?')[:16]}...); use another OUT or remove it"
            )
        created = old.get("created_utc", prov["date_utc"])
    else:
        created = prov["date_utc"]
    (out / RESULTS_DIR).mkdir(parents=True, exist_ok=True)
    manifest = dict(
        prov,
        study_name=study.name,
        study_file=str(study.path),
        study_text=study.text,
        fingerprint=study.fingerprint(),
        samples=study.samples,
        batch_size=study.batch_size,
        created_utc=created,
    )
    path.write_text(json.dumps(manifest, indent=1) + "\n")
    return manifest


# -------------------------------------------------------------------------- running


@dataclass
class RunSummary:
    """What a run did."""

    computed_samples: int
    skipped_samples: int
    batches: int
    wall_s: float
    workers: int
    where: str


def connect(scheduler=None, workers=None, timeout_s=10.0):
    """A Dask client: on the cluster at `scheduler`, else on a new `LocalCluster` with
    `workers` single-threaded worker processes (default: one per core). Returns `(client,
    cluster or None)`; an unreachable scheduler is a `StudyError`."""
    from distributed import Client, LocalCluster

    if scheduler:
        try:
            client = Client(scheduler, timeout=timeout_s)
        except (OSError, TimeoutError, ValueError) as e:
            raise StudyError(f"scheduler {scheduler}: unreachable ({e})") from e
        try:
            client.wait_for_workers(1, timeout=timeout_s)
        except (OSError, TimeoutError) as e:
            client.close()
            raise StudyError(f"scheduler {scheduler}: no worker joined in {timeout_s:g} s") from e
        return client, None
    cluster = LocalCluster(
        n_workers=workers or os.cpu_count() or 1,
        threads_per_worker=1,
        processes=True,
        dashboard_address=":0",
    )
    return Client(cluster), cluster


def _batch_samples(study, start, stop):
    return [(i, study.sample_values(i)) for i in range(start, stop)]


def run_study(
    study,
    out,
    fmu_path,
    prov,
    *,
    serial=False,
    scheduler=None,
    workers=None,
    client=None,
    progress=True,
    on_batch=None,
    timeout_s=10.0,
):
    """Computes every sample of `study` not yet in `out/results` (module doc).

    `prov` is the provenance (`report.run.provenance`). `client`: an existing Dask client to use
    (the caller keeps it). `on_batch(start, stop, client)` is called after each batch file is
    written (the tests use it to kill a worker or interrupt the run)."""
    from tqdm import tqdm

    t0 = time.perf_counter()
    own_client = own_cluster = None
    if not serial and client is None:
        own_client, own_cluster = connect(scheduler, workers, timeout_s)
        client = own_client
    try:
        manifest = check_manifest(out, study, prov)
        done = done_samples(out)
        batches = plan_batches(study.samples, done, study.batch_size)
        todo = sum(b - a for a, b in batches)
        table_schema = schema(study, manifest | {"study_text": study.text})
        settings, columns = study.settings(), list(study.fom_columns)
        sha = prov["fmu_sha256"]
        bar = tqdm(total=todo, unit="sample", desc=study.name, disable=not progress, smoothing=0.1)
        if serial:
            _FMU_FILES[sha] = str(fmu_path)
            n_workers, where = 1, "serial (this process)"
            for a, b in batches:
                rows = evaluate_batch(sha, settings, columns, _batch_samples(study, a, b))
                write_part(out, rows, table_schema, a, b)
                bar.update(b - a)
                if on_batch:
                    on_batch(a, b, None)
        else:
            from distributed import as_completed

            plugin = FMUOnWorker(Path(fmu_path).read_bytes(), sha)
            client.register_plugin(plugin, name=plugin.name)
            n_workers = len(client.scheduler_info(n_workers=-1)["workers"])
            where = f"Dask at {client.scheduler.address}"
            futures = {}
            for a, b in batches:
                f = client.submit(
                    evaluate_batch,
                    sha,
                    settings,
                    columns,
                    _batch_samples(study, a, b),
                    key=f"pcvalve-study-{study.fingerprint()[:12]}-{a}-{b}",
                    pure=False,
                )
                futures[f.key] = (f, a, b)
            try:
                for f in as_completed([f for f, _, _ in futures.values()]):
                    _, a, b = futures[f.key]
                    write_part(out, f.result(), table_schema, a, b)
                    f.release()
                    bar.update(b - a)
                    if on_batch:
                        on_batch(a, b, client)
            except BaseException:
                client.cancel([f for f, _, _ in futures.values()])
                raise
        bar.close()
    finally:
        if own_client is not None:
            own_client.close()
        if own_cluster is not None:
            own_cluster.close()
    return RunSummary(
        computed_samples=todo,
        skipped_samples=len(done),
        batches=len(batches),
        wall_s=time.perf_counter() - t0,
        workers=n_workers,
        where=where,
    )
