"""What a study keeps between the variants of a part that changes beyond a cut (issue #8 §2).

A counterweight variant changes a web only on the counterweight side of its journal
boss; the rest of the web, its core, is the same in every variant.  :class:`Cut` says
where a part changes; a sweep turns keeping on (:func:`keep_cores`) and each half of a
cut part then keeps its core reduced onto the masters and the separator
(:class:`crankfe.core.twolevel.ReducedCore`), which later variants couple their changed
bricks to instead of condensing the whole half again.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from .twolevel import ReducedCore

__all__ = [
    "Cut",
    "KeptHalf",
    "keep_cores",
    "keeps_cores",
    "kept_half",
    "on_keeping_change",
    "remember_half",
]


@dataclass(frozen=True)
class Cut:
    """Where a part changes between the variants of a study: points with coordinate
    ``axis`` below ``value`` and, if ``radius`` > 0, farther than ``radius`` from the
    part's axis 0 (a fan web's counterweight side outside its journal boss); ``key``
    names what is the same in all of them (the core)."""

    key: object
    axis: int
    value: float
    radius: float = 0.0

    def below(self, points: np.ndarray) -> np.ndarray:
        """Whether each point (..., 3) lies in the changing part."""
        out = points[..., self.axis] < self.value
        if self.radius > 0.0:
            out &= np.hypot(points[..., 1], points[..., 2]) > self.radius
        return out

    def touches(self, elements: np.ndarray) -> np.ndarray:
        """Whether each element (its nodes, (n_e, k, 3)) reaches into the changing part.

        A node there, or, with a radius, a point of the element's box on the changing
        side of the plane farther than the radius from the axis: a brick across the
        plane whose nodes all lie inside the circle or on the plane's other side can
        still reach out there (its corner on the plane), and its integration over the
        part's shape then depends on what changes."""
        out = np.any(self.below(elements), axis=1)
        if self.radius > 0.0:
            a, b = self.axis, 3 - self.axis  # the in-plane axes 1 and 2
            lo, hi = elements.min(axis=1), elements.max(axis=1)
            near_side = np.minimum(hi[:, a], self.value)
            far_a = np.maximum(np.abs(lo[:, a]), np.abs(near_side))
            far_b = np.maximum(np.abs(lo[:, b]), np.abs(hi[:, b]))
            out |= (lo[:, a] < self.value) & (np.hypot(far_a, far_b) > self.radius)
        return out


@dataclass(frozen=True)
class KeptHalf:
    """What a later variant of a cut part reuses: its core reduced, and a digest of the
    core's bricks (:func:`crankfe.core.craig_bampton._signature`) that it is valid for."""

    core: ReducedCore
    signature: bytes


_KEPT: dict[object, KeptHalf] = {}
_LIMIT = [0]


_ON_CHANGE: list[Callable[[], None]] = []


def on_keeping_change(fn: Callable[[], None]) -> None:
    """Call ``fn`` whenever keeping is turned on or off (a cache of condensed parts
    holds results of one kind only)."""
    _ON_CHANGE.append(fn)


def keep_cores(n: int) -> None:
    """Keep the reduced cores of the last ``n`` cut part halves (0, the default: none;
    a web half's holds some 10 MB).  While on, the parts that have a cut are condensed
    coupled to their kept cores (:mod:`crankfe.core.twolevel`)."""
    was = keeps_cores()
    _LIMIT[0] = max(0, int(n))
    if keeps_cores() != was:
        for fn in _ON_CHANGE:
            fn()
    while len(_KEPT) > _LIMIT[0]:
        _KEPT.pop(next(iter(_KEPT)))


def keeps_cores() -> bool:
    return _LIMIT[0] > 0


def kept_half(key: object) -> KeptHalf | None:
    return _KEPT.get(key)


def remember_half(key: object, half: KeptHalf) -> None:
    """Keep ``half`` under ``key`` (the oldest entry goes beyond the limit)."""
    if _LIMIT[0] == 0:
        return
    _KEPT.pop(key, None)
    _KEPT[key] = half
    keep_cores(_LIMIT[0])
