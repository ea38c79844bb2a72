"""The analyses of a :class:`~crankfe.api.study.Study`, each returning its result object.

Every step the command line used to glue together lives here once: which modes an
analysis needs (served from the study's solved sets), the checks of the load cases, the
translation of core errors into :class:`~crankfe.io.errors.CaseError` (bad input, on its
key) and :class:`~crankfe.core.dynamics.modal.AnalysisError` (numerics), and the writer
of each result's files.
"""

from __future__ import annotations

import contextlib
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from crankfe.core.dynamics.modal import AnalysisError, ModalResult, ModalSettings

from .results import (
    FiringData,
    FiringResults,
    FRFResults,
    ModalResults,
    ResultInfo,
    RunResults,
    RunupResults,
    model_summary,
)

if TYPE_CHECKING:
    from collections.abc import Callable, Iterator

    import h5py

    from crankfe.core.dynamics.records import FiringStudy, FRFStudy, RunupStudy
    from crankfe.core.model.assembly import SystemMatrices
    from crankfe.core.model.model import FEModel
    from crankfe.io.case import Case
    from crankfe.io.errors import CaseError
    from crankfe.io.results_frf import FRFData
    from crankfe.studies.inputs import InputError

    from .study import Study

__all__ = ["firing", "frf", "modal", "run", "runup", "solve", "write_frf_uff"]


#: numerical failures an analysis turns into :class:`AnalysisError`
NUMERICAL = (ArithmeticError, np.linalg.LinAlgError, RuntimeError)


def solve(model: FEModel, mats: SystemMatrices, settings: ModalSettings, free: bool) -> ModalResult:
    """The modes ``settings`` asks for; a numerical failure is an :class:`AnalysisError`."""
    from crankfe.core.dynamics.modal import solve_modes

    try:
        return solve_modes(model, settings, free, mats)
    except AnalysisError:
        raise
    except NUMERICAL as exc:
        raise AnalysisError(f"{type(exc).__name__}: {exc}") from exc


@contextlib.contextmanager
def _load_case_errors(case: Case) -> Iterator[None]:
    """A load case's bad input as the case file's error on its key; a numerical failure
    as an :class:`AnalysisError`."""
    from crankfe.core.dynamics.loads import LoadError

    try:
        yield
    except LoadError as exc:
        raise case.source.error(("load_cases", exc.key), exc.message) from None
    except AnalysisError:
        raise
    except NUMERICAL as exc:
        raise AnalysisError(f"{type(exc).__name__}: {exc}") from exc


def _paths(files: object) -> list[Path]:
    """The paths of a writer's files record (a dataclass of paths), in field order."""
    return [Path(p) for p in vars(files).values()]


def _state(case: Case) -> str:
    return "free-free" if case.free else "installed"


def modal(study: Study) -> ModalResults:
    """The modes of the case's ``analysis`` section (``crankfe modal``)."""
    from crankfe.io.results import write_h5_file, write_outputs

    case, modes = study.case, study.modes()
    model = study.model
    analysis = f"modal, {_state(case)}"
    return ModalResults(
        ResultInfo.of_case("modal", case, analysis),
        model_summary(case, model, modes, analysis),
        modes,
        _writer=lambda p: write_h5_file(p, case, model, modes),
        _export=lambda out: _paths(write_outputs(out, case, model, modes)),
    )


def _frf_settings(study: Study, method: str | None) -> ModalSettings:
    s = study.case.frf
    return ModalSettings(None, s.modes_up_to * s.f_max, study.case.modal.rigid_tol)


def _frf_study(study: Study, method: str | None) -> FRFStudy:
    from crankfe.studies.frf import run_frf
    from crankfe.studies.inputs import InputError

    try:
        modes = study.modes(_frf_settings(study, method))
        return run_frf(study.case, study.model, method, mats=study.matrices, modes=modes)
    except InputError as exc:
        raise input_error(study.case, exc) from None
    except ValueError as exc:  # an unknown method
        raise study.case.source.error(("frf", "method"), str(exc)) from None


def frf_data(s: FRFStudy) -> FRFData:
    """The /frf data of a fresh FRF study, as the file gives it back."""
    from crankfe.io.results_frf import FRFData

    r = s.frf
    return FRFData(
        r.frequencies,
        r.receptance,
        tuple(r.outputs),
        tuple(r.inputs),
        tuple(s.points),
        tuple(s.directions),
        np.asarray(s.xyz),
        s.method,
    )


def frf(study: Study, method: str | None = None) -> FRFResults:
    """FRFs from the case's excitation to every measurement point (``crankfe frf``)."""
    from crankfe.io.results_frf import write_frf_group, write_frf_outputs

    s = _frf_study(study, method)
    case, model = study.case, study.model
    analysis = f"frf ({s.method}), modal, {_state(case)}"
    write = _h5_writer(study, s.modes, "frf", analysis, lambda f: write_frf_group(f, s))

    return FRFResults(
        ResultInfo.of_case("frf", case, analysis),
        model_summary(case, model, s.modes, analysis),
        s.modes,
        frf_data(s),
        _writer=write,
        origin=s,
        _export=lambda out: _paths(write_frf_outputs(out, case, model, s)),
    )


def input_error(case: Case, exc: InputError) -> Exception:
    """A study's :class:`~crankfe.studies.inputs.InputError` as the case file's error
    (or the other file's, test data, when it names one)."""
    from crankfe.io.errors import CaseError

    path, message, file = exc.path, exc.message, exc.file
    if file is not None:
        return CaseError(file, 0, ".".join(map(str, path)), message)
    return case.source.error(path, message)


def _response_settings(study: Study) -> ModalSettings | None:
    from crankfe.studies.pipeline import band_limit

    loads = study.case.load_cases
    if loads is None or loads.method == "direct":
        return None
    return ModalSettings(None, 2.0 * band_limit(loads), study.case.modal.rigid_tol)


def _check_load_cases(study: Study) -> None:
    from crankfe.studies.pipeline import journal_names

    case = study.case
    if case.load_cases is None:
        raise case.source.error(
            ("load_cases",), "missing: add a load_cases section (docs/firing-and-sweep.md)"
        )
    if case.load_cases.compare_point not in journal_names(study.model):
        raise case.source.error(("load_cases", "compare_at"), "must name a main journal J1 … Jn")


def _firing_study(study: Study) -> FiringStudy:
    from crankfe.studies.pipeline import run_firing

    _check_load_cases(study)
    case = study.case
    settings = _response_settings(study)
    with _load_case_errors(case):
        modes = None if settings is None else study.modes(settings)
        result = run_firing(case, study.model, study.matrices, modes)
    if not result.table.is_finite():  # never a ranking of nan or inf
        raise AnalysisError("the RMS table is not finite")
    return result


def _h5_writer(
    study: Study,
    modes: ModalResult,
    kind: str,
    analysis: str,
    *groups: Callable[[h5py.File], None],
) -> Callable[[Path], None]:
    """Writes a result file of ``kind`` at a path: /model, /modal, then ``groups``."""
    from crankfe.io.results import write_h5_file

    case, model = study.case, study.model

    def write(path: Path) -> None:
        import h5py

        write_h5_file(path, case, model, modes, kind)
        with h5py.File(path, "a") as f:
            f.attrs["analysis"] = analysis
            for group in groups:
                group(f)

    return write


def _firing_writer(
    study: Study, modes: ModalResult, s: FiringStudy, kind: str, frf_study: FRFStudy | None = None
) -> Callable[[Path], None]:
    """Writes the HDF5 file of a firing (or run) result at a path."""
    from crankfe.io.results_firing import write_firing_groups
    from crankfe.io.results_frf import write_frf_group

    groups = [lambda f: write_firing_groups(f, s)]
    if frf_study is not None:
        groups.append(lambda f: write_frf_group(f, frf_study))
    return _h5_writer(study, modes, kind, f"firing response, {_state(study.case)}", *groups)


def firing(study: Study) -> FiringResults:
    """The firing load cases (``crankfe firing``): RMS at every main journal."""
    from crankfe.io.results_firing import write_firing_outputs

    s = _firing_study(study)
    modes = study.modes()
    case, analysis = study.case, f"firing response, {_state(study.case)}"
    return FiringResults(
        ResultInfo.of_case("firing", case, analysis),
        model_summary(case, study.model, modes, analysis),
        modes,
        FiringData(s.table, tuple(s.responses), s.loads),
        _writer=_firing_writer(study, modes, s, "firing"),
        _export=lambda out: _paths(write_firing_outputs(out, case, study.model, modes, s)),
    )


def _union(*settings: ModalSettings | None) -> ModalSettings | None:
    """One request holding every ``f_max`` one (the highest f_max; None if none)."""
    asked = [s for s in settings if s is not None]
    f_max = [s.f_max for s in asked if s.f_max is not None]
    return ModalSettings(None, max(f_max), asked[0].rigid_tol) if f_max else None


def run(study: Study) -> RunResults:
    """Modal, FRF and firing (``crankfe run``) on one assembly and one eigensolution:
    the widest request is solved first and the others are served from it."""
    from crankfe.io.results_firing import write_firing_outputs
    from crankfe.io.results_frf import write_frf_group

    _check_load_cases(study)
    union = _union(_response_settings(study), _frf_settings(study, None))
    if union is not None:
        study.modes(union)
    modes = study.modes()
    s = _firing_study(study)
    frf_study = _frf_study(study, None)
    case, analysis = study.case, f"firing response, {_state(study.case)}"
    return RunResults(
        ResultInfo.of_case("run", case, analysis),
        model_summary(case, study.model, modes, analysis),
        modes,
        FiringData(s.table, tuple(s.responses), s.loads),
        frf_data(frf_study),
        _writer=_firing_writer(study, modes, s, "run", frf_study),
        _export=lambda out: _paths(
            write_firing_outputs(
                out,
                case,
                study.model,
                modes,
                s,
                stem=case.name,
                kind="run",
                extra=lambda f: write_frf_group(f, frf_study),
            )
        ),
    )


def runup(study: Study) -> RunupResults:
    """The run-up over ``load_cases.runup`` (``crankfe runup``)."""
    from crankfe.io.results_runup import write_runup_outputs
    from crankfe.studies.runup import run_runup, runup_settings

    case = study.case
    if case.load_cases is None or case.load_cases.runup is None:
        raise _no_runup(case)
    with _load_case_errors(case):
        modes = study.modes(runup_settings(case.load_cases, case.modal.rigid_tol))
        s = run_runup(case, study.model, study.matrices, modes)
    analysis = f"run-up, {_state(case)}"
    return RunupResults(
        ResultInfo.of_case("runup", case, analysis),
        model_summary(case, study.model, modes, analysis),
        modes,
        s,
        _writer=_runup_writer(study, modes, s),
        _export=lambda out: _paths(write_runup_outputs(out, case, study.model, modes, s)),
    )


def _no_runup(case: Case) -> CaseError:
    """A run-up asked of a case without ``load_cases.runup``: at the load_cases line (the
    file's first without one), with what to add."""
    runup = "runup: {rpm: {from: 800 rpm, to: 6500 rpm, step: 25 rpm}}"
    if case.load_cases is None:
        return case.source.error(("load_cases",), "missing: crankfe runup needs a load_cases "
                                 "section with a harmonic excitation and a run-up, e.g. "
                                 "load_cases: {bore: 86 mm, excitation: {type: harmonic, rpm: "
                                 f"3000 rpm, pressure_file: trace.csv}}, {runup}}} "
                                 "(docs/firing-and-sweep.md)")  # fmt: skip
    return case.source.error(("load_cases", "runup"), f"missing: add under load_cases: {runup} "
                             "(and a harmonic excitation; docs/firing-and-sweep.md)")  # fmt: skip


def _runup_writer(study: Study, modes: ModalResult, s: RunupStudy) -> Callable[[Path], None]:
    """Writes the HDF5 file of a run-up result at a path."""
    from crankfe.io.results_runup import write_runup_group

    analysis = f"run-up, {_state(study.case)}"
    return _h5_writer(study, modes, "runup", analysis, lambda f: write_runup_group(f, s))


def write_frf_uff(path: Path, model: FEModel, study: FRFStudy) -> Path:
    """UFF 2411 (all named points), 55 (modes at the outputs), 58 (accelerance, input 1)."""
    from crankfe.io.testdata import MeasuredFRF
    from crankfe.io.testdata_uff import write_uff

    r = study.frf
    pts = {p.name: np.asarray(model.nodes)[p.node] for p in model.named_points}
    acc = MeasuredFRF(r.frequencies, r.accelerance[:, :, 0], r.outputs, r.inputs[0], "accelerance")
    modes = study.modes
    write_uff(
        path,
        pts,
        r.outputs,
        modes.frequencies,
        np.asarray(study.modes.shapes)[list(study.output_dofs)],
        acc,
    )
    return path
