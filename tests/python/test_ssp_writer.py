"""The generic SSP writer (`pcvalve.ssp.writer`) on the rig's FMUs: what it writes is valid
SSP 1.0, and a faulty system is refused with a message naming the file and the element, with
nothing written."""

from __future__ import annotations

import copy
import zipfile
from pathlib import Path

import pytest
from lxml import etree

from pcvalve import paths
from pcvalve.ssp import writer as w
from pcvalve.ssp.validate import schema_errors

UNITS = [
    w.Unit("Pa", (("kg", 1), ("m", -1), ("s", -2))),
    w.Unit("m3/s", (("m", 3), ("s", -1))),
    w.Unit("N", (("kg", 1), ("m", 1), ("s", -2))),
]


def small_system() -> w.System:
    """The node and the bypass: the node's pressure into the bypass, its flow back."""
    node = w.Component(
        "node",
        paths.require_fmu(paths.fmu_path("Accumulator")),
        [w.Connector("p", "output"), w.Connector("q_out2", "input")],
    )
    bypass = w.Component(
        "bypass",
        paths.require_fmu(paths.fmu_path("NeedleValve")),
        [w.Connector("p_u", "input"), w.Connector("q", "output", "m3/s")],
    )
    return w.System(
        name="Small",
        components=[node, bypass],
        connections=[
            w.Connection("node", "p", "bypass", "p_u"),
            w.Connection("bypass", "q", "node", "q_out2"),
        ],
        units=UNITS,
        parameter_sets=[
            w.ParameterSet("open", "open.ssv", [w.Parameter("opening", 0.5)], component="bypass"),
            w.ParameterSet("start", "start.ssv", [w.Parameter("node.init.p", 2e5, "Pa")]),
        ],
        stop_time=0.5,
    )


def test_the_written_archive_is_valid_and_complete(tmp_path):
    path = w.write_ssp(small_system(), tmp_path / "small.ssp")
    assert schema_errors(path) == []
    with zipfile.ZipFile(path) as z:
        names = set(z.namelist())
        ssd = etree.fromstring(z.read(w.SSD_NAME))
    assert names == {
        w.SSD_NAME,
        "resources/Accumulator.fmu",
        "resources/NeedleValve.fmu",
        "resources/open.ssv",
        "resources/start.ssv",
    }
    ns = {"ssd": w.NS["ssd"], "ssc": w.NS["ssc"]}
    # The connector's unit comes from the FMU where the system gives none.
    (unit,) = ssd.xpath(
        "//ssd:Component[@name='node']//ssd:Connector[@name='p']/ssc:Real/@unit", namespaces=ns
    )
    assert unit == "Pa"
    # A component's set is bound on the component, a system's on the system.
    assert ssd.xpath(
        "//ssd:Component[@name='bypass']/ssd:ParameterBindings/ssd:ParameterBinding/@source",
        namespaces=ns,
    ) == ["resources/open.ssv"]
    assert ssd.xpath(
        "/*/ssd:System/ssd:ParameterBindings/ssd:ParameterBinding/@source", namespaces=ns
    ) == ["resources/start.ssv"]
    assert len(ssd.xpath("//ssd:Connection", namespaces=ns)) == 2


def test_two_writes_give_the_same_bytes(tmp_path):
    a = w.write_ssp(small_system(), tmp_path / "a.ssp").read_bytes()
    b = w.write_ssp(small_system(), tmp_path / "b.ssp").read_bytes()
    assert a == b


def _missing_fmu(s: w.System) -> None:
    s.components[1].fmu = Path(s.components[1].fmu).with_name("Missing.fmu")


def _unknown_connector(s: w.System) -> None:
    s.connections.append(w.Connection("node", "p", "bypass", "p_dd"))


def _unit_mismatch(s: w.System) -> None:
    s.components[0].connectors[0] = w.Connector("p", "output", "m3/s")


def _connection_unit_mismatch(s: w.System) -> None:
    s.connections[1] = w.Connection("node", "p", "node", "q_out2")


def _parameter_unit_mismatch(s: w.System) -> None:
    s.parameter_sets[1].parameters[0] = w.Parameter("node.init.p", 2e5, "N")


def _undeclared_variable(s: w.System) -> None:
    s.components[1].connectors.append(w.Connector("flow", "output"))


@pytest.mark.parametrize(
    "fault, file, element, words",
    [
        (_missing_fmu, "broken.ssp", 'Component name="bypass"', "Missing.fmu not found"),
        (
            _unknown_connector,
            "broken.ssp/SystemStructure.ssd",
            'endConnector="p_dd"',
            "unknown connector bypass.p_dd",
        ),
        (
            _unit_mismatch,
            "broken.ssp/SystemStructure.ssd",
            'Component name="node"/Connector name="p"',
            "unit mismatch",
        ),
        (
            _connection_unit_mismatch,
            "broken.ssp/SystemStructure.ssd",
            'startConnector="p" endElement="node" endConnector="q_out2"',
            "unit mismatch: Pa into m3/s",
        ),
        (
            _parameter_unit_mismatch,
            "broken.ssp/resources/start.ssv",
            'Parameter name="node.init.p"',
            "unit mismatch",
        ),
        (
            _undeclared_variable,
            "broken.ssp/SystemStructure.ssd",
            'Connector name="flow"',
            "NeedleValve.fmu has no variable flow",
        ),
    ],
)
def test_a_faulty_system_is_refused_and_nothing_is_written(tmp_path, fault, file, element, words):
    target = tmp_path / "broken.ssp"
    target.write_bytes(b"the previous file")
    system = copy.deepcopy(small_system())
    fault(system)
    with pytest.raises(w.SspError) as e:
        w.write_ssp(system, target)
    assert e.value.file == file
    assert element in e.value.element
    assert words in str(e.value)
    assert target.read_bytes() == b"the previous file"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["broken.ssp"]
