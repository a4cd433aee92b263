"""The paper's test rig (Section 4.1, Fig. 7) as four FMU instances, its steady states and the
bypass sweep of the experiment.

Connections (all pressures absolute; the tank is the atmosphere ``P_ATM_PA``)::

    PistonPump.q ------------> Accumulator.q_in          Accumulator.p --> PistonPump.p
    PCFlowControlValve.q_u --> Accumulator.q_out1        Accumulator.p --> PCFlowControlValve.p_u
    NeedleValve.q -----------> Accumulator.q_out2        Accumulator.p --> NeedleValve.p_u
    PCFlowControlValve.p_d = NeedleValve.p_d = P_ATM_PA     NeedleValve.opening: the sweep

The node (``Accumulator``) is the only FMU whose output does not depend directly on its inputs,
so every communication point can be made consistent: node pressure first, then the flows at
that pressure.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from ..fmi import Instance
from ..units import M3S_PER_LPM, P_ATM_PA, PA_PER_MPA

#: Model identifiers of the rig's FMUs.
PUMP, NODE, BYPASS, VALVE = "PistonPump", "Accumulator", "NeedleValve", "PCFlowControlValve"


@dataclass(frozen=True)
class RigSetup:
    """What a rig run is made of: parameters beyond the FMUs' defaults."""

    #: Coulomb friction of the PC valve's spool, ``pc.F_c``, N (the paper's hysteresis).
    f_c: float = 0.0
    #: Metering needle opening ``h_c`` of the PC valve, m; ``None``: the FMU's default (the
    #: opening for 15 L/min at 2 MPa).
    h_c: float | None = None
    #: Extra start values (parameters) of each FMU, by model identifier.
    params: dict = field(default_factory=dict)
    #: Tolerance passed to fmi2SetupExperiment of the FMUs that integrate (valve, node).
    tolerance: float | None = None
    #: How often a discarded step of the PC valve may be halved (see ``pcvalve.fmi.Instance``).
    valve_retry_depth: int = 10

    def start_values(self, model_identifier: str) -> dict:
        values = dict(self.params.get(model_identifier, {}))
        if model_identifier == VALVE:
            values["pc.F_c"] = self.f_c
            if self.h_c is not None:
                values["h_c"] = self.h_c
        return values


class Instances:
    """A set of FMU instances (``slaves``, each with ``free()``) freed together, also as a
    context manager: the rigs of every master share it."""

    slaves: tuple = ()

    def free(self) -> None:
        for s in self.slaves:
            s.free()

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.free()


class Rig(Instances):
    """The four instances, initialized at the steady state of a given bypass opening."""

    def __init__(self, setup: RigSetup, opening: float, tag: str = "rig"):
        self.setup = setup
        self.pump = Instance.packed(PUMP, f"{tag}.pump")
        self.node = Instance.packed(NODE, f"{tag}.node")
        self.bypass = Instance.packed(BYPASS, f"{tag}.bypass")
        self.valve = Instance.packed(VALVE, f"{tag}.valve", retry_depth=setup.valve_retry_depth)
        self.slaves = (self.pump, self.node, self.bypass, self.valve)
        with SteadyState(setup) as steady:
            p0 = steady.pressure(opening)
        #: Node pressure at the start: the steady state of the opening at the start, Pa.
        self.p0 = p0
        tol = setup.tolerance
        self.pump.initialize({**setup.start_values(PUMP), "p": p0})
        self.node.initialize({**setup.start_values(NODE), "init.p": p0}, tolerance=tol)
        self.bypass.initialize(
            {**setup.start_values(BYPASS), "p_u": p0, "p_d": P_ATM_PA, "opening": opening}
        )
        self.valve.initialize(
            {**setup.start_values(VALVE), "p_u": p0, "p_d": P_ATM_PA}, tolerance=tol
        )
        # The node starts with the flows of the others at its pressure (consistent at t = 0).
        (q_pump,) = self.pump.get("q")
        (q_u,) = self.valve.get("q_u")
        (q_bp,) = self.bypass.get("q")
        self.node.set({"q_in": q_pump, "q_out1": q_u, "q_out2": q_bp})
        for s in self.slaves:
            s.exit_initialization()


class SteadyState:
    """Steady states of the rig from the FMUs themselves, through probe instances in
    initialization mode (where the PC valve reports its steady state for the inputs set so
    far, ``init.steady``).

    At a steady node pressure ``p`` the pump's mean delivery (over a revolution) is taken by the
    valve and the bypass: ``q_pump(p) = q_valve(p) + opening * q_bypass(p, 1)``.
    """

    def __init__(self, setup: RigSetup):
        self.pump = Instance.packed(PUMP, "steady.pump")
        self.valve = Instance.packed(VALVE, "steady.valve")
        self.bypass = Instance.packed(BYPASS, "steady.bypass")
        self.pump.initialize(setup.start_values(PUMP))
        self.valve.initialize({**setup.start_values(VALVE), "p_d": P_ATM_PA})
        self.bypass.initialize({**setup.start_values(BYPASS), "p_d": P_ATM_PA, "opening": 1.0})
        v_disp, n = self.pump.get("V_disp", "n")
        #: Mean displacement flow of the pump, m3/s.
        self.q_disp = v_disp * n / (2.0 * math.pi)

    def close(self) -> None:
        for s in (self.pump, self.valve, self.bypass):
            s.free()

    def __enter__(self) -> SteadyState:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def pump_mean_flow(self, p: float) -> float:
        """Mean delivered flow at delivery pressure ``p``, m3/s."""
        self.pump.set({"p": p})
        q_leak, q_relief = self.pump.get("q_leak", "q_relief")
        return self.q_disp - q_leak - q_relief

    def valve_flow(self, p: float) -> float:
        """Steady inlet flow of the PC valve at inlet pressure ``p``, m3/s."""
        self.valve.set({"p_u": p})
        return self.valve.get("q_u")[0]

    def bypass_flow(self, p: float, opening: float = 1.0) -> float:
        """Bypass flow at inlet pressure ``p`` and ``opening``, m3/s."""
        self.bypass.set({"p_u": p, "opening": opening})
        return self.bypass.get("q")[0]

    def opening_for(self, p: float) -> float:
        """The bypass opening at which the rig's steady node pressure is ``p``."""
        excess = self.pump_mean_flow(p) - self.valve_flow(p)
        return excess / self.bypass_flow(p, 1.0)

    def pressure(self, opening: float) -> float:
        """The steady node pressure at a bypass opening, by bisection on the flow balance
        (which falls with the pressure), to 1 Pa."""

        def excess(p: float) -> float:
            return self.pump_mean_flow(p) - self.valve_flow(p) - self.bypass_flow(p, opening)

        lo, hi = P_ATM_PA + 1.0, 30 * PA_PER_MPA
        if excess(hi) > 0:
            raise ValueError(
                f"opening {opening}: the rig does not settle below {hi / PA_PER_MPA} MPa"
            )
        while hi - lo > 1.0:
            mid = 0.5 * (lo + hi)
            if excess(mid) > 0:
                lo = mid
            else:
                hi = mid
        return 0.5 * (lo + hi)


@dataclass(frozen=True)
class Sweep:
    """The experiment: the bypass closed slowly until the inlet pressure reaches ``p_peak``
    (gauge), held, and opened again, with holds at the fully open start and end.

    As in the paper's rig, an operator sets the inlet pressure with the needle valve: the
    target pressure rises and falls linearly in time between the fully open pressure and the
    peak (so the range is passed at an even pace; an opening ramp would spend most of the time
    at low pressure, as the pressure goes with the inverse square of the opening). The
    operator (``Operator``) opens the needle to the steady opening for the target and corrects
    it slowly for the pressure actually read, so that the peak is reached also when the
    valve's flow differs from its steady state (friction).
    """

    #: Peak inlet pressure, gauge, Pa.
    p_peak_gauge: float = 14 * PA_PER_MPA
    #: Hold fully open at the start, s.
    t_settle: float = 1.0
    #: Closing (and opening) ramp, s. Slow against the node, whose time constant with the gas
    #: charged is 0.5 to 2 s.
    t_ramp: float = 25.0
    #: Hold at the peak, s.
    t_hold: float = 5.0
    #: Hold fully open at the end, s.
    t_end_hold: float = 1.0
    #: Integral time of the operator's correction, s.
    t_operator: float = 5.0
    #: Largest correction of the operator, as ``|ln(opening / feedforward)|``.
    z_max: float = 0.3

    @property
    def duration(self) -> float:
        return self.t_settle + 2 * self.t_ramp + self.t_hold + self.t_end_hold

    @property
    def rising_until(self) -> float:
        """End of the rising phase, s."""
        return self.t_settle + self.t_ramp

    @property
    def falling_from(self) -> float:
        """Start of the falling phase, s."""
        return self.rising_until + self.t_hold

    def operator(self, setup: RigSetup) -> Operator:
        """A fresh operator for one run of ``setup`` (the feedforward from its steady states)."""
        p_peak = P_ATM_PA + self.p_peak_gauge
        with SteadyState(setup) as steady:
            p_open = steady.pressure(1.0)
            # The steady opening on a grid of pressures (it falls with the pressure).
            grid = np.linspace(p_open, p_peak, 60)
            s_grid = np.array([steady.opening_for(p) for p in grid])
        s_grid[0] = 1.0
        if np.any(np.diff(s_grid) >= 0):
            raise ValueError("the steady bypass opening does not fall with the pressure")
        t1, t2, t3 = self.t_settle, self.rising_until, self.falling_from
        t4 = t3 + self.t_ramp

        def target(t: float) -> float:
            if t <= t1 or t >= t4:
                return p_open
            if t < t2:
                return p_open + (p_peak - p_open) * (t - t1) / self.t_ramp
            if t <= t3:
                return p_peak
            return p_peak - (p_peak - p_open) * (t - t3) / self.t_ramp

        def feedforward(t: float) -> float:
            return float(np.interp(target(t), grid, s_grid))

        # Fully open is fully open: no correction while the target is the open pressure.
        active = (t1, t4)
        return Operator(target, feedforward, self.t_operator, active, self.z_max)


class Operator:
    """The hand on the needle valve: the steady opening for the target pressure
    (``feedforward``), times ``exp(z)`` with ``dz/dt = (p - p_target) / (p_target t_i)``
    integrated from the pressures read at the communication points (closing further while the
    pressure is below the target), ``|z| <= z_max`` (no wind-up while the node lags).
    ``Operator(t, p)`` gives the opening and its rate (1/s) for the step from ``t``; call it
    once per step, in time order.
    """

    def __init__(self, target, feedforward, t_i: float, active: tuple[float, float], z_max: float):
        self.target = target
        self.feedforward = feedforward
        self.t_i = t_i
        self.active = active
        self.z_max = z_max
        self.z = 0.0
        self._t_last: float | None = None

    def initial(self) -> float:
        """The opening at the start (before any pressure was read)."""
        return min(1.0, self.feedforward(0.0))

    def __call__(self, t: float, p: float) -> tuple[float, float]:
        lo, hi = self.active
        on = lo < t < hi
        p_t = self.target(t)
        z_rate = (p - p_t) / (p_t * self.t_i) if on else 0.0
        if self._t_last is not None and t > self._t_last and on:
            self.z = min(self.z_max, max(-self.z_max, self.z + z_rate * (t - self._t_last)))
            if abs(self.z) == self.z_max:
                z_rate = 0.0
        if not on:
            self.z = 0.0
        self._t_last = t
        d = 1e-6
        ff = self.feedforward(t)
        ff_rate = (self.feedforward(t + d) - self.feedforward(t - d)) / (2 * d)
        gain = math.exp(self.z)
        s = min(1.0, ff * gain)
        rate = 0.0 if s >= 1.0 else ff_rate * gain + s * z_rate
        return s, rate


@dataclass(frozen=True)
class Opening:
    """A bypass opening that follows a schedule ``value(t)``, whatever the pressure;
    ``Opening(t, p)`` gives the opening and its rate (1/s, by a central difference)."""

    value: Callable[[float], float]

    def initial(self) -> float:
        """The opening at the start."""
        return self.value(0.0)

    def __call__(self, t: float, p: float | None = None) -> tuple[float, float]:
        d = 1e-6
        return self.value(t), (self.value(t + d) - self.value(t - d)) / (2 * d)


def constant_opening(s: float) -> Opening:
    return Opening(lambda _t: s)


def step_opening(s0: float, s1: float, t0: float, t1: float) -> Opening:
    """The opening ramped linearly from ``s0`` to ``s1`` between ``t0`` and ``t1``."""

    def value(t: float) -> float:
        if t <= t0:
            return s0
        if t >= t1:
            return s1
        return s0 + (s1 - s0) * (t - t0) / (t1 - t0)

    return Opening(value)


__all__ = [
    "BYPASS",
    "M3S_PER_LPM",
    "PA_PER_MPA",
    "NODE",
    "Opening",
    "Operator",
    "PUMP",
    "P_ATM_PA",
    "Rig",
    "RigSetup",
    "SteadyState",
    "Sweep",
    "VALVE",
    "constant_opening",
    "step_opening",
]
