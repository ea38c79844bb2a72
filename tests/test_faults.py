"""Faults (issue 12): sweep workers die with a killed parent, Ctrl-C exits 130 with one line
saying what was kept and leaves no truncated file, outputs follow the user's umask.

References: prctl(2) PR_SET_PDEATHSIG; POSIX rename(2) atomicity; the shell convention
128 + signal number for a death by signal (SIGINT = 2 → 130); umask(2): a new file gets
0o666 & ~umask.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from _crankfe_io_fakes import fake_model, fake_result

from crankfe import cli
from crankfe.api.study import Study
from crankfe.cli.interrupt import EXIT_INTERRUPTED, run

ROOT = Path(__file__).resolve().parent.parent
REFERENCE = ROOT / "cases" / "i4_reference.yaml"

_ORPHANS = """
import os, sys, time

PARENT = os.getpid()

def slow(*_):
    if os.getpid() == PARENT:  # the sweep evaluates its first variant itself, then forks
        return None
    os.write(1, f"{os.getpid()}\\n".encode())  # one write: the two workers' lines stay apart
    time.sleep(60)

if sys.argv[1] == "sweep":  # the sweep's own pool: crankfe.studies.sweep._local
    from crankfe.studies import sweep
    sweep.evaluate = slow  # the workers inherit it (fork)
    list(sweep._local(None, ["a", "b", "c"], 3))  # 3: a pool of 2 beside this process
else:  # the portable parent check alone, without prctl
    from crankfe.core.runtime import orphan
    sys.platform = "portable"
    with orphan.worker_pool(2) as pool:
        [f.result() for f in [pool.submit(slow), pool.submit(slow)]]
"""


def _alive(pid: int) -> bool:
    """Running (a zombie waiting for its reaper counts as dead)."""
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except (OSError, IndexError):
        return False
    return state not in ("Z", "X")


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
def test_sweep_workers_die_with_a_killed_parent() -> None:
    """kill -9 of a process running sweep workers (crankfe.studies.sweep._local, 2 pool workers):
    both workers are gone within 3 s (before: alive minutes later, 100-150 MB each).
    Beside it, the worker pool with the Linux death signal disabled (the getppid() poll)."""
    procs = [subprocess.Popen([sys.executable, "-c", _ORPHANS, how], stdout=subprocess.PIPE,
                              text=True, cwd=ROOT) for how in ("sweep", "poll")]  # fmt: skip
    try:
        workers = [int(p.stdout.readline()) for p in procs for _ in range(2)]  # type: ignore[union-attr]
        assert all(_alive(w) for w in workers)
        for p in procs:
            p.send_signal(signal.SIGKILL)
            p.wait(timeout=5)
        deadline = time.monotonic() + 3.0
        while any(_alive(w) for w in workers) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert [w for w in workers if _alive(w)] == [], "orphaned sweep workers"
    finally:
        for p in procs:
            p.kill()
            p.wait()


@pytest.fixture
def fake_core(monkeypatch: pytest.MonkeyPatch) -> None:
    import crankfe.core.dynamics.modal as modal

    monkeypatch.setattr(Study, "_build", lambda self, condense=True: fake_model())
    monkeypatch.setattr(modal, "solve_modes", lambda *_, **__: fake_result(3))


def _interrupt(*_: object, **__: object) -> None:
    signal.raise_signal(signal.SIGINT)  # a real SIGINT, as from Ctrl-C


def _run(args: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    with pytest.raises(SystemExit) as exit_info:
        run(cli.app, args)
    return int(exit_info.value.code or 0), capsys.readouterr().err


def test_ctrl_c_while_writing_results_keeps_nothing(
    tmp_path: Path, fake_core: None, monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:  # fmt: skip
    """SIGINT while the results are being staged: exit 130, one line 'nothing was written',
    the output folder holds no file (no temporary left behind either)."""
    import crankfe.io.results as results

    monkeypatch.setattr(results, "modes_markdown", _interrupt)
    code, err = _run(["modal", str(REFERENCE), "--out", str(tmp_path / "o")], capsys)
    assert code == EXIT_INTERRUPTED
    assert err == "interrupted: nothing was written\n"
    out = tmp_path / "o"
    assert not out.exists() or not any(out.iterdir())


def test_ctrl_c_after_the_results_names_what_was_kept(
    tmp_path: Path, fake_core: None, monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:  # fmt: skip
    """SIGINT after the three result files are complete (while printing the table): exit
    130 and one line listing exactly those files, which are whole (the HDF5 file opens)."""
    import crankfe.cli.printing as printing

    monkeypatch.setattr(printing, "print_modes", _interrupt)
    out = tmp_path / "o"
    code, err = _run(["modal", str(REFERENCE), "--out", str(out)], capsys)
    assert code == EXIT_INTERRUPTED and err.count("\n") == 1
    names = ("i4_reference.h5", "i4_reference_modes.csv", "i4_reference_modes.md")
    assert err.startswith("interrupted: kept " + ", ".join(str(out / n) for n in names))
    assert sorted(p.name for p in out.iterdir()) == sorted(names)
    from crankfe.io.results import read_summary

    assert read_summary(out / "i4_reference.h5").n_dof == 18


class _Figure:
    """Stands in for a matplotlib figure: savefig writes 124 bytes, then Ctrl-C arrives."""

    def tight_layout(self) -> None:
        pass

    def savefig(self, path: Path, **_: object) -> None:
        Path(path).write_bytes(b"\x89PNG" + b"\0" * 120)
        _interrupt()


class _Plt:
    closed = 0

    def close(self, fig: object) -> None:
        self.closed += 1


def test_ctrl_c_while_a_figure_is_written_leaves_no_truncated_png(tmp_path: Path) -> None:
    """An interrupt inside savefig: no file under the final name, no temporary left, the
    figure closed (before: a truncated 124-byte PNG under its final name)."""
    from crankfe.cli.interrupt import Interrupted, _raise
    from crankfe.plots.firing import save_figure

    previous = signal.signal(signal.SIGINT, _raise)
    plt = _Plt()
    try:
        with pytest.raises(Interrupted):
            save_figure(_Figure(), plt, tmp_path / "fig7.png")
    finally:
        signal.signal(signal.SIGINT, previous)
    assert list(tmp_path.iterdir()) == [] and plt.closed == 1


@pytest.mark.parametrize("mask", [0o022, 0o027, 0o002])
def test_results_and_figures_follow_the_umask(
    tmp_path: Path, mask: int, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Result files (HDF5, CSV, Markdown) and figures get 0o666 & ~umask, as any file the
    user creates (before: results 0600 from tempfile.mkstemp, figures 0644 whatever the
    umask)."""
    from crankfe.io.case import load_case
    from crankfe.io.results import write_outputs
    from crankfe.plots.firing import save_figure

    class Quiet(_Figure):
        def savefig(self, path: Path, **_: object) -> None:
            Path(path).write_bytes(b"\x89PNG")

    old = os.umask(mask)
    try:
        files = write_outputs(tmp_path, load_case(REFERENCE), fake_model(), fake_result(2))
        png = save_figure(Quiet(), _Plt(), tmp_path / "f.png")
    finally:
        os.umask(old)
    for path in (files.h5, files.csv, files.markdown, png):
        assert path.stat().st_mode & 0o777 == 0o666 & ~mask, path


def test_non_finite_rms_is_an_analysis_failure(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A firing study whose RMS table holds nan is exit 1 and one line, no ranking printed and
    nothing written (before: a table of nan and 'highest load case at J2: LC1')."""
    import numpy as np
    from _hostile_inputs import TINY
    from typer.testing import CliRunner

    import crankfe.core.dynamics.modal as modal
    import crankfe.studies.pipeline as pipeline
    from crankfe.core.dynamics.ranking import RmsTable

    class Firing:
        table = RmsTable("acceleration", "J1", ("J1", "J2"), ("LC1",),
                         {"acceleration": np.array([[[1.0] * 3, [np.nan] * 3]])})  # fmt: skip

    case = tmp_path / "tiny.yaml"
    case.write_text(TINY, encoding="utf-8")
    monkeypatch.setattr(Study, "_build", lambda self, condense=True: fake_model())
    monkeypatch.setattr(modal, "solve_modes", lambda *_, **__: fake_result(2))
    monkeypatch.setattr(pipeline, "run_firing", lambda *_, **__: Firing())
    out = tmp_path / "out"
    result = CliRunner().invoke(cli.app, ["firing", str(case), "--out", str(out), "--no-plots"])
    assert result.exit_code == 1 and result.stdout == ""
    assert result.stderr == f"{case}: analysis failed: the RMS table is not finite\n"
    assert not out.exists()
