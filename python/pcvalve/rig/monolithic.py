"""The rig with every FMU as Model Exchange and all their states in ONE solver: scipy's
``solve_ivp`` (Radau or BDF) integrates the PC valve's 8 states, the node's, the pump's and the
bypass's together over the FMUs' Model Exchange functions (fmpy's low-level ``FMU2Model``).
There are no communication points and no coupling error: the node's pressure and the flows
into and out of it are consistent at every evaluation of the right-hand side.

The right-hand side at ``(t, y)``: every instance gets the time and its part of ``y``; the
node's pressure (the node has no direct feedthrough) goes to the pump, the valve and the
bypass, with the bypass opening of the schedule; their flows go to the node; then the
derivatives of all four. The event indicators of all four are the solver's event functions
(terminal): at a sign change the integration stops there, every instance does its event
iteration (``fmi2EnterEventMode``, ``fmi2NewDiscreteStates`` until no new discrete states are
needed, ``fmi2EnterContinuousTimeMode``), the states are read back (an impact changes them) and
the integration restarts. The schedule's kinks are breakpoints of the integration too.
"""

from __future__ import annotations

import time
from ctypes import POINTER, c_double
from dataclasses import dataclass

import numpy as np
from fmpy.fmi2 import FMU2Model
from scipy.integrate import solve_ivp

from ..fmi import set_value, unpacked
from ..paths import fmu_path, require_fmu
from ..units import P_ATM_PA
from .system import BYPASS, NODE, PUMP, VALVE, Instances, Opening, RigSetup, SteadyState


class MeInstance:
    """One Model Exchange instance of a packed FMU, with buffers for its states, derivatives
    and event indicators."""

    def __init__(self, model_identifier: str, name: str):
        directory, md = unpacked(require_fmu(fmu_path(model_identifier)))
        self.variables = {v.name: v for v in md.modelVariables}
        self.fmu = FMU2Model(
            guid=md.guid,
            unzipDirectory=directory,
            modelIdentifier=md.modelExchange.modelIdentifier,
            instanceName=name,
        )
        self.fmu.instantiate()
        self.nx = md.numberOfContinuousStates
        self.nz = md.numberOfEventIndicators
        self.x = np.zeros(self.nx)
        self.dx = np.zeros(self.nx)
        self.z = np.zeros(self.nz)
        self._x = self.x.ctypes.data_as(POINTER(c_double))
        self._dx = self.dx.ctypes.data_as(POINTER(c_double))
        self._z = self.z.ctypes.data_as(POINTER(c_double))

    def vr(self, *names: str) -> list[int]:
        return [self.variables[n].valueReference for n in names]

    def initialize(self, values: dict, tolerance: float | None = None) -> None:
        """setupExperiment, enterInitializationMode and the start values."""
        self.fmu.setupExperiment(tolerance=tolerance, startTime=0.0)
        self.fmu.enterInitializationMode()
        self.set(values)

    def set(self, values: dict) -> None:
        for name, value in values.items():
            set_value(self.fmu, self.variables[name], value)

    def event_iteration(self) -> None:
        """``fmi2NewDiscreteStates`` until no new discrete states are needed (at most 20)."""
        for _ in range(20):
            if not self.fmu.newDiscreteStates()[0]:
                return
        raise RuntimeError("event iteration does not converge")

    def states(self) -> np.ndarray:
        self.fmu.getContinuousStates(self._x, self.nx)
        return self.x.copy()

    def free(self) -> None:
        self.fmu.terminate()
        self.fmu.freeInstance()


@dataclass
class Result:
    """What a run gives: ``data[name]`` at the output times, and the solver's effort."""

    data: dict
    nfev: int
    njev: int
    events: int
    wall_s: float

    def __getitem__(self, name: str) -> np.ndarray:
        return self.data[name]


class MonolithicRig(Instances):
    """The four instances of the rig (connections as in ``rig.system``) as Model Exchange,
    initialized at the steady state of the schedule's opening at t = 0."""

    def __init__(self, setup: RigSetup, opening: Opening):
        self.opening = opening
        with SteadyState(setup) as steady:
            p0 = steady.pressure(opening.initial())
        self.pump = MeInstance(PUMP, "me.pump")
        self.node = MeInstance(NODE, "me.node")
        self.bypass = MeInstance(BYPASS, "me.bypass")
        self.valve = MeInstance(VALVE, "me.valve")
        self.parts = (self.valve, self.node, self.pump, self.bypass)
        self.pump.initialize({**setup.start_values(PUMP), "p": p0})
        self.node.initialize({**setup.start_values(NODE), "init.p": p0})
        self.bypass.initialize(
            {**setup.start_values(BYPASS), "p_u": p0, "p_d": P_ATM_PA, "opening": opening.initial()}
        )
        self.valve.initialize({**setup.start_values(VALVE), "p_u": p0, "p_d": P_ATM_PA})
        self._vr_p = self.node.vr("p")
        self._vr_node_in = self.node.vr("q_in", "q_out1", "q_out2")
        self._vr_pump_p = self.pump.vr("p")
        self._vr_pump_q = self.pump.vr("q")
        self._vr_valve_p = self.valve.vr("p_u")
        self._vr_valve_out = self.valve.vr("q_u", "q_d", "x")
        self._vr_bypass_in = self.bypass.vr("p_u", "opening")
        self._vr_bypass_q = self.bypass.vr("q")
        self._connect(0.0, initializing=True)
        for part in self.parts:
            part.fmu.exitInitializationMode()
            part.event_iteration()
            part.fmu.enterContinuousTimeMode()
        self._slices = []
        start = 0
        for part in self.parts:
            self._slices.append(slice(start, start + part.nx))
            start += part.nx
        self.n = start
        self._last: tuple | None = None

    def _connect(self, t: float, initializing: bool = False) -> tuple[float, ...]:
        """Passes the node's pressure on, and the flows back to the node; returns
        ``(p, q_u, q_d, x)``."""
        (p,) = self.node.fmu.getReal(self._vr_p)
        s = self.opening(t)[0]
        self.pump.fmu.setReal(self._vr_pump_p, [p])
        self.valve.fmu.setReal(self._vr_valve_p, [p])
        self.bypass.fmu.setReal(self._vr_bypass_in, [p, s])
        (q_pump,) = self.pump.fmu.getReal(self._vr_pump_q)
        q_u, q_d, x = self.valve.fmu.getReal(self._vr_valve_out)
        (q_bp,) = self.bypass.fmu.getReal(self._vr_bypass_q)
        self.node.fmu.setReal(self._vr_node_in, [q_pump, q_u, q_bp])
        return p, q_u, q_d, x

    def states(self) -> np.ndarray:
        return np.concatenate([part.states() for part in self.parts])

    def _at(self, t: float, y: np.ndarray) -> tuple[float, ...]:
        """Sets ``(t, y)`` into the instances and connects them (skipped if it is the last
        point set)."""
        key = (t, y.tobytes())
        if self._last is not None and self._last[0] == key:
            return self._last[1]
        for part, sl in zip(self.parts, self._slices, strict=True):
            part.fmu.setTime(t)
            part.x[:] = y[sl]
            part.fmu.setContinuousStates(part._x, part.nx)
        values = self._connect(t)
        self._last = (key, values)
        return values

    def rhs(self, t: float, y: np.ndarray) -> np.ndarray:
        self._at(t, y)
        out = np.empty(self.n)
        for part, sl in zip(self.parts, self._slices, strict=True):
            part.fmu.getDerivatives(part._dx, part.nx)
            out[sl] = part.dx
        return out

    def indicators(self, t: float, y: np.ndarray) -> np.ndarray:
        self._at(t, y)
        out = []
        for part in self.parts:
            if part.nz:
                part.fmu.getEventIndicators(part._z, part.nz)
                out.extend(part.z)
        return np.array(out)

    def outputs(self, t: float, y: np.ndarray) -> tuple[float, ...]:
        """``(p, q_u, q_d, x)`` at ``(t, y)``."""
        return self._at(t, y)

    def event(self, t: float, y: np.ndarray) -> np.ndarray:
        """The event iteration of every instance at ``(t, y)``; the states after it."""
        self._at(t, y)
        for part in self.parts:
            part.fmu.enterEventMode()
        for _ in range(20):
            again = False
            for part in self.parts:
                info = part.fmu.newDiscreteStates()
                again = again or bool(info[0])
            # The node's inputs follow the others' outputs after their discrete update.
            self._connect(t)
            if not again:
                break
        for part in self.parts:
            part.fmu.enterContinuousTimeMode()
        self._last = None
        return self.states()

    def run(
        self,
        t_end: float,
        t_out: np.ndarray,
        breakpoints: tuple = (),
        method: str = "Radau",
        rtol: float = 1e-7,
    ) -> Result:
        """Integrates to ``t_end``; outputs at ``t_out`` (s). ``atol`` is ``rtol`` times each
        state's nominal (``fmi2GetNominalsOfContinuousStates``), as an FMI importer does."""
        nominals = []
        for part in self.parts:
            n = np.zeros(part.nx)
            part.fmu.getNominalsOfContinuousStates(n.ctypes.data_as(POINTER(c_double)), part.nx)
            nominals.append(n)
        atol = rtol * np.concatenate(nominals)
        n_z = len(self.indicators(0.0, self.states()))

        def event_function(i: int):
            def g(t, y):
                return self.indicators(t, y)[i]

            g.terminal = True
            return g

        events = [event_function(i) for i in range(n_z)]
        t, y = 0.0, self.states()
        stops = sorted({b for b in breakpoints if 0.0 < b < t_end} | {t_end})
        rows = []
        nfev = njev = n_events = 0
        wall = time.perf_counter()
        for stop in stops:
            while t < stop:
                # solve_ivp takes an indicator that starts at zero (the pump's port angle at
                # 0) for a crossing at once; such indicators sit out the first microsecond,
                # in which they cannot reach zero again.
                z_start = self.indicators(t, y)
                zero = z_start == 0.0
                end = min(stop, t + 1e-6) if zero.any() else stop
                sol = solve_ivp(
                    self.rhs,
                    (t, end),
                    y,
                    method=method,
                    rtol=rtol,
                    atol=atol,
                    events=[g for g, z in zip(events, zero, strict=True) if not z],
                    dense_output=True,
                )
                if sol.status < 0:
                    raise RuntimeError(f"solve_ivp failed at t = {sol.t[-1]} s: {sol.message}")
                nfev += sol.nfev
                njev += sol.njev
                t_stop = sol.t[-1]
                kept = [i for i, z in enumerate(zero) if not z]
                fired = np.zeros(n_z, dtype=bool)
                for i, te in zip(kept, sol.t_events, strict=True):
                    fired[i] = len(te) > 0
                inside = (t_out >= t) & (t_out <= t_stop)
                # Outputs before the event iteration: time may not go back behind an event.
                for tt in t_out[inside]:
                    rows.append((tt, *self.outputs(tt, sol.sol(tt))))
                t_out = t_out[~inside]
                if sol.status == 1:
                    if t_stop <= t:
                        raise RuntimeError(f"an event at t = {t} s fires again at once")
                    n_events += 1
                    # The solver's root may lie a hair before the crossing; the FMU sees an
                    # event only where the sign has changed, so step on until it has.
                    t_stop, y_stop = self._past_the_crossing(sol, t_stop, fired, z_start)
                    y = self.event(t_stop, y_stop)
                else:
                    y = sol.y[:, -1]
                t = t_stop
        wall = time.perf_counter() - wall
        rows = np.array(rows)
        data = {name: rows[:, i] for i, name in enumerate(("t", "p", "q_u", "q_d", "x"))}
        return Result(data=data, nfev=nfev, njev=njev, events=n_events, wall_s=wall)

    def _past_the_crossing(self, sol, t_e: float, fired: np.ndarray, z_start: np.ndarray):
        """The first point at or after the located root ``t_e`` where every indicator that
        fired has left the sign it had at the segment's start (on the solver's dense output,
        stepping by 1e-14 s and doubling)."""
        dt = 1e-14
        t = t_e
        for _ in range(60):
            y = sol.sol(t)
            z = self.indicators(t, y)
            if np.all((z[fired] > 0.0) != (z_start[fired] > 0.0)):
                return t, y
            t = t_e + dt
            dt *= 2.0
        raise RuntimeError(f"the event at t = {t_e} s does not change the indicators' sign")

    @property
    def slaves(self) -> tuple:
        return tuple(self.parts)
