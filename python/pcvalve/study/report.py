"""The study's plots (PNG) and `report.md`, from its Parquet dataset.

The plots are those the study file asks for (`[[plot]]`):

- `band`: a curve figure of merit (`r_m`, `q_lpm`, `sigma`) against the inlet-outlet pressure
  difference, one panel per reference flow: median, 5-95 % and 0.5-99.5 % bands, extremes,
  and the nominal valve;
- `histogram`: the distribution of a figure of merit (per reference flow where it has one);
- `map`: a figure of merit over two grid parameters (`x`, `y`), one panel per value of a third
  (`panel`), with the nominal design (the FMU's start values) marked;
- `line`: a figure of merit against the one grid parameter, per reference flow.

The nominal valve is the study's base parameters with every varied parameter at the FMU's
start value (Table 1): it is evaluated here once, with the same code as the samples.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from . import engine, evaluate  # noqa: E402
from .spec import UNITS  # noqa: E402

#: Percentiles of the summary tables.
PERCENTILES = (0.5, 5.0, 50.0, 95.0, 99.5)


def _column(table, name):
    return np.asarray(table.column(name).to_numpy(zero_copy_only=False), dtype=float)


def nominal(study, fmu):
    """The figures of merit of the nominal valve (module doc); `{}` if it fails."""
    values = {}
    for p in study.parameters:
        values[p.name] = fmu.start_value(p.name)
        for tied in p.also:
            values[tied] = fmu.start_value(tied)
    try:
        return evaluate.evaluate_sample(fmu, study.settings(), values)
    except Exception as e:  # noqa: BLE001 - the report says so instead
        return {"error": str(e)}


def _flows(study):
    return study.evaluate.get("static", {}).get("reference_flows_lpm", [])


def _curve_mpa(study):
    return study.evaluate.get("static", {}).get("curve_mpa", [])


def _fmt(x, digits=4):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "-"
    return f"{x:.{digits}g}"


def _param(study, name):
    for p in study.parameters:
        if p.name == name:
            return p
    raise KeyError(name)


# ------------------------------------------------------------------------------- plots


def _plot_band(study, ok, nom, plot, out):
    base = plot["fom"]
    flows, ps = _flows(study), np.array(_curve_mpa(study))
    fig, axes = plt.subplots(1, len(flows), figsize=(3.6 * len(flows), 3.4), sharey=True)
    axes = np.atleast_1d(axes)
    for ax, q in zip(axes, flows, strict=True):
        tag = evaluate.flow_tag(q)
        cols = [f"{base}@{tag}@{evaluate.pressure_tag(p)}" for p in ps]
        m = np.array([_column(ok, c) for c in cols])  # pressures x samples
        if m.shape[1]:
            lo, p5, med, p95, hi = np.nanpercentile(m, PERCENTILES, axis=1)
            ax.fill_between(ps, lo, hi, color="C0", alpha=0.18, label="0.5-99.5 %")
            ax.fill_between(ps, p5, p95, color="C0", alpha=0.35, label="5-95 %")
            ax.plot(ps, med, color="C0", label="median")
            ax.plot(ps, np.nanmin(m, axis=1), "C0:", lw=0.8, label="extremes")
            ax.plot(ps, np.nanmax(m, axis=1), "C0:", lw=0.8)
        if all(c in nom for c in cols):
            ax.plot(ps, [nom[c] for c in cols], "k--", lw=1, label="nominal")
        ax.set_title(f"{q:g} L/min")
        ax.set_xlabel("inlet-outlet pressure difference, MPa")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel(base)
    axes[0].legend(fontsize=7)
    fig.suptitle(plot.get("title", base))
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def _plot_histogram(study, ok, nom, plot, out):
    base = plot["fom"]
    fig, ax = plt.subplots(figsize=(6.4, 3.8))
    for i, c in enumerate(_columns_of(study, base)):
        v = _column(ok, c)
        v = v[np.isfinite(v)]
        if v.size:
            ax.hist(v, bins=60, histtype="step", color=f"C{i}", label=c)
        if c in nom:
            ax.axvline(nom[c], color=f"C{i}", ls="--", lw=0.8)
    ax.set_xlabel(base)
    ax.set_ylabel("samples")
    ax.set_title(plot.get("title", base) + " (dashed: nominal)", fontsize=9)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def _plot_map(study, ok, nom, plot, out, fmu):
    fom = plot["fom"]
    px, py, pp = (_param(study, plot[a]) for a in ("x", "y", "panel"))
    xs, ys, panels = (np.array(p.values) for p in (px, py, pp))
    v = _column(ok, fom)
    cx, cy, cp = (_column(ok, p.name) for p in (px, py, pp))
    fig, axes = plt.subplots(
        1, len(panels), figsize=(2.9 * len(panels) + 1, 3.2), sharey=True, squeeze=False
    )
    vmin, vmax = (np.nanmin(v), np.nanmax(v)) if np.isfinite(v).any() else (0, 1)
    mark = {n: fmu.start_value(n) for n in (px.name, py.name, pp.name)}
    k_mark = int(np.argmin(np.abs(panels - mark[pp.name])))
    mesh = None
    for k, (ax, pv) in enumerate(zip(axes[0], panels, strict=True)):
        grid = np.full((len(ys), len(xs)), np.nan)
        sel = np.isclose(cp, pv)
        for xv, yv, fv in zip(cx[sel], cy[sel], v[sel], strict=True):
            grid[np.argmin(np.abs(ys - yv)), np.argmin(np.abs(xs - xv))] = fv
        mesh = ax.pcolormesh(
            px.display(xs), py.display(ys), grid, shading="nearest", vmin=vmin, vmax=vmax
        )
        if k == k_mark:
            ax.plot(
                px.display(mark[px.name]),
                py.display(mark[py.name]),
                "r*",
                ms=14,
                mec="w",
                label="paper's choice",
            )
            ax.legend(fontsize=7, loc="upper right")
        ax.set_title(f"{pp.name} = {pp.display(pv):.3g} {pp.unit}", fontsize=8)
        ax.set_xlabel(f"{px.name}, {px.unit}")
    axes[0][0].set_ylabel(f"{py.name}, {py.unit}")
    fig.colorbar(mesh, ax=axes[0].tolist(), label=fom)
    fig.suptitle(plot.get("title", fom), fontsize=10)
    fig.savefig(out, dpi=110, bbox_inches="tight")
    plt.close(fig)


def _columns_of(study, fom, at_mpa=None):
    """The columns of a figure of merit (all reference flows; one curve pressure)."""
    cols = [c for c in study.fom_columns if c == fom or c.split("@")[0] == fom]
    if at_mpa is not None:
        cols = [c for c in cols if c.endswith("@" + evaluate.pressure_tag(at_mpa))]
    return cols


def _plot_line(study, ok, nom, plot, out):
    fom = plot["fom"]
    p = study.parameters[0]
    x = p.display(_column(ok, p.name))
    order = np.argsort(x)
    relative = plot.get("relative", False)
    fig, ax = plt.subplots(figsize=(6.4, 3.8))
    for i, c in enumerate(_columns_of(study, fom, plot.get("at_mpa"))):
        y = _column(ok, c)[order]
        if relative:
            y = (y / nom[c] - 1.0) * 100.0 if c in nom else y * np.nan
        ax.plot(x[order], y, "o-", ms=3, color=f"C{i}", label=c)
    ax.set_xlabel(f"{p.name}, {p.unit}")
    ax.set_ylabel(f"{fom}: change against nominal, %" if relative else fom)
    ax.set_title(plot.get("title", fom), fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def plots(study, ok, nom, out, fmu):
    """Writes the study's plots into `out`; returns `[(file name, title)]`."""
    written = []
    for i, plot in enumerate(study.plots):
        name = plot.get("file") or f"{study.name}-{i + 1}-{plot['kind']}-{plot['fom']}.png"
        path = Path(out) / name
        kind = plot["kind"]
        if kind == "band":
            _plot_band(study, ok, nom, plot, path)
        elif kind == "histogram":
            _plot_histogram(study, ok, nom, plot, path)
        elif kind == "map":
            _plot_map(study, ok, nom, plot, path, fmu)
        else:
            _plot_line(study, ok, nom, plot, path)
        written.append((name, plot.get("title", plot["fom"])))
    return written


# ------------------------------------------------------------------------------- tables


def _stats_row(label, v, nom_value):
    v = v[np.isfinite(v)]
    if not v.size:
        return f"| {label} | {_fmt(nom_value)} | - | - |" + " - |" * len(PERCENTILES)
    pct = np.percentile(v, PERCENTILES)
    return (
        f"| {label} | {_fmt(nom_value)} | {_fmt(v.mean())} | {_fmt(v.std())} | "
        + " | ".join(_fmt(x) for x in pct)
        + " |"
    )


def _stats_table(study, ok, nom, cols):
    head = "| figure of merit | nominal | mean | std | " + " | ".join(
        f"p{p:g}" for p in PERCENTILES
    )
    lines = [head + " |", "|---" * (4 + len(PERCENTILES)) + "|"]
    lines += [_stats_row(c, _column(ok, c), nom.get(c)) for c in cols]
    return lines


def _curve_table(study, ok, nom, base):
    """Percentiles of a curve figure of merit: rows pressures, columns reference flows."""
    flows = _flows(study)
    lines = [
        "| dp, MPa | "
        + " | ".join(f"{q:g} L/min: p0.5 / p50 / p99.5 (nominal)" for q in flows)
        + " |",
        "|---" * (1 + len(flows)) + "|",
    ]
    for p in _curve_mpa(study):
        cells = []
        for q in flows:
            c = f"{base}@{evaluate.flow_tag(q)}@{evaluate.pressure_tag(p)}"
            v = _column(ok, c)
            v = v[np.isfinite(v)]
            if v.size:
                lo, med, hi = np.percentile(v, (0.5, 50, 99.5))
                cells.append(f"{lo:.4f} / {med:.4f} / {hi:.4f} ({_fmt(nom.get(c))})")
            else:
                cells.append("-")
        lines.append(f"| {p:g} | " + " | ".join(cells) + " |")
    return lines


def check_fraction(ok, check):
    """The share of samples for which a `[[check]]` holds, and their count."""
    names = [f.strip() for f in check["fom"].split(">")]
    cols = [_column(ok, n) for n in names]
    holds = np.all(np.isfinite(cols), axis=0) if cols else np.array([])
    for a, b in zip(cols, cols[1:], strict=False):
        holds &= a > b
    if "above" in check:
        holds &= cols[0] > check["above"]
    if "below" in check:
        holds &= cols[0] < check["below"]
    n = len(holds)
    return (float(holds.sum()) / n if n else math.nan), int(holds.sum())


def _drivers_table(study, ok, cols):
    """Monte Carlo: for each figure of merit, the varied parameters it correlates with most
    (Pearson's r over the samples)."""
    names = study.parameter_columns()
    params = {n: _column(ok, n) for n in names}
    lines = ["| figure of merit | strongest correlations (Pearson r) |", "|---|---|"]
    for c in cols:
        v = _column(ok, c)
        rs = []
        for n in names:
            sel = np.isfinite(v) & np.isfinite(params[n])
            if sel.sum() > 2 and np.std(v[sel]) > 0 and np.std(params[n][sel]) > 0:
                rs.append((float(np.corrcoef(v[sel], params[n][sel])[0, 1]), n))
        rs.sort(key=lambda t: -abs(t[0]))
        lines.append(f"| {c} | " + ", ".join(f"`{n}` {r:+.2f}" for r, n in rs[:3]) + " |")
    return lines


def _sweep_table(study, ok, nom):
    """One-parameter grid: each figure of merit at every grid value, and its change over the
    grid relative to the nominal value."""
    p = study.parameters[0]
    x = _column(ok, p.name)
    order = np.argsort(x)
    cols = study.fom_columns
    lines = [
        f"| figure of merit | nominal | at {p.display(x[order[0]]):.4g} {p.unit} | at "
        f"{p.display(x[order[-1]]):.4g} {p.unit} | change over the range, % of nominal |",
        "|---|---|---|---|---|",
    ]
    for c in cols:
        v = _column(ok, c)[order]
        n = nom.get(c)
        change = (v[-1] - v[0]) / n * 100 if n not in (None, 0) and np.isfinite(n) else math.nan
        lines.append(f"| {c} | {_fmt(n)} | {_fmt(v[0])} | {_fmt(v[-1])} | {_fmt(change, 3)} |")
    return lines


def _map_table(study, ok, nom):
    """Grid study: for each figure of merit, the nominal design's value and the best and worst
    grid points."""
    names = [p.name for p in study.parameters]
    lines = [
        "| figure of merit | nominal | smallest (at " + ", ".join(names) + ") | largest | "
        "share of the grid below nominal |",
        "|---|---|---|---|---|",
    ]
    params = {n: _column(ok, n) for n in names}

    def where(i):
        return ", ".join(f"{_param(study, n).display(params[n][i]):.3g}" for n in names)

    for c in study.fom_columns:
        v = _column(ok, c)
        if not np.isfinite(v).any():
            continue
        i, j = int(np.nanargmin(v)), int(np.nanargmax(v))
        n = nom.get(c)
        below = np.mean(v[np.isfinite(v)] < n) * 100 if n is not None else math.nan
        lines.append(
            f"| {c} | {_fmt(n)} | {_fmt(v[i])} ({where(i)}) | {_fmt(v[j])} ({where(j)}) | "
            f"{_fmt(below, 3)} % |"
        )
    return lines


def write(study, out, fmu, summary):
    """Plots and `report.md` in `out`; returns the report's path."""
    out = Path(out)
    table = engine.read_results(out)
    status = np.array(table.column("status").to_pylist())
    ok = table.filter(np.asarray(status == "ok"))
    failed = table.filter(np.asarray(status != "ok"))
    nom = nominal(study, fmu)
    figs = plots(study, ok, nom, out, fmu)
    prov = json.loads((out / engine.MANIFEST).read_text())
    lines = [
        f"# Study `{study.name}`: {study.description}",
        "",
        f"{table.num_rows} samples in `results/` ({ok.num_rows} ok, {failed.num_rows} failed); "
        f"this run computed {summary.computed_samples} of them in {summary.wall_s:.1f} s on "
        f"{summary.workers} worker(s), {summary.where}.",
        "",
        "| provenance | |",
        "|---|---|",
        f"| study file | `{prov['study_file']}` (its text is in `study.json`) |",
        f"| FMU | `{prov['fmu_path']}` |",
        f"| FMU SHA-256 | `{prov['fmu_sha256']}` |",
        f"| FMU GUID | `{prov['fmu_guid']}` |",
        f"| git commit | `{prov['git_commit']}` {prov['git_dirty']} |",
        f"| first run | {prov['created_utc']} |",
        "",
        "## Varied parameters",
        "",
        "| parameter | distribution | values | note |",
        "|---|---|---|---|",
    ]
    for p in study.parameters:
        if p.distribution == "normal":
            desc = (
                f"mean {p.display(p.mean):.6g} {p.unit}, std {p.std / UNITS[p.unit][0]:.3g} "
                f"{p.unit}, clipped at {p.clip_sigma:g} sigma"
            )
        elif p.distribution == "uniform":
            desc = f"{p.display(p.low):.6g} to {p.display(p.high):.6g} {p.unit}"
        else:
            desc = ", ".join(f"{p.display(v):.4g}" for v in p.values) + f" {p.unit}"
        tied = "; also " + ", ".join(f"{n} = {f:g} x" for n, f in p.also.items()) if p.also else ""
        lines.append(f"| `{p.name}` | {p.distribution} | {desc}{tied} | {p.note} |")
    base = ", ".join(f"`{k}` = {v}" for k, v in study.base.items()) or "none"
    lines += ["", f"Fixed parameters (besides the FMU's defaults): {base}.", ""]
    if "error" in nom:
        lines += [f"The nominal valve failed: {nom['error']}", ""]
    if failed.num_rows:
        errors = {}
        for s, e in zip(
            failed.column("sample").to_pylist(), failed.column("error").to_pylist(), strict=True
        ):
            errors.setdefault(e, []).append(s)
        lines += ["## Failed samples", "", "| samples | error |", "|---|---|"]
        for e, ss in sorted(errors.items(), key=lambda kv: -len(kv[1]))[:20]:
            lines.append(f"| {len(ss)} (first: {ss[0]}) | {e} |")
        lines.append("")
    if study.checks:
        lines += ["## Checks", "", "| claim | test | samples for which it holds |", "|---|---|---|"]
        for c in study.checks:
            frac, k = check_fraction(ok, c)
            cond = (
                c["fom"]
                + (f", first > {c['above']}" if "above" in c else "")
                + (f", first < {c['below']}" if "below" in c else "")
            )
            lines.append(
                f"| {c.get('claim', '')} | `{cond}` | {k} of {ok.num_rows} "
                f"({_fmt(frac * 100, 3)} %) |"
            )
        lines.append("")
    scalar = [c for c in study.fom_columns if c.count("@") < 2]
    if study.method == "grid" and len(study.parameters) == 1:
        lines += ["## Figures of merit over the sweep", ""] + _sweep_table(study, ok, nom) + [""]
    elif study.method == "grid":
        lines += ["## Figures of merit over the grid", ""] + _map_table(study, ok, nom) + [""]
    else:
        lines += ["## Figures of merit", ""] + _stats_table(study, ok, nom, scalar) + [""]
        lines += ["### What drives them", ""] + _drivers_table(study, ok, scalar) + [""]
        for b in sorted({c.split("@")[0] for c in study.fom_columns if c.count("@") == 2}):
            lines += [f"### `{b}` along the pressure range", ""]
            lines += _curve_table(study, ok, nom, b) + [""]
    if figs:
        lines += ["## Plots", ""]
        lines += [f"![{t}]({n})" for n, t in figs]
        lines.append("")
    path = out / "report.md"
    path.write_text("\n".join(lines))
    return path
