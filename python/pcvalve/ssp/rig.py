"""The test rig (`docs/RIG.md`) as an SSP system: `target/ssp/PCFlowControlValveRig.ssp`.

Six components: the four FMUs of the rig, and two instances of `TableSource.fmu`, one giving
the bypass opening on the sweep's schedule (`schedule`) and one, a single breakpoint, the tank's
pressure at both outlets (`tank`). Connections (pressures absolute)::

    node.p -> pump.p, valve.p_u, bypass.p_u        pump.q -> node.q_in
    valve.q_u -> node.q_out1                        bypass.q -> node.q_out2
    schedule.y -> bypass.opening                    tank.y -> valve.p_d, bypass.p_d

The volumes (`pump.vol`, `valve.vol_u`, `vol_d`, `vol_stored`, `bypass.vol`,
`node.vol_stored`) and the valve's `q_d` and `x` are output connectors too, so that an engine
that records connectors (fmpy) records the volume balance.

The schedule is the sweep's feedforward: the steady bypass opening for a target pressure that
rises linearly from the fully open pressure to 14 MPa gauge, holds and falls
(`rig.system.Sweep`), sampled at `LEVELS` equally spaced target pressures per ramp and
interpolated linearly in time by the table. The fmpy master's operator adds a slow correction
for the pressure it reads; a system file has no such feedback, so the schedule is open loop.

Parameter sets (`.ssv`), each a complete configuration of the rig, names `<component>.<var>`:
the default (the compensated valve at 15 L/min without friction, `rig.system.RigSetup()`;
bound on the components as `Rig_<component>.ssv`, and shipped as one unbound set, `Rig.ssv`),
the three rings (friction `pc.F_c` fitted by the report to the paper's hysteresis,
`report.scenarios.hysteresis`), the three damper clearances (`report.scenarios.dynamic`) and
the four reference flows (`paper.REFERENCE_FLOWS_LPM`), each with the needle opening `h_c` for
its reference flow at 2 MPa (`report.steady.solve_h_c`), the steady start pressure and the
schedule of its own steady states.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field
from pathlib import Path
from xml.etree import ElementTree as ET

from ..paper import REFERENCE_FLOWS_LPM
from ..paths import fmu_path, target_dir
from ..rig.system import BYPASS, NODE, PUMP, VALVE, RigSetup, SteadyState, Sweep
from ..units import P_ATM_PA
from . import writer as w

#: Model identifier of the table source.
TABLE = "TableSource"
#: The archive's file name.
SSP_NAME = "PCFlowControlValveRig.ssp"
#: The system's name.
SYSTEM_NAME = "PCFlowControlValveRig"
#: Component names.
COMPONENTS = {
    "pump": PUMP,
    "node": NODE,
    "valve": VALVE,
    "bypass": BYPASS,
    "schedule": TABLE,
    "tank": TABLE,
}
#: Target pressures sampled per ramp of the schedule (the table's 32 breakpoints hold
#: 2 LEVELS + 3).
LEVELS = 14
#: Communication step for fixed-step Jacobi engines, s: a third of the explicit zero-order
#: hold's stability limit `C / (g_bypass + g_qs)`, 59 us with the bypass fully open, the most
#: restrictive point of the sweep (`docs/RIG.md`, `rig.analysis.StabilityLimits`).
STEP = 20e-6
#: Tolerances written into the OMSimulator annotation.
ABS_TOL, REL_TOL = 1e-6, 1e-6
#: Namespace of OMSimulator's annotation.
OMS_NS = w.OMS_NS

UNITS = w.si_units("Pa", "m3/s", "m3", "m", "N", "s", "1")


def ssp_path() -> Path:
    """Where `make demo` writes the archive: `<target>/ssp/PCFlowControlValveRig.ssp`."""
    return target_dir() / "ssp" / SSP_NAME


def connections() -> list[w.Connection]:
    """Every connection of the rig."""
    c = w.Connection
    return [
        c("node", "p", "pump", "p"),
        c("node", "p", "valve", "p_u"),
        c("node", "p", "bypass", "p_u"),
        c("pump", "q", "node", "q_in"),
        c("valve", "q_u", "node", "q_out1"),
        c("bypass", "q", "node", "q_out2"),
        c("schedule", "y", "bypass", "opening"),
        c("tank", "y", "valve", "p_d"),
        c("tank", "y", "bypass", "p_d"),
    ]


def components(fmus: Path | None = None) -> list[w.Component]:
    """The six components with their connectors; `fmus` the directory of the packed FMUs
    (default `pcvalve.paths.fmu_dir()`)."""

    def fmu(ident: str) -> Path:
        return Path(fmus) / f"{ident}.fmu" if fmus else fmu_path(ident)

    k = w.Connector
    return [
        w.Component(
            "pump",
            fmu(PUMP),
            [k("p", "input"), k("q", "output"), k("vol", "output")],
            "three-piston pump",
        ),
        w.Component(
            "node",
            fmu(NODE),
            [
                k("q_in", "input"),
                k("q_out1", "input"),
                k("q_out2", "input"),
                k("p", "output"),
                k("vol_stored", "output"),
            ],
            "line and gas-charged accumulator: the node",
        ),
        w.Component(
            "valve",
            fmu(VALVE),
            [
                k("p_u", "input"),
                k("p_d", "input"),
                k("q_u", "output"),
                k("q_d", "output"),
                k("x", "output"),
                k("vol_u", "output"),
                k("vol_d", "output"),
                k("vol_stored", "output"),
            ],
            "the pressure-compensated flow control valve under test",
        ),
        w.Component(
            "bypass",
            fmu(BYPASS),
            [
                k("p_u", "input"),
                k("p_d", "input"),
                k("opening", "input"),
                k("q", "output"),
                k("vol", "output"),
            ],
            "bypass needle valve",
        ),
        w.Component("schedule", fmu(TABLE), [k("y", "output", "1")], "bypass opening, 1"),
        w.Component("tank", fmu(TABLE), [k("y", "output", "Pa")], "tank pressure, Pa"),
    ]


# ------------------------------------------------------------------------- configurations


@dataclass(frozen=True)
class Configuration:
    """One parameter set of the rig: a name, its file, what it is, and the valve's
    parameters beyond its defaults (with `h_c`, the needle opening, m)."""

    name: str
    file: str
    description: str
    valve: dict = field(default_factory=dict)

    def setup(self) -> RigSetup:
        params = {k: v for k, v in self.valve.items() if k not in ("pc.F_c", "h_c")}
        return RigSetup(
            f_c=self.valve.get("pc.F_c", 0.0),
            h_c=self.valve.get("h_c"),
            params={VALVE: params},
        )


def schedule_table(setup: RigSetup, plan: Sweep) -> list[tuple[float, float]]:
    """The sweep's bypass opening as breakpoints `(t, opening)`: fully open until
    `t_settle`, the steady opening at `LEVELS` equally spaced target pressures on each ramp,
    fully open again at the end of the falling ramp."""
    p_peak = P_ATM_PA + plan.p_peak_gauge
    with SteadyState(setup) as steady:
        p_open = steady.pressure(1.0)
        levels = [p_open + (p_peak - p_open) * k / LEVELS for k in range(1, LEVELS + 1)]
        s = [steady.opening_for(p) for p in levels]
    t1, t2, t3 = plan.t_settle, plan.rising_until, plan.falling_from
    dt = plan.t_ramp / LEVELS
    rows = [(0.0, 1.0), (t1, 1.0)]
    rows += [(t1 + dt * (k + 1), s[k]) for k in range(LEVELS)]
    rows += [(t3, s[-1])]
    rows += [(t3 + dt * (k + 1), s[LEVELS - 2 - k]) for k in range(LEVELS - 1)]
    rows += [(t3 + plan.t_ramp, 1.0)]
    assert abs(rows[LEVELS + 1][0] - t2) < 1e-9 * t2
    return rows


def parameters(config: Configuration, plan: Sweep) -> list[w.Parameter]:
    """Every start value of the rig for a configuration: the valve's parameters, the steady
    state at the schedule's first opening for all start pressures, the two tables."""
    setup = config.setup()
    table = schedule_table(setup, plan)
    with SteadyState(setup) as steady:
        p0 = steady.pressure(table[0][1])
    p = w.Parameter
    units = {"h_c": "m", "pc.F_c": "N", "pc.D0": "m", "damper.delta_t": "m", "damper.delta_p": "m"}
    out = [p(f"valve.{k}", float(v), units.get(k)) for k, v in sorted(config.valve.items())]
    out += [
        p("valve.p_u", p0, "Pa"),
        p("valve.p_d", P_ATM_PA, "Pa"),
        p("node.init.p", p0, "Pa"),
        p("pump.p", p0, "Pa"),
        p("bypass.p_u", p0, "Pa"),
        p("bypass.p_d", P_ATM_PA, "Pa"),
        p("bypass.opening", table[0][1], "1"),
    ]
    out += table_parameters("schedule", table)
    out += table_parameters("tank", [(0.0, P_ATM_PA)])
    return out


def table_parameters(component: str, table: list[tuple[float, float]]) -> list[w.Parameter]:
    """The parameters of a `TableSource` component for the breakpoints `(t, y)`."""
    p = w.Parameter
    out = [p(f"{component}.n", len(table))]
    for i, (t, y) in enumerate(table, start=1):
        out += [p(f"{component}.t_{i}", t, "s"), p(f"{component}.y_{i}", y)]
    return out


@functools.cache
def configurations() -> tuple[Configuration, ...]:
    """The default and the paper's configurations (a few seconds: the rings' friction is
    fitted as the report fits it, each on loops of 80 s at 10 ms steps)."""
    from ..report.fmu import ValveFMU
    from ..report.scenarios import dynamic, hysteresis, static
    from ..report.steady import solve_h_c

    fmu = ValveFMU(instance_name="ssp")
    try:
        case = {c.key: c for c in static.cases(fmu)}
        configs = [Configuration("Rig", "Rig.ssv", "default: compensated, 15 L/min, F_c = 0")]
        ring_names = {"Fig. 8": "none", "Fig. 9": "oring_slipper", "Fig. 10": "uhmwpe"}
        for target in hysteresis.TARGETS:
            params = dict(case[target.case_key].params)
            h_c, _ = solve_h_c(fmu, 15.0, params)
            f_c, _, _ = hysteresis.fit_friction(fmu, params, h_c, target.h_target_pct)
            name = f"ring_{ring_names[target.figure]}"
            configs.append(
                Configuration(
                    name,
                    f"{name}.ssv",
                    f"{target.label} ({target.figure}): F_c for H = {target.h_target_pct} %",
                    {**params, "pc.F_c": f_c, "h_c": h_c},
                )
            )
        for delta in dynamic.CLEARANCES_UM:
            params = dynamic.clearance_params(delta)
            h_c, _ = solve_h_c(fmu, 15.0, params)
            name = f"damper_{delta:g}um"
            configs.append(
                Configuration(
                    name,
                    f"{name}.ssv",
                    f"damper clearance {delta:g} um (Fig. 6), 15 L/min",
                    {**params, "h_c": h_c},
                )
            )
        for q in REFERENCE_FLOWS_LPM:
            h_c, _ = solve_h_c(fmu, q, {})
            name = f"flow_{q:g}".replace(".", "p") + "Lpm"
            configs.append(
                Configuration(
                    name, f"{name}.ssv", f"reference flow {q:g} L/min at 2 MPa", {"h_c": h_c}
                )
            )
    finally:
        fmu.close()
    assert len({c.file for c in configs}) == len(configs)
    return tuple(configs)


def rig_system(
    configs: tuple[Configuration, ...] | None = None,
    plan: Sweep = Sweep(),
    fmus: Path | None = None,
    step: float = STEP,
) -> w.System:
    """The rig as an SSP system: the first configuration (the default) is bound, one `.ssv`
    per component; every configuration is also shipped as one unbound `.ssv` of the whole
    system."""
    configs = configs if configs is not None else configurations()
    default, others = configs[0], configs[1:]
    # The default is bound on each component (libcosim reads component bindings only).
    values = parameters(default, plan)
    sets = w.component_sets(values, COMPONENTS, Path(default.file).stem, default.description)
    # Every configuration, the default too, also as one unbound set of the whole system: what
    # an engine that takes one parameter set (fmpy) is given.
    sets += [
        w.ParameterSet(
            name=c.name,
            file=c.file,
            parameters=values if c is default else parameters(c, plan),
            bound=False,
            description=c.description,
        )
        for c in (default, *others)
    ]
    return w.System(
        name=SYSTEM_NAME,
        components=components(fmus),
        connections=connections(),
        units=UNITS,
        parameter_sets=sets,
        start_time=0.0,
        stop_time=plan.duration,
        description="the paper's test rig (Fig. 7): pump, accumulator node, bypass, PC valve",
        annotations=[("org.openmodelica", w.oms_annotation(step, ABS_TOL, REL_TOL))],
    )


def write(path: Path | None = None, **kwargs) -> Path:
    """Writes the rig's archive (default `ssp_path()`); `kwargs` go to `rig_system`."""
    path = Path(path) if path else ssp_path()
    return w.write_ssp(rig_system(**kwargs), path)


def read_parameter_set(ssp: Path, file: str) -> dict[str, float | int | bool]:
    """The values of `resources/<file>` in the archive, by name (`component.variable`)."""
    import zipfile

    ns = {"ssv": w.NS["ssv"]}
    with zipfile.ZipFile(ssp) as z:
        root = ET.fromstring(z.read(f"resources/{file}"))
    out: dict[str, float | int | bool] = {}
    for p in root.iterfind("ssv:Parameters/ssv:Parameter", ns):
        (value,) = list(p)
        tag = value.tag.split("}")[1]
        v = value.get("value")
        out[p.get("name")] = (
            float(v) if tag == "Real" else int(v) if tag == "Integer" else v == "true"
        )
    return out


__all__ = [
    "COMPONENTS",
    "Configuration",
    "SSP_NAME",
    "STEP",
    "TABLE",
    "components",
    "configurations",
    "connections",
    "read_parameter_set",
    "rig_system",
    "schedule_table",
    "ssp_path",
    "table_parameters",
    "write",
]
