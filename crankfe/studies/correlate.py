"""Test/analysis correlation: MAC, mode pairing, modal identification from FRFs.

MAC_ij = |φ_aᵢᴴ φ_tⱼ|² / ((φ_aᵢᴴ φ_aᵢ)(φ_tⱼᴴ φ_tⱼ))  (Allemang & Brown 1982), over the
DOF measured in both.  Pairing maximises the summed MAC by the Hungarian assignment
(scipy.optimize.linear_sum_assignment), not the mode order; without test shapes, modes
are paired by family order (k-th in-plane test mode ↔ k-th in-plane analysis mode).
Identification from an FRF set: per FE-seeded band, a single pole with complex residues
per output plus lower/upper residual terms, fitted by variable projection (pole nonlinear,
residues linear) —
the rational-fraction SDOF fit of Ewins, *Modal Testing* §4.3.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares, linear_sum_assignment

from crankfe.core.dynamics.modal import MIRROR_CLASS
from crankfe.core.dynamics.testdata import MeasuredFRF, TestData

__all__ = ["Pair", "Pole", "correlate", "identify_modes", "mac_matrix", "pair_modes"]

MAC_MIN = 0.5  # a pair below this MAC is flagged as doubtful


@dataclass(frozen=True)
class Pair:
    """One row of the Table-1 view; mac is NaN without test shapes."""

    test_mode: int
    sim_mode: int
    family: str
    sim_hz: float
    exp_hz: float
    error_pct: float
    mac: float


@dataclass(frozen=True)
class Pole:
    """An identified mode: natural frequency [Hz], damping ratio, residues per output."""

    frequency: float
    damping: float
    residues: np.ndarray
    seed_hz: float


def mac_matrix(phi_a: np.ndarray, phi_t: np.ndarray) -> np.ndarray:
    """MAC[i, j] between columns of phi_a (analysis) and phi_t (test); NaN rows dropped."""
    ok = np.all(np.isfinite(phi_t), axis=1) & np.all(np.isfinite(phi_a), axis=1)
    a, t = phi_a[ok], phi_t[ok]
    num = np.abs(a.conj().T @ t) ** 2
    den = np.outer(np.sum(np.abs(a) ** 2, axis=0), np.sum(np.abs(t) ** 2, axis=0))
    return np.divide(num, den, out=np.zeros_like(num), where=den > 0)


def _family_order(f_sim: np.ndarray, fam_sim: tuple[str, ...], test: TestData) -> np.ndarray:
    """Cost of pairing by family: the k-th test mode of a family with the k-th analysis
    mode of that family (as the paper's Table 1 does); modes without family by frequency.
    A test family "in-plane" / "out-plane" (a mirror class) also takes the analysis modes
    of that class: axial / torsion (:data:`crankfe.core.dynamics.modal.MIRROR_CLASS`)."""
    cost = np.abs(np.log(f_sim[:, None] / test.frequencies[None, :]))
    for fam in set(test.families) - {None}:
        tj = [j for j, ft in enumerate(test.families) if ft == fam]
        si = [i for i, fa in enumerate(fam_sim) if fa == fam or MIRROR_CLASS.get(fa) == fam]
        cost[:, tj] = 1e6
        for j, i in zip(tj, si):
            cost[i, j] = 0.0
    return cost


def pair_modes(
    f_sim: np.ndarray, fam_sim: tuple[str, ...], test: TestData, mac: np.ndarray | None
) -> list[Pair]:
    """Pair every test mode with a distinct analysis mode: by MAC (Hungarian on −MAC) if
    there are test shapes, else by family order; a test mode left without one is unpaired."""
    cost = -mac if mac is not None else _family_order(f_sim, fam_sim, test)
    rows, cols = linear_sum_assignment(cost)
    out = []
    for i, j in sorted(zip(rows, cols), key=lambda p: p[1]):
        if cost[i, j] >= 1e6:  # no analysis mode of that family left: unpaired
            continue
        fs, fe = float(f_sim[i]), float(test.frequencies[j])
        fam = test.families[j] or fam_sim[i]
        m = float(mac[i, j]) if mac is not None else float("nan")
        out.append(Pair(j + 1, i + 1, fam, fs, fe, 100.0 * (fs - fe) / fe, m))
    return out


def correlate(
    f_sim: np.ndarray, fam_sim: tuple[str, ...], shapes_at_test: np.ndarray | None, test: TestData
) -> tuple[list[Pair], np.ndarray | None]:
    """Pairs and the MAC matrix (None without test shapes).

    shapes_at_test: analysis shapes at the test DOF, (n_test_dof, n_sim_modes).
    """
    mac = None
    if test.shapes is not None and shapes_at_test is not None:
        mac = mac_matrix(shapes_at_test, test.shapes)
    return pair_modes(f_sim, fam_sim, test, mac), mac


# --- identification ------------------------------------------------------------------


def _sdof_columns(w: np.ndarray, wr: float, zeta: float, kind: str) -> np.ndarray:
    """Basis of one band: the pole term and the residuals of the modes below (mass line,
    ∝ 1/ω² in receptance) and above (stiffness line, constant), in the FRF's own kind."""
    pole = 1.0 / (wr**2 - w**2 + 2j * zeta * wr * w)
    factor = {"receptance": 1.0, "mobility": 1j * w, "accelerance": -(w**2)}[kind]
    return np.column_stack([pole, (wr / w) ** 2, np.ones_like(w)]) * factor[..., None]


def _fit_band(frf: MeasuredFRF, band: np.ndarray, f0: float) -> Pole:
    """Variable projection: (ω_r, ζ) by least squares, residues linear per output."""
    w, H = 2 * np.pi * frf.frequencies[band], frf.H[band]
    scale = np.abs(H).max(axis=0)
    scale[scale == 0] = 1.0
    Hs = H / scale

    def fit(p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        B = _sdof_columns(w, 2 * np.pi * p[0], p[1], frf.kind)
        coef, *_ = np.linalg.lstsq(B, Hs, rcond=None)
        return coef, Hs - B @ coef

    def resid(p: np.ndarray) -> np.ndarray:
        r = fit(p)[1].ravel()
        return np.concatenate([r.real, r.imag])

    f_lo, f_hi = frf.frequencies[band][[0, -1]]
    sol = least_squares(
        resid, [f0, 0.01], bounds=([f_lo, 1e-5], [f_hi, 0.3]), x_scale=[f0 * 0.01, 0.01]
    )
    coef = fit(sol.x)[0]
    return Pole(float(sol.x[0]), float(sol.x[1]), coef[0] * scale, f0)


def _valleys(s: np.ndarray, k: int, lo: int, hi: int) -> np.ndarray:
    """Indices from the valley left of peak k to the valley right of it, within [lo, hi]."""
    i, j = k, k
    while i > lo and s[i - 1] < s[i]:
        i -= 1
    while j < hi and s[j + 1] < s[j]:
        j += 1
    return np.arange(i, j + 1)


def identify_modes(
    frf: MeasuredFRF, seeds_hz: np.ndarray, half_width: float = 0.08, prominence: float = 3.0
) -> list[Pole]:
    """Identify a pole near each FE seed inside the measured band.

    The highest peak of the summed |H| within ±half_width·seed is fitted between the
    valleys on either side of it (which keeps neighbouring modes out).  A seed without a
    peak ``prominence`` × the window median is skipped (missing pole); a pole closer
    than 2 ζ f to one already found is dropped (duplicate: two seeds on one peak).
    """
    f, s = frf.frequencies, np.sum(np.abs(frf.H), axis=1)
    poles: list[Pole] = []
    for f0 in np.sort(seeds_hz):
        window = np.flatnonzero(np.abs(f - f0) <= half_width * f0)
        if window.size < 8:
            continue
        k = window[np.argmax(s[window])]
        if s[k] < prominence * np.median(s[window]) or k in (window[0], window[-1]):
            continue
        band = _valleys(s, k, window[0], window[-1])
        if band.size < 5:
            continue
        pole = _fit_band(frf, band, float(f[k]))
        tol = [2 * max(q.damping, 1e-3) * q.frequency for q in poles]
        if any(abs(pole.frequency - q.frequency) < t for q, t in zip(poles, tol)):
            continue
        poles.append(pole)
    return sorted(poles, key=lambda q: q.frequency)


def poles_to_test(poles: list[Pole], frf: MeasuredFRF, source: str) -> TestData:
    """Identified poles as test modes; shapes = residues rotated to be real (largest entry)."""
    shapes = np.array([q.residues for q in poles]).T if poles else None
    if shapes is not None:
        k = np.argmax(np.abs(shapes), axis=0)
        rot = np.exp(-1j * np.angle(shapes[k, np.arange(shapes.shape[1])]))
        shapes = np.real(shapes * rot)
    freqs = np.array([q.frequency for q in poles])
    damp = np.array([q.damping for q in poles])
    return TestData(source, freqs, (None,) * len(poles), damp, frf.outputs, shapes, frf)
