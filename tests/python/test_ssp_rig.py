"""The rig's SSP file (`pcvalve.ssp.rig`): valid SSP 1.0, the rig's connections with units, run
by fmpy's SSP runner and libcosim's SSP loader in agreement with the project's fmpy master, the
volume balance closed in each engine, and each configuration set changing what it should.

The runs use a shortened sweep below the accumulator's precharge (0.23 to 0.9 MPa gauge and
back in 0.46 s, where the node is the line alone and follows the bypass at once); the full
sweep's file and comparison are `make demo`'s (`python -m pcvalve.ssp`).

Tolerances:

- libcosim and the fmpy master run the same scheme (Jacobi zero-order hold) at the same step
  from the same state; they differ only in the last bits of what they hand the FMUs (time as
  integer nanoseconds against ``k h``, the table evaluated by the FMU against numpy), which the
  valve's and the node's adaptive integrators (relative tolerance 1e-6) may turn into
  differences of their tolerance. Limit: 10 times it, 1e-5 of each signal's largest value.
- fmpy's runner starts every connector at 0, so its first step runs with zero inputs (the
  bypass closed, 0 Pa at the valves). The disturbance decays as the node's explicit coupling
  mode ``|z| = sqrt(h / h_limit)`` per step, 0.58 at 20 us against the 59 us limit: below 1e-6
  after 26 steps (0.5 ms). Compared from 5 ms on, with the same 1e-5, in the default
  configuration, where the valve starts on its stop (where it already regulates, the spool's
  own settling takes longer; docs/RIG.md).
- Volume balance: in a Jacobi exchange the node integrates the flows of the step before, so
  the balance is off by at most one step's flow volume ``h (q_pump + q_u + q_bp)`` at any point,
  and never drifts; fmpy's first step adds the pump's first-step volume that no input saw.
"""

from __future__ import annotations

import zipfile

import numpy as np
import pytest
from lxml import etree

from pcvalve.rig.analysis import volume_balance
from pcvalve.rig.system import Sweep
from pcvalve.ssp import engines, rig
from pcvalve.ssp import writer as w
from pcvalve.ssp.validate import schema_errors
from pcvalve.units import P_ATM_PA, PA_PER_MPA, lpm

PLAN = Sweep(p_peak_gauge=0.9e6, t_settle=0.02, t_ramp=0.2, t_hold=0.02, t_end_hold=0.02)
H = rig.STEP
TOLERANCE = 1e-5
T_SETTLED = 5e-3
NS = {"ssd": w.NS["ssd"], "ssc": w.NS["ssc"], "oms": rig.OMS_NS}


@pytest.fixture(scope="module")
def ssp(tmp_path_factory):
    return rig.write(tmp_path_factory.mktemp("ssp") / rig.SSP_NAME, plan=PLAN)


@pytest.fixture(scope="module")
def ssd(ssp):
    with zipfile.ZipFile(ssp) as z:
        return etree.fromstring(z.read(w.SSD_NAME))


def config(name: str) -> rig.Configuration:
    return next(c for c in rig.configurations() if c.name == name)


# ------------------------------------------------------------------------------ the file


def test_the_archive_validates_and_a_broken_copy_does_not(ssp, tmp_path):
    assert schema_errors(ssp) == []
    broken = tmp_path / "broken.ssp"
    with zipfile.ZipFile(ssp) as src, zipfile.ZipFile(broken, "w") as dst:
        for item in src.infolist():
            data = src.read(item)
            if item.filename == w.SSD_NAME:
                # A connection without its end connector, which the schema requires.
                data = data.replace(b'endConnector="q_in"', b"", 1)
            dst.writestr(item, data)
    errors = schema_errors(broken)
    assert len(errors) == 1
    assert errors[0].startswith("SystemStructure.ssd: line ") and "endConnector" in errors[0]


def test_the_system_is_flat_with_every_connection_and_units(ssd):
    system = ssd.find("ssd:System", NS)
    assert system.find("ssd:Elements/ssd:System", NS) is None
    components = system.findall("ssd:Elements/ssd:Component", NS)
    assert {c.get("name"): c.get("source") for c in components} == {
        name: f"resources/{ident}.fmu" for name, ident in rig.COMPONENTS.items()
    }
    pairs = {
        (c.get("startElement"), c.get("startConnector"), c.get("endElement"), c.get("endConnector"))
        for c in system.iterfind("ssd:Connections/ssd:Connection", NS)
    }
    assert pairs == {
        ("node", "p", "pump", "p"),
        ("node", "p", "valve", "p_u"),
        ("node", "p", "bypass", "p_u"),
        ("pump", "q", "node", "q_in"),
        ("valve", "q_u", "node", "q_out1"),
        ("bypass", "q", "node", "q_out2"),
        ("schedule", "y", "bypass", "opening"),
        ("tank", "y", "valve", "p_d"),
        ("tank", "y", "bypass", "p_d"),
    }
    unit = {
        (c.get("name"), k.get("name")): k.find("ssc:Real", NS).get("unit")
        for c in components
        for k in c.iterfind("ssd:Connectors/ssd:Connector", NS)
    }
    for a, b, c, d in pairs:
        assert unit[(a, b)] == unit[(c, d)]
    assert unit[("node", "p")] == "Pa" and unit[("tank", "y")] == "Pa"
    assert unit[("pump", "q")] == "m3/s" and unit[("schedule", "y")] == "1"
    defined = {u.get("name") for u in ssd.iterfind("ssd:Units/ssc:Unit", NS)}
    assert set(unit.values()) <= defined
    # Parameters only through .ssv files, no parameter mapping.
    assert not ssd.xpath("//ssd:ParameterMapping", namespaces=NS)
    sources = ssd.xpath("//ssd:Component/ssd:ParameterBindings/*/@source", namespaces=NS)
    assert sorted(sources) == sorted(f"resources/Rig_{c}.ssv" for c in rig.COMPONENTS)


def test_default_experiment_and_the_openmodelica_annotation(ssd):
    exp = ssd.find("ssd:DefaultExperiment", NS)
    assert float(exp.get("startTime")) == 0.0
    assert float(exp.get("stopTime")) == pytest.approx(PLAN.duration)
    (ann,) = ssd.findall("ssd:System/ssd:Annotations/ssc:Annotation", NS)
    assert ann.get("type") == "org.openmodelica"
    master = ann.find("oms:Annotations/oms:SimulationInformation/oms:FixedStepMaster", NS)
    assert master.get("description") == "oms-ma"
    assert float(master.get("stepSize")) == H
    assert float(master.get("absoluteTolerance")) > 0 and float(master.get("relativeTolerance")) > 0


def test_the_schedule_follows_the_steady_openings(ssp):
    values = engines.bound_parameter_set(ssp)
    n = values["schedule.n"]
    t = [values[f"schedule.t_{i}"] for i in range(1, n + 1)]
    s = [values[f"schedule.y_{i}"] for i in range(1, n + 1)]
    assert n == 2 * rig.LEVELS + 3 <= 32
    assert np.all(np.diff(t) > 0) and t[-1] == pytest.approx(PLAN.duration - PLAN.t_end_hold)
    assert s[0] == s[1] == s[-1] == 1.0
    # Closing on the rising ramp, opening on the falling one, symmetric about the hold.
    rise, fall = s[2 : rig.LEVELS + 2], s[rig.LEVELS + 2 :]
    assert fall[0] == rise[-1]
    assert np.all(np.diff(rise) < 0) and np.all(np.diff(fall) > 0)
    np.testing.assert_allclose(fall[1:-1], rise[-2::-1], rtol=1e-12)
    assert values["node.init.p"] == values["valve.p_u"] == values["pump.p"]
    assert values["tank.y_1"] == values["valve.p_d"] == P_ATM_PA


def test_the_default_set_is_shipped_whole_as_bound(ssp):
    assert engines.bound_parameter_set(ssp) == rig.read_parameter_set(ssp, "Rig.ssv")


def test_a_missing_fmu_is_refused_naming_the_component(tmp_path):
    empty = tmp_path / "fmus"
    empty.mkdir()
    target = tmp_path / rig.SSP_NAME
    with pytest.raises(w.SspError, match=r'Component name="pump".*PistonPump.fmu not found'):
        rig.write(target, plan=PLAN, fmus=empty)
    assert list(tmp_path.iterdir()) == [empty]


# ------------------------------------------------------------------------------ the engines


@pytest.fixture(scope="module")
def runs(ssp):
    t_end = PLAN.duration
    master = engines.run_master(engines.bound_parameter_set(ssp), config("Rig"), t_end, H)
    # The master records the start too; the engines from the first step on.
    ref = {k: v[1:] for k, v in master.data.items()}
    return {
        "master": ref,
        "fmpy": engines.run_fmpy(ssp, t_end, H),
        "libcosim": engines.run_libcosim(ssp, t_end, H),
    }


def test_the_engines_ran_the_sweep(runs):
    n = int(round(PLAN.duration / H))
    for name, d in runs.items():
        assert len(d["t"]) == n, name
        np.testing.assert_allclose(d["t"], runs["master"]["t"], rtol=0, atol=1e-12)
        p = (d["p"] - P_ATM_PA) / PA_PER_MPA
        assert p[0] < 0.3 and p.max() > 0.85 and p[-1] < 0.3, name


@pytest.mark.parametrize("engine", ["fmpy", "libcosim"])
@pytest.mark.parametrize("signal", ["p", "q_u", "q_d", "q_bp"])
def test_the_engines_agree_with_the_fmpy_master(runs, engine, signal):
    ref, d = runs["master"], runs[engine]
    keep = ref["t"] >= (T_SETTLED if engine == "fmpy" else 0.0)
    diff = np.abs(d[signal][keep] - ref[signal][keep]).max() / np.abs(ref[signal]).max()
    assert diff < TOLERANCE, (engine, signal, diff)


def test_fmpy_starts_with_zero_inputs_and_settles(runs):
    """What the tolerance's start window is for: the first step does differ."""
    ref, d = runs["master"], runs["fmpy"]
    first = abs(d["p"][1] - ref["p"][1]) / ref["p"].max()
    assert first > 100 * TOLERANCE


@pytest.mark.parametrize("engine", ["master", "fmpy", "libcosim"])
def test_the_volume_balance_closes_in_each_engine(runs, engine):
    d = runs[engine]
    r = volume_balance(d)
    one_step = H * np.max(np.abs(d["q_pump"]) + np.abs(d["q_u"]) + np.abs(d["q_bp"]))
    if engine == "fmpy":
        # The pump's first step, which no input saw, stays missing.
        r = r - H * d["q_pump"][0]
    assert np.abs(r).max() < one_step, (engine, np.abs(r).max(), one_step)
    # No drift: the second half's mean residual is as small as the first half's bound.
    assert abs(np.mean(r[len(r) // 2 :])) < 0.5 * one_step


# ------------------------------------------------------------------------------ the sets


@pytest.fixture(scope="module")
def config_runs(ssp):
    """fmpy's SSP runner with each configuration set that differs from the default."""
    names = ("ring_uhmwpe", "ring_oring_slipper", "damper_20um", "damper_40um")
    names += ("flow_2p7Lpm", "flow_5Lpm", "flow_10Lpm")
    runs = {n: engines.run_fmpy(ssp, PLAN.duration, H, config(n).file) for n in names}
    runs["ssp"] = ssp
    return runs


def ssp_file(config_runs):
    return config_runs["ssp"]


def _loop_width(d) -> tuple[float, float]:
    """Mean rising-minus-falling outlet flow (L/min) and falling-minus-rising spool position
    (m) over 0.6 to 0.85 MPa gauge."""
    p = (d["p"] - P_ATM_PA) / PA_PER_MPA
    t = d["t"]
    up = (t > PLAN.t_settle) & (t < PLAN.rising_until)
    down = (t > PLAN.falling_from) & (t < PLAN.falling_from + PLAN.t_ramp)
    grid = np.linspace(0.6, 0.85, 26)

    def leg(mask, y):
        order = np.argsort(p[mask])
        return np.interp(grid, p[mask][order], y[mask][order])

    q = lpm(d["q_d"])
    return (
        float(np.mean(leg(up, q) - leg(down, q))),
        float(np.mean(leg(down, d["x"]) - leg(up, d["x"]))),
    )


def test_the_reference_flow_sets_set_the_held_flow(runs, config_runs):
    for name, q_ref in (("flow_2p7Lpm", 2.7), ("flow_5Lpm", 5.0), ("flow_10Lpm", 10.0)):
        d = config_runs[name]
        hold = (d["t"] > PLAN.rising_until) & (d["t"] < PLAN.falling_from)
        q = float(np.mean(lpm(d["q_d"][hold])))
        assert abs(q / q_ref - 1) < 0.02, (name, q)
    d = runs["fmpy"]
    hold = (d["t"] > PLAN.rising_until) & (d["t"] < PLAN.falling_from)
    assert abs(np.mean(lpm(d["q_d"][hold])) / 15.0 - 1) < 0.02


def test_the_damper_sets_damp_the_spool(runs, config_runs):
    runs_by_clearance = {
        20: config_runs["damper_20um"],
        30: runs["fmpy"],
        40: config_runs["damper_40um"],
    }
    speed = {um: float(np.abs(np.diff(d["x"])).max() / H) for um, d in runs_by_clearance.items()}
    # The damping goes as the inverse cube of the clearance: a narrower one, a slower spool.
    assert speed[20] < 0.7 * speed[30] and speed[30] < 0.7 * speed[40], speed


def test_the_ring_sets_widen_the_loop_with_their_friction(runs, config_runs):
    f_uhmwpe = config("ring_uhmwpe").valve["pc.F_c"]
    f_oring = config("ring_oring_slipper").valve["pc.F_c"]
    assert 0 < f_uhmwpe < f_oring
    none_q, none_x = _loop_width(runs["fmpy"])
    uhmwpe_q, uhmwpe_x = _loop_width(config_runs["ring_uhmwpe"])
    oring_q, oring_x = _loop_width(config_runs["ring_oring_slipper"])
    # A fast sweep: most of the loop is the spool's lag; friction adds to it.
    assert none_q < uhmwpe_q < oring_q and oring_q > 1.03 * none_q
    assert none_x < uhmwpe_x < oring_x and oring_x > 1.1 * none_x


def test_libcosim_applies_a_configuration_set(config_runs):
    """libcosim reads only the bound sets; `engines.run_libcosim` sets another configuration's
    values as initial values on top. It then runs as the fmpy master with that configuration
    (to the end of the hold at the peak)."""
    t_end = PLAN.falling_from
    ssp = ssp_file(config_runs)
    cfg = config("flow_5Lpm")
    lc = engines.run_libcosim(ssp, t_end, H, cfg.file)
    master = engines.run_master(rig.read_parameter_set(ssp, cfg.file), cfg, t_end, H)
    ref = {k: v[1:] for k, v in master.data.items()}
    for signal in ("p", "q_u", "q_d"):
        diff = np.abs(lc[signal] - ref[signal]).max() / np.abs(ref[signal]).max()
        assert diff < TOLERANCE, (signal, diff)
    hold = lc["t"] > PLAN.rising_until
    assert abs(np.mean(lpm(lc["q_d"][hold])) / 5.0 - 1) < 0.02
