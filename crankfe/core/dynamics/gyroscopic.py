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

What carries polar inertia here: the point masses on the crank axis (pulley, gear,
flywheel: their I_xx), a torsional damper's ring on its hub, and the beams on the axis
(journals, nose, flange: ρ I_p L of each element lumped half to each end node — the
consistent matrix of Nelson & McVaugh converges to the same as the elements shrink).
The throws (pins, webs, counterweights) are not axisymmetric: their parametric terms are
left out, and with them their share of the polar inertia (what :func:`polar_inertia`
reports as the part covered).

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


def _on_axis(p: np.ndarray) -> bool:
    return bool(abs(p[1]) < _ON_AXIS and abs(p[2]) < _ON_AXIS)


def _axis_bodies(model: FEModel) -> list[tuple[int, float]]:
    """(node, polar inertia I_p [kg m²]) of everything spinning on the crank axis."""
    out: list[tuple[int, float]] = []
    for pm in model.point_masses:
        if pm.part == "crankshaft" and _on_axis(model.nodes[pm.node] + pm.offset):
            out.append((pm.node, float(np.asarray(pm.inertia)[0, 0])))
    out += [(d.hub, d.inertia) for d in model.dampers]
    m = model.material
    for (a, b), s in zip(model.beam_nodes, model.beam_section):
        pa, pb = model.nodes[a], model.nodes[b]
        if _on_axis(pa) and _on_axis(pb):
            half = 0.5 * m.rho * model.sections[s].J * float(np.linalg.norm(pb - pa))
            out += [(int(a), half), (int(b), half)]
    return out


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
    """(I_p the gyroscopic terms cover, the crankshaft's whole I_xx about the crank axis:
    its own mass matrix, no pistons or block) [kg m²]."""
    from crankfe.core.model.assembly import assemble, rigid_body_fields

    r = rigid_body_fields(model, np.zeros(3))[:, 3]
    M = assemble(model, ("crankshaft",)).M
    return sum(ip for _, ip in _axis_bodies(model)), float(r @ (M @ r))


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
    covered / total: the polar inertia [kg m²] the gyroscopic terms hold and the shaft's."""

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
