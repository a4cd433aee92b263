"""The study runner (`pcvalve.study`) on tiny studies: Dask against the serial loop, an
external cluster, a killed worker, resuming, failed samples and bad input.

Every run's rows are compared with those of the same study run serially in this process; rows
are compared as Python values with NaN made comparable (a NaN figure of merit, such as the
right stop never reached, is a value of the row, not a difference).
"""

from __future__ import annotations

import json
import math
import os
import signal
import socket
import subprocess
import sys
from pathlib import Path

import pyarrow.dataset as ds
import pytest
from fmpy import read_model_description

from pcvalve.report.fmu import ValveFMU
from pcvalve.report.run import provenance
from pcvalve.study import cli, engine, spec

#: A tiny Monte Carlo study: 3 toleranced dimensions, 2 reference flows, a coarse grid.
TINY = """
[study]
name = "tiny"
samples = 40
seed = 7
batch_size = 3

[[parameter]]
name = "pc.h01"
distribution = "normal"
unit = "um"
std = 2.0

[[parameter]]
name = "pc.h02"
distribution = "normal"
unit = "um"
std = 2.0

[[parameter]]
name = "pc.D1"
distribution = "normal"
unit = "um"
std = 3.0

[evaluate.static]
reference_flows_lpm = [2.7, 15.0]
dp_grid_mpa = [0.0, 14.0, 1.0]
curve_mpa = [2, 8]
figures_of_merit = ["r_m", "dq_plus_pct", "sigma_worst", "dp_reach_right_mpa"]
"""


def _rows(table):
    """The rows of a results table, NaN replaced by a marker so that rows compare equal."""
    cols = table.to_pydict()
    names = list(cols)
    return [
        tuple(
            "NaN" if isinstance(v, float) and math.isnan(v) else v
            for v in (cols[n][i] for n in names)
        )
        for i in range(table.num_rows)
    ]


@pytest.fixture(scope="module")
def tiny_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("study") / "tiny.toml"
    path.write_text(TINY)
    return path


@pytest.fixture(scope="module")
def driver(fmu_path):
    with ValveFMU(fmu_path, instance_name="study-test") as fmu:
        yield fmu


@pytest.fixture(scope="module")
def prov(driver):
    return provenance(driver)


def _load(path, driver, samples=None):
    return spec.load(path, driver.md, samples=samples)


@pytest.fixture(scope="module")
def serial_rows(tiny_file, driver, prov, fmu_path, tmp_path_factory):
    out = tmp_path_factory.mktemp("serial")
    study = _load(tiny_file, driver)
    summary = engine.run_study(study, out, fmu_path, prov, serial=True, progress=False)
    assert summary.computed_samples == 40
    table = engine.read_results(out)
    assert table.column("sample").to_pylist() == list(range(40))
    assert set(table.column("status").to_pylist()) == {"ok"}
    return _rows(table)


def test_results_are_a_parquet_dataset_with_provenance(
    serial_rows, tiny_file, driver, prov, fmu_path, tmp_path
):
    study = _load(tiny_file, driver, samples=3)
    engine.run_study(study, tmp_path, fmu_path, prov, serial=True, progress=False)
    table = ds.dataset(tmp_path / "results").to_table().sort_by("sample")
    for name in [
        "sample",
        "status",
        "error",
        "pc.h01",
        "pc.h02",
        "pc.D1",
        "sigma_worst",
        "r_m@2.7lpm@8mpa",
        "dq_plus_pct@15lpm",
    ]:
        assert name in table.column_names
    # The first samples of a smaller study are those of the larger one.
    assert _rows(table) == serial_rows[:3]
    meta = json.loads(table.schema.metadata[engine.METADATA_KEY])
    assert meta["fmu_sha256"] == prov["fmu_sha256"] and meta["fmu_guid"] == driver.md.guid
    assert meta["git_commit"] == prov["git_commit"]
    assert "pc.h01" in meta["study_text"]
    sidecar = json.loads((tmp_path / engine.MANIFEST).read_text())
    assert sidecar["fmu_sha256"] == prov["fmu_sha256"]


def test_local_cluster_gives_the_serial_rows(
    serial_rows, tiny_file, driver, prov, fmu_path, tmp_path
):
    study = _load(tiny_file, driver)
    summary = engine.run_study(study, tmp_path, fmu_path, prov, workers=2, progress=False)
    assert summary.workers == 2
    assert _rows(engine.read_results(tmp_path)) == serial_rows


def _run_on_scheduler(study_file, out, address, *options):
    """The study CLI on `study_file` into `out` with the Dask scheduler at `address`."""
    return cli.main(
        [str(study_file), "--out", str(out), "--scheduler", address, "--no-progress", *options]
    )


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_external_scheduler_gives_the_serial_rows(serial_rows, tiny_file, fmu_path, tmp_path):
    dask = str(Path(sys.executable).parent / "dask")
    address = f"tcp://127.0.0.1:{_free_port()}"
    procs = [
        subprocess.Popen(
            [
                dask,
                "scheduler",
                "--host",
                "127.0.0.1",
                "--port",
                address.rsplit(":", 1)[1],
                "--no-dashboard",
            ],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
    ]
    try:
        for _ in range(2):
            procs.append(
                subprocess.Popen(
                    [
                        dask,
                        "worker",
                        address,
                        "--nthreads",
                        "1",
                        "--no-dashboard",
                        "--local-directory",
                        str(tmp_path / "workers"),
                    ],
                    stdout=subprocess.DEVNULL,
                    stderr=subprocess.DEVNULL,
                )
            )
        from distributed import Client

        with Client(address, timeout=30) as c:
            c.wait_for_workers(2, timeout=60)
        out = tmp_path / "out"
        rc = _run_on_scheduler(tiny_file, out, address, "--fmu", str(fmu_path), "--no-report")
        assert rc == 0
        assert _rows(engine.read_results(out)) == serial_rows
    finally:
        for p in reversed(procs):
            p.terminate()
        for p in procs:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()


def test_killed_worker_study_completes(serial_rows, tiny_file, driver, prov, fmu_path, tmp_path):
    from distributed import Client, LocalCluster

    study = _load(tiny_file, driver)
    study.batch_size = 1  # many small tasks: the killed worker holds some
    killed = []

    def kill_one(start, stop, client):
        if not killed:
            pids = client.run(os.getpid)
            address, pid = sorted(pids.items())[0]
            os.kill(pid, signal.SIGKILL)
            killed.append(address)

    with (
        LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0"
        ) as cluster,
        Client(cluster) as client,
    ):
        engine.run_study(
            study, tmp_path, fmu_path, prov, client=client, progress=False, on_batch=kill_one
        )
    assert killed
    rows = _rows(engine.read_results(tmp_path))
    samples = [r[0] for r in rows]
    assert sorted(samples) == list(range(40)) and len(samples) == len(set(samples))
    assert rows == serial_rows


class _Interrupt(Exception):
    pass


def test_interrupted_study_resumes_with_what_is_left(
    serial_rows, tiny_file, driver, prov, fmu_path, tmp_path
):
    study = _load(tiny_file, driver)
    seen = []

    def stop_after_two(start, stop, client):
        seen.append((start, stop))
        if len(seen) == 2:
            raise _Interrupt

    with pytest.raises(_Interrupt):
        engine.run_study(
            study, tmp_path, fmu_path, prov, serial=True, progress=False, on_batch=stop_after_two
        )
    parts = sorted((tmp_path / "results").glob("part-*.parquet"))
    assert len(parts) == 2
    before = {p.name: p.stat().st_mtime_ns for p in parts}
    done = engine.read_results(tmp_path).num_rows

    resumed = []
    summary = engine.run_study(
        study,
        tmp_path,
        fmu_path,
        prov,
        serial=True,
        progress=False,
        on_batch=lambda a, b, c: resumed.append((a, b)),
    )
    assert summary.computed_samples == 40 - done
    assert summary.skipped_samples == done
    assert not set(resumed) & set(seen)
    assert {p.name: p.stat().st_mtime_ns for p in parts} == before
    assert _rows(engine.read_results(tmp_path)) == serial_rows

    again = engine.run_study(study, tmp_path, fmu_path, prov, serial=True, progress=False)
    assert again.computed_samples == 0 and again.batches == 0


def test_failed_sample_is_a_row_with_its_error(driver, prov, fmu_path, tmp_path):
    path = tmp_path / "fail.toml"
    path.write_text(
        TINY.split("[[parameter]]")[0].replace("samples = 40", "")
        + """
[[parameter]]
name = "pc.h02"
distribution = "grid"
unit = "mm"
values = [1.0, 0.9]

[evaluate.static]
reference_flows_lpm = [15.0]
dp_grid_mpa = [0.0, 14.0, 2.0]
figures_of_merit = ["dq_plus_pct"]
"""
    )
    study = _load(path, driver)
    engine.run_study(study, tmp_path / "out", fmu_path, prov, serial=True, progress=False)
    table = engine.read_results(tmp_path / "out").to_pydict()
    assert table["sample"] == [0, 1]
    assert table["status"] == ["ok", "failed"]
    assert table["error"][0] is None and table["dq_plus_pct@15lpm"][1] is None
    assert "pc.h02" in table["error"][1] or "x_max" in table["error"][1]


# ----------------------------------------------------------------------------- bad input


def _bad(tmp_path, capsys, text, *extra):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    out = tmp_path / "out"
    rc = cli.main([str(path), "--out", str(out), "--serial", "--no-progress", *extra])
    err = capsys.readouterr().err
    assert rc == 2
    assert not out.exists(), "nothing may start before the study is checked"
    return err


def test_unknown_parameter_is_named(tmp_path, capsys):
    err = _bad(tmp_path, capsys, TINY.replace('name = "pc.D1"', 'name = "pc.D9"'))
    assert "parameter[2].name" in err and "pc.D9" in err


def test_distribution_outside_declared_range_is_named(tmp_path, capsys):
    # 4 sigma (the clip) of 300 um below the 1 mm opening reaches below the declared minimum 0.
    err = _bad(tmp_path, capsys, TINY.replace("std = 2.0\n", "std = 300.0\n", 1))
    assert "parameter[0]" in err and "pc.h01" in err and "declared range" in err


def test_unknown_figure_of_merit_is_named(tmp_path, capsys):
    err = _bad(tmp_path, capsys, TINY.replace('"sigma_worst"', '"sigma_wrst"'))
    assert "evaluate.static.figures_of_merit[2]" in err and "sigma_wrst" in err


def test_unreachable_scheduler_is_an_error(tiny_file, tmp_path, capsys):
    out = tmp_path / "out"
    address = f"tcp://127.0.0.1:{_free_port()}"
    rc = _run_on_scheduler(tiny_file, out, address, "--timeout", "2")
    err = capsys.readouterr().err
    assert rc == 2 and address in err and "unreachable" in err
    assert not out.exists()


def test_shipped_studies_are_valid(fmu_path):
    md = read_model_description(str(fmu_path))
    studies = Path(__file__).resolve().parents[2] / "studies"
    loaded = {p.stem: spec.load(p, md) for p in sorted(studies.glob("*.toml"))}
    assert loaded["tolerance"].samples == 10000
    assert loaded["damper_map"].samples >= 400
    t = loaded["temperature"]
    lo, hi = t.parameters[0].support()
    assert (lo - 273.15, hi - 273.15) == pytest.approx((5.0, 60.0))


def test_cli_writes_plots_and_report(tiny_file, fmu_path, tmp_path):
    path = tmp_path / "plotted.toml"
    path.write_text(
        tiny_file.read_text().replace("samples = 40", "samples = 6")
        + """
[[plot]]
kind = "band"
fom = "r_m"

[[plot]]
kind = "histogram"
fom = "dq_plus_pct"

[[check]]
fom = "r_m@2.7lpm@8mpa"
above = 0.5
claim = "above one half"
"""
    )
    out = tmp_path / "out"
    rc = cli.main(
        [str(path), "--out", str(out), "--serial", "--no-progress", "--fmu", str(fmu_path)]
    )
    assert rc == 0
    pngs = sorted(p.name for p in out.glob("*.png"))
    assert len(pngs) == 2 and all((out / p).stat().st_size > 1000 for p in pngs)
    text = (out / "report.md").read_text()
    assert "6 samples in `results/` (6 ok, 0 failed)" in text
    assert all(f"]({p})" in text for p in pngs)
    r_m = engine.read_results(out).column("r_m@2.7lpm@8mpa").to_pylist()
    above = sum(v > 0.5 for v in r_m)
    assert f"| above one half | `r_m@2.7lpm@8mpa, first > 0.5` | {above} of 6 " in text
