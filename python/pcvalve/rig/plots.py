"""Figures of the rig report (matplotlib, written as PNG files)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from ..units import M3S_PER_LPM, P_ATM_PA, PA_PER_MPA  # noqa: E402
from .analysis import Characteristic, flowmeter, pump_revolution_s, volume_balance  # noqa: E402
from .master import SCHEMES, Trace  # noqa: E402
from .study import Study  # noqa: E402

COLOURS = {"zoh-lc": "tab:red", "zoh": "tab:orange", "extrap": "tab:green", "jacobian": "tab:blue"}


def _save(fig, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _save_with_legends(fig, ax, title: str, path: Path) -> Path:
    """Grid and legend in every panel, `title` over the first, then `_save`."""
    for a in ax:
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    ax[0].set_title(title)
    return _save(fig, path)


def sweep_traces(sweeps: dict[float, Trace], path: Path) -> Path:
    """Pressure, opening, flows and spool position over time for each friction force."""
    fig, ax = plt.subplots(4, 1, figsize=(9, 10), sharex=True)
    window = pump_revolution_s()
    for f_c, tr in sweeps.items():
        t = tr["t"]
        label = f"F_c = {f_c:g} N"
        ax[0].plot(t, (tr["p"] - P_ATM_PA) / PA_PER_MPA, label=label)
        ax[1].plot(t, tr["opening"], label=label)
        ax[2].plot(
            t, flowmeter(t, tr["q_d"], window) / M3S_PER_LPM, label=f"valve outlet q_d, {label}"
        )
        ax[3].plot(t, tr["x"] * 1e3, label=label)
    tr = next(iter(sweeps.values()))
    t = tr["t"]
    ax[2].plot(
        t, flowmeter(t, tr["q_pump"], window) / M3S_PER_LPM, "k--", lw=1, label="pump delivery"
    )
    ax[2].plot(t, flowmeter(t, tr["q_bp"], window) / M3S_PER_LPM, "k:", lw=1, label="bypass")
    ax[0].set_ylabel("inlet pressure, MPa gauge")
    ax[1].set_ylabel("bypass opening")
    ax[2].set_ylabel("flow, L/min\n(mean over a revolution)")
    ax[3].set_ylabel("spool x, mm")
    ax[3].set_xlabel("time, s")
    for a in ax:
        a.grid(alpha=0.3)
    ax[0].legend()
    ax[2].legend(fontsize=8, ncol=2, loc="lower center")
    ax[0].set_title("The rig's bypass sweep (jacobian coupling, h = %g ms)" % (tr.h * 1e3))
    return _save(fig, path)


def characteristics(
    sweeps: dict[float, Trace],
    chars: dict[float, Characteristic],
    rising_until: float,
    falling_from: float,
    path: Path,
) -> Path:
    """Outlet flow against inlet pressure, rising and falling, as in the paper's Fig. 8 to 10."""
    fig, ax = plt.subplots(figsize=(8, 5.5))
    window = pump_revolution_s()
    for (f_c, tr), colour in zip(
        sweeps.items(), ("tab:blue", "tab:red", "tab:green"), strict=False
    ):
        t = tr["t"]
        p = (flowmeter(t, tr["p"], window) - P_ATM_PA) / PA_PER_MPA
        q = flowmeter(t, tr["q_d"], window) / M3S_PER_LPM
        up, down = t < rising_until, t > falling_from
        ax.plot(p[up], q[up], "-", color=colour, lw=1, alpha=0.6)
        ax.plot(p[down], q[down], "--", color=colour, lw=1, alpha=0.6)
        ch = chars[f_c]
        ax.plot(
            ch.p_gauge / PA_PER_MPA,
            ch.q_rising / M3S_PER_LPM,
            "o",
            mfc="white",
            color=colour,
            label=f"F_c = {f_c:g} N, rising",
        )
        ax.plot(
            ch.p_gauge / PA_PER_MPA,
            ch.q_falling / M3S_PER_LPM,
            "o",
            color=colour,
            label=f"F_c = {f_c:g} N, falling",
        )
    ax.set_xlabel("inlet pressure, MPa gauge (outlet at atmosphere)")
    ax.set_ylabel("outlet flow q_d, L/min (mean over a revolution)")
    ax.set_xlim(0, 14.5)
    ax.set_ylim(12, 17)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("Pressure-flow characteristic from the rig sweep")
    return _save(fig, path)


def balances(sweeps: dict[float, Trace], path: Path) -> Path:
    """The volume balance of the whole rig over time."""
    fig, ax = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    for f_c, tr in sweeps.items():
        res = volume_balance(tr)
        ax[0].plot(tr["t"], res * 1e6, label=f"F_c = {f_c:g} N")
        ax[1].plot(tr["t"], tr["vol_pump"] * 1e3, label=f"pump, F_c = {f_c:g} N")
        ax[1].plot(
            tr["t"],
            (tr["vol_d"] + tr["vol_bp"]) * 1e3,
            "--",
            label=f"valve outlet + bypass, F_c = {f_c:g} N",
        )
    ax[0].set_ylabel("pump - (valve out + bypass\n+ stored), cm3")
    ax[1].set_ylabel("volume, L")
    ax[1].set_xlabel("time, s")
    return _save_with_legends(fig, ax, "Volume balance of the rig", path)


def coupling_errors(study: Study, limits: dict, path: Path) -> Path:
    """RMS errors of pressure and outlet flow against step, per scheme; failed runs as x."""
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.5))
    for scheme in SCHEMES:
        rows = sorted((r for r in study.rows if r.scheme == scheme), key=lambda r: r.h)
        ok = [r for r in rows if r.ok]
        bad = [r for r in rows if not r.ok]
        c = COLOURS[scheme]
        ax[0].loglog(
            [r.h for r in ok], [r.errors.p_rms / 1e3 for r in ok], "o-", color=c, label=scheme
        )
        ax[1].loglog(
            [r.h for r in ok],
            [r.errors.q_d_rms / M3S_PER_LPM for r in ok],
            "o-",
            color=c,
            label=scheme,
        )
        for a, top in ((ax[0], 2e3), (ax[1], 5.0)):
            a.loglog([r.h for r in bad], [top] * len(bad), "x", color=c, ms=9)
    for a in ax:
        for name, h in limits.items():
            a.axvline(h, color=COLOURS.get(name, "grey"), ls=":", lw=1)
        a.set_xlabel("communication step h, s")
        a.grid(alpha=0.3, which="both")
    ax[0].set_ylabel("RMS error of the node pressure, kPa")
    ax[1].set_ylabel("RMS error of q_d, L/min")
    ax[0].legend()
    ax[0].set_title("x: the run failed (node pressure < 0); dotted: predicted limit", fontsize=9)
    ax[1].set_title(f"reference: jacobian at h = {study.reference.h:g} s", fontsize=9)
    return _save(fig, path)


def coupling_traces(study: Study, path: Path) -> Path:
    """The study's scenario: the reference and the kept runs; the zero-order holds of the
    ``zoh`` scheme (unstable above about 20 us) in a panel of their own."""
    fig, ax = plt.subplots(3, 1, figsize=(9, 10), sharex=True)
    ref = study.reference
    t_ref, p_ref = ref["t"] * 1e3, (ref["p"] - P_ATM_PA) / PA_PER_MPA
    for a in ax:
        a.plot(
            t_ref,
            p_ref if a is not ax[1] else ref["q_d"] / M3S_PER_LPM,
            "k",
            lw=2,
            label=f"reference (jacobian, {ref.h * 1e6:g} us)",
        )
    for (scheme, h), tr in study.traces.items():
        label = f"{scheme}, h = {h * 1e6:g} us"
        style = dict(
            ms=3,
            lw=0.8,
            color=COLOURS[scheme],
            ls="--" if h >= 1e-3 else "-",
            marker="o" if h >= 1e-3 else ".",
        )
        t = tr["t"] * 1e3
        if scheme == "zoh":
            ax[2].plot(
                t,
                (tr["p"] - P_ATM_PA) / PA_PER_MPA,
                label=label,
                **{**style, "color": "tab:orange" if h > 2e-5 else "tab:purple"},
            )
            continue
        ax[0].plot(t, (tr["p"] - P_ATM_PA) / PA_PER_MPA, label=label, **style)
        ax[1].plot(t, tr["q_d"] / M3S_PER_LPM, **style)
    ax[0].set_ylabel("node pressure, MPa gauge")
    ax[1].set_ylabel("valve outlet q_d, L/min")
    ax[2].set_ylabel("node pressure, MPa gauge")
    ax[2].set_xlabel("time, ms")
    ax[0].legend(fontsize=8)
    ax[2].legend(fontsize=8)
    for a in ax:
        a.grid(alpha=0.3)
    ax[0].set_title("Coupling study scenario: bypass 100 % -> 30 % open, 20 to 60 ms")
    ax[2].set_title(
        "zoh (consistent points): stable below about 20 us, a limit cycle above", fontsize=9
    )
    return _save(fig, path)


def libcosim(comparison, path: Path) -> Path:
    """libcosim against the fmpy master (same scheme and step)."""
    lc, fm = comparison.libcosim, comparison.fmpy
    n = min(len(lc["t"]), len(fm["t"]))
    fig, ax = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    ax[0].plot(
        fm["t"][:n] * 1e3, (fm["p"][:n] - P_ATM_PA) / PA_PER_MPA, label="fmpy master (zoh-lc)"
    )
    ax[0].plot(lc["t"][:n] * 1e3, (lc["p"][:n] - P_ATM_PA) / PA_PER_MPA, "--", label="libcosim")
    ax[1].plot(fm["t"][:n] * 1e3, lc["p"][:n] - fm["p"][:n], label="node pressure, Pa")
    ax[1].plot(fm["t"][:n] * 1e3, (lc["q_d"][:n] - fm["q_d"][:n]) * 1e9, label="q_d, mm3/s")
    ax[0].set_ylabel("node pressure, MPa gauge")
    ax[1].set_ylabel("libcosim - fmpy")
    ax[1].set_xlabel("time, ms")
    title = f"The same rig in libcosim and in the fmpy master, h = {comparison.h * 1e6:g} us"
    return _save_with_legends(fig, ax, title, path)


__all__ = [
    "balances",
    "characteristics",
    "coupling_errors",
    "coupling_traces",
    "libcosim",
    "sweep_traces",
]
