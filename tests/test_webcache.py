"""The cache of condensed parts (on by default; ``--cache-dir``, ``--no-cache``): a hit gives
the very same matrices without condensing, a different part gets a different key, an
entry that is damaged, truncated or of another version is computed again, the directory
stays under its bound by evicting the least recently used entries, concurrent writers
leave one valid entry, and a cache that cannot be written never fails a run.
(Checks of bookkeeping; the physics is tested elsewhere.)"""

from __future__ import annotations

import dataclasses
import errno
import json
import multiprocessing
import os
import time
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from crankfe import cli
from crankfe.core.reduction import segment, store, web
from crankfe.io import webcache
from crankfe.io.webcache import FORMAT, DirectoryWebStore, resolve_cache_dir, setup_cache

SPEC = web.WebSpec(
    0.015, 0.062, -0.040, 0.060, 0.035, 0.0225, 0.020, 0.010, 0.011, 0.015, 210e9, 0.3, 7850.0
)


@dataclasses.dataclass(frozen=True)
class FakeSpec:
    """A stand-in part: spec_key only needs a frozen dataclass of numbers."""

    a: float
    n: int = 6


class Condense:
    """A stub condensation counting its calls."""

    def __init__(self) -> None:
        self.calls = 0

    def __call__(self, spec: FakeSpec) -> tuple[np.ndarray, np.ndarray]:
        self.calls += 1
        return _matrices(spec)


def _matrices(spec: FakeSpec) -> tuple[np.ndarray, np.ndarray]:
    K = spec.a * (np.eye(spec.n) + np.arange(spec.n * spec.n).reshape(spec.n, spec.n))
    return K, np.eye(spec.n) / spec.a


@pytest.fixture
def web_store(tmp_path: Path) -> Iterator[DirectoryWebStore]:
    s = DirectoryWebStore(tmp_path / "webs")
    store.use_store(s)
    yield s
    store.use_store(None)


# --- real parts ---------------------------------------------------------------------------


def test_hit_returns_identical_matrices_without_condensing(web_store: DirectoryWebStore) -> None:
    web.condensed_web.cache_clear()
    K1, M1 = store.condensed(SPEC, web.condensed_web)
    web.condensed_web.cache_clear()
    K2, M2 = store.condensed(SPEC, web.condensed_web)
    assert web.condensed_web.cache_info().misses == 0
    assert np.array_equal(K1, K2) and np.array_equal(M1, M2)


def test_key_depends_on_every_dimension() -> None:
    keys = {store.spec_key(SPEC)}
    for f in ("thickness", "width", "s_min", "element_size", "E"):
        keys.add(store.spec_key(dataclasses.replace(SPEC, **{f: getattr(SPEC, f) * 1.01})))
    keys.add(store.spec_key(dataclasses.replace(SPEC, n_modes=0)))
    keys.add(store.spec_key(dataclasses.replace(SPEC, interface_degree=3)))
    assert len(keys) == 8


def test_cylinder_segments_are_stored_too(web_store: DirectoryWebStore) -> None:
    """A stored segment comes back without condensing again."""
    cyl = segment.CylinderSpec(0.0225, 0.01, 0.005, 210e9, 0.3, 7850.0, 3)
    segment.condensed_cylinder.cache_clear()
    K1, _ = store.condensed(cyl, segment.condensed_cylinder)
    segment.condensed_cylinder.cache_clear()
    K2, _ = store.condensed(cyl, segment.condensed_cylinder)
    assert segment.condensed_cylinder.cache_info().misses == 0
    assert np.array_equal(K1, K2)


def test_damaged_file_is_condensed_again(web_store: DirectoryWebStore) -> None:
    K1, _ = store.condensed(SPEC, web.condensed_web)
    web_store.file(store.spec_key(SPEC)).write_bytes(b"not an npz")
    web.condensed_web.cache_clear()
    K2, _ = store.condensed(SPEC, web.condensed_web)
    assert web.condensed_web.cache_info().misses == 1
    assert np.allclose(K1, K2, rtol=1e-9, atol=1e-9 * np.abs(K1).max())


# --- hits and misses with a stub condensation ---------------------------------------------


def test_miss_then_hit_read_only_and_versioned_name(web_store: DirectoryWebStore) -> None:
    condense, spec = Condense(), FakeSpec(2.0)
    K1, M1 = store.condensed(spec, condense)
    K2, M2 = store.condensed(spec, condense)
    assert condense.calls == 1
    assert np.array_equal(K1, K2) and np.array_equal(M1, M2)
    assert not K2.flags.writeable and not M2.flags.writeable
    assert [p.name for p in web_store.path.iterdir()] == [f"{store.spec_key(spec)}-v{FORMAT}.npz"]
    store.condensed(FakeSpec(3.0), condense)
    assert condense.calls == 2  # another part, another entry


def test_without_a_store_every_call_condenses() -> None:
    store.use_store(None)
    condense = Condense()
    store.condensed(FakeSpec(2.0), condense)
    store.condensed(FakeSpec(2.0), condense)
    assert condense.calls == 2


def _entry(web_store: DirectoryWebStore, spec: FakeSpec) -> Path:
    return web_store.file(store.spec_key(spec))


def _recomputed(web_store: DirectoryWebStore, spec: FakeSpec) -> None:
    """The damaged entry is not used: computed again, rewritten, then a hit."""
    condense = Condense()
    K, M = store.condensed(spec, condense)
    assert condense.calls == 1
    assert np.array_equal(K, _matrices(spec)[0]) and np.array_equal(M, _matrices(spec)[1])
    store.condensed(spec, condense)
    assert condense.calls == 1


@pytest.mark.parametrize("where", ["K data", "M data", "record"])
def test_flipped_byte_is_recomputed(web_store: DirectoryWebStore, where: str) -> None:
    spec = FakeSpec(2.0)
    store.condensed(spec, Condense())
    file = _entry(web_store, spec)
    data = bytearray(file.read_bytes())
    K, M = _matrices(spec)
    if where == "record":  # a character of K's digest (the record is UTF-32 text)
        needle = '"sha256": "'.encode("utf-32-le")
        at = data.index(needle) + len(needle) + 4 * 5
    else:
        needle = (K if where == "K data" else M).tobytes()
        at = data.index(needle) + len(needle) // 2
    data[at] ^= 0x01
    file.write_bytes(bytes(data))
    _recomputed(web_store, spec)


def test_named_arrays_only_as_stored_and_checksummed(web_store: DirectoryWebStore) -> None:
    """An entry of named arrays (a sweep's reduced core): read back exactly and read-only
    under the names it was written with; asked for other names, or with a flipped
    byte, a miss (and deleted), never a partial or damaged hit."""
    named = {"boundary": np.arange(7), "K_data": np.linspace(0.0, 1.0, 11)}
    web_store.put_arrays("ab" * 16, named)
    hit = web_store.get_arrays("ab" * 16, ("boundary", "K_data"))
    assert hit is not None and not hit["K_data"].flags.writeable
    assert all(np.array_equal(hit[n], a) for n, a in named.items())
    assert web_store.get_arrays("ab" * 16, ("boundary",)) is None
    assert not web_store.file("ab" * 16).exists()
    web_store.put_arrays("cd" * 16, named)
    data = bytearray(web_store.file("cd" * 16).read_bytes())
    at = data.index(named["K_data"].tobytes()) + 40
    data[at] ^= 0x01
    web_store.file("cd" * 16).write_bytes(bytes(data))
    assert web_store.get_arrays("cd" * 16, ("boundary", "K_data")) is None
    for reserved in ("record", "file", "allow_pickle", "a/b"):  # np.savez's, the record's
        with pytest.raises(ValueError, match="reserved"):
            web_store.put_arrays("ef" * 16, {reserved: np.ones(2)})
    K, M = _matrices(FakeSpec(2.0))
    web_store.put("ef" * 16, K, M)  # the cache still works
    assert web_store.get("ef" * 16) is not None


def test_a_write_stopped_midway_leaves_no_temporary_file(
    web_store: DirectoryWebStore, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A worker process stopped while it writes an entry (SystemExit from terminate)
    leaves neither the entry nor its temporary file, and the exit goes on."""

    def stopped(*args, **kwargs):
        raise SystemExit(1)

    web_store.put("ab" * 16, *_matrices(FakeSpec(3.0)))  # the directory exists
    monkeypatch.setattr(np, "savez", stopped)
    with pytest.raises(SystemExit):
        web_store.put("cd" * 16, *_matrices(FakeSpec(2.0)))
    assert sorted(p.name for p in web_store.path.iterdir()) == [web_store.file("ab" * 16).name]


@pytest.mark.parametrize("keep", [0.0, 0.5, 0.99])
def test_truncated_entry_is_recomputed(web_store: DirectoryWebStore, keep: float) -> None:
    spec = FakeSpec(2.0)
    store.condensed(spec, Condense())
    file = _entry(web_store, spec)
    data = file.read_bytes()
    file.write_bytes(data[: int(keep * len(data))])
    _recomputed(web_store, spec)


def _write_entry(file: Path, record: dict, K: np.ndarray, M: np.ndarray) -> None:
    file.parent.mkdir(parents=True, exist_ok=True)
    with file.open("wb") as f:
        np.savez(f, record=np.array(json.dumps(record)), K=K, M=M)


def _record(key: str, K: np.ndarray, M: np.ndarray, fmt: int = FORMAT) -> dict:
    arrays = {
        n: {"dtype": a.dtype.str, "shape": list(a.shape), "sha256": webcache._digest(a)}
        for n, a in (("K", K), ("M", M))
    }
    return {"format": fmt, "key": key, "arrays": arrays}


def test_entry_of_another_format_version_is_ignored(web_store: DirectoryWebStore) -> None:
    spec = FakeSpec(2.0)
    key, (K, M) = store.spec_key(spec), _matrices(spec)
    _write_entry(web_store.file(key), _record(key, 2 * K, M, fmt=FORMAT + 1), 2 * K, M)
    assert web_store.get(key) is None
    assert not web_store.file(key).exists()  # deleted
    _recomputed(web_store, spec)


def test_entry_of_another_key_and_old_unchecked_files_are_not_used(
    web_store: DirectoryWebStore,
) -> None:
    spec, other = FakeSpec(2.0), FakeSpec(5.0)
    key, (K, M) = store.spec_key(spec), _matrices(other)
    _write_entry(web_store.file(key), _record(store.spec_key(other), K, M), K, M)
    np.savez(web_store.path / f"{key}.npz", K=K, M=M)  # the unversioned format of old
    _recomputed(web_store, spec)


def test_data_that_fails_its_checksum_is_not_used(web_store: DirectoryWebStore) -> None:
    """A well-formed file (zip CRCs correct) whose data is not what was recorded."""
    spec = FakeSpec(2.0)
    key, (K, M) = store.spec_key(spec), _matrices(spec)
    bad = K.copy()
    bad[1, 2] = np.nextafter(bad[1, 2], np.inf)
    _write_entry(web_store.file(key), _record(key, K, M), bad, M)
    assert web_store.get(key) is None
    _recomputed(web_store, spec)


def test_shape_or_dtype_that_disagrees_with_the_record_is_not_used(
    web_store: DirectoryWebStore,
) -> None:
    spec = FakeSpec(2.0)
    key, (K, M) = store.spec_key(spec), _matrices(spec)
    record = _record(key, K, M)
    record["arrays"]["K"]["dtype"] = "<f4"
    _write_entry(web_store.file(key), record, K, M)
    assert web_store.get(key) is None
    record["arrays"]["K"].update(dtype=K.dtype.str, shape=[K.size])
    _write_entry(web_store.file(key), record, K, M)
    assert web_store.get(key) is None


# --- least recently used eviction ---------------------------------------------------------


def _aged(s: DirectoryWebStore, spec: FakeSpec, age: float) -> Path:
    s.put(store.spec_key(spec), *_matrices(spec))
    file = s.file(store.spec_key(spec))
    t = time.time() - age
    os.utime(file, (t, t))
    return file


def test_least_recently_used_entries_are_evicted_first(tmp_path: Path) -> None:
    s = DirectoryWebStore(tmp_path / "c", max_bytes=float("inf"))
    a = _aged(s, FakeSpec(1.0), 300)
    b = _aged(s, FakeSpec(2.0), 200)
    c = _aged(s, FakeSpec(3.0), 100)
    size = a.stat().st_size
    assert b.stat().st_size == size == c.stat().st_size
    assert s.get(store.spec_key(FakeSpec(1.0))) is not None  # a is now the most recent
    s.max_bytes = 3.5 * size
    d = _aged(s, FakeSpec(4.0), 0)
    assert (a.exists(), b.exists(), c.exists(), d.exists()) == (True, False, True, True)
    e = _aged(s, FakeSpec(5.0), 0)
    assert (a.exists(), c.exists(), d.exists(), e.exists()) == (True, False, True, True)


def test_the_entry_just_written_stays_even_above_the_bound(tmp_path: Path) -> None:
    s = DirectoryWebStore(tmp_path, max_bytes=1)
    first = _aged(s, FakeSpec(1.0), 100)
    s.put(store.spec_key(FakeSpec(2.0)), *_matrices(FakeSpec(2.0)))
    assert not first.exists()
    assert [p.name for p in tmp_path.iterdir()] == [s.file(store.spec_key(FakeSpec(2.0))).name]


def test_eviction_leaves_other_files_and_fresh_temporaries_alone(tmp_path: Path) -> None:
    s = DirectoryWebStore(tmp_path, max_bytes=0)
    key = store.spec_key(FakeSpec(1.0))
    (tmp_path / "notes.npz").write_bytes(b"x" * 100)
    stale, fresh = tmp_path / f".{key}-v2.npz.1.aa.tmp", tmp_path / f".{key}-v2.npz.2.bb.tmp"
    stale.write_bytes(b"x")
    fresh.write_bytes(b"x")
    os.utime(stale, (time.time() - 7200, time.time() - 7200))
    s.put(store.spec_key(FakeSpec(2.0)), *_matrices(FakeSpec(2.0)))
    assert (tmp_path / "notes.npz").exists() and fresh.exists() and not stale.exists()


def test_eviction_tolerates_files_deleted_by_another_process(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    s = DirectoryWebStore(tmp_path, max_bytes=float("inf"))
    files = [_aged(s, FakeSpec(float(i)), 100 - i) for i in range(1, 5)]
    real_scandir, real_unlink = os.scandir, os.unlink

    def scandir(path: str | Path) -> object:  # one entry vanishes between listing and stat
        listed = list(real_scandir(path))
        real_unlink(files[0])

        class It:
            def __enter__(self) -> list[os.DirEntry[str]]:
                return listed

            def __exit__(self, *exc: object) -> None:
                return None

        return It()

    def unlink(path: str | Path) -> None:  # the other process deletes it first
        if Path(path).exists():
            real_unlink(path)
        real_unlink(path)

    monkeypatch.setattr(webcache.os, "scandir", scandir)
    monkeypatch.setattr(webcache.os, "unlink", unlink)
    s.max_bytes = 0
    s.evict(keep=files[-1].name)
    assert [f.exists() for f in files] == [False, False, False, True]


# --- concurrency --------------------------------------------------------------------------

BIG = FakeSpec(2.0, n=300)  # 720 kB an entry: writes take long enough to overlap


def _writer(path: str, barrier: multiprocessing.synchronize.Barrier, rounds: int) -> None:
    s = DirectoryWebStore(path)
    K, M = _matrices(BIG)
    barrier.wait()
    for _ in range(rounds):
        s.put(store.spec_key(BIG), K, M)


def _reader(
    path: str, barrier: multiprocessing.synchronize.Barrier, q: multiprocessing.Queue
) -> None:
    s = DirectoryWebStore(path)
    key, (K, _) = store.spec_key(BIG), _matrices(BIG)
    barrier.wait()
    seen, lost, deadline = 0, 0, time.time() + 3.0
    while time.time() < deadline and seen < 40:
        hit = s.get(key)
        if hit is not None and np.array_equal(hit[0], K):
            seen += 1
        elif seen or hit is not None:
            lost += 1  # once written, an entry never reads as absent, invalid or wrong
    q.put((seen, lost))


def test_concurrent_writers_leave_one_valid_entry(tmp_path: Path) -> None:
    ctx = multiprocessing.get_context("fork" if hasattr(os, "fork") else "spawn")
    barrier, q = ctx.Barrier(3), ctx.Queue()
    procs = [ctx.Process(target=_writer, args=(str(tmp_path), barrier, 15)) for _ in range(2)]
    procs.append(ctx.Process(target=_reader, args=(str(tmp_path), barrier, q)))
    for p in procs:
        p.start()
    seen, lost = q.get(timeout=60)
    for p in procs:
        p.join(timeout=60)
        assert p.exitcode == 0
    assert seen > 0 and lost == 0
    assert [p.name for p in tmp_path.iterdir()] == [f"{store.spec_key(BIG)}-v{FORMAT}.npz"]
    hit = DirectoryWebStore(tmp_path).get(store.spec_key(BIG))
    assert hit is not None and np.array_equal(hit[1], _matrices(BIG)[1])


def test_files_follow_the_umask(tmp_path: Path) -> None:
    old = os.umask(0o022)
    try:
        s = DirectoryWebStore(tmp_path / "new" / "dir")
        s.put("0" * 32, *_matrices(FakeSpec(1.0)))
    finally:
        os.umask(old)
    assert s.file("0" * 32).stat().st_mode & 0o777 == 0o644
    assert s.path.stat().st_mode & 0o777 == 0o755


# --- a cache that cannot be used ----------------------------------------------------------


def _failing(kind: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A cache directory that cannot be written, in one of three ways."""
    if kind == "file in the way":
        (tmp_path / "c").write_text("not a directory")
        return tmp_path / "c" / "sub"
    if kind == "read-only":  # chmod does not stop root: refuse the open instead
        real = os.open

        def refuse(path: str, flags: int, mode: int = 0o777) -> int:
            if flags & os.O_CREAT:
                raise PermissionError(errno.EACCES, "Permission denied", str(path))
            return real(path, flags, mode)

        monkeypatch.setattr(webcache.os, "open", refuse)
        return tmp_path
    real_savez = np.savez

    def full(file: object, *args: object, **kw: np.ndarray) -> None:
        real_savez(file, record=np.array("partial"))  # something was written
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(np, "savez", full)
    return tmp_path


@pytest.mark.parametrize("kind", ["file in the way", "read-only", "disk full"])
def test_unusable_cache_warns_once_and_computes(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, kind: str
) -> None:
    path = _failing(kind, tmp_path, monkeypatch)
    warnings: list[str] = []
    store.use_store(DirectoryWebStore(path, warn=warnings.append))
    condense = Condense()
    for a in (1.0, 2.0, 1.0):
        K, _ = store.condensed(FakeSpec(a), condense)
        assert np.array_equal(K, _matrices(FakeSpec(a))[0])
    assert condense.calls == 3
    assert len(warnings) == 1 and "not writable" in warnings[0]
    leftovers = [p.name for p in tmp_path.rglob("*") if p.name.endswith(".tmp")]
    assert leftovers == []


def test_read_only_cache_still_gives_hits(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    s = DirectoryWebStore(tmp_path, warn=pytest.fail)
    s.put(store.spec_key(FakeSpec(1.0)), *_matrices(FakeSpec(1.0)))

    def refuse(*args: object, **kw: object) -> None:
        raise PermissionError(errno.EROFS, "Read-only file system")

    monkeypatch.setattr(webcache.os, "utime", refuse)
    assert s.get(store.spec_key(FakeSpec(1.0))) is not None


# --- settings: options, environment, defaults ---------------------------------------------


def test_default_directory_per_platform(tmp_path: Path) -> None:
    home = str(tmp_path)
    linux = webcache.default_cache_dir
    assert linux({"HOME": home}, "linux") == tmp_path / ".cache" / "crankfe"
    assert linux({"HOME": home, "XDG_CACHE_HOME": "/x/c"}, "linux") == Path("/x/c/crankfe")
    assert (
        linux({"HOME": home, "XDG_CACHE_HOME": "rel"}, "linux") == tmp_path / ".cache" / "crankfe"
    )
    assert linux({"HOME": home}, "darwin") == tmp_path / "Library" / "Caches" / "crankfe"
    win = linux({"HOME": home, "LOCALAPPDATA": "/w"}, "win32")
    assert win == Path("/w") / "crankfe" / "Cache"


D, E, W = Path("/opt/d"), Path("/env/e"), Path("/env/w")
ENV = {"HOME": "/home/u", "XDG_CACHE_HOME": "", "LOCALAPPDATA": ""}
USER = webcache.default_cache_dir(ENV)


@pytest.mark.parametrize(
    ("kw", "env", "expected", "deprecated"),
    [
        ({}, {}, USER, False),
        ({}, {"CRANKFE_CACHE_DIR": str(E)}, E, False),
        ({}, {"CRANKFE_WEB_CACHE": str(W)}, W, True),
        ({}, {"CRANKFE_CACHE_DIR": str(E), "CRANKFE_WEB_CACHE": str(W)}, E, False),
        ({}, {"CRANKFE_NO_CACHE": "1", "CRANKFE_CACHE_DIR": str(E)}, None, False),
        ({}, {"CRANKFE_NO_CACHE": "0"}, USER, False),
        ({"cache_dir": D}, {"CRANKFE_CACHE_DIR": str(E), "CRANKFE_NO_CACHE": "yes"}, D, False),
        ({"web_cache": D}, {"CRANKFE_CACHE_DIR": str(E)}, D, True),
        ({"no_cache": True, "cache_dir": D}, {}, None, False),
    ],
)
def test_options_beat_environment_beats_default(
    kw: dict, env: dict[str, str], expected: Path | None, deprecated: bool
) -> None:
    warnings: list[str] = []
    got = resolve_cache_dir(**kw, environ={**ENV, **env}, warn=warnings.append)
    assert got == expected
    assert len(warnings) == int(deprecated)
    assert all("deprecated" in w for w in warnings)


def test_setup_installs_the_store_and_its_bound(tmp_path: Path) -> None:
    env = {"CRANKFE_CACHE_DIR": str(tmp_path), "CRANKFE_CACHE_MAX_MB": "1.5"}
    s = setup_cache(environ=env)
    assert store.active_store() is s and s is not None
    assert s.path == tmp_path and s.max_bytes == 1.5 * 2**20
    condense = Condense()
    store.condensed(FakeSpec(1.0), condense)
    store.condensed(FakeSpec(1.0), condense)
    assert condense.calls == 1 and s.file(store.spec_key(FakeSpec(1.0))).exists()
    assert setup_cache(no_cache=True, environ=env) is None and store.active_store() is None


@pytest.mark.parametrize("raw", ["lots", "-1", "nan"])
def test_bad_size_bound_warns_and_uses_the_default(tmp_path: Path, raw: str) -> None:
    warnings: list[str] = []
    env = {"CRANKFE_CACHE_DIR": str(tmp_path), "CRANKFE_CACHE_MAX_MB": raw}
    s = setup_cache(environ=env, warn=warnings.append)
    assert s is not None and s.max_bytes == webcache.DEFAULT_MAX_MB * 2**20
    assert len(warnings) == 1


def test_suite_does_not_use_the_user_cache() -> None:
    """conftest.py points every test (and subprocess) at a temporary directory."""
    path = resolve_cache_dir()
    assert path is not None and path != webcache.default_cache_dir()
    assert path == Path(os.environ["CRANKFE_CACHE_DIR"])


runner = CliRunner()


@pytest.mark.parametrize(
    ("args", "env", "expected"),
    [
        (["--cache-dir", "{tmp}/a"], {}, "{tmp}/a"),
        ([], {"CRANKFE_CACHE_DIR": "{tmp}/e"}, "{tmp}/e"),
        (["--no-cache"], {}, None),
        ([], {"CRANKFE_NO_CACHE": "1"}, None),
        (["--web-cache", "{tmp}/w"], {}, "{tmp}/w"),
        ([], {"CRANKFE_WEB_CACHE": "{tmp}/w", "CRANKFE_CACHE_DIR": None}, "{tmp}/w"),
    ],
)
def test_command_line_sets_the_cache_up(
    tmp_path: Path, args: list[str], env: dict[str, str | None], expected: str | None
) -> None:
    fill = {k: v.format(tmp=tmp_path) if v else v for k, v in env.items()}
    argv = [a.format(tmp=tmp_path) for a in args]
    result = runner.invoke(cli.app, [*argv, "schema"], env=fill)
    assert result.exit_code == 0, result.output
    s = store.active_store()
    if expected is None:
        assert s is None
    else:
        assert isinstance(s, DirectoryWebStore) and s.path == Path(expected.format(tmp=tmp_path))
        assert not s.path.exists()  # created by the first entry, not by setting up
    deprecated = "web" in " ".join([*args, *env]).lower()
    assert result.stderr.count("deprecated") == int(deprecated)


def test_setting_the_cache_up_imports_no_numpy() -> None:
    import subprocess
    import sys

    code = (
        "import sys; from crankfe.io.webcache import setup_cache; setup_cache(); "
        "print('numpy' in sys.modules)"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert proc.stdout.strip() == "False"
