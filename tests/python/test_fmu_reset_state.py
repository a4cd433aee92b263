"""fmi2Reset, get/set FMU state, and serialized FMU state, through fmpy's low-level API.

Restoring a state must reproduce the following steps bit for bit: outputs are compared with ==.
"""

from __future__ import annotations

import pytest

from pcvalve.units import P_ATM_PA

# Variables whose start values a reset must give back, and what the tests set them to.
CHANGED = {
    "p_u": 5e6,
    "p_d": 2e5,
    "h_c": 1.5e-3,
    "damper.delta_t": 40e-6,
    "solver.rtol": 1e-8,
    "solver.method": 2,
    "init.steady": False,
}
# An inlet pressure off the scenario's path, for leaving it before a restore.
OFF_PATH_P_U = 7.7e6


def start_value(model_description, name):
    v = next(v for v in model_description.modelVariables if v.name == name)
    if v.type == "Real":
        return float(v.start)
    if v.type == "Integer":
        return int(v.start)
    return v.start.strip().lower() == "true"


@pytest.mark.parametrize("when", ["mid_run", "after_terminate"])
def test_reset_returns_to_start_values_and_repeats_the_run(
    make_valve, fig6, run_fig6_steps, model_description, when
):
    v = make_valve("reset")
    # First run: a non-default parameter, the Fig. 6 start.
    v.initialize(
        0.0, **{"damper.delta_t": 40e-6, "p_u": fig6.P_LOW, "p_d": P_ATM_PA, "h_c": fig6.h_c}
    )
    first = run_fig6_steps(v, 200)
    # Leave the instance somewhere else before resetting it.
    v.set(p_u=OFF_PATH_P_U)
    v.step(fig6.STEP)
    if when == "after_terminate":
        v.slave.terminate()
    v.slave.reset()

    # Back in the instantiated state with the start values of modelDescription.xml.
    v.slave.setupExperiment(startTime=0.0)
    v.slave.enterInitializationMode()
    for name in CHANGED:
        assert v.get(name) == start_value(model_description, name), name
    v.set(**{"damper.delta_t": 40e-6, "p_u": fig6.P_LOW, "p_d": P_ATM_PA, "h_c": fig6.h_c})
    v.slave.exitInitializationMode()
    v.seek((0, 0.0))
    second = run_fig6_steps(v, 200)
    assert second == first


def test_reset_forgets_every_changed_value(make_valve, fig6, run_fig6_steps, model_description):
    fresh = make_valve("fresh")
    fresh.initialize(0.0)  # start values only
    expected = run_fig6_steps(fresh, 20, ["q_d", "x", "p_m", "p_c", "p_p"])

    v = make_valve("changed")
    v.slave.setupExperiment(startTime=0.0)
    v.slave.enterInitializationMode()
    v.set_named(CHANGED)
    for name, value in CHANGED.items():
        assert v.get(name) == value, name
    v.slave.exitInitializationMode()
    v.step(fig6.STEP)
    v.slave.reset()
    v.initialize(0.0)
    for name in CHANGED:
        assert v.get(name) == start_value(model_description, name), name
    got = run_fig6_steps(v, 20, ["q_d", "x", "p_m", "p_c", "p_p"])
    assert got == expected


@pytest.fixture
def fig6_saved(fig6_valve, run_fig6_steps):
    """`fig6_saved(name, steps)`: a Fig. 6 valve `steps` steps into the run, with its FMU state
    and time there (`Valve.save`)."""

    def factory(name: str, steps: int):
        v = fig6_valve(name)
        run_fig6_steps(v, steps)
        return (v, *v.save())

    return factory


def test_get_set_state_reproduces_the_following_steps(fig6_saved, run_fig6_steps):
    v, state, mark = fig6_saved("state", 5)  # 0.5 ms: in the middle of the transient after the rise
    first = run_fig6_steps(v, 160)  # on past the fall at 15 ms
    # Somewhere else entirely, then back.
    v.set(p_u=OFF_PATH_P_U)
    v.step(1e-4)
    v.restore(state, mark)
    second = run_fig6_steps(v, 160)
    assert second == first
    # The state can be set again (it is not consumed).
    v.restore(state, mark)
    assert run_fig6_steps(v, 160) == first
    v.slave.freeFMUstate(state)


def test_state_restores_time_and_inputs(fig6_saved, run_fig6_steps, fig6):
    v, state, mark = fig6_saved("time", 10)
    p_u_then = v.get("p_u")
    q_then = v.get("q_d")
    run_fig6_steps(v, 20)
    v.set(p_u=OFF_PATH_P_U)
    v.restore(state, mark)
    assert v.get("p_u") == p_u_then
    assert v.get("q_d") == q_then
    # The communication time is that of the state: stepping on from it is accepted.
    v.step(fig6.STEP)
    v.slave.freeFMUstate(state)


def test_serialized_state_reproduces_the_following_steps(fig6_saved, run_fig6_steps, fig6):
    v, state, mark = fig6_saved("ser", 149)  # just before the fall
    data = v.slave.serializeFMUstate(state)
    assert isinstance(data, bytes) and len(data) > 0
    assert v.slave.serializeFMUstate(state) == data, (
        "serializing one state twice gave different bytes"
    )
    v.slave.freeFMUstate(state)
    first = run_fig6_steps(v, 60)

    # Same instance: after more steps, deserialize and restore.
    run_fig6_steps(v, 30)
    restored = v.slave.deSerializeFMUstate(data)
    v.restore(restored, mark)
    assert run_fig6_steps(v, 60) == first
    v.slave.freeFMUstate(restored)


def test_serialized_state_moves_to_another_instance(fig6_saved, run_fig6_steps, make_valve):
    v, state, mark = fig6_saved("from", 40)
    data = v.slave.serializeFMUstate(state)
    v.slave.freeFMUstate(state)
    first = run_fig6_steps(v, 50)

    # A fresh instance with other parameters takes the whole state, parameters included.
    w = make_valve("to")
    w.initialize(0.0, **{"damper.delta_t": 40e-6})
    restored = w.slave.deSerializeFMUstate(data)
    w.restore(restored, mark)
    w.slave.freeFMUstate(restored)
    assert w.get("damper.delta_t") == v.get("damper.delta_t")
    assert run_fig6_steps(w, 50) == first


def test_corrupt_serialized_state_is_an_error(fig6_valve, run_fig6_steps):
    from fmpy.fmi1 import FMICallException

    v = fig6_valve("corrupt")
    run_fig6_steps(v, 5)
    state = v.slave.getFMUstate()
    data = v.slave.serializeFMUstate(state)
    v.slave.freeFMUstate(state)
    for bad in (data[: len(data) // 2], b"\x00" * 16, bytes(reversed(data))):
        with pytest.raises(FMICallException) as e:
            v.slave.deSerializeFMUstate(bad)
        assert e.value.status >= 3
