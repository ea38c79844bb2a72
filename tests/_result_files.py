"""One result file of every kind, each written by its own command on a bundled case, made
once per test session and shared by the tests that read files back (tests/test_api.py,
tests/test_units_attrs.py).  The run-up and the sweep are shortened (3 speeds, one
variant); the update makes two evaluations: the files' contents are what is checked, not
their physics."""

from __future__ import annotations

import fcntl
import json
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CASES = ROOT / "cases"

SWEEP = """name: units
base_case: {base}
target: J2
load_case: LC3
steps:
  - name: step1
    change: [{{webs: [1, 4, 5, 8], mass: 80 g, centroid_radius: 60 mm}}]
"""
#: the file each command writes, by the kind of result it holds
NAMES = {"modal": "i4_reference.h5", "frf": "i4_reference_frf.h5",
         "firing": "i4_installed_firing.h5", "run": "i4_installed.h5",
         "runup": "runup_runup.h5", "correlation": "i4_reference_correlation.h5",
         "update": "i4_reference_update.h5", "sweep": "cw.h5"}  # fmt: skip


def short_runup(folder: Path) -> Path:
    """The bundled run-up at 1000…6000 rpm by 2500 and orders to 2."""
    text = (CASES / "i4_runup.yaml").read_text(encoding="utf-8")
    for old, new in (("rpm: {from: 800 rpm, to: 6500 rpm, step: 25 rpm}",
                      "rpm: {from: 1000 rpm, to: 6000 rpm, step: 2500 rpm}"),
                     ("max_order: 12 ", "max_order: 2 "),
                     ("pressure_file: i4_pressure_trace.csv",
                      f"pressure_file: {CASES / 'i4_pressure_trace.csv'}")):  # fmt: skip
        assert old in text, old
        text = text.replace(old, new)
    path = folder / "runup.yaml"
    path.write_text(text, encoding="utf-8")
    return path


def commands(folder: Path) -> dict[str, list[str]]:
    """The command line that writes each kind into ``folder``."""
    ref, inst = str(CASES / "i4_reference.yaml"), str(CASES / "i4_installed.yaml")
    test = str(CASES / "paper_table1.yaml")
    sweep = folder / "cw.yaml"
    sweep.write_text(SWEEP.format(base=inst), encoding="utf-8")
    return {
        "modal": ["modal", ref], "frf": ["frf", ref, "--no-plots"],
        "firing": ["firing", inst, "--no-plots"], "run": ["run", inst, "--no-plots"],
        "runup": ["runup", str(short_runup(folder)), "--no-plots"],
        "correlation": ["correlate", ref, "--test", test, "--no-plots"],
        "update": ["update", ref, "--test", test, "-p",
                   "lumped_masses.flywheel.mass=0.5x:2x", "--max-evals", "2"],
        "sweep": ["sweep", str(sweep), "--no-plots"],
    }  # fmt: skip


def write_all(folder: Path) -> dict[str, Path]:
    """Every kind's file in ``folder``, written once: the first caller (of any xdist
    worker) writes them under a lock and leaves ``done.json``; later callers read it."""
    from typer.testing import CliRunner

    from crankfe import cli

    folder.mkdir(parents=True, exist_ok=True)
    with open(folder / "lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        done = folder / "done.json"
        if not done.exists():
            runner = CliRunner()
            for kind, args in commands(folder).items():
                res = runner.invoke(cli.app, [*args, "--out", str(folder)])
                assert res.exit_code == 0, (kind, res.output)
            done.write_text(json.dumps(NAMES), encoding="utf-8")
    return {k: folder / v for k, v in json.loads(done.read_text(encoding="utf-8")).items()}
