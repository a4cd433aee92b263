"""The FMI cross-check tree that fmu-pack writes (``target/cross-check``, next to the FMU
directory of ``FMU_PATH``), imported by FMPy.

* ``python -m pcvalve.cross_check`` runs FMPy on every linux64 model (its ``_in.csv`` inputs, its
  ``_ref.opt`` settings) and writes the results tree; every model must pass the cross-check
  rules' band (1000 points, 21 samples in time, 10 % in value);
* ``python -m fmpy.cross_check.validate_vendor_repo`` finds no problem in the tree, FMUs and
  results alike;
* a tighter check of each Co-Simulation result: FMPy and fmu-pack's master make the same calls
  with the same inputs up to the rounding of the input interpolation, so the results agree
  within 1e-6 of each column's largest magnitude (measured: 1e-15 for the rig FMUs, 9e-8 for
  the Fig. 6 pulse, where the adaptive implicit solver carries an input difference of one
  rounding unit into its step sequence);
* the directory tree follows the model description: ``cs`` for ``<CoSimulation>``, ``me`` for
  ``<ModelExchange>``, ``linux64`` and ``win64`` for the binaries in the FMU.
"""

from __future__ import annotations

import os
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description
from fmpy.util import read_csv

REPO_ROOT = Path(__file__).resolve().parents[2]
FMU_PATH = Path(os.environ.get("FMU_PATH", REPO_ROOT / "target" / "fmu" / "PCFlowControlValve.fmu"))
CROSS_CHECK = FMU_PATH.parent.parent / "cross-check"
TIGHT = 1e-6


def model_dirs(platform: str = "*", fmi_type: str = "*") -> list[Path]:
    return sorted(
        p for p in CROSS_CHECK.glob(f"fmus/2.0/{fmi_type}/{platform}/*/*/*") if p.is_dir()
    )


def run_module(module: str, tree: Path) -> subprocess.CompletedProcess:
    """Runs `python -m module tree`, prints its output and requires exit status 0."""
    run = subprocess.run([sys.executable, "-m", module, str(tree)], capture_output=True, text=True)
    print(run.stdout)
    assert run.returncode == 0, run.stdout + run.stderr
    return run


@pytest.fixture(scope="module")
def fmpy_results() -> Path:
    """Runs pcvalve.cross_check on the tree once; returns the tree."""
    if not model_dirs("linux64"):
        pytest.fail(f"no cross-check tree in {CROSS_CHECK}: run `make fmu`", pytrace=False)
    run_module("pcvalve.cross_check", CROSS_CHECK)
    return CROSS_CHECK


def result_dir(model_dir: Path) -> Path:
    fmi_version, fmi_type, platform, tool, version, model = model_dir.parts[-6:]
    found = list(
        CROSS_CHECK.glob(
            f"results/{fmi_version}/{fmi_type}/{platform}/FMPy/*/{tool}/{version}/{model}"
        )
    )
    assert len(found) == 1, found
    return found[0]


def test_vendor_repo_validation_finds_no_problem(fmpy_results: Path) -> None:
    run = run_module("fmpy.cross_check.validate_vendor_repo", fmpy_results)
    fmus = len(model_dirs())
    results = len(list(fmpy_results.glob("results/*/*/*/*/*/*/*/*/passed")))
    assert fmus > 0 and results == len(model_dirs("linux64"))
    assert f"Validated {fmus} FMUs and {results} results" in run.stdout, run.stdout


@pytest.mark.parametrize("model_dir", model_dirs("linux64"), ids=lambda p: "/".join(p.parts[-5:]))
def test_fmpy_result_passes_and_matches_the_reference(fmpy_results: Path, model_dir: Path) -> None:
    model = model_dir.name
    out = result_dir(model_dir)
    assert (out / "passed").is_file(), (out / "ReadMe.md").read_text()
    reference = read_csv(model_dir / f"{model}_ref.csv")
    result = read_csv(out / f"{model}_out.csv")
    assert 2 <= len(reference) <= 1001
    assert 1 <= len(reference.dtype.names) - 1 <= 10
    if model_dir.parts[-5] != "cs":
        return  # Model Exchange: another integrator, the band check only
    assert np.array_equal(result["time"], reference["time"])
    worst = 0.0
    for name in reference.dtype.names[1:]:
        scale = np.max(np.abs(reference[name]))
        diff = np.max(np.abs(result[name] - reference[name]))
        rel = diff / scale if scale > 0 else diff
        print(
            f"{model}: {name}: largest difference FMPy vs reference {rel:.3e} "
            "of the column's magnitude"
        )
        worst = max(worst, rel)
    assert worst <= TIGHT


def test_tree_has_the_fmi_types_and_platforms_of_each_fmu() -> None:
    dirs = model_dirs()
    assert dirs
    for model_dir in dirs:
        fmi_type, platform = model_dir.parts[-5], model_dir.parts[-4]
        fmu = model_dir / f"{model_dir.name}.fmu"
        md = read_model_description(str(fmu))
        declared = {"cs"} if md.coSimulation is not None else set()
        if md.modelExchange is not None:
            declared.add("me")
        assert fmi_type in declared, f"{model_dir}: {fmi_type} not declared"
        with zipfile.ZipFile(fmu) as z:
            binaries = {n.split("/")[1] for n in z.namelist() if n.startswith("binaries/")}
        assert binaries == {"linux64", "win64"}, f"{fmu}: {binaries}"
        assert platform in binaries
        siblings = {
            p.parts[-5] for p in dirs if p.name == model_dir.name and p.parts[-4] == platform
        }
        assert siblings == declared, f"{model_dir.name} on {platform}: {siblings} vs {declared}"
        names = {p.name for p in model_dir.iterdir()}
        for suffix in (".fmu", "_ref.csv", "_ref.opt"):
            assert f"{model_dir.name}{suffix}" in names, f"{model_dir}: no {suffix}"
        assert "ReadMe.md" in names


def test_reference_results_inside_the_fmu_are_the_tree_s() -> None:
    for model_dir in model_dirs("linux64", "cs"):
        model = model_dir.name
        with zipfile.ZipFile(model_dir / f"{model}.fmu") as z:
            for file in model_dir.iterdir():
                if file.suffix == ".fmu":
                    continue
                inside = z.read(f"documentation/reference/{model}/{file.name}")
                assert inside == file.read_bytes(), f"{model}: {file.name}"
