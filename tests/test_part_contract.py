"""One contract over every part kind of a model (crankfe.core.model.parts.PART_KINDS:
beam, web, segment, point mass, block, bearing, mount, tie, damper), read through the one part
interface — ``dofs(dofmap)``, ``K()``, ``M()``, ``C()`` — as scikit-fem runs one property
test over all its elements.  A new kind fails :func:`test_every_part_kind_is_tested` until
it has a case here.

For each part, its element matrices on its DOF and the rigid-body fields R of those DOF
(u = t + θ × p on a displacement node, 0 on an amplitude: the DOF map's
``rigid_body_fields``):

* its DOF are inside the DOF map, distinct within an element;
* K = Kᵀ, M = Mᵀ, C = Cᵀ (quadratic energy and dissipation forms) and M ⪰ 0;
* K R = 0 and C R = 0 for a part between two points of the model: a rigid motion
  stores no strain energy and dissipates none (a spring's ends included);
* Rᵀ K R = k l lᵀ and Rᵀ C R = c l lᵀ for a spring to ground along the line through
  p with direction e, l = (e, p × e) (its Plücker coordinates; zero for the others);
* Rᵀ M R = [[m 1, −m [c]×], [m [c]×, I_O]] with m, c and I_O of the part computed here by
  hand (a solid cylinder: m = ρπr²L, I = m r²/2 about its axis, m(3r² + L²)/12 across;
  a point mass: its m, CG and inertia tensor; a spring: nothing) — the kinetic energy of
  a rigid motion is exact;
* an elastic part has exactly six zero modes (K φ = λ M φ: six λ at round-off, the
  seventh far above), so no mechanism and no rigid motion resisted;
* the beam, point mass and spring assembled in a rotated frame (nodes, orientation,
  offsets, directions and inertia rotated by Q) give T K Tᵀ and T M Tᵀ, T = diag(Q, Q, …):
  frame indifference.  (Webs and segments are condensed in their local frame and placed by
  exactly such a T, crankfe.core.model.placement.)

References: K.-J. Bathe, *Finite Element Procedures*, 2nd ed. (2014), §4.3 (rigid-body
modes, symmetry); the web's exact mass parts from tests/test_web_superelement.py.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace

import numpy as np
import pytest
import scipy.linalg as sla
from scipy.spatial.transform import Rotation
from test_web_superelement import exact_parts, interface_nodes, web_spec

from crankfe.core.elements.interface import n_extra
from crankfe.core.geometry.geometry import Material
from crankfe.core.geometry.sections import round_section
from crankfe.core.model.assembly import assemble, rigid_body_fields
from crankfe.core.model.model import FEModel, PointMass, Spring
from crankfe.core.model.parts import PART_KINDS, Damper, Part, Superelement
from crankfe.core.reduction.segment import CylinderSpec, condensed_cylinder
from crankfe.core.reduction.web import condensed_web

STEEL = Material(210e9, 0.3, 7850.0)
R_BEAM, L_BEAM = 0.025, 0.2
Q = Rotation.from_rotvec([0.3, -0.5, 0.8]).as_matrix()


def _rigid_mass(parts: list[tuple[float, np.ndarray, np.ndarray]]) -> np.ndarray:
    """[[m 1, −m [c]×], [m [c]×, I_O]] of bodies (mass, CG, inertia about the CG)."""
    out = np.zeros((6, 6))
    for m, c, ic in parts:
        S = np.array([[0, -c[2], c[1]], [c[2], 0, -c[0]], [-c[1], c[0], 0]])
        out[:3, :3] += m * np.eye(3)
        out[:3, 3:] -= m * S
        out[3:, :3] += m * S
        out[3:, 3:] += ic + m * (c @ c * np.eye(3) - np.outer(c, c))
    return out


def cylinder_properties(r: float, length: float, c: np.ndarray, axis: np.ndarray):  # type: ignore[no-untyped-def]
    """(mass, CG, inertia about the CG) of a solid steel cylinder along unit ``axis``."""
    m = STEEL.rho * math.pi * r**2 * length
    a = np.asarray(axis) / np.linalg.norm(axis)
    across = m * (3 * r**2 + length**2) / 12
    return m, c, across * np.eye(3) + (0.5 * m * r**2 - across) * np.outer(a, a)


def _model(nodes, beams=(), masses=(), springs=(), orient=(0.0, 0.0, 1.0), ses=(),
           generalised=()) -> FEModel:  # type: ignore[no-untyped-def]  # fmt: skip
    """A model of the given parts; generalised: ((node, size), …)."""
    beams = np.array(beams, dtype=int).reshape(-1, 2)
    g_nodes, g_sizes = (tuple(x) for x in zip(*generalised)) if generalised else ((), ())
    return FEModel(STEEL, np.asarray(nodes, float), beams, np.zeros(len(beams), int),
                   np.tile(orient, (len(beams), 1)), (round_section("d", 2 * R_BEAM, 0.3),),
                   tuple(ses), tuple(masses), tuple(springs), (), planar=False,
                   generalised_nodes=g_nodes, generalised_sizes=g_sizes)  # fmt: skip


def _beam(Qf: np.ndarray | None = None) -> tuple[FEModel, list]:  # type: ignore[type-arg]
    Qf = np.eye(3) if Qf is None else Qf
    axis = Qf @ np.array([1.0, 0.4, -0.2]) / np.linalg.norm([1.0, 0.4, -0.2])
    start = Qf @ np.array([0.1, -0.05, 0.02])
    nodes = [start + s * L_BEAM * axis for s in np.linspace(0, 1, 5)]
    model = _model(nodes, [(i, i + 1) for i in range(4)], orient=Qf @ np.array([0, 0, 1.0]))
    return model, [cylinder_properties(R_BEAM, L_BEAM, start + 0.5 * L_BEAM * axis, axis)]


def _point_mass(Qf: np.ndarray | None = None, body: str = "crankshaft") -> tuple[FEModel, list]:  # type: ignore[type-arg]
    Qf = np.eye(3) if Qf is None else Qf
    node, off = Qf @ np.array([0.3, 0.1, -0.2]), Qf @ np.array([0.02, -0.01, 0.03])
    inertia = Qf @ np.array([[0.09, 0.01, 0.0], [0.01, 0.05, 0.002], [0.0, 0.002, 0.04]]) @ Qf.T
    pm = PointMass("flywheel", 0, 7.0, inertia, off, part=body)
    return _model([node], masses=[pm]), [(7.0, node + off, inertia)]


def _spring(Qf: np.ndarray | None = None, role: str = "bearing") -> tuple[FEModel, list]:  # type: ignore[type-arg]
    """A bearing spring set as crankfe builds them: from a journal node to the block's
    node, both offsets ending at the same point (so no rigid rotation can stretch it), in
    an oblique direction; a tie is the same spring in another role."""
    Qf = np.eye(3) if Qf is None else Qf
    journal, block = np.array([0.1, 0.0, 0.0]), np.array([0.2, 0.1, 0.05])
    at = np.array([0.11, 0.0, 0.0])
    d = Qf @ np.array([0.3, 0.9, 0.3]) / np.linalg.norm([0.3, 0.9, 0.3])
    s = Spring("k", 0, Qf @ (at - journal), 1, Qf @ (at - block), d, 5e8, 3e3, role,  # type: ignore[arg-type]
               "J1" if role == "bearing" else "")  # fmt: skip
    return _model([Qf @ journal, Qf @ block], springs=[s]), []


def _mount() -> tuple[FEModel, list]:  # type: ignore[type-arg]
    """The block on a mount: a grounded spring from the block's CG node to a mount
    point off it, in an oblique direction."""
    cg, at = np.array([0.2, 0.1, 0.05]), np.array([-0.1, -0.15, 0.2])
    d = np.array([0.2, -0.4, 0.9]) / np.linalg.norm([0.2, -0.4, 0.9])
    s = Spring("mount1", 0, at - cg, -1, np.zeros(3), d, 2e6, 4e2, "mount")
    return _model([cg], springs=[s]), []


def _damper() -> tuple[FEModel, list]:  # type: ignore[type-arg]
    """A tuned torsional damper on a hub node off the origin: its ring's angle on a
    generalised node of one DOF; the ring's polar inertia J and its mass m, with the
    thin ring's diametral inertia J/2, make a body at the hub of inertia diag(J, J/2, J/2)
    (the ring turns with the hub in a rigid motion: the DOF map's rigid fields)."""
    hub = np.array([0.02, 0.0, 0.0])
    J, m = 4e-3, 1.5
    d = Damper("damper", 0, 1, J, 2e4, 3.0, m)
    model = replace(_model([hub, hub], generalised=((1, 1),)), dampers=(d,))
    return model, [(m, hub, np.diag([J, J / 2, J / 2]))]


def _web() -> tuple[FEModel, list]:  # type: ignore[type-arg]
    """The reference web with 6 Craig–Bampton modes, on its three interface nodes (its
    local frame taken as global), both sections' shapes and its modes on generalised
    nodes."""
    spec = web_spec(n_modes=6)
    K, M = (np.asarray(a) for a in condensed_web(spec))
    ne = n_extra(spec.interface_degree)
    assert K.shape[0] == 18 + 2 * ne + spec.n_modes
    nodes = np.vstack([interface_nodes(spec), np.zeros((3, 3))])
    se = Superelement("web1", (0, 1, 2, 3, 4, 5), K, M, "web")
    model = _model(nodes, ses=[se], generalised=((3, ne), (4, ne), (5, spec.n_modes)))
    return model, exact_parts(spec)


def _segment() -> tuple[FEModel, list]:  # type: ignore[type-arg]
    """A journal segment (a solid cylinder) on its two end nodes, its sections' shapes
    on generalised nodes."""
    spec = CylinderSpec(0.025, 0.05, 0.0084, STEEL.E, STEEL.nu, STEEL.rho, 3)
    K, M = (np.asarray(a) for a in condensed_cylinder(spec))
    ne = n_extra(spec.interface_degree)
    nodes = np.array([[0.0, 0, 0], [spec.length, 0, 0], [0, 0, 0], [spec.length, 0, 0]])
    se = Superelement("segment1", (0, 1, 2, 3), K, M, "segment")
    exact = [cylinder_properties(spec.radius, spec.length, np.array([0.5 * spec.length, 0, 0]),
                                 np.array([1.0, 0, 0]))]  # fmt: skip
    return _model(nodes, ses=[se], generalised=((2, ne), (3, ne))), exact


@dataclass(frozen=True)
class Case:
    """A model holding one part of ``kind``, the exact Rᵀ M R of that part, whether it is
    an elastic body (six zero modes) and its ground line, if it is a grounded spring."""

    model: FEModel
    rigid_mass: np.ndarray
    elastic: bool
    grounded: bool = False
    extra: dict = field(default_factory=dict)  # type: ignore[type-arg]


def _case(make: Callable[[], tuple[FEModel, list]], elastic: bool, **kw) -> Case:  # type: ignore[no-untyped-def,type-arg]
    model, exact = make()
    return Case(model, _rigid_mass(exact), elastic, **kw)


CASES: dict[str, Callable[[], Case]] = {
    "beam": lambda: _case(_beam, True),
    "web": lambda: _case(_web, True),
    "segment": lambda: _case(_segment, True),
    "point mass": lambda: _case(_point_mass, False),
    "block": lambda: _case(lambda: _point_mass(body="block"), False),
    "bearing": lambda: _case(_spring, False),
    "mount": lambda: _case(_mount, False, grounded=True),
    "tie": lambda: _case(lambda: _spring(role="tie"), False),
    "damper": lambda: _case(_damper, False),
}


def test_every_part_kind_is_tested() -> None:
    """Each kind crankfe.core.model.parts declares has a case here, and no other."""
    assert set(CASES) == set(PART_KINDS)


def _the_part(model: FEModel, kind: str) -> Part:
    (part,) = [p for p in model.parts if p.kind == kind]
    return part


def _ground_line(model: FEModel) -> np.ndarray:
    """l = (e, p × e) of a grounded spring's line (p its point on the model)."""
    (s,) = model.springs
    p = model.nodes[s.node_a] + s.offset_a
    return np.concatenate([s.direction, np.cross(p, s.direction)])


@pytest.mark.parametrize("kind", list(CASES))
def test_part_contract(kind: str) -> None:
    case = CASES[kind]()
    model, dm = case.model, case.model.dofmap
    part = _the_part(model, kind)
    d = part.dofs(dm)
    assert d.ndim == 2 and d.min() >= 0 and d.max() < dm.n_dof
    assert all(np.unique(row).size == row.size for row in d)
    R = rigid_body_fields(model, np.zeros(3))
    line = _ground_line(model) if case.grounded else np.zeros(6)
    rigid_mass = np.zeros((6, 6))
    for name, blocks, coeff in (("K", part.K(), "k"), ("M", part.M(), ""), ("C", part.C(), "c")):
        if blocks is None:
            continue
        assert blocks.shape == (d.shape[0], d.shape[1], d.shape[1]), name
        for e, A in zip(d, blocks):
            scale = max(np.abs(A).max(), 1e-300)
            assert np.abs(A - A.T).max() <= 1e-12 * scale, name
            Re = R[e]
            if name == "M":
                assert np.linalg.eigvalsh(A).min() >= -1e-12 * scale
                rigid_mass += Re.T @ A @ Re
                continue
            rigid = getattr(model.springs[0], coeff) * np.outer(line, line) if case.grounded else 0
            np.testing.assert_allclose(Re.T @ A @ Re, rigid + np.zeros((6, 6)), rtol=0,
                                       atol=1e-9 * scale * np.abs(Re).max() ** 2)  # fmt: skip
            if not case.grounded:
                assert np.abs(A @ Re).max() <= 1e-9 * scale * np.abs(Re).max(), name
    atol = 1e-9 * max(np.abs(case.rigid_mass).max(), 1.0)
    np.testing.assert_allclose(rigid_mass, case.rigid_mass, rtol=0, atol=atol)
    if case.elastic:
        mats = assemble(model)
        lam = sla.eigh(mats.K.toarray(), mats.M.toarray(), eigvals_only=True)
        assert np.all(np.abs(lam[:6]) <= 1e-9 * lam[-1]) and lam[6] > 1e-6 * lam[-1], lam[:8]


@pytest.mark.parametrize("make", [_beam, _point_mass, _spring], ids=["beam", "mass", "spring"])
def test_part_is_frame_indifferent(make) -> None:  # type: ignore[no-untyped-def]
    """Assembled in a frame rotated by Q, the part's K and M are T K Tᵀ and T M Tᵀ."""
    a, b = assemble(make()[0]), assemble(make(Q)[0])
    T = np.kron(np.eye(a.K.shape[0] // 3), Q)  # every node's u and θ rotate alike
    for x, y in ((a.K, b.K), (a.M, b.M), (a.C, b.C)):
        x, y = x.toarray(), y.toarray()
        assert np.abs(T @ x @ T.T - y).max() <= 1e-12 * max(np.abs(x).max(), 1e-300)


def test_bearing_knows_its_journal() -> None:
    """On the installed I4 every bearing spring set names a journal point of the model
    whose node is on that journal (within the journal's width of the set's node), and
    each journal has its bearing's n_sets × 2 spring sets (y and z; no thrust here)."""
    from pathlib import Path

    from crankfe.core.model.build import build_model
    from crankfe.io.case import load_case

    case = load_case(Path(__file__).resolve().parent.parent / "cases" / "i4_installed.yaml")
    model = build_model(case.crankshaft, case.supports, case.mesh, case.points, condense=False)
    bearings = [p for p in model.parts if p.kind == "bearing"]
    journals = [p.name for p in model.named_points if p.kind == "journal"]
    assert sorted({s.journal for s in bearings}) == sorted(journals)
    for s in bearings:
        x_set = model.nodes[s.node_a, 0] + s.offset_a[0]
        x_journal = model.nodes[model.point(s.journal).node, 0]
        assert abs(x_set - x_journal) < 0.5 * 0.05  # inside its journal (< half a width)
    for brg, name in zip(case.supports.bearings, journals):
        assert sum(s.journal == name for s in bearings) == 2 * brg.n_sets
