"""Main bearings, engine block and mounts (paper §2 and Fig. 2) added to a model."""

from __future__ import annotations

import numpy as np

from crankfe.core.geometry.geometry import GeometryError, journal_spans
from crankfe.core.model.builder import ModelBuilder
from crankfe.core.model.model import NamedPoint, PointMass, Spring, journal_point
from crankfe.core.model.supports import Supports

__all__ = ["add_supports"]

_AXES = np.eye(3)


def add_supports(b: ModelBuilder, supports: Supports) -> None:
    """Add bearing springs (to ground or block) and the block on its mounts."""
    if supports.kind == "free":
        return
    if supports.kind != "installed":
        raise GeometryError(("boundary", "type"), f"unknown boundary {supports.kind!r}")
    spans = journal_spans(b.crank)
    if len(supports.bearings) != len(spans):
        raise GeometryError(
            ("boundary", "bearings"),
            f"{len(spans)} main journals need {len(spans)} bearings, got {len(supports.bearings)}",
        )
    block_node, cg = _add_block(b, supports)
    for k, ((a, c), brg) in enumerate(zip(spans, supports.bearings)):
        if brg.n_sets < 1:
            raise GeometryError(("boundary", "bearings", k, "n_sets"), "must be at least 1")
        for s in range(brg.n_sets):
            x = a + (c - a) * (s + 0.5) / brg.n_sets
            node, off_a = b.anchor(x)
            off_b = np.array([x, 0.0, 0.0]) - cg if block_node >= 0 else np.zeros(3)
            for axis, kk, cc in ((0, brg.kx, brg.cx), (1, brg.ky, brg.cy), (2, brg.kz, brg.cz)):
                if kk == 0.0 and cc == 0.0:
                    continue
                name = f"J{k + 1}_set{s + 1}_{'xyz'[axis]}"
                b.add_spring(
                    Spring(
                        name,
                        node,
                        off_a,
                        block_node,
                        off_b,
                        _AXES[axis],
                        kk / brg.n_sets,
                        cc / brg.n_sets,
                        "bearing",
                        journal_point(k),
                    )
                )


def _add_block(b: ModelBuilder, supports: Supports) -> tuple[int, np.ndarray]:
    blk = supports.block
    if blk is None:
        return -1, np.zeros(3)
    cg = np.asarray(blk.cg, dtype=float)
    node = b.add_node(cg)
    b.add_point_mass(
        PointMass(
            "block",
            node,
            blk.mass,
            np.asarray(blk.inertia, dtype=float),
            np.zeros(3),
            None,
            "block",
        )
    )
    b.add_named(NamedPoint("block", node, "block"))
    for k, mt in enumerate(blk.mounts):
        off = np.asarray(mt.position, dtype=float) - cg
        for axis, kk, cc in ((0, mt.kx, mt.cx), (1, mt.ky, mt.cy), (2, mt.kz, mt.cz)):
            b.add_spring(
                Spring(
                    f"mount{k + 1}_{'xyz'[axis]}",
                    node,
                    off,
                    -1,
                    np.zeros(3),
                    _AXES[axis],
                    kk,
                    cc,
                    "mount",
                )
            )
    return node, cg
