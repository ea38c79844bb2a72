"""The HDF5 file of ``crankfe optimize`` (kind ``optimize``), written as each evaluation
completes and read back by :func:`crankfe.open` and by a resumed run.

Layout (SI; angles in rad)::

    /                    attrs kind, schema_version, crankfe_version, created_utc, name,
                         optimize_file, base_case, fingerprint, status (running, done),
                         problem (JSON: variables, terms, limits, search)
    /optimize            attrs objective, objective_unit, n_evaluations
    /optimize/variables  name, key, webs, lower, upper, base (attr units, per variable)
    /optimize/evaluations  x (n, n_var) [units per variable], objective (n,) [units],
                         terms (n, n_terms), values (n, n_limits) [units per column],
                         margins (n, n_limits), feasible, ok, phase, error,
                         seconds [s], index
    /optimize/optimum    x [units per variable]; attrs index, objective, feasible
    /optimize/comparison label, unit, base, optimum (attr units: the unit column)

The file is rewritten whole into a temporary file and renamed over the old one after
every evaluation, so a kill at any instant (``kill -9``) leaves the previous whole file,
holding every evaluation finished before it.
"""

from __future__ import annotations

import dataclasses
import json
import math
from datetime import datetime, timezone
from pathlib import Path
from typing import Any

import h5py
import numpy as np

from crankfe.core.model.design import (
    ComparisonRow,
    DesignVariable,
    Evaluation,
    Limit,
    OptimizeProblem,
    OptimizeRun,
    SearchSettings,
    Term,
    pick_optimum,
    point_key,
)
from crankfe.core.requirements import Requirement
from crankfe.core.runtime.atomic import finish

from .errors import ResultFileError
from .results import h5_strings, stamp

__all__ = ["OptimizeStore", "problem_json", "read_optimize"]


def problem_json(p: OptimizeProblem) -> str:
    """The problem's records as JSON (everything but the loaded case)."""
    return json.dumps({
        "name": p.name, "path": str(p.path), "base_case": str(p.base_case),
        "variables": [dataclasses.asdict(v) for v in p.variables],
        "terms": [dataclasses.asdict(t) for t in p.terms],
        "limits": [dataclasses.asdict(lim) for lim in p.limits],
        "search": dataclasses.asdict(p.search), "fingerprint": p.fingerprint,
        "objective_unit": p.objective_unit,
    })  # fmt: skip


def _problem(text: str) -> OptimizeProblem:
    d = json.loads(text)

    def limit(a: dict[str, Any]) -> Limit:
        r = a.pop("requirement")
        req = None
        if r is not None:
            r["orders"] = tuple(r["orders"])
            r["rpm"] = tuple(r["rpm"]) if r["rpm"] is not None else None
            req = Requirement(**r)
        return Limit(**a, requirement=req)

    variables = tuple(DesignVariable(**{**v, "webs": tuple(v["webs"])}) for v in d["variables"])
    return OptimizeProblem(d["name"], Path(d["path"]), Path(d["base_case"]), variables,
                           tuple(_term(t) for t in d["terms"]),
                           tuple(limit(a) for a in d["limits"]), SearchSettings(**d["search"]),
                           d["fingerprint"], d["objective_unit"])  # fmt: skip


def _term(t: dict[str, Any]) -> Term:
    """A term from its JSON (a run-up term's speeds back to a tuple)."""
    rpm = t.pop("rpm", None)
    return Term(**t, rpm=tuple(rpm) if rpm is not None else None)


class OptimizeStore:
    """The evaluations of one problem, kept in ``path`` (:class:`EvaluationStore`): a
    file of the same problem (same fingerprint) is resumed, any other replaced."""

    def __init__(self, path: str | Path, problem: OptimizeProblem) -> None:
        self.path, self.problem = Path(path), problem
        self.rows: dict[str, Evaluation] = {}
        if self.path.is_file():
            try:
                with h5py.File(self.path, "r") as f:
                    same = _text(f.attrs.get("fingerprint", "")) == problem.fingerprint
                    rows = _evaluations(f["optimize/evaluations"]) if same else []
            except (OSError, KeyError, ValueError):
                rows = []
            n = len(problem.variables)
            self.rows = {("base" if e.phase == "base" else point_key(e.x)): e
                         for e in rows if e.phase == "base" or len(e.x) == n}  # fmt: skip

    def finished(self) -> dict[str, Evaluation]:
        return dict(self.rows)

    def write(self, e: Evaluation) -> None:
        """Record ``e`` and rewrite the file (atomically)."""
        self.rows["base" if e.phase == "base" else point_key(e.x)] = e
        self._write(None, ())

    def finish(self, run: OptimizeRun, rows: tuple[ComparisonRow, ...]) -> None:
        """The file with the optimum and the comparison table (status done)."""
        self._write(run, rows)

    def _write(self, run: OptimizeRun | None, rows: tuple[ComparisonRow, ...]) -> None:
        tmp = self.path.with_name(f".{self.path.name}.tmp")
        self.path.parent.mkdir(parents=True, exist_ok=True)
        with h5py.File(tmp, "w") as f:
            p = self.problem
            stamp(f, "optimize")
            f.attrs.update(created_utc=datetime.now(timezone.utc).isoformat(timespec="seconds"),
                           name=p.name, optimize_file=str(p.path), base_case=str(p.base_case),
                           fingerprint=p.fingerprint, problem=problem_json(p),
                           status="done" if run is not None else "running")  # fmt: skip
            g = f.create_group("optimize")
            evaluations = sorted(self.rows.values(), key=lambda e: e.index)
            g.attrs.update(objective=_objective_label(p), objective_unit=p.objective_unit,
                           n_evaluations=len(evaluations))  # fmt: skip
            _write_variables(g, p, run)
            _write_evaluations(g.create_group("evaluations"), p, evaluations)
            if run is not None:
                o = g.create_group("optimum")
                o.create_dataset("x", data=np.array(run.optimum.x)).attrs["units"] = _units(p)
                o.attrs.update(index=run.optimum.index, objective=run.optimum.objective,
                               feasible=run.optimum.feasible)  # fmt: skip
                _write_comparison(g.create_group("comparison"), rows)
        finish(tmp, self.path)


def _objective_label(p: OptimizeProblem) -> str:
    if len(p.terms) == 1:
        t = p.terms[0]
        return f"{'maximize' if t.maximize else 'minimize'} {t.label}"
    return "minimize " + " + ".join(f"{t.weight:g} {t.label}/scale" for t in p.terms)


def _units(p: OptimizeProblem) -> np.ndarray:
    return h5_strings(v.unit for v in p.variables)


def _write_variables(g: h5py.Group, p: OptimizeProblem, run: OptimizeRun | None) -> None:
    v = g.create_group("variables")
    vs = p.variables
    v["name"], v["key"] = h5_strings(x.name for x in vs), h5_strings(x.key for x in vs)
    v["webs"] = h5_strings(",".join(map(str, x.webs)) for x in vs)
    if run is not None:
        base = list(run.base_x)
    elif p.case is not None:  # while the run goes: the base case's own values
        base = [x.base_value(p.case.crankshaft) for x in vs]
    else:
        base = [math.nan] * len(vs)
    for name, data in (("lower", [x.lower for x in vs]), ("upper", [x.upper for x in vs]),
                       ("base", base)):  # fmt: skip
        v.create_dataset(name, data=np.array(data, dtype=float)).attrs["units"] = _units(p)


def _write_evaluations(g: h5py.Group, p: OptimizeProblem, rows: list[Evaluation]) -> None:
    n, nv = len(rows), len(p.variables)
    x = np.full((n, nv), np.nan)
    for i, e in enumerate(rows):
        if len(e.x) == nv:
            x[i] = e.x
    g.create_dataset("x", data=x).attrs["units"] = _units(p)
    g.create_dataset("objective", data=np.array([e.objective for e in rows], dtype=float)
                     ).attrs["units"] = p.objective_unit  # fmt: skip
    term_units = h5_strings(_term_unit(p, t) for t in p.terms)
    for name, width, units in (("terms", len(p.terms), term_units),
                               ("values", len(p.limits), h5_strings(x.unit for x in p.limits)),
                               ("margins", len(p.limits), "1")):  # fmt: skip
        data = np.full((n, width), np.nan)
        for i, e in enumerate(rows):
            row = getattr(e, name)
            if len(row) == width:
                data[i] = row
        ds = g.create_dataset(name, data=data)
        if units is not None:
            ds.attrs["units"] = units
    for flag in ("feasible", "ok"):  # flags: dimensionless (docs/results-format.md, Units)
        g.create_dataset(flag, data=np.array([getattr(e, flag) for e in rows], dtype=bool))
        g[flag].attrs["units"] = "1"
    g["phase"], g["error"] = h5_strings(e.phase for e in rows), h5_strings(e.error for e in rows)
    g.create_dataset("seconds", data=np.array([e.seconds for e in rows])).attrs["units"] = "s"
    g.create_dataset("index", data=np.array([e.index for e in rows], dtype=np.int64))
    g["index"].attrs["units"] = "1"


def _term_unit(p: OptimizeProblem, t: Term) -> str:
    from crankfe.core.dynamics.quantities import UNITS

    fixed = {"static_unbalance": "kg m", "couple_unbalance": "kg m^2", "mass": "kg",
             "first_mode": "Hz"}  # fmt: skip
    return UNITS[t.response or ""] if t.quantity in ("rms", "runup_peak") else fixed[t.quantity]


def _write_comparison(g: h5py.Group, rows: tuple[ComparisonRow, ...]) -> None:
    g["label"], g["unit"] = h5_strings(r.label for r in rows), h5_strings(r.unit for r in rows)
    for name in ("base", "optimum"):
        ds = g.create_dataset(name, data=np.array([getattr(r, name) for r in rows], dtype=float))
        ds.attrs["units"] = h5_strings(r.unit for r in rows)


def _evaluations(g: h5py.Group) -> list[Evaluation]:
    x, obj = g["x"][()], g["objective"][()]
    terms, values, margins = g["terms"][()], g["values"][()], g["margins"][()]
    ok, phase, error = g["ok"][()], _strs(g["phase"]), _strs(g["error"])
    seconds, index = g["seconds"][()], g["index"][()]
    out = []
    for i in range(len(obj)):
        xs = () if phase[i] == "base" else tuple(float(v) for v in x[i])
        out.append(Evaluation(xs, bool(ok[i]), float(obj[i]), _row(terms[i]), _row(values[i]),
                              _row(margins[i]), phase[i], error[i], float(seconds[i]),
                              int(index[i])))  # fmt: skip
    return out


def _row(a: np.ndarray) -> tuple[float, ...]:
    return tuple(float(v) for v in a)


def read_optimize(
    path: str | Path,
) -> tuple[OptimizeRun, tuple[ComparisonRow, ...], dict[str, str]]:
    """(the run, the comparison rows, the root attributes as text) of a file; a run not
    finished (status ``running``: still going, or killed) has its best design so far as
    the optimum (:func:`pick_optimum`) and no comparison rows."""
    with h5py.File(path, "r") as f:
        attrs = {k: _text(v) for k, v in f.attrs.items()}
        problem = _problem(attrs["problem"])
        g = f["optimize"]
        evaluations = tuple(sorted(_evaluations(g["evaluations"]), key=lambda e: e.index))
        base_x = _row(g["variables/base"][()])
        rows: tuple[ComparisonRow, ...] = ()
        if "optimum" in g:
            index = int(g["optimum"].attrs["index"])
            c = g["comparison"]
            columns = zip(_strs(c["label"]), _strs(c["unit"]), c["base"][()], c["optimum"][()])
            rows = tuple(ComparisonRow(lab, unit, float(b), float(o))
                         for lab, unit, b, o in columns)  # fmt: skip
            optimum = next(e for e in evaluations if e.index == index)
        else:
            best = pick_optimum(evaluations)
            if best is None:
                what = "not finished (status running), no design evaluated yet"
                raise ResultFileError(path, f"an optimisation {what}: a rerun resumes it")
            optimum = best
    return OptimizeRun(problem, evaluations, base_x, optimum), rows, attrs


def _strs(ds: h5py.Dataset) -> list[str]:
    return [_text(v) for v in ds[()]]


def _text(v: object) -> str:
    if isinstance(v, bytes):
        return v.decode()
    return str(v.item()) if isinstance(v, np.generic) else str(v)


def _shown(value: float, unit: str) -> tuple[str, str]:
    """A value in the unit a reader expects (angles in degrees, lengths in mm)."""
    if not math.isfinite(value):
        return "-", unit
    if unit == "rad":
        return f"{math.degrees(value):.6g}", "deg"
    if unit == "m":
        return f"{value * 1e3:.6g}", "mm"
    if unit in ("kg m", "kg m^2") and abs(value) < 1e-9:
        return "0", unit
    return f"{value:.6g}", unit


def comparison_lines(rows: tuple[ComparisonRow, ...]) -> list[tuple[str, str, str, str, str]]:
    """(what, unit, base, optimum, change %) of each row, as text."""
    out = []
    for r in rows:
        base, unit = _shown(r.base, r.unit)
        opt, _ = _shown(r.optimum, r.unit)
        ch = r.change_pct
        change = f"{ch:+.2f}" if math.isfinite(ch) and r.unit not in ("kg m", "kg m^2") else "-"
        out.append((r.label, unit, base, opt, change))
    return out


def optimize_markdown(run: OptimizeRun, rows: tuple[ComparisonRow, ...]) -> str:
    """``<name>_optimize.md``: the optimum, the base against it, the search."""
    p, o = run.problem, run.optimum
    n = len([e for e in run.evaluations if e.phase != "base"])
    state = "feasible" if o.feasible else "INFEASIBLE (no evaluated design meets every limit)"
    lines = [f"# {p.name}: {_objective_label(p)}", "",
             f"Optimum: evaluation {o.index}, objective {o.objective:.6g} {p.objective_unit}"
             f" ({state}); {n} designs evaluated.", "",
             "| | unit | base | optimum | change % |", "|---|---|---:|---:|---:|"]  # fmt: skip
    lines += [f"| {a} | {u} | {b} | {c} | {d} |" for a, u, b, c, d in comparison_lines(rows)]
    if p.limits:
        lines += ["", "| limit | value | bound | margin % |", "|---|---:|---:|---:|"]
        for lim, v, m in zip(p.limits, o.values, o.margins):
            lines.append(f"| {lim.name} | {v:.6g} {lim.unit} | {lim.sense} {lim.limit:.6g} "
                         f"| {100 * m:+.2f} |")  # fmt: skip
    return "\n".join(lines) + "\n"


__all__ += ["comparison_lines", "optimize_markdown"]
