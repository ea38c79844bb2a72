"""The hostile-input battery (issue 12): generated mutations of the bundled cases, sweep and
side files, for every command.  Each :class:`Hostile` is one input: files to write into a
fresh directory, the command line, and what must happen (exit code; for exit 2 the file
and key path of the one-line error).  Used by tests/test_hostile.py, in-process and (the
allocation classes) in a memory-limited subprocess.
"""

from __future__ import annotations

import itertools
import os
import re
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CASES = ROOT / "cases"
REFERENCE = (CASES / "i4_reference.yaml").read_text(encoding="utf-8")
INSTALLED = (CASES / "i4_installed.yaml").read_text(encoding="utf-8")
SWEEP = (CASES / "counterweights.yaml").read_text(encoding="utf-8")
FAN = (CASES / "i4_fan.yaml").read_text(encoding="utf-8")
FAN_SWEEP = (CASES / "counterweights_fan.yaml").read_text(encoding="utf-8")
TEST_MODES = CASES / "paper_table1.yaml"

# a one-throw crank with a coarse web mesh: for inputs that must get past the build
TINY = """\
name: tiny one-throw crank
material: {E: 210 GPa, nu: 0.3, rho: 7850 kg/m^3}
crankshaft:
  crank_radius: 43 mm
  throw_angles: [0]
  journals: {diameter: 55 mm, length: 24 mm}
  pins: {diameter: 48 mm, length: 26 mm}
  webs: {thickness: 19 mm, width: 80 mm, pin_extent: 30 mm, counterweight_extent: 50 mm}
mesh: {max_element_length: 20 mm, web_element_size: 19 mm}
boundary:
  type: installed
  bearings: {ky: 5e8 N/m, kz: 5e8 N/m, cy: 2000 N s/m, cz: 2000 N s/m}
analysis: {n_modes: 4}
load_cases:
  bore: 86 mm
  gas_pressure: 60 bar
  compare_at: J1
  excitation: {type: random, f_min: 10 Hz, f_max: 400 Hz, df: 10 Hz}
"""

# case → the command-line arguments after the case file (every command that reads a case)
CASE_COMMANDS: dict[str, tuple[str, ...]] = {
    "check": (),
    "modal": ("--out", "{d}/out"),
    "frf": ("--out", "{d}/out", "--no-plots"),
    "firing": ("--out", "{d}/out", "--no-plots"),
    "run": ("--out", "{d}/out", "--no-plots"),
    "correlate": ("--test", str(TEST_MODES), "--out", "{d}/out", "--no-plots"),
    "update": ("--test", str(TEST_MODES), "-p", "crankshaft.webs.thickness", "--out", "{d}/out"),
}


@dataclass(frozen=True)
class Hostile:
    """One input: ``files`` (name → text or bytes) written into a fresh directory {d};
    ``args`` the command line ({d} replaced); ``code`` the exit code; for code 2 the error
    line's file name (relative to {d}, or absolute) and key path; ``stdout`` text that
    must be printed as written (code 0)."""

    id: str
    args: tuple[str, ...]
    files: dict[str, str | bytes] = field(default_factory=dict)
    code: int = 2
    file: str | None = None
    key: str | None = None
    stdout: str | None = None
    memory: bool = False  # an allocation class: also run under RLIMIT_AS
    says: str | None = None  # for code 2: text the error line's message must contain


def _sub(text: str, old: str, new: str) -> str:
    assert old in text, old
    return text.replace(old, new, 1)


def _case_input(
    ident: str, command: str, text: str | bytes, key: str | None, code: int = 2, **kw: object
) -> Hostile:
    rest = CASE_COMMANDS[command]
    return Hostile(ident, (command, "{d}/case.yaml", *rest), {"case.yaml": text}, code,
                   "case.yaml" if code == 2 else None, key, **kw)  # type: ignore[arg-type]  # fmt: skip


# --- numbers and values at typed keys: every value on every key ----------------------------

VALUES = {
    "overflow": "1e400 mm", "digits": "9" * 400, "exponent": "1e999999999 mm",
    "underflow": "1e-999999999 mm", "mantissa": "9" * 60 + " mm", "inf": ".inf",
    "nan": ".nan", "minus-inf": "-.inf", "true": "true", "yes": "yes", "list": "[1, 2]",
    "mapping": "{a: 1}", "empty": "''", "unit": "55 parsec", "negative": "-5 mm",
    "zero": "0", "null": "null", "inf-text": "inf mm",
}  # fmt: skip

KEYS = {  # (text to replace, template with {v}, key path)
    "crank_radius": ("crank_radius: 43 mm", "crank_radius: {v}", "crankshaft.crank_radius"),
    "E": ("E: 210 GPa", "E: {v}", "material.E"),
    "width": ("width: 80 mm  ", "width: {v}  ", "crankshaft.webs.width"),
    "pulley-mass": ("    mass: 1.2 kg", "    mass: {v}", "lumped_masses.pulley.mass"),
    "n_modes": ("n_modes: 10 ", "n_modes: {v} ", "analysis.n_modes"),
}
_ACCEPTED = {
    ("pulley-mass", "zero"),
    ("n_modes", "null"),
}  # valid: a massless pulley, n_modes unset


# --- the torsional damper (issue 24): every value on its typed keys, and bad couplings -------

_NOSE = "  nose:  {diameter: 38 mm, length: 50 mm}   # front stub carrying pulley and gear\n"
_DAMPER = ("  damper: {type: rubber, x: 20 mm, ring_inertia: 3e-3 kg m^2, stiffness: 3e4 N m/rad, "
           "damping: 4.7 N m s/rad}\n")  # fmt: skip
DAMPER_KEYS = {  # (text to replace, template with {v}, key path)
    "ring_inertia": ("ring_inertia: 3e-3 kg m^2", "ring_inertia: {v}",
                     "crankshaft.damper.ring_inertia"),
    "stiffness": ("stiffness: 3e4 N m/rad", "stiffness: {v}", "crankshaft.damper.stiffness"),
}  # fmt: skip
DAMPER_TEXTS = {  # name → (replaced, replacement, key path)
    "viscous-stiffness": ("type: rubber", "type: viscous", "crankshaft.damper"),
    "rubber-no-stiffness": ("stiffness: 3e4 N m/rad, ", "", "crankshaft.damper"),
    "type-typo": ("type: rubber", "type: rubbr", "crankshaft.damper.type"),
    "off-the-axis": ("x: 20 mm", "x: 101 mm", "crankshaft.damper.x"),  # inside web 1
    "linear-stiffness": ("stiffness: 3e4 N m/rad", "stiffness: 3e4 N/m",
                         "crankshaft.damper.stiffness"),
    "unknown-key": ("damping: 4.7", "dampng: 4.7", "crankshaft.damper.dampng"),
}  # fmt: skip


def damper_inputs() -> list[Hostile]:
    """The damper on the reference case's nose: every value on its stiffness and ring
    inertia (a stiffness of null is a rubber damper without one), bad couplings."""
    commands = itertools.cycle(CASE_COMMANDS)
    base = _sub(REFERENCE, _NOSE, _NOSE + _DAMPER)
    out = []
    for (kname, (old, tmpl, key)), (vname, v) in itertools.product(
        DAMPER_KEYS.items(), VALUES.items()
    ):
        where = "crankshaft.damper" if (kname, vname) == ("stiffness", "null") else key
        text = _sub(base, old, tmpl.format(v=v))
        out.append(_case_input(f"damper-{kname}-{vname}", next(commands), text, where))
    for name, (old, new, key) in DAMPER_TEXTS.items():
        out.append(_case_input(f"damper-{name}", next(commands), _sub(base, old, new), key))
    return out


def value_inputs() -> list[Hostile]:
    commands = itertools.cycle(CASE_COMMANDS)
    out = []
    for (kname, (old, tmpl, key)), (vname, v) in itertools.product(KEYS.items(), VALUES.items()):
        if (kname, vname) in _ACCEPTED:
            continue
        text = _sub(REFERENCE, old, tmpl.format(v=v))
        out.append(_case_input(f"value-{kname}-{vname}", next(commands), text, key))
    return out


# --- web shapes (issue 9): every value on the fan keys, and bad structures ------------------

SHAPE_KEYS = {  # (text to replace, template with {v}, key path)
    "arm_width": ("arm_width: 60 mm ", "arm_width: {v} ", "crankshaft.webs.arm_width"),
    "half_angle": ("half_angle: 70 ", "half_angle: {v} ",
                   "crankshaft.webs.counterweight.half_angle"),
    "override-radius": ("2: {counterweight: none}", "2: {counterweight: {radius: {v}}}",
                        "crankshaft.webs.overrides.2.counterweight.radius"),
}  # fmt: skip
_OUTLINE = "2: {shape: outline, outline: {v}}"
SHAPE_TEXTS = {  # name → (replaced, replacement, key path)
    "fan-typo": ("shape: fan ", "shape: fans ", "crankshaft.webs.shape"),
    "shape-list": ("shape: fan ", "shape: [fan] ", "crankshaft.webs.shape"),
    "foreign-key": ("arm_width: 60 mm ", "width: 60 mm ", "crankshaft.webs.width"),
    "cw-word": ("2: {counterweight: none}", "2: {counterweight: nothing}",
                "crankshaft.webs.overrides.2.counterweight"),
    "cw-list": ("2: {counterweight: none}", "2: {counterweight: [85 mm, 70]}",
                "crankshaft.webs.overrides.2.counterweight"),
    "outline-missing": ("2: {counterweight: none}", "2: {shape: outline}",
                        "crankshaft.webs.overrides.2.outline"),
    "outline-scalar": ("2: {counterweight: none}", _OUTLINE.replace("{v}", "5 mm"),
                       "crankshaft.webs.overrides.2.outline"),
    "outline-empty": ("2: {counterweight: none}", _OUTLINE.replace("{v}", "[]"),
                      "crankshaft.webs.overrides.2.outline"),
    "outline-crossed": ("2: {counterweight: none}", _OUTLINE.replace(
        "{v}", "[[-40 mm, -40 mm], [80 mm, 40 mm], [80 mm, -40 mm], [-40 mm, 40 mm]]"),
        "crankshaft.webs.overrides.2.outline"),
    "outline-inf": ("2: {counterweight: none}", _OUTLINE.replace(
        "{v}", "[[-40 mm, -40 mm], [.inf, 0], [-40 mm, 40 mm]]"),
        "crankshaft.webs.overrides.2.outline[1][0]"),
    "outline-huge-radius": ("2: {counterweight: none}", _OUTLINE.replace(
        "{v}", "[[-40 mm, -40 mm], [80 mm, -40 mm], {point: [80 mm, 40 mm], radius: 1e300 m},"
        " [-40 mm, 40 mm]]"), "crankshaft.webs.overrides.2.outline[2].radius"),
    "outline-huge-point": ("2: {counterweight: none}", _OUTLINE.replace(
        "{v}", "[[-40 mm, -40 mm], [1e300 m, 0], [-40 mm, 40 mm]]"),
        "crankshaft.webs.overrides.2.outline[1][0]"),  # above 100 crank radii (lengths.py)
    "fan-huge-boss": ("pin_boss_radius: 33 mm", "pin_boss_radius: 1e300 m",
                      "crankshaft.webs.pin_boss_radius"),
    "fan-huge-crank": ("crank_radius: 43 mm", "crank_radius: 1e300 m", "crankshaft.crank_radius"),
}  # fmt: skip


def shape_inputs() -> list[Hostile]:
    commands = itertools.cycle(CASE_COMMANDS)
    out = []
    for (kname, (old, tmpl, key)), (vname, v) in itertools.product(
        SHAPE_KEYS.items(), VALUES.items()
    ):
        text = _sub(FAN, old, tmpl.replace("{v}", v))
        out.append(_case_input(f"shape-{kname}-{vname}", next(commands), text, key))
    for name, (old, new, key) in SHAPE_TEXTS.items():
        out.append(_case_input(f"shape-{name}", next(commands), _sub(FAN, old, new), key))
    return out


# --- YAML: syntax, structure, resource attacks ----------------------------------------------

_LAUGHS = 'a: &a ["x","x","x","x","x","x","x","x","x","x"]\n' + "".join(
    f"{b}: &{b} [{', '.join(['*' + a] * 10)}]\n" for a, b in itertools.pairwise("abcdefghi")
)
_MERGES = "a: &a {x1: 1, x2: 2, x3: 3, x4: 4, x5: 5, x6: 6, x7: 7, x8: 8, x9: 9, x10: 10}\n" + (
    "".join(f"{b}: &{b} {{<<: [{', '.join(['*' + a] * 10)}]}}\n"
            for a, b in itertools.pairwise("abcdefgh"))
)  # fmt: skip


def _merges_deduplicated() -> bool:
    """PyYAML ≥ 6.0.5 flattens each merged mapping once, keeping the first of equal keys:
    the merge "laughs" then hold 10 values each, no bomb, and the file fails on its first
    unknown key instead of on the expansion bound (both: exit 2, one located line)."""
    import yaml

    return tuple(int(p) for p in yaml.__version__.split(".")[:3]) >= (6, 0, 5)


YAML_TEXTS: dict[str, tuple[str | bytes, str]] = {
    "billion-laughs": (REFERENCE + _LAUGHS, "(yaml)"),
    "merge-laughs": (REFERENCE + _MERGES, "a" if _merges_deduplicated() else "(yaml)"),
    "self-alias": (REFERENCE + "x: &x\n  y: *x\n", "(yaml)"),
    "self-alias-list": (REFERENCE + "x: &x [*x]\n", "(yaml)"),
    "line-separator": (_sub(REFERENCE, "# Young's modulus", "# Young's\u2028modulus"), "(yaml)"),
    "deep-flow": (REFERENCE + "x: " + "[" * 1000 + "]" * 1000 + "\n", "(yaml)"),
    "deep-block": (REFERENCE + "".join(f"{'  ' * i}k{i}:\n" for i in range(200)) + "\n", "(yaml)"),
    "huge-int": (
        _sub(REFERENCE, "n_modes: 10 ", "n_modes: " + "7" * 5000 + " "),
        "analysis.n_modes",
    ),
    "huge-int-key": (
        _sub(REFERENCE, "      1: {length", "      " + "1" * 5000 + ": {length"),
        "(yaml)",
    ),
    "duplicate-key": (_sub(REFERENCE, "  rho: 7850", "  rho: 1\n  rho: 7850"), "material.rho"),
    "tab-indent": (_sub(REFERENCE, "  E: 210 GPa", "\tE: 210 GPa"), "(yaml)"),
    "unclosed": (_sub(REFERENCE, "[0, 180, 180, 0]", "[0, 180, 180, 0"), "(yaml)"),
    "list-document": ("- 1\n- 2\n", "(document)"),
    "scalar-document": ("just text\n", "(document)"),
    "empty": ("", "(document)"),
    "only-comments": ("# nothing here\n# at all\n", "(document)"),
    "two-documents": (REFERENCE + "---\nname: again\n", "(yaml)"),
    "python-tag": (
        _sub(REFERENCE, "name: I4", "name: !!python/object/apply:os.system ['true']\ntitle: I4"),
        "(yaml)",
    ),
    "latin-1": (REFERENCE.encode("utf-8").replace(b"# Young's", b"# Young\xb4s"), "(file)"),
    "nul-bytes": (b"name: x\x00\x00\nmaterial: {}\n", "(yaml)"),
    "binary": (bytes(range(256)) * 4, "(file)"),
    "key-not-scalar": (REFERENCE + "? [a, b]\n: 1\n", "(yaml)"),
    "unknown-top-key": (_sub(REFERENCE, "boundary:", "bondary:"), "bondary"),
    "missing-section": (_sub(REFERENCE, "material:", "materials:"), "materials"),
}


def yaml_inputs() -> list[Hostile]:
    commands = itertools.cycle(CASE_COMMANDS)
    return [_case_input(f"yaml-{name}", next(commands), text, key)
            for name, (text, key) in YAML_TEXTS.items()]  # fmt: skip


# --- sizes that set array lengths (the allocation classes) ----------------------------------

SIZES = [
    ("beam-1nm", REFERENCE, "max_element_length: 10 mm", "max_element_length: 1 nm",
     "mesh.max_element_length"),
    ("web-0.01mm", REFERENCE, "max_element_length: 10 mm ",
     "max_element_length: 10 mm\n  web_element_size: 0.01 mm ", "mesh.web_element_size"),
    ("radius-1e30m", REFERENCE, "crank_radius: 43 mm", "crank_radius: 1e30 m",
     "crankshaft.crank_radius"),  # implausible (lengths.py) before the mesh bound
    ("width-1km", INSTALLED, "width: 80 mm", "width: 1 km", "crankshaft.webs.width"),
    ("df-1nHz", INSTALLED, "df: 1 Hz", "df: 1 nHz", "load_cases.excitation.df"),
    ("frf-n_points", INSTALLED, "analysis:", "frf: {n_points: 1000000000}\nanalysis:",
     "frf.n_points"),
    ("frf-df", INSTALLED, "analysis:", "frf: {df: 1 uHz}\nanalysis:", "frf.df"),
    ("n_modes-1e5", REFERENCE, "n_modes: 10 ", "n_modes: 100000 ", "analysis.n_modes"),
]  # fmt: skip


def size_inputs() -> list[Hostile]:
    out = []
    for i, (name, base, old, new, key) in enumerate(SIZES):
        command = ("check", "modal", "firing", "frf")[i % 4]
        if name.startswith("n_modes"):
            command = "check"  # modal would condense the I4 webs first (the tiny case does that)
        out.append(_case_input(f"size-{name}", command, _sub(base, old, new), key, memory=True))
    counts = [
        ("throws-1000", REFERENCE, "throw_angles: [0, 180, 180, 0]",
         "throw_angles: [" + ", ".join(["0"] * 1000) + "]", "crankshaft.throw_angles"),
        ("points-2000", REFERENCE, "# measurement_points:", "measurement_points: ["
         + ", ".join(f"{{name: p{i}, x: 1 mm}}" for i in range(2000)) + "]\n#",
         "measurement_points"),
        ("n_sets-1e6", INSTALLED, "n_sets: 3 ", "n_sets: 1000000 ", "boundary.bearings.n_sets"),
        ("load-cases-200", INSTALLED, "  compare_at: J2", "  compare_at: J2\n  cases: {"
         + ", ".join(f"L{i}: {{direction: both}}" for i in range(200)) + "}",
         "load_cases.cases"),
    ]  # fmt: skip
    for name, base, old, new, key in counts:
        out.append(_case_input(f"size-{name}", "check", _sub(base, old, new), key, memory=True))
    sweep = str(CASES / "counterweights.yaml")
    out.append(Hostile("size-workers-1e4", ("sweep", sweep, "-j", "10000", "--out", "{d}/out"),
                       {}, 2, sweep, "--workers", memory=True))  # fmt: skip
    tiny = _sub(TINY, "n_modes: 4", "n_modes: 100000")
    out.append(_case_input("size-n_modes-tiny", "check", tiny, "analysis.n_modes", memory=True))
    return out


# --- load cases and the pressure file -------------------------------------------------------

_HARMONIC = ("excitation: {{type: harmonic, rpm: {rpm}, pressure_trace: [[0, 1 bar], "
             "[90, 2 bar], [180, 60 bar], [360, 1 bar], [540, 1 bar]]}}")  # fmt: skip
_RANDOM = "excitation: {type: random, f_min: 1 Hz, f_max: 2000 Hz, df: 1 Hz}"


def load_inputs() -> list[Hostile]:
    out = []
    commands = itertools.cycle(("check", "firing", "run"))
    for name, rpm in (("inf", "inf rpm"), ("overflow", "1e400 rpm"), ("yaml-inf", ".inf"),
                      ("negative", "-3000"), ("zero", "0 rpm"), ("nan", ".nan"),
                      ("bool", "true"), ("hz-overflow", "1e999 Hz")):  # fmt: skip
        text = _sub(INSTALLED, _RANDOM, _HARMONIC.format(rpm=rpm))
        out.append(_case_input(f"rpm-{name}", next(commands), text, "load_cases.excitation.rpm"))
    for name, new, key in (
        ("psd-negative", "table: [[1 Hz, 1], [1000 Hz, -1], [2000 Hz, 1]]",
         "load_cases.excitation"),
        ("psd-inf", "table: [[1 Hz, 1], [1000 Hz, .inf], [2000 Hz, 1]]",
         "load_cases.excitation.table[1][1]"),
        ("df-zero", "df: 0 Hz", "load_cases.excitation.df"),
    ):  # fmt: skip
        text = _sub(INSTALLED, "df: 1 Hz}", ("df: 1 Hz, " if "table" in new else "") + new + "}")
        if name == "df-zero":
            text = _sub(INSTALLED, "df: 1 Hz", new)
        out.append(_case_input(f"load-{name}", next(commands), text, key))
    return out + _pressure_file_inputs()


_TRACE_KEY = "load_cases.excitation.pressure_file"
_CYCLE = "0,1\n180,{peak}\n360,2\n540,1\n"  # a (coarse) four-stroke trace
_FINE = "".join(f"{a},{1 + 59 * max(0.0, 1 - abs(a - 360) / 90):.6g}\n" for a in range(0, 720, 30))


def _dropout() -> tuple[str, str]:
    """The bundled trace (1° steps) with its peak sample read as 0 bar; what the line says."""
    lines = (CASES / "i4_pressure_trace.csv").read_text(encoding="utf-8").splitlines()
    rows = [k for k, t in enumerate(lines) if t[:1].isdigit()]
    k = max(rows, key=lambda k: float(lines[k].split(",")[1]))
    lines[k] = lines[k].split(",")[0] + ",0"
    return "\n".join(lines) + "\n", f"p.csv:{k + 1}: pressure: 0 bar is a single point"


PRESSURE_FILES: dict[str, tuple[str | bytes | None, str]] = {  # content, what the line says
    "missing": (None, "p.csv: no such file"),
    "header-only": ("angle,pressure\n", "p.csv: 0 numeric rows"),
    "one-column": ("angle,pressure\n0\n90\n180\n360\n", "p.csv:2: (row): expected two"),
    "text-cell": ("0,1\n90,x\n180,60\n360,1\n", "p.csv:2: pressure: expected a number"),
    "latin-1": (b"# crank angle \xb0, bar\n0,1\n90,2\n180,60\n360,1\n", "p.csv:1: (file): "),
    "inf": ("0,1\n90,inf\n180,60\n360,1\n", "p.csv:2: pressure: must be a finite"),
    "negative": ("0,1\n90,-2\n180,60\n360,1\n", "p.csv:2: pressure: -2 bar: must be"),
    "three-rows": ("0,1\n90,2\n180,60\n", "p.csv: 3 numeric rows"),
    "decreasing": ("0,1\n90,2\n80,60\n360,1\n", "p.csv:3: angle: crank angle 80 does not"),
    "half-cycle": ("0,1\n90,2\n180,60\n360,1\n", "p.csv: the trace covers 0…360 degrees"),
    "over-cycle": ("0,1\n180,60\n360,2\n721,1\n", "p.csv: the crank angles span 721"),
    "spike": (_FINE.replace("\n90,1\n", "\n90,1e300\n"), "p.csv:4: pressure: 1e+300 bar is"),
    "dropout": _dropout(),
    "peak-mpa": (_CYCLE.format(peak=600), "p.csv:2: pressure: the trace's peak 600 bar"),
    "peak-low": ("0,0.1\n180,0.6\n360,0.2\n540,0.1\n", "p.csv:2: pressure: the trace's peak 0.6"),
}  # fmt: skip


def _pressure_file_inputs() -> list[Hostile]:
    """Bad pressure files: one line at the case key, then the file's own line."""
    out = []
    commands = itertools.cycle(("check", "firing", "run"))
    harmonic = "excitation: {type: harmonic, rpm: 3000, pressure_file: p.csv}"
    for name, (content, says) in PRESSURE_FILES.items():
        files: dict[str, str | bytes] = {"case.yaml": _sub(INSTALLED, _RANDOM, harmonic)}
        if content is not None:
            files["p.csv"] = content
        command = next(commands)
        out.append(Hostile(f"pressure-file-{name}", (command, "{d}/case.yaml",
                           *CASE_COMMANDS[command]), files, 2, "case.yaml", _TRACE_KEY,
                           says=says))  # fmt: skip
    for name, value, says in (("directory", ".", ".: is a directory"),
                              ("absent-dir", "no/p.csv", "no/p.csv: no such file")):  # fmt: skip
        text = _sub(INSTALLED, _RANDOM, harmonic.replace("p.csv", value))
        out.append(_case_input(f"pressure-file-{name}", next(commands), text, _TRACE_KEY,
                               says=says))  # fmt: skip
    return out + _trace_inputs()


def _trace_inputs() -> list[Hostile]:
    """Implausible inline traces and cycles: one line at the trace's own item."""
    trace = "pressure_trace: [[0, 1 bar], [180, 60 bar], [360, 2 bar], [540, 1 bar]]"
    spiky = ", ".join(f"[{a}, {1 + a / 60:g} bar]" for a in range(0, 720, 60))
    out = []
    for name, new, key, says in (
        ("half", trace.replace("[180, 60 bar]", "[90, 2 bar], [180, 60 bar]").replace(
            ", [540, 1 bar]", ""), "load_cases.excitation.pressure_trace",
         "covers 0…360 degrees of the 720-degree cycle"),
        ("plain-pa", "pressure_trace: [[0, 1], [180, 60], [360, 2], [540, 1]]",
         "load_cases.excitation.pressure_trace[1]", "plain numbers are Pa"),
        ("spike", "pressure_trace: [" + spiky.replace("[300, 6 bar]", "[300, 9e9 bar]") + "]",
         "load_cases.excitation.pressure_trace[5]", "a single point far from its neighbours"),
        ("strokes", trace + ", strokes: 2", "load_cases.excitation.strokes", "four-stroke"),
    ):  # fmt: skip
        text = _sub(INSTALLED, _RANDOM, "excitation: {type: harmonic, rpm: 3000, " + new + "}")
        out.append(_case_input(f"trace-{name}", "check", text, key, says=says))
    return out


# --- valid hostile input: must run (exit 0) and print user text as written ----------------

_MARKUP = "[bold]I4[/] [/] [red]x[/red] \\[y]"


def valid_inputs() -> list[Hostile]:
    name = "name: I4 reference crankshaft, free-free"
    texts = {
        "bom": "\ufeff" + REFERENCE,
        "crlf": REFERENCE.replace("\n", "\r\n"),
        "bom-crlf": "\ufeff" + REFERENCE.replace("\n", "\r\n"),
        "odd-space-comment": _sub(
            REFERENCE, "# Young's modulus", "# Young\u2019s\u00a0\u200dmodulus"
        ),
        "markup-name": _sub(REFERENCE, name, f"name: '{_MARKUP}'"),
        "unicode-name": _sub(
            REFERENCE,
            name,
            'name: "Kurbelwelle \u00e4\u00f6\u00fc \u2014 '
            '\u0645\u0631\u0641\u0642 \u200b\u200d \U0001f697 \u00b5\u00b0"',
        ),
        "control-chars": _sub(REFERENCE, name, 'name: "bell\\a and escape\\e[31m red"'),
        "trailing-space": REFERENCE.replace("\n", "   \n"),
        "no-final-newline": REFERENCE.rstrip("\n"),
        "quoted-numbers": _sub(REFERENCE, "n_modes: 10 ", "n_modes: 0x0A "),
    }
    out = [Hostile(f"valid-{k}", ("check", "{d}/case.yaml"), {"case.yaml": v}, 0)
           for k, v in texts.items()]  # fmt: skip
    tiny = _sub(TINY, "name: tiny one-throw crank", f"name: '{_MARKUP}'")
    out.append(Hostile("valid-markup-modal", ("modal", "{d}/case.yaml", "--out", "{d}/out"),
                       {"case.yaml": tiny}, 0, stdout=_MARKUP))  # fmt: skip
    return out


# --- --out checked before any work --------------------------------------------------------

OUT_COMMANDS: dict[str, tuple[str, ...]] = {
    "modal": ("modal", "{case}"),
    "frf": ("frf", "{case}", "--no-plots"),
    "firing": ("firing", "{case}", "--no-plots"),
    "run": ("run", "{case}", "--no-plots"),
    "correlate": ("correlate", "{case}", "--test", str(TEST_MODES), "--no-plots"),
    "update": ("update", "{case}", "--test", str(TEST_MODES), "-p", "crankshaft.webs.thickness"),
    "sweep": ("sweep", str(CASES / "counterweights.yaml")),
    "plot": ("plot", "{d}/some.h5"),
}
OUTS = {
    "existing-file": "{d}/afile",
    "below-a-file": "{d}/afile/sub",
    "not-writable": "/proc/crankfe-out",
}


def out_inputs() -> list[Hostile]:
    out = []
    for (cname, args), (oname, target) in itertools.product(OUT_COMMANDS.items(), OUTS.items()):
        full = tuple(a.replace("{case}", str(CASES / "i4_installed.yaml")) for a in args)
        files = {"afile": "x", "some.h5": "not hdf5"}
        out.append(Hostile(f"out-{cname}-{oname}", (*full, "--out", target), files, 2,
                           target, "--out"))  # fmt: skip
    return out


# --- sweep files ----------------------------------------------------------------------------

_SWEEP = _sub(SWEEP, "base_case: i4_installed.yaml", f"base_case: {CASES / 'i4_installed.yaml'}")
SWEEPS: dict[str, tuple[str, str]] = {
    "empty": (_SWEEP.split("\nsteps:")[0] + "\n", "steps"),
    "impossible-variant": (_sub(_SWEEP, "change: [{counterweight_extent: 5 mm}]",
                                "change: [{counterweight_extent: -45 mm}]"),
                           "variants[0].change[0].counterweight_extent"),
    "impossible-step": (_sub(_SWEEP, "[{webs: [2, 3, 6, 7], mass: 80 g, centroid_radius: 60 mm}]",
                             "[{webs: [2], thickness: -19 mm}]"),
                        "steps[1].change[0].thickness"),
    "negative-mass": (_sub(_SWEEP, "change: [{webs: [1], mass: 80 g, centroid_radius: 60 mm}]",
                           "change: [{webs: [1], mass: -1 kg, centroid_radius: 60 mm}]"),
                      "variants[1].change[0].mass"),
    "impossible-grid": (_sub(_SWEEP, "centroid_radius: [50 mm, 65 mm]",
                             "centroid_radius: [50 mm]\n  counterweight_extent: [-1 m]"),
                        "grid.counterweight_extent"),
    "huge-variant": (_sub(_SWEEP, "change: [{counterweight_extent: 5 mm}]",
                          "change: [{width: 10 km}]"), "variants[0]"),
    "no-web-99": (_sub(_SWEEP, "webs: [1, 4, 5, 8]\n  mass", "webs: [99]\n  mass"), "grid.webs"),
    "target-J9": (_sub(_SWEEP, "target: J2", "target: J9"), "target"),
    "load-case-LC9": (_sub(_SWEEP, "load_case: LC3", "load_case: LC9"), "load_case"),
    "typo-key": (_sub(_SWEEP, "variants:", "varients:"), "varients"),
    "grid-literal": (_sub(_SWEEP, "webs: [1, 4, 5, 8]\n  mass", "webs: alll\n  mass"), "grid.webs"),
    "bool-mass": (_sub(_SWEEP, "mass: [40 g, 120 g, 160 g]", "mass: [true]"), "grid.mass[0]"),
    "laughs": (_SWEEP + _LAUGHS, "(yaml)"),
    "no-base": (_sub(_SWEEP, str(CASES / "i4_installed.yaml"), "nowhere.yaml"), "base_case"),
    "cw-on-rectangle": (_sub(_SWEEP, "change: [{counterweight_extent: 5 mm}]",
                             "change: [{counterweight: {radius: 90 mm}}]"),
                        "variants[0].change[0].counterweight"),
}  # fmt: skip
_FAN_SWEEP = _sub(FAN_SWEEP, "base_case: i4_fan_installed.yaml",
                  f"base_case: {CASES / 'i4_fan_installed.yaml'}")  # fmt: skip
_FAN_CHANGE = "change: [{webs: [1, 4, 5, 8], counterweight: {radius_change: 5 mm}}]"
SWEEPS.update({
    "fan-radius-short": (_sub(_FAN_SWEEP, _FAN_CHANGE, _FAN_CHANGE.replace("5 mm", "-50 mm")),
                         "steps[0].change[0].counterweight.radius_change"),
    "fan-radius-inf": (_sub(_FAN_SWEEP, _FAN_CHANGE, _FAN_CHANGE.replace("5 mm", ".inf")),
                       "steps[0].change[0].counterweight.radius_change"),
    "fan-angle-360": (_sub(_FAN_SWEEP, "{half_angle_change: 10}", "{half_angle_change: 360}"),
                      "steps[1].change[0].counterweight.half_angle_change"),
    "fan-add-no-angle": (_sub(_FAN_SWEEP, "radius: 85 mm, half_angle: 70, thickness: 15 mm",
                              "radius: 85 mm"), "steps[2].change[0].counterweight"),
    "fan-radius-huge": (_sub(_FAN_SWEEP, _FAN_CHANGE, _FAN_CHANGE.replace("5 mm", "1e300 m")),
                        "steps[0].change[0].counterweight.radius_change"),
    "fan-width": (_sub(_FAN_SWEEP, _FAN_CHANGE, "change: [{webs: [1], width: 5 mm}]"),
                  "steps[0].change[0].width"),
    "fan-typo": (_sub(_FAN_SWEEP, "radius_change: 5 mm", "radius_chnge: 5 mm"),
                 "steps[0].change[0].counterweight.radius_chnge"),
})  # fmt: skip


def sweep_inputs() -> list[Hostile]:
    out = [Hostile(f"sweep-{name}", ("sweep", "{d}/sw.yaml", "--out", "{d}/out"),
                   {"sw.yaml": text}, 2, "sw.yaml", key)
           for name, (text, key) in SWEEPS.items()]  # fmt: skip
    bad_base = _sub(_SWEEP, str(CASES / "i4_installed.yaml"), "base.yaml")
    base = _sub(INSTALLED, "crank_radius: 43 mm", "crank_radius: 1e999 mm")
    out.append(Hostile("sweep-bad-base-case", ("sweep", "{d}/sw.yaml", "--out", "{d}/out"),
                       {"sw.yaml": bad_base, "base.yaml": base}, 2, "base.yaml",
                       "crankshaft.crank_radius"))  # fmt: skip
    return out


# --- result files (show, plot) and test files (correlate, update) ---------------------------

RESULT_FILES: dict[str, str | bytes | None] = {
    "missing": None, "empty": b"", "text": "not hdf5\n", "binary": bytes(range(256)),
    "hdf5-signature-only": b"\x89HDF\r\n\x1a\n" + b"\0" * 100,
}  # fmt: skip


def result_inputs() -> list[Hostile]:
    out = []
    for (name, content), command in itertools.product(RESULT_FILES.items(), ("show", "plot")):
        files = {} if content is None else {"r.h5": content}
        extra = ("--out", "{d}/out") if command == "plot" else ()
        out.append(Hostile(f"{command}-{name}", (command, "{d}/r.h5", *extra), files, 2,
                           "r.h5", "(file)"))  # fmt: skip
    out += [Hostile(f"{c}-directory", (c, "{d}"), {}, 2, "{d}", "(file)") for c in ("show", "plot")]
    out += [Hostile(f"{c}-fifo", (c, "{d}/r.h5"), {"r.h5": FIFO}, 2, "r.h5", "(file)")
            for c in ("show", "plot")]  # fmt: skip
    return out


TEST_FILES: dict[str, tuple[str, str | bytes, str]] = {  # file name, content, key
    "csv-text-frequency": ("t.csv", "mode,frequency_Hz\n1,335\n2,abc\n", "frequency_Hz"),
    "csv-latin-1": ("t.csv", b"mode,frequency_Hz,family\n1,335,in-plane\n2,460,\xdf\n", "(file)"),
    "csv-inf": ("t.csv", "mode,frequency_Hz\n1,335\n2,inf\n", "frequency_Hz"),
    "csv-shape-text": ("t.csv", "mode,frequency_Hz,J1:uy\n1,335,0.5\n2,460,x\n", "J1:uy"),
    "csv-no-column": ("t.csv", "mode,freq\n1,335\n", "frequency_Hz"),
    "csv-header-only": ("t.csv", "mode,frequency_Hz\n", "(file)"),
    "yaml-laughs": ("t.yaml", "modes: [{frequency: 335 Hz}]\n" + _LAUGHS, "(yaml)"),
    "yaml-bool": ("t.yaml", "modes: [{frequency: true}]\n", "modes[0].frequency"),
}  # fmt: skip


def test_file_inputs() -> list[Hostile]:
    out = []
    commands = itertools.cycle(("correlate", "update"))
    for name, (fname, content, key) in TEST_FILES.items():
        command = next(commands)
        extra = ("-p", "crankshaft.webs.thickness") if command == "update" else ("--no-plots",)
        out.append(Hostile(f"test-{name}", (command, "{d}/case.yaml", "--test", f"{{d}}/{fname}",
                           *extra, "--out", "{d}/out"), {"case.yaml": TINY, fname: content}, 2,
                           fname, key))  # fmt: skip
    return out


def plausible_inputs() -> list[Hostile]:
    """Unit slips (issue 25): lengths against the crank, unknown units, a tab; on every
    command that reads a case."""
    commands = itertools.cycle(CASE_COMMANDS)
    tab = _sub(INSTALLED, "\n  throw_angles:", "\n\tthrow_angles:")
    out = [
        _case_input(
            f"plausible-journal-{name}",
            next(commands),
            _sub(INSTALLED, "    length: 24 mm", f"    length: {v}"),
            "crankshaft.journals.length",
            says=says,
        )
        for name, v, says in (
            ("um", "24 um", "24 um: did you mean 24 mm?"),
            ("2mm", "2 mm", "journal 2: 2 mm: did you mean 2 cm?"),
            ("0.01mm", "0.01 mm", "0.01 mm: did you mean 0.01 m?"),
            ("plain", "24", "24 (plain numbers are metres): did you mean"),
        )
    ]
    out += [
        _case_input("plausible-crank-radius-plain", next(commands),
                    _sub(INSTALLED, "crank_radius: 43 mm", "crank_radius: 43"),
                    "crankshaft.crank_radius", says="did you mean 43 mm?"),
        _case_input("plausible-pin-um", next(commands),
                    _sub(INSTALLED, "diameter: 48 mm", "diameter: 48 um"),
                    "crankshaft.pins.diameter", says="48 um: did you mean 48 mm?"),
        _case_input("plausible-cg-plain", next(commands),
                    _sub(INSTALLED, "cg: [220 mm,", "cg: [220,"), "boundary.block.cg[0]",
                    says="did you mean 220 mm?"),
        _case_input("plausible-unit-Gpa", next(commands),
                    _sub(INSTALLED, "E: 210 GPa", "E: 210 Gpa"), "material.E",
                    says="(did you mean 'GPa'?)"),
        _case_input("plausible-unit-MM", next(commands),
                    _sub(INSTALLED, "width: 80 mm", "width: 80 MM"), "crankshaft.webs.width",
                    says="(did you mean 'mm'?)"),
        _case_input("plausible-tab", next(commands), tab, "(yaml)",
                    says="a tab in the indentation"),
    ]  # fmt: skip
    return out + edge_inputs()


def edge_inputs() -> list[Hostile]:
    """Command edges (issue 25): an evaluation limit below one step, a run-up of a case
    without one (no load cases; load cases without a runup)."""
    update = ("update", "{d}/case.yaml", "--test", str(TEST_MODES), "-p",
              "crankshaft.webs.thickness", "--max-evals", "1", "--out", "{d}/out")  # fmt: skip
    return [
        Hostile("edge-update-max-evals-1", update, {"case.yaml": TINY}, 2, "case.yaml",
                "--max-evals", says="at least 2 model evaluations"),
        Hostile("edge-runup-no-load-cases", ("runup", "{d}/case.yaml", "--out", "{d}/out"),
                {"case.yaml": REFERENCE}, 2, "case.yaml", "load_cases",
                says="e.g. load_cases: {bore: 86 mm, excitation: {type: harmonic"),
        Hostile("edge-runup-no-runup", ("runup", "{d}/case.yaml", "--out", "{d}/out"),
                {"case.yaml": INSTALLED}, 2, "case.yaml", "load_cases.runup",
                says="missing: add under load_cases: runup: {rpm:"),
    ]  # fmt: skip


FIFO, SPARSE = b"\0fifo", b"\0sparse"  # file contents made specially by materialise()


def file_kind_inputs() -> list[Hostile]:
    """Case, sweep and side files that are no regular files, or too large."""
    out = []
    harmonic = "excitation: {type: harmonic, rpm: 3000, pressure_file: p.csv}"
    for (kind, content), command in zip(
        (("fifo", FIFO), ("sparse-20MB", SPARSE)), ("check", "modal"), strict=True
    ):
        out.append(_case_input(f"file-case-{kind}", command, content, "(file)"))
        out.append(Hostile(f"file-sweep-{kind}", ("sweep", "{d}/sw.yaml", "--out", "{d}/out"),
                           {"sw.yaml": content}, 2, "sw.yaml", "(file)"))  # fmt: skip
        files = {"case.yaml": _sub(INSTALLED, _RANDOM, harmonic), "p.csv": content}
        says = "p.csv: not a regular file" if content == FIFO else "p.csv:1: (row): "  # NULs
        out.append(Hostile(f"file-pressure-{kind}", ("firing", "{d}/case.yaml", "--out",
                           "{d}/out"), files, 2, "case.yaml", _TRACE_KEY, says=says))  # fmt: skip
    out.append(Hostile("file-case-device", ("check", "/dev/zero"), {}, 2, "/dev/zero", "(file)"))
    out.append(Hostile("file-case-directory", ("modal", "{d}"), {}, 2, "{d}", "(file)"))
    out.append(Hostile("file-case-missing", ("run", "{d}/no.yaml"), {}, 2, "no.yaml", "(file)"))
    return out


def battery() -> list[Hostile]:
    """Every input of the battery."""
    return [*value_inputs(), *damper_inputs(), *shape_inputs(), *yaml_inputs(), *size_inputs(),
            *load_inputs(), *valid_inputs(), *out_inputs(), *sweep_inputs(), *result_inputs(),
            *test_file_inputs(), *file_kind_inputs(), *plausible_inputs()]  # fmt: skip


# --- running one input and judging it ------------------------------------------------------

ONE_LINE = re.compile(r"^(?P<file>[^\n]+?):(?P<line>\d+): (?P<key>\S+?): (?P<what>[^\n]+)\n$")
TIME_LIMIT_S = 10.0


def materialise(h: Hostile, d: Path) -> list[str]:
    """Write ``h``'s files into ``d``; its command line with {d} filled in."""
    for name, content in h.files.items():
        if content == FIFO:
            os.mkfifo(d / name)  # reading it would block for ever
        elif content == SPARSE:
            with open(d / name, "wb") as fh:  # 20 MB of NUL bytes, no disk used
                fh.truncate(20 * 1024**2)
        else:
            (d / name).write_bytes(content.encode("utf-8") if isinstance(content, str) else content)
    return [a.replace("{d}", str(d)) for a in h.args]


def run_one(h: Hostile, d: Path):  # type: ignore[no-untyped-def]
    """(CliRunner result, seconds) of ``h`` run in-process in directory ``d``."""
    import time

    import typer.testing

    from crankfe import cli

    args = materialise(h, d)
    build = typer.testing._get_command  # the click command, built once: 15 ms per input
    typer.testing._get_command = lambda app: (
        _COMMANDS.get(id(app)) or _COMMANDS.setdefault(id(app), build(app))
    )
    t0 = time.perf_counter()
    try:
        result = typer.testing.CliRunner().invoke(cli.app, args, prog_name="crankfe")
    finally:
        typer.testing._get_command = build
    return result, time.perf_counter() - t0


_COMMANDS: dict[int, object] = {}


def verdict(h: Hostile, d: Path, result, seconds: float) -> str | None:  # type: ignore[no-untyped-def]
    """What is wrong with the outcome of ``h`` (None: as required)."""
    out = result.stdout + result.stderr
    if result.exception is not None and not isinstance(result.exception, SystemExit):
        return f"raised {type(result.exception).__name__}: {result.exception}"
    if "Traceback" in out:
        return "printed a traceback"
    if seconds > TIME_LIMIT_S:
        return f"took {seconds:.1f} s"
    if result.exit_code != h.code:
        return f"exit {result.exit_code}, expected {h.code}: {out[-300:]!r}"
    if h.code == 0:
        return None if h.stdout is None or h.stdout in result.stdout else "user text altered"
    return _judge_error(h, d, result)


def _judge_error(h: Hostile, d: Path, result) -> str | None:  # type: ignore[no-untyped-def]
    match = ONE_LINE.match(result.stderr)
    if match is None:
        return f"not one located line: {result.stderr!r}"
    want = (h.file or "").replace("{d}", str(d))
    want = want if want.startswith("/") else str(d / want)
    if match["file"] != want:
        return f"error names {match['file']}, expected {want}"
    if h.key is not None and match["key"] != h.key:
        return f"error key {match['key']!r}, expected {h.key!r}: {result.stderr!r}"
    if h.says is not None and h.says not in match["what"]:
        return f"error does not say {h.says!r}: {result.stderr!r}"
    if result.stdout:
        return f"printed on stdout: {result.stdout[:200]!r}"
    left = sorted(p.name for p in d.iterdir() if p.name not in h.files)
    return f"left files behind: {left}" if left else None
