"""Units and the paper's fixed test conditions.

The FMU works in SI with absolute pressures. The paper plots gauge pressures in MPa and flows
in L/min; names here carry their unit (`_pa`, `_mpa`, `_lpm`, `_m3s`, `_m`, `_um`, `_s`, `_ms`).
"""

import numpy as np

#: Atmospheric pressure, Pa: the paper's "0 MPa" outlet.
P_ATM_PA = 101_325.0
#: One L/min in m^3/s.
M3S_PER_LPM = 1e-3 / 60.0
#: The paper's reference flows (Fig. 5, 8-14), L/min.
REFERENCE_FLOWS_LPM = (2.7, 5.0, 10.0, 15.0)
#: Inlet-outlet pressure difference at which a reference flow is set, Pa (2 MPa, MODEL.md).
DP_SETTING_PA = 2e6
#: Upper end of the paper's pressure range, Pa (14 MPa).
DP_MAX_PA = 14e6
#: The paper's operating range of the valve (abstract: 1 - 14 MPa), Pa.
DP_OPERATING_PA = (1e6, 14e6)


def lpm(q_m3s):
    """Flow in L/min from m^3/s (scalars or arrays)."""
    return np.asarray(q_m3s) / M3S_PER_LPM


def m3s(q_lpm):
    """Flow in m^3/s from L/min."""
    return np.asarray(q_lpm) * M3S_PER_LPM


def gauge_mpa(p_abs_pa):
    """Gauge pressure in MPa from an absolute pressure in Pa."""
    return (np.asarray(p_abs_pa) - P_ATM_PA) * 1e-6


def abs_pa(dp_gauge_pa):
    """Absolute pressure in Pa from a gauge pressure in Pa (outlet at atmosphere)."""
    return P_ATM_PA + dp_gauge_pa


def ref_label(q_ref_lpm):
    """Legend label of a reference flow, e.g. `15 L/min`."""
    return f"{q_ref_lpm:g} L/min"
