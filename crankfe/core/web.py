"""Web (crank arm) superelement: a 3D elasticity model condensed onto two nodes.

Why: a crank web is a short, wide, thick block.  A beam idealisation of it misses
its weak-axis bending and its torsion with ends held against warping by 5–40 %
(issue #2, and the paper's −20.8 % on its first out-plane mode).  Here each web is
meshed as a block of triquadratic bricks (:mod:`crankfe.core.solid`); the nodes of
the face where the main journal joins, inside the journal's circle, are tied
rigidly to the journal's end node (NASTRAN RBE2), those inside the pin's circle on
the opposite face to the pin's end node; the block is then condensed statically
onto these two nodes (Guyan reduction):

    T = [I; −K_ff⁻¹ K_fb],   K_w = Tᵀ K T,   M_w = Tᵀ M T.

The condensed mass reproduces the block's exact mass, centre of gravity and inertia
(rigid-body motions lie in the span of T).  R. J. Guyan, "Reduction of stiffness and
mass matrices", AIAA J. 3 (1965) 380.  See docs/web-model.md.

Local frame of a web: axis 1 from the journal face to the pin face (±x), axis 2 the
throw's radial direction e_r, axis 3 = axis 1 × axis 2.  Front and rear webs of the
same dimensions are then the same solid, so one condensation serves both.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .solid import BoxGrid, assemble_grid

__all__ = ["WebSpec", "condensed_web", "local_frame", "web_grid"]


@dataclass(frozen=True)
class WebSpec:
    """Everything that defines a condensed web in its local frame (hashable).

    thickness t, width w, radial bounds s_min = −counterweight_extent and
    s_max = r + pin_extent, crank radius r, journal and pin radii, element size h.
    """

    thickness: float
    width: float
    s_min: float
    s_max: float
    crank_radius: float
    journal_radius: float
    pin_radius: float
    element_size: float
    E: float
    nu: float
    rho: float


def _edges(breaks: list[float], h: float) -> np.ndarray:
    """Element edges through sorted break points, each interval split to ≤ h.

    Break points closer than h/4 to a kept one are merged, to avoid slivers.
    """
    pts = sorted(breaks)
    kept = [pts[0]]
    for p in pts[1:]:
        if p - kept[-1] > 0.25 * h:
            kept.append(p)
    kept[-1] = pts[-1]
    out = [kept[0]]
    for a, b in itertools.pairwise(kept):
        n = max(1, int(np.ceil((b - a) / h - 1e-9)))
        out.extend(np.linspace(a, b, n + 1)[1:])
    return np.array(out)


def web_grid(spec: WebSpec) -> BoxGrid:
    """Grid whose lines pass through the edges of the journal and pin circles."""
    h = spec.element_size
    n_t = max(2, int(np.ceil(spec.thickness / h - 1e-9)))
    e0 = np.linspace(0.0, spec.thickness, n_t + 1)
    r, rj, rp = spec.crank_radius, spec.journal_radius, spec.pin_radius
    s_breaks = [spec.s_min, -rj, 0.0, rj, r - rp, r, r + rp, spec.s_max]
    s_breaks = [s for s in s_breaks if spec.s_min <= s <= spec.s_max]
    hw = 0.5 * spec.width
    t_breaks = [-hw, -rj, -rp, 0.0, rp, rj, hw]
    return BoxGrid(e0, _edges(s_breaks, h), _edges(t_breaks, h))


def _rigid_rows(offsets: np.ndarray) -> np.ndarray:
    """(n, 3, 6) map from a master's (u, θ) to slave displacements u + θ × d."""
    n = offsets.shape[0]
    R = np.zeros((n, 3, 6))
    R[:, :, :3] = np.eye(3)
    dx, dy, dz = offsets.T
    # θ × d = [θy dz − θz dy, θz dx − θx dz, θx dy − θy dx]
    R[:, 0, 4], R[:, 0, 5] = dz, -dy
    R[:, 1, 3], R[:, 1, 5] = -dz, dx
    R[:, 2, 3], R[:, 2, 4] = dy, -dx
    return R


def _patch_nodes(xyz: np.ndarray, face: float, centre_s: float, radius: float) -> np.ndarray:
    on_face = np.isclose(xyz[:, 0], face, rtol=0.0, atol=1e-12)
    inside = (xyz[:, 1] - centre_s) ** 2 + xyz[:, 2] ** 2 <= radius**2 * (1.0 + 1e-9)
    return np.flatnonzero(on_face & inside)


def _tie_matrix(xyz: np.ndarray, spec: WebSpec) -> tuple[sp.csc_matrix, int]:
    """G with u_full = G [q_A, q_B, u_free]; returns G and the free-DOF count."""
    n_full = 3 * xyz.shape[0]
    masters = [
        (np.zeros(3), _patch_nodes(xyz, 0.0, 0.0, spec.journal_radius)),
        (
            np.array([spec.thickness, spec.crank_radius, 0.0]),
            _patch_nodes(xyz, spec.thickness, spec.crank_radius, spec.pin_radius),
        ),
    ]
    tied = np.zeros(xyz.shape[0], dtype=bool)
    rows, cols, vals = [], [], []
    for m, (origin, nodes) in enumerate(masters):
        tied[nodes] = True
        R = _rigid_rows(xyz[nodes] - origin)
        r = (3 * nodes[:, None, None] + np.arange(3)[None, :, None]).repeat(6, axis=2)
        c = np.broadcast_to(6 * m + np.arange(6), r.shape)
        rows.append(r.ravel())
        cols.append(c.ravel())
        vals.append(R.ravel())
    free_nodes = np.flatnonzero(~tied)
    free_dofs = (3 * free_nodes[:, None] + np.arange(3)).ravel()
    rows.append(free_dofs)
    cols.append(12 + np.arange(free_dofs.size))
    vals.append(np.ones(free_dofs.size))
    G = sp.coo_matrix(
        (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
        shape=(n_full, 12 + free_dofs.size),
    ).tocsc()
    return G, free_dofs.size


@lru_cache(maxsize=64)
def condensed_web(spec: WebSpec) -> tuple[np.ndarray, np.ndarray]:
    """(K, M) 12×12 in the web's local frame, DOF (u_A, θ_A, u_B, θ_B).

    A: journal-face node on the crank axis, local (0, 0, 0);
    B: pin-face node on the pin axis, local (t, r, 0).
    """
    grid = web_grid(spec)
    xyz = grid.node_coordinates()
    K, M = assemble_grid(grid, spec.E, spec.nu, spec.rho)
    G, _ = _tie_matrix(xyz, spec)
    Kr = (G.T @ K @ G).tocsc()
    Mr = (G.T @ M @ G).tocsc()
    Kff = Kr[12:, 12:]
    Kfb = Kr[12:, :12].toarray()
    X = -spla.splu(Kff, permc_spec="MMD_AT_PLUS_A").solve(Kfb)
    T = np.vstack([np.eye(12), X])
    Kc = T.T @ (Kr @ T)
    Mc = T.T @ (Mr @ T)
    Kc = 0.5 * (Kc + Kc.T)
    Mc = 0.5 * (Mc + Mc.T)
    Kc.setflags(write=False)
    Mc.setflags(write=False)
    return Kc, Mc


def local_frame(angle: float, towards_pin: float) -> np.ndarray:
    """(3, 3) matrix Q whose columns are the web's local axes in global coordinates.

    towards_pin: +1 when the pin face lies at larger x than the journal face, else −1.
    """
    e1 = np.array([towards_pin, 0.0, 0.0])
    e2 = np.array([0.0, np.cos(angle), np.sin(angle)])
    e3 = np.cross(e1, e2)
    return np.stack([e1, e2, e3], axis=1)
