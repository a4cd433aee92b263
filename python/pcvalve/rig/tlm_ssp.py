"""The rig with lines (``rig.tlm``) as an SSP system: ``target/ssp/PCFlowControlValveRig_TLM.ssp``,
written with the generic writer ``pcvalve.ssp.writer``.

Nine components: the three hoses (``HydraulicLine``), the Q-type pump, node, bypass needle
valve and PC valve, ``schedule`` (``TableSource``: the paper's 57 s bypass sweep as the direct
rig's file has it, ``pcvalve.ssp.rig.schedule_table``) and ``motor`` (``TableSource``: the
pump's speed). Every hose end is joined to a Q-type port by four connections: the line gives
``c``, ``Zc``; the port gives back the flow ``<port>.q`` and its pressure (``p`` of pump and
node, ``p_u`` of the valves), from which the line makes the wave the port sent. The outlets of
the two valves keep their start values ``outlet.c`` = atmosphere, ``outlet.Zc`` = 0 (the tank)
and are no connectors: fmpy's runner sets every declared input connector each step, 0 until a
connection fed it.

The system starts at rest: every pressure the tank's, no flow, the bypass fully open, the pump
standing; ``motor`` runs the pump up to its rated speed in ``RUN_UP_S`` (``docs/RIG.md``, "The
rig with lines as an SSP file", says why). The OpenModelica annotation asks for a fixed step of
1 ms.

    .venv/bin/python -m pcvalve.rig.tlm_ssp [--out PATH]
"""

from __future__ import annotations

import argparse
from pathlib import Path

from ..paths import fmu_path, target_dir
from ..ssp import writer as w
from ..ssp.rig import TABLE, schedule_table, table_parameters
from ..units import P_ATM_PA
from .system import RigSetup, Sweep
from .tlm import BYPASS_Q, LINE, N_RATED, NODE_Q, PUMP_Q, RUN_UP_S, VALVE_Q, Hoses, TlmRig

SSP_NAME = "PCFlowControlValveRig_TLM.ssp"
SYSTEM_NAME = "PCFlowControlValveRig_TLM"
#: Communication step the annotation asks for, s (below the shortest hose's 1.41 ms delay).
STEP = 1e-3
UNITS = w.si_units("Pa", "Pa.s/m3", "m3/s", "m3", "m", "s", "rad/s", "1")

#: Each hose: its component name, and the (component, port) at its end 1 and end 2.
HOSES = (
    ("line_pump", ("pump", "outlet"), ("node", "pump")),
    ("line_valve", ("node", "valve"), ("valve", "inlet")),
    ("line_bypass", ("node", "bypass"), ("bypass", "inlet")),
)
#: The Q-type components and the output that is the pressure of their ports.
Q_COMPONENTS = {"pump": PUMP_Q, "node": NODE_Q, "valve": VALVE_Q, "bypass": BYPASS_Q}
PORT_PRESSURE = {"pump": "p", "node": "p", "valve": "p_u", "bypass": "p_u"}
#: Outputs declared beyond the connected ones, for engines that record connectors (fmpy).
RECORDED = {"valve": ("q_u", "q_d", "x"), "bypass": ("q",)}


def ssp_path() -> Path:
    return target_dir() / "ssp" / SSP_NAME


def connections() -> list[w.Connection]:
    c = w.Connection
    out = []
    for line, (comp1, port1), (comp2, port2) in HOSES:
        for end, comp, port in ((1, comp1, port1), (2, comp2, port2)):
            out += [
                c(line, f"c{end}", comp, f"{port}.c"),
                c(line, f"Zc{end}", comp, f"{port}.Zc"),
                c(comp, f"{port}.q", line, f"q{end}"),
                c(comp, PORT_PRESSURE[comp], line, f"p{end}_port"),
            ]
    out.append(c("schedule", "y", "bypass", "opening"))
    out.append(c("motor", "y", "pump", "n"))
    return out


def components(fmus: Path | None = None) -> list[w.Component]:
    def fmu(ident: str) -> Path:
        return Path(fmus) / f"{ident}.fmu" if fmus else fmu_path(ident)

    k = w.Connector
    ports: dict[str, list[str]] = {name: [] for name in Q_COMPONENTS}
    for _, (comp1, port1), (comp2, port2) in HOSES:
        ports[comp1].append(port1)
        ports[comp2].append(port2)
    out = [
        w.Component(
            line,
            fmu(LINE),
            [
                k(f"{v}{end}", "output", u)
                for end in (1, 2)
                for v, u in (("c", "Pa"), ("Zc", "Pa.s/m3"))
            ]
            + [k(f"q{end}", "input", "m3/s") for end in (1, 2)]
            + [k(f"p{end}_port", "input", "Pa") for end in (1, 2)],
            f"hose {line.removeprefix('line_')}",
        )
        for line, _, _ in HOSES
    ]
    for name, ident in Q_COMPONENTS.items():
        connectors = [k(PORT_PRESSURE[name], "output", "Pa")]
        for port in ports[name]:
            connectors += [
                k(f"{port}.c", "input", "Pa"),
                k(f"{port}.Zc", "input", "Pa.s/m3"),
                k(f"{port}.q", "output", "m3/s"),
            ]
        connectors += [k(v, "output") for v in RECORDED.get(name, ())]
        if name == "bypass":
            connectors.append(k("opening", "input", "1"))
        if name == "pump":
            connectors.append(k("n", "input", "rad/s"))
        out.append(w.Component(name, fmu(ident), connectors, f"{ident}, Q-type ports"))
    out.append(w.Component("schedule", fmu(TABLE), [k("y", "output", "1")], "bypass opening, 1"))
    out.append(w.Component("motor", fmu(TABLE), [k("y", "output", "rad/s")], "pump speed, rad/s"))
    return out


def parameters(hoses: Hoses, plan: Sweep) -> list[w.Parameter]:
    """Start values: the hoses at rest, each port's wave start values from its line's initial
    outputs (read from instances of the packed FMUs), and the schedule."""
    p = w.Parameter
    rig = TlmRig(RigSetup(), hoses, 1.0, tag="ssp", rest=True)
    try:
        out = []
        for (line, (comp1, port1), (comp2, port2)), inst, length in zip(
            HOSES, rig.lines, hoses.lengths(), strict=True
        ):
            out += [
                p(f"{line}.line.L", length, "m"),
                p(f"{line}.line.d", hoses.d, "m"),
                p(f"{line}.line.beta_eff", hoses.beta_eff, "Pa"),
                p(f"{line}.line.tau", hoses.tau, "s"),
                p(f"{line}.init.p", P_ATM_PA, "Pa"),
                p(f"{line}.init.q", 0.0, "m3/s"),
            ]
            c1, z1, c2, z2 = inst.get("c1", "Zc1", "c2", "Zc2")
            out += [
                p(f"{comp1}.{port1}.c", c1, "Pa"),
                p(f"{comp1}.{port1}.Zc", z1, "Pa.s/m3"),
                p(f"{comp2}.{port2}.c", c2, "Pa"),
                p(f"{comp2}.{port2}.Zc", z2, "Pa.s/m3"),
            ]
    finally:
        rig.free()
    table = schedule_table(RigSetup(), plan)
    out += [
        p("node.init.p", P_ATM_PA, "Pa"),
        p("node.line.V", hoses.v_node, "m3"),
        p("bypass.opening", table[0][1], "1"),
        p("pump.n", 0.0, "rad/s"),
    ]
    motor = [(0.0, 0.0), (RUN_UP_S, N_RATED)]
    return out + table_parameters("schedule", table) + table_parameters("motor", motor)


def system(
    hoses: Hoses | None = None, plan: Sweep = Sweep(), fmus=None, step: float = STEP
) -> w.System:
    hoses = hoses or Hoses()
    values = parameters(hoses, plan)
    names = [line for line, _, _ in HOSES] + list(Q_COMPONENTS) + ["schedule", "motor"]
    what = "the rig with lines from rest on the paper's bypass sweep"
    sets = w.component_sets(values, names, "RigTLM", what)
    sets.append(
        w.ParameterSet(
            name="RigTLM", file="RigTLM.ssv", parameters=values, bound=False, description=what
        )
    )
    return w.System(
        name=SYSTEM_NAME,
        components=components(fmus),
        connections=connections(),
        units=UNITS,
        parameter_sets=sets,
        start_time=0.0,
        stop_time=plan.duration,
        description="the paper's test rig split at its hoses (transmission-line coupling)",
        annotations=[("org.openmodelica", w.oms_annotation(step))],
    )


#: Signals the runners return (``ssp.engines.run_fmpy``, ``run_libcosim``): the names of
#: ``rig.tlm.COLUMNS`` -> (component, connector).
SIGNALS = {
    "p": ("node", "p"),
    "p_pump": ("pump", "p"),
    "p_u": ("valve", "p_u"),
    "q_pump": ("pump", "outlet.q"),
    "q_u": ("valve", "q_u"),
    "q_d": ("valve", "q_d"),
    "q_bp": ("bypass", "q"),
    "x": ("valve", "x"),
    "opening": ("schedule", "y"),
}


def write(path: Path | None = None, **kwargs) -> Path:
    return w.write_ssp(system(**kwargs), Path(path) if path else ssp_path())


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", type=Path, default=None)
    args = parser.parse_args(argv)
    print(write(args.out))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
