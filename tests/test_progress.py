"""Progress reporting (issue 8, item 5): the core's stages in order, silence by default,
when piped and with --quiet, rows on a terminal only.  Condensation, eigen-solves and
sweep variants are faked or tiny: no 3D part is condensed here."""

from __future__ import annotations

import dataclasses
import itertools
import math
import os
import subprocess
import sys
import textwrap
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
from _crankfe_io_fakes import fake_model, fake_result
from typer.testing import CliRunner

from crankfe import cli
from crankfe.api.study import Study
from crankfe.cli import progress as cli_progress
from crankfe.core.runtime import progress
from crankfe.core.runtime.progress import Stage, reporting, stage

ROOT = Path(__file__).resolve().parent.parent
REFERENCE = ROOT / "cases" / "i4_reference.yaml"


class Recorder:
    """A reporter that keeps (event, label, done, total, detail) of every call."""

    def __init__(self) -> None:
        self.events: list[tuple[str, str, int, int | None, str]] = []

    def _keep(self, event: str, s: Stage) -> None:
        self.events.append((event, s.label, s.done, s.total, s.detail))

    def begin(self, stage: Stage) -> None:
        self._keep("begin", stage)

    def update(self, stage: Stage) -> None:
        self._keep("update", stage)

    def end(self, stage: Stage) -> None:
        self._keep("end", stage)

    def of(self, label: str) -> list[tuple[str, int, int | None, str]]:
        return [(e, d, t, x) for e, lab, d, t, x in self.events if lab == label]


# --- the core API ------------------------------------------------------------------------


def test_silent_by_default_and_restored_after_a_block() -> None:
    assert progress.current() is None
    s = stage("anything", total=3)
    assert s is stage("other")  # one shared do-nothing stage: nothing is made
    with s:
        s.note("x")
        s.advance(2, detail="y")
    assert (s.done, s.detail) == (0, "")
    rec = Recorder()
    with reporting(rec):
        assert progress.current() is rec
        with reporting(None):
            assert progress.current() is None
        assert progress.current() is rec
    assert progress.current() is None


def test_stages_nest_and_end_when_the_work_fails() -> None:
    rec = Recorder()
    with reporting(rec), pytest.raises(ZeroDivisionError), stage("outer", total=2, done=1) as s:
        with stage("inner", detail="first"):
            pass
        s.advance(detail="half")
        with stage("inner"):
            _ = 1 / 0
    assert rec.events == [
        ("begin", "outer", 1, 2, ""),
        ("begin", "inner", 0, None, "first"),
        ("end", "inner", 0, None, "first"),
        ("update", "outer", 2, 2, "half"),
        ("begin", "inner", 0, None, ""),
        ("end", "inner", 0, None, ""),
        ("end", "outer", 2, 2, "half"),
    ]


@pytest.mark.skipif(not hasattr(os, "fork"), reason="needs fork")
def test_a_forked_child_reports_nothing() -> None:
    read, write = os.pipe()
    with reporting(Recorder()):
        pid = os.fork()
        if pid == 0:  # the child
            os.write(write, b"silent" if progress.current() is None else b"reporter")
            os._exit(0)
        os.waitpid(pid, 0)
    assert os.read(read, 16) == b"silent"


# --- the slow code paths -----------------------------------------------------------------


def _fake_condensation(monkeypatch: pytest.MonkeyPatch) -> list[object]:
    """Replace condensation by identity matrices of the right size; returns the specs."""
    import crankfe.core.model.placement as placement
    from crankfe.core.elements.interface import n_extra
    from crankfe.core.reduction.web import WebSpec

    seen: list[object] = []

    def condensed(spec, condense):  # type: ignore[no-untyped-def]
        seen.append(spec)
        ne = n_extra(spec.interface_degree)
        n = 18 + 2 * ne + spec.n_modes if isinstance(spec, WebSpec) else 12 + 2 * ne
        return np.eye(n), np.eye(n)

    monkeypatch.setattr(placement, "condensed", condensed)
    return seen


def test_condensing_reports_each_distinct_part_once(monkeypatch: pytest.MonkeyPatch) -> None:
    """Two cranks with their own web thickness: two distinct webs (webs 1, 2 and 3, 4),
    each condensed and reported once, named by the webs it serves (issue 25: was "web 1
    of 2 (web1, web2)", and "web1 … web8" for webs 1, 4, 5, 8); then the distinct
    segments."""
    from crankfe.core.geometry.geometry import Crankshaft, Cylinder, Material, Throw, Web
    from crankfe.core.model.build import build_model
    from crankfe.core.model.supports import MeshControl, Supports

    seen = _fake_condensation(monkeypatch)
    throws = tuple(
        Throw(math.radians(a), Cylinder(0.040, 0.022), w, w)
        for a, w in ((0, Web(0.015, 0.062, 0.025, 0.040)), (180, Web(0.018, 0.062, 0.025, 0.040)))
    )
    crank = Crankshaft(Material(210e9, 0.3, 7850.0), 0.035, (Cylinder(0.045, 0.02),) * 3, throws)
    rec = Recorder()
    with reporting(rec):
        model = build_model(crank, Supports(), MeshControl(0.01, 0.0075))
    assert len(model.superelements) > 4 and len(set(seen)) == len(seen)
    events = rec.of("condensing")
    n = len(seen)
    assert events[0] == ("begin", 0, n, "") and events[-1][0] == "end"
    notes = [x for e, d, _t, x in events if e == "update" and x][::2]
    assert notes[:2] == ["webs 1, 2", "webs 3, 4"]  # the count (1/n) is the stage's own
    assert all(x.startswith(("segment ", "segments ")) for x in notes[2:])
    assert len(notes) == n
    assert [d for e, d, _t, _x in events if e == "update"][1::2] == list(range(1, n + 1))
    assert [lab for _e, lab, *_ in rec.events] == ["condensing"] * len(rec.events)


def test_modes_and_frf_stages() -> None:
    """A free steel shaft (beams only): the eigen-solve is the stage "modes"; a direct FRF
    advances per batch of frequencies, a modal one is one stage."""
    from crankfe.core.dynamics.frf import Damping, frf_direct, frf_modal
    from crankfe.core.dynamics.modal import ModalSettings, solve_modes
    from crankfe.core.geometry.geometry import Material
    from crankfe.core.geometry.sections import round_section
    from crankfe.core.model.assembly import assemble
    from crankfe.core.model.model import FEModel

    steel = Material(210e9, 0.3, 7850.0)
    n = 10
    nodes = np.array([[x, 0.0, 0.0] for x in np.linspace(0.0, 0.5, n + 1)])
    model = FEModel(steel, nodes, np.array([[i, i + 1] for i in range(n)]), np.zeros(n, int),
                    np.tile([0.0, 1.0, 0.0], (n, 1)), (round_section("d40", 0.04, 0.3),),
                    (), (), (), (), planar=True)  # fmt: skip
    rec = Recorder()
    f = np.linspace(10.0, 500.0, 7)
    with reporting(rec):
        modes = solve_modes(model, ModalSettings(n_modes=2), free=True)
        mats = assemble(model)
        frf_direct(model, mats, f, np.array([1]), np.array([1, 7]), Damping(loss_factor=0.02))
        frf_modal(model, mats, modes, f, np.array([1]), np.array([1, 7]), Damping(0.01))
    assert rec.events[:2] == [("begin", "modes", 0, None, "(66 DOF)"),
                              ("end", "modes", 0, None, "(66 DOF)")]  # fmt: skip
    frf = rec.of("FRF")
    assert frf[0] == ("begin", 0, 7, "direct")
    assert [d for e, d, *_ in frf if e == "update"] == [7]  # one batch of frequencies
    assert frf[-2:] == [("begin", 0, None, "modal, 7 frequencies"),
                        ("end", 0, None, "modal, 7 frequencies")]  # fmt: skip


def test_firing_reports_each_load_case(monkeypatch: pytest.MonkeyPatch) -> None:
    from crankfe.studies import pipeline

    done: list[str] = []
    monkeypatch.setattr(pipeline, "crank_info", lambda case: None)
    monkeypatch.setattr(pipeline, "force_spectrum", lambda lc, loads, info: lc.name)
    monkeypatch.setattr(pipeline, "journal_response",
                        lambda model, mats, modes, f, *a: done.append(f) or f)  # fmt: skip
    loads = SimpleNamespace(cases=[SimpleNamespace(name=n) for n in ("LC1", "LC2", "LC3")])
    case = SimpleNamespace(load_cases=loads, damping=None, free=True)
    rec = Recorder()
    with reporting(rec):
        study = pipeline.run_firing(case, SimpleNamespace(named_points=()), object(), object())
    assert done == ["LC1", "LC2", "LC3"] and study.responses == ("LC1", "LC2", "LC3")
    assert rec.events == [("begin", "load case", 0, 3, "")] + [
        ev
        for k, lc in enumerate(("LC1", "LC2", "LC3"))
        for ev in (("update", "load case", k, 3, lc), ("update", "load case", k + 1, 3, lc))
    ] + [("end", "load case", 3, 3, "LC3")]


class _Store:
    """Holds plain fields per variant, as :class:`crankfe.io.results_firing.SweepStore`."""

    def __init__(self, finished: dict[str, object]) -> None:
        self.rows = {k: dataclasses.asdict(v) for k, v in finished.items()}  # type: ignore[call-overload]

    def finished(self) -> dict[str, object]:
        return dict(self.rows)

    def write(self, r) -> None:  # type: ignore[no-untyped-def]
        self.rows[r.name] = dataclasses.asdict(r)


def _evaluate(plan, v):  # type: ignore[no-untyped-def]
    """A sweep variant's result at once (module level: forked workers unpickle it)."""
    from crankfe.core.dynamics.records import VariantResult

    return VariantResult(v.name, v.key, v.name != "c", rms=1.0)


@pytest.mark.parametrize("workers", [1, 2])
def test_sweep_counts_variants_done_of_all_in_the_parent(
    monkeypatch: pytest.MonkeyPatch, workers: int
) -> None:
    """Variants finished before count as done; each result arriving (from this process
    or a forked worker) advances the stage, whose detail names the last one."""
    from crankfe.studies import sweep as sw

    plan = sw.SweepPlan("p", Path("p.yaml"), Path("b.yaml"), "J2", "LC3", None, "radial",
                        None, None, tuple(sw.Variant(n) for n in "abcd"))  # fmt: skip

    fake = SimpleNamespace(quantity="acceleration", excitation="flat random band (test)")
    monkeypatch.setattr(sw, "context", lambda plan: fake)
    monkeypatch.setattr(sw, "evaluate", _evaluate)
    store = _Store({"a": _evaluate(plan, plan.variants[0])})
    rec = Recorder()
    with reporting(rec):
        res = sw.run_sweep(plan, store, workers=workers)
    assert [r.name for r in res.rows] == list("abcd")
    ev = rec.of("variants")
    assert ev[0] == ("begin", 1, 4, "") and ev[-1][:3] == ("end", 4, 4)
    updates = [(d, x) for e, d, _t, x in ev if e == "update"]
    assert [d for d, _ in updates] == [2, 3, 4]
    assert sorted(x for _, x in updates) == ["(last: b)", "(last: c, failed)", "(last: d)"]


# --- the command line --------------------------------------------------------------------


def test_progress_is_wanted_on_a_terminal_only() -> None:
    class Tty:
        def isatty(self) -> bool:
            return True

    class Closed:
        def isatty(self) -> bool:
            raise ValueError("I/O operation on closed file")

    assert cli_progress.wanted(False, Tty())  # type: ignore[arg-type]
    assert not cli_progress.wanted(True, Tty())  # type: ignore[arg-type]
    assert not cli_progress.wanted(False, Closed())  # type: ignore[arg-type]
    assert not cli_progress.wanted(False, object())  # type: ignore[arg-type]
    assert not cli_progress.wanted(False, open(os.devnull, "w"))  # noqa: SIM115


@pytest.fixture
def staged_core(monkeypatch: pytest.MonkeyPatch) -> list[object]:
    """modal without the core: a fake build that opens a stage, a fake eigen-solve;
    returns the reporter in use at build time, per run."""
    import crankfe.core.dynamics.modal as modal

    used: list[object] = []

    def build(self, condense=True):  # type: ignore[no-untyped-def]
        used.append(progress.current())
        with stage("condensing", total=1) as s:
            s.advance(detail="web 1 of 1 (fake)")
        return fake_model()

    monkeypatch.setattr(Study, "_build", build)
    monkeypatch.setattr(modal, "solve_modes", lambda *_, **__: fake_result(3))
    return used


runner = CliRunner()


def test_piped_or_quiet_the_output_is_unchanged(
    tmp_path: Path, staged_core: list[object], monkeypatch: pytest.MonkeyPatch
) -> None:
    """Not a terminal (CliRunner), --quiet, CRANKFE_QUIET=1: no reporter, nothing on
    stderr, the same stdout.  Forced on (as on a terminal), the reporter is installed for
    the command only, and its transient rows leave nothing in a file either."""
    out = str(tmp_path / "out")
    plain = runner.invoke(cli.app, ["modal", str(REFERENCE), "--out", out])
    assert plain.exit_code == 0, plain.output
    quiet = runner.invoke(cli.app, ["--quiet", "modal", str(REFERENCE), "--out", out])
    env = runner.invoke(cli.app, ["modal", str(REFERENCE), "--out", out],
                        env={"CRANKFE_QUIET": "1"})  # fmt: skip
    monkeypatch.setattr(cli_progress, "wanted", lambda quiet, stream=None: not quiet)
    forced = runner.invoke(cli.app, ["modal", str(REFERENCE), "--out", out])
    forced_quiet = runner.invoke(cli.app, ["-q", "modal", str(REFERENCE), "--out", out])
    for r in (quiet, env, forced, forced_quiet):
        assert r.exit_code == 0, r.output
        assert r.stdout == plain.stdout and r.stderr == "" == plain.stderr
    assert staged_core[:3] == [None, None, None] and staged_core[4] is None
    assert isinstance(staged_core[3], cli_progress.RichReporter)
    assert progress.current() is None  # uninstalled when the command ended


SCRIPT = """
import sys, time
from _crankfe_io_fakes import fake_model, fake_result
import crankfe.core.dynamics.modal as modal
from crankfe import cli
from crankfe.core.runtime.progress import stage

def build(self, condense=True):
    with stage("condensing", total=1) as s:
        s.note("web 1 of 1 (fake)")
        time.sleep(0.4)
        s.advance()
    return fake_model()

from crankfe.api.study import Study
Study._build = build
modal.solve_modes = lambda *_, **__: fake_result(3)
sys.argv = ["crankfe", *sys.argv[1:]]
cli.main()
"""


def _run(args: list[str], tty: bool) -> tuple[str, str]:
    """(stdout, stderr) of the CLI with a fake core; on a pseudo-terminal both are one."""
    env = dict(os.environ, PYTHONPATH=str(ROOT / "tests"), TERM="xterm", COLUMNS="100")
    env.pop("CRANKFE_QUIET", None)
    cmd = [sys.executable, "-c", textwrap.dedent(SCRIPT), *args]
    if not tty:
        p = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT, env=env, check=True)
        return p.stdout, p.stderr
    import pty
    import select

    master, slave = pty.openpty()
    proc = subprocess.Popen(cmd, stdin=slave, stdout=slave, stderr=slave, cwd=ROOT, env=env)
    os.close(slave)
    data = b""
    while select.select([master], [], [], 60)[0]:
        try:
            chunk = os.read(master, 65536)
        except OSError:  # the child closed the terminal
            break
        if not chunk:
            break
        data += chunk
    os.close(master)
    assert proc.wait(timeout=60) == 0, data.decode(errors="replace")
    return data.decode(errors="replace"), ""


@pytest.mark.skipif(sys.platform == "win32", reason="needs a pseudo-terminal")
def test_rows_on_a_terminal_only(tmp_path: Path) -> None:
    args = ["modal", str(REFERENCE), "--out", str(tmp_path)]
    shown, _ = _run(args, tty=True)
    assert "condensing web 1 of 1 (fake)" in shown
    assert "reading i4_reference.yaml" in shown
    assert "\x1b[2K" in shown  # the rows are erased again (transient)
    quiet, _ = _run(["-q", *args], tty=True)
    assert "condensing" not in quiet and "I4 reference" in quiet
    stdout, stderr = _run(args, tty=False)
    assert stderr == "" and "condensing" not in stdout
    assert stdout.splitlines()[-1] == f"wrote {tmp_path / 'i4_reference_modes.md'}"


# --- the ETA and the row's width (issue 25) ----------------------------------------------


def test_eta_counts_down_between_steps_and_never_grows_at_a_steady_rate() -> None:
    """Steps of 2 s each, 10 in all: sampled every 0.25 s over the run the ETA never
    increases (the old one, elapsed × left / done, grew between steps: 26 s read 3 s before
    the end), starts at 9 × 2 = 18 s after the first step and reads 2 s … 0 at the last.
    Reference: the arithmetic of a constant rate."""
    from crankfe.cli.progress import EtaClock

    clock, shown = EtaClock(10, 0, 0.0), []
    for k in range(1, 81):  # 0.25 … 20 s
        now = 0.25 * k
        if k % 8 == 0:  # step k // 8 completes
            clock = clock.advanced(k // 8, now)
        left = clock.left(now)
        if left is not None:
            shown.append(left)
    assert shown[0] == pytest.approx(18.0) and shown[-1] == 0.0
    assert all(b <= a + 1e-12 for a, b in itertools.pairwise(shown))


def test_eta_holds_while_a_step_overruns_and_ignores_cached_steps() -> None:
    """A step that takes longer than the rate: the ETA stops at τ·(steps left − 1), not 0;
    steps done before the stage began (a cache) give no rate."""
    from crankfe.cli.progress import ALPHA, EtaClock

    cached = EtaClock(5, 3, 100.0)
    assert cached.left(150.0) is None
    clock = cached.advanced(4, 101.0)  # 1 s for the one measured step: 1 left
    assert clock.left(101.5) == pytest.approx(0.5) and clock.left(500.0) == 0.0
    slow = EtaClock(4, 0, 0.0).advanced(1, 1.0).advanced(2, 4.0)  # 1 s, then 3 s
    tau = ALPHA * 3.0 + (1 - ALPHA) * 1.0
    assert slow.left(4.0) == pytest.approx(2 * tau)
    assert slow.left(100.0) == pytest.approx(tau)  # the work after the current step


@pytest.mark.parametrize("width", [80, 60, 200])
def test_a_row_fits_80_columns(width: int) -> None:
    """A V8's 16-web description on an 80-column (and a 60- and 200-column) terminal:
    one line per stage, none wider than min(width, 80); the description is cut with an
    ellipsis, the count and ETA stay whole.  Rendered by rich itself (a console on a
    string buffer)."""
    import io

    from rich.console import Console

    from crankfe.cli.progress import EtaClock, make_progress

    out = io.StringIO()
    con = Console(file=out, width=width, force_terminal=True, color_system=None)
    bar = make_progress(con)
    webs = "condensing webs " + ", ".join(str(k) for k in range(1, 17))
    bar.add_task(webs, total=16, completed=3, eta=EtaClock(16, 3, 0.0, 2.0))
    bar.add_task("reading v8_crossplane.yaml", total=None)
    con.print(bar.get_renderable())
    rows = out.getvalue().splitlines()
    assert len(rows) == 2 and max(len(r) for r in rows) <= min(width, 80)
    assert "…" in rows[0] and "3/16" in rows[0] and "ETA 0:00:" in rows[0]
