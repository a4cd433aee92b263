"""One FMU instance on fmpy's low-level API (``fmpy.fmi2.FMU2Slave``), for the rig masters.

Variables are addressed by name. The calls a master makes every communication step go through
preallocated ctypes buffers (``reader``, ``writer``, ``rate_writer``), so that a step costs a few
C calls and no Python lists. The FMU's log messages are recorded (``Slave.log``) instead of
printed (fmpy's default prints them). A slave created with ``retry_depth > 0`` saves its FMU state before every step and, if
the FMU discards a step, restores it and takes the step again as two halves (recursively, at
most ``retry_depth`` times): the master still sees one communication step with the same inputs.

Where the FMUs are: ``RIG_FMU_DIR`` if set, else the directory of ``FMU_PATH`` (which ``make``
sets to the packed PC valve), else ``target/fmu`` of the repository.
"""

from __future__ import annotations

import functools
import itertools
import os
from collections import deque
from ctypes import byref, c_char_p, c_double, c_int, c_uint, c_void_p
from pathlib import Path
from typing import Callable, Sequence

from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    fmi2Discard,
    fmi2FMUstate,
)
from fmpy.fmi1 import calloc, free, printLogMessage
from fmpy.logging import addLoggerProxy

REPO_ROOT = Path(__file__).resolve().parents[1]

#: Atmospheric pressure, Pa: the tank (outlet of the test valve and of the bypass).
P_ATM = 101_325.0
#: 1 L/min in m3/s.
LPM = 1e-3 / 60.0
#: 1 MPa in Pa.
MPA = 1e6


def fmu_dir() -> Path:
    """The directory that holds the packed FMUs."""
    if os.environ.get("RIG_FMU_DIR"):
        return Path(os.environ["RIG_FMU_DIR"])
    if os.environ.get("FMU_PATH"):
        return Path(os.environ["FMU_PATH"]).parent
    return REPO_ROOT / "target" / "fmu"


def fmu_path(model_identifier: str) -> Path:
    """The packed FMU ``<model_identifier>.fmu``; a missing file is an error that says how to
    build it."""
    path = fmu_dir() / f"{model_identifier}.fmu"
    if not path.is_file():
        raise FileNotFoundError(
            f"{path} not found: pack the FMUs first with `cargo run --release -p fmu-pack` "
            "(or set RIG_FMU_DIR to the directory that holds them)"
        )
    return path


# fmpy formats the FMUs' variadic log calls in a native proxy that keeps ONE process-wide Python
# logger, the last one registered (fmpy's simulate_fmu registers its own, which dies with the
# call). So there is one logger here, for the life of the process, which hands each message to
# the Slave named by the instance name and prints messages of other instances as fmpy would; it
# is registered again whenever a Slave is made (`_claim_logger`).
_LOGS: dict[bytes, deque] = {}
_NAMES = itertools.count()


def _dispatch(env: c_void_p, name: c_char_p, status: int, category: bytes, message: bytes) -> None:
    log = _LOGS.get(name)
    if log is None:
        printLogMessage(env, name, status, category, message)
    else:
        log.append((status, category.decode(errors="replace"), message.decode(errors="replace")))


_LOGGER = fmi2CallbackLoggerTYPE(_dispatch)
_CALLBACKS = fmi2CallbackFunctions()
_CALLBACKS.logger = _LOGGER
_CALLBACKS.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
_CALLBACKS.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
addLoggerProxy(byref(_CALLBACKS))


def _claim_logger() -> None:
    """Makes ``_dispatch`` the proxy's Python logger again (through a scratch structure: the
    proxy takes the logger from it and puts itself in its place)."""
    scratch = fmi2CallbackFunctions()
    scratch.logger = _LOGGER
    addLoggerProxy(byref(scratch))


@functools.lru_cache(maxsize=None)
def unpacked(path: Path) -> tuple[str, object]:
    """The FMU extracted once per process, and its model description."""
    directory = extract(str(path))
    return directory, read_model_description(directory)


class Slave:
    """One Co-Simulation instance of a packed FMU (see the module documentation)."""

    def __init__(self, model_identifier: str, instance_name: str, retry_depth: int = 0):
        self.path = fmu_path(model_identifier)
        directory, md = unpacked(self.path)
        self.md = md
        #: Instance name, made unique in the process (the log messages are routed by it).
        self.name = f"{instance_name}#{next(_NAMES)}"
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.types = {v.name: v.type for v in md.modelVariables}
        #: The last log messages of the instance: (status, category, message).
        self.log: deque = deque(maxlen=200)
        _LOGS[self.name.encode()] = self.log
        self.retry_depth = retry_depth
        #: Steps that were discarded by the FMU and taken again in parts.
        self.retries = 0
        self.fmu = FMU2Slave(
            guid=md.guid,
            unzipDirectory=directory,
            modelIdentifier=md.coSimulation.modelIdentifier,
            instanceName=self.name,
        )
        _claim_logger()
        self.fmu.instantiate(callbacks=_CALLBACKS)
        self._c = self.fmu.component
        self._state = fmi2FMUstate() if retry_depth > 0 else None
        self._freed = False

    # ------------------------------------------------------------------ life cycle

    def initialize(self, values: dict, tolerance: float | None = None, start_time: float = 0.0):
        """setupExperiment, enterInitializationMode and the given start values (parameters and
        inputs). ``exit_initialization`` ends the initialization."""
        self.fmu.setupExperiment(tolerance=tolerance, startTime=start_time)
        self.fmu.enterInitializationMode()
        self.set(values)

    def exit_initialization(self) -> None:
        self.fmu.exitInitializationMode()

    def free(self) -> None:
        if not self._freed:
            self._freed = True
            if self._state is not None and self._state:
                self.fmu.fmi2FreeFMUstate(self._c, byref(self._state))
            self.fmu.freeInstance()
            _LOGS.pop(self.name.encode(), None)

    # ------------------------------------------------------------------ values by name

    def set(self, values: dict) -> None:
        for name, value in values.items():
            kind = self.types[name]
            if kind == "Real":
                self.fmu.setReal([self.vr[name]], [float(value)])
            elif kind == "Boolean":
                self.fmu.setBoolean([self.vr[name]], [bool(value)])
            elif kind == "Integer":
                self.fmu.setInteger([self.vr[name]], [int(value)])
            else:
                raise TypeError(f"{name}: unsupported type {kind}")

    def get(self, *names: str) -> tuple[float, ...]:
        return tuple(self.fmu.getReal([self.vr[n] for n in names]))

    def reader(self, names: Sequence[str]) -> Callable[[], tuple[float, ...]]:
        """A function that returns the current values of the Real variables ``names``."""
        n = len(names)
        vrs = (c_uint * n)(*(self.vr[x] for x in names))
        values = (c_double * n)()
        get, c = self.fmu.fmi2GetReal, self._c

        def read() -> tuple[float, ...]:
            get(c, vrs, n, values)
            return tuple(values)

        return read

    def writer(self, names: Sequence[str]) -> Callable[[Sequence[float]], None]:
        """A function that sets the Real variables ``names``."""
        n = len(names)
        vrs = (c_uint * n)(*(self.vr[x] for x in names))
        values = (c_double * n)()
        put, c = self.fmu.fmi2SetReal, self._c

        def write(xs: Sequence[float]) -> None:
            values[:] = xs
            put(c, vrs, n, values)

        return write

    def rate_writer(self, names: Sequence[str]) -> Callable[[Sequence[float]], None]:
        """A function that sets the first time derivatives of the inputs ``names``
        (``fmi2SetRealInputDerivatives``, order 1). Call it after setting their values: a new
        value cancels the derivative."""
        n = len(names)
        vrs = (c_uint * n)(*(self.vr[x] for x in names))
        orders = (c_int * n)(*([1] * n))
        values = (c_double * n)()
        put, c = self.fmu.fmi2SetRealInputDerivatives, self._c

        def write(xs: Sequence[float]) -> None:
            values[:] = xs
            put(c, vrs, n, orders, values)

        return write

    def output_rate_reader(self, names: Sequence[str]) -> Callable[[], tuple[float, ...]]:
        """A function that returns the first time derivatives of the outputs ``names``
        (``fmi2GetRealOutputDerivatives``, order 1)."""
        n = len(names)
        vrs = (c_uint * n)(*(self.vr[x] for x in names))
        orders = (c_int * n)(*([1] * n))
        values = (c_double * n)()
        get, c = self.fmu.fmi2GetRealOutputDerivatives, self._c

        def read() -> tuple[float, ...]:
            get(c, vrs, n, orders, values)
            return tuple(values)

        return read

    def sensitivity_reader(self, unknown: str, known: str) -> Callable[[], float]:
        """A function that returns ``d unknown / d known`` now (``fmi2GetDirectionalDerivative``
        with the seed 1)."""
        vu = (c_uint * 1)(self.vr[unknown])
        vk = (c_uint * 1)(self.vr[known])
        seed = (c_double * 1)(1.0)
        out = (c_double * 1)()
        get, c = self.fmu.fmi2GetDirectionalDerivative, self._c

        def read() -> float:
            get(c, vu, 1, vk, 1, seed, out)
            return out[0]

        return read

    # ------------------------------------------------------------------ stepping

    def step(self, t: float, h: float) -> None:
        """``fmi2DoStep(t, h)``; with ``retry_depth > 0`` a discarded step is taken again as
        two halves from the FMU state saved before it."""
        if self._state is None:
            self.fmu.fmi2DoStep(self._c, t, h, 1)
            return
        self._step_retrying(t, h, self.retry_depth)

    def _step_retrying(self, t: float, h: float, depth: int) -> None:
        self.fmu.fmi2GetFMUstate(self._c, byref(self._state))
        try:
            self.fmu.fmi2DoStep(self._c, t, h, 1)
            return
        except FMICallException as e:
            if e.status != fmi2Discard or depth == 0:
                raise
        self.fmu.fmi2SetFMUstate(self._c, self._state)
        self.retries += 1
        self._step_retrying(t, 0.5 * h, depth - 1)
        self._step_retrying(t + 0.5 * h, 0.5 * h, depth - 1)

    def messages(self, min_status: int = 0) -> list[str]:
        """The recorded log messages of at least this status."""
        return [m for s, _, m in self.log if s >= min_status]
