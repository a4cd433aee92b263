"""Wrong calls through fmpy: each is answered with fmi2Error (fmpy raises FMICallException), and
the instance works again after fmi2Reset or after restoring an FMU state taken before the error
(the two ways back the FMI 2.0 standard offers after fmi2Error)."""

from __future__ import annotations

import math

import pytest
from fmpy.fmi1 import FMICallException

from pcvalve.units import P_ATM_PA

FMI2_ERROR = 3
STEPS_BEFORE = 20  # 2 ms into the Fig. 6 run: the transient after the rise
STEPS_AFTER = 20

# name -> what the wrong call does to a Valve at STEPS_BEFORE steps.
BAD_CALLS = {
    "p_u_nan": lambda v, h: v.set(p_u=math.nan),
    "p_u_inf": lambda v, h: v.set(p_u=math.inf),
    "p_u_negative": lambda v, h: v.set(p_u=-1.0),
    "p_d_nan": lambda v, h: v.set(p_d=math.nan),
    "h_c_above_max": lambda v, h: v.set(h_c=5e-3),
    "h_c_negative": lambda v, h: v.set(h_c=-1e-4),
    "h_c_nan": lambda v, h: v.set(h_c=math.nan),
    "step_from_later_time": lambda v, h: v.slave.doStep(
        currentCommunicationPoint=v.t + 10 * h, communicationStepSize=h
    ),
    "step_from_earlier_time": lambda v, h: v.slave.doStep(
        currentCommunicationPoint=v.t - h, communicationStepSize=h
    ),
    "step_size_zero": lambda v, h: v.slave.doStep(
        currentCommunicationPoint=v.t, communicationStepSize=0.0
    ),
    "step_size_negative": lambda v, h: v.slave.doStep(
        currentCommunicationPoint=v.t, communicationStepSize=-h
    ),
    "step_size_nan": lambda v, h: v.slave.doStep(
        currentCommunicationPoint=v.t, communicationStepSize=math.nan
    ),
}


@pytest.fixture
def reference(fig6_valve, run_fig6_steps):
    """The undisturbed run: STEPS_BEFORE + STEPS_AFTER steps."""
    v = fig6_valve("reference")
    out = run_fig6_steps(v, STEPS_BEFORE + STEPS_AFTER)
    v.free()
    return out


@pytest.mark.parametrize("recovery", ["restore_state", "reset"])
@pytest.mark.parametrize("bad", sorted(BAD_CALLS))
def test_bad_call_is_an_error_and_the_instance_recovers(
    fig6_valve, run_fig6_steps, reference, fig6, bad, recovery
):
    v = fig6_valve(f"bad_{bad}")
    before = run_fig6_steps(v, STEPS_BEFORE)
    assert before == reference[:STEPS_BEFORE]
    state, mark = v.save()

    with pytest.raises(FMICallException) as e:
        BAD_CALLS[bad](v, fig6.STEP)
    assert e.value.status == FMI2_ERROR, f"{bad}: status {e.value.status}, expected fmi2Error"

    if recovery == "restore_state":
        v.restore(state, mark)
        assert run_fig6_steps(v, STEPS_AFTER) == reference[STEPS_BEFORE:]
    else:
        v.slave.reset()
        v.initialize(0.0, p_u=fig6.P_LOW, p_d=P_ATM_PA, h_c=fig6.h_c)
        assert run_fig6_steps(v, STEPS_BEFORE + STEPS_AFTER) == reference
    v.slave.freeFMUstate(state)


@pytest.mark.parametrize(
    "name,value",
    [("p_u", math.nan), ("p_u", -1.0), ("h_c", 5e-3), ("h_c", -1e-4)],
    ids=["p_u_nan", "p_u_negative", "h_c_above_max", "h_c_negative"],
)
def test_bad_start_value_in_initialization_mode(
    make_valve, run_fig6_steps, reference, fig6, name, value
):
    v = make_valve(f"init_{name}")
    v.slave.setupExperiment(startTime=0.0)
    v.slave.enterInitializationMode()
    with pytest.raises(FMICallException) as e:
        v.set(**{name: value})
    assert e.value.status == FMI2_ERROR
    v.slave.reset()
    v.initialize(0.0, p_u=fig6.P_LOW, p_d=P_ATM_PA, h_c=fig6.h_c)
    assert run_fig6_steps(v, STEPS_BEFORE + STEPS_AFTER) == reference


def test_bad_values_are_not_taken(fig6_valve, run_fig6_steps, fig6):
    """A rejected value leaves the variable as it was (checked right after the error, before
    any recovery; reading values is allowed in the error state)."""
    v = fig6_valve("not_taken")
    run_fig6_steps(v, 3)
    p_u, h_c = v.get("p_u"), v.get("h_c")
    with pytest.raises(FMICallException):
        v.set(p_u=math.nan)
    with pytest.raises(FMICallException):
        v.set(h_c=-1.0)
    assert v.get("p_u") == p_u
    assert v.get("h_c") == h_c


WRONG_STATE_CALLS = {
    # instance just instantiated
    "step_before_initialization": (
        False,
        lambda v: v.slave.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e-4),
    ),
    "exit_initialization_before_enter": (False, lambda v: v.slave.exitInitializationMode()),
    # instance initialized, stepping
    "fixed_parameter_after_initialization": (True, lambda v: v.set(**{"damper.delta_t": 40e-6})),
    "setup_experiment_after_initialization": (
        True,
        lambda v: v.slave.setupExperiment(startTime=0.0),
    ),
    "real_setter_on_integer_variable": (
        True,
        lambda v: v.slave.setReal([v.vr["solver.method"]], [2.0]),
    ),
}


@pytest.mark.parametrize("call", sorted(WRONG_STATE_CALLS))
def test_call_in_wrong_state_is_an_error_and_reset_recovers(
    make_valve, run_fig6_steps, reference, fig6, call
):
    initialized, bad = WRONG_STATE_CALLS[call]
    v = make_valve(f"state_{call}")
    if initialized:
        v.initialize(0.0, p_u=fig6.P_LOW, p_d=P_ATM_PA, h_c=fig6.h_c)
        run_fig6_steps(v, 3)
    with pytest.raises(FMICallException) as e:
        bad(v)
    assert e.value.status == FMI2_ERROR
    v.slave.reset()
    v.initialize(0.0, p_u=fig6.P_LOW, p_d=P_ATM_PA, h_c=fig6.h_c)
    assert run_fig6_steps(v, STEPS_BEFORE + STEPS_AFTER) == reference
