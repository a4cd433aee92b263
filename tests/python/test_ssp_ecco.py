"""libcosim's ECCO algorithm on the rig with power bonds node-valve and node-bypass
(`pcvalve.ssp.ecco`), on the coupling study's scenario against a fine Jacobian reference: the
run is stable and as accurate as a fixed step taking more steps, its energy residual is small,
and the comparison table (`python -m pcvalve.ssp`, `make demo`) is produced. The reference here
is 5 us instead of the table's 2 us, to keep the test short."""

from __future__ import annotations

import numpy as np
import pytest

from pcvalve.rig.study import Scenario
from pcvalve.ssp import ecco
from pcvalve.units import P_ATM_PA

H_REF = 5e-6


@pytest.fixture(scope="module")
def comparison():
    return ecco.compare(
        h_ref=H_REF, fixed_steps=(2e-5,), jacobian_steps=(1e-4,), tolerances=(1e-4,)
    )


def test_ecco_runs_the_scenario_stably_with_adaptive_steps(comparison):
    rows, runs = comparison
    d = runs["ecco@0.0001"]
    assert d["t"][-1] >= Scenario().t_end
    steps = np.diff(d["t"])
    assert steps.min() < 0.5 * steps.max()  # adaptive
    # Physical throughout, and it ends where the reference ends (the pump's ripple included):
    # over the last 2 ms, not at the last point alone, where the ripple (about 180 kPa peak to
    # peak) turns a shift of the adaptive step sequence into several kPa.
    assert np.all(d["p"] > P_ATM_PA) and np.all(d["p"] < 25e6)
    ref = runs["reference"]
    end = d["t"] >= d["t"][-1] - 2e-3
    err = d["p"][end] - np.interp(d["t"][end], ref["t"], ref["p"])
    assert np.sqrt(np.mean(err**2)) < 10e3


def test_ecco_is_as_accurate_as_a_fixed_step_with_fewer_steps(comparison):
    rows, _ = comparison
    by = {(r.engine, r.step.split(",")[0]): r for r in rows}
    e = by[("libcosim ECCO", "adaptive (tolerance 0.0001)")]
    fixed = by[("libcosim fixed step", "20 us")]
    assert e.ok and fixed.ok
    assert e.steps < 0.5 * fixed.steps
    # Within 5 kPa RMS of the reference (the study's accuracy target, docs/RIG.md).
    assert e.p_rms_pa < 5e3
    assert 0 < e.energy_rel < 1e-3


def test_the_energy_residual_sees_a_lost_volume(comparison):
    _, runs = comparison
    d = dict(runs["libcosim@2e-05"])
    base = ecco.energy_residual(d)[-1]
    k = len(d["t"]) // 2
    lost = 1e-9  # m3, taken from the node's store at one point
    d["vol_node"] = d["vol_node"].copy()
    d["vol_node"][k:] -= lost
    changed = ecco.energy_residual(d)[-1]
    assert changed - base == pytest.approx(0.5 * (d["p"][k - 1] + d["p"][k]) * lost, rel=1e-6)


def test_the_table_has_every_run(comparison):
    rows, _ = comparison
    text = ecco.table(rows, H_REF)
    assert len(text.strip().splitlines()) == 2 + len(rows) == 5
    assert "failed" not in text
