"""A generic SSP 1.0 writer: a system described as data (components, their connectors,
connections, parameter sets, units) becomes an `.ssp` archive with `SystemStructure.ssd`, the
FMUs under `resources/` and one `.ssv` file per parameter set.

What it writes is kept to what every SSP importer reads: one flat system of FMI 2.0
Co-Simulation FMUs, Real connectors with units (and the `Units` those name), connections
between components' connectors, parameter sets as `.ssv` files bound with
`ssd:ParameterBindings`, a `DefaultExperiment`, and tool annotations given as XML.

Before anything is written, the system is checked against itself and against each FMU's
`modelDescription.xml`; a fault raises `SspError` naming the file and the element:

- a component whose FMU file is missing, or is not an FMI 2.0 Co-Simulation FMU;
- a connector that is not a variable of its FMU, or whose kind is not the variable's causality;
- a connector (or a parameter) whose unit differs from the FMU's unit of that variable, or a
  connection between connectors of different units;
- a connection to an element or connector the system does not declare, or an input fed twice;
- a parameter that is not a parameter or input of its component's FMU.

The archive is written to a temporary file beside the target and renamed onto it only when
complete, so a failure leaves either the previous file or nothing.
"""

from __future__ import annotations

import io
import os
import tempfile
import zipfile
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from xml.etree import ElementTree as ET

from fmpy import read_model_description

#: XML namespaces of SSP 1.0.
NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
}
for _prefix, _uri in NS.items():
    ET.register_namespace(_prefix, _uri)

#: The SSD's name inside the archive.
SSD_NAME = "SystemStructure.ssd"
#: MIME type of an FMI 2.0 FMU (SSP 1.0, `Component/@type`).
FMU_TYPE = "application/x-fmu-sharedlibrary"
#: SI base units of an `ssc:BaseUnit`, in the order SSP lists them.
BASE_UNITS = ("kg", "m", "s", "A", "K", "mol", "cd", "rad")


class SspError(ValueError):
    """A system that cannot be written: names the file and the element at fault."""

    def __init__(self, file: str, element: str, message: str):
        super().__init__(f"{file}: {element}: {message}")
        self.file = file
        self.element = element


@dataclass(frozen=True)
class Unit:
    """A unit as SSP defines it: its name and exponents of the SI base units, with
    `value_SI = factor * value + offset`."""

    name: str
    exponents: tuple[tuple[str, int], ...] = ()
    factor: float = 1.0
    offset: float = 0.0


#: The units of the project's FMUs, by name, in SI base units.
SI_UNITS = {
    u.name: u
    for u in (
        Unit("Pa", (("kg", 1), ("m", -1), ("s", -2))),
        Unit("Pa.s/m3", (("kg", 1), ("m", -4), ("s", -1))),
        Unit("m3/s", (("m", 3), ("s", -1))),
        Unit("m3", (("m", 3),)),
        Unit("m", (("m", 1),)),
        Unit("N", (("kg", 1), ("m", 1), ("s", -2))),
        Unit("s", (("s", 1),)),
        Unit("rad/s", (("rad", 1), ("s", -1))),
        Unit("1"),
    )
}


def si_units(*names: str) -> list[Unit]:
    """The units `names` of `SI_UNITS`, in that order."""
    return [SI_UNITS[n] for n in names]


#: Namespace of OMSimulator's system annotation (`ssc:Annotation type="org.openmodelica"`).
OMS_NS = "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd"
ET.register_namespace("oms", OMS_NS)


def oms_annotation(step: float, abs_tol: float = 1e-6, rel_tol: float = 1e-6) -> ET.Element:
    """OMSimulator's system annotation: a fixed-step master with the step (s) and tolerances.
    OMSimulator loads an SSD only with it; other engines ignore it."""
    root = ET.Element(f"{{{OMS_NS}}}Annotations")
    info = ET.SubElement(root, f"{{{OMS_NS}}}SimulationInformation")
    ET.SubElement(
        info,
        f"{{{OMS_NS}}}FixedStepMaster",
        description="oms-ma",
        stepSize=repr(step),
        absoluteTolerance=repr(abs_tol),
        relativeTolerance=repr(rel_tol),
    )
    return root


@dataclass(frozen=True)
class Connector:
    """A Real connector of a component: `name` is the FMU's variable, `kind` `input`,
    `output` or `parameter`, `unit` the unit's name (`None`: the FMU's unit of it)."""

    name: str
    kind: str
    unit: str | None = None


@dataclass(frozen=True)
class Connection:
    """`start_element.start_connector` (an output) feeds `end_element.end_connector` (an
    input)."""

    start_element: str
    start_connector: str
    end_element: str
    end_connector: str

    def describe(self) -> str:
        return (
            f'Connection startElement="{self.start_element}" '
            f'startConnector="{self.start_connector}" endElement="{self.end_element}" '
            f'endConnector="{self.end_connector}"'
        )


@dataclass(frozen=True)
class Parameter:
    """One value of a parameter set: a Real with a unit (`None`: unitless), an int or a bool."""

    name: str
    value: float | int | bool
    unit: str | None = None


@dataclass
class ParameterSet:
    """A `.ssv` file, `resources/<file>`. Its parameters are named relative to `component`
    (bound on that component's `ParameterBindings` when `bound`), or, with `component` None,
    by `<component>.<variable>` (bound on the system when `bound`). An unbound set is shipped
    for importers to apply on request."""

    name: str
    file: str
    parameters: list[Parameter]
    component: str | None = None
    bound: bool = True
    description: str | None = None


def component_sets(
    values: Sequence[Parameter], components: Iterable[str], name: str, description: str
) -> list[ParameterSet]:
    """The values of a whole system (named `<component>.<variable>`) as one bound set per
    component, `resources/<name>_<component>.ssv` (libcosim applies component bindings and
    ignores the system's)."""
    return [
        ParameterSet(
            name=f"{name}.{comp}",
            file=f"{name}_{comp}.ssv",
            parameters=[
                Parameter(p.name.partition(".")[2], p.value, p.unit)
                for p in values
                if p.name.partition(".")[0] == comp
            ],
            component=comp,
            description=f"{description}: {comp}",
        )
        for comp in components
    ]


@dataclass
class Component:
    """An FMU instance of the system: `fmu` is the file packed as `resources/<fmu.name>`."""

    name: str
    fmu: Path
    connectors: list[Connector]
    description: str | None = None


@dataclass
class System:
    """A flat SSP system and its description file."""

    name: str
    components: list[Component]
    connections: list[Connection]
    units: list[Unit] = field(default_factory=list)
    parameter_sets: list[ParameterSet] = field(default_factory=list)
    start_time: float = 0.0
    stop_time: float = 1.0
    description: str | None = None
    #: Tool annotations of the `ssd:System`: `(type, element)`, the element an ElementTree
    #: element placed inside the `ssc:Annotation` of that type.
    annotations: list[tuple[str, ET.Element]] = field(default_factory=list)
    generation_tool: str = "pcvalve.ssp"


# ------------------------------------------------------------------------------- checking


@dataclass(frozen=True)
class _Var:
    causality: str
    type: str
    unit: str | None


def _fmu_variables(comp: Component, ssp: str) -> dict[str, _Var]:
    where = f'Component name="{comp.name}" source="resources/{Path(comp.fmu).name}"'
    if not Path(comp.fmu).is_file():
        raise SspError(ssp, where, f"FMU file {comp.fmu} not found")
    try:
        md = read_model_description(str(comp.fmu), validate=False)
    except Exception as e:  # a broken zip or XML: fmpy raises several kinds
        raise SspError(ssp, where, f"cannot read the FMU's modelDescription.xml: {e}") from e
    if md.fmiVersion != "2.0" or md.coSimulation is None:
        raise SspError(ssp, where, "not an FMI 2.0 Co-Simulation FMU")
    out = {}
    for v in md.modelVariables:
        unit = v.unit if v.unit is not None else getattr(v.declaredType, "unit", None)
        out[v.name] = _Var(v.causality, v.type, unit)
    return out


def _check(system: System, ssp: str) -> dict[tuple[str, str], str | None]:
    """Checks the system; returns the unit of every connector, by (component, connector)."""
    ssd = f"{ssp}/{SSD_NAME}"
    units = {u.name for u in system.units}
    names = [c.name for c in system.components]
    for n in names:
        if names.count(n) > 1 or "." in n or not n:
            raise SspError(ssd, f'Component name="{n}"', "names must be unique, without dots")
    sources: dict[str, Path] = {}
    for c in system.components:
        known = sources.setdefault(Path(c.fmu).name, Path(c.fmu).resolve())
        if known != Path(c.fmu).resolve():
            where = f'Component name="{c.name}"'
            raise SspError(ssd, where, f"another FMU file is already named {Path(c.fmu).name}")
    connector_units: dict[tuple[str, str], str | None] = {}
    kinds: dict[tuple[str, str], str] = {}
    variables: dict[str, dict[str, _Var]] = {}
    for comp in system.components:
        var = variables[comp.name] = _fmu_variables(comp, ssp)
        for con in comp.connectors:
            where = f'Component name="{comp.name}"/Connector name="{con.name}"'
            v = var.get(con.name)
            if v is None:
                raise SspError(ssd, where, f"{Path(comp.fmu).name} has no variable {con.name}")
            if v.type != "Real":
                raise SspError(ssd, where, f"only Real connectors are written, not {v.type}")
            if con.kind != v.causality:
                raise SspError(
                    ssd, where, f"kind {con.kind} but the FMU's causality is {v.causality}"
                )
            unit = con.unit if con.unit is not None else v.unit
            if con.unit is not None and v.unit is not None and con.unit != v.unit:
                raise SspError(
                    ssd, where, f"unit mismatch: connector in {con.unit}, the FMU's in {v.unit}"
                )
            if unit is not None and unit not in units:
                raise SspError(ssd, where, f"unit {unit} is not among the system's Units")
            if (comp.name, con.name) in kinds:
                raise SspError(ssd, where, "declared twice")
            connector_units[(comp.name, con.name)] = unit
            kinds[(comp.name, con.name)] = con.kind
    fed: dict[tuple[str, str], Connection] = {}
    for c in system.connections:
        where = c.describe()
        for element, connector, kind in (
            (c.start_element, c.start_connector, "output"),
            (c.end_element, c.end_connector, "input"),
        ):
            if element not in names:
                raise SspError(ssd, where, f"unknown element {element}")
            k = kinds.get((element, connector))
            if k is None:
                raise SspError(ssd, where, f"unknown connector {element}.{connector}")
            if k != kind:
                raise SspError(ssd, where, f"{element}.{connector} is an {k}, not an {kind}")
        a = connector_units[(c.start_element, c.start_connector)]
        b = connector_units[(c.end_element, c.end_connector)]
        if a != b:
            raise SspError(ssd, where, f"unit mismatch: {a} into {b}")
        end = (c.end_element, c.end_connector)
        if end in fed:
            raise SspError(ssd, where, f"input {end[0]}.{end[1]} already fed")
        fed[end] = c
    files = [ps.file for ps in system.parameter_sets]
    for ps in system.parameter_sets:
        ssv = f"{ssp}/resources/{ps.file}"
        if files.count(ps.file) > 1 or not ps.file.endswith(".ssv"):
            raise SspError(ssv, "ParameterSet", "file names must be unique and end in .ssv")
        if ps.component is not None and ps.component not in names:
            raise SspError(ssv, f'ParameterSet name="{ps.name}"', f"unknown {ps.component}")
        for p in ps.parameters:
            where = f'Parameter name="{p.name}"'
            comp_name, var_name = (
                (ps.component, p.name) if ps.component else p.name.partition(".")[::2]
            )
            if comp_name not in variables:
                raise SspError(ssv, where, f"unknown element {comp_name}")
            v = variables[comp_name].get(var_name)
            if v is None or v.causality not in ("parameter", "input"):
                raise SspError(ssv, where, f"{comp_name} has no parameter or input {var_name}")
            if v.type == "Real" and p.unit is not None and v.unit is not None:
                if p.unit != v.unit:
                    raise SspError(ssv, where, f"unit mismatch: {p.unit}, the FMU's {v.unit}")
            if p.unit is not None and p.unit not in units:
                raise SspError(ssv, where, f"unit {p.unit} is not among the set's Units")
            if v.type == "Real" and isinstance(p.value, bool):
                raise SspError(ssv, where, "a Boolean value for a Real")
    return connector_units


# ------------------------------------------------------------------------------- writing


def _q(prefix: str, tag: str) -> str:
    return f"{{{NS[prefix]}}}{tag}"


def _num(x: float) -> str:
    return repr(float(x))


def _units_element(parent: ET.Element, prefix: str, units: Iterable[Unit]) -> None:
    units = list(units)
    if not units:
        return
    el = ET.SubElement(parent, _q(prefix, "Units"))
    for u in units:
        ue = ET.SubElement(el, _q("ssc", "Unit"), name=u.name)
        attrs = {k: str(v) for k, v in u.exponents if v != 0}
        if u.factor != 1.0:
            attrs["factor"] = _num(u.factor)
        if u.offset != 0.0:
            attrs["offset"] = _num(u.offset)
        ET.SubElement(ue, _q("ssc", "BaseUnit"), attrs)


def _binding(parent: ET.Element, ps: ParameterSet) -> None:
    bindings = parent.find(_q("ssd", "ParameterBindings"))
    if bindings is None:
        bindings = ET.SubElement(parent, _q("ssd", "ParameterBindings"))
    ET.SubElement(
        bindings,
        _q("ssd", "ParameterBinding"),
        {"type": "application/x-ssp-parameter-set", "source": f"resources/{ps.file}"},
    )


def ssd_xml(system: System, connector_units: dict[tuple[str, str], str | None]) -> bytes:
    """`SystemStructure.ssd` of a checked system."""
    root = ET.Element(
        _q("ssd", "SystemStructureDescription"),
        {"version": "1.0", "name": system.name, "generationTool": system.generation_tool},
    )
    sysel = ET.SubElement(root, _q("ssd", "System"), name=system.name)
    if system.description:
        sysel.set("description", system.description)
    for ps in system.parameter_sets:
        if ps.bound and ps.component is None:
            _binding(sysel, ps)
    elements = ET.SubElement(sysel, _q("ssd", "Elements"))
    for comp in system.components:
        ce = ET.SubElement(
            elements,
            _q("ssd", "Component"),
            {"name": comp.name, "type": FMU_TYPE, "source": f"resources/{Path(comp.fmu).name}"},
        )
        if comp.description:
            ce.set("description", comp.description)
        if comp.connectors:
            cons = ET.SubElement(ce, _q("ssd", "Connectors"))
            for con in comp.connectors:
                c = ET.SubElement(cons, _q("ssd", "Connector"), name=con.name, kind=con.kind)
                unit = connector_units[(comp.name, con.name)]
                ET.SubElement(c, _q("ssc", "Real"), {"unit": unit} if unit else {})
        for ps in system.parameter_sets:
            if ps.bound and ps.component == comp.name:
                _binding(ce, ps)
    if system.connections:
        cons = ET.SubElement(sysel, _q("ssd", "Connections"))
        for c in system.connections:
            ET.SubElement(
                cons,
                _q("ssd", "Connection"),
                startElement=c.start_element,
                startConnector=c.start_connector,
                endElement=c.end_element,
                endConnector=c.end_connector,
            )
    if system.annotations:
        ann = ET.SubElement(sysel, _q("ssd", "Annotations"))
        for kind, content in system.annotations:
            a = ET.SubElement(ann, _q("ssc", "Annotation"), type=kind)
            a.append(content)
    _units_element(root, "ssd", system.units)
    ET.SubElement(
        root,
        _q("ssd", "DefaultExperiment"),
        startTime=_num(system.start_time),
        stopTime=_num(system.stop_time),
    )
    return _serialize(root)


def ssv_xml(ps: ParameterSet, units: Sequence[Unit]) -> bytes:
    """The `.ssv` file of a parameter set (with the Units its values name)."""
    root = ET.Element(_q("ssv", "ParameterSet"), {"version": "1.0", "name": ps.name})
    if ps.description:
        root.set("description", ps.description)
    params = ET.SubElement(root, _q("ssv", "Parameters"))
    for p in ps.parameters:
        pe = ET.SubElement(params, _q("ssv", "Parameter"), name=p.name)
        if isinstance(p.value, bool):
            ET.SubElement(pe, _q("ssv", "Boolean"), value="true" if p.value else "false")
        elif isinstance(p.value, int):
            ET.SubElement(pe, _q("ssv", "Integer"), value=str(p.value))
        else:
            attrs = {"value": _num(p.value)}
            if p.unit is not None:
                attrs["unit"] = p.unit
            ET.SubElement(pe, _q("ssv", "Real"), attrs)
    used = {p.unit for p in ps.parameters if p.unit is not None}
    _units_element(root, "ssv", [u for u in units if u.name in used])
    return _serialize(root)


def _serialize(root: ET.Element) -> bytes:
    ET.indent(root, space="  ")
    buf = io.BytesIO()
    ET.ElementTree(root).write(buf, encoding="UTF-8", xml_declaration=True)
    return buf.getvalue() + b"\n"


def write_ssp(system: System, path: Path) -> Path:
    """Checks `system` and writes it as the SSP archive `path` (atomically: a temporary file
    beside it, renamed when complete). Raises `SspError` before writing anything if the system
    is faulty."""
    path = Path(path)
    connector_units = _check(system, path.name)
    files = {SSD_NAME: ssd_xml(system, connector_units)}
    for ps in system.parameter_sets:
        files[f"resources/{ps.file}"] = ssv_xml(ps, system.units)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as f, zipfile.ZipFile(f, "w", zipfile.ZIP_DEFLATED) as z:
            for name, data in files.items():
                z.writestr(_entry(name), data)
            # FMUs are zip files already: stored, not compressed again; each file once.
            fmus = {Path(c.fmu).name: Path(c.fmu) for c in system.components}
            for name, fmu in fmus.items():
                info = _entry(f"resources/{name}")
                info.compress_type = zipfile.ZIP_STORED
                z.writestr(info, fmu.read_bytes())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def _entry(name: str) -> zipfile.ZipInfo:
    """A zip entry with a fixed time stamp (two writes of one system give the same bytes)."""
    info = zipfile.ZipInfo(name, date_time=(2020, 1, 1, 0, 0, 0))
    info.compress_type = zipfile.ZIP_DEFLATED
    return info
