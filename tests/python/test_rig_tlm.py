"""The rig split at its hoses (``rig.tlm``): the line FMU alone through fmpy (a flow step's wave
arrives after the delay and doubles at the closed end; a step longer than the delay is
discarded and a zero length refused, each with a message naming the parameter), the rig
with lines at 1 ms with both masters against its own fine-step run and against each other, and
its SSP file (``rig.tlm_ssp``, from rest) at 1 ms in fmpy's SSP runner and in libcosim against
the repository's fine-step run from the same start.

Tolerances (``docs/RIG.md``, "The rig with lines"). A master that exchanges the waves every
``h`` delays what the components see: Gauss-Seidel gives them the waves of the step's end, held
over the step (a lag of at most ``h``); Jacobi those of the step's start, while the lines hold
the flows of the step's start, and the node's answer travels back the same way (at most
``3 h``). So a reading may be off by the lag times its fastest rate of change in the fine-step
run: the revolution means of the node pressure and of the valve's outflow (what the rig's gauge
and flowmeter read) within ``lag max |d/dt|``; the instantaneous node pressure, pump ripple
included, within 10 % of the scenario's pressure rise (0.55 MPa), since a 1 ms step holds each
wave over a seventh of the ripple's period. The SSP engines read a component's outputs before
they set its new inputs, one step more of lag (``LAG_ENGINE_STEPS``); from rest their
instantaneous pressure is off by the ripple's own size and is not compared.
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
            # Each end reports the pressure it solved with the wave it was given.
            c1, c2 = inst.get("c1", "c2")
            inst.set({"p1_port": c1 + zc * q, "p2_port": c2})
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
    from pcvalve.ssp.engines import bound_parameter_set
    from pcvalve.ssp.validate import schema_errors

    path = tlm_ssp.write(tmp_path / tlm_ssp.SSP_NAME)
    assert schema_errors(path) == []
    values = bound_parameter_set(path)
    ends = {(c.end_element, c.end_connector) for c in tlm_ssp.connections()}
    for comp in tlm_ssp.components():
        for k in comp.connectors:
            if k.kind == "input":
                # Every declared input is fed by a connection (fmpy's runner sets each one).
                assert (comp.name, k.name) in ends, (comp.name, k.name)
                if k.name.endswith((".c", ".Zc")):
                    assert f"{comp.name}.{k.name}" in values
    # The ports start with their lines' impedances, not as pressure sources, at rest.
    assert values["valve.inlet.Zc"] > 1e9 and values["node.pump.Zc"] > 1e9
    assert values["node.init.p"] == values["line_valve.init.p"] == values["valve.inlet.c"]


#: The window of the SSP engines' runs: the pump's run-up from rest (0.2 s) and the fully open
#: rig after it, s.
T_SSP = 0.3
#: The largest lag of a Jacobi engine in libcosim's order (outputs read right after the step):
#: the repository's Jacobi lag (3 steps) and one more, since the lines get the flows computed
#: with the waves of the point before.
LAG_ENGINE_STEPS = 4


@pytest.fixture(scope="module")
def ssp_runs(tmp_path_factory):
    from pcvalve.rig import tlm_ssp
    from pcvalve.rig.system import RigSetup
    from pcvalve.rig.tlm import TlmMaster, run_up
    from pcvalve.ssp import engines

    path = tlm_ssp.write(tmp_path_factory.mktemp("ssp") / tlm_ssp.SSP_NAME)
    opening = engines.schedule(engines.bound_parameter_set(path))

    def master(scheme: str, h: float):
        tr = TlmMaster(RigSetup(), scheme, h, rest=True, pump_speed=run_up).run(T_SSP, opening)
        assert tr.ok, tr.failure
        return tr

    return {
        "fine": master("jacobi", H_FINE),
        "jacobi": master("jacobi", 1e-3),
        "gauss-seidel": master("gauss-seidel", 1e-3),
        "fmpy": engines.run_fmpy(path, T_SSP, 1e-3, signals=tlm_ssp.SIGNALS),
        "libcosim": engines.run_libcosim(path, T_SSP, 1e-3, signals=tlm_ssp.SIGNALS),
    }


@pytest.mark.parametrize("engine", ["fmpy", "libcosim", "jacobi", "gauss-seidel"])
def test_the_ssp_file_at_1_ms_agrees_with_the_fine_step_run_from_rest(ssp_runs, engine):
    fine, run = ssp_runs["fine"], ssp_runs[engine]
    a = tlm_report.accuracy(run, fine)
    lag = (LAG_ENGINE_STEPS if engine in ("fmpy", "libcosim") else LAG_STEPS[engine]) * 1e-3
    assert a.p_mean_rms < shift(fine, "p", lag), a
    assert a.q_mean_rms < shift(fine, "q_d", lag), a
    # The pump ran up and the valve took its flow (the comparison is not of a rest).
    assert run["q_d"][-1] > 0.5 * fine["q_d"].max()
    assert run["p"][-1] - fine["p"][0] > 0.5 * (fine["p"].max() - fine["p"][0])


def test_the_ssp_engines_change_the_result_only_within_the_tolerance(ssp_runs):
    fine = ssp_runs["fine"]
    lag = LAG_ENGINE_STEPS * 1e-3
    for a, b in (("fmpy", "libcosim"), ("jacobi", "gauss-seidel")):
        d = tlm_report.accuracy(ssp_runs[a], ssp_runs[b])
        assert d.p_mean_rms < shift(fine, "p", lag), (a, b, d)
        assert d.q_mean_rms < shift(fine, "q_d", lag), (a, b, d)
