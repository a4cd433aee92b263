"""The rig's SSP file run by two SSP engines, and the same system in the project's fmpy master
for comparison.

- fmpy (`fmpy.ssp.simulation.simulate_ssp`): Jacobi with a fixed step: every FMU steps with the
  inputs of the last exchange, then the outputs are passed on. It reads no parameter binding of
  the SSD and takes one parameter set as an argument (`bound_parameter_set` gathers the SSD's
  bound `.ssv` files into one); its connectors start at 0, so in the first step every connected
  input is 0 (the node keeps its pressure; the valves see 0 Pa at both ports and the bypass is
  closed). Its result row at `time` holds the values after the step from `time`.
- libcosim (`libcosimpy`, `CosimExecution.from_ssp_file`): the same Jacobi zero-order hold
  (libcosim's fixed-step algorithm), the SSD's component bindings applied, connected inputs set
  from the outputs during initialization.
- The fmpy master (`rig.master.Master`, scheme `zoh-lc`): the same scheme with the schedule as
  an `Opening` that interpolates the same table.

Each run returns the signals named as `rig.master.COLUMNS` (`t`, `p`, `q_u`, `q_d`, `q_bp`,
`q_pump`, `x` and the volumes), at the communication points after the start.
"""

from __future__ import annotations

import time
import zipfile
from pathlib import Path
from xml.etree import ElementTree as ET

import numpy as np
from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import Parameter, ParameterSet
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver

from ..rig.master import Master, Trace
from ..rig.system import Opening
from . import writer as w
from .rig import Configuration, read_parameter_set

#: libcosim counts time in nanoseconds.
NS = 1_000_000_000

#: Signals of a run: name -> (component, connector).
SIGNALS = {
    "p": ("node", "p"),
    "q_pump": ("pump", "q"),
    "q_u": ("valve", "q_u"),
    "q_d": ("valve", "q_d"),
    "q_bp": ("bypass", "q"),
    "x": ("valve", "x"),
    "opening": ("bypass", "opening"),
    "vol_pump": ("pump", "vol"),
    "vol_u": ("valve", "vol_u"),
    "vol_d": ("valve", "vol_d"),
    "vol_valve_stored": ("valve", "vol_stored"),
    "vol_bp": ("bypass", "vol"),
    "vol_node": ("node", "vol_stored"),
}


def bound_parameter_set(ssp: Path) -> dict[str, float | int | bool]:
    """The values of every `.ssv` the SSD binds, by `component.variable` (component bindings
    prefixed with the component's name)."""
    ns = {"ssd": w.NS["ssd"]}
    with zipfile.ZipFile(ssp) as z:
        root = ET.fromstring(z.read(w.SSD_NAME))
    out: dict[str, float | int | bool] = {}
    for binding_parent in root.iter():
        bindings = binding_parent.find("ssd:ParameterBindings", ns)
        if bindings is None:
            continue
        prefix = binding_parent.get("name") if binding_parent.tag.endswith("Component") else ""
        for b in bindings.iterfind("ssd:ParameterBinding", ns):
            file = Path(b.get("source")).name
            for name, value in read_parameter_set(ssp, file).items():
                out[f"{prefix}.{name}" if prefix else name] = value
    return out


def _fmpy_set(values: dict) -> ParameterSet:
    ps = ParameterSet(name="run")
    for name, value in values.items():
        kind = "Real"
        if isinstance(value, bool):
            kind = "Boolean"
        elif isinstance(value, int):
            kind = "Integer"
        ps.parameters.append(Parameter(name=name, type=kind, value=value))
    return ps


def run_fmpy(ssp: Path, t_end: float, h: float, config_file=None, signals=SIGNALS) -> dict:
    """fmpy's SSP runner from 0 to `t_end` at step `h` with the SSD's bound values, or with
    the configuration `resources/<config_file>` instead; `signals` (as `SIGNALS`: name ->
    component, connector) at `h, 2h, ...`."""
    values = read_parameter_set(ssp, config_file) if config_file else bound_parameter_set(ssp)
    wall = time.perf_counter()
    r = simulate_ssp(str(ssp), stop_time=t_end, step_size=h, parameter_set=_fmpy_set(values))
    wall = time.perf_counter() - wall
    n = int(round(t_end / h))
    data = {name: np.asarray(r[f"{c}.{k}"][:n], dtype=float) for name, (c, k) in signals.items()}
    data["t"] = (np.arange(n) + 1) * h
    data["wall_s"] = np.array(wall)
    return data


def run_libcosim(ssp: Path, t_end: float, h: float, config_file=None, signals=SIGNALS) -> dict:
    """libcosim's SSP loader on the archive, fixed step `h` to `t_end`, with the SSD's bound
    values, or with the configuration `resources/<config_file>` set as initial values on top;
    `signals` (name -> component, variable) after every step."""
    log_output_level(CosimLogLevel.WARNING)
    step_ns = round(h * NS)
    if abs(step_ns / NS - h) > 1e-15:
        raise ValueError(f"h = {h} s is not a whole number of nanoseconds")
    execution = CosimExecution.from_ssp_file(str(ssp), step_size=step_ns)
    index = {s.name.decode(): s.index for s in execution.slave_infos()}
    refs = {
        name: {v.name.decode(): v.reference for v in execution.slave_variables(i)}
        for name, i in index.items()
    }
    if config_file:
        set_initial_values(execution, index, refs, read_parameter_set(ssp, config_file))
    recorder = Recorder(execution, index, refs, signals)
    n = int(round(t_end / h))
    wall = time.perf_counter()
    for k in range(n):
        if not execution.step():
            raise RuntimeError(f"libcosim step {k} (t = {k * h} s) failed: {execution.status()}")
        recorder.record()
    wall = time.perf_counter() - wall
    rows = recorder.arrays()
    rows["t"] = (np.arange(n) + 1) * h
    rows["wall_s"] = np.array(wall)
    return rows


def set_initial_values(execution: CosimExecution, index: dict, refs: dict, values: dict) -> None:
    """Sets `values` (by `component.variable`) as libcosim initial values; `index` the slaves'
    indices and `refs` their value references by name, each by component name."""
    for full, value in values.items():
        comp, _, var = full.partition(".")
        ref = refs[comp][var]
        if isinstance(value, bool):
            ok = execution.boolean_initial_value(index[comp], ref, value)
        elif isinstance(value, int):
            ok = execution.integer_initial_value(index[comp], ref, value)
        else:
            ok = execution.real_initial_value(index[comp], ref, float(value))
        if not ok:
            raise RuntimeError(f"libcosim refused the initial value {full} = {value}")


class Recorder:
    """The Real `signals` (name -> component, variable) of a libcosim execution through a
    last-value observer: `record()` after each step appends the current values."""

    def __init__(self, execution: CosimExecution, index: dict, refs: dict, signals: dict):
        self.observer = CosimObserver.create_last_value()
        if not execution.add_observer(observer=self.observer):
            raise RuntimeError("libcosim: cannot add the observer")
        self.index = index
        self.by_comp: dict[str, list[tuple[str, int]]] = {}
        for name, (comp, var) in signals.items():
            self.by_comp.setdefault(comp, []).append((name, refs[comp][var]))
        self.rows: dict[str, list[float]] = {name: [] for name in signals}

    def record(self) -> None:
        for comp, pairs in self.by_comp.items():
            got = self.observer.last_real_values(self.index[comp], [r for _, r in pairs])
            for (name, _), v in zip(pairs, got, strict=True):
                self.rows[name].append(v)

    def arrays(self) -> dict[str, np.ndarray]:
        return {name: np.array(v) for name, v in self.rows.items()}


def schedule(values: dict) -> Opening:
    """The bypass schedule of a parameter set (`schedule.n`, `schedule.t_i`, `schedule.y_i`)
    as an `Opening` for the fmpy master (numpy's interpolation of the same table)."""
    n = int(values["schedule.n"])
    ts = np.array([values[f"schedule.t_{i}"] for i in range(1, n + 1)])
    ys = np.array([values[f"schedule.y_{i}"] for i in range(1, n + 1)])
    return Opening(lambda t: float(np.interp(t, ts, ys)))


def run_master(values: dict, config: Configuration, t_end: float, h: float) -> Trace:
    """The project's fmpy master, `zoh-lc` at step `h`, with the valve of `config` on the
    schedule of the parameter set `values`."""
    trace = Master(config.setup(), "zoh-lc", h).run(t_end, schedule(values))
    if not trace.ok:
        raise RuntimeError(f"the fmpy master failed: {trace.failure}")
    return trace
