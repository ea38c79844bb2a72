"""One contract over every part kind of a model — beam, web, segment, point mass, spring —
as scikit-fem runs one property test over all its elements.

For each part's stiffness K, mass M and its rigid-body fields R (u = t + θ × (p − 0),
generalised DOF at 0):

* K = Kᵀ and M = Mᵀ (both derive from quadratic energy forms);
* K R = 0: a rigid motion stores no strain energy (a spring's ends included);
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
from dataclasses import dataclass

import numpy as np
import pytest
import scipy.linalg as sla
from scipy.spatial.transform import Rotation
from test_web_superelement import exact_parts, web_rigid_fields, web_spec

from crankfe.core.geometry.geometry import Material
from crankfe.core.geometry.massprops import rigid_body_vectors
from crankfe.core.geometry.sections import round_section
from crankfe.core.model.assembly import assemble
from crankfe.core.model.model import FEModel, PointMass, Spring
from crankfe.core.reduction.segment import CylinderSpec, condensed_cylinder
from crankfe.core.reduction.web import condensed_web

STEEL = Material(210e9, 0.3, 7850.0)
R_BEAM, L_BEAM = 0.025, 0.2
Q = Rotation.from_rotvec([0.3, -0.5, 0.8]).as_matrix()


@dataclass(frozen=True)
class Part:
    K: np.ndarray
    M: np.ndarray
    R: np.ndarray  # rigid-body fields (n_dof, 6)
    rigid_mass: np.ndarray  # exact Rᵀ M R (6, 6)
    elastic: bool  # an elastic body: six zero modes exactly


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


def _model(nodes, beams=(), masses=(), springs=(), orient=(0.0, 0.0, 1.0)) -> FEModel:  # type: ignore[no-untyped-def]
    beams = np.array(beams, dtype=int).reshape(-1, 2)
    return FEModel(STEEL, np.asarray(nodes, float), beams, np.zeros(len(beams), int),
                   np.tile(orient, (len(beams), 1)), (round_section("d", 2 * R_BEAM, 0.3),),
                   (), tuple(masses), tuple(springs), (), planar=False)  # fmt: skip


def _assembled(model: FEModel, exact: list, elastic: bool) -> Part:  # type: ignore[type-arg]
    mats = assemble(model)
    R = rigid_body_vectors(model.nodes, np.zeros(3))
    return Part(mats.K.toarray(), mats.M.toarray(), R, _rigid_mass(exact), elastic)


def _beam(Qf: np.ndarray | None = None) -> tuple[FEModel, list]:  # type: ignore[type-arg]
    Qf = np.eye(3) if Qf is None else Qf
    axis = Qf @ np.array([1.0, 0.4, -0.2]) / np.linalg.norm([1.0, 0.4, -0.2])
    start = Qf @ np.array([0.1, -0.05, 0.02])
    nodes = [start + s * L_BEAM * axis for s in np.linspace(0, 1, 5)]
    model = _model(nodes, [(i, i + 1) for i in range(4)], orient=Qf @ np.array([0, 0, 1.0]))
    return model, [cylinder_properties(R_BEAM, L_BEAM, start + 0.5 * L_BEAM * axis, axis)]


def _point_mass(Qf: np.ndarray | None = None) -> tuple[FEModel, list]:  # type: ignore[type-arg]
    Qf = np.eye(3) if Qf is None else Qf
    node, off = Qf @ np.array([0.3, 0.1, -0.2]), Qf @ np.array([0.02, -0.01, 0.03])
    inertia = Qf @ np.array([[0.09, 0.01, 0.0], [0.01, 0.05, 0.002], [0.0, 0.002, 0.04]]) @ Qf.T
    pm = PointMass("flywheel", 0, 7.0, inertia, off)
    return _model([node], masses=[pm]), [(7.0, node + off, inertia)]


def _spring(Qf: np.ndarray | None = None) -> tuple[FEModel, list]:  # type: ignore[type-arg]
    """A bearing spring as crankfe builds them: from a journal node to the block's node,
    both offsets ending at the same point (so no rigid rotation can stretch it), in an
    oblique direction."""
    Qf = np.eye(3) if Qf is None else Qf
    journal, block = np.array([0.1, 0.0, 0.0]), np.array([0.2, 0.1, 0.05])
    at = np.array([0.11, 0.0, 0.0])
    d = Qf @ np.array([0.3, 0.9, 0.3]) / np.linalg.norm([0.3, 0.9, 0.3])
    s = Spring("k", 0, Qf @ (at - journal), 1, Qf @ (at - block), d, 5e8, 0.0, "bearing", 1)
    return _model([Qf @ journal, Qf @ block], springs=[s]), []


def _web() -> Part:
    spec = web_spec(n_modes=6)
    K, M = (np.asarray(a) for a in condensed_web(spec))
    return Part(K, M, web_rigid_fields(spec, K.shape[0]), _rigid_mass(exact_parts(spec)), True)


def _segment() -> Part:
    spec = CylinderSpec(0.025, 0.05, 0.0084, STEEL.E, STEEL.nu, STEEL.rho, 3)
    K, M = condensed_cylinder(spec)
    R = np.zeros((K.shape[0], 6))
    R[:12] = rigid_body_vectors(np.array([[0.0, 0, 0], [spec.length, 0, 0]]), np.zeros(3))
    exact = [cylinder_properties(spec.radius, spec.length, np.array([0.5 * spec.length, 0, 0]),
                       np.array([1.0, 0, 0]))]  # fmt: skip
    return Part(np.asarray(K), np.asarray(M), R, _rigid_mass(exact), True)


PARTS: dict[str, Callable[[], Part]] = {
    "beam": lambda: _assembled(*_beam(), elastic=True),
    "web": _web,
    "segment": _segment,
    "point mass": lambda: _assembled(*_point_mass(), elastic=False),
    "spring": lambda: _assembled(*_spring(), elastic=False),
}


@pytest.mark.parametrize("kind", list(PARTS))
def test_part_contract(kind: str) -> None:
    p = PARTS[kind]()
    k_scale, m_scale = max(np.abs(p.K).max(), 1.0), max(np.abs(p.M).max(), 1e-300)
    assert np.abs(p.K - p.K.T).max() <= 1e-12 * k_scale
    assert np.abs(p.M - p.M.T).max() <= 1e-12 * m_scale
    assert np.abs(p.K @ p.R).max() <= 1e-9 * k_scale * np.abs(p.R).max()
    scale = max(np.abs(p.rigid_mass).max(), 1.0)
    np.testing.assert_allclose(p.R.T @ p.M @ p.R, p.rigid_mass, rtol=0, atol=1e-9 * scale)
    if p.elastic:
        lam = sla.eigh(p.K, p.M, eigvals_only=True)
        assert np.all(np.abs(lam[:6]) <= 1e-9 * lam[-1]) and lam[6] > 1e-6 * lam[-1], lam[:8]


@pytest.mark.parametrize("make", [_beam, _point_mass, _spring], ids=["beam", "mass", "spring"])
def test_part_is_frame_indifferent(make) -> None:  # type: ignore[no-untyped-def]
    """Assembled in a frame rotated by Q, the part's K and M are T K Tᵀ and T M Tᵀ."""
    a, b = assemble(make()[0]), assemble(make(Q)[0])
    T = np.kron(np.eye(a.K.shape[0] // 3), Q)  # every node's u and θ rotate alike
    for x, y in ((a.K, b.K), (a.M, b.M)):
        x, y = x.toarray(), y.toarray()
        assert np.abs(T @ x @ T.T - y).max() <= 1e-12 * max(np.abs(x).max(), 1e-300)
