"""The rig with lines (``rig.tlm``) as an SSP system: ``target/ssp/PCFlowControlValveRig_TLM.ssp``,
written with the generic writer ``pcvalve.ssp.writer``.

Seven components: the three hoses (``HydraulicLine``) and the Q-type pump, node, bypass needle
valve and PC valve. Every connection joins a line end (C-type: ``c``, ``Zc`` out, ``q`` in)
to a Q-type port (``<port>.c``, ``<port>.Zc`` in, ``<port>.q`` out). The outlets of the two
valves keep their start values ``outlet.c`` = atmosphere, ``outlet.Zc`` = 0 (the tank). The
bypass opening is a parameter (a constant opening: the system has no schedule source); the
start values are the steady state at that opening, and each port's ``c``, ``Zc`` start values
are its line's initial outputs, so that an engine that initializes without exchanging values
starts consistent. The OpenModelica annotation asks for a fixed step of 1 ms.

    .venv/bin/python -m pcvalve.rig.tlm_ssp [--opening 0.3] [--out PATH]
"""

from __future__ import annotations

import argparse
from pathlib import Path
from xml.etree import ElementTree as ET

from ..paths import fmu_path, target_dir
from ..ssp import writer as w
from .system import RigSetup
from .tlm import BYPASS_Q, LINE, NODE_Q, PUMP_Q, VALVE_Q, Hoses, TlmRig

SSP_NAME = "PCFlowControlValveRig_TLM.ssp"
SYSTEM_NAME = "PCFlowControlValveRig_TLM"
#: Communication step the annotation asks for, s (below the shortest hose's 1.41 ms delay).
STEP = 1e-3
UNITS = w.si_units("Pa", "Pa.s/m3", "m3/s", "m3", "m", "s", "1")

#: Each hose: its component name, and the (component, port) at its end 1 and end 2.
HOSES = (
    ("line_pump", ("pump", "outlet"), ("node", "pump")),
    ("line_valve", ("node", "valve"), ("valve", "inlet")),
    ("line_bypass", ("node", "bypass"), ("bypass", "inlet")),
)
#: The Q-type components.
Q_COMPONENTS = {"pump": PUMP_Q, "node": NODE_Q, "valve": VALVE_Q, "bypass": BYPASS_Q}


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
            ]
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
                k("c1", "output", "Pa"),
                k("Zc1", "output", "Pa.s/m3"),
                k("c2", "output", "Pa"),
                k("Zc2", "output", "Pa.s/m3"),
                k("q1", "input", "m3/s"),
                k("q2", "input", "m3/s"),
            ],
            f"hose {line.removeprefix('line_')}",
        )
        for line, _, _ in HOSES
    ]
    for name, ident in Q_COMPONENTS.items():
        connectors = []
        for port in ports[name]:
            connectors += [
                k(f"{port}.c", "input", "Pa"),
                k(f"{port}.Zc", "input", "Pa.s/m3"),
                k(f"{port}.q", "output", "m3/s"),
            ]
        out.append(w.Component(name, fmu(ident), connectors, f"{ident}, Q-type ports"))
    return out


def parameters(opening: float, hoses: Hoses) -> list[w.Parameter]:
    """Start values: the hoses, the steady state at ``opening``, and each port's wave start
    values from its line's initial outputs (read from instances of the packed FMUs)."""
    p = w.Parameter
    rig = TlmRig(RigSetup(), hoses, opening, tag="ssp")
    try:
        out = []
        for (line, (comp1, port1), (comp2, port2)), inst, length in zip(
            HOSES, rig.lines, hoses.lengths(), strict=True
        ):
            init_q = inst.get("init.q")[0]
            out += [
                p(f"{line}.line.L", length, "m"),
                p(f"{line}.line.d", hoses.d, "m"),
                p(f"{line}.line.beta_eff", hoses.beta_eff, "Pa"),
                p(f"{line}.line.tau", hoses.tau, "s"),
                p(f"{line}.init.p", rig.p0, "Pa"),
                p(f"{line}.init.q", init_q, "m3/s"),
            ]
            c1, z1, c2, z2 = inst.get("c1", "Zc1", "c2", "Zc2")
            out += [
                p(f"{comp1}.{port1}.c", c1, "Pa"),
                p(f"{comp1}.{port1}.Zc", z1, "Pa.s/m3"),
                p(f"{comp2}.{port2}.c", c2, "Pa"),
                p(f"{comp2}.{port2}.Zc", z2, "Pa.s/m3"),
            ]
        out += [
            p("node.init.p", rig.p0, "Pa"),
            p("node.line.V", hoses.v_node, "m3"),
            p("bypass.opening", opening, "1"),
        ]
    finally:
        rig.free()
    return out


def system(
    opening: float = 0.3, stop_time: float = 1.0, hoses: Hoses | None = None, fmus=None
) -> w.System:
    hoses = hoses or Hoses()
    values = parameters(opening, hoses)
    names = [line for line, _, _ in HOSES] + list(Q_COMPONENTS)
    sets = [
        w.ParameterSet(
            name=f"RigTLM.{comp}",
            file=f"RigTLM_{comp}.ssv",
            parameters=[
                w.Parameter(x.name.removeprefix(f"{comp}."), x.value, x.unit)
                for x in values
                if x.name.startswith(f"{comp}.")
            ],
            component=comp,
            description=f"the rig with lines at bypass opening {opening:g}: {comp}",
        )
        for comp in names
    ]
    sets.append(
        w.ParameterSet(
            name="RigTLM",
            file="RigTLM.ssv",
            parameters=values,
            bound=False,
            description=f"the rig with lines at bypass opening {opening:g}",
        )
    )
    return w.System(
        name=SYSTEM_NAME,
        components=components(fmus),
        connections=connections(),
        units=UNITS,
        parameter_sets=sets,
        start_time=0.0,
        stop_time=stop_time,
        description="the paper's test rig split at its hoses (transmission-line coupling)",
        annotations=[("org.openmodelica", w.oms_annotation(STEP))],
    )


#: Signals the runners return: name -> (component, variable).
SIGNALS = {
    "p_u": ("line_valve", "c2"),
    "q_pump": ("pump", "outlet.q"),
    "q_valve": ("valve", "inlet.q"),
    "q_bypass": ("bypass", "inlet.q"),
    "c_node": ("line_pump", "c2"),
}


def read_values(ssp: Path, file: str = "RigTLM.ssv") -> dict[str, float]:
    """The Real values of ``resources/<file>`` by ``component.variable``."""
    import zipfile

    with zipfile.ZipFile(ssp) as z:
        root = ET.fromstring(z.read(f"resources/{file}"))
    ns = {"ssv": w.NS["ssv"]}
    return {
        p.get("name"): float(list(p)[0].get("value"))
        for p in root.iterfind("ssv:Parameters/ssv:Parameter", ns)
    }


def run_fmpy(ssp: Path, t_end: float, h: float = STEP) -> dict:
    """fmpy's SSP runner (a Jacobi master) on the archive at step ``h``, with the archive's
    parameter set; the signals of ``SIGNALS`` at ``h, 2h, ...``."""
    import time

    import numpy as np
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy.ssp.ssd import Parameter, ParameterSet

    ps = ParameterSet(name="run")
    for name, value in read_values(ssp).items():
        ps.parameters.append(Parameter(name=name, type="Real", value=value))
    wall = time.perf_counter()
    r = simulate_ssp(str(ssp), stop_time=t_end, step_size=h, parameter_set=ps)
    wall = time.perf_counter() - wall
    n = int(round(t_end / h))
    out = {k: np.asarray(r[f"{c}.{v}"][:n], dtype=float) for k, (c, v) in SIGNALS.items()}
    out["t"] = (np.arange(n) + 1) * h
    out["wall_s"] = wall
    return out


def write(path: Path | None = None, **kwargs) -> Path:
    return w.write_ssp(system(**kwargs), Path(path) if path else ssp_path())


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--opening", type=float, default=0.3)
    parser.add_argument("--out", type=Path, default=None)
    args = parser.parse_args(argv)
    print(write(args.out, opening=args.opening))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
