"""The test rig split at its hoses: transmission-line (TLM) coupling with any master.

Seven FMU instances (``docs/RIG.md``, "The rig with lines")::

    PistonPumpQ --L1 (1 m)--+-- AccumulatorQ --L2 (2 m)-- PCFlowControlValveQ -- tank
                            |
                            +--L3 (1 m)-- NeedleValveQ -- tank

Every hose is a ``HydraulicLine`` (C-type: it gives the wave variable ``c`` and impedance
``Zc`` at each end, its outputs never depend on its inputs of the same instant); every other
FMU is the rig's own model with Q-type ports (it takes ``(c, Zc)`` and gives the flow ``q`` it
delivers into the line). The node is a Q-type volume: the gas-charged accumulator and the small
liquid volume of its tee, between three lines. So every connection joins a C-type end to a
Q-type port, and each communication point is consistent in one pass: the lines' outputs first,
then the others' flows.

Masters (``SCHEMES``): ``jacobi`` (every FMU steps from the same communication point) and
``gauss-seidel`` (the lines step first, the others then step with the lines' new waves). Both
take steps up to the shortest line's delay (1.05 ms here); a longer step is refused by the
lines.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from fmpy.fmi1 import FMICallException

from ..fmi import Instance
from ..units import P_ATM_PA
from .master import COLUMNS as MASTER_COLUMNS
from .master import CouplingFailure, Trace
from .system import Instances, Opening, Operator, RigSetup, SteadyState

SCHEMES = ("jacobi", "gauss-seidel")

LINE = "HydraulicLine"
PUMP_Q, NODE_Q, BYPASS_Q, VALVE_Q = (
    "PistonPumpQ",
    "AccumulatorQ",
    "NeedleValveQ",
    "PCFlowControlValveQ",
)

#: Recorded signals, one row per recorded communication point: the first eight as the direct
#: rig's (``rig.master.COLUMNS``: t, p, opening, q_pump, q_u, q_d, q_bp, x), then
COLUMNS = (
    *MASTER_COLUMNS[:8],
    "p_pump",  # pump delivery pressure, Pa
    "p_u",  # PC valve inlet pressure, Pa
    "vol_pump",  # pump delivered volume, m3
    "vol_d",  # PC valve outlet volume, m3
    "vol_bp",  # bypass volume, m3
)


@dataclass(frozen=True)
class Hoses:
    """The rig's hoses: lengths (m) and what all three share (``HydraulicLine`` parameters)."""

    #: Pump to accumulator, m.
    l_pump: float = 1.0
    #: Accumulator to the test valve, m.
    l_valve: float = 2.0
    #: Accumulator to the bypass needle valve, m.
    l_bypass: float = 1.0
    #: Inner diameter, m (a 1/2 in hose).
    d: float = 0.0127
    #: Effective bulk modulus with the hose wall, Pa.
    beta_eff: float = 0.5e9
    #: Time constant of the waves' attenuation in the hose wall, s (``line.tau``).
    tau: float = 3e-4
    #: Liquid volume of the accumulator's tee and port (the node's ``line.V``), m3; the
    #: hoses hold the rest of the liquid that the direct rig lumps into the node.
    v_node: float = 1e-5

    def lengths(self) -> tuple[float, float, float]:
        return self.l_pump, self.l_valve, self.l_bypass

    def delay(self, length: float, rho: float = 996.4) -> float:
        """Wave delay of a hose of ``length``, s (the line FMU computes the same)."""
        return length / math.sqrt(self.beta_eff / rho)

    @property
    def shortest_delay(self) -> float:
        return self.delay(min(self.lengths()))


#: The pump's rated shaft speed, rad/s (1450 rpm, ``PistonPump``'s start value of ``n``).
N_RATED = 1450 * 2 * math.pi / 60
#: Run-up of the pump's motor from rest to the rated speed, s: the start of the rig with lines
#: from rest (``rig.tlm_ssp``), well inside the sweep's fully open first second.
RUN_UP_S = 0.2


def run_up(t: float) -> float:
    """The pump's shaft speed during the run-up from rest, rad/s: linear to ``N_RATED`` in
    ``RUN_UP_S``."""
    return N_RATED * min(max(t / RUN_UP_S, 0.0), 1.0)


class TlmRig(Instances):
    """The seven instances at the steady state of a bypass opening, or with ``rest`` at rest:
    everything at the tank's pressure, no flow, the pump standing (``n`` = 0; the master's
    ``pump_speed`` runs it up), as the SSP file ``rig.tlm_ssp`` starts."""

    def __init__(
        self, setup: RigSetup, hoses: Hoses, opening: float, tag: str = "tlm", rest: bool = False
    ):
        self.hoses = hoses
        if rest:
            p0, q_pump, q_valve, q_bypass = P_ATM_PA, 0.0, 0.0, 0.0
        else:
            with SteadyState(setup) as steady:
                p0 = steady.pressure(opening)
                q_pump = steady.pump_mean_flow(p0)
                q_valve = steady.valve_flow(p0)
                q_bypass = steady.bypass_flow(p0, opening)
        #: Node pressure at the start, Pa.
        self.p0 = p0
        self.lines = []
        for name, length, q in zip(
            ("pump", "valve", "bypass"), hoses.lengths(), (q_pump, q_valve, q_bypass), strict=True
        ):
            line = Instance.packed(LINE, f"{tag}.line_{name}")
            line.initialize(
                {
                    "line.L": length,
                    "line.d": hoses.d,
                    "line.beta_eff": hoses.beta_eff,
                    "line.tau": hoses.tau,
                    "init.p": p0,
                    "init.q": q,
                }
            )
            line.exit_initialization()
            self.lines.append(line)
        self.line_pump, self.line_valve, self.line_bypass = self.lines
        self.pump = Instance.packed(PUMP_Q, f"{tag}.pump")
        self.node = Instance.packed(NODE_Q, f"{tag}.node")
        self.bypass = Instance.packed(BYPASS_Q, f"{tag}.bypass")
        self.valve = Instance.packed(VALVE_Q, f"{tag}.valve", retry_depth=setup.valve_retry_depth)
        tol = setup.tolerance
        w = {line: line.get("c1", "Zc1", "c2", "Zc2") for line in self.lines}
        lp, lv, lb = self.lines
        self.pump.initialize(
            {
                **setup.start_values("PistonPump"),
                **({"n": 0.0} if rest else {}),
                "outlet.c": w[lp][0],
                "outlet.Zc": w[lp][1],
            }
        )
        self.node.initialize(
            {
                **setup.start_values("Accumulator"),
                "init.p": p0,
                "line.V": hoses.v_node,
                "pump.c": w[lp][2],
                "pump.Zc": w[lp][3],
                "valve.c": w[lv][0],
                "valve.Zc": w[lv][1],
                "bypass.c": w[lb][0],
                "bypass.Zc": w[lb][1],
            },
            tolerance=tol,
        )
        self.bypass.initialize(
            {
                **setup.start_values("NeedleValve"),
                "inlet.c": w[lb][2],
                "inlet.Zc": w[lb][3],
                "outlet.c": P_ATM_PA,
                "outlet.Zc": 0.0,
                "opening": opening,
            }
        )
        self.valve.initialize(
            {
                **setup.start_values("PCFlowControlValve"),
                "inlet.c": w[lv][2],
                "inlet.Zc": w[lv][3],
                "outlet.c": P_ATM_PA,
                "outlet.Zc": 0.0,
            },
            tolerance=tol,
        )
        self.components = (self.pump, self.node, self.bypass, self.valve)
        for s in self.components:
            s.exit_initialization()
        self.slaves = (*self.lines, *self.components)


class TlmMaster:
    """Runs the rig with lines with one master (``SCHEMES``) at a fixed step ``h`` (s)."""

    def __init__(
        self,
        setup: RigSetup,
        scheme: str,
        h: float,
        hoses: Hoses = Hoses(),
        rest: bool = False,
        pump_speed: Callable[[float], float] | None = None,
    ):
        if scheme not in SCHEMES:
            raise ValueError(f"unknown scheme {scheme!r}; one of {SCHEMES}")
        self.setup = setup
        self.scheme = scheme
        self.h = h
        self.hoses = hoses
        #: Start at rest (``TlmRig``) rather than in the steady state of the first opening.
        self.rest = rest
        #: The pump's shaft speed as a function of time, rad/s (None: its rated speed).
        self.pump_speed = pump_speed

    def run(self, t_end: float, opening: Opening | Operator, record_every: int = 1) -> Trace:
        """As ``rig.master.Master.run``: from the steady state of the opening at the start (or
        at rest) to ``t_end``, recording every ``record_every``-th communication point."""
        tag = f"{self.scheme}@{self.h:g}"
        rig = TlmRig(self.setup, self.hoses, opening.initial(), tag=tag, rest=self.rest)
        try:
            return self._run(rig, t_end, opening, record_every)
        finally:
            rig.free()

    def _run(self, rig: TlmRig, t_end: float, opening, record_every: int) -> Trace:
        h = self.h
        n_steps = int(round(t_end / h))
        lp, lv, lb = rig.lines
        pump, node, bypass, valve = rig.pump, rig.node, rig.bypass, rig.valve
        waves = [line.reader(["c1", "Zc1", "c2", "Zc2"]) for line in rig.lines]
        line_in = [line.writer(["q1", "q2", "p1_port", "p2_port"]) for line in rig.lines]
        pump_in = pump.writer(["outlet.c", "outlet.Zc"])
        speed_in = pump.writer(["n"])
        pump_out = pump.reader(["outlet.q", "p", "vol"])
        node_in = node.writer(["pump.c", "pump.Zc", "valve.c", "valve.Zc", "bypass.c", "bypass.Zc"])
        node_out = node.reader(["pump.q", "valve.q", "bypass.q", "p"])
        valve_in = valve.writer(["inlet.c", "inlet.Zc"])
        valve_out = valve.reader(["inlet.q", "q_u", "q_d", "x", "p_u", "vol_d"])
        bypass_in = bypass.writer(["inlet.c", "inlet.Zc", "opening"])
        bypass_rate = bypass.rate_writer(["opening"])
        bypass_out = bypass.reader(["inlet.q", "q", "vol", "p_u"])

        def step(slave, t):
            try:
                slave.step(t, h)
            except FMICallException:
                raise CouplingFailure(t, slave.name, "; ".join(slave.messages(2)[-2:])) from None

        p_node = rig.p0
        rows: list[tuple] = []

        def exchange(t: float, s: float):
            """A consistent point: the lines' waves into the others, their flows back."""
            (c1p, z1p, c2p, z2p), (c1v, z1v, c2v, z2v), (c1b, z1b, c2b, z2b) = (w() for w in waves)
            pump_in([c1p, z1p])
            node_in([c2p, z2p, c1v, z1v, c1b, z1b])
            valve_in([c2v, z2v])
            bypass_in([c2b, z2b, s])
            q_pump, p_pump, vol_pump = pump_out()
            qn_pump, qn_valve, qn_bypass, p = node_out()
            vq = valve_out()
            bq = bypass_out()
            line_in[0]([q_pump, qn_pump, p_pump, p])
            line_in[1]([qn_valve, vq[0], p, vq[4]])
            line_in[2]([qn_bypass, bq[0], p, bq[3]])
            return (p, q_pump, p_pump, vol_pump, vq, bq)

        failure = None
        wall = time.perf_counter()
        k = 0
        try:
            for k in range(n_steps + 1):
                t = k * h
                s, s_dot = opening(t, p_node)
                s_dot = min(max(s_dot, -s / h), (1.0 - s) / h)
                if self.pump_speed is not None:
                    speed_in([self.pump_speed(t)])
                p_node, q_pump, p_pump, vol_pump, vq, bq = exchange(t, s)
                if k % record_every == 0:
                    rows.append(
                        (t, p_node, s, q_pump, vq[1], vq[2], bq[1], vq[3], p_pump, vq[4])
                        + (vol_pump, vq[5], bq[2])
                    )
                if k == n_steps:
                    break
                bypass_rate([s_dot])
                if self.scheme == "jacobi":
                    for slave in rig.slaves:
                        step(slave, t)
                    continue
                # Gauss-Seidel: the lines first; the others then take the lines' waves at the
                # end of the step, held over it.
                for line in rig.lines:
                    step(line, t)
                exchange_waves_only(waves, pump_in, node_in, valve_in, bypass_in, s)
                bypass_rate([s_dot])
                for slave in rig.components:
                    step(slave, t)
        except CouplingFailure as e:
            failure = e
        wall = time.perf_counter() - wall
        data = np.array(rows, dtype=float).reshape(-1, len(COLUMNS))
        return Trace(
            scheme=f"tlm-{self.scheme}",
            h=h,
            data={name: data[:, i] for i, name in enumerate(COLUMNS)},
            wall_s=wall,
            steps=k,
            valve_retries=valve.retries,
            failure=failure,
            meta={"p0": rig.p0, "p_atm": P_ATM_PA, "hoses": self.hoses},
        )


def exchange_waves_only(waves, pump_in, node_in, valve_in, bypass_in, s: float) -> None:
    """The lines' waves into the Q-type FMUs (Gauss-Seidel, after the lines stepped)."""
    (c1p, z1p, c2p, z2p), (c1v, z1v, c2v, z2v), (c1b, z1b, c2b, z2b) = (w() for w in waves)
    pump_in([c1p, z1p])
    node_in([c2p, z2p, c1v, z1v, c1b, z1b])
    valve_in([c2v, z2v])
    bypass_in([c2b, z2b, s])
