"""Gyroscopic effects: speed-dependent natural frequencies, forward and backward whirl.

A body of polar inertia I_p spinning at Ω about the crank axis x, tilted by small θy, θz,
has the angular momentum h = I_p Ω n + I_d (0, θ̇y, θ̇z) with n = (1, θz, −θy), so

    I_d θ̈y + Ω I_p θ̇z + k θy = 0,    I_d θ̈z − Ω I_p θ̇y + k θz = 0:

M q̈ + Ω G q̇ + K q = 0 with G skew, G[θy, θz] = I_p = −G[θz, θy] at every node that
carries polar inertia (the structure of ROSS's ``DiskElement.G()``; M. I. Friswell et al.,
*Dynamics of Rotating Machines*, 2010: rigid rotors, and the rotor's finite elements).
For a rigid disk on a massless
shaft the tilt mode's frequencies solve ω² ∓ (I_p/I_d) Ω ω − k_θ/I_d = 0: forward whirl
rises with speed, backward whirl falls (G. Genta, *Dynamics of Rotating Systems*, 2005:
the Jeffcott rotor with a gyroscopic disk).

What spins: the crankshaft with its attachments (pulley, gear, flywheel, a damper's ring)
and the con-rods' big ends (not the pistons, not the block).  Their polar inertia about
the crank axis, I_xx = rᵀ M r (r the rigid spin field), is shared among the displacement
nodes as p_n = Σ_{i∈n} r_i (M r)_i (a damper ring's share on its hub): an axis beam's
ρ I_p L half to each end node (the consistent torsional mass's row sums; the consistent
gyroscopic matrix of Nelson & McVaugh converges to the same as the elements shrink), a
lumped mass's I_xx on its node, a throw's pins and webs their I_xx about the crank axis
(m r² included) on their own nodes, whose rotations are the throw's tilt.  The throws are
not axisymmetric: this is the time average of their gyroscopic moment, Ω I_xx; the
parametric terms of I_yy ≠ I_zz in the rotating frame are left out.

The speed-dependent modes are solved on the reduced basis of the elastic modes Φ
(Φᵀ M Φ = 1, Φᵀ K Φ = Λ): q̈ + Ω G_r q̇ + Λ q = 0 with G_r = Φᵀ G Φ, as the first-order
eigenproblem of [[0, 1], [−Λ, −Ω G_r]] (eigenvalues ±iω, ω real: G_r skew).  A mode's
whirl is the sense of its orbits: w = Σ_n Im(φ_y φ̄_z + φ_θy φ̄_θz) / Σ_n ½ (|φ_y|² + |φ_z|²
+ |φ_θy|² + |φ_θz|²) over the axis nodes, +1 a circular forward orbit (the sense of Ω),
−1 backward; |w| < 0.1, or lateral motion under 1e-6 of the axis nodes' (a torsional or
axial mode, no orbit), is no whirl.  Numpy and
scipy.sparse only.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from crankfe.core.dynamics.campbell import CriticalSpeed
from crankfe.core.model.model import FEModel

__all__ = [
    "WHIRL_NAMES",
    "WhirlCampbell",
    "gyroscopic_matrix",
    "polar_inertia",
    "whirl_campbell",
    "whirl_critical_speeds",
    "whirl_modes",
]

_ON_AXIS = 1e-9  # [m]: a node or offset this close to the crank axis is on it
WHIRL_TOL = 0.1
LATERAL_MIN = 1e-6  # lateral motion below this share of the axis nodes' is round-off
WHIRL_NAMES = {1: "forward", -1: "backward", 0: "no whirl"}


SPINNING = ("crankshaft", "rotating")  # the bodies that spin with the shaft


def _on_axis(p: np.ndarray) -> bool:
    return bool(abs(p[1]) < _ON_AXIS and abs(p[2]) < _ON_AXIS)


def _spin_energy(model: FEModel) -> tuple[np.ndarray, float]:
    """(r ∘ (M r) per DOF, rᵀ M r) of the spinning bodies' mass M and the spin field r."""
    from crankfe.core.model.assembly import assemble, rigid_body_fields

    r = rigid_body_fields(model, np.zeros(3))[:, 3]
    Mr = assemble(model, SPINNING).M @ r
    return r * Mr, float(r @ Mr)


def _axis_bodies(model: FEModel) -> list[tuple[int, float]]:
    """(node, its share p_n [kg m²] of the spinning bodies' polar inertia) of every
    displacement node with one (module docstring); a damper ring's on its hub."""
    p, _ = _spin_energy(model)
    dm = model.dofmap
    nodes = [int(n) for n in np.flatnonzero(~dm.generalised)]
    share = {n: float(p[dm.dofs([n])].sum()) for n in nodes}
    for d in model.dampers:
        share[d.hub] += float(p[d.ring_dof(dm)])
    return [(int(n), v) for n, v in share.items() if v > 0.0]


def gyroscopic_matrix(model: FEModel) -> sp.csc_matrix:
    """G per unit spin speed [kg m²] (n_dof × n_dof, skew): G[θy, θz] = I_p = −G[θz, θy]
    at every node of :func:`_axis_bodies`."""
    dm = model.dofmap
    rows, cols, vals = [], [], []
    for node, ip in _axis_bodies(model):
        ty, tz = dm.dof(node, 4), dm.dof(node, 5)
        rows += [ty, tz]
        cols += [tz, ty]
        vals += [ip, -ip]
    n = model.n_dof
    return sp.coo_matrix((vals, (rows, cols)), shape=(n, n)).tocsc()


def polar_inertia(model: FEModel) -> tuple[float, float]:
    """(the polar inertia G holds, Σ p_n; the spinning bodies' I_xx about the crank
    axis, rᵀ M r) [kg m²]: the same to round-off, all shares being ≥ 0."""
    return sum(ip for _, ip in _axis_bodies(model)), _spin_energy(model)[1]


def _whirl(shapes: np.ndarray, model: FEModel) -> np.ndarray:
    """(n,) +1 forward, −1 backward, 0 no whirl of complex shapes (n_dof, n)."""
    dm = model.dofmap
    nodes = [n for n in range(model.n_nodes) if not dm.generalised[n] and _on_axis(model.nodes[n])]
    idx = {c: dm.dofs(nodes)[c::6] for c in range(6)}
    num = sum(np.imag(shapes[idx[a]] * np.conj(shapes[idx[b]])).sum(axis=0)
              for a, b in ((1, 2), (4, 5)))  # fmt: skip
    den = 0.5 * sum((np.abs(shapes[idx[c]]) ** 2).sum(axis=0) for c in (1, 2, 4, 5))
    every = 0.5 * sum((np.abs(shapes[idx[c]]) ** 2).sum(axis=0) for c in range(6))
    lateral = den > LATERAL_MIN * every  # else round-off: a torsional or axial mode
    w = np.divide(num, den, out=np.zeros_like(num), where=lateral & (den > 0))
    return np.where(w > WHIRL_TOL, 1, np.where(w < -WHIRL_TOL, -1, 0))


def whirl_modes(
    omega_r: np.ndarray, shapes: np.ndarray, G: sp.csc_matrix, spin: float, model: FEModel
) -> tuple[np.ndarray, np.ndarray]:
    """(frequencies [Hz] ascending, whirl ±1/0) of q̈ + Ω G_r q̇ + Λ q = 0 at spin speed
    Ω = ``spin`` [rad/s] on the modes (ω_r [rad/s], mass-normalised shapes)."""
    n = omega_r.size
    Gr = shapes.T @ (G @ shapes)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-np.diag(omega_r**2), -spin * Gr]])
    s, v = np.linalg.eig(A)
    keep = np.flatnonzero(s.imag > 0)
    keep = keep[np.argsort(s.imag[keep])][:n]
    phys = shapes @ v[:n, keep]
    return s.imag[keep] / (2 * np.pi), _whirl(phys, model)


@dataclass(frozen=True)
class WhirlCampbell:
    """Speed-dependent natural frequencies: rpm (n_s,), frequencies (n_s, n_m) [Hz]
    ascending at each speed, whirl (n_s, n_m) +1 forward / −1 backward / 0 none;
    covered / total: the polar inertia [kg m²] the gyroscopic terms hold, and the spinning
    bodies' (:func:`polar_inertia`)."""

    rpm: np.ndarray
    frequencies: np.ndarray
    whirl: np.ndarray
    covered: float
    total: float


def whirl_campbell(
    model: FEModel, frequencies: np.ndarray, shapes: np.ndarray, rpm: np.ndarray
) -> WhirlCampbell:
    """The modes (f [Hz], mass-normalised shapes) at every speed of ``rpm``, gyroscopic."""
    G = gyroscopic_matrix(model)
    wr = 2 * np.pi * np.asarray(frequencies, dtype=float)
    out = [whirl_modes(wr, shapes, G, 2 * np.pi * n / 60.0, model) for n in rpm]
    covered, total = polar_inertia(model)
    return WhirlCampbell(np.asarray(rpm, dtype=float), np.stack([f for f, _ in out]),
                         np.stack([w for _, w in out]), covered, total)  # fmt: skip


def whirl_critical_speeds(c: WhirlCampbell, orders: np.ndarray) -> tuple[CriticalSpeed, ...]:
    """Where engine order k meets a speed-dependent frequency, f_j(n) = k n / 60 (linear
    between the speeds of the grid); family: the whirl there ("forward", "backward",
    "no whirl"), mode j + 1 of the sorted frequencies, f_j at the crossing."""
    out = []
    for k in np.asarray(orders, dtype=float):
        gap = c.frequencies - (k * c.rpm / 60.0)[:, None]
        for j in range(gap.shape[1]):
            for i in np.flatnonzero(np.sign(gap[:-1, j]) * np.sign(gap[1:, j]) <= 0):
                if gap[i, j] == gap[i + 1, j]:
                    continue
                t = gap[i, j] / (gap[i, j] - gap[i + 1, j])
                n = float(c.rpm[i] + t * (c.rpm[i + 1] - c.rpm[i]))
                whirl = WHIRL_NAMES[int(c.whirl[i if t < 0.5 else i + 1, j])]
                out.append(CriticalSpeed(j + 1, k * n / 60.0, whirl, float(k), n))
    unique = {(x.mode, x.order, round(x.rpm, 6)): x for x in out}  # a crossing on a node
    return tuple(sorted(unique.values(), key=lambda x: (x.rpm, x.order)))
