"""The same rig in libcosim (``libcosimpy``), a real co-simulation engine, for comparison with
``rig.master``.

libcosim's fixed-step algorithm is a Jacobi zero-order hold: all slaves step with the values
of the last communication point; after the step the outputs are read and passed to the
connected inputs before the next step. That is the master's ``zoh-lc`` scheme. libcosim passes
NULL as resource location and component environment and treats fmi2Discard as a failure (the
FMUs must not discard a step here; a failed step ends the run with an error).

The bypass opening is set before every step by an override manipulator, from the same
schedule as the fmpy master (a schedule of time only: libcosim's run cannot read the pressure
the way ``rig.system.Operator`` does).
"""

from __future__ import annotations

import time

import numpy as np
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimManipulator import CosimManipulator
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimSlave import CosimLocalSlave

from ..fmi import Instance
from ..paths import fmu_path
from ..units import P_ATM_PA
from .system import BYPASS, NODE, PUMP, VALVE, Opening, Rig, RigSetup, SteadyState

#: libcosim counts time in nanoseconds.
NS = 1_000_000_000

#: What is recorded after every step, by slave: variable names.
RECORDED = {
    NODE: ("p", "vol_stored"),
    PUMP: ("q", "vol"),
    VALVE: ("q_u", "q_d", "x", "vol_u", "vol_d", "vol_stored"),
    BYPASS: ("q", "vol"),
}
#: The column of the run's table that each variable of `RECORDED` fills, in the same order.
COLUMNS = {
    NODE: ("p", "vol_node"),
    PUMP: ("q_pump", "vol_pump"),
    VALVE: ("q_u", "q_d", "x", "vol_u", "vol_d", "vol_valve_stored"),
    BYPASS: ("q_bp", "vol_bp"),
}


def _value_references(model_identifier: str) -> dict[str, int]:
    probe = Instance.packed(model_identifier, "cosim.vr")
    try:
        return dict(probe.vr)
    finally:
        probe.free()


def run_libcosim(
    setup: RigSetup, h: float, t_end: float, opening: Opening
) -> dict[str, np.ndarray]:
    """Runs the rig in libcosim with communication step ``h`` (s) from the steady state at
    ``opening.initial()``; returns the recorded signals at every communication point, named as
    in ``rig.master.COLUMNS`` (``t``, ``p``, ``q_d``, ...), and ``wall_s``."""
    log_output_level(CosimLogLevel.WARNING)
    with SteadyState(setup) as steady:
        p0 = steady.pressure(opening.initial())
    step_ns = round(h * NS)
    if abs(step_ns / NS - h) > 1e-15:
        raise ValueError(f"h = {h} s is not a whole number of nanoseconds")
    execution = CosimExecution.from_step_size(step_size=step_ns)
    index, vr = {}, {}
    for ident, name in ((PUMP, "pump"), (NODE, "node"), (BYPASS, "bypass"), (VALVE, "valve")):
        slave = CosimLocalSlave(fmu_path=str(fmu_path(ident)), instance_name=name)
        index[ident] = execution.add_local_slave(local_slave=slave)
        if index[ident] < 0:
            raise RuntimeError(f"libcosim refused {ident}")
        vr[ident] = _value_references(ident)

    def initial(ident: str, values: dict) -> None:
        for name, value in values.items():
            if isinstance(value, bool):
                ok = execution.boolean_initial_value(index[ident], vr[ident][name], value)
            else:
                ok = execution.real_initial_value(index[ident], vr[ident][name], float(value))
            if not ok:
                raise RuntimeError(f"libcosim: initial value {ident}.{name} = {value} refused")

    initial(PUMP, {**setup.start_values(PUMP), "p": p0})
    initial(NODE, {**setup.start_values(NODE), "init.p": p0})
    initial(
        BYPASS,
        {**setup.start_values(BYPASS), "p_u": p0, "p_d": P_ATM_PA, "opening": opening.initial()},
    )
    initial(VALVE, {**setup.start_values(VALVE), "p_u": p0, "p_d": P_ATM_PA})

    def connect(src: str, out: str, dst: str, inp: str) -> None:
        # libcosimpy returns the C status here: 0 on success.
        if (
            execution.connect_real_variables(index[src], vr[src][out], index[dst], vr[dst][inp])
            != 0
        ):
            raise RuntimeError(f"libcosim: cannot connect {src}.{out} -> {dst}.{inp}")

    connect(NODE, "p", PUMP, "p")
    connect(NODE, "p", VALVE, "p_u")
    connect(NODE, "p", BYPASS, "p_u")
    connect(PUMP, "q", NODE, "q_in")
    connect(VALVE, "q_u", NODE, "q_out1")
    connect(BYPASS, "q", NODE, "q_out2")

    manipulator = CosimManipulator.create_override()
    if not execution.add_manipulator(manipulator=manipulator):
        raise RuntimeError("libcosim: cannot add the override manipulator")
    last = CosimObserver.create_last_value()
    if not execution.add_observer(observer=last):
        raise RuntimeError("libcosim: cannot add the observer")

    refs = {ident: [vr[ident][n] for n in names] for ident, names in RECORDED.items()}
    rows = []

    def sample(t: float) -> None:
        values = {ident: last.last_real_values(index[ident], refs[ident]) for ident in RECORDED}
        rows.append((t, values))

    n_steps = int(round(t_end / h))
    wall = time.perf_counter()
    for k in range(n_steps):
        t = k * h
        s, _ = opening(t)
        if not manipulator.slave_real_values(index[BYPASS], [vr[BYPASS]["opening"]], [s]):
            raise RuntimeError("libcosim: override of the bypass opening refused")
        if not execution.step():
            raise RuntimeError(f"libcosim step {k} (t = {t} s) failed: {execution.status()}")
        if k == 0:
            # The observer has values only after the first step; the start is the steady state.
            rows.append((0.0, None))
        sample((k + 1) * h)
    wall = time.perf_counter() - wall
    out = _columns(rows[1:])
    start = _start_row(setup, p0, opening.initial())
    data = {name: np.concatenate([[start[name]], col]) for name, col in out.items()}
    # As the master records it: the opening of the step from each communication point.
    data["opening"] = np.array([opening(t)[0] for t in data["t"]])
    data["wall_s"] = np.array(wall)
    return data


def _columns(rows) -> dict[str, np.ndarray]:
    out = {"t": np.array([r[0] for r in rows])}
    for ident, names in COLUMNS.items():
        values = np.array([r[1][ident] for r in rows])
        out.update({name: values[:, i] for i, name in enumerate(names)})
    return out


def _start_row(setup: RigSetup, p0: float, s0: float) -> dict[str, float]:
    """The values at t = 0 (the steady state the run starts from), from fresh instances."""
    with Rig(setup, s0, tag="cosim.start") as rig:
        q_pump, vol_pump = rig.pump.get("q", "vol")
        q_u, q_d, x, vol_u, vol_d, vol_vs = rig.valve.get(
            "q_u", "q_d", "x", "vol_u", "vol_d", "vol_stored"
        )
        q_bp, vol_bp = rig.bypass.get("q", "vol")
        p, vol_node = rig.node.get("p", "vol_stored")
    return {
        "t": 0.0,
        "p": p,
        "vol_node": vol_node,
        "q_pump": q_pump,
        "vol_pump": vol_pump,
        "q_u": q_u,
        "q_d": q_d,
        "x": x,
        "vol_u": vol_u,
        "vol_d": vol_d,
        "vol_valve_stored": vol_vs,
        "q_bp": q_bp,
        "vol_bp": vol_bp,
    }
