"""What every analysis command does last (issue 21): the CI summaries (``--junit``,
``--json``, ``GITHUB_STEP_SUMMARY``), the printed tables and requirements, and exit 3
when a requirement failed.  The files come before the printing, so that a reader that
closes the pipe early (``| head -1``) changes neither the files nor the exit code.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import typer

from ._app import EXIT_REQUIREMENT, console, written
from .grid import Grid, emit

if TYPE_CHECKING:
    from crankfe.api.check import CaseSummary
    from crankfe.api.results import Result
    from crankfe.core.dynamics.records import SweepResult
    from crankfe.core.requirements import RequirementsReport

__all__ = [
    "CI",
    "ci_options",
    "file_problem",
    "finish",
    "print_requirements",
    "print_sweep_requirements",
    "step_summary",
]


@dataclass(frozen=True)
class CI:
    """Where the CI summaries go: a JUnit file, a JSON file or ``-`` (stdout)."""

    junit: Path | None = None
    json: str | None = None


def file_problem(path: Path) -> str | None:
    """Why ``path`` cannot be written as an output file (None: it can)."""
    parent = path.parent if str(path.parent) else Path(".")
    if path.is_dir():
        return "is a directory: give a file name"
    existing = next((p for p in (parent, *parent.parents) if p.exists()), Path("."))
    if not existing.is_dir():
        return f"{existing} is not a directory"
    if not os.access(existing, os.W_OK):
        return f"cannot write into {existing}"
    return None


def ci_options(junit: Path | None, json: str | None) -> CI:
    """The CI options, checked before any work: a path that cannot be written exits 2
    with one line."""
    from ._app import EXIT_INPUT, fail

    for opt, value in (("--junit", junit), ("--json", json)):
        if value is not None and str(value) != "-":
            problem = file_problem(Path(value))
            if problem is not None:
                fail(f"{value}:0: {opt}: {problem}", EXIT_INPUT)
    return CI(junit, json)


def print_requirements(report: RequirementsReport) -> None:
    """The requirements table: value, limit, margin [% of the limit], where, pass/FAIL."""
    grid = Grid("requirements", ("requirement", "value", "limit", "margin %", "at", "result"),
                left=frozenset({"requirement", "at", "result"}))  # fmt: skip
    for v in report.verdicts:
        unit = f" {v.unit}" if v.unit else ""
        grid.add(v.name, f"{v.value:.6g}{unit}", f"{'≥' if v.sense == 'min' else '≤'} "
                 f"{v.limit:.6g}{unit}", f"{v.margin_pct:+.1f}", v.where,
                 "pass" if v.passed else "FAIL")  # fmt: skip
    if report.verdicts:
        emit(grid)
    con = console()
    if report.skipped:
        con.print(f"not judged by this command: {', '.join(report.skipped)}")
    n = len(report.failed)
    con.print(f"requirements: {len(report.verdicts) - n} passed, {n} failed")


def print_sweep_requirements(result: SweepResult) -> None:
    """Every variant's requirements (one row per variant and requirement) and how many
    variants meet them all; nothing when the sweep has none."""
    if not result.requirements:
        return
    grid = Grid("requirements per variant", ("variant", "requirement", "value", "limit",
                "margin %", "at", "result"),
                left=frozenset({"variant", "requirement", "at", "result"}))  # fmt: skip
    for r in result.rows:
        if not r.ok:
            for name in result.requirements:
                grid.add(r.name, name, "-", "-", "-", "", "not judged: the variant failed")
        for v in r.verdicts:
            unit = f" {v.unit}" if v.unit else ""
            grid.add(r.name, v.name, f"{v.value:.6g}{unit}", f"{'≥' if v.sense == 'min' else '≤'}"
                     f" {v.limit:.6g}{unit}", f"{v.margin_pct:+.1f}", v.where,
                     "pass" if v.passed else "FAIL")  # fmt: skip
    emit(grid)
    n = sum(not r.failed_requirements for r in result.rows if r.ok)
    console().print(f"requirements: {n} of {len(result.rows)} variants meet every requirement")


def _write(path: Path, text: str) -> Path:
    from crankfe.core.runtime.atomic import write_text

    return write_text(path, text)


def _ci_files(doc: dict[str, Any], ci: CI, step: str) -> list[Path]:
    """The JUnit and JSON files asked for, and the Markdown appended to GitHub's step
    summary when ``step`` (``GITHUB_STEP_SUMMARY``) names a file."""
    import json

    from crankfe.api.summary import junit, markdown

    out = []
    if ci.junit is not None:
        out.append(_write(ci.junit, junit(doc)))
    if ci.json not in (None, "-"):
        out.append(_write(Path(ci.json), json.dumps(doc, indent=2, ensure_ascii=False) + "\n"))
    step_summary(markdown(doc), step)
    return out


def step_summary(text: str, step: str | None = None) -> None:
    """Append ``text`` (Markdown) to GitHub's step summary, the file
    ``GITHUB_STEP_SUMMARY`` names (``step``, default from the environment), if any."""
    step = os.environ.get("GITHUB_STEP_SUMMARY", "") if step is None else step
    if step:
        with open(step, "a", encoding="utf-8") as f:
            f.write(text + "\n")


def finish(
    command: str, case: str, subject: Result | CaseSummary, report: RequirementsReport | None,
    files: list[Path], ci: CI, show: Callable[[], None], code: int | None = None,
) -> None:  # fmt: skip
    """Write the CI summaries, then print (``show``, the requirements, the files) or the
    JSON on stdout; exit 3 when a requirement failed (``code``: the command's own exit
    code instead, a sweep's).  Without requirements or CI options nothing more is
    imported (``check`` stays fast)."""
    from .interrupt import set_outcome

    if code is None:
        code = EXIT_REQUIREMENT if report is not None and not report.passed else 0
    set_outcome(code)
    step = os.environ.get("GITHUB_STEP_SUMMARY", "")
    doc: dict[str, Any] = {}
    if ci.junit is not None or ci.json is not None or step:
        from crankfe.api.summary import summary

        doc = summary(command, case, subject, report, files, code)
        files = files + _ci_files(doc, ci, step)
        doc["files"] = [str(p) for p in files]
    if ci.json == "-":
        import json

        typer.echo(json.dumps(doc, indent=2, ensure_ascii=False))
    else:
        show()
        if report is not None:
            print_requirements(report)
        if files:
            written(files)
    if code:
        raise typer.Exit(code)
