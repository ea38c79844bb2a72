"""Test correlation and model updating of a :class:`~crankfe.api.study.Study`
(``crankfe correlate``, ``crankfe update``; paper Table 1), each returning its result."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from crankfe.core.dynamics.modal import ModalSettings

from .analyses import input_error
from .results import CorrelationResults, PairTable, ResultInfo, UpdateResults

if TYPE_CHECKING:
    from collections.abc import Callable

    from _typeshed import DataclassInstance

    from crankfe.io.case import Case
    from crankfe.io.testdata import TestData
    from crankfe.io.update_case import Parameter
    from crankfe.studies.correlate_run import CorrelationResult
    from crankfe.studies.update import UpdateResult

    from .study import Study

__all__ = ["correlate", "read_test", "update"]


def read_test(study: Study, path: Path, *, with_model: bool = True) -> TestData | None:
    """The test data at ``path`` (UFF needs the model's named points: None until the
    model is built, when ``with_model`` is False)."""
    from crankfe.io.testdata import read_test as _read

    if not with_model and path.suffix.lower() in (".uff", ".unv"):
        return None
    model = study.model if with_model else None
    pts = (
        {}
        if model is None
        else {p.name: np.asarray(model.nodes)[p.node] for p in model.named_points}
    )
    return _read(path, pts)


def correlate(study: Study, test: Path) -> CorrelationResults:
    """Test/analysis correlation (``crankfe correlate``, paper Table 1)."""
    from crankfe.studies.correlate_run import run_correlation
    from crankfe.studies.inputs import InputError

    data = read_test(study, test)
    assert data is not None  # with the model built, every format reads
    n = max(study.case.modal.n_modes or 10, 2 * max(data.n_modes, 10))
    modes = study.modes(ModalSettings(n, None, study.case.modal.rigid_tol))
    try:
        res = run_correlation(study.model, modes, data, str(test))
    except InputError as exc:
        raise input_error(study.case, exc) from None
    case = study.case
    pairs = PairTable.of(res.pairs)
    test_f = np.asarray(res.test.frequencies, dtype=float)
    info = ResultInfo.of_case("correlation", case, f"correlation with {test.name}")
    writer = _study_writer(
        "correlation",
        info,
        {"notes": list(res.notes) or [""], "markdown": res.table_markdown},
        {"pairs": pairs},
        {
            "frequencies/sim": np.asarray(modes.frequencies),
            "frequencies/test": test_f,
            **({} if res.mac is None else {"mac": res.mac}),
        },
    )
    return CorrelationResults(
        info,
        pairs,
        res.mac,
        np.asarray(modes.frequencies),
        test_f,
        res.notes,
        res.table_markdown,
        _writer=writer,
        origin=res,
        _export=lambda out: _study_export(out, f"{case.name}_correlation", writer, res),
    )


def _study_writer(
    kind: str,
    info: ResultInfo,
    attrs: dict[str, object],
    tables: dict[str, DataclassInstance],
    arrays: dict[str, np.ndarray],
) -> Callable[[Path], None]:
    """Writes a correlation or update file of these tables and arrays at a path."""
    from crankfe.io.results_correlation import StudyFile, write_study_file

    content = StudyFile(kind, info.case_name, info.case_title, info.analysis, attrs, tables, arrays)
    return lambda path: write_study_file(path, content)


def update(
    study: Study, test: Path, params: list[str], max_evals: int, log: Callable[[str], None] | None
) -> UpdateResults:
    """Model updating to the test frequencies (``crankfe update``)."""
    from crankfe.io.errors import CaseError
    from crankfe.io.update_case import check_params, frequencies
    from crankfe.studies.update import optimiser_steps, run_update
    from crankfe.studies.update_report import report

    case = study.case
    data = read_test(study, test, with_model=False) or read_test(study, test)
    assert data is not None  # with the model built, every format reads
    checked = check_params(case, params)
    try:
        optimiser_steps(max_evals, len(checked))
    except ValueError as exc:
        raise CaseError(str(case.path), 0, "--max-evals", f"{max_evals}: {exc}") from None
    res = run_update(
        frequencies(case, checked, 2 * data.n_modes), checked, data, max_evals=max_evals, log=log
    )
    return _update_result(case, test, checked, res, report(case.name, res))


def _update_result(
    case: Case, test: Path, checked: tuple[Parameter, ...], res: UpdateResult, text: str
) -> UpdateResults:
    """The result object of an update, with its writer and exporter."""
    from crankfe.io.results_correlation import KeyValues

    keys = tuple(p.key for p in checked)
    before, after = PairTable.of(res.before), PairTable.of(res.after)
    info = ResultInfo.of_case("update", case, f"update of {', '.join(keys)} to {test.name}")
    p0 = np.array([p.p0 for p in checked])

    writer = _study_writer(
        "update",
        info,
        {"report": text, "n_evaluations": res.n_evaluations},
        {
            "parameters": KeyValues(keys, p0, np.asarray(res.values)),
            "before": before,
            "after": after,
        },
        {"singular_values": np.asarray(res.singular_values)},
    )
    return UpdateResults(
        info,
        keys,
        p0,
        np.asarray(res.values),
        before,
        after,
        np.asarray(res.singular_values),
        res.n_evaluations,
        text,
        _writer=writer,
        origin=(checked, res),
        _export=lambda out: _update_export(out, case, writer, checked, res.values, text),
    )


def _study_export(
    out: Path, stem: str, writer: Callable[[Path], None], res: CorrelationResult
) -> list[Path]:
    """``<stem>.h5`` and the correlation's Markdown and CSV tables (no figures)."""
    from crankfe.io.results import staged
    from crankfe.io.results_correlation import write_correlation_tables

    h5 = out / f"{stem}.h5"
    with staged([h5]) as (tmp,):
        writer(tmp)
    name = stem.removesuffix("_correlation")
    return [h5, *write_correlation_tables(out, name, res.table_markdown, res.pairs)]


def _update_export(
    out: Path,
    case: Case,
    writer: Callable[[Path], None],
    params: tuple[Parameter, ...],
    values: np.ndarray,
    text: str,
) -> list[Path]:
    """``<case>_update.h5``, the updated case file and the before/after report."""
    from crankfe.io.results import staged
    from crankfe.io.update_case import write_update

    h5 = out / f"{case.name}_update.h5"
    with staged([h5]) as (tmp,):
        writer(tmp)
    return [h5, *write_update(out, case, params, values, text)]
