"""What the studies compute, as plain records: the firing study and its journal
responses, the FRF study, a sweep's variants and ranking, the run-up.  io writes and
reads them, plots draw them, the API wraps them in its result objects; the studies
(:mod:`crankfe.studies`) only produce them.  Their questions (the ranking of the load
cases and journals, a sweep's ranking, a run-up's peak) are answered here, once."""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from crankfe.core.dynamics.campbell import CriticalSpeed
from crankfe.core.dynamics.frf import Damping, FRFResult
from crankfe.core.dynamics.gyroscopic import WhirlCampbell
from crankfe.core.dynamics.loads import ForceSpectrum, HarmonicExcitation, LoadSet, RandomSpectrum
from crankfe.core.dynamics.modal import ModalResult
from crankfe.core.dynamics.quantities import FRAMES
from crankfe.core.dynamics.ranking import RmsTable
from crankfe.core.model.dofmap import PointDof
from crankfe.core.requirements import Verdict

__all__ = [
    "AngularVibration",
    "FRFStudy",
    "FiringStudy",
    "JournalResponse",
    "RankedVariant",
    "RunupStudy",
    "SweepResult",
    "VariantResult",
    "describe_excitation",
]


@dataclass(frozen=True)
class JournalResponse:
    """Response of every journal to one load case, for every quantity.

    psd (n_q, n_f, n_j, 2) [unit²/Hz] for kind "psd", or line mean squares [unit²] for
    kind "lines"; rms (n_q, n_j, 3) in y, z, radial; zero_crossing (n_q, n_j, 2) [Hz];
    cumulative (n_q, n_f, n_j, 2) the cumulative RMS.
    """

    load_case: str
    kind: str
    frequencies: np.ndarray
    journals: tuple[str, ...]
    quantities: tuple[str, ...]
    psd: np.ndarray
    rms: np.ndarray
    zero_crossing: np.ndarray
    cumulative: np.ndarray

    def value(self, quantity: str, journal: str, component: str = "radial") -> float:
        """RMS of ``quantity`` at ``journal`` in component y, z or radial."""
        q = self.quantities.index(quantity)
        return float(
            self.rms[q, self.journals.index(journal), ("y", "z", "radial").index(component)]
        )


@dataclass(frozen=True)
class FiringStudy:
    """Forces and journal responses of every load case of a case."""

    loads: LoadSet
    forces: tuple[ForceSpectrum, ...]
    responses: tuple[JournalResponse, ...]
    journals: tuple[str, ...]
    method: str
    damping: Damping

    @property
    def load_case_names(self) -> tuple[str, ...]:
        return tuple(r.load_case for r in self.responses)

    @cached_property
    def table(self) -> RmsTable:
        """The RMS table and its ranking (:class:`crankfe.core.dynamics.ranking.RmsTable`)."""
        quantities = self.responses[0].quantities if self.responses else ()
        rms = {q: np.stack([r.rms[i] for r in self.responses]) for i, q in enumerate(quantities)}
        return RmsTable(self.loads.quantity, self.loads.compare_point, self.journals,
                        self.load_case_names, rms, {q: FRAMES[q] for q in quantities},
                        describe_excitation(self.loads.excitation), self.method)  # fmt: skip


def describe_excitation(exc: RandomSpectrum | HarmonicExcitation) -> str:
    """'flat random band 1–2000 Hz (comparative)' or 'pressure trace at 3000 rpm, …'."""
    if isinstance(exc, HarmonicExcitation):
        extra = ", inertia forces" if exc.inertia is not None else ""
        return f"pressure trace at {exc.rpm:g} rpm, engine orders 0.5–{exc.max_order:g}{extra}"
    band = f"{exc.f_min:g}–{exc.f_max:g} Hz"
    if exc.table is not None:
        unit = "N²/Hz" if exc.table_absolute else "shape scaled to F_g²/2"
        return f"random PSD table over {band} ({unit})"
    level = "F_g²/2 spread evenly" if exc.level is None else f"{exc.level:g} N²/Hz"
    return f"flat random band {band}, {level} (comparative)"


@dataclass(frozen=True)
class FRFStudy:
    """FRFs of a case plus what produced them.

    points/directions: output point names and directions, outputs ordered point-major
    (``out = i_point * n_dir + i_dir``); xyz: (n_points, 3) their coordinates [m];
    excitation, responses: the input and output DOF as references (the labels of
    ``frf`` are theirs), output_dofs: the outputs' global DOF (the DOF map's).
    """

    frf: FRFResult
    method: str
    method_reason: str
    damping: Damping
    modes: ModalResult
    points: tuple[str, ...]
    directions: tuple[str, ...]
    xyz: np.ndarray
    residual: bool
    excitation: tuple[PointDof, ...] = ()
    responses: tuple[PointDof, ...] = ()
    output_dofs: tuple[int, ...] = ()


@dataclass(frozen=True)
class VariantResult:
    """One variant's outcome; ``ok`` False with ``error`` when it failed; ``verdicts``:
    the sweep file's requirements judged on it (issue 21)."""

    name: str
    key: str
    ok: bool
    rms: float = math.nan
    static_unbalance: float = math.nan
    couple_unbalance: float = math.nan
    rejected: bool = False
    error: str = ""
    t_build: float = 0.0
    t_solve: float = 0.0
    t_response: float = 0.0
    description: str = ""
    verdicts: tuple[Verdict, ...] = ()

    @property
    def failed_requirements(self) -> tuple[str, ...]:
        """The names of the requirements this variant fails."""
        return tuple(v.name for v in self.verdicts if not v.passed)

    @property
    def acceptable(self) -> bool:
        """Finished, within the sweep's ``limits`` and passing every requirement."""
        return self.ok and not self.rejected and not self.failed_requirements


@dataclass(frozen=True)
class SweepResult:
    """All variants (sweep order), what was ranked, and the best acceptable variant;
    ``requirements``: the names of the sweep file's requirements (judged per variant)."""

    plan_name: str
    target: str
    load_case: str
    quantity: str
    unit: str
    rows: tuple[VariantResult, ...]
    excitation: str = ""  # what the input means (describe_excitation)
    requirements: tuple[str, ...] = ()

    @property
    def frame(self) -> str:
        """The quantity's reference frame (absolute, relative to the block, bearing)."""
        return FRAMES[self.quantity]

    @property
    def ranked(self) -> tuple[VariantResult, ...]:
        """Acceptable variants (finished, not rejected, passing every requirement), lowest
        RMS first."""
        return tuple(sorted((r for r in self.rows if r.acceptable), key=lambda r: r.rms))

    @property
    def best(self) -> VariantResult | None:
        return self.ranked[0] if self.ranked else None

    def ranking(self) -> tuple[RankedVariant, ...]:
        """Every variant as a row of the Fig. 10 table: ranked ones lowest RMS first,
        then the others in sweep order (status "fails requirements", "rejected" by the
        limits, "failed"); change in % against the variant "original"."""
        base = next((r.rms for r in self.rows if r.name == "original" and r.ok), None)
        ranked = self.ranked
        rest = [r for r in self.rows if r not in ranked]
        out = []
        for i, r in enumerate([*ranked, *rest]):
            change = 100.0 * (r.rms / base - 1.0) if base and r.ok else None
            status = ("ok" if i < len(ranked) else "failed" if not r.ok
                      else "rejected" if r.rejected else "fails requirements")  # fmt: skip
            out.append(RankedVariant(i + 1 if i < len(ranked) else None, r, change, status))
        return tuple(out)


@dataclass(frozen=True)
class RankedVariant:
    """One row of a sweep's ranking: rank (None: not ranked), the variant, its change
    against the original [%] (None: no original or not finished) and its status."""

    rank: int | None
    variant: VariantResult
    change_pct: float | None
    status: str


@dataclass(frozen=True)
class AngularVibration:
    """Angular vibration θx about the crank axis over a run-up, the torsional view.

    channels: "pulley" (the nose), "flywheel" (the flange) and "twist" (pulley − flywheel,
    the shaft's wind-up); rms (n_r, n_c) the overall RMS sqrt(Σ_k ½ |Θ_k|²) [rad];
    order_amplitude (n_r, n_o, n_c) each order's amplitude |Θ_k| = √2 × its RMS [rad]
    (0-peak; an uncorrelated load case's parts added in mean square).
    """

    channels: tuple[str, ...]
    rms: np.ndarray
    order_amplitude: np.ndarray

    def peak(self, channel: str) -> tuple[float, float]:
        """(index of the speed, overall RMS [rad]) of the largest RMS of ``channel``."""
        col = self.rms[:, self.channels.index(channel)]
        r = int(np.argmax(col))
        return r, float(col[r])


@dataclass(frozen=True)
class RunupStudy:
    """Run-up results.

    rpm (n_r,); orders (n_o,); rms (n_q, n_r, n_j, 3) in y, z, radial; order_rms
    (n_q, n_r, n_o, n_j, 3) each order's RMS ½|X|² (its "order cut"); natural
    frequencies [Hz] and families of the installed modes; the critical speeds;
    angular: the torsional vibration at pulley and flywheel (None in older files);
    whirl, whirl_critical: with ``runup.gyroscopic``, the speed-dependent modes and the
    orders' crossings with them (family: their whirl, forward or backward).
    """

    load_case: str
    excitation: str
    quantity: str
    rpm: np.ndarray
    orders: np.ndarray
    journals: tuple[str, ...]
    quantities: tuple[str, ...]
    rms: np.ndarray
    order_rms: np.ndarray
    natural_frequencies: np.ndarray
    families: tuple[str, ...]
    critical: tuple[CriticalSpeed, ...]
    angular: AngularVibration | None = None
    whirl: WhirlCampbell | None = None
    whirl_critical: tuple[CriticalSpeed, ...] = ()

    def table(self, quantity: str | None = None, component: str = "radial") -> np.ndarray:
        """(n_r, n_j) RMS of ``quantity`` (default: the ranking one) against speed."""
        q = self.quantities.index(quantity or self.quantity)
        return self.rms[q, :, :, ("y", "z", "radial").index(component)]

    def peak(self, quantity: str | None = None) -> tuple[str, float, float]:
        """(journal, rpm, RMS) of the largest radial RMS over the run-up."""
        t = self.table(quantity)
        r, j = np.unravel_index(int(np.argmax(t)), t.shape)
        return self.journals[j], float(self.rpm[r]), float(t[r, j])

    def dominant_crossing(self) -> CriticalSpeed | None:
        """The critical speed behind the peak: of the order that dominates there, the
        crossing nearest the peak's speed (None if that order crosses no mode)."""
        j, rpm, _ = self.peak()
        q, ji = self.quantities.index(self.quantity), self.journals.index(j)
        r = int(np.argmin(np.abs(self.rpm - rpm)))
        order = float(self.orders[int(np.argmax(self.order_rms[q, r, :, ji, 2]))])
        mine = [c for c in self.critical if c.order == order]
        return min(mine, key=lambda c: abs(c.rpm - rpm)) if mine else None
