"""A command's summary for CI (issue 21): key results and requirements as JSON-ready
data (:func:`summary`), as Markdown (:func:`markdown`, GitHub's step summary) and as
JUnit XML (:func:`junit`, one test case per requirement).  The JSON schema,
``crankfe-summary/1``, is documented in docs/ci.md.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from crankfe.core.requirements import RequirementsReport, Verdict

from .check import CaseSummary
from .results import FiringResults, ModelResult, Result, RunupResults, SweepResults

__all__ = ["SCHEMA", "junit", "key_results", "markdown", "summary", "verdict_dict"]

SCHEMA = "crankfe-summary/1"


def _num(x: float) -> float | None:
    """A float for JSON (NaN and infinities, which JSON lacks, as null)."""
    return float(x) if math.isfinite(x) else None


def verdict_dict(v: Verdict) -> dict[str, Any]:
    """One requirement's verdict as JSON data."""
    return {"name": v.name, "quantity": v.kind, "value": _num(v.value), "limit": v.limit,
            "sense": v.sense, "unit": v.unit, "margin_pct": _num(v.margin_pct),
            "where": v.where, "passed": v.passed}  # fmt: skip


def _firing(r: FiringResults) -> dict[str, Any]:
    from crankfe.core.dynamics.quantities import UNITS

    t = r.table
    rms = {lc: dict(zip(t.journals, map(float, row))) for lc, row in zip(t.load_cases, t.values())}
    return {
        "quantity": t.quantity,
        "unit": UNITS[t.quantity],
        "rms": rms,
        "highest_load_case": t.highest_load_case(),
        "highest_journal": t.highest_journal(),
    }


def _runup(r: RunupResults) -> dict[str, Any]:
    j, rpm, rms = r.peak()
    crit = [{"rpm": c.rpm, "order": c.order, "mode": c.mode, "frequency_hz": c.frequency,
             "family": c.family} for c in r.runup.critical]  # fmt: skip
    return {"quantity": r.runup.quantity, "peak": {"journal": j, "rpm": rpm, "rms": rms},
            "critical_speeds": crit}  # fmt: skip


def _sweep(r: SweepResults) -> dict[str, Any]:
    rows = [
        {
            "rank": row.rank,
            "variant": row.variant.name,
            "rms": _num(row.variant.rms),
            "change_pct": row.change_pct,
            "status": row.status,
            "failed_requirements": list(row.variant.failed_requirements),
        }
        for row in r.ranking()
    ]
    best = r.sweep.best
    return {"quantity": r.sweep.quantity, "unit": r.sweep.unit, "target": r.sweep.target,
            "best": None if best is None else best.name, "ranking": rows}  # fmt: skip


def key_results(subject: Result | CaseSummary) -> dict[str, Any]:
    """The numbers a reader of a CI log looks for first, by the subject's type."""
    if isinstance(subject, CaseSummary):
        return {"mass_kg": subject.mass_properties.mass, "n_dof": subject.n_dof,
                "static_unbalance_kg_m": subject.static_unbalance,
                "couple_unbalance_kg_m2": subject.couple_unbalance}  # fmt: skip
    if isinstance(subject, SweepResults):
        return _sweep(subject)
    out: dict[str, Any] = {}
    if isinstance(subject, ModelResult):
        f = subject.frequencies
        first = subject.modes.first_crank_mode()  # the crank's: block modes left out
        out |= {
            "mass_kg": subject.summary.mass,
            "first_mode_hz": first[1] if first is not None else None,
            "frequencies_hz": [float(x) for x in f],
            "families": list(subject.families),
        }
    if isinstance(subject, FiringResults):
        out |= _firing(subject)
    if isinstance(subject, RunupResults):
        out |= _runup(subject)
    return out


def summary(
    command: str, case: str, subject: Result | CaseSummary,
    report: RequirementsReport | None, files: Sequence[Path], exit_code: int,
) -> dict[str, Any]:  # fmt: skip
    """The ``crankfe-summary/1`` document of one command on one case."""
    from crankfe.version import __version__

    kind = "check" if isinstance(subject, CaseSummary) else subject.kind
    rep = report or RequirementsReport()
    reqs = [verdict_dict(v) for v in rep.verdicts]
    skipped, passed = list(rep.skipped), rep.passed
    if isinstance(subject, SweepResults):
        reqs, skipped, passed = _sweep_requirements(subject)
    return {
        "schema": SCHEMA,
        "crankfe_version": __version__,
        "command": command,
        "case": case,
        "kind": kind,
        "exit_code": exit_code,
        "passed": passed,
        "results": key_results(subject),
        "requirements": reqs,
        "skipped_requirements": skipped,
        "files": [str(p) for p in files],
    }


def _sweep_requirements(r: SweepResults) -> tuple[list[dict[str, Any]], list[str], bool]:
    """A sweep's verdicts, one per variant and requirement (each with its ``variant``),
    the requirements of the variants that failed ("variant: requirement", not judged),
    and whether a variant is acceptable (meets every requirement; True without any)."""
    reqs = [verdict_dict(v) | {"variant": row.name} for row in r.sweep.rows for v in row.verdicts]
    skipped = [f"{row.name}: {n}" for row in r.sweep.rows if not row.ok
               for n in r.sweep.requirements]  # fmt: skip
    return reqs, skipped, not r.sweep.requirements or r.sweep.best is not None


def _cell(x: float | None, unit: str = "") -> str:
    return "-" if x is None else f"{x:.6g}" + (f" {unit}" if unit else "")


def _label(r: dict[str, Any]) -> str:
    """A verdict's name; a sweep's prefixed with its variant ("s1: first mode")."""
    return f"{r['variant']}: {r['name']}" if "variant" in r else str(r["name"])


def markdown(doc: dict[str, Any]) -> str:
    """The summary as Markdown: a heading with the outcome and the requirements table."""
    reqs = doc["requirements"]
    n_fail = sum(not r["passed"] for r in reqs)
    outcome = "passed" if not n_fail else f"FAILED ({n_fail} of {len(reqs)} requirements)"
    if doc["kind"] == "sweep" and reqs:  # a design search passes when a variant does
        outcome = ("passed: a variant meets every requirement" if doc["passed"]
                   else "FAILED: no variant meets every requirement")  # fmt: skip
    lines = [f"### crankfe {doc['command']} {doc['case']}: {outcome}", ""]
    if reqs:
        lines += ["| requirement | value | limit | margin % | at | result |",
                  "|---|---:|---:|---:|---|---|"]  # fmt: skip
        for r in reqs:
            sign = "≥" if r["sense"] == "min" else "≤"
            lines.append(f"| {_label(r)} | {_cell(r['value'], r['unit'])} | {sign} "
                         f"{_cell(r['limit'], r['unit'])} | {_cell(r['margin_pct'])} | "
                         f"{r['where']} | {'pass' if r['passed'] else '**FAIL**'} |")  # fmt: skip
    else:
        lines.append("No requirement judged by this command.")
    if doc["skipped_requirements"]:
        lines += ["", "Not judged here: " + ", ".join(doc["skipped_requirements"]) + "."]
    return "\n".join(lines) + "\n"


def junit(doc: dict[str, Any]) -> str:
    """The summary as JUnit XML: one test suite, one test case per judged requirement
    (a failed one with a ``<failure>``), the others ``<skipped>``."""
    import xml.etree.ElementTree as ET

    reqs = doc["requirements"]
    name = f"crankfe {doc['command']} {doc['case']}"
    suites = ET.Element("testsuites", name="crankfe")
    suite = ET.SubElement(suites, "testsuite", name=name,
                          tests=str(len(reqs) + len(doc["skipped_requirements"])),
                          failures=str(sum(not r["passed"] for r in reqs)), errors="0",
                          skipped=str(len(doc["skipped_requirements"])))  # fmt: skip
    for r in reqs:
        classname = f"crankfe.{doc['case']}" + (f".{r['variant']}" if "variant" in r else "")
        case = ET.SubElement(suite, "testcase", classname=classname, name=_label(r))
        text = (f"{r['quantity']} = {_cell(r['value'], r['unit'])}, limit "
                f"{'≥' if r['sense'] == 'min' else '≤'} {_cell(r['limit'], r['unit'])}"
                + (f" at {r['where']}" if r["where"] else ""))  # fmt: skip
        if not r["passed"]:
            ET.SubElement(case, "failure", message=text, type="requirement").text = text
        else:
            ET.SubElement(case, "system-out").text = text
    for skipped in doc["skipped_requirements"]:
        case = ET.SubElement(suite, "testcase", classname=f"crankfe.{doc['case']}", name=skipped)
        ET.SubElement(case, "skipped", message=f"not judged by crankfe {doc['command']}")
    ET.indent(suites)
    return '<?xml version="1.0" encoding="utf-8"?>\n' + ET.tostring(suites, "unicode") + "\n"
