"""Reading each kind of result file back as its result type (:func:`crankfe.open`)."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import h5py
import numpy as np

from crankfe.io.errors import ResultFileError
from crankfe.io.results import ResultSummary, read_kind, read_modal, read_summary
from crankfe.io.results_correlation import read_columns, read_group_attrs

from .results import (
    CorrelationResults,
    FiringData,
    FiringResults,
    FRFResults,
    ModalResults,
    OptimizeResults,
    PairTable,
    Result,
    ResultInfo,
    RunResults,
    RunupResults,
    SweepResults,
    UpdateResults,
)

__all__ = ["READERS", "open_result"]


def _info(path: Path, kind: str) -> tuple[ResultInfo, ResultSummary]:
    summary = read_summary(path)
    return ResultInfo.of_file(path, summary, kind), summary


def _modal(path: Path) -> ModalResults:
    info, summary = _info(path, "modal")
    return ModalResults(info, summary, read_modal(path))


def _frf(path: Path) -> FRFResults:
    from crankfe.io.results_frf import read_frf

    info, summary = _info(path, "frf")
    return FRFResults(info, summary, read_modal(path), read_frf(path))


def _firing_data(path: Path) -> FiringData:
    from crankfe.io.results_firing import read_firing

    stored = read_firing(path)
    return FiringData(stored.table, stored.responses, stored.loads)


def _firing(path: Path) -> FiringResults:
    info, summary = _info(path, "firing")
    return FiringResults(info, summary, read_modal(path), _firing_data(path))


def _run(path: Path) -> RunResults:
    from crankfe.io.results_frf import read_frf

    info, summary = _info(path, "run")
    with h5py.File(path, "r") as f:
        has_frf = "frf" in f
    frf = read_frf(path) if has_frf else None
    return RunResults(info, summary, read_modal(path), _firing_data(path), frf)


def _runup(path: Path) -> RunupResults:
    from crankfe.io.results_runup import read_runup

    info, summary = _info(path, "runup")
    return RunupResults(info, summary, read_modal(path), read_runup(path))


def _sweep(path: Path) -> SweepResults:
    import json

    from crankfe.core.dynamics.records import SweepResult, VariantResult
    from crankfe.io.results_firing import read_sweep

    attrs, rows = read_sweep(path)
    text = {k: str(v) for k, v in attrs.items()}
    result = SweepResult(
        text.get("plan_name", path.stem),
        text.get("target", "?"),
        text.get("load_case", "?"),
        text.get("quantity", "RMS"),
        text.get("rms_units", text.get("unit", "?")),
        tuple(VariantResult(**r) for r in rows),
        text.get("excitation", ""),
        tuple(json.loads(text.get("requirements", "[]"))),
    )
    info = ResultInfo(
        "sweep",
        result.plan_name,
        result.plan_name,
        f"counterweight sweep of {text.get('base_case', '?')}",
        text.get("crankfe_version", ""),
        "",
        path,
    )
    return SweepResults(info, result)


def _optimize(path: Path) -> OptimizeResults:
    from crankfe.io.results_optimize import read_optimize

    from .optimize import reopened_export

    run, rows, attrs = read_optimize(path)
    analysis = f"counterweight optimisation of {attrs.get('base_case', '?')}"
    version, created = attrs.get("crankfe_version", ""), attrs.get("created_utc", "")
    name = run.problem.name
    info = ResultInfo("optimize", name, name, analysis, version, created, path)
    status = attrs.get("status", "done")
    return OptimizeResults(info, run, rows, status,
                           _export=lambda o: reopened_export(run, rows, path, Path(o)))  # fmt: skip


def _study_info(path: Path, kind: str) -> tuple[ResultInfo, dict[str, object]]:
    a = read_group_attrs(path)
    info = ResultInfo(
        kind,
        str(a["case_name"]),
        str(a["case_title"]),
        str(a["analysis"]),
        str(a["crankfe_version"]),
        str(a["created_utc"]),
        path,
    )
    return info, a


def _correlation(path: Path) -> CorrelationResults:
    info, a = _study_info(path, "correlation")
    with h5py.File(path, "r") as f:
        pairs = read_columns(f["pairs"], PairTable)
        mac = f["mac"][()] if "mac" in f else None
        sim, test = f["frequencies/sim"][()], f["frequencies/test"][()]
    notes = a.get("notes", ())
    return CorrelationResults(
        info,
        pairs,
        mac,
        sim,
        test,
        tuple(notes) if isinstance(notes, tuple) else (str(notes),),
        str(a["markdown"]),
    )


def _update(path: Path) -> UpdateResults:
    info, a = _study_info(path, "update")
    with h5py.File(path, "r") as f:
        p = f["parameters"]
        keys = tuple(k.decode() if isinstance(k, bytes) else str(k) for k in p["key"][()])
        initial, values = p["initial"][()], p["value"][()]
        before = read_columns(f["before"], PairTable)
        after = read_columns(f["after"], PairTable)
        sv = f["singular_values"][()]
    return UpdateResults(
        info,
        keys,
        np.asarray(initial),
        np.asarray(values),
        before,
        after,
        sv,
        int(str(a["n_evaluations"])),
        str(a["report"]),
    )


READERS: dict[str, Callable[[Path], Result]] = {
    "modal": _modal,
    "frf": _frf,
    "firing": _firing,
    "run": _run,
    "runup": _runup,
    "sweep": _sweep,
    "correlation": _correlation,
    "update": _update,
    "optimize": _optimize,
}


def open_result(path: str | Path) -> Result:
    """The result saved at ``path``, as its own type (``crankfe.open``), read from the
    file's ``kind`` and ``schema_version`` (:class:`ResultFileError`: not a result file,
    one of a schema this version does not read, or a damaged one)."""
    from dataclasses import replace

    from crankfe.io.results_requirements import read_requirements

    p = Path(path)
    kind = read_kind(p)
    try:
        result = READERS[kind](p)
        report = read_requirements(p)
        return result if report is None else replace(result, requirements=report)
    except (KeyError, OSError, ValueError) as exc:
        raise ResultFileError(p, f"a damaged {kind} result file ({exc})") from None
