"""Response spectra and RMS at the main journals (paper §3.3, Eqs. 13–15, §5.3).

For a force input with cross-spectral matrix S_F(f) and transfer matrix T(f) from the
inputs to the output channels, the response cross-spectrum is S_x = T S_F Tᴴ (Bendat &
Piersol, *Random Data*, 4th ed., §6.1); its diagonal is the auto-PSD of every channel.
Channels at each main journal Jk, in y and z:

* displacement u (receptance H), velocity iω H, acceleration −ω² H: absolute (inertial);
* the same relative to the bearing: u_J − (u_b + θ_b × d), the journal minus the point
  of the rigid block under it (node b, d from b to the journal; the bearing's springs:
  the parts of kind "bearing" that name the journal); to ground the relative motion is
  the absolute one;
* bearing force: the sum over the bearing's spring sets of k δ + c δ̇ with δ = g·q
  (spring + dashpot), i.e. Σ_s (k_s + iω c_s) g_sᵀ H.

RMS ψ = sqrt(∫ S df) (one-sided PSD in Hz; Eq. 15 with ∫_{−∞}^{∞} S(ω) dω/2π), the
cumulative RMS sqrt(∫_0^f S df), and the zero-crossing rate (apparent frequency)
ν₀ = sqrt(∫ f² S df / ∫ S df) (Rice; as NASTRAN's random analysis reports).  For a line
spectrum (harmonic excitation) ψ² = Σ_n ½ |X_n|², and ν₀ uses the same sums.
The "radial" RMS of a journal is sqrt(ψ_y² + ψ_z²), the RMS of the vector's length.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from crankfe.core.dynamics.frf import (
    Damping,
    FRFResult,
    ResponseBasis,
    dof_index,
    frf_direct,
    response_basis,
)
from crankfe.core.dynamics.loads import ForceSpectrum
from crankfe.core.dynamics.modal import ModalResult
from crankfe.core.dynamics.quantities import FRAMES, KINEMATIC, QUANTITIES, RELATIVE, UNITS
from crankfe.core.dynamics.records import JournalResponse
from crankfe.core.model.assembly import SystemMatrices
from crankfe.core.model.model import FEModel, Spring

__all__ = [
    "FRAMES",
    "KINEMATIC",
    "QUANTITIES",
    "RELATIVE",
    "UNITS",
    "JournalResponse",
    "Observation",
    "block_point",
    "cumulative_rms",
    "journal_observation",
    "journal_response",
    "response_psd",
    "rms",
    "zero_crossing_rate",
]

AXES = ("y", "z")


def rms(frequencies: np.ndarray, psd: np.ndarray) -> np.ndarray:
    """ψ = sqrt(∫ S df) over axis 0 (trapezoidal rule)."""
    return np.sqrt(np.trapezoid(psd, frequencies, axis=0))


def cumulative_rms(frequencies: np.ndarray, psd: np.ndarray) -> np.ndarray:
    """sqrt(∫_{f_0}^{f} S df) at every frequency (axis 0; trapezoidal rule, the same as
    :func:`rms` at the last one).  Written out: ``scipy.integrate`` costs 0.2 s to import."""
    df = np.diff(frequencies).reshape((-1,) + (1,) * (psd.ndim - 1))
    steps = 0.5 * df * (psd[1:] + psd[:-1])
    return np.sqrt(np.concatenate([np.zeros_like(psd[:1]), np.cumsum(steps, axis=0)]))


def zero_crossing_rate(frequencies: np.ndarray, psd: np.ndarray) -> np.ndarray:
    """ν₀ = sqrt(∫ f² S df / ∫ S df) [Hz] (axis 0; NaN where the response is zero)."""
    f2 = (frequencies**2).reshape((-1,) + (1,) * (psd.ndim - 1))
    num = np.trapezoid(f2 * psd, frequencies, axis=0)
    den = np.trapezoid(psd, frequencies, axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.sqrt(num / den)


def response_psd(transfer: np.ndarray, cross: np.ndarray) -> np.ndarray:
    """Auto-spectra diag(T S_F Tᴴ): transfer (n_f, n_ch, n_in), cross (n_f, n_in, n_in)."""
    return np.einsum("fci,fij,fcj->fc", transfer, cross, transfer.conj()).real


@dataclass(frozen=True)
class Observation:
    """Output channels as linear combinations of DOF: row c of the transfer is
    (A0 + iω A1 − ω² A2)[c] @ H[:, dofs] (H the receptance at ``dofs``)."""

    dofs: np.ndarray
    channels: tuple[str, ...]
    A0: np.ndarray
    A1: np.ndarray
    A2: np.ndarray

    def transfer(self, frf: FRFResult) -> np.ndarray:
        """(n_f, n_ch, n_in) transfer from the FRF's inputs to the channels."""
        w = frf.omega[:, None, None]
        A = self.A0[None] + 1j * w * self.A1[None] - w**2 * self.A2[None]
        return A @ frf.receptance


def _bearing_springs(model: FEModel, journal: str) -> list[Spring]:
    """The spring sets of the main bearing at ``journal``: the bearing parts that name it."""
    return [s for s in model.springs if s.kind == "bearing" and s.journal == journal]


def _bearing_rows(model: FEModel, journal: str, col: dict[int, int], n: int) -> np.ndarray:
    """(k-row, c-row) pairs for the y and z force of the bearing at ``journal``: the sum
    over its springs of (k δ + c δ̇) times their direction's y, z."""
    rows = np.zeros((2, 2, n))
    for s in _bearing_springs(model, journal):
        g, dofs = s.g, s.dofs(model.dofmap)[0]
        for axis in (0, 1):
            share = float(np.asarray(s.direction)[axis + 1])
            if share == 0.0:
                continue
            for d, gd in zip(dofs, g):
                rows[0, axis, col[d]] += share * s.k * gd
                rows[1, axis, col[d]] += share * s.c * gd
    return rows


def block_point(model: FEModel, journal: str) -> tuple[int, np.ndarray] | None:
    """(block node, d = journal node − block node) of the bearing at ``journal``; None
    when it goes to ground (or there is no bearing): the relative motion is the absolute."""
    springs = [s for s in _bearing_springs(model, journal) if not s.grounded]
    if not springs:
        return None
    node = springs[0].node_b
    return node, model.nodes[model.point(journal).node] - model.nodes[node]


def _relative_rows(model: FEModel, journal: str, col: dict[int, int], n: int) -> np.ndarray:
    """(2, n) rows u_J − (u_b + θ_b × d) in y and z: the journal's motion relative to the
    block point under it (the block rigid, d from its node to the journal)."""
    rows = np.zeros((2, n))
    node = model.point(journal).node
    dm = model.dofmap
    rows[0, col[dm.dof(node, 1)]] = rows[1, col[dm.dof(node, 2)]] = 1.0
    bp = block_point(model, journal)
    if bp is None:
        return rows
    b, d = bp
    # (θ × d)_y = θ_z d_x − θ_x d_z,  (θ × d)_z = θ_x d_y − θ_y d_x
    rotation = (((1, 1.0), (5, d[0]), (3, -d[2])), ((2, 1.0), (3, d[1]), (4, -d[0])))
    for r, terms in enumerate(rotation):
        for k, v in terms:
            rows[r, col[dm.dof(b, k)]] -= v
    return rows


def journal_observation(model: FEModel, quantity: str, journals: tuple[str, ...]) -> Observation:
    """Channels ``Jk:y``, ``Jk:z`` of ``quantity`` at the named journals."""
    if quantity not in QUANTITIES:
        raise KeyError(f"unknown quantity {quantity!r}; use one of {', '.join(QUANTITIES)}")
    direct = [dof_index(model, j, f"u{a}") for j in journals for a in AXES]
    extra = []
    if quantity == "bearing_force":
        ends = [nd for s in model.springs for nd in (s.node_a, s.node_b) if nd >= 0]
        extra = [int(d) for d in model.dofmap.dofs(ends)]
    elif quantity in RELATIVE:
        bps = [block_point(model, j) for j in journals]
        extra = [int(d) for bp in bps if bp is not None for d in model.dofmap.dofs([bp[0]])]
    dofs = np.array(sorted(set(direct) | set(extra)))
    col = {int(d): i for i, d in enumerate(dofs)}
    n, nch = dofs.size, 2 * len(journals)
    A = [np.zeros((nch, n)) for _ in range(3)]
    for c, d in enumerate(direct):
        j = journals[c // 2]
        if quantity == "bearing_force":
            A[0][c], A[1][c] = _bearing_rows(model, j, col, n)[:, c % 2]
        elif quantity in RELATIVE:
            A[RELATIVE.index(quantity)][c] = _relative_rows(model, j, col, n)[c % 2]
        else:
            A[KINEMATIC.index(quantity)][c, col[d]] = 1.0
    names = tuple(f"{j}:{a}" for j in journals for a in AXES)
    return Observation(dofs, names, *A)


def _statistics(
    kind: str, f: np.ndarray, s: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(rms (n_j, 3), zero crossing (n_j, 2), cumulative (n_f, n_j, 2)) of s (n_f, n_j, 2)."""
    if kind == "psd":
        r, nu, cum = rms(f, s), zero_crossing_rate(f, s), cumulative_rms(f, s)
    else:
        ms = s.sum(axis=0)
        with np.errstate(invalid="ignore", divide="ignore"):
            nu = np.sqrt((f[:, None, None] ** 2 * s).sum(axis=0) / ms)
        r, cum = np.sqrt(ms), np.sqrt(np.cumsum(s, axis=0))
    radial = np.sqrt((r**2).sum(axis=-1, keepdims=True))
    return np.concatenate([r, radial], axis=-1), nu, cum


def receptance(
    model: FEModel,
    mats: SystemMatrices,
    modes: ModalResult | None,
    frequencies: np.ndarray,
    inputs: np.ndarray,
    outputs: np.ndarray,
    damping: Damping,
) -> FRFResult:
    """Receptance by modal superposition (``modes`` given) or direct.  The modal basis:
    the modes, their rigid-body modes and the residual vectors of the inputs and the
    dashpots (:func:`~crankfe.core.dynamics.frf.response_basis`), coupled by the
    dashpots: within 0.02 % of the direct solve on the bundled cases with the modes to
    twice the band (docs/firing-and-sweep.md, tests/test_truncation.py)."""
    if modes is None:
        return frf_direct(model, mats, frequencies, inputs, outputs, damping)
    inputs, outputs = np.atleast_1d(inputs), np.atleast_1d(outputs)
    H = _basis(mats, modes, inputs, outputs, damping).receptance(2.0 * np.pi * frequencies)
    labels = model.dofmap.labels(outputs), model.dofmap.labels(inputs)
    return FRFResult(frequencies, H, *labels, "modal")


_LAST: list[tuple[tuple[object, ...], ResponseBasis]] = []  # the last basis built


def _basis(
    mats: SystemMatrices,
    modes: ModalResult,
    inputs: np.ndarray,
    outputs: np.ndarray,
    damping: Damping,
) -> ResponseBasis:
    """:func:`response_basis`, or the last one built when it was of the same matrices
    and modes (the same objects), inputs, outputs and damping: a run-up asks for it at
    every chunk of its lines."""
    key = (mats, modes, inputs.tobytes(), outputs.tobytes(), damping)
    if (
        _LAST
        and all(a is b or a == b for a, b in zip(_LAST[0][0][2:], key[2:]))
        and (_LAST[0][0][0] is mats and _LAST[0][0][1] is modes)
    ):
        return _LAST[0][1]
    basis = response_basis(mats, modes, inputs, outputs, damping)
    _LAST[:] = [(key, basis)]
    return basis


def journal_response(
    model: FEModel,
    mats: SystemMatrices,
    modes: ModalResult | None,
    force: ForceSpectrum,
    damping: Damping,
    journals: tuple[str, ...],
    quantities: tuple[str, ...] = QUANTITIES,
) -> JournalResponse:
    """Response PSD (or line spectrum), RMS, ν₀ and cumulative RMS of every journal."""
    obs = [journal_observation(model, q, journals) for q in quantities]
    dofs = np.array(sorted(set().union(*(set(o.dofs.tolist()) for o in obs))))
    inputs = np.array([dof_index(model, p, d) for p, d in force.inputs])
    frf = receptance(model, mats, modes, force.frequencies, inputs, dofs, damping)
    pos = {int(d): i for i, d in enumerate(dofs)}
    psd = []
    for o in obs:
        sub = FRFResult(frf.frequencies, frf.receptance[:, [pos[int(d)] for d in o.dofs]],
                        (), frf.inputs, frf.method)  # fmt: skip
        psd.append(response_psd(o.transfer(sub), force.cross).reshape(-1, len(journals), 2))
    s = np.stack(psd)
    stats = [_statistics(force.kind, force.frequencies, si) for si in s]
    r, nu, cum = (np.stack(x) for x in zip(*stats))
    return JournalResponse(force.load_case, force.kind, force.frequencies, journals,
                           tuple(quantities), s, r, nu, cum)  # fmt: skip
