"""A thin wrapper around fmpy's FMI 2.0 Co-Simulation API for the `PCFlowControlValve` FMU.

One `ValveFMU` holds one FMU instance for its whole life and re-initializes it for every run
with `fmi2Reset`, which returns every variable to its start value. A run is

    fmu.start(params={...}, inputs={"p_u": ..., "h_c": ...}, t0_s=0.0)   # init.steady applies
    fmu.set_inputs({"p_u": ...}, rates={"p_u": dp_dt})                   # optional
    fmu.step(h_s)                                                        # any number of times
    fmu.get(("q_d", "x"))

`step` keeps the master's side of FMI 2.0 honest: when the FMU answers `fmi2Discard` (its
integrator gave up, and the FMU promises its state is as before the step) the step is retried
from a saved FMU state as two halves, recursively. Each retry is counted (`retries`) and the
FMU's message kept (`messages`) so that the report can say how often it happened.
"""

import collections
import ctypes
import hashlib
import os
import shutil
from pathlib import Path

from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)
import fmpy

#: The repository root (the parent of `demo/`).
REPO_ROOT = Path(__file__).resolve().parent.parent
#: Where `cargo run --release -p fmu-pack` writes the FMU.
DEFAULT_FMU = REPO_ROOT / "target" / "fmu" / "PCFlowControlValve.fmu"
#: fmi2Status codes.
_STATUS_LABELS = ("ok", "warning", "discard", "error", "fatal", "pending")
_DISCARD = 2


def default_fmu_path():
    """The FMU to drive: `$FMU_PATH` (set by the Makefile) or `target/fmu/...fmu`."""
    env = os.environ.get("FMU_PATH")
    return Path(env) if env else DEFAULT_FMU


def file_sha256(path):
    """SHA-256 hex digest of a file."""
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


class StepFailure(RuntimeError):
    """A communication step failed even after splitting it down to the smallest allowed size."""


class ValveFMU:
    """One instance of the valve FMU, re-initialized for each run.

    `path`: the `.fmu` file. `min_step_s`: the shortest sub-step a discarded step is split into
    before giving up.
    """

    def __init__(self, path=None, min_step_s=1e-8, instance_name="demo"):
        self.path = Path(path) if path else default_fmu_path()
        if not self.path.is_file():
            raise FileNotFoundError(
                f"{self.path} does not exist: pack it with `cargo run --release -p fmu-pack` "
                "(or point FMU_PATH at it)"
            )
        self.sha256 = file_sha256(self.path)
        self.model_description = read_model_description(str(self.path))
        self.variables = {v.name: v for v in self.model_description.modelVariables}
        self.min_step_s = min_step_s
        self.messages = collections.deque(maxlen=50)
        self.message_counts = collections.Counter()
        self.retries = 0
        #: `(time s, p_u Pa, contact)` just before each discarded step, and the reasons given.
        self.discards = []
        self.discard_reasons = collections.Counter()
        self.steps = 0
        self.time_s = None
        self._readers = {}
        self._inputs = {}
        self._rates = {}
        self._inputs_time_s = 0.0
        self._unzip_dir = extract(str(self.path))
        self._callbacks = self._make_callbacks()
        self._slave = FMU2Slave(
            guid=self.model_description.guid,
            unzipDirectory=self._unzip_dir,
            modelIdentifier=self.model_description.coSimulation.modelIdentifier,
            instanceName=instance_name,
        )
        self._slave.instantiate(callbacks=self._callbacks)
        self._fresh = True

    # ---------------------------------------------------------------- lifetime

    def close(self):
        """Frees the instance, unloads the library and removes the extracted files."""
        if self._slave is not None:
            self._slave.freeInstance()
            self._slave = None
            shutil.rmtree(self._unzip_dir, ignore_errors=True)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def _make_callbacks(self):
        """FMI callbacks whose logger keeps the FMU's messages instead of printing them."""

        def logger(_env, _instance, status, category, message):
            label = _STATUS_LABELS[status] if 0 <= status < len(_STATUS_LABELS) else "?"
            self.message_counts[label] += 1
            text = message.decode("utf-8", "replace") if message else ""
            self.messages.append(f"[{label}] {category.decode() if category else ''}: {text}")

        callbacks = fmi2CallbackFunctions()
        callbacks.logger = fmi2CallbackLoggerTYPE(logger)
        callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(fmpy.calloc)
        callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(fmpy.free)
        # The FMI logger is variadic; fmpy's native proxy formats the message for Python.
        from fmpy.logging import addLoggerProxy

        addLoggerProxy(ctypes.byref(callbacks))
        return callbacks

    # ---------------------------------------------------------------- values

    def start_value(self, name):
        """The start (default) value of a variable from modelDescription.xml, as float/bool/int."""
        v = self.variables[name]
        if v.type == "Boolean":
            return str(v.start).lower() in ("true", "1")
        if v.type == "Integer":
            return int(v.start)
        return float(v.start)

    def _set(self, name, value):
        v = self.variables[name]
        if v.type == "Real":
            self._slave.setReal([v.valueReference], [float(value)])
        elif v.type == "Boolean":
            self._slave.setBoolean([v.valueReference], [bool(value)])
        elif v.type == "Integer":
            self._slave.setInteger([v.valueReference], [int(value)])
        else:
            raise TypeError(f"{name}: type {v.type} is not supported")

    def get(self, names):
        """Current values of `names` (a tuple of variable names), as a tuple of floats."""
        names = tuple(names)
        reader = self._readers.get(names)
        if reader is None:
            reader = self._make_reader(names)
            self._readers[names] = reader
        return reader()

    def _make_reader(self, names):
        """A function that reads `names` with one FMI call per variable type."""
        groups = collections.defaultdict(list)
        for i, n in enumerate(names):
            v = self.variables[n]
            groups[v.type].append((i, v.valueReference))
        getters = {
            "Real": self._slave.getReal,
            "Integer": self._slave.getInteger,
            "Boolean": self._slave.getBoolean,
        }
        plan = [(getters[t], [i for i, _ in g], [r for _, r in g]) for t, g in groups.items()]

        def read():
            out = [0.0] * len(names)
            for getter, idx, vrs in plan:
                for i, value in zip(idx, getter(vrs)):
                    out[i] = float(value)
            return tuple(out)

        return read

    # ---------------------------------------------------------------- runs

    def start(self, params=None, inputs=None, t0_s=0.0, tolerance=None):
        """Resets the instance, sets `params` and `inputs` (names to SI values) and initializes
        it at `t0_s`. `tolerance`, if given, is passed to `fmi2SetupExperiment` (the FMU then
        uses it as `solver.rtol`). With `init.steady` (the default) the valve is then in the
        steady state for these inputs."""
        if not self._fresh:
            self._slave.reset()
        self._fresh = False
        self._slave.setupExperiment(tolerance=tolerance, startTime=t0_s)
        for name, value in (params or {}).items():
            self._set(name, value)
        self._inputs = dict(inputs or {})
        self._rates = {}
        self._inputs_time_s = t0_s
        for name, value in self._inputs.items():
            self._set(name, value)
        self._slave.enterInitializationMode()
        self._slave.exitInitializationMode()
        self.time_s = t0_s

    def set_inputs(self, values, rates=None):
        """Sets inputs at the current time: `values` (SI) and, optionally, their first time
        derivatives `rates` (per s), which the FMU follows within the next steps
        (`canInterpolateInputs`). An input set without a rate is held constant."""
        dt = self.time_s - self._inputs_time_s
        for name, rate in self._rates.items():
            self._inputs[name] += rate * dt
        for name, value in values.items():
            self._inputs[name] = value
            self._rates[name] = 0.0
        for name, rate in (rates or {}).items():
            self._rates[name] = rate
        self._inputs_time_s = self.time_s

    def _apply_inputs(self):
        """Sets the inputs' values (and rates) on the FMU for the current time."""
        dt = self.time_s - self._inputs_time_s
        for name, rate in self._rates.items():
            self._set(name, self._inputs[name] + rate * dt)
            if rate != 0.0:
                vr = self.variables[name].valueReference
                self._slave.setRealInputDerivatives([vr], [1], [rate])

    def step(self, h_s):
        """Advances by `h_s` seconds; a discarded step is retried as two halves (see module doc)."""
        self._step(h_s)

    def _step(self, h_s):
        self._apply_inputs()
        state = self._slave.getFMUstate()
        try:
            self._slave.doStep(currentCommunicationPoint=self.time_s, communicationStepSize=h_s)
        except FMICallException as e:
            if e.status != _DISCARD:
                raise
            if h_s / 2 < self.min_step_s:
                raise StepFailure(
                    f"step at t = {self.time_s} s discarded down to h = {h_s} s; "
                    f"last FMU message: {self.messages[-1] if self.messages else '-'}"
                ) from e
            self.retries += 1
            self._slave.setFMUstate(state)
            self._note_discard()
            self._step(h_s / 2)
            self._step(h_s / 2)
            return
        finally:
            self._slave.freeFMUstate(state)
        self.steps += 1
        self.time_s += h_s

    def _note_discard(self):
        """Records where a step was discarded (after the state is restored) and why."""
        p_u, contact = self.get(("p_u", "contact"))
        self.discards.append((self.time_s, p_u, int(contact)))
        last = self.messages[-1] if self.messages else ""
        reason = last.split("integrator failed:")[-1].split("(t =")[0].strip(" ;")
        self.discard_reasons[reason or last] += 1

    def run(self, t_end_s, h_s, names, on_step=None):
        """Steps with `h_s` up to `t_end_s` and records `names` after every step (and at the
        start). `on_step(fmu)` is called before each step (to set inputs). Returns
        `(times_s, rows)`."""
        times, rows = [self.time_s], [self.get(names)]
        n = int(round((t_end_s - self.time_s) / h_s))
        t0 = self.time_s
        for k in range(n):
            if on_step is not None:
                on_step(self)
            self.step(h_s)
            self.time_s = t0 + (k + 1) * h_s  # no drift from repeated additions
            times.append(self.time_s)
            rows.append(self.get(names))
        return times, rows
