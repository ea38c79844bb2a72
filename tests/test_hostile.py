"""Hostile input (issue 12): a battery of generated inputs over every command.

Each input is a mutation of a bundled case, sweep or side file (tests/_hostile_inputs.py).
Required of every one: no traceback, bounded time (10 s; the bad inputs here stop at
validation, in milliseconds), and exit 2 with exactly one line ``file:line: key: what``
naming the mutated file and key, nothing on stdout and nothing written — or, for valid
hostile input (BOM, CRLF, odd characters, rich markup in names), exit 0 with user text
printed as written.  The allocation classes (sizes that set array lengths) are also run
in one subprocess under an address-space limit (RLIMIT_AS, 1.5 GiB), where a single
premature allocation would raise MemoryError.
"""

from __future__ import annotations

import json
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest
from _hostile_inputs import battery, run_one, verdict

BATTERY = battery()
TESTS = Path(__file__).resolve().parent


def test_battery_is_large_and_covers_every_command(limited: subprocess.Popen[str]) -> None:
    """The issue's 'Done when': at least 150 inputs, every command that reads input."""
    assert len(BATTERY) >= 150
    assert len({h.id for h in BATTERY}) == len(BATTERY)
    commands = {h.args[0] for h in BATTERY}
    assert commands >= {"check", "modal", "frf", "firing", "run", "sweep", "correlate",
                        "update", "show", "plot"}  # fmt: skip


GROUPS = sorted({h.id.split("-")[0] for h in BATTERY})


@pytest.mark.parametrize("group", GROUPS)
def test_hostile_inputs(group: str, tmp_path: Path) -> None:
    """Exit 2 and one located line (bad input) or exit 0 (valid hostile input), see above;
    one test per group of inputs (a few ms each), reporting every input that fails."""
    problems = {}
    for h in (h for h in BATTERY if h.id.split("-")[0] == group):
        d = tmp_path / h.id
        d.mkdir()
        result, seconds = run_one(h, d)
        problem = verdict(h, d, result, seconds)
        if problem is not None:
            problems[h.id] = problem
    assert problems == {}


_UNDER_LIMIT = """
import json, resource, sys, tempfile
from pathlib import Path
limit = 1536 * 1024**2
resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
sys.path.insert(0, sys.argv[1])
from _hostile_inputs import battery, run_one, verdict
bad = {}
for h in [h for h in battery() if h.memory]:
    with tempfile.TemporaryDirectory() as d:
        result, seconds = run_one(h, Path(d))
        problem = verdict(h, Path(d), result, seconds)
        if problem:
            bad[h.id] = problem
print(json.dumps(bad))
"""


@pytest.fixture(scope="module")
def limited() -> Iterator[subprocess.Popen[str]]:
    """The memory-limited run, started once and running beside the in-process inputs."""
    proc = subprocess.Popen([sys.executable, "-c", _UNDER_LIMIT, str(TESTS)], text=True,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)  # fmt: skip
    yield proc
    proc.kill()
    proc.communicate()


def test_allocation_classes_under_a_memory_limit(limited: subprocess.Popen[str]) -> None:
    """Every size input, in a process limited to 1.5 GiB of address space: exit 2 before
    any allocation (before the fix: MemoryError, 'Unable to allocate 10.9 TiB')."""
    out, err = limited.communicate(timeout=120)
    assert limited.returncode == 0, err[-2000:]
    assert json.loads(out.strip().splitlines()[-1]) == {}
    assert sum(h.memory for h in BATTERY) >= 8
