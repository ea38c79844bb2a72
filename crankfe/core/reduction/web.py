"""Web (crank arm) superelement: a 3D elasticity model condensed onto two nodes.

Why: a crank web is a short, wide, thick block.  A beam idealisation of it misses
its weak-axis bending and its torsion with ends held against warping by 5–40 %
(issue #2, and the paper's −20.8 % on its first out-plane mode).  Here each web, with
short lengths of its main journal and crank pin ("stubs", :mod:`crankfe.core.model.placement`),
is meshed with triquadratic bricks (:mod:`crankfe.core.elements.solid`).  Each stub is tied to
the web face by the block's biquadratic interpolation; its far end is a section
following the rigid motion of a beam node (A on the crank axis, B on the pin axis)
plus polynomial shapes (:mod:`crankfe.core.elements.interface`).  The solid is then reduced onto
A, B, their section shapes and the web's first fixed-interface modes (Craig–Bampton,
:func:`condensed_web`; Guyan when ``n_modes`` = 0).

The condensed mass carries the exact mass, centre of gravity and inertia of the
block and stubs: rigid-body motions lie in the span of the reduction basis, the stub
density is scaled to the exact cylinder volume, and the mapped disks' small
second-moment defect (~1e-6) is added to node A's rotary inertia.  See
docs/web-model.md.

Local frame of a web: axis 1 from the journal face to the pin face (±x), axis 2 the
throw's radial direction e_r, axis 3 = axis 1 × axis 2.  Front and rear webs of the
same dimensions are then the same solid, so one condensation serves both.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass, replace
from functools import lru_cache, partial
from typing import TYPE_CHECKING

import numpy as np

from crankfe.core.elements.interface import RIGID_PARITY, extra_parity, interface_fields, n_extra
from crankfe.core.elements.solid import (
    BoxGrid,
    graded_edges,
    hex27_distinct,
    shape_face9,
    structured_connectivity,
)
from crankfe.core.elements.ties import Tie, tie_matrix
from crankfe.core.geometry.webshape import FanWeb, OutlineWeb

if TYPE_CHECKING:
    from crankfe.core.reduction.reuse import Cut
    from crankfe.core.reduction.webshaped import ShapedBricks

__all__ = [
    "WebSpec",
    "condensed_web",
    "stub_mesh",
    "tip_point",
    "web_grid",
    "web_mesh",
]


@dataclass(frozen=True)
class WebSpec:
    """Everything that defines a condensed web in its local frame (hashable).

    thickness t, width w, radial bounds s_min = −counterweight_extent and
    s_max = r + pin_extent, crank radius r, journal and pin radii, the lengths of
    the journal and pin stubs modelled in 3D with the web, element size h.
    """

    thickness: float
    width: float
    s_min: float
    s_max: float
    crank_radius: float
    journal_radius: float
    pin_radius: float
    journal_stub: float
    pin_stub: float
    element_size: float
    E: float
    nu: float
    rho: float
    n_modes: int = 6
    interface_degree: int = 1  # sections A and B: 1 rigid (RBE2), 2 or 3 deformable
    shape: FanWeb | OutlineWeb | None = None  # None: the block (width, s_min, s_max)

    def key_tag(self) -> str:
        """What the store adds to this web's key: "|swept" when condensed in a sweep
        with a kept core (which, kept reduced, gives modes equal to a direct
        condensation's to ~1e-7, not bit for bit), so that a later command's result never
        depends on whether a sweep ran before."""
        reuse = sys.modules.get(f"{__package__}.reuse")  # not imported: nothing keeps cores
        if reuse is None or not reuse.keeps_cores():
            return ""
        return "|swept" if sweep_cut(self) is not None else ""


def web_grid(spec: WebSpec) -> BoxGrid:
    """Grid of the block; its lines pass through the edges of the journal and pin
    (a shaped web's: :func:`crankfe.core.reduction.webshaped.shaped_grid`)."""
    if spec.shape is not None:
        from crankfe.core.reduction.webshaped import shaped_grid

        return shaped_grid(spec)
    h = spec.element_size
    n_t = max(3, int(np.ceil(spec.thickness / h - 1e-9)))
    e0 = np.linspace(0.0, spec.thickness, n_t + 1)
    r, rj, rp = spec.crank_radius, spec.journal_radius, spec.pin_radius
    s_breaks = [spec.s_min, -rj, 0.0, rj, r - rp, r, r + rp, spec.s_max]
    s_breaks = [s for s in s_breaks if spec.s_min <= s <= spec.s_max]
    hw = 0.5 * spec.width
    half = graded_edges([0.0, rp, rj, hw], h, (-1.0, max(rp, rj)))  # mirrored: symmetric in τ
    s_edges = graded_edges(s_breaks, h, (-rj, r + rp))
    return BoxGrid(e0, s_edges, np.concatenate([-half[:0:-1], half]))


def _disk_points(n: int) -> np.ndarray:
    """(2n+1)² points of the unit disk: square grid blended onto the circle.

    p = q + ρ² (c − q), q the square point, ρ = max(|u|, |v|), c = q ρ / |q|.
    """
    u = np.linspace(-1.0, 1.0, 2 * n + 1)
    U, V = np.meshgrid(u, u, indexing="ij")
    q = np.stack([U.ravel(), V.ravel()], axis=1)
    rho = np.max(np.abs(q), axis=1)
    norm = np.linalg.norm(q, axis=1)
    c = np.zeros_like(q)
    nz = norm > 0
    c[nz] = q[nz] * (rho[nz] / norm[nz])[:, None]
    return q + (rho**2)[:, None] * (c - q)


def stub_mesh(
    radius: float, centre_s: float, x0: float, x1: float, h: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Cylinder of ``radius`` on the axis (s = centre_s, τ = 0) from ξ = x0 to x1.

    Returns node coordinates (n, 3), brick connectivity, and the node indices of
    the faces at x0 and x1.
    """
    n = max(2, int(np.ceil(2.0 * radius / h - 1e-9)))  # n Q2 elements across
    n_l = max(1, int(np.ceil(abs(x1 - x0) / h - 1e-9)))
    disk = radius * _disk_points(n)
    xs = np.linspace(x0, x1, 2 * n_l + 1)
    X = np.concatenate(
        [np.column_stack([np.full(len(disk), x), disk[:, 0] + centre_s, disk[:, 1]]) for x in xs]
    )
    shape = (2 * n_l + 1, 2 * n + 1, 2 * n + 1)
    per = len(disk)
    return X, structured_connectivity(shape), np.arange(per), np.arange(per) + (len(xs) - 1) * per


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


def _face_weights(grid: BoxGrid, face_i0: int, pts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Block face nodes (n, 9) and Q2 weights (n, 9) interpolating points (s, τ)."""
    _n0, n1, n2 = grid.shape
    cols = []
    local = []
    for edges, coord in ((grid.e1, pts[:, 0]), (grid.e2, pts[:, 1])):
        e = np.clip(np.searchsorted(edges, coord, side="right") - 1, 0, edges.size - 2)
        mid = 0.5 * (edges[e] + edges[e + 1])
        local.append(np.clip(2.0 * (coord - mid) / (edges[e + 1] - edges[e]), -1.0, 1.0))
        cols.append(e)
    a = 2 * cols[0][:, None] + np.arange(3)
    b = 2 * cols[1][:, None] + np.arange(3)
    nodes = (face_i0 * n1 + a[:, :, None]) * n2 + b[:, None, :]
    return nodes.reshape(-1, 9), shape_face9(local[0], local[1])


@dataclass(frozen=True)
class _WebMesh:
    X: np.ndarray
    conn: np.ndarray
    slaves: list[tuple[np.ndarray, np.ndarray, np.ndarray]]  # (nodes, masters (n, 9), w)
    ties: list[Tie]  # sections A and B, patch W
    n_master: int  # master DOF: (u, θ) of A, B, W, then the shapes of A and B
    stubs: list[tuple[slice, float]]  # (elements, exact volume) of the round stubs
    cut: ShapedBricks | None = None  # a shaped web's cut bricks, else None


def _master_columns(spec: WebSpec) -> list[np.ndarray]:
    """Master DOF columns of A, B and W: [A, B, W rigid | A shapes | B shapes]."""
    ne = n_extra(spec.interface_degree)
    rigid = [np.arange(6 * k, 6 * k + 6) for k in range(N_MASTERS)]
    a, b = (6 * N_MASTERS + np.arange(k * ne, (k + 1) * ne) for k in range(2))
    return [np.concatenate([rigid[0], a]), np.concatenate([rigid[1], b]), rigid[2]]


def master_parity(spec: WebSpec) -> np.ndarray:
    """Mirror parity (τ → −τ) of each master DOF, in column order."""
    psi = extra_parity(spec.interface_degree)
    return np.concatenate([np.tile(RIGID_PARITY, N_MASTERS), psi, psi])


def _section_tie(X: np.ndarray, nodes: np.ndarray, centre: np.ndarray, radius: float,
                 degree: int, cols: np.ndarray) -> Tie:  # fmt: skip
    """Section (a stub's end face, normal to ξ) following interface A or B."""
    return Tie(nodes, interface_fields(X[nodes, 1:] - centre[1:], radius, degree), cols)


def web_mesh(spec: WebSpec) -> _WebMesh:
    """Block + journal stub + pin stub, with the stub-to-block ties and end ties."""
    grid = web_grid(spec)
    h = spec.element_size
    Xb = grid.node_coordinates()
    conn_b = structured_connectivity(grid.shape)
    shaped = None
    if spec.shape is not None:
        from crankfe.core.reduction.webshaped import shaped_bricks

        shaped = shaped_bricks(spec, grid)
    t, r = spec.thickness, spec.crank_radius
    Xj, cj, fj_far, fj_web = stub_mesh(spec.journal_radius, 0.0, -spec.journal_stub, 0.0, h)
    Xp, cp, fp_web, fp_far = stub_mesh(spec.pin_radius, r, t, t + spec.pin_stub, h)
    nb, nj = Xb.shape[0], Xj.shape[0]
    X = np.vstack([Xb, Xj, Xp])
    conn = np.vstack([conn_b, cj + nb, cp + nb + nj])
    n0 = grid.shape[0]
    sj = _face_weights(grid, 0, Xj[fj_web, 1:])
    sp_ = _face_weights(grid, n0 - 1, Xp[fp_web, 1:])
    slaves = [(fj_web + nb, *sj), (fp_web + nb + nj, *sp_)]
    ca, cb, cw = _master_columns(spec)
    p, tip = spec.interface_degree, _tip_patch(grid, Xb, float(tip_point(spec)[1]))
    ties = [
        _section_tie(X, fj_far + nb, np.array([-spec.journal_stub, 0.0, 0.0]),
                     spec.journal_radius, p, ca),
        _section_tie(X, fp_far + nb + nj, np.array([t + spec.pin_stub, r, 0.0]),
                     spec.pin_radius, p, cb),
        Tie(tip, _rigid_rows(X[tip] - tip_point(spec)), cw),
    ]  # fmt: skip
    ne_b, ne_j = conn_b.shape[0], cj.shape[0]
    stubs = [
        (slice(ne_b, ne_b + ne_j), np.pi * spec.journal_radius**2 * spec.journal_stub),
        (slice(ne_b + ne_j, conn.shape[0]), np.pi * spec.pin_radius**2 * spec.pin_stub),
    ]
    n_master = 6 * N_MASTERS + 2 * n_extra(p)
    mesh = _WebMesh(X, conn, slaves, ties, n_master, stubs)
    if shaped is not None:
        mesh = _material_only(mesh, shaped, ne_b)
    cut = sweep_cut(spec)
    order = (
        np.arange(mesh.X.shape[0]) if cut is None else np.argsort(cut.below(mesh.X), kind="stable")
    )
    return _renumbered(mesh, order)


def _material_only(mesh: _WebMesh, shaped: ShapedBricks, n_block: int) -> _WebMesh:
    """A shaped web's mesh without the grid's empty bricks and the nodes only they
    held; the cut bricks renumbered to their new positions."""
    keep = np.concatenate([shaped.keep, np.ones(mesh.conn.shape[0] - n_block, dtype=bool)])
    position = np.cumsum(keep) - 1
    conn = mesh.conn[keep]
    used = np.zeros(mesh.X.shape[0], dtype=bool)
    used[conn.ravel()] = True
    for tie in mesh.ties:
        used[tie.nodes] = True
    new = np.cumsum(used) - 1
    slaves = [(new[nodes], new[masters], w) for nodes, masters, w in mesh.slaves]
    ties = [replace(tie, nodes=new[tie.nodes]) for tie in mesh.ties]
    n_removed = n_block - int(keep[:n_block].sum())
    stubs = [(slice(e.start - n_removed, e.stop - n_removed), v) for e, v in mesh.stubs]
    cut = replace(shaped, cut=position[shaped.cut])
    return _WebMesh(mesh.X[used], new[conn], slaves, ties, mesh.n_master, stubs, cut)


def _renumbered(mesh: _WebMesh, order: np.ndarray) -> _WebMesh:
    """The mesh with node order[k] renumbered k (here: the counterweight's nodes last,
    so the rest is numbered alike in every counterweight variant)."""
    new = np.empty_like(order)
    new[order] = np.arange(order.size)
    slaves = [(new[nodes], new[masters], w) for nodes, masters, w in mesh.slaves]
    ties = [replace(tie, nodes=new[tie.nodes]) for tie in mesh.ties]
    return replace(mesh, X=mesh.X[order], conn=new[mesh.conn], slaves=slaves, ties=ties)


def tip_point(spec: WebSpec) -> np.ndarray:
    """Local position of the web's observation node W: the middle of its end face
    beyond the pin (ξ = t/2, s = s_max, τ = 0; a shaped web's end on the throw line),
    where an accelerometer sits."""
    if spec.shape is None:
        return np.array([0.5 * spec.thickness, spec.s_max, 0.0])
    from crankfe.core.geometry.webregion import web_tip

    return np.array([0.5 * spec.thickness, web_tip(spec.shape, spec.crank_radius), 0.0])


def _tip_patch(grid: BoxGrid, Xb: np.ndarray, s_tip: float) -> np.ndarray:
    """Block nodes of the end face s = s_max within half an element of τ = 0 (the
    mid-side nodes either side): the small rigid patch (an accelerometer's footprint)
    that carries node W."""
    k0 = int(np.argmin(np.abs(grid.e2)))
    lo = 0.5 * grid.e2[max(k0 - 1, 0)]
    hi = 0.5 * grid.e2[min(k0 + 1, grid.e2.size - 1)]
    on = np.isclose(Xb[:, 1], s_tip, rtol=0.0, atol=1e-12)
    return np.flatnonzero(on & (Xb[:, 2] >= lo - 1e-12) & (Xb[:, 2] <= hi + 1e-12))


def _element_matrices(
    mesh: _WebMesh, spec: WebSpec, which: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Distinct brick matrices (K_u, scalar M_u), the shape of each brick, and each brick's
    density factor, of the bricks ``which`` (ascending; None: every brick): the mapped
    disk's curved edges miss the circle by ~1e-4 of the area, so each stub's density is
    scaled to carry the exact mass of its cylinder.  A shaped web's cut bricks each have
    matrices of their own (:mod:`crankfe.core.reduction.webshaped`)."""
    n = mesh.conn.shape[0]
    which = np.arange(n) if which is None else which
    shaped = mesh.cut
    rule = np.full(n, -1)
    if shaped is not None:
        rule[shaped.cut] = np.arange(shaped.cut.size)
    is_cut = rule[which] >= 0
    whole, cut = which[~is_cut], which[is_cut]
    K_u, M_u, of_whole = hex27_distinct(mesh.X[mesh.conn[whole]], spec.E, spec.nu, spec.rho)
    M_u = np.ascontiguousarray(M_u[:, 0::3, 0::3])  # scalar: M = M_s ⊗ 1₃ (1/9 the memory)
    inverse = np.empty(which.size, dtype=np.int64)
    inverse[~is_cut] = of_whole
    if shaped is not None and cut.size:
        from crankfe.core.reduction.webshaped import cut_matrices

        rules = replace(shaped, cut=cut, points=shaped.points[rule[cut]],
                        weights=shaped.weights[rule[cut]])  # fmt: skip
        K_c, M_c, of_cut = cut_matrices(mesh.X[mesh.conn[cut]], rules, spec.E, spec.nu, spec.rho)
        inverse[is_cut] = K_u.shape[0] + of_cut
        K_u, M_u = np.concatenate([K_u, K_c]), np.concatenate([M_u, M_c])
    scale = np.ones(which.size)
    for elements, volume in mesh.stubs:
        inside = (which >= elements.start) & (which < elements.stop)
        if not inside.any():
            continue
        if np.count_nonzero(inside) == elements.stop - elements.start:  # the whole stub
            mesh_volume = (M_u.sum(axis=(1, 2)) / spec.rho)[inverse[inside]].sum()
        else:  # a part of it: its density follows from the whole stub's mesh
            _, M_s, of_stub, _ = _element_matrices(mesh, spec, np.arange(n)[elements])
            mesh_volume = (M_s.sum(axis=(1, 2)) / spec.rho)[of_stub].sum()
        if mesh_volume > 0.0:
            scale[inside] = volume / mesh_volume
    return K_u, M_u, inverse, scale


N_MASTERS = 3  # A (journal), B (pin), W (observation node on the web's end face)


@lru_cache(maxsize=64)
def condensed_web(spec: WebSpec) -> tuple[np.ndarray, np.ndarray]:
    """(K, M) of size 18 + 2 n_ψ + n_modes in the web's local frame (Craig–Bampton).

    DOF (u_A, θ_A, u_B, θ_B, u_W, θ_W, a_A, a_B, q_1 … q_n): A, the centre of the
    journal stub's end section, local (−L_j, 0, 0); B, the centre of the pin stub's end
    section, local (t + L_p, r, 0); W, an observation node on a small rigid patch of
    the web's end face beyond the pin (:func:`tip_point`), a real node for measurement
    points, loads and added masses; a_A, a_B, the amplitudes of the n_ψ section shapes
    of :mod:`crankfe.core.elements.interface` (none when ``interface_degree`` = 1, a rigid
    section); q, the amplitudes of the web's lowest fixed-interface modes:

        u = [I 0; X Φ] [q_b; q],  X = −K_ff⁻¹ K_fb,  K_ff Φ = M_ff Φ Λ,  Φᵀ M_ff Φ = I,
        K_cb = diag(Tᵀ K T, Λ),   M_cb = [[M_bb', M_bq], [M_qb, I]].

    Solved separately on the two mirror-symmetry halves of the web.  n_modes = 0 is
    Guyan's static condensation.  R. R. Craig, M. C. C. Bampton, "Coupling of
    substructures for dynamic analyses", AIAA J. 6 (1968) 1313–1319.
    """
    from crankfe.core.reduction.craig_bampton import (
        reduce_mirrored,  # here: `crankfe check` condenses nothing
    )

    mesh = web_mesh(spec)
    G, free = tie_matrix(mesh.X.shape[0], mesh.ties, mesh.slaves, mesh.n_master)
    Kc, Mc = reduce_mirrored(
        mesh.X,
        mesh.conn,
        partial(_element_matrices, mesh, spec),  # the bricks each half uses
        (G, free, master_parity(spec)),
        spec.n_modes,
        sweep_cut(spec),
        mirrored=_symmetric(spec),
    )
    Mc[3:6, 3:6] += _inertia_defect(spec, Mc)
    Kc.setflags(write=False)
    Mc.setflags(write=False)
    return Kc, Mc


def _symmetric(spec: WebSpec) -> bool:
    if spec.shape is None:
        return True
    from crankfe.core.reduction.webshaped import symmetric

    return symmetric(spec)


def sweep_cut(spec: WebSpec) -> Cut | None:
    """Where counterweight variants change this web (None: a part they do not vary).

    The counterweight side of the journal boss (s < −r_j) is what a counterweight
    variant changes; the rest of the web (its core) is the same for every s_min.  A fan
    web's counterweight zone is s < 0 outside the journal boss; an outline has none."""
    from crankfe.core.reduction.reuse import Cut

    if spec.shape is None:
        return Cut(
            ("web", replace(spec, s_min=0.0)), 1, -spec.journal_radius - 1e-6 * spec.element_size
        )
    if isinstance(spec.shape, FanWeb):
        from crankfe.core.reduction.webshaped import fan_cut_key

        rjb = spec.shape.journal_boss_radius * (1.0 + 1e-9)
        return Cut(fan_cut_key(spec), 1, 1e-6 * spec.element_size, rjb)  # s ≤ 0: see webshaped
    return None


def _exact_parts(spec: WebSpec) -> list:
    """Exact mass properties (local axes) of the web's block or shape and its stubs."""
    from crankfe.core.geometry.massprops import MassProperties, box_properties, cylinder_properties

    rho, t, r = spec.rho, spec.thickness, spec.crank_radius
    if spec.shape is None:
        s_len = spec.s_max - spec.s_min
        centre = np.array([0.5 * t, 0.5 * (spec.s_max + spec.s_min), 0.0])
        web = box_properties(rho, np.array([t, s_len, spec.width]), centre, np.eye(3))
    else:
        from crankfe.core.geometry.webregion import web_local_mass_properties

        mp = web_local_mass_properties(spec.shape, r, rho)
        web = MassProperties(mp.mass, mp.cg, mp.inertia)
    return [
        web,
        cylinder_properties(rho, spec.journal_radius, spec.journal_stub,
                  np.array([-0.5 * spec.journal_stub, 0.0, 0.0])),
        cylinder_properties(rho, spec.pin_radius, spec.pin_stub,
                            np.array([t + 0.5 * spec.pin_stub, r, 0.0])),
    ]  # fmt: skip


def _inertia_defect(spec: WebSpec, Mc: np.ndarray) -> np.ndarray:
    """Exact minus condensed inertia tensor of the web and its stubs (local axes).

    Mass and centre of gravity are already exact; the mapped disks' curved edges miss
    the circles' second moments by ~1e-6.  Adding the difference (positive
    semi-definite in practice) to node A's rotary inertia makes the rigid-body inertia
    exact, and changes flexible motion by the same ~1e-6.
    """
    from crankfe.core.geometry.massprops import combine, inertia_defect

    t, r = spec.thickness, spec.crank_radius
    masters = np.array([[-spec.journal_stub, 0.0, 0.0], [t + spec.pin_stub, r, 0.0],
                        tip_point(spec)])  # fmt: skip
    return inertia_defect(combine(_exact_parts(spec)), Mc, masters)
