"""``<name>_optimum.yaml``: the base case with only the optimised keys changed.

Where every web of a variable takes its value from one key of the base case file (the
common ``crankshaft.webs`` section, or one override), that value is replaced in place
(the rest of the file, comments and units included, kept byte for byte, as
:func:`crankfe.io.update_case.case_with` does, but for the comment that ends a changed
value's line: it described the old value, and says so, after the keys set).  Otherwise
(a key the file leaves at its default, webs that share a key with webs the variable does
not move, an added piece) the case is written from its parsed data with per-web
overrides and ``counterweights`` entries, comments lost.  Either text is read back as a
case and its crankshaft compared with the optimum's: a text that does not give the
optimum is never written.
"""

from __future__ import annotations

import copy
import math
import re
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from crankfe.core.geometry.crankmass import geometry_mass_properties
from crankfe.core.geometry.geometry import Crankshaft
from crankfe.core.model.design import FAN_KEYS, DesignVariable, OptimizeProblem, changes_at, web_of
from crankfe.core.model.variants import apply_changes

from .case import Case, load_case
from .case_webs import web_yaml_path
from .yamlsrc import KeyPath

__all__ = ["optimum_case"]

_REL = 1e-7  # the values are written to 9 significant digits


def _text_of(v: DesignVariable, value: float) -> str:
    if v.unit == "rad":
        return f"{math.degrees(value):.9g} deg"
    if v.unit == "kg":
        return f"{value * 1e3:.9g} g"
    return f"{value * 1e3:.9g} mm"


def _rest(v: DesignVariable) -> KeyPath:
    return tuple(v.key.split(".")) if v.key in FAN_KEYS else (v.key,)


def _spliced(case: Case, problem: OptimizeProblem, x: tuple[float, ...]) -> str | None:
    """The text with each variable's one source key replaced (None: not possible)."""
    webs_spec = case.spec.crankshaft.webs
    n_webs = 2 * case.crankshaft.n_throws
    edits: dict[tuple[int, int], str] = {}
    changed: dict[tuple[int, int], list[str]] = {}  # a line's comment: the keys set on it
    for v, value in zip(problem.variables, x, strict=True):
        if v.key in ("mass", "centroid_radius"):
            return None
        rest = _rest(v)
        paths = {web_yaml_path(webs_spec, w, rest, case.source) for w in range(1, n_webs + 1)
                 if w in v.webs}  # fmt: skip
        if len(paths) != 1:
            return None
        (path,) = paths
        others = [w for w in range(1, n_webs + 1) if w not in v.webs
                  and web_yaml_path(webs_spec, w, rest, case.source) == path]  # fmt: skip
        span = case.source.spans.get(path)
        if others or span is None or path[-1] != rest[-1]:
            return None
        edits[span] = _text_of(v, value)
        comment = _comment_after(case.text, span[1])
        if comment is not None:
            changed.setdefault(comment, []).append(str(rest[-1]))
    for (a, b), keys in changed.items():
        note = _base_note(case.text[a + 1 : b].strip())
        was = f" (the base case's: {note})" if note else ""
        edits[a, b] = f"# {', '.join(keys)} set by crankfe optimize{was}"
    text = case.text
    for (a, b), new in sorted(edits.items(), reverse=True):
        text = text[:a] + new + text[b:]
    return text


def _comment_after(text: str, end: int) -> tuple[int, int] | None:
    """The span of the comment that ends the line of a value ending at ``end`` (its
    ``#`` to the line's end; a ``#`` inside quotes is none), None without one: it
    described the value replaced."""
    start = text.rfind("\n", 0, end) + 1
    stop = text.find("\n", end)
    stop = len(text) if stop < 0 else stop
    quote = ""
    for i in range(start, stop):
        ch = text[i]
        if quote:
            quote = "" if ch == quote else quote
        elif ch in "'\"":
            quote = ch
        elif ch == "#" and (i == start or text[i - 1] in " \t"):
            return i, stop
    return None


def _base_note(comment: str) -> str:
    """The base case's own words of a line's comment (an optimum's: what it said)."""
    found = re.fullmatch(r".* set by crankfe optimize \(the base case's: (.*)\)", comment)
    return found.group(1) if found else comment


def _dumped(case: Case, problem: OptimizeProblem, x: tuple[float, ...], goal: Crankshaft) -> str:
    """The case from its data, each moved web's keys as an override, pieces as entries."""
    import yaml

    data: dict[str, Any] = copy.deepcopy(case.source.data)
    crank = data.setdefault("crankshaft", {})
    pieces: set[int] = set()
    for v, value in zip(problem.variables, x, strict=True):
        if v.key in ("mass", "centroid_radius"):
            pieces |= set(v.webs)
            continue
        rest = _rest(v)
        for w in v.webs:
            over = crank.setdefault("webs", {}).setdefault("overrides", {}).setdefault(w, {})
            if len(rest) == 2:
                if not isinstance(over.get(rest[0]), dict):
                    over[rest[0]] = {}
                over[rest[0]][rest[1]] = _text_of(v, value)
            else:
                over[rest[0]] = _text_of(v, value)
    if pieces:
        kept = [c for c in crank.get("counterweights", []) if c.get("web") not in pieces]
        for w in sorted(pieces):
            t = goal.throws[(w - 1) // 2]
            cw = t.front_counterweight if w % 2 else t.rear_counterweight
            if cw is not None:
                kept.append({"web": w, "mass": float(cw.mass),
                             "centroid_radius": float(cw.centroid_radius),
                             "inertia": [list(map(float, row)) for row in cw.inertia]})  # fmt: skip
        crank["counterweights"] = kept
    return yaml.safe_dump(data, sort_keys=False, allow_unicode=True)


def _close(a: float, b: float) -> bool:
    return abs(a - b) <= _REL * max(abs(a), abs(b), 1e-12)


def _gives(text: str, case: Case, problem: OptimizeProblem, x: tuple[float, ...],
           goal: Crankshaft) -> bool:  # fmt: skip
    """Whether ``text``, read as a case beside the base case, has the optimum's webs."""
    with tempfile.TemporaryDirectory(dir=case.path.parent) as td:
        path = Path(td) / case.path.name
        path.write_text(text, encoding="utf-8")
        try:
            got = load_case(path).crankshaft
        except Exception:
            return False
    a, b = geometry_mass_properties(got), geometry_mass_properties(goal)
    for p, q in ((a.mass, b.mass), (a.cg, b.cg), (a.inertia, b.inertia)):
        pa, qa = np.asarray(p, dtype=float), np.asarray(q, dtype=float)
        scale = max(float(np.max(np.abs(qa))), 1e-300) if pa.size > 1 else abs(float(qa))
        if float(np.max(np.abs(pa - qa))) > _REL * max(scale, float(np.max(np.abs(pa)))):
            return False
    for w in range(1, 2 * goal.n_throws + 1):
        if type(web_of(got, w)) is not type(web_of(goal, w)):
            return False
    return all(_close(float(web_of(got, w).thickness),
                      float(web_of(goal, w).thickness))
               for w in range(1, 2 * goal.n_throws + 1))  # fmt: skip


def optimum_case(problem: OptimizeProblem, x: tuple[float, ...]) -> str:
    """The text of the base case at the optimum ``x`` (ValueError: none could be made)."""
    case: Case = problem.case
    goal = apply_changes(case.crankshaft, changes_at(problem, x))
    header = (
        f"# {problem.name}: the optimum of {problem.path.name} (crankfe optimize),\n"
        f"# the base case {case.path.name} with only the optimised keys changed\n"
    )
    for make in (lambda: _spliced(case, problem, x), lambda: _dumped(case, problem, x, goal)):
        text = make()
        if text is not None and _gives(text, case, problem, x, goal):
            return header + text
    raise ValueError("the optimum could not be written as a case file that reads back to it")
