"""The rig with the PC valve (and the node, pump and bypass) as Model Exchange in ONE solver
(``rig.monolithic``: scipy's Radau over the FMUs' Model Exchange functions) against the
Jacobian-coupled Co-Simulation rig (``rig.master``, scheme ``jacobian``), on the first 0.1 s of
the coupling study's scenario: the bypass closes from 20 ms, the node pressure rises from 0.33
to 0.9 MPa, the valve leaves its left stop near 0.5 MPa (an event), the pump's ripple runs
through everything (port events).

The tolerance, derived: the monolithic run has no coupling error, only its solver's (``rtol``
1e-7 with ``atol = rtol * nominal``); the Co-Simulation rig has the coupling error of its
communication step ``h``, which is of second order (``test_rig_coupling``). With ``CS(h)`` and
``CS(h/2)`` the error of ``CS(h/2)`` is about ``|CS(h) - CS(h/2)| / 3``. A signal agrees when
``max |ME - CS(h/2)| <= max |CS(h) - CS(h/2)| + 10 rtol max |CS(h/2)|``: three times the
estimated coupling error (the estimate is pointwise only roughly exact under the ripple), plus
ten times the solver's relative tolerance of the signal's size. Measured: 58 Pa of 226 Pa in
``p``, 2.1e-8 of 8.8e-8 m3/s in ``q_d``, 4.6 nm of 15 nm in ``x``.
"""

from __future__ import annotations

import numpy as np
import pytest

from pcvalve.rig.master import Master
from pcvalve.rig.monolithic import MonolithicRig
from pcvalve.rig.study import Scenario
from pcvalve.rig.system import RigSetup

SCENARIO = Scenario(t_end=0.1)
#: Communication steps of the two Co-Simulation runs, s.
H = 2e-5
#: Output times, s.
T_OUT = np.linspace(0.0, SCENARIO.t_end, 101)
RTOL = 1e-7
SIGNALS = ("p", "q_d", "x")


@pytest.fixture(scope="module")
def runs():
    opening = SCENARIO.opening()
    with MonolithicRig(RigSetup(), opening) as rig:
        me = rig.run(SCENARIO.t_end, T_OUT, breakpoints=(SCENARIO.t0, SCENARIO.t1), rtol=RTOL)
    cs = {}
    for h in (H, H / 2):
        trace = Master(RigSetup(), "jacobian", h).run(SCENARIO.t_end, opening)
        assert trace.ok, trace.failure
        at = np.rint(T_OUT / h).astype(int)
        cs[h] = {name: trace[name][at] for name in SIGNALS}
    return me, cs


def test_the_one_solver_rig_agrees_with_the_jacobian_coupled_rig(runs):
    me, cs = runs
    np.testing.assert_allclose(me["t"], T_OUT)
    fine, coarse = cs[H / 2], cs[H]
    for name in SIGNALS:
        coupling = np.abs(coarse[name] - fine[name]).max()
        tol = coupling + 10 * RTOL * np.abs(fine[name]).max()
        diff = np.abs(me[name] - fine[name]).max()
        print(f"{name}: max |ME - CS(h/2)| = {diff:.3g}, tolerance {tol:.3g}")
        assert diff <= tol, (name, diff, tol)
        # The tolerance is small against the signal: the comparison means something.
        assert tol < 2e-3 * np.ptp(fine[name]), (name, tol, np.ptp(fine[name]))


def test_the_valve_leaves_its_stop_and_events_are_handled(runs):
    me, _ = runs
    # At rest on the left stop at first, regulating at the end; the events in between (the
    # valve's break-away and the pump's ports) were each iterated.
    assert me["x"][0] == pytest.approx(0.0, abs=1e-12)
    assert me["x"][-1] > 0.2e-3
    assert np.all(me["x"] >= -1e-9)
    assert me.events >= 3
