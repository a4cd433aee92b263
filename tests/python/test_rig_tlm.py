"""The rig split at its hoses (``rig.tlm``): the line FMU alone through fmpy (a flow step's wave
arrives after the delay and doubles at the closed end; a step longer than the delay is
discarded and a zero length refused, each with a message naming the parameter), and the rig
with lines at 1 ms with both masters against its own fine-step run and against each other.

Tolerances (``docs/RIG.md``, "The rig with lines"). A master that exchanges the waves every
``h`` delays what the components see: Gauss-Seidel gives them the waves of the step's end, held
over the step (a lag of at most ``h``); Jacobi those of the step's start, while the lines hold
the flows of the step's start, and the node's answer travels back the same way (at most
``3 h``). So a reading may be off by the lag times its fastest rate of change in the fine-step
run: the revolution means of the node pressure and of the valve's outflow (what the rig's gauge
and flowmeter read) within ``lag max |d/dt|``; the instantaneous node pressure, pump ripple
included, within 10 % of the scenario's pressure rise (0.55 MPa), since a 1 ms step holds each
wave over a seventh of the ripple's period.
"""

from __future__ import annotations

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException

from pcvalve.fmi import Instance
from pcvalve.rig import tlm_report
from pcvalve.rig.analysis import flowmeter, pump_revolution_s
from pcvalve.rig.study import Scenario

#: A shorter scenario than the report's: the closing and 40 ms of regulation.
SCENARIO = Scenario(t_end=0.1)
#: The fine step, s (as the report's, docs/RIG.md).
H_FINE = tlm_report.H_FINE
RISE_PA = 0.55e6


def line(values: dict) -> Instance:
    inst = Instance.packed("HydraulicLine", "test.line")
    inst.initialize({"init.p": 1e6, **values})
    return inst


def test_a_flow_step_arrives_after_the_delay_and_doubles_at_the_closed_end():
    inst = line({"line.friction": False})
    inst.exit_initialization()
    try:
        t_delay, zc = inst.get("T", "Zc")
        h = t_delay / 4
        q = 1e-4
        inst.set({"q1": q, "q2": 0.0})
        p2 = []
        for k in range(12):
            p2.append(inst.get("p2")[0])
            inst.step(k * h, h)
        # Closed end: nothing before T, the incident wave Zc q and its reflection after it.
        assert p2[:4] == [1e6] * 4
        for x in p2[4:8]:
            assert x - 1e6 == pytest.approx(2 * zc * q, rel=1e-12)
        # Back at the flow source after 2 T, the reflection raises end 1 by another 2 Zc q.
        assert inst.get("p1")[0] - 1e6 == pytest.approx(3 * zc * q, rel=1e-12)
    finally:
        inst.free()


def test_a_step_longer_than_the_delay_is_discarded_with_the_parameter_named():
    inst = line({})
    inst.exit_initialization()
    try:
        (t_delay,) = inst.get("T")
        with pytest.raises(FMICallException) as e:
            inst.step(0.0, 1.5 * t_delay)
        assert e.value.status == 2  # fmi2Discard
        assert any("line.L" in m and "T =" in m for m in inst.messages(2))
    finally:
        inst.free()


@pytest.mark.parametrize("name,value", [("line.L", 0.0), ("line.beta_eff", -1e9)])
def test_bad_parameters_are_refused_with_their_name(name, value):
    inst = line({name: value})
    try:
        with pytest.raises(FMICallException) as e:
            inst.exit_initialization()
        assert e.value.status == 3  # fmi2Error
        assert any(name in m for m in inst.messages(3))
    finally:
        inst.free()


#: The largest lag of each master, in steps (module documentation).
LAG_STEPS = {"jacobi": 3, "gauss-seidel": 1}


def shift(fine, name: str, h: float) -> float:
    """``h`` times the fastest rate of change of the revolution mean of ``name`` in ``fine``."""
    t = fine["t"]
    mean = flowmeter(t, fine[name], pump_revolution_s())
    return h * float(np.abs(np.gradient(mean, t)).max())


@pytest.fixture(scope="module")
def runs():
    return {
        "fine": tlm_report.tlm_run("jacobi", H_FINE, SCENARIO),
        "jacobi": tlm_report.tlm_run("jacobi", 1e-3, SCENARIO),
        "gauss-seidel": tlm_report.tlm_run("gauss-seidel", 1e-3, SCENARIO),
    }


@pytest.mark.parametrize("scheme", ["jacobi", "gauss-seidel"])
def test_the_rig_with_lines_at_1_ms_agrees_with_its_fine_step_run(runs, scheme):
    assert runs["fine"].ok, runs["fine"].failure
    tr = runs[scheme]
    assert tr.ok, tr.failure
    a = tlm_report.accuracy(tr, runs["fine"])
    lag = LAG_STEPS[scheme] * 1e-3
    assert a.p_mean_rms < shift(runs["fine"], "p", lag), a
    assert a.q_mean_rms < shift(runs["fine"], "q_d", lag), a
    assert a.p_rms < 0.1 * RISE_PA, a
    # The node pressure did rise with the closing bypass (the comparison is not of a rest).
    assert tr["p"][-1] - tr["p"][0] > 0.5 * RISE_PA


def test_the_master_changes_the_result_only_within_the_tolerance(runs):
    d = tlm_report.accuracy(runs["gauss-seidel"], runs["jacobi"])
    lag = LAG_STEPS["jacobi"] * 1e-3
    assert d.p_mean_rms < shift(runs["fine"], "p", lag), d
    assert d.q_mean_rms < shift(runs["fine"], "q_d", lag), d
    assert d.p_rms < 0.1 * RISE_PA, d


def test_the_ssp_file_of_the_rig_with_lines_validates_and_joins_every_port(tmp_path):
    from pcvalve.rig import tlm_ssp
    from pcvalve.ssp.validate import schema_errors

    path = tlm_ssp.write(tmp_path / tlm_ssp.SSP_NAME)
    assert schema_errors(path) == []
    values = tlm_ssp.read_values(path)
    ends = {(c.end_element, c.end_connector) for c in tlm_ssp.connections()}
    for comp in tlm_ssp.components():
        for k in comp.connectors:
            if k.kind == "input":
                # Every input is fed by a connection and starts at the steady state's value.
                assert (comp.name, k.name) in ends, (comp.name, k.name)
                if not k.name.startswith("q"):
                    assert f"{comp.name}.{k.name}" in values
    # The ports start with their lines' impedances, not as pressure sources.
    assert values["valve.inlet.Zc"] > 1e9 and values["node.pump.Zc"] > 1e9
