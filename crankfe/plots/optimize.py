"""Figures of a counterweight optimisation (issue 22): the convergence (every
evaluation's objective and the best feasible so far) and the design space (the evaluated
designs coloured by objective, infeasible ones hollow, the optimum and the base marked)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from crankfe.plots.firing import pyplot, save_figure
from crankfe.plots.style import legend_outside

if TYPE_CHECKING:
    from crankfe.core.model.design import DesignVariable, OptimizeRun

__all__ = ["plot_convergence", "plot_design_space"]


def _axis(v: DesignVariable) -> tuple[float, str]:
    """(factor, label) showing a variable in mm, deg or g."""
    if v.unit == "rad":
        return 180.0 / math.pi, f"{v.name} [deg]"
    return 1e3, f"{v.name} [{'g' if v.unit == 'kg' else 'mm'}]"


def plot_convergence(run: OptimizeRun, path: Path) -> Path:
    """Objective of each evaluation (feasible filled, infeasible hollow) and the best
    feasible so far, against the evaluation's index; the phases shaded."""
    plt = pyplot()
    p = run.problem
    fig, ax = plt.subplots(figsize=(7.5, 4.2))
    es = [e for e in run.evaluations if e.phase != "base" and e.ok]
    idx = np.array([e.index for e in es])
    obj = np.array([e.objective for e in es])
    feas = np.array([e.feasible for e in es], dtype=bool)
    ax.plot(idx[feas], obj[feas], "o", ms=4, color="tab:blue", label="feasible")
    ax.plot(idx[~feas], obj[~feas], "o", ms=4, mfc="none", color="tab:red", label="infeasible")
    best = run.best_so_far()
    ax.step([e.index for e in run.evaluations], best, where="post", color="k", lw=1.5,
            label="best feasible so far")  # fmt: skip
    local = [e.index for e in run.evaluations if e.phase == "local"]
    if local:
        ax.axvspan(min(local) - 0.5, max(local) + 0.5, color="0.92", zorder=0, label="local")
    base = run.base
    if base.ok:
        ax.axhline(base.objective, color="0.4", ls="--", lw=1, label="base case")
    ax.set_xlabel("evaluation")
    ax.set_ylabel(f"objective [{p.objective_unit}]" if p.objective_unit else "objective")
    ax.set_title(f"{p.name}: convergence", fontsize=10)
    legend_outside(ax)
    return save_figure(fig, plt, path)


def plot_design_space(run: OptimizeRun, path: Path, best: str = "optimum") -> Path:
    """The evaluated designs on the first two variables (one variable: the objective
    against it), coloured by objective; the optimum a star (labelled ``best``: "best so
    far" for a run not finished), the base a cross."""
    plt = pyplot()
    p, vs = run.problem, run.problem.variables
    es = [e for e in run.evaluations if e.phase != "base" and e.ok]
    fig, ax = plt.subplots(figsize=(6.5, 5.0))
    fx, lx = _axis(vs[0])
    x = np.array([e.x[0] for e in es]) * fx
    obj = np.array([e.objective for e in es])
    feas = np.array([e.feasible for e in es], dtype=bool)
    o = run.optimum
    if len(vs) == 1:
        order = np.argsort(x)
        ax.plot(x[order], obj[order], "-", color="0.7", lw=0.8)
        ax.plot(x[feas], obj[feas], "o", ms=4, color="tab:blue", label="feasible")
        ax.plot(x[~feas], obj[~feas], "o", ms=4, mfc="none", color="tab:red", label="infeasible")
        ax.plot([o.x[0] * fx], [o.objective], "*", ms=14, color="gold", mec="k", label=best)
        ax.set_ylabel(f"objective [{p.objective_unit}]" if p.objective_unit else "objective")
    else:
        fy, ly = _axis(vs[1])
        y = np.array([e.x[1] for e in es]) * fy
        sc = ax.scatter(x[feas], y[feas], c=obj[feas], cmap="viridis", s=22)
        ax.scatter(x[~feas], y[~feas], facecolors="none", edgecolors="tab:red", s=22,
                   label="infeasible")  # fmt: skip
        if feas.any():
            fig.colorbar(sc, ax=ax, label=f"objective [{p.objective_unit}]")
        ax.plot([o.x[0] * fx], [o.x[1] * fy], "*", ms=16, color="gold", mec="k", label=best)
        b = run.base_x
        if all(math.isfinite(v) for v in b[:2]):
            ax.plot([b[0] * fx], [b[1] * fy], "x", ms=10, color="k", label="base case")
        # the box dashed, and 4 % beyond it: an optimum on a bound shows whole
        for v, f, line, lim in ((vs[0], fx, ax.axvline, ax.set_xlim),
                                (vs[1], fy, ax.axhline, ax.set_ylim)):  # fmt: skip
            lo, hi = v.lower * f, v.upper * f
            for bound in (lo, hi):
                line(bound, color="0.6", ls="--", lw=0.8, zorder=0)
            lim(lo - 0.04 * (hi - lo), hi + 0.04 * (hi - lo))
        ax.set_ylabel(ly)
    ax.set_xlabel(lx)
    ax.set_title(f"{p.name}: design space ({len(es)} designs)", fontsize=10)
    ax.legend(fontsize=8)
    return save_figure(fig, plt, path)
