"""Golden numbers: every number README.md and docs/*.md quote for a bundled case, held to
what crankfe computes now.

These are regression tests, not physics.  The golden values below were produced by crankfe
itself (the command line, in this process, on the files in ``cases/``); they say that the
code has not moved, not that it is right.  Whether it is right is the business of the
physics tests (closed forms, Miles, Parseval, …) and of the solid-FE validation
(``validation/``, ``tests/test_validation_solid.py``), and this folder is kept apart from
them: ``pytest -m "not golden"`` leaves it out, ``pytest -n 0 tests/golden`` runs it alone.

One place lists every quoted number: ``QUOTES`` (where a document prints it: file, a
pattern that must match exactly once, which computed quantity it is) and ``GOLDEN`` (the
computed quantities, per run, at full precision).  Two checks per run:

* the code against ``GOLDEN``: floats to a relative 0.05 %, strings (journals, engine
  orders, speeds on the run-up's grid, counts) exactly;
* every document against the code: the printed number is the computed value rounded to the
  printed precision (``206.3`` holds 206.25 … 206.35; ``13 197`` holds 13 196.5 … 13 197.5).
  So a test fails when the README's numbers and the code's disagree.

``test_every_quote_is_where_it_was`` needs no computation: each pattern still matches once,
and prints the golden value, so an edit of the text that drops or changes a quote fails.
The quotes crankfe cannot compute as the case stands (figures of earlier code, timings, a
comparison that needs the direct method) are listed in ``NOT_ASSERTED`` with the reason, and
are checked to be still where they were.

When a change of the code moves a number on purpose: run
``pytest -n 0 tests/golden -k <run>``; each failure names the quantity, the golden value and
the new one.  Put the new value into ``GOLDEN`` (full precision, as the failure prints it)
and, in the same commit, the rounded one into the README or docs where ``QUOTES`` says they
print it; then the tests pass again.  A new quote in a document gets its ``QUOTES`` entry
(and a ``GOLDEN`` value, and the code that computes it in ``_RUNS``) in the same commit.

Cost: nine command-line runs of the bundled cases, as they are (the run-ups at their full
229 speeds × 24 orders, the band at its 1 Hz grid): ~8 s of CPU added to the suite, whose
session cache of condensed parts (tests/conftest.py) they share; ~13 s when this folder runs
alone and condenses its webs itself (the fan webs of i4_fan are half of it).
"""

from __future__ import annotations

import csv
import math
import re
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import h5py
import numpy as np
import pytest
from typer.testing import CliRunner

from crankfe import cli

pytestmark = pytest.mark.golden

ROOT = Path(__file__).resolve().parents[2]
CASES = ROOT / "cases"
runner = CliRunner()

# ---------------------------------------------------------------------------------------
# The golden values: what crankfe computed on the bundled cases, per run, in SI units
# (Hz, m, m/s², N, rpm; shares and ratios as fractions).  str values are compared exactly.
# ---------------------------------------------------------------------------------------

GOLDEN: dict[str, dict[str, float | str]] = {
    "i4_reference": {  # crankfe modal cases/i4_reference.yaml
        "mode 1 frequency": 206.295112,
        "mode 1 family": "in-plane",
    },
    "i4_fan": {  # crankfe modal cases/i4_fan.yaml
        "mode 1 frequency": 197.190630,
        "mode 1 family": "in-plane",
    },
    "correlation": {  # crankfe correlate cases/i4_reference.yaml --test cases/paper_table1.yaml
        "error max": -5.275097,  # % = 100 (crankfe − test) / test; the least negative
        "error min": -46.546868,
        "error max, test modes 1-6": -34.925061,
        "error min, test modes 1-6": -46.546868,
    },
    "i4_installed": {  # crankfe firing cases/i4_installed.yaml
        # the README's table: relative acceleration RMS, radial [m/s²]
        "LC1 J1 relative acceleration": 12686.9269,
        "LC1 J2 relative acceleration": 13194.4522,
        "LC1 J3 relative acceleration": 3356.31445,
        "LC1 J4 relative acceleration": 2546.06171,
        "LC1 J5 relative acceleration": 6341.03307,
        "LC2 J1 relative acceleration": 12342.1178,
        "LC2 J2 relative acceleration": 5701.68211,
        "LC2 J3 relative acceleration": 6031.94512,
        "LC2 J4 relative acceleration": 10966.2652,
        "LC2 J5 relative acceleration": 14124.2627,
        "LC3 J1 relative acceleration": 17699.8866,
        "LC3 J2 relative acceleration": 14374.086,
        "LC3 J3 relative acceleration": 6903.35402,
        "LC3 J4 relative acceleration": 11257.9484,
        "LC3 J5 relative acceleration": 15482.3609,
        "LC3 most loaded journal": "J1",
        "LC1 most loaded journal": "J2",
        "LC3 J5 below J1": 0.125284743,  # 1 − J5/J1, relative acceleration
        "LC3 J2 below J1": 0.187899545,
        "gas force": 34852.8289,  # [N]
        "LC2 displacement first two": "J5 then J4",  # absolute, radial
        "LC3 displacement first two": "J5 then J4",
        "LC2 bearing force first two": "J5 then J4",
        "LC3 bearing force first two": "J5 then J4",
        "LC3 J5 bearing force": 263534.756,  # [N], radial RMS
        "LC3 J4 bearing force": 220430.509,
        "LC3 J2 bearing force": 88118.4045,
        "LC1 J2 displacement": 8.35597117e-05,  # [m], absolute, radial RMS
        "LC2 J2 displacement": 3.31236260e-03,
        "LC3 J2 displacement": 3.31341639e-03,
        "LC1 J2 acceleration": 10363.1101,  # [m/s²], absolute
        "LC2 J2 relative displacement": 0.000143432781,  # [m]
        "LC2 J2 displacement share below 50 Hz": 0.985737545,  # of the mean square (y + z)
        "LC3 J2 displacement share below 50 Hz": 0.985112090,
        "LC2 J2 relative displacement PSD peak frequency": 577.0,  # on the band's 1 Hz grid
        "mode 9 frequency": 577.289572,
        "mode 9 family": "out-plane",
        "mode 2 frequency": 16.7258254,
        "mode 2 family": "out-plane",
        "highest mode below 2 kHz frequency": 1903.98841,
        "highest mode below 2 kHz family": "in-plane",
        "mount modes": "6",  # below 50 Hz: the block on its mounts
        "lowest mount mode frequency": 16.6168153,
        "highest mount mode frequency": 32.0694119,
    },
    "i4_installed_modes": {  # crankfe modal, i4_installed with analysis.f_max 2100 Hz
        "lowest mode above 2 kHz frequency": 2016.73461,
        "lowest mode above 2 kHz family": "out-plane",
    },
    "i4_installed_band": {  # crankfe firing, i4_installed with the band's f_max changed
        "LC3 most loaded journal, f_max 1800 Hz": "J5",
        "LC3 most loaded journal, f_max 2500 Hz": "J1",
        "LC3 second journal, f_max 2500 Hz": "J2",
    },
    "i4_runup": {  # crankfe runup cases/i4_runup.yaml
        "speeds": "229",
        "orders": "24",
        "peak rms": 196.645135,  # [m/s²], relative acceleration, radial
        "peak journal": "J5",
        "peak rpm": "5650",
        "peak order": "6",
        "peak mode": "9",
        "peak mode frequency": 565.077439,
        "peak mode family": "out-plane",
        "peak critical rpm": 5650.77439,
        "critical speeds": "82",
        "twist order 6 peak": 0.203304969,  # [deg], amplitude of pulley − flywheel
        "twist order 6 peak rpm": "5050",
    },
    "i4_runup_damper": {  # crankfe runup cases/i4_runup_damper.yaml
        "twist order 6 peak": 0.0352220839,  # [deg]
        "twist order 6 peak rpm": "4400",
        "twist order 6 change": -0.826752469,  # against i4_runup's
        "first torsion mode frequency": 419.926536,
        "second torsion mode frequency": 634.289801,
        "peak rms": 97.6560328,  # [m/s²], relative acceleration, radial
        "peak journal": "J1",
        "peak rpm": "6025",
    },
    "v8_crossplane": {  # crankfe runup cases/v8_crossplane.yaml
        "speeds": "229",
        "orders": "24",
        "peak rms": 161.264451,
        "peak journal": "J5",
        "peak rpm": "6175",
        "peak order": "5.5",
        "peak mode": "9",
        "peak mode frequency": 565.489883,
        "peak mode family": "out-plane",
        "peak critical rpm": 6168.98054,
        "critical speeds": "82",
    },
}

# ---------------------------------------------------------------------------------------
# Where the documents quote them.  A pattern is searched in the document with every run of
# white space made one space (so a quote may wrap); it must match exactly once; its one
# group is the printed number or name.  {N} stands for a printed number ("13 197", "−47",
# "8.4e-5").  scale: document units per golden unit (kN: 1e-3, mm: 1e3, %: 100).
# ---------------------------------------------------------------------------------------

N = r"([−-]?\d[\d ]*(?:\.\d+)?(?:e[−+-]?\d+)?)"


@dataclass(frozen=True)
class Quote:
    doc: str
    pattern: str
    run: str
    quantity: str
    scale: float = 1.0

    def regex(self) -> re.Pattern[str]:
        return re.compile(self.pattern.replace("{N}", N))


README, FIRING = "README.md", "docs/firing-and-sweep.md"


def _rms_table_quotes() -> list[Quote]:
    rows = {"LC1": "LC1 vertical", "LC2": "LC2 lateral", "LC3": "LC3 both"}
    return [
        Quote(
            README,
            rf"\| {label} " + r"\| [^|]* " * j + r"\| \**{N}\** \|",
            "i4_installed",
            f"{lc} J{j + 1} relative acceleration",
        )
        for lc, label in rows.items()
        for j in range(5)
    ]


QUOTES: list[Quote] = [
    # README.md
    Quote(
        README,
        r"runs the free-free modal analysis alone \(first mode {N} Hz\)",
        "i4_reference",
        "mode 1 frequency",
    ),
    Quote(README, r"so its first mode is {N} Hz", "i4_reference", "mode 1 frequency"),
    Quote(
        README,
        r"plain arms on 2, 3, 6, 7; free-free \(first mode {N} Hz\)",
        "i4_fan",
        "mode 1 frequency",
    ),
    Quote(README, r"but its errors \({N} … −\d+ %", "correlation", "error max"),
    Quote(README, r"but its errors \(−\d+ … {N} %", "correlation", "error min"),
    Quote(README, r"first six modes {N} … −\d+ %\)", "correlation", "error max, test modes 1-6"),
    Quote(README, r"first six modes −\d+ … {N} %\)", "correlation", "error min, test modes 1-6"),
    *_rms_table_quotes(),
    Quote(
        README,
        r"under it \*\*(J\d)\*\* is the most loaded journal",
        "i4_installed",
        "LC3 most loaded journal",
    ),
    Quote(README, r"\(J5 {N} % lower, J2", "i4_installed", "LC3 J5 below J1", 100),
    Quote(README, r"lower, J2 {N} % lower\)", "i4_installed", "LC3 J2 below J1", 100),
    Quote(
        README,
        r"under the in-plane LC1 alone it is \*\*(J\d)\*\*",
        "i4_installed",
        "LC1 most loaded journal",
    ),
    Quote(
        README,
        r"J1 and J2 by the {N} Hz in-plane mode",
        "i4_installed",
        "highest mode below 2 kHz frequency",
    ),
    Quote(
        README,
        r"the flank of the {N} Hz out-of-plane mode just above 2 kHz",
        "i4_installed_modes",
        "lowest mode above 2 kHz frequency",
    ),
    Quote(
        README,
        r"J5 and J4 by the {N} Hz out-of-plane mode of the flywheel end",
        "i4_installed",
        "mode 9 frequency",
    ),
    Quote(
        README,
        r"with f_max 1800 Hz LC3 puts (J\d) first",
        "i4_installed_band",
        "LC3 most loaded journal, f_max 1800 Hz",
    ),
    Quote(
        README,
        r"with 2500 Hz (J\d) stays first",
        "i4_installed_band",
        "LC3 most loaded journal, f_max 2500 Hz",
    ),
    Quote(
        README,
        r"with 2500 Hz J\d stays first, (J\d) second",
        "i4_installed_band",
        "LC3 second journal, f_max 2500 Hz",
    ),
    *(
        Quote(
            README,
            r"which weight the low modes, rank (J\d then J\d) under LC2 and LC3",
            "i4_installed",
            f"{lc} {q} first two",
        )
        for lc in ("LC2", "LC3")
        for q in ("displacement", "bearing force")
    ),
    Quote(README, r"LC3 \(the {N} Hz mode; LC3 bearing force", "i4_installed", "mode 9 frequency"),
    Quote(README, r"LC3 bearing force {N} kN at J5", "i4_installed", "LC3 J5 bearing force", 1e-3),
    Quote(README, r"kN at J5, {N} kN at J4", "i4_installed", "LC3 J4 bearing force", 1e-3),
    Quote(README, r"kN at J4, {N} kN at J2", "i4_installed", "LC3 J2 bearing force", 1e-3),
    Quote(
        README,
        r"shaken on its {N}–\d+(?:\.\d)? Hz mounts: 9\.5 mm",
        "i4_installed",
        "lowest mount mode frequency",
    ),
    Quote(
        README,
        r"shaken on its \d+(?:\.\d)?–{N} Hz mounts: 9\.5 mm",
        "i4_installed",
        "highest mount mode frequency",
    ),
    Quote(README, r"under LC1 \(now {N} mm\)", "i4_installed", "LC1 J2 displacement", 1e3),
    Quote(
        README, r"on its mounts \({N} mm absolute at J2", "i4_installed", "LC2 J2 displacement", 1e3
    ),
    Quote(
        README, r"on its mounts \({N} mm absolute at J2", "i4_installed", "LC3 J2 displacement", 1e3
    ),  # "Under LC2 and LC3"
    Quote(
        README,
        r"mm absolute at J2, {N} % below 50 Hz\)",
        "i4_installed",
        "LC2 J2 displacement share below 50 Hz",
        100,
    ),
    Quote(
        README,
        r"mm absolute at J2, {N} % below 50 Hz\)",
        "i4_installed",
        "LC3 J2 displacement share below 50 Hz",
        100,
    ),
    Quote(
        README,
        r"relative to the block J2 moves {N} mm",
        "i4_installed",
        "LC2 J2 relative displacement",
        1e3,
    ),
    # docs/firing-and-sweep.md
    Quote(
        FIRING,
        r"gas_pressure: 60 bar # F_g = π D² P_g / 4 \(paper §3\.2\) = {N} kN",
        "i4_installed",
        "gas force",
        1e-3,
    ),
    Quote(FIRING, r"its LC3 run-up peaks at (J\d), \d+ rpm", "v8_crossplane", "peak journal"),
    Quote(FIRING, r"its LC3 run-up peaks at J\d, (\d+) rpm", "v8_crossplane", "peak rpm"),
    Quote(
        FIRING,
        r"rpm, {N} m/s² relative acceleration \(order [\d.]+ on the [\d.]+ Hz",
        "v8_crossplane",
        "peak rms",
    ),
    Quote(
        FIRING,
        r"relative acceleration \(order ([\d.]+) on the [\d.]+ Hz out-of-plane mode\)\.",
        "v8_crossplane",
        "peak order",
    ),
    Quote(
        FIRING,
        r"relative acceleration \(order [\d.]+ on the {N} Hz out-of-plane mode\)\.",
        "v8_crossplane",
        "peak mode frequency",
    ),
    Quote(FIRING, r"800–6500 rpm by 25 \((\d+) speeds × \d+ orders\)", "i4_runup", "speeds"),
    Quote(FIRING, r"800–6500 rpm by 25 \(\d+ speeds × (\d+) orders\)", "i4_runup", "orders"),
    Quote(FIRING, r"LC3: the peak is {N} m/s² relative acceleration", "i4_runup", "peak rms"),
    Quote(FIRING, r"relative acceleration at (J\d) at \d+ rpm, order", "i4_runup", "peak journal"),
    Quote(FIRING, r"relative acceleration at J\d at (\d+) rpm, order", "i4_runup", "peak rpm"),
    Quote(
        FIRING,
        r"at \d+ rpm, order ([\d.]+) on the [\d.]+ Hz out-of-plane mode \(critical",
        "i4_runup",
        "peak order",
    ),
    Quote(
        FIRING,
        r"at \d+ rpm, order [\d.]+ on the {N} Hz out-of-plane mode \(critical",
        "i4_runup",
        "peak mode frequency",
    ),
    Quote(FIRING, r"out-of-plane mode \(critical at {N} rpm\)", "i4_runup", "peak critical rpm"),
    Quote(
        FIRING, r"the twist's order 6 peaks at {N}° at \d+ rpm", "i4_runup", "twist order 6 peak"
    ),
    Quote(
        FIRING,
        r"the twist's order 6 peaks at [\d.]+° at (\d+) rpm",
        "i4_runup",
        "twist order 6 peak rpm",
    ),
    Quote(
        FIRING,
        r"order 6's largest twist is {N}° \(at \d+ rpm\)",
        "i4_runup_damper",
        "twist order 6 peak",
    ),
    Quote(
        FIRING,
        r"order 6's largest twist is [\d.]+° \(at (\d+) rpm\)",
        "i4_runup_damper",
        "twist order 6 peak rpm",
    ),
    Quote(FIRING, r"\(at \d+ rpm\), {N} %;", "i4_runup_damper", "twist order 6 change", 100.0),
    Quote(
        FIRING,
        r"two torsion modes \({N} and \d+ Hz\)",
        "i4_runup_damper",
        "first torsion mode frequency",
    ),
    Quote(
        FIRING,
        r"two torsion modes \(\d+ and {N} Hz\)",
        "i4_runup_damper",
        "second torsion mode frequency",
    ),
    Quote(FIRING, r"from 197 m/s² \(J5, 5650 rpm\) to {N} m/s²", "i4_runup_damper", "peak rms"),
    Quote(FIRING, r"to \d+ m/s² \((J\d), \d+ rpm\), as the", "i4_runup_damper", "peak journal"),
    Quote(FIRING, r"to \d+ m/s² \(J\d, (\d+) rpm\), as the", "i4_runup_damper", "peak rpm"),
    Quote(
        FIRING,
        r"\(critical at \d+ rpm\); (\d+) critical speeds in the range",
        "i4_runup",
        "critical speeds",
    ),
    Quote(
        FIRING,
        r"\(the engine shaken on its {N}–\d+(?:\.\d)? Hz mounts\)",
        "i4_installed",
        "lowest mount mode frequency",
    ),
    Quote(
        FIRING,
        r"\(the engine shaken on its \d+(?:\.\d)?–{N} Hz mounts\)",
        "i4_installed",
        "highest mount mode frequency",
    ),
    Quote(FIRING, r"Hz mounts\) to {N} m, and raise", "i4_installed", "LC1 J2 displacement"),
    Quote(
        FIRING,
        r"damping as before; {N} m/s² with the coupled modal",
        "i4_installed",
        "LC1 J2 acceleration",
    ),
    Quote(
        FIRING,
        r"LC2 the J2 absolute displacement is {N} mm RMS",
        "i4_installed",
        "LC2 J2 displacement",
        1e3,
    ),
    Quote(
        FIRING,
        r"mm RMS, {N} % of it below 50 Hz",
        "i4_installed",
        "LC2 J2 displacement share below 50 Hz",
        100,
    ),
    Quote(
        FIRING,
        r"below 50 Hz \(the {N} Hz out-of-plane mount mode\)",
        "i4_installed",
        "mode 2 frequency",
    ),
    Quote(
        FIRING,
        r"its displacement relative to the block {N} mm \(peak",
        "i4_installed",
        "LC2 J2 relative displacement",
        1e3,
    ),
    Quote(
        FIRING,
        r"relative to the block [\d.]+ mm \(peak at the {N} Hz mode\)",
        "i4_installed",
        "LC2 J2 relative displacement PSD peak frequency",
    ),
]

# Quoted but not computed here, with the reason; still checked to be where they were.
NOT_ASSERTED: list[tuple[str, str, str]] = [
    (README, r"9\.5 mm displacement RMS at J2 under LC1", "before the gas reactions (issue 10)"),
    (README, r"99\.7 % of it below 50 Hz \(issue 10\)", "before the gas reactions (issue 10)"),
    (FIRING, r"under LC1 from 9\.5e-3 m", "before the gas reactions (issue 10)"),
    (
        FIRING,
        r"by 27 % \(8230 → 10 437 m/s², the damping as before",
        "earlier damping model and code (issue 10)",
    ),
    (
        FIRING,
        r"0\.2 % of the direct solve; measured ≤ 0\.014 %\*\*",
        "needs method: direct on the full band (~10x the modal run): tests/test_truncation.py "
        "measures it against its 0.2 % bound",
    ),
    (
        README,
        r"condenses each distinct web \(1\.2 s for the I4 reference web on 2 cores",
        "timings belong to benchmarks/, not to a regression test",
    ),
    (
        README,
        r"first mode 343\.5 Hz\. The bundled case",
        "the bare shaft of the validation table (validation/compare.py, test_validation_solid.py)",
    ),
]

# ---------------------------------------------------------------------------------------
# The runs: each invokes the command line once on a bundled case (or one with a single key
# changed) and returns the quantities GOLDEN names for it.
# ---------------------------------------------------------------------------------------


def _invoke(*args: str | Path) -> str:
    res = runner.invoke(cli.app, [str(a) for a in args])
    assert res.exit_code == 0, res.output
    return res.stdout


def _variant(tmp: Path, name: str, old: str, new: str) -> Path:
    """cases/i4_installed.yaml with one line changed."""
    text = (CASES / "i4_installed.yaml").read_text(encoding="utf-8")
    assert text.count(old) == 1, old
    path = tmp / f"{name}.yaml"
    path.write_text(text.replace(old, new), encoding="utf-8")
    return path


def _families(f: h5py.File) -> list[str]:
    return [s.decode() if isinstance(s, bytes) else str(s) for s in f["modal/families"][()]]


def _modal(case: Path, tmp: Path) -> dict[str, float | str]:
    _invoke("modal", case, "--out", tmp)
    with h5py.File(tmp / f"{case.stem}.h5") as f:
        return {
            "mode 1 frequency": float(f["modal/frequencies"][0]),
            "mode 1 family": _families(f)[0],
        }


def _run_i4_reference(tmp: Path) -> dict[str, float | str]:
    return _modal(CASES / "i4_reference.yaml", tmp)


def _run_i4_fan(tmp: Path) -> dict[str, float | str]:
    return _modal(CASES / "i4_fan.yaml", tmp)


def _run_correlation(tmp: Path) -> dict[str, float | str]:
    _invoke(
        "correlate",
        CASES / "i4_reference.yaml",
        "--test",
        CASES / "paper_table1.yaml",
        "--out",
        tmp,
        "--no-plots",
    )
    with open(tmp / "i4_reference_correlation.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    err = [float(r["error_pct"]) for r in rows]
    six = [float(r["error_pct"]) for r in rows if int(r["test_mode"]) <= 6]
    return {
        "error max": max(err),
        "error min": min(err),
        "error max, test modes 1-6": max(six),
        "error min, test modes 1-6": min(six),
    }


def _ranked(rms: np.ndarray) -> list[str]:
    """Journals of one load case's radial RMS, largest first."""
    return [f"J{j + 1}" for j in np.argsort(-rms[:, 2], kind="stable")]


def _run_i4_installed(tmp: Path) -> dict[str, float | str]:
    _invoke("firing", CASES / "i4_installed.yaml", "--out", tmp, "--no-plots")
    out: dict[str, float | str] = {}
    with h5py.File(tmp / "i4_installed_firing.h5") as f:
        rel = f["rms/relative_acceleration"][()]  # (load case, journal, [y, z, radial])
        for i, lc in enumerate(("LC1", "LC2", "LC3")):
            for j in range(5):
                out[f"{lc} J{j + 1} relative acceleration"] = float(rel[i, j, 2])
        out["gas force"] = float(f["loads/LC3"].attrs["gas_force"])
        out["LC3 most loaded journal"] = _ranked(rel[2])[0]
        out["LC1 most loaded journal"] = _ranked(rel[0])[0]
        out["LC3 J5 below J1"] = float(1 - rel[2, 4, 2] / rel[2, 0, 2])
        out["LC3 J2 below J1"] = float(1 - rel[2, 1, 2] / rel[2, 0, 2])
        force = f["rms/bearing_force"][()]
        for j in (5, 4, 2):
            out[f"LC3 J{j} bearing force"] = float(force[2, j - 1, 2])
        disp = f["rms/displacement"][()]
        for i, lc in ((1, "LC2"), (2, "LC3")):
            out[f"{lc} displacement first two"] = " then ".join(_ranked(disp[i])[:2])
            out[f"{lc} bearing force first two"] = " then ".join(_ranked(force[i])[:2])
        out["LC1 J2 displacement"] = float(disp[0, 1, 2])
        out["LC2 J2 displacement"] = float(disp[1, 1, 2])
        out["LC3 J2 displacement"] = float(disp[2, 1, 2])
        out["LC1 J2 acceleration"] = float(f["rms/acceleration"][0, 1, 2])
        out["LC2 J2 relative displacement"] = float(f["rms/relative_displacement"][1, 1, 2])
        for lc in ("LC2", "LC3"):
            g = f[f"response/{lc}"]
            freq, cum = g["frequencies"][()], g["displacement/cumulative_rms"][()]
            at50 = int(np.searchsorted(freq, 50.0))
            assert freq[at50] == 50.0
            share = (cum[at50, 1] ** 2).sum() / (cum[-1, 1] ** 2).sum()  # y + z: radial
            out[f"{lc} J2 displacement share below 50 Hz"] = float(share)
        g = f["response/LC2"]
        psd = g["relative_displacement/psd"][()]  # (f, journal, [y, z])
        out["LC2 J2 relative displacement PSD peak frequency"] = float(
            g["frequencies"][int(np.argmax(psd[:, 1, :].sum(axis=1)))]
        )
        fn, fam = f["modal/frequencies"][()], _families(f)
    out["mode 9 frequency"], out["mode 9 family"] = float(fn[8]), fam[8]
    out["mode 2 frequency"], out["mode 2 family"] = float(fn[1]), fam[1]
    below = fn < 2000.0
    top = int(np.flatnonzero(below)[-1])
    out["highest mode below 2 kHz frequency"] = float(fn[top])
    out["highest mode below 2 kHz family"] = fam[top]
    mounts = fn[fn < 50.0]
    out["mount modes"] = str(mounts.size)
    out["lowest mount mode frequency"] = float(mounts.min())
    out["highest mount mode frequency"] = float(mounts.max())
    return out


def _run_i4_installed_modes(tmp: Path) -> dict[str, float | str]:
    case = _variant(
        tmp, "modes2100", "  f_max: 2000 Hz            # all modes below 2 kHz", "  f_max: 2100 Hz"
    )
    _invoke("modal", case, "--out", tmp)
    with h5py.File(tmp / "modes2100.h5") as f:
        fn, fam = f["modal/frequencies"][()], _families(f)
    k = int(np.flatnonzero(fn > 2000.0)[0])
    return {
        "lowest mode above 2 kHz frequency": float(fn[k]),
        "lowest mode above 2 kHz family": fam[k],
    }


def _run_i4_installed_band(tmp: Path) -> dict[str, float | str]:
    out: dict[str, float | str] = {}
    for f_max in (1800, 2500):
        case = _variant(
            tmp,
            f"band{f_max}",
            "f_min: 1 Hz, f_max: 2000 Hz, df: 1 Hz",
            f"f_min: 1 Hz, f_max: {f_max} Hz, df: 1 Hz",
        )
        _invoke("firing", case, "--out", tmp, "--no-plots")
        with h5py.File(tmp / f"band{f_max}_firing.h5") as f:
            ranked = _ranked(f["rms/relative_acceleration"][2])
        out[f"LC3 most loaded journal, f_max {f_max} Hz"] = ranked[0]
        if f_max == 2500:
            out[f"LC3 second journal, f_max {f_max} Hz"] = ranked[1]
    return out


def _runup(case: Path, tmp: Path) -> dict[str, float | str]:
    stdout = _invoke("runup", case, "--out", tmp, "--no-plots")
    with h5py.File(tmp / f"{case.stem}_runup.h5") as f:
        g = f["runup"]
        rpm, orders = g["rpm"][()], g["orders"][()]
        journal = str(g.attrs["peak_journal"])
        j = [str(s) for s in g.attrs["journals"]].index(journal)
        at = int(np.flatnonzero(rpm == g.attrs["peak_rpm"])[0])
        # the crossing behind the peak, as the console names it: of the order that dominates
        # there, the nearest critical speed
        order = float(orders[int(np.argmax(g[f"orders_rms/{g.attrs['quantity']}"][at, :, j, 2]))])
        c = g["campbell"]
        same = np.flatnonzero(c["order"][()] == order)
        k = int(same[np.argmin(np.abs(c["rpm"][same] - rpm[at]))])
        fam = c["family"][k]
        out: dict[str, float | str] = {
            "speeds": str(rpm.size),
            "orders": str(orders.size),
            "peak rms": float(g.attrs["peak_rms"]),
            "peak journal": journal,
            "peak rpm": f"{rpm[at]:g}",
            "peak order": f"{order:g}",
            "peak mode": str(int(c["mode"][k])),
            "peak mode frequency": float(c["frequency"][k]),
            "peak mode family": fam.decode() if isinstance(fam, bytes) else str(fam),
            "peak critical rpm": float(c["rpm"][k]),
            "critical speeds": str(c["rpm"].size),
        }
    # the console names the same crossing
    said = f"peak at {journal}, {out['peak rpm']} rpm (order {out['peak order']} × mode "
    assert said + f"{out['peak mode']}, {out['peak mode frequency']:.1f} Hz" in stdout, stdout
    return out


def _twist_order6(h5: Path) -> dict[str, float | str]:
    """The largest order-6 amplitude of the twist (pulley − flywheel) [deg], its speed."""
    with h5py.File(h5) as f:
        a, rpm = f["runup/angular"], f["runup/rpm"][()]
        k = int(np.flatnonzero(f["runup/orders"][()] == 6.0)[0])
        channel = [str(c) for c in a.attrs["channels"]].index("twist")
        amp = a["order_amplitude"][()][:, k, channel]
    return {"twist order 6 peak": float(amp.max()),
            "twist order 6 peak rpm": f"{rpm[amp.argmax()]:g}"}  # fmt: skip


def _run_i4_runup(tmp: Path) -> dict[str, float | str]:
    return _runup(CASES / "i4_runup.yaml", tmp) | _twist_order6(tmp / "i4_runup_runup.h5")


def _run_i4_runup_damper(tmp: Path) -> dict[str, float | str]:
    out = _runup(CASES / "i4_runup_damper.yaml", tmp)
    out = {k: out[k] for k in ("peak rms", "peak journal", "peak rpm")}
    out |= _twist_order6(tmp / "i4_runup_damper_runup.h5")
    out["twist order 6 change"] = float(out["twist order 6 peak"]) / float(
        GOLDEN["i4_runup"]["twist order 6 peak"]) - 1.0  # fmt: skip
    with h5py.File(tmp / "i4_runup_damper_runup.h5") as f:
        fn, fam = f["modal/frequencies"][()], _families(f)
    torsion = [float(x) for x, y in zip(fn, fam) if y == "torsion"]
    out["first torsion mode frequency"], out["second torsion mode frequency"] = torsion[:2]
    return out


def _run_v8_crossplane(tmp: Path) -> dict[str, float | str]:
    return _runup(CASES / "v8_crossplane.yaml", tmp)


_RUNS: dict[str, Callable[[Path], dict[str, float | str]]] = {
    "i4_reference": _run_i4_reference,
    "i4_fan": _run_i4_fan,
    "correlation": _run_correlation,
    "i4_installed": _run_i4_installed,
    "i4_installed_modes": _run_i4_installed_modes,
    "i4_installed_band": _run_i4_installed_band,
    "i4_runup": _run_i4_runup,
    "i4_runup_damper": _run_i4_runup_damper,
    "v8_crossplane": _run_v8_crossplane,
}

# ---------------------------------------------------------------------------------------
# Checks
# ---------------------------------------------------------------------------------------

RTOL = 5e-4  # 0.05 %
_DOCS: dict[str, str] = {}


def _doc(name: str) -> str:
    if name not in _DOCS:
        _DOCS[name] = re.sub(r"\s+", " ", (ROOT / name).read_text(encoding="utf-8"))
    return _DOCS[name]


def _printed(quote: Quote | tuple[str, str, str]) -> str:
    """The quote's printed text (its group), from the one place its pattern matches."""
    doc, pattern = (quote.doc, quote.regex()) if isinstance(quote, Quote) else quote[:2]
    found = list(re.finditer(pattern, _doc(doc)))
    assert len(found) == 1, f"{doc}: {pattern!r} matches {len(found)} times, not once"
    return found[0].group(1) if found[0].groups() else found[0].group(0)


def _rounds_to(value: float, printed: str) -> bool:
    """value rounds to the printed number at its printed precision."""
    text = printed.replace("−", "-").replace(" ", "")
    mantissa, _, exponent = text.partition("e")
    decimals = len(mantissa.partition(".")[2])
    half = 0.5 * 10.0 ** (int(exponent or 0) - decimals)
    return abs(value - float(text)) <= half * (1 + 1e-9)


def _agrees(value: float | str, golden: float | str) -> bool:
    if isinstance(golden, str):
        return value == golden
    return isinstance(value, float) and math.isclose(value, golden, rel_tol=RTOL)


def _doc_agrees(quote: Quote, value: float | str, printed: str) -> bool:
    if isinstance(value, str):
        return printed == value
    return _rounds_to(value * quote.scale, printed)


def test_every_quote_is_where_it_was() -> None:
    """Each quote's pattern matches once and prints the golden value (no computation)."""
    bad = []
    for q in QUOTES:
        golden = GOLDEN[q.run][q.quantity]
        printed = _printed(q)
        if not _doc_agrees(q, golden, printed):
            bad.append(f"{q.doc} prints {printed} for {q.run}: {q.quantity}; golden {golden}")
    for item in NOT_ASSERTED:
        _printed(item)
    assert not bad, "\n".join(bad)


def test_every_golden_number_is_quoted_or_checked() -> None:
    """Nothing in GOLDEN is left without a run that computes it (checked in the run's test)
    and every quote names a golden quantity."""
    assert set(_RUNS) == set(GOLDEN)
    for q in QUOTES:
        assert q.quantity in GOLDEN[q.run], (q.run, q.quantity)


@pytest.mark.parametrize("run", list(_RUNS))
def test_code_gives_the_golden_and_the_quoted_numbers(
    run: str, tmp_path_factory: pytest.TempPathFactory
) -> None:
    """One run of the bundled case: each quantity within 0.05 % of GOLDEN (strings
    exactly), and each document quoting it prints it rounded to its precision."""
    computed = _RUNS[run](tmp_path_factory.mktemp(run))
    assert set(computed) == set(GOLDEN[run]), "the run computes what GOLDEN lists"
    bad = [
        f"{run}: {name}: computed {computed[name]!r}, golden {golden!r}"
        for name, golden in GOLDEN[run].items()
        if not _agrees(computed[name], golden)
    ]
    for q in (q for q in QUOTES if q.run == run):
        printed = _printed(q)
        if not _doc_agrees(q, computed[q.quantity], printed):
            bad.append(
                f"{q.doc} prints {printed} for {run}: {q.quantity}, the code gives "
                f"{computed[q.quantity]!r} (x {q.scale:g} in the document's units)"
            )
    assert not bad, "\n".join(bad)
