"""Internal gas loads (issue 10, item 1): the gas force on a pin and its reactions on
the engine block.  References: slider-crank kinematics and the gas torque
T = F_g r sin(θ + β)/cos β (J. B. Heywood, *Internal Combustion Engine Fundamentals*,
1988, §2.2; C. F. Taylor, *The Internal-Combustion Engine in Theory and Practice*,
vol. 2, ch. 8), and Newton's laws for the free engine (momentum and angular momentum
of shaft + block are not changed by internal forces)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from _coarse_engine import coarse_engine

from crankfe.core.dynamics import loads as ld
from crankfe.core.dynamics.frf import Damping, dof_index, frf_direct
from crankfe.studies.pipeline import crank_info

R, ELL, BORE = 0.043, 0.143, 0.086
CG = (0.22, 0.12, 0.0)


def _trace() -> tuple[tuple[float, ...], tuple[float, ...]]:
    """A smooth firing-like pressure bump [Pa] at 720 equally spaced crank angles."""
    th = np.arange(720.0)
    p = 1e5 + 60e5 * np.exp(-(((th - 370.0) / 25.0) ** 2))
    return tuple(th), tuple(p)


def _one_cylinder(block: bool) -> tuple[ld.ForceSpectrum, ld.CrankInfo]:
    th, p = _trace()
    exc = ld.HarmonicExcitation(3000.0, th, p, max_order=120.0, cylinders=(1,),
                                phases=(0.0,))  # fmt: skip
    lc = ld.LoadCase("LC3", "both", 1, BORE, max(p))
    info = ld.CrankInfo(R, (0.0,), (0.0,), (0.1,), CG if block else None)
    loads = ld.LoadSet((lc,), exc, conrod_length=ELL)
    return ld.force_spectrum(lc, loads, info), info


def _signal(force: ld.ForceSpectrum, col: int, theta: np.ndarray) -> np.ndarray:
    """x(θ) = Re Σ_n F_n e^{i o_n θ} from the lines (no mean)."""
    ph = np.exp(1j * np.outer(theta, force.orders))
    return (ph @ force.amplitudes[:, col]).real


def test_reaction_torque_is_the_slider_crank_gas_torque() -> None:
    """The block's moment about the crank axis is −F_g r sin(θ+β)/cos β, the shaft's
    +F_g r sin(θ+β)/cos β (Heywood §2.2), over the whole cycle; forces cancel."""
    force, _ = _one_cylinder(block=True)
    col = {inp: k for k, inp in enumerate(force.inputs)}
    theta = np.radians(np.arange(0.0, 720.0, 5.0))
    s = {inp: _signal(force, k, theta) for inp, k in col.items()}
    # block: moment about the CG + cg × R gives the moment about the crank axis (x)
    t_block = s[("block", "rx")] + CG[1] * s[("block", "uz")] - CG[2] * s[("block", "uy")]
    t_shaft = R * s[("P1", "uz")] + s[("P1", "rx")]  # pin node at (y, z) = (r, 0)
    # closed form, written out independently of crankfe.core.dynamics.gasloads
    fg = math.pi * BORE**2 / 4 * (np.interp(np.degrees(theta), *_trace(), period=720.0))
    beta = np.arcsin(R / ELL * np.sin(theta))
    torque = fg * R * np.sin(theta + beta) / np.cos(beta)
    torque -= np.mean(torque)  # the lines carry no mean (order 0 is static)
    scale = np.max(np.abs(torque))
    print(f"max |T| {scale:.1f} N m, block error {np.max(np.abs(t_block + torque)):.2e}")
    assert np.max(np.abs(t_block + torque)) < 2e-3 * scale
    assert np.max(np.abs(t_shaft - torque)) < 2e-3 * scale
    for d in ("uy", "uz"):
        np.testing.assert_allclose(s[("block", d)], -s[("P1", d)], atol=1e-9 * scale)


def _rigid_vectors(model) -> np.ndarray:  # type: ignore[no-untyped-def]
    """(n_dof, 6): u = t + ω × p, θ = ω at every node (translations, rotations); the
    webs' generalised section-field amplitudes stay zero in a rigid motion."""
    n = model.n_nodes
    per_node = np.zeros((n, 6, 6))
    for k in range(3):
        per_node[:, k, k] = 1.0
        e = np.eye(3)[k]
        per_node[:, :3, 3 + k] = np.cross(e, model.nodes)
        per_node[:, 3 + k, 3 + k] = 1.0
    out = np.zeros((model.n_dof, 6))
    phys = np.flatnonzero(~model.dofmap.generalised)
    out[model.dofmap.node_dofs(phys[:, None]).ravel()] = per_node[phys].reshape(-1, 6)
    return out


@pytest.mark.parametrize("excitation", ["random", "harmonic"])
def test_free_engine_under_gas_load_has_no_rigid_body_response(excitation: str) -> None:
    """On zero mounts (the bundled installed I4, coarse webs), shaft + block under the
    gas load alone (reactions on): the six rigid-body modes of the whole engine take no
    load, ψᵀ f = 0, so the momentum ψᵀ M x of the response is zero at every line
    (Newton); without the reactions it is not.  LC3 (vertical + lateral, correlated),
    at the paper's pin 1."""
    case, model, mats = coarse_engine()
    psi = _rigid_vectors(model)
    assert np.max(np.abs(mats.K @ psi)) < 1e-6 * abs(mats.K).max()  # the engine is free
    th, p = _trace()
    exc = ld.HarmonicExcitation(3000.0, th, p, max_order=6.0)
    if excitation == "random":
        exc = ld.RandomSpectrum(10.0, 500.0, 70.0)
    lc = ld.LoadCase("LC3", "both", 1, BORE, 60e5)
    loads = ld.LoadSet((lc,), exc, conrod_length=ELL)
    info = crank_info(case)
    for internal, bound in ((True, 1e-9), (False, None)):
        force = ld.force_spectrum(lc, loads, info if internal else
                                  dataclasses.replace(info, block_cg=None))  # fmt: skip
        inputs = np.array([dof_index(model, pt, d) for pt, d in force.inputs])
        frf = frf_direct(model, mats, force.frequencies, inputs, np.arange(model.n_dof),
                         Damping(loss_factor=0.02))  # fmt: skip
        # each line's (or PSD's) response x = H v, v the largest eigenvector of the cross
        _, vec = np.linalg.eigh(force.cross)
        x = np.einsum("fdi,fi->fd", frf.receptance, vec[:, :, -1])
        momentum = np.abs(x @ (mats.M @ psi))
        scale = np.abs(x).max(axis=1, keepdims=True) * abs(mats.M).sum(axis=0).max()
        ratio = float(np.max(momentum / scale))
        print(f"{excitation} internal={internal}: max |ψᵀ M x| / scale = {ratio:.2e}")
        if bound is not None:
            assert ratio < bound
        else:
            assert ratio > 1e-3  # the check can fail: external gas load moves the engine


def test_side_thrust_reaction_needs_a_conrod_length() -> None:
    """With a block, a lateral gas share and no conrod length the piston-pin height is
    unknown: a LoadError naming conrod_length, not a silent guess."""
    lc = ld.LoadCase("LC2", "lateral", 1, BORE, 60e5)
    info = ld.CrankInfo(R, (0.0,), (0.0,), (0.1,), CG)
    with pytest.raises(ld.LoadError, match="conrod_length"):
        ld.force_spectrum(lc, ld.LoadSet((lc,), ld.RandomSpectrum()), info)
