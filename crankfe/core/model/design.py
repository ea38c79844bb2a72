"""An optimisation problem on a crankshaft's counterweights (``crankfe optimize``, issue 22),
as plain records: design variables, objective terms, limits, and what one evaluation gave.

A design variable sets one web key on a group of webs that move together; its value is
absolute (a fan counterweight's radius, a rectangle's ``counterweight_extent``), turned
into the sweep's :class:`~crankfe.core.model.changes.Change` vocabulary per web
(:meth:`DesignVariable.changes`).  The objective is one term, or a weighted sum of terms
each divided by its scale (default: its value on the base design), so that
f = Σ wᵢ qᵢ(x) / sᵢ is dimensionless.  A limit g is satisfied when its margin
m = (limit − v)/s (``max``) or (v − limit)/s (``min``), s = |limit| (1 when the limit is
0), is ≥ 0.  Numpy only; no I/O.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from crankfe.core.geometry.geometry import AnyWeb, Crankshaft
from crankfe.core.geometry.webshape import FanWeb
from crankfe.core.model.changes import Change, SectorChange
from crankfe.core.requirements import Requirement

__all__ = [
    "FAN_KEYS",
    "KEYS",
    "ComparisonRow",
    "DesignVariable",
    "Evaluation",
    "Limit",
    "OptimizeProblem",
    "OptimizeRun",
    "SearchSettings",
    "Term",
    "changes_at",
    "pick_optimum",
    "point_key",
    "web_of",
]  # fmt: skip

#: a fan web's counterweight dimensions (set on each web of the variable)
FAN_KEYS = ("counterweight.radius", "counterweight.half_angle", "counterweight.thickness")
#: every key a variable may set: the fan's, a web's dimensions (absolute values; the
#: change is the difference from each web's own), an added piece's mass or radius
KEYS = (*FAN_KEYS, "counterweight_extent", "thickness", "width", "mass", "centroid_radius")


def web_of(crank: Crankshaft, w: int) -> AnyWeb:
    """Web ``w`` (1 … 2n front to rear) of ``crank``."""
    t = crank.throws[(w - 1) // 2]
    return t.front_web if w % 2 else t.rear_web


@dataclass(frozen=True)
class DesignVariable:
    """``key`` of ``webs`` between ``lower`` and ``upper`` (SI: m, rad, kg); ``fixed``:
    the other half of an added piece (its centroid radius for ``mass``, its mass for
    ``centroid_radius``); ``unit``: the SI unit of the values."""

    name: str
    key: str
    webs: tuple[int, ...]
    lower: float
    upper: float
    unit: str
    fixed: float = 0.0

    def changes(self, value: float, crank: Crankshaft) -> tuple[Change, ...]:
        """The changes that give the webs this value (on the base ``crank``)."""
        if self.key in FAN_KEYS:
            attr = self.key.split(".")[1]
            sector = SectorChange(
                radius=value if attr == "radius" else None,
                half_angle=value if attr == "half_angle" else None,
                thickness=value if attr == "thickness" else None,
            )
            return (Change(self.webs, counterweight=sector),)
        if self.key == "mass":
            return (Change(self.webs, mass=value, centroid_radius=self.fixed),)
        if self.key == "centroid_radius":
            return (Change(self.webs, mass=self.fixed, centroid_radius=value),)
        return tuple(Change((w,), **{self.key: value - getattr(web_of(crank, w), self.key)})
                     for w in self.webs)  # fmt: skip

    def base_value(self, crank: Crankshaft) -> float:
        """The value on the base design (NaN: the webs disagree, or have none)."""
        values = {_value(web_of(crank, w), self.key) for w in self.webs}
        if self.key == "mass":
            return 0.0
        one = values.pop() if len(values) == 1 else math.nan
        return math.nan if one is None else float(one)


def _value(web: AnyWeb, key: str) -> float | None:
    """A web's value of ``key`` (None: it has none)."""
    if key in FAN_KEYS:
        cw = web.counterweight if isinstance(web, FanWeb) else None
        if cw is None:
            return None
        v = getattr(cw, key.split(".")[1])
        return web.thickness if v is None else float(v)
    return float(getattr(web, key)) if hasattr(web, key) else None


@dataclass(frozen=True)
class Term:
    """One objective term: ``quantity`` (rms, runup_peak, mass, static_unbalance,
    couple_unbalance, first_mode), for rms the ``response`` at ``journal`` under
    ``load_case`` ("max": the worst) in ``component``; for runup_peak the largest RMS of
    ``response`` at ``journal`` over the speeds ``rpm`` (from, to, step); minimised
    (``maximize``: its negative); ``weight`` and ``scale`` (None: its base value) of a
    weighted sum."""

    quantity: str
    response: str | None = None
    journal: str = "max"
    load_case: str = "max"
    component: str = "radial"
    maximize: bool = False
    weight: float = 1.0
    scale: float | None = None
    rpm: tuple[float, float, float] | None = None

    @property
    def label(self) -> str:
        if self.quantity == "runup_peak" and self.rpm is not None:
            a, b, _ = self.rpm
            return f"runup_peak {self.response} {self.journal} {a:g}–{b:g} rpm ({self.component})"
        if self.quantity != "rms":
            return self.quantity
        return f"rms {self.response} {self.journal} {self.load_case} ({self.component})"


@dataclass(frozen=True)
class Limit:
    """A constraint: ``quantity`` ≤ (``sense`` max) or ≥ (min) ``limit`` [``unit``];
    ``requirement``: a ``requirements:`` item it judges (its quantity is that item's)."""

    name: str
    quantity: str
    limit: float
    sense: str
    unit: str
    requirement: Requirement | None = None

    def margin(self, value: float) -> float:
        """(limit − v)/s for max, (v − limit)/s for min; s = |limit| or 1 (NaN: −inf)."""
        if not math.isfinite(value):
            return -math.inf
        s = abs(self.limit) or 1.0
        return (self.limit - value) / s if self.sense == "max" else (value - self.limit) / s


@dataclass(frozen=True)
class SearchSettings:
    """The search: ``seed``; the global phase (differential evolution: ``population``
    members, ``generations`` after the first); the local phase (``local``: cobyla or
    none; at most ``local_evaluations``; ``tolerance``: its final step, as a fraction of
    each variable's range); ``reuse_cores``: keep the base webs' cores while it runs
    (a counterweight variant then condenses only its counterweight side: faster, but a
    fan web's kept cores hold some 240 MB a process)."""

    seed: int = 1
    population: int = 12
    generations: int = 3
    local: str = "cobyla"
    local_evaluations: int = 30
    tolerance: float = 1e-4
    initial_step: float = 0.1
    reuse_cores: bool = True


@dataclass(frozen=True)
class OptimizeProblem:
    """What to optimise: the variables, objective terms (one: its value; several: their
    weighted sum of scaled values), the limits, the search; ``case`` the loaded base
    case (carried to the workers); ``fingerprint``: of everything an evaluation's
    result depends on but its variables (the base case text, objective, limits)."""

    name: str
    path: Path
    base_case: Path
    variables: tuple[DesignVariable, ...]
    terms: tuple[Term, ...]
    limits: tuple[Limit, ...]
    search: SearchSettings
    fingerprint: str
    objective_unit: str = ""
    case: Any = field(default=None, compare=False, repr=False)

    @property
    def weighted(self) -> bool:
        return len(self.terms) > 1

    def objective(self, values: tuple[float, ...], base: tuple[float, ...]) -> float:
        """The objective from the terms' values (and the base design's, the default
        scales of a weighted sum)."""
        if not self.weighted:
            t = self.terms[0]
            return -values[0] if t.maximize else values[0]
        total = 0.0
        for t, v, b in zip(self.terms, values, base, strict=True):
            s = t.scale if t.scale is not None else b
            total += t.weight * (-v if t.maximize else v) / (abs(s) or 1.0)
        return total


def changes_at(problem: OptimizeProblem, x: tuple[float, ...]) -> tuple[Change, ...]:
    """The base case's changes at the variables' values ``x`` (in variable order)."""
    crank = problem.case.crankshaft
    return tuple(c for v, value in zip(problem.variables, x, strict=True)
                 for c in v.changes(value, crank))  # fmt: skip


@dataclass(frozen=True)
class Evaluation:
    """One design evaluated: its variables ``x`` (SI), each term's and limit's value,
    the objective, the margins, whether it is ``feasible`` (finished, every margin ≥ 0);
    ``phase``: base, global or local; ``error`` when it failed (``ok`` False);
    ``seconds`` of computing; ``index``: its order of completion in the record."""

    x: tuple[float, ...]
    ok: bool
    objective: float = math.nan
    terms: tuple[float, ...] = ()
    values: tuple[float, ...] = ()
    margins: tuple[float, ...] = ()
    phase: str = ""
    error: str = ""
    seconds: float = 0.0
    index: int = -1

    @property
    def feasible(self) -> bool:
        return self.ok and math.isfinite(self.objective) and all(m >= 0.0 for m in self.margins)

    @property
    def violation(self) -> float:
        """Σ max(0, −mᵢ): 0 when feasible (inf when it failed)."""
        if not self.ok:
            return math.inf
        return float(sum(max(0.0, -m) for m in self.margins))

    def with_index(self, index: int, phase: str | None = None) -> Evaluation:
        return dataclasses.replace(self, index=index, phase=phase or self.phase)


@dataclass(frozen=True)
class OptimizeRun:
    """An optimisation's outcome: every evaluation in the order recorded (the base case
    first, phase "base"), the base design's variable values (NaN: none), the optimum
    (the feasible design of lowest objective, else the least infeasible: ``feasible``
    says which)."""

    problem: OptimizeProblem
    evaluations: tuple[Evaluation, ...]
    base_x: tuple[float, ...]
    optimum: Evaluation

    @property
    def base(self) -> Evaluation:
        return next(e for e in self.evaluations if e.phase == "base")

    def best_so_far(self) -> list[float]:
        """The lowest feasible objective after each evaluation (NaN until one is)."""
        best, out = math.inf, []
        for e in self.evaluations:
            if e.phase != "base" and e.feasible:
                best = min(best, e.objective)
            out.append(best if math.isfinite(best) else math.nan)
        return out


def pick_optimum(evaluations: tuple[Evaluation, ...] | list[Evaluation]) -> Evaluation | None:
    """The feasible design of lowest objective (ties: the smallest x), else the finished
    one of least violation; the base case is not a candidate."""
    pool = [e for e in evaluations if e.phase != "base" and e.ok]
    feasible = [e for e in pool if e.feasible]
    if feasible:
        return min(feasible, key=lambda e: (e.objective, e.x))
    return min(pool, key=lambda e: (e.violation, e.objective, e.x)) if pool else None


def point_key(x: tuple[float, ...] | list[float] | None) -> str:
    """The memo key of a variable vector: the exact bits of each value ("base": the
    base case itself)."""
    return "base" if x is None else ",".join(float(v).hex() for v in x)


@dataclass(frozen=True)
class ComparisonRow:
    """One row of the base-against-optimum table: what, its unit, both values."""

    label: str
    unit: str
    base: float
    optimum: float

    @property
    def change_pct(self) -> float:
        return 100.0 * (self.optimum / self.base - 1.0) if self.base else math.nan
