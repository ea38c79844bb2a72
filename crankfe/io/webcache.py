"""The persistent cache of condensed webs and segments (on by default; ``--no-cache``).

Location: ``--cache-dir DIR``, else ``CRANKFE_CACHE_DIR``, else the user cache directory
(``$XDG_CACHE_HOME/crankfe`` or ``~/.cache/crankfe`` on Linux).  ``--web-cache DIR`` and
``CRANKFE_WEB_CACHE`` are deprecated aliases of the directory; ``--no-cache`` or
``CRANKFE_NO_CACHE=1`` turn the cache off.  Options on the command line win over the
environment.

Each part is one ``<key>-v2.npz`` file: K, M and a JSON record of the format version,
the key and each array's dtype, shape and sha256.  A sweep's reduced web cores
(:func:`crankfe.core.reduction.store.stored_arrays`) are entries of the same kind holding their
own named arrays.  The key hashes the part's exact specification and the source of the
formulation (:func:`crankfe.core.reduction.store.spec_key`; a core's:
:func:`crankfe.core.reduction.store.arrays_key`).  An entry that cannot be read, is truncated,
comes from another format version or fails its checksum is deleted and computed again,
never used.  Entries are written to a temporary name in the same directory and
renamed, so processes filling the same entry at once are safe.  A hit touches the
file's mtime; after each put the least recently used entries are removed until the
directory holds at most ``CRANKFE_CACHE_MAX_MB`` (default 2048) MiB.  A cache that cannot
be written (read-only, not a directory, disk full) prints one warning and the run goes
on without it.  Deleting the directory clears the cache.

numpy is imported only when an entry is read or written, so that setting the cache up
costs nothing for commands that condense nothing.
"""

from __future__ import annotations

import contextlib
import hashlib
import io
import json
import os
import re
import secrets
import sys
import time
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import numpy as np

__all__ = [
    "DEFAULT_MAX_MB",
    "FORMAT",
    "DirectoryWebStore",
    "default_cache_dir",
    "resolve_cache_dir",
    "setup_cache",
]

FORMAT = 2  # version of the entry layout; in every file name and record
DEFAULT_MAX_MB = 2048.0
_NAMES = ("K", "M")
_RESERVED = frozenset({"record", "file", "allow_pickle"})  # the record; np.savez's own
_ENTRY = re.compile(r"^[0-9a-f]{32}(-v\d+)?\.npz$")  # this format, others, and v1 files
_TMP = re.compile(r"^\.[0-9a-f]{32}.*\.tmp$")
_STALE_TMP_S = 3600.0  # temporary files older than this were left by a killed process


def _stderr(message: str) -> None:
    print(f"crankfe: warning: {message}", file=sys.stderr)


def _digest(a: np.ndarray) -> str:
    import numpy as np

    return hashlib.sha256(np.ascontiguousarray(a).tobytes()).hexdigest()


def _unlink(path: Path | str) -> None:
    with contextlib.suppress(OSError):  # gone already (another process), or not ours
        os.unlink(path)


def _decode(data: bytes, key: str, names: tuple[str, ...]) -> dict[str, np.ndarray] | None:
    """The arrays ``names`` (exactly those) of an entry's bytes, or None unless every
    check passes."""
    import numpy as np

    try:
        with np.load(io.BytesIO(data), allow_pickle=False) as z:
            record = json.loads(str(z["record"][()]))
            if record["format"] != FORMAT or record["key"] != key:
                return None
            if sorted(record["arrays"]) != sorted(names):
                return None
            out = {}
            for name in names:
                a, want = z[name], record["arrays"][name]
                if a.dtype.str != want["dtype"] or list(a.shape) != want["shape"]:
                    return None
                if _digest(a) != want["sha256"]:
                    return None
                a.setflags(write=False)
                out[name] = a
    except Exception:  # truncated or damaged zip, missing member, bad record, ...
        return None
    return out


class DirectoryWebStore:
    """:class:`crankfe.core.reduction.store.WebStore` on a directory of checksummed .npz files.

    ``max_bytes`` bounds the directory (least recently used entries go first);
    ``warn`` receives the single warning line when the directory cannot be written.
    The directory is created by the first put.
    """

    def __init__(
        self,
        path: str | Path,
        max_bytes: float = DEFAULT_MAX_MB * 2**20,
        warn: Callable[[str], None] = _stderr,
    ) -> None:
        self.path = Path(path)
        self.max_bytes = max_bytes
        self._warn = warn
        self._warned = False
        self._writable = True

    def file(self, key: str) -> Path:
        """The entry file of ``key``."""
        return self.path / f"{key}-v{FORMAT}.npz"

    def warn_once(self, message: str) -> None:
        """Pass ``message`` on unless this store has warned already."""
        if not self._warned:
            self._warned = True
            self._warn(message)

    def get(self, key: str) -> tuple[np.ndarray, np.ndarray] | None:
        """The stored (K, M), read-only; None if absent or not valid (then deleted)."""
        hit = self.get_arrays(key, _NAMES)
        return None if hit is None else (hit["K"], hit["M"])

    def put(self, key: str, K: np.ndarray, M: np.ndarray) -> None:
        """Write the entry atomically, then evict down to the bound; never raises."""
        self.put_arrays(key, {"K": K, "M": M})

    def get_arrays(self, key: str, names: tuple[str, ...]) -> dict[str, np.ndarray] | None:
        """The arrays ``names`` stored under ``key``, read-only; None if absent or not
        valid (then deleted)."""
        file = self.file(key)
        try:
            data = file.read_bytes()
        except OSError:  # absent (a miss), or unreadable: compute
            return None
        hit = _decode(data, key, names)
        if hit is None:
            _unlink(file)
            return None
        with contextlib.suppress(OSError):  # read-only cache: still a hit
            os.utime(file)  # most recently used
        return hit

    def put_arrays(self, key: str, named: Mapping[str, np.ndarray]) -> None:
        """Write the entry of the arrays ``named`` atomically, then evict down to the
        bound; never raises but for a name ``np.savez`` cannot store (a ValueError, a
        programming error: not a cache failure)."""
        if _RESERVED & set(named) or any("/" in n for n in named):
            raise ValueError(f"array names {sorted(named)}: {sorted(_RESERVED)}, '/' reserved")
        if not self._writable:
            return
        import numpy as np

        file = self.file(key)
        tmp = self.path / f".{file.name}.{os.getpid()}.{secrets.token_hex(4)}.tmp"
        arrays = {n: np.asarray(a) for n, a in named.items()}
        record = {
            "format": FORMAT,
            "key": key,
            "arrays": {
                n: {"dtype": a.dtype.str, "shape": list(a.shape), "sha256": _digest(a)}
                for n, a in arrays.items()
            },
        }
        try:
            self.path.mkdir(parents=True, exist_ok=True)
            flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_BINARY", 0)
            with os.fdopen(os.open(tmp, flags, 0o666), "wb") as f:  # mode 0666 & ~umask
                np.savez(f, allow_pickle=False, record=np.array(json.dumps(record)), **arrays)
            os.replace(tmp, file)
        except Exception as exc:  # read-only, not a directory, disk full, ...
            _unlink(tmp)
            self._writable = False
            what = f"{type(exc).__name__}: {exc}"
            self.warn_once(f"cache {self.path} not writable ({what}); running without it")
            return
        except BaseException:  # a worker stopped mid-write (SystemExit): no temp file left
            _unlink(tmp)
            raise
        self.evict(keep=file.name)

    def evict(self, keep: str = "") -> None:
        """Delete the least recently used entries (never ``keep``) until the directory
        holds at most ``max_bytes``; tolerates other processes deleting files too."""
        entries: list[tuple[float, int, str]] = []
        now = time.time()
        try:
            with os.scandir(self.path) as it:
                for e in it:
                    try:
                        if _ENTRY.match(e.name):
                            st = e.stat()
                            entries.append((st.st_mtime, st.st_size, e.name))
                        elif _TMP.match(e.name) and now - e.stat().st_mtime > _STALE_TMP_S:
                            _unlink(e.path)
                    except OSError:
                        continue  # deleted meanwhile
        except OSError:
            return
        total = sum(size for _, size, _ in entries)
        for _, size, name in sorted(entries):
            if total <= self.max_bytes:
                break
            if name == keep:
                continue
            _unlink(self.path / name)
            total -= size


def _flag(value: str | None) -> bool:
    return (value or "").strip().lower() not in ("", "0", "false", "no", "off")


def default_cache_dir(
    environ: Mapping[str, str] = os.environ, platform: str = sys.platform
) -> Path:
    """The user cache directory of crankfe on this platform."""
    home = Path(environ["HOME"]) if environ.get("HOME") else Path.home()
    if platform == "win32":
        local = environ.get("LOCALAPPDATA")
        return (Path(local) if local else home / "AppData" / "Local") / "crankfe" / "Cache"
    if platform == "darwin":
        return home / "Library" / "Caches" / "crankfe"
    xdg = environ.get("XDG_CACHE_HOME", "")
    return (Path(xdg) if xdg and Path(xdg).is_absolute() else home / ".cache") / "crankfe"


def resolve_cache_dir(
    cache_dir: Path | None = None,
    web_cache: Path | None = None,
    no_cache: bool = False,
    environ: Mapping[str, str] = os.environ,
    warn: Callable[[str], None] = _stderr,
) -> Path | None:
    """The cache directory the options and environment ask for (None: no cache).

    Order: ``--no-cache``, ``--cache-dir``, ``--web-cache`` (deprecated), then
    ``CRANKFE_NO_CACHE``, ``CRANKFE_CACHE_DIR``, ``CRANKFE_WEB_CACHE`` (deprecated), then
    the user cache directory.
    """
    if no_cache:
        return None
    if web_cache is not None:
        warn("--web-cache is deprecated; use --cache-dir (the cache is now on by default)")
    if cache_dir is not None or web_cache is not None:
        return cache_dir if cache_dir is not None else web_cache
    if _flag(environ.get("CRANKFE_NO_CACHE")):
        return None
    if environ.get("CRANKFE_CACHE_DIR"):
        return Path(environ["CRANKFE_CACHE_DIR"])
    if environ.get("CRANKFE_WEB_CACHE"):
        warn("CRANKFE_WEB_CACHE is deprecated; use CRANKFE_CACHE_DIR (the cache is now on)")
        return Path(environ["CRANKFE_WEB_CACHE"])
    try:
        return default_cache_dir(environ)
    except RuntimeError as exc:  # no home directory
        warn(f"no user cache directory ({exc}); running without a cache")
        return None


def setup_cache(
    cache_dir: Path | None = None,
    web_cache: Path | None = None,
    no_cache: bool = False,
    environ: Mapping[str, str] = os.environ,
    warn: Callable[[str], None] = _stderr,
) -> DirectoryWebStore | None:
    """Install the cache the options and environment ask for (see
    :func:`resolve_cache_dir`) as the core's store and return it (None: off)."""
    from crankfe.core.reduction.store import use_store

    path = resolve_cache_dir(cache_dir, web_cache, no_cache, environ, warn)
    store = None
    if path is not None:
        max_mb = DEFAULT_MAX_MB
        raw = environ.get("CRANKFE_CACHE_MAX_MB", "").strip()
        if raw:
            try:
                max_mb = float(raw)
                if not max_mb >= 0:
                    raise ValueError
            except ValueError:
                max_mb = DEFAULT_MAX_MB
                warn(f"CRANKFE_CACHE_MAX_MB={raw!r} is not a size in MiB; using {max_mb:g}")
        store = DirectoryWebStore(path.expanduser(), max_mb * 2**20, warn)
    use_store(store)
    return store
