"""Figures laid out like the paper's, each with the CSV of exactly the curves it draws.

Every `fig_*` function builds the columns of its curves, writes them to `<name>.csv`, draws
`<name>.png` from the same columns and returns a `Figure` record for the report. Axes follow
the paper: gauge pressure difference `p_u - p_d` in MPa, flow in L/min, time in ms.
"""

from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ..csvio import write_csv  # noqa: E402
from ..units import MPA_PER_PA, gauge_mpa, lpm  # noqa: E402
from .scenarios import dynamic as dyn  # noqa: E402
from .scenarios.pressures import H02_ERROR_UM  # noqa: E402

DPI = 120
DP_LABEL = "Pressure difference $p_u - p_d$ [MPa]"
Q_LABEL = "Flowrate $q_d$ [L/min]"
#: One colour per reference flow, as the paper's curves are told apart by their h_c.
REF_COLORS = {2.7: "tab:purple", 5.0: "tab:blue", 10.0: "tab:green", 15.0: "tab:red"}
CLEARANCE_STYLES = {20.0: "--", 30.0: "-", 40.0: ":"}


@dataclass
class Figure:
    """Files of one figure and what it shows."""

    name: str
    paper: str
    title: str
    png: Path
    csv: Path


def ref_label(q_ref_lpm):
    """Legend label of a reference flow, e.g. `15 L/min`."""
    return f"{q_ref_lpm:g} L/min"


def _ref_col(prefix, q_ref):
    return f"{prefix}_ref{q_ref:g}"


def _finish(fig, out_dir, name, paper, title, columns, comments):
    out_dir = Path(out_dir)
    csv = write_csv(out_dir / f"{name}.csv", columns, [f"{paper}: {title}", *comments])
    png = out_dir / f"{name}.png"
    fig.tight_layout()
    fig.savefig(png, dpi=DPI)
    plt.close(fig)
    return Figure(name, paper, title, png, csv)


def _dp_axes(ax, ylabel=Q_LABEL):
    ax.set_xlabel(DP_LABEL)
    ax.set_ylabel(ylabel)
    ax.set_xlim(0, 14)
    ax.grid(True, alpha=0.3)


# ------------------------------------------------------------------ Fig. 5


def fig5(static_result, case_key, out_dir):
    """Fig. 5(a) (without compensation) or 5(b) (with): static flow against pressure."""
    sub = "a" if case_key == "uncompensated" else "b"
    curves = [c for (k, _), c in static_result.curves.items() if k == case_key]
    cols = {"dp_mpa": curves[0].data["dp_mpa"]}
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    for c in curves:
        cols[_ref_col("q_lpm", c.q_ref_lpm)] = c.q_lpm
        cols[_ref_col("contact", c.q_ref_lpm)] = c.data["contact"]
        ax.plot(
            c.data["dp_mpa"],
            c.q_lpm,
            color=REF_COLORS.get(c.q_ref_lpm),
            label=f"h_c = {c.h_c_m * 1e3:.3f} mm ({ref_label(c.q_ref_lpm)} at 2 MPa)",
        )
    _dp_axes(ax)
    ax.set_ylim(0, 18)
    ax.legend(loc="lower right", fontsize=8)
    title = f"Static characteristic {curves[0].case.label}"
    ax.set_title(f"Fig. 5({sub}) {title}", fontsize=9)
    return _finish(
        fig,
        out_dir,
        f"fig5{sub}_static_{case_key}",
        f"Fig. 5({sub})",
        title,
        cols,
        ["static points from init.steady; contact: 0 moving, 1 left stop, 2 right stop"],
    )


# ------------------------------------------------------------------ Fig. 6


def _pulse_axes(axes, marks_s):
    """Time axes (ms) of the Fig. 6 pulse, with a vertical line at each time of `marks_s`, s."""
    for ax in axes:
        ax.set_xlim(dyn.T_START_S * 1e3, dyn.T_END_S * 1e3)
        for t_s in marks_s:
            ax.axvline(t_s * 1e3, color="0.6", lw=0.8)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)


def fig6(dynamic_result, out_dir):
    """Fig. 6: flow (a) and spool displacement (b) after the 2 -> 14 -> 2 MPa pulse."""
    rs = dynamic_result.responses
    cols = {"t_ms": rs[0].t_s * 1e3, "p_u_mpa": gauge_mpa(rs[0].trace["p_u"])}
    fig, (ax_q, ax_x) = plt.subplots(2, 1, figsize=(6.4, 7.0), sharex=True)
    for r in rs:
        tag = f"delta{r.delta_um:g}um"
        cols[f"q_lpm_{tag}"] = r.q_lpm
        cols[f"x_mm_{tag}"] = r.trace["x"] * 1e3
        style = CLEARANCE_STYLES.get(r.delta_um, "-")
        label = f"$\\delta_t = \\delta_p$ = {r.delta_um:g} µm"
        ax_q.plot(r.t_s * 1e3, r.q_lpm, style, label=label)
        ax_x.plot(r.t_s * 1e3, r.trace["x"] * 1e3, style, label=label)
    ax_q.set_ylabel(Q_LABEL)
    ax_q.set_title("Fig. 6(a) Discharge flowrate", fontsize=9)
    ax_x.set_ylabel("PC valve displacement x [mm]")
    ax_x.set_title("Fig. 6(b) PC valve displacement", fontsize=9)
    ax_x.set_xlabel("Time t [ms]")
    _pulse_axes((ax_q, ax_x), marks_s=(dyn.T_RISE_S, dyn.T_FALL_S))
    title = "Response to the inlet pulse 2 -> 14 MPa at 0 ms -> 2 MPa at 15 ms, F_c = 0"
    return _finish(
        fig,
        out_dir,
        "fig6_dynamic_response",
        "Fig. 6",
        title,
        cols,
        [
            f"communication step {dyn.COMM_STEP_S * 1e6:g} us, rtol 1e-6; "
            "h_c re-solved per clearance for 15 L/min at 2 MPa"
        ],
    )


def fig6_chamber_cavitation(dynamic_result, out_dir):
    """Supplement to Fig. 6: (a) the flow with `model.chamber_cavitation = true`, (b) the
    damping-chamber pressure (absolute) of the literal model, which goes into tension."""
    cols = {"t_ms": dynamic_result.responses[0].t_s * 1e3}
    fig, (ax_q, ax_p) = plt.subplots(2, 1, figsize=(6.4, 7.0), sharex=True)
    for lit, cav in zip(dynamic_result.responses, dynamic_result.cavitating, strict=True):
        tag = f"delta{lit.delta_um:g}um"
        style = CLEARANCE_STYLES.get(lit.delta_um, "-")
        label = f"$\\delta_t = \\delta_p$ = {lit.delta_um:g} µm"
        cols[f"q_lpm_cavitation_{tag}"] = cav.q_lpm
        cols[f"p_p_abs_mpa_cavitation_{tag}"] = cav.trace["p_p"] * MPA_PER_PA
        cols[f"p_p_abs_mpa_literal_{tag}"] = lit.trace["p_p"] * MPA_PER_PA
        ax_q.plot(cav.t_s * 1e3, cav.q_lpm, style, label=label)
        ax_p.plot(lit.t_s * 1e3, lit.trace["p_p"] * MPA_PER_PA, style, label=label)
    ax_p.axhline(0.0, color="k", lw=0.8)
    ax_q.set_ylabel(Q_LABEL)
    ax_q.set_title("(a) Discharge flowrate with chamber cavitation (p >= p_vap)", fontsize=9)
    ax_p.set_ylabel("Damping chamber pressure $p_p$ (absolute) [MPa]")
    ax_p.set_title("(b) Damping chamber pressure, literal Eq. 13 (default)", fontsize=9)
    ax_p.set_xlabel("Time t [ms]")
    _pulse_axes((ax_q, ax_p), marks_s=())
    title = "Fig. 6 pulse: chamber cavitation switched on, and the chamber tension without it"
    return _finish(
        fig,
        out_dir,
        "figS3_dynamic_chamber_cavitation",
        "Supplement",
        title,
        cols,
        ["absolute pressures; model.chamber_cavitation = true in (a)"],
    )


# ------------------------------------------------------------------ Fig. 8-10


def fig_loops(fit, static_result, out_dir, number):
    """Fig. 8/9/10: flow for increasing (open marks) and decreasing (filled) pressure with the
    fitted friction, and the frictionless static curve (bold line) as the paper re-plots it."""
    t = fit.target
    loops = [fit.loops[q] for q in sorted(fit.loops)]
    cols = {"dp_mpa": loops[0].dp_mpa}
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    marks = slice(None, None, 10)  # a mark every 0.5 MPa, like measured points
    for lp in loops:
        q_ref = lp.q_ref_lpm
        color = REF_COLORS.get(q_ref)
        static = static_result.curve(t.case_key, q_ref)
        q_up, q_down = lpm(lp.rising["q_d"]), lpm(lp.falling["q_d"])
        cols[_ref_col("q_inc_lpm", q_ref)] = q_up
        cols[_ref_col("q_dec_lpm", q_ref)] = q_down
        cols[_ref_col("q_static_lpm", q_ref)] = np.interp(
            lp.dp_mpa, static.data["dp_mpa"], static.q_lpm
        )
        ax.plot(lp.dp_mpa, cols[_ref_col("q_static_lpm", q_ref)], color=color, lw=2.2, alpha=0.5)
        ax.plot(lp.dp_mpa[marks], q_up[marks], "o", mfc="white", color=color, ms=4)
        ax.plot(
            lp.dp_mpa[marks],
            q_down[marks],
            "o",
            color=color,
            ms=3,
            label=f"{ref_label(q_ref)}: H = {lp.h_pct:.2f} %",
        )
    ax.plot([], [], "o", mfc="white", color="k", ms=4, label="increasing $p_u$")
    ax.plot([], [], "o", color="k", ms=3, label="decreasing $p_u$")
    ax.plot([], [], color="k", lw=2.2, alpha=0.5, label="static, F_c = 0")
    _dp_axes(ax)
    ax.set_ylim(0, 18)
    ax.legend(loc="lower right", fontsize=7)
    title = (
        f"Pressure-flow loops, {t.label}: F_c = {fit.f_c_n:.3f} N (fitted: H = "
        f"{t.h_target_pct:g} % at 15 L/min)"
    )
    ax.set_title(f"{t.figure} {title}", fontsize=8)
    name = {8: "fig8_loops_no_ring", 9: "fig9_loops_oring_slipper", 10: "fig10_loops_uhmwpe"}
    return _finish(
        fig,
        out_dir,
        name[number],
        t.figure,
        title,
        cols,
        [
            f"pressure loop 0 -> 14 -> 0 MPa, each leg linear over the loop duration; "
            f"case {t.case_key}"
        ],
    )


# ------------------------------------------------------------------ Fig. 11, 12


def _ref_flow_axes(ax, ylabel):
    """Axes of a figure of merit against the reference flow (Fig. 11, 12)."""
    ax.set_xlabel("Reference flowrate [L/min]")
    ax.set_ylabel(ylabel)
    ax.set_xlim(0, 17)
    ax.set_ylim(bottom=0)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)


def _plot_fits(ax, cols, fits, refs, merit, line, label, **style):
    """A curve per friction fit of the hysteresis loops: `merit = (attribute, column)` names
    the figure of merit of a loop and the prefix of its CSV column in `cols` (the fit's figure
    follows); `line` is the line style after the fit's marker, `label(fit)` the legend entry."""
    attribute, column = merit
    for fit, marker in zip(fits, "^vD", strict=False):
        v = [getattr(fit.loops[q], attribute) for q in refs]
        cols[f"{column}_{fit.target.figure.replace('. ', '')}"] = np.array(v)
        ax.plot(refs, v, marker + line, label=label(fit), **style)


def fig11(static_result, hysteresis_result, out_dir):
    """Fig. 11: flow variation index dQ+ (Eq. 15) against the reference flow."""
    refs = sorted({q for _, q in static_result.curves})
    cols = {"q_ref_lpm": np.array(refs)}
    fig, ax = plt.subplots(figsize=(6.0, 4.4))
    for key, marker in (("uncompensated", "s"), ("compensated", "o")):
        label = static_result.curve(key, refs[0]).case.label
        v = [static_result.curve(key, q).dq_plus_pct for q in refs]
        cols[f"dq_plus_pct_static_{key}"] = np.array(v)
        (line,) = ax.plot(refs, v, marker + "-", label=f"static (F_c = 0), {label}")
        v_reg = [static_result.curve(key, q).dq_plus_regulating_pct for q in refs]
        cols[f"dq_plus_pct_static_regulating_{key}"] = np.array(v_reg)
        ax.plot(
            refs,
            v_reg,
            marker + "--",
            color=line.get_color(),
            mfc="white",
            lw=0.8,
            label="  same, off both stops",
        )
    _plot_fits(
        ax,
        cols,
        hysteresis_result.fits,
        refs,
        ("dq_plus_pct", "dq_plus_pct_rising"),
        ":",
        lambda fit: f"rising leg, {fit.target.label} (F_c = {fit.f_c_n:.2f} N)",
        ms=5,
    )
    _ref_flow_axes(ax, "Flowrate variation $\\Delta Q_+$ [%]")
    title = "Flowrate variation for increasing inlet pressure (Eq. 15, operating range)"
    ax.set_title(f"Fig. 11 {title}", fontsize=8)
    return _finish(
        fig,
        out_dir,
        "fig11_flow_variation",
        "Fig. 11",
        title,
        cols,
        ["operating range: off the left stop and 1 <= p_u - p_d <= 14 MPa"],
    )


def fig12(hysteresis_result, out_dir):
    """Fig. 12: hysteresis index H (Eq. 16) against the reference flow, per fitted friction."""
    refs = sorted(hysteresis_result.fits[0].loops)
    cols = {"q_ref_lpm": np.array(refs)}
    fig, ax = plt.subplots(figsize=(6.0, 4.4))
    _plot_fits(
        ax,
        cols,
        hysteresis_result.fits,
        refs,
        ("h_pct", "h_pct"),
        "-",
        lambda fit: f"{fit.target.label}: F_c = {fit.f_c_n:.2f} N ({fit.target.case_key})",
    )
    _ref_flow_axes(ax, "Hysteresis H [%]")
    title = "Hysteresis (Eq. 16) with the friction fitted at 15 L/min"
    ax.set_title(f"Fig. 12 {title}", fontsize=8)
    return _finish(fig, out_dir, "fig12_hysteresis", "Fig. 12", title, cols, [])


def fig_friction(hysteresis_result, out_dir):
    """Supplement: H at 15 L/min (compensated) against the Coulomb friction force."""
    f_c, h = (np.array(v) for v in zip(*hysteresis_result.h_vs_friction, strict=True))
    cols = {"f_c_n": f_c, "h_pct": h}
    fig, ax = plt.subplots(figsize=(5.6, 4.0))
    ax.plot(f_c, h, "o-")
    ax.set_xlabel("Coulomb friction $F_c$ [N]")
    ax.set_ylabel("Hysteresis H [%]")
    ax.grid(True, alpha=0.3)
    title = "Hysteresis against friction at 15 L/min, with compensation"
    ax.set_title(f"Supplement: {title}", fontsize=9)
    return _finish(fig, out_dir, "figS1_hysteresis_vs_friction", "Supplement", title, cols, [])


# ------------------------------------------------------------------ Fig. 13, 14


def fig13(pressures_result, out_dir):
    """Fig. 13: dimensionless intermediate pressure r_m, nominal and with the machining-error
    sensitivity (dashed)."""
    refs = sorted(pressures_result.curves)
    cols = {"dp_mpa": pressures_result.curves[refs[0]].data["dp_mpa"]}
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    for q in refs:
        c, s = pressures_result.curves[q], pressures_result.sensitivity[q]
        cols[_ref_col("r_m", q)] = c.data["r_m"]
        cols[_ref_col("r_m_h02err", q)] = s["r_m"]
        ax.plot(c.data["dp_mpa"], c.data["r_m"], color=REF_COLORS.get(q), label=ref_label(q))
        ax.plot(
            s["dp_mpa"],
            s["r_m"],
            "--",
            color=REF_COLORS.get(q),
            label=f"{ref_label(q)}, h02 - {H02_ERROR_UM:g} µm",
        )
    _dp_axes(ax, "$(p_m - p_c)/(p_u - p_c)$ [-]")
    ax.set_ylim(0.3, 0.8)
    ax.legend(fontsize=7, ncol=2)
    title = (
        "Dimensionless intermediate pressure (solid: Table 1; dashed: throttle 2 "
        f"opening {H02_ERROR_UM:g} um short)"
    )
    ax.set_title(f"Fig. 13 {title}", fontsize=8)
    return _finish(
        fig,
        out_dir,
        "fig13_intermediate_pressure",
        "Fig. 13",
        title,
        cols,
        ["r_m = 0.5 where p_u - p_c < 1 kPa (FMU convention)"],
    )


def fig14(pressures_result, out_dir):
    """Fig. 14: metering pressure drop dp_c, static (lines) and the Fig. 9 friction loops."""
    refs = sorted(pressures_result.curves)
    fit = pressures_result.loop_fit
    loop0 = fit.loops[refs[0]]
    cols = {"dp_mpa": loop0.dp_mpa}
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    marks = slice(None, None, 10)
    for q in refs:
        c, lp = pressures_result.curves[q], fit.loops[q]
        color = REF_COLORS.get(q)
        static = np.interp(lp.dp_mpa, c.data["dp_mpa"], c.data["dp_c"] * MPA_PER_PA)
        cols[_ref_col("dp_c_static_mpa", q)] = static
        cols[_ref_col("dp_c_inc_mpa", q)] = lp.rising["dp_c"] * MPA_PER_PA
        cols[_ref_col("dp_c_dec_mpa", q)] = lp.falling["dp_c"] * MPA_PER_PA
        ax.plot(lp.dp_mpa, static, color=color, lw=2, alpha=0.5, label=ref_label(q))
        ax.plot(
            lp.dp_mpa[marks],
            lp.rising["dp_c"][marks] * MPA_PER_PA,
            "o",
            mfc="white",
            color=color,
            ms=4,
        )
        ax.plot(lp.dp_mpa[marks], lp.falling["dp_c"][marks] * MPA_PER_PA, "o", color=color, ms=3)
    _dp_axes(ax, "Metering pressure drop $p_c - p_d$ [MPa]")
    ax.set_ylim(0, 0.7)
    ax.legend(fontsize=7, title=f"marks: loops with F_c = {fit.f_c_n:.2f} N", title_fontsize=7)
    title = "Pressure drop across the metering orifice"
    ax.set_title(f"Fig. 14 {title}", fontsize=9)
    return _finish(
        fig,
        out_dir,
        "fig14_metering_drop",
        "Fig. 14",
        title,
        cols,
        [
            "lines: static F_c = 0; open/filled marks: increasing/decreasing p_u, "
            f"{fit.target.label} friction"
        ],
    )


# ------------------------------------------------------------------ cavitation


def fig_cavitation(cavitation_result, out_dir):
    """Cavitation indices: (a) all restrictions at the largest reference flow, (b) throttle 2
    of the two-throttle design against the single throttle, every reference flow."""
    refs = sorted(cavitation_result.curves)
    top = cavitation_result.curves[refs[-1]]
    cols = {"dp_mpa": top.dp_mpa}
    fig, (ax_a, ax_b) = plt.subplots(1, 2, figsize=(10.5, 4.4), sharey=True)
    for name, style, label in (
        ("sigma_1", "-", "throttle 1 ($p_u \\to p_m$)"),
        ("sigma_2", "-", "throttle 2 ($p_m \\to p_c$)"),
        ("sigma_c", ":", "needle ($p_c \\to p_d$)"),
        ("sigma_single", "--", "single throttle ($p_u \\to p_c$)"),
    ):
        ax_a.semilogy(top.dp_mpa, getattr(top, name), style, label=label)
    for q in refs:
        c = cavitation_result.curves[q]
        cols[_ref_col("sigma_1", q)] = c.sigma_1
        cols[_ref_col("sigma_2", q)] = c.sigma_2
        cols[_ref_col("sigma_c", q)] = c.sigma_c
        cols[_ref_col("sigma_single", q)] = c.sigma_single
        color = REF_COLORS.get(q)
        ax_b.semilogy(c.dp_mpa, c.sigma_2, color=color, label=f"{ref_label(q)}: throttle 2")
        ax_b.semilogy(c.dp_mpa, c.sigma_single, "--", color=color, label=f"{ref_label(q)}: single")
    for ax in (ax_a, ax_b):
        _dp_axes(ax, "Cavitation index $\\sigma = (p_{down} - p_v)/(p_{up} - p_{down})$ [-]")
        ax.set_ylim(0.01, 100)
        ax.legend(fontsize=7)
    ax_a.set_title(f"(a) every restriction, {ref_label(refs[-1])}", fontsize=9)
    ax_b.set_title("(b) two throttles (throttle 2) against one", fontsize=9)
    title = "Cavitation indices along the static characteristic (with compensation)"
    return _finish(
        fig,
        out_dir,
        "figS2_cavitation",
        "Supplement",
        title,
        cols,
        [
            "sigma capped at 1000 where the drop is below 1 kPa (FMU convention); "
            "single: (p_c - p_vap)/(p_u - p_c) from the same static points"
        ],
    )


def all_figures(results, out_dir):
    """Draws every figure; `results` holds the scenario results by name."""
    s, d, h = results["static"], results["dynamic"], results["hysteresis"]
    p, c = results["pressures"], results["cavitation"]
    return [
        fig5(s, "uncompensated", out_dir),
        fig5(s, "compensated", out_dir),
        fig6(d, out_dir),
        fig6_chamber_cavitation(d, out_dir),
        fig_loops(h.fit("Fig. 8"), s, out_dir, 8),
        fig_loops(h.fit("Fig. 9"), s, out_dir, 9),
        fig_loops(h.fit("Fig. 10"), s, out_dir, 10),
        fig11(s, h, out_dir),
        fig12(h, out_dir),
        fig13(p, out_dir),
        fig14(p, out_dir),
        fig_friction(h, out_dir),
        fig_cavitation(c, out_dir),
    ]
