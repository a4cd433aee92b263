"""Shared fixtures for the Python tests of the packed FMU.

The FMU under test is ``pcvalve.paths.fmu_path()``: the file named by the environment variable
``FMU_PATH`` (``make test`` sets it, following ``CARGO_TARGET_DIR``), else
``target/fmu/PCFlowControlValve.fmu`` (what ``cargo run --release -p fmu-pack`` writes). A
missing FMU is a test failure, never a skip.

Fixtures:

``fmu_path``           the .fmu file
``fmu_dir``            the FMU extracted once per session (fmpy and the low-level API use it)
``model_description``  fmpy's ModelDescription of it
``vr``                 variable name -> value reference
``fig6``               the paper's Fig. 6 scenario: constants, fmpy input signal, runs
``make_valve``         factory of low-level instances (fmpy's FMU2Slave), freed at teardown
``fmu``                the report's ``ValveFMU`` of it, one per test module

The instances here call fmpy's ``FMU2Slave`` directly, without ``pcvalve.fmi.Instance``: the
tests check the FMU's answers to the FMI calls themselves, wrong ones included, and no retry or
bookkeeping of a master may stand in between.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

from pcvalve import fig6_step, paths
from pcvalve.report.fmu import ValveFMU
from pcvalve.units import M3S_PER_LPM, P_ATM_PA


@pytest.fixture(scope="session")
def fmu_path() -> Path:
    path = paths.fmu_path()
    if not path.is_file():
        pytest.fail(
            f"FMU not found: {path}\n"
            "Build and pack it first: `make fmu` (cargo run --release -p fmu-pack), "
            "or set FMU_PATH to a packed PCFlowControlValve.fmu.",
            pytrace=False,
        )
    return path


@pytest.fixture(scope="session")
def fmu_dir(fmu_path: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    target = tmp_path_factory.mktemp("fmu")
    extract(str(fmu_path), unzipdir=str(target))
    return target


@pytest.fixture(scope="session")
def model_description(fmu_dir: Path):
    return read_model_description(str(fmu_dir))


@pytest.fixture(scope="session")
def vr(model_description) -> dict[str, int]:
    return {v.name: v.valueReference for v in model_description.modelVariables}


# --------------------------------------------------------------------------- Fig. 6 scenario


@dataclass(frozen=True)
class Fig6:
    """The paper's Fig. 6 test (``pcvalve.fig6_step``): inlet 2 -> 14 MPa gauge at 0 s, back to
    2 MPa at 15 ms, outlet at atmosphere, from the steady state with the default needle opening
    (15 L/min). All pressures absolute: gauge + atmospheric pressure."""

    fmu_dir: Path
    h_c: float  # the FMU's start value of h_c

    P_LOW = fig6_step.P_LOW
    P_HIGH = fig6_step.P_HIGH
    T_FALL = fig6_step.T_FALL
    T_END = fig6_step.T_END
    STEP = fig6_step.STEP
    Q0 = 15.0 * M3S_PER_LPM  # 2.5e-4 m3/s
    N_STEPS = 300  # T_END / STEP
    N_FALL = 150  # communication step at which the inlet pressure falls

    def input_signal(self) -> np.ndarray:
        """fmpy input for the step (``pcvalve.fig6_step.input_signal``)."""
        return fig6_step.input_signal(self.h_c)

    def p_u_at_step(self, k: int) -> float:
        """Inlet pressure during communication step k (from k*STEP to (k+1)*STEP)."""
        return self.P_HIGH if k < self.N_FALL else self.P_LOW

    def simulate(self, start_values: dict | None = None, output=fig6_step.COLUMNS):
        """The scenario through fmpy's simulate_fmu (``pcvalve.fig6_step.simulate``)."""
        return fig6_step.simulate(self.fmu_dir, self.h_c, start_values, output)


@pytest.fixture(scope="session")
def fig6(fmu_dir: Path, model_description) -> Fig6:
    start = {v.name: v.start for v in model_description.modelVariables}
    return Fig6(fmu_dir=fmu_dir, h_c=float(start["h_c"]))


# --------------------------------------------------------------------------- low-level instances


class Valve:
    """One FMU instance through fmpy's low-level FMU2Slave API, with the bookkeeping of the
    communication time. Values are addressed by name."""

    def __init__(self, fmu_dir: Path, md, instance_name: str):
        self.md = md
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.types = {v.name: v.type for v in md.modelVariables}
        self.slave = FMU2Slave(
            guid=md.guid,
            unzipDirectory=str(fmu_dir),
            modelIdentifier=md.coSimulation.modelIdentifier,
            instanceName=instance_name,
        )
        self.slave.instantiate()
        self.freed = False
        self.t0 = 0.0  # start time
        self.n = 0  # communication steps taken since initialization (all of one size)
        self.t = 0.0  # current communication point, t0 + n * h

    # values by name
    def set(self, **values) -> None:
        for name, value in values.items():
            self._set(name, value)

    def set_named(self, values: dict) -> None:
        for name, value in values.items():
            self._set(name, value)

    def _set(self, name: str, value) -> None:
        ref, kind = self.vr[name], self.types[name]
        if kind == "Real":
            self.slave.setReal([ref], [float(value)])
        elif kind == "Integer":
            self.slave.setInteger([ref], [int(value)])
        elif kind == "Boolean":
            self.slave.setBoolean([ref], [bool(value)])
        else:
            raise TypeError(f"{name}: unsupported type {kind}")

    def get(self, name: str):
        ref, kind = self.vr[name], self.types[name]
        if kind == "Real":
            return self.slave.getReal([ref])[0]
        if kind == "Integer":
            return self.slave.getInteger([ref])[0]
        if kind == "Boolean":
            return self.slave.getBoolean([ref])[0]
        raise TypeError(f"{name}: unsupported type {kind}")

    def get_reals(self, names) -> tuple:
        return tuple(self.slave.getReal([self.vr[n] for n in names]))

    # life cycle
    def initialize(self, start_time: float = 0.0, **values) -> None:
        """setupExperiment, enterInitializationMode, the given values, exitInitializationMode."""
        self.slave.setupExperiment(startTime=start_time)
        self.slave.enterInitializationMode()
        self.set_named(values)
        self.slave.exitInitializationMode()
        self.t0 = self.t = start_time
        self.n = 0

    def position(self) -> tuple[int, float]:
        """Where the instance is in time; saved beside an FMU state, given back to `seek`."""
        return self.n, self.t

    def seek(self, position: tuple[int, float]) -> None:
        self.n, self.t = position

    def save(self) -> tuple[object, tuple[int, float]]:
        """The FMU state (fmi2GetFMUstate) and where the instance is in time, for `restore`."""
        return self.slave.getFMUstate(), self.position()

    def restore(self, state, position: tuple[int, float]) -> None:
        """Sets an FMU state (fmi2SetFMUstate) and the time it was taken at."""
        self.slave.setFMUstate(state)
        self.seek(position)

    def step(self, h: float) -> None:
        """One doStep from the current communication point (fmpy raises on error status)."""
        self.slave.doStep(currentCommunicationPoint=self.t, communicationStepSize=h)
        self.n += 1
        self.t = self.t0 + self.n * h  # as a master computes it: no accumulated rounding

    def free(self) -> None:
        if not self.freed:
            self.freed = True
            self.slave.freeInstance()


# Outputs recorded by the low-level runs (the states and both port flows).
RECORDED = ("q_d", "q_u", "x", "v", "p_m", "p_c", "p_p")


def fig6_init_values(fig6: Fig6) -> dict:
    return {"p_u": fig6.P_LOW, "p_d": P_ATM_PA, "h_c": fig6.h_c}


def fig6_steps(valve: Valve, fig6: Fig6, count: int, names=RECORDED) -> list[tuple]:
    """Takes `count` Fig. 6 communication steps from where the valve is (its step counter tells
    the scenario's time), and returns the recorded outputs after each."""
    out = []
    for _ in range(count):
        valve.set(p_u=fig6.p_u_at_step(valve.n))
        valve.step(fig6.STEP)
        out.append(valve.get_reals(names))
    return out


@pytest.fixture
def make_valve(fmu_dir: Path, model_description) -> Callable[..., Valve]:
    """Factory of low-level instances; all are freed when the test ends."""
    made: list[Valve] = []
    counter = iter(range(1_000_000))

    def factory(name: str | None = None) -> Valve:
        v = Valve(fmu_dir, model_description, name or f"valve{next(counter)}")
        made.append(v)
        return v

    yield factory
    for v in reversed(made):
        v.free()


@pytest.fixture
def fig6_valve(make_valve, fig6) -> Callable[..., Valve]:
    """Factory of instances initialized at the start of the Fig. 6 scenario; keyword arguments
    are extra start values (parameters) set in initialization mode."""

    def factory(name: str | None = None, **params) -> Valve:
        v = make_valve(name)
        values = dict(params)
        values.update(fig6_init_values(fig6))
        v.initialize(0.0, **values)
        return v

    return factory


@pytest.fixture
def run_fig6_steps(fig6):
    """`run_fig6_steps(valve, count)`: `count` Fig. 6 steps from the valve's current step."""

    def run(valve: Valve, count: int, names=RECORDED) -> list[tuple]:
        return fig6_steps(valve, fig6, count, names)

    return run


@pytest.fixture(scope="module")
def fmu():
    """The report's wrapper of the FMU under test (`pcvalve.report.fmu.ValveFMU`), shared by the
    tests of one module."""
    with ValveFMU() as f:
        yield f
