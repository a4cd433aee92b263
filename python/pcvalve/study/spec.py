"""The study file (TOML): reading, checking against the FMU's model description, and the samples.

A study is checked completely before any work starts; every problem is a `StudyError` that names
the field (`parameter[2].std`, `evaluate.static.figures_of_merit[1]`). The format is in the
README ("Design studies"). Values are SI unless the entry gives a `unit`.

Samples are a pure function of the study: a Monte Carlo sample `i` draws from its own generator
`numpy.random.default_rng([seed, i])`, so the first `n` samples of a 10 000-sample study are the
samples of the same study with `n` samples; a grid study's samples are the points of the full
factorial grid, the first parameter varying slowest.
"""

from __future__ import annotations

import copy
import hashlib
import json
import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import evaluate

#: Units a study file may give its values in: factor and offset to SI.
UNITS = {
    "m": (1.0, 0.0),
    "mm": (1e-3, 0.0),
    "um": (1e-6, 0.0),
    "kg": (1.0, 0.0),
    "g": (1e-3, 0.0),
    "K": (1.0, 0.0),
    "degC": (1.0, 273.15),
    "Pa": (1.0, 0.0),
    "MPa": (1e6, 0.0),
    "1": (1.0, 0.0),
}
#: Normal draws further than this many standard deviations from the mean are drawn again, so
#: that the declared range can be checked for every value a sample may take.
DEFAULT_CLIP_SIGMA = 4.0
DISTRIBUTIONS = ("normal", "uniform", "grid")


class StudyError(ValueError):
    """A study that cannot run, with the field that is wrong."""


@dataclass(frozen=True)
class Parameter:
    """One varied parameter. `values` (grid), `mean`/`std` (normal) and `low`/`high` (uniform)
    are SI; `also` ties other parameters to it, `{name: factor}` (value = factor * this)."""

    name: str
    distribution: str
    unit: str
    mean: float = math.nan
    std: float = math.nan
    clip_sigma: float = DEFAULT_CLIP_SIGMA
    low: float = math.nan
    high: float = math.nan
    values: tuple = ()
    also: dict = field(default_factory=dict)
    note: str = ""

    def display(self, si_value):
        """A SI value in the parameter's unit."""
        factor, offset = UNITS[self.unit]
        return (np.asarray(si_value) - offset) / factor

    def support(self):
        """The smallest and largest value a sample may take, SI."""
        if self.distribution == "normal":
            return self.mean - self.clip_sigma * self.std, self.mean + self.clip_sigma * self.std
        if self.distribution == "uniform":
            return self.low, self.high
        return min(self.values), max(self.values)


@dataclass
class Study:
    """A checked study."""

    path: Path
    text: str
    name: str
    description: str
    samples: int
    seed: int
    batch_size: int
    #: "monte_carlo" (every parameter drawn) or "grid" (every parameter a grid).
    method: str
    #: Fixed parameter overrides of every sample, `{FMU name: SI value}`.
    base: dict
    parameters: list
    #: `{"static": {...}, "pulse": {...}}`: the evaluations and their settings.
    evaluate: dict
    plots: list
    checks: list
    #: Every figure-of-merit column, in order.
    fom_columns: list = field(default_factory=list)

    @property
    def grid_size(self):
        return math.prod(len(p.values) for p in self.parameters) if self.method == "grid" else 0

    def parameter_columns(self):
        """The columns of the varied parameters (tied ones included), in order."""
        cols = []
        for p in self.parameters:
            cols.append(p.name)
            cols.extend(n for n in p.also if n not in cols)
        return cols

    def sample_values(self, index):
        """`{parameter name: SI value}` of sample `index` (tied parameters included)."""
        values = {}
        if self.method == "grid":
            sizes = [len(p.values) for p in self.parameters]
            idx = np.unravel_index(index, sizes)
            raw = [p.values[int(i)] for p, i in zip(self.parameters, idx, strict=True)]
        else:
            rng = np.random.default_rng([self.seed, index])
            raw = [_draw(rng, p) for p in self.parameters]
        for p, v in zip(self.parameters, raw, strict=True):
            values[p.name] = float(v)
            for name, factor in p.also.items():
                values[name] = float(factor * v)
        return values

    def fingerprint(self):
        """A hash of everything that decides a sample's row (not the sample count and batch
        size): resuming needs the same fingerprint."""
        keyed = {
            "method": self.method,
            "seed": self.seed,
            "base": self.base,
            "parameters": [
                {k: v for k, v in p.__dict__.items() if k != "note"} for p in self.parameters
            ],
            "evaluate": self.evaluate,
        }
        return hashlib.sha256(json.dumps(keyed, sort_keys=True, default=str).encode()).hexdigest()

    def settings(self):
        """What a worker needs to evaluate a sample (plain data, picklable)."""
        return {"base": dict(self.base), "evaluate": copy.deepcopy(self.evaluate)}


def _draw(rng, p):
    if p.distribution == "uniform":
        return rng.uniform(p.low, p.high)
    while True:
        z = rng.standard_normal()
        if abs(z) <= p.clip_sigma:
            return p.mean + p.std * z


# ------------------------------------------------------------------------------------ reading


def _si(value, unit, where, offset=True):
    if not isinstance(value, int | float) or isinstance(value, bool):
        raise StudyError(f"{where}: expected a number, got {value!r}")
    factor, off = UNITS[unit]
    return float(value) * factor + (off if offset else 0.0)


def _take(table, key, where, kind, default=None, required=False):
    if key not in table:
        if required:
            raise StudyError(f"{where}.{key}: missing")
        return default
    value = table[key]
    if kind is not None and not isinstance(value, kind):
        raise StudyError(f"{where}.{key}: expected {kind.__name__}, got {value!r}")
    return value


def _check_keys(table, allowed, where):
    for key in table:
        if key not in allowed:
            raise StudyError(f"{where}.{key}: unknown field (known: {', '.join(sorted(allowed))})")


def _declared_range(variable):
    lo = float(variable.min) if variable.min not in (None, "") else -math.inf
    hi = float(variable.max) if variable.max not in (None, "") else math.inf
    return lo, hi


def _fmu_parameter(variables, name, where):
    v = variables.get(name)
    if v is None or v.causality != "parameter":
        raise StudyError(f"{where}: {name!r} is not a parameter of the FMU (modelDescription.xml)")
    return v


def _in_range(variables, name, lo, hi, where):
    dlo, dhi = _declared_range(variables[name])
    if lo < dlo or hi > dhi:
        raise StudyError(
            f"{where}: {name} may take values in [{lo:.6g}, {hi:.6g}], outside its declared "
            f"range [{dlo:.6g}, {dhi:.6g}] (modelDescription.xml)"
        )


def _parameter(entry, i, variables):
    where = f"parameter[{i}]"
    _check_keys(
        entry,
        {"name", "distribution", "unit", "mean", "std", "clip_sigma", "low", "high", "values"}
        | {"start", "stop", "num", "also", "note"},
        where,
    )
    name = _take(entry, "name", where, str, required=True)
    var = _fmu_parameter(variables, name, f"{where}.name")
    if var.type != "Real":
        raise StudyError(f"{where}.name: {name} is {var.type}; only Real parameters may vary")
    dist = _take(entry, "distribution", where, str, required=True)
    if dist not in DISTRIBUTIONS:
        raise StudyError(f"{where}.distribution: {dist!r} is not one of {', '.join(DISTRIBUTIONS)}")
    unit = _take(entry, "unit", where, str, default="1")
    if unit not in UNITS:
        raise StudyError(f"{where}.unit: {unit!r} is not one of {', '.join(UNITS)}")
    kw = {"name": name, "distribution": dist, "unit": unit, "note": entry.get("note", "")}
    if dist == "normal":
        if "mean" in entry:
            kw["mean"] = _si(entry["mean"], unit, f"{where}.mean")
        else:
            kw["mean"] = float(var.start)
        std = _take(entry, "std", where, None, required=True)
        kw["std"] = _si(std, unit, f"{where}.std", offset=False)
        if not kw["std"] > 0:
            raise StudyError(f"{where}.std: must be positive")
        kw["clip_sigma"] = float(entry.get("clip_sigma", DEFAULT_CLIP_SIGMA))
    elif dist == "uniform":
        kw["low"] = _si(_take(entry, "low", where, None, required=True), unit, f"{where}.low")
        kw["high"] = _si(_take(entry, "high", where, None, required=True), unit, f"{where}.high")
        if not kw["low"] < kw["high"]:
            raise StudyError(f"{where}: low must be below high")
    else:
        if "values" in entry:
            raw = _take(entry, "values", where, list)
        else:
            start = _take(entry, "start", where, None, required=True)
            stop = _take(entry, "stop", where, None, required=True)
            num = _take(entry, "num", where, int, required=True)
            raw = [float(x) for x in np.linspace(start, stop, num)]
        if not raw:
            raise StudyError(f"{where}.values: empty")
        kw["values"] = tuple(_si(v, unit, f"{where}.values[{j}]") for j, v in enumerate(raw))
    also = _take(entry, "also", where, dict, default={})
    for tied, factor in also.items():
        _fmu_parameter(variables, tied, f"{where}.also.{tied}")
        if not isinstance(factor, int | float):
            raise StudyError(f"{where}.also.{tied}: expected a factor, got {factor!r}")
    kw["also"] = {k: float(v) for k, v in also.items()}
    p = Parameter(**kw)
    lo, hi = p.support()
    _in_range(variables, name, lo, hi, where)
    for tied, factor in p.also.items():
        _in_range(
            variables,
            tied,
            min(factor * lo, factor * hi),
            max(factor * lo, factor * hi),
            f"{where}.also.{tied}",
        )
    return p


def load(path, model_description, samples=None):
    """Reads and checks the study file `path` against the FMU's `model_description` (fmpy's);
    `samples` overrides the file's sample count."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as e:
        raise StudyError(f"{path}: cannot read the study file ({e.strerror})") from e
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise StudyError(f"{path}: not valid TOML: {e}") from e
    variables = {v.name: v for v in model_description.modelVariables}
    _check_keys(doc, {"study", "base", "parameter", "evaluate", "plot", "check"}, "study file")
    head = _take(doc, "study", "study file", dict, required=True)
    _check_keys(head, {"name", "description", "samples", "seed", "batch_size"}, "study")
    name = _take(head, "name", "study", str, required=True)
    base = {}
    for key, value in _take(doc, "base", "study file", dict, default={}).items():
        var = _fmu_parameter(variables, key, f"base.{key}")
        if var.type == "Real":
            value = _si(value, "1", f"base.{key}")
            _in_range(variables, key, value, value, f"base.{key}")
        elif var.type == "Integer":
            if not isinstance(value, int) or isinstance(value, bool):
                raise StudyError(f"base.{key}: {key} is an Integer, got {value!r}")
            _in_range(variables, key, value, value, f"base.{key}")
        elif var.type == "Boolean" and not isinstance(value, bool):
            raise StudyError(f"base.{key}: {key} is a Boolean (true or false), got {value!r}")
        base[key] = value
    entries = _take(doc, "parameter", "study file", list, required=True)
    parameters = [_parameter(e, i, variables) for i, e in enumerate(entries)]
    names = [p.name for p in parameters] + [t for p in parameters for t in p.also]
    for n in names:
        if names.count(n) > 1:
            raise StudyError(f"parameter: {n} is varied twice")
        if n in base:
            raise StudyError(f"base.{n}: also a varied parameter")
    kinds = {p.distribution == "grid" for p in parameters}
    if len(kinds) > 1:
        raise StudyError("parameter: either every parameter is a grid or none is")
    method = "grid" if kinds == {True} else "monte_carlo"
    grid_size = math.prod(len(p.values) for p in parameters) if method == "grid" else 0
    n = _take(head, "samples", "study", int, default=grid_size or None)
    if samples is not None:
        n = samples
    if n is None or n < 1:
        raise StudyError("study.samples: missing or not positive (or SAMPLES)")
    if method == "grid" and n > grid_size:
        raise StudyError(f"study.samples: {n} is more than the grid's {grid_size} points")
    evaluations = _take(doc, "evaluate", "study file", dict, required=True)
    settings, fom_columns = evaluate.check_settings(evaluations, variables)
    study = Study(
        path=path,
        text=text,
        name=name,
        description=head.get("description", ""),
        samples=n,
        seed=_take(head, "seed", "study", int, default=0),
        batch_size=_take(head, "batch_size", "study", int, default=20),
        method=method,
        base=base,
        parameters=parameters,
        evaluate=settings,
        plots=_take(doc, "plot", "study file", list, default=[]),
        checks=_take(doc, "check", "study file", list, default=[]),
        fom_columns=fom_columns,
    )
    if study.batch_size < 1:
        raise StudyError("study.batch_size: must be positive")
    _check_references(study)
    return study


def _check_references(study):
    """Plots and checks name columns that exist."""
    known = set(study.fom_columns)
    params = set(study.parameter_columns())
    bases = {c.split("@")[0] for c in study.fom_columns}
    for i, plot in enumerate(study.plots):
        where = f"plot[{i}]"
        _check_keys(
            plot, {"kind", "fom", "x", "y", "panel", "title", "file", "at_mpa", "relative"}, where
        )
        kind = _take(plot, "kind", where, str, required=True)
        if kind not in ("band", "histogram", "map", "line"):
            raise StudyError(f"{where}.kind: {kind!r} is not one of band, histogram, map, line")
        fom = _take(plot, "fom", where, str, required=True)
        if fom not in bases and fom not in known:
            raise StudyError(f"{where}.fom: {fom!r} is not a figure of merit of this study")
        for axis in ("x", "y", "panel"):
            if axis in plot and plot[axis] not in params:
                raise StudyError(f"{where}.{axis}: {plot[axis]!r} is not a varied parameter")
    for i, check in enumerate(study.checks):
        where = f"check[{i}]"
        _check_keys(check, {"fom", "above", "below", "claim"}, where)
        fom = _take(check, "fom", where, str, required=True)
        for f in fom.split(">"):
            if f.strip() not in known:
                raise StudyError(f"{where}.fom: {f.strip()!r} is not a column of this study")
