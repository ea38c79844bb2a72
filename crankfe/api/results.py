"""Result objects that save and reopen themselves: one type per kind of result file.

Every file crankfe writes says what it is: its root attributes ``kind`` and
``schema_version`` (:data:`crankfe.io.results.KINDS`, :data:`~crankfe.io.results.SCHEMA_VERSION`).
:func:`open_result` (``crankfe.open``) reads them and returns the matching type, never
guessing from the groups present; a file of another schema fails with one line naming
the version and schema that wrote it.  A result computed here and the same result
reopened from its file are of the same type and answer the same questions (tables,
rankings, peaks) through the same code.
"""

from __future__ import annotations

import shutil
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, ClassVar

import numpy as np

if TYPE_CHECKING:
    from collections.abc import Sequence

    from crankfe.core.dynamics.modal import ModalResult
    from crankfe.core.dynamics.ranking import RmsTable
    from crankfe.core.dynamics.records import (
        FiringStudy,
        FRFStudy,
        RankedVariant,
        RunupStudy,
        SweepResult,
    )
    from crankfe.core.model.design import ComparisonRow, Evaluation, OptimizeRun
    from crankfe.core.model.model import FEModel
    from crankfe.core.requirements import RequirementsReport
    from crankfe.io.case import Case
    from crankfe.io.results import ResultSummary
    from crankfe.io.results_correlation import PairRow
    from crankfe.io.results_frf import FRFData
    from crankfe.plots.firing import LoadCases, Spectra

__all__ = [
    "CorrelationResults",
    "FRFResults",
    "FiringResults",
    "ModalResults",
    "OptimizeResults",
    "Result",
    "ResultInfo",
    "RunResults",
    "RunupResults",
    "SweepResults",
    "UpdateResults",
]

Writer = Callable[[Path], None]
Exporter = Callable[[Path], list[Path]]


@dataclass(frozen=True)
class ResultInfo:
    """What a result says about itself: its kind, the case, who wrote it and when
    (empty for a result not yet saved), what analysis it is, and the file it was
    read from (None: computed in this process)."""

    kind: str
    case_name: str
    case_title: str
    analysis: str
    crankfe_version: str = ""
    created_utc: str = ""
    source: Path | None = None

    @classmethod
    def of_case(cls, kind: str, case: Case, analysis: str) -> ResultInfo:
        from crankfe.version import __version__

        return cls(kind, case.name, case.title or case.name, analysis, __version__)

    @classmethod
    def of_file(cls, path: Path, summary: ResultSummary, kind: str) -> ResultInfo:
        return cls(
            kind,
            summary.case_name,
            summary.case_title,
            summary.analysis,
            summary.crankfe_version,
            summary.created_utc,
            path,
        )


@dataclass(frozen=True)
class Result:
    """Common to every result: :attr:`info` and :meth:`save`.

    A fresh result keeps the writer of its HDF5 file (and of the command's tables,
    :meth:`export`); a reopened one saves a copy of the file it was read from, byte for
    byte."""

    kind: ClassVar[str] = ""
    info: ResultInfo
    _writer: Writer | None = field(default=None, repr=False, compare=False, kw_only=True)
    _export: Exporter | None = field(default=None, repr=False, compare=False, kw_only=True)
    #: the study's own result (FRF study, correlation, update), None when reopened
    origin: object = field(default=None, repr=False, compare=False, kw_only=True)
    #: the case's requirements judged on this result (/requirements), None: none given
    requirements: RequirementsReport | None = field(default=None, kw_only=True)

    def export(self, out_dir: str | Path) -> list[Path]:
        """Write the files its command writes into ``out_dir`` (the HDF5 file, CSV and
        Markdown tables, each staged and renamed when whole; a reopened result: a copy
        of its file, and an optimisation's table and optimum case too)."""
        out = Path(out_dir)
        if self._export is None:
            assert self.info.source is not None
            return [self.save(out / self.info.source.name)]
        files = self._export(out)
        if self.requirements is not None:
            for h5 in (p for p in files if p.suffix == ".h5"):
                self._restage(h5)
        return files

    def _restage(self, path: Path) -> None:
        """Add /requirements to the file at ``path``, atomically (on a copy, renamed)."""
        from crankfe.io.results import staged
        from crankfe.io.results_requirements import write_requirements

        assert self.requirements is not None
        with staged([path]) as (tmp,):
            shutil.copyfile(path, tmp)
            write_requirements(tmp, self.requirements)

    def save(self, path: str | Path) -> Path:
        """Write this result as an HDF5 file at ``path`` (atomically) and return it."""
        from crankfe.io.results import staged

        target = Path(path)
        with staged([target]) as (tmp,):
            if self._writer is not None:
                self._writer(tmp)
            elif self.info.source is not None:
                shutil.copyfile(self.info.source, tmp)
            else:  # pragma: no cover - every constructor gives one or the other
                raise ValueError("a result with neither a writer nor a source file")
            if self.requirements is not None:
                from crankfe.io.results_requirements import write_requirements

                write_requirements(tmp, self.requirements)
        return target


@dataclass(frozen=True)
class ModelResult(Result):
    """A result on one model: its summary (counts, mass properties, named points) and
    modes (the elastic modes of this analysis, mass-normalised, as written)."""

    summary: ResultSummary
    modes: ModalResult

    @property
    def frequencies(self) -> np.ndarray:
        """Natural frequencies of the elastic modes [Hz]."""
        return np.asarray(self.modes.frequencies)

    @property
    def families(self) -> tuple[str, ...]:
        """in-plane, out-plane, torsion, axial or mixed, per mode (modal.classify)."""
        return tuple(self.modes.families)


@dataclass(frozen=True)
class ModalResults(ModelResult):
    """Modal analysis (``crankfe modal``): frequencies, shapes, families, energy
    fractions, effective masses, the crankshaft's mass properties."""

    kind: ClassVar[str] = "modal"


@dataclass(frozen=True)
class FRFResults(ModelResult):
    """Frequency responses (``crankfe frf``): receptance H[f, output, input] [m/N] at
    the measurement points, and the modes behind them."""

    kind: ClassVar[str] = "frf"
    frf: FRFData

    @property
    def study(self) -> FRFStudy:
        """The FRF study behind a fresh result (its method's reason, references, the
        modes at the outputs); a reopened result has only the file's data."""
        from crankfe.core.dynamics.records import FRFStudy

        if not isinstance(self.origin, FRFStudy):
            raise ValueError("a reopened FRF result keeps only its file's data")
        return self.origin

    @property
    def accelerance(self) -> np.ndarray:
        """−ω² H [(m/s²)/N]."""
        w = 2.0 * np.pi * self.frf.frequencies
        return -(w**2)[:, None, None] * self.frf.receptance


@dataclass(frozen=True)
class FiringData:
    """A firing study's RMS table (with its ranking), each load case's spectra and the
    load cases (name, pin, direction)."""

    table: RmsTable
    responses: Sequence[Spectra]
    loads: LoadCases


@dataclass(frozen=True)
class FiringResults(ModelResult):
    """Firing load cases (``crankfe firing``, paper §5.3): RMS of every quantity at
    every main journal (:attr:`table`), the highest load case and journal, spectra."""

    kind: ClassVar[str] = "firing"
    firing: FiringData

    @property
    def table(self) -> RmsTable:
        """The RMS table and its ranking (:class:`crankfe.core.dynamics.ranking.RmsTable`)."""
        return self.firing.table

    def highest_load_case(self, quantity: str | None = None) -> str:
        """The load case of largest RMS at the comparison journal (Fig. 7)."""
        return self.table.highest_load_case(quantity)

    def highest_journal(self, load_case: str | None = None, quantity: str | None = None) -> str:
        """The journal of largest RMS under ``load_case`` (default: the highest; Fig. 8)."""
        return self.table.highest_journal(load_case, quantity)


@dataclass(frozen=True)
class RunResults(FiringResults):
    """The whole pipeline (``crankfe run``): modes, FRFs and the firing study in one file."""

    kind: ClassVar[str] = "run"
    frf: FRFData | None = None


@dataclass(frozen=True)
class RunupResults(ModelResult):
    """Run-up (``crankfe runup``): journal RMS against speed, order cuts, Campbell
    diagram and critical speeds, with the peak and the crossing behind it."""

    kind: ClassVar[str] = "runup"
    runup: RunupStudy

    def peak(self, quantity: str | None = None) -> tuple[str, float, float]:
        """(journal, rpm, RMS) of the largest radial RMS over the run-up."""
        return self.runup.peak(quantity)


@dataclass(frozen=True)
class SweepResults(Result):
    """A counterweight sweep (``crankfe sweep``, paper Fig. 10): every variant's RMS and
    unbalance, ranked (:meth:`ranking`), the best acceptable variant."""

    kind: ClassVar[str] = "sweep"
    sweep: SweepResult

    def ranking(self) -> tuple[RankedVariant, ...]:
        """The rows of the Fig. 10 table (:meth:`crankfe.studies.sweep.SweepResult.ranking`)."""
        return self.sweep.ranking()


@dataclass(frozen=True)
class OptimizeResults(Result):
    """A counterweight optimisation (``crankfe optimize``, issue 22): every evaluation,
    the optimum and the base-against-optimum table."""

    kind: ClassVar[str] = "optimize"
    run: OptimizeRun
    comparison: tuple[ComparisonRow, ...]
    #: "done", or "running" for a file reopened before its run finished (still going,
    #: or killed): then ``optimum`` is the best design so far and ``comparison`` empty
    status: str = "done"

    def __repr__(self) -> str:
        o, p = self.run.optimum, self.run.problem
        values = ", ".join(f"{k}={v:.6g}" for k, v in self.values.items())
        state = "" if o.feasible else ", infeasible"
        best = "optimum" if self.status == "done" else "best so far"
        return (f"<OptimizeResults {p.name!r} ({self.status}): {len(self.run.evaluations)} "
                f"evaluations; {best} #{o.index}: {values}; objective {o.objective:.6g} "
                f"{p.objective_unit}{state}>")  # fmt: skip

    @property
    def optimum(self) -> Evaluation:
        """The feasible design of lowest objective (else the least infeasible)."""
        return self.run.optimum

    @property
    def values(self) -> dict[str, float]:
        """The optimum's variables by name (SI: m, rad, kg)."""
        return {v.name: x for v, x in zip(self.run.problem.variables, self.run.optimum.x)}


@dataclass(frozen=True)
class PairTable:
    """The Table-1 view as columns: one entry per paired test mode (MAC NaN without
    test shapes)."""

    test_mode: np.ndarray
    sim_mode: np.ndarray
    family: tuple[str, ...]
    sim_hz: np.ndarray
    test_hz: np.ndarray
    error_pct: np.ndarray
    mac: np.ndarray

    @classmethod
    def of(cls, pairs: Sequence[PairRow]) -> PairTable:
        col = lambda a: np.array([getattr(p, a) for p in pairs])  # noqa: E731
        return cls(
            col("test_mode").astype(int),
            col("sim_mode").astype(int),
            tuple(p.family for p in pairs),
            col("sim_hz").astype(float),
            col("exp_hz").astype(float),
            col("error_pct").astype(float),
            col("mac").astype(float),
        )

    @property
    def n(self) -> int:
        return int(self.test_mode.size)


@dataclass(frozen=True)
class CorrelationResults(Result):
    """Test correlation (``crankfe correlate``, paper Table 1): paired modes with
    frequency error and MAC, the MAC matrix, notes."""

    kind: ClassVar[str] = "correlation"
    pairs: PairTable
    mac: np.ndarray | None
    sim_frequencies: np.ndarray
    test_frequencies: np.ndarray
    notes: tuple[str, ...]
    markdown: str


@dataclass(frozen=True)
class UpdateResults(Result):
    """Model updating (``crankfe update``): parameter values found, pairs before and
    after, conditioning, the report."""

    kind: ClassVar[str] = "update"
    parameters: tuple[str, ...]
    initial: np.ndarray
    values: np.ndarray
    before: PairTable
    after: PairTable
    singular_values: np.ndarray
    n_evaluations: int
    report: str


def firing_data(study: FiringStudy) -> FiringData:
    """The data of a fresh firing study, as a reopened file gives it."""
    return FiringData(study.table, tuple(study.responses), study.loads)


def model_summary(case: Case, model: FEModel, modes: ModalResult, analysis: str) -> ResultSummary:
    """The summary a result file of ``model`` and ``modes`` gives when read back."""
    from crankfe.io.results import summary_of

    return summary_of(case, model, modes, analysis)
