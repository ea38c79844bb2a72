"""The case sections loaded on demand (crankfe.io.schema.sections): a modal case without
load cases or requirements never imports their schema, and a case that has them still
takes a boolean where docs/case-format.md says the key is true/false
(``load_cases.runup.gyroscopic``) and refuses one where it is not.  Each check runs in a
fresh interpreter, where nothing else has imported those modules yet."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def _run(code: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          cwd=ROOT, check=False)  # fmt: skip


def test_modal_case_does_not_import_the_load_case_schema() -> None:
    """Loading cases/i4_reference.yaml (no load_cases, no requirements) leaves
    crankfe.io.schema_loads and crankfe.io.schema_requirements unimported."""
    out = _run("import sys; from crankfe.io.case import load_case; "
               "load_case('cases/i4_reference.yaml'); "
               "print(sorted(m for m in ('crankfe.io.schema_loads', "
               "'crankfe.io.schema_requirements') if m in sys.modules))")  # fmt: skip
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "[]"


def test_boolean_key_of_a_lazy_section(tmp_path: Path) -> None:
    """``gyroscopic: true`` under load_cases.runup reads as True; ``load_case: yes`` next
    to it is the one-line boolean error at its key path and line."""
    text = (ROOT / "cases" / "i4_runup.yaml").read_text()
    good = tmp_path / "gyro.yaml"
    good.write_text(
        text.replace("    load_case: LC3\n", "    load_case: LC3\n    gyroscopic: true\n")
    )
    (tmp_path / "i4_pressure_trace.csv").write_text(
        (ROOT / "cases" / "i4_pressure_trace.csv").read_text()
    )
    out = _run(f"from crankfe.io.case import load_case; "
               f"print(load_case({str(good)!r}).load_cases.runup.gyroscopic)")  # fmt: skip
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "True"
    bad = tmp_path / "bad.yaml"
    bad.write_text(good.read_text().replace("    load_case: LC3\n", "    load_case: yes\n"))
    line = bad.read_text().splitlines().index("    load_case: yes") + 1
    out = _run(f"from crankfe.io.case import load_case; load_case({str(bad)!r})")
    assert out.returncode != 0
    assert (
        f"bad.yaml:{line}: load_cases.runup.load_case: expected a number or text, got true"
        in out.stderr
    )
