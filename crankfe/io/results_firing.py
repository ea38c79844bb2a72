"""Firing and sweep result files.

``<case>_firing.h5`` (or ``<case>.h5`` from ``crankfe run``): /model and /modal as in
:mod:`.results`, plus (SI units, frequencies in Hz)::

    /loads/<LC>        frequencies (f,), cross (f, i, i) complex [N²/Hz or N² per line],
                       inputs (i,) "P1:uy"; amplitudes (f, i) complex [N] and orders for
                       lines; attrs kind, direction, pin, bore, gas_pressure, gas_force,
                       lateral_factor, correlated
    /response/<LC>/<quantity>   psd (f, j, 2) [unit²/Hz; unit² per line for kind lines],
                       cumulative_rms (f, j, 2), zero_crossing (j, 2) [Hz]; attrs units
    /rms/<quantity>    (lc, j, 3) RMS in y, z, radial; attrs load_cases, journals, units,
                       frame (absolute, relative to the block, or bearing)
    /rms               attrs quantity, compare_point, highest_load_case, highest_journal,
                       excitation (what the input means), frame

``<sweep>.h5``: /variants/<name> one group per finished variant (attrs rms, static and
couple unbalance, status, error, seconds, description, and ``requirements``: the
variant's verdicts as JSON, a list of {name, kind, value, limit, sense, unit, where}),
written as each finishes; the file's attrs ``requirements``: the sweep's requirement
names (JSON).
"""

from __future__ import annotations

import csv
import dataclasses
import io
import json
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import h5py
import numpy as np

from crankfe.core.dynamics.ranking import RmsTable
from crankfe.core.requirements import Verdict
from crankfe.core.runtime.atomic import finish

from .results import h5_strings, put, staged, stamp, write_h5_file

if TYPE_CHECKING:
    from crankfe.core.dynamics.modal import ModalResult
    from crankfe.core.dynamics.records import FiringStudy, SweepResult, VariantResult
    from crankfe.core.model.model import FEModel

    from .case import Case

__all__ = ["FiringFiles", "firing_csv", "firing_markdown", "write_firing_groups",
           "write_firing_outputs"]  # fmt: skip


@dataclass(frozen=True)
class FiringFiles:
    """Paths one firing (or run) writes."""

    h5: Path
    csv: Path
    markdown: Path


def _write_loads(f: h5py.File, study: FiringStudy) -> None:
    g = f.create_group("loads")
    for lc, force in zip(study.loads.cases, study.forces):
        sub = g.create_group(lc.name)
        sub.attrs.update(kind=force.kind, direction=lc.direction, pin=lc.pin, bore=lc.bore,
                         gas_pressure=lc.gas_pressure, gas_force=lc.gas_force,
                         lateral_factor=lc.lateral_factor, correlated=lc.correlated)  # fmt: skip
        put(sub, "frequencies", force.frequencies, "Hz")
        put(sub, "cross", force.cross, "N^2/Hz" if force.kind == "psd" else "N^2 per line")
        put(sub, "inputs", h5_strings(f"{p}:{d}" for p, d in force.inputs), None)
        if force.amplitudes is not None:
            put(sub, "amplitudes", force.amplitudes, "N")
            put(sub, "orders", force.orders, "1")


def _write_response(f: h5py.File, study: FiringStudy) -> None:
    from crankfe.core.dynamics.quantities import UNITS

    g = f.create_group("response")
    g.attrs.update(method=study.method, journals=h5_strings(study.journals))
    for r in study.responses:
        lc = g.create_group(r.load_case)
        put(lc, "frequencies", r.frequencies, "Hz")
        lines = r.kind != "psd"
        for qi, q in enumerate(r.quantities):
            u = UNITS[q]
            sub = lc.create_group(q)
            sub.attrs.update(units=u, frame=study.table.frame(q))
            put(sub, "psd", r.psd[qi], f"({u})^2 per line" if lines else f"({u})^2/Hz")
            put(sub, "cumulative_rms", r.cumulative[qi], u)
            put(sub, "zero_crossing", r.zero_crossing[qi], "Hz")


def _write_rms(f: h5py.File, study: FiringStudy) -> None:
    from crankfe.core.dynamics.quantities import UNITS

    g = f.create_group("rms")
    t = study.table
    g.attrs.update(quantity=t.quantity, compare_point=t.compare_point,
                   excitation=t.excitation, frame=t.frame(),
                   highest_load_case=t.highest_load_case(),
                   highest_journal=t.highest_journal(),
                   components=h5_strings(("y", "z", "radial")))  # fmt: skip
    for qi, name in enumerate(study.responses[0].quantities):
        ds = g.create_dataset(name, data=np.stack([r.rms[qi] for r in study.responses]))
        ds.attrs.update(load_cases=h5_strings(study.load_case_names),
                        journals=h5_strings(study.journals), units=UNITS[name],
                        frame=t.frame(name))  # fmt: skip


def write_firing_groups(f: h5py.File, study: FiringStudy) -> None:
    """Add /loads, /response and /rms to an open result file."""
    _write_loads(f, study)
    _write_response(f, study)
    _write_rms(f, study)


def firing_csv(study: FiringStudy) -> str:
    """load_case, journal, quantity, rms_y, rms_z, rms_radial, nu0_y, nu0_z (full
    precision), the quantity's reference frame and the excitation."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["load_case", "journal", "quantity", "unit", "rms_y", "rms_z", "rms_radial",
                "zero_crossing_y_Hz", "zero_crossing_z_Hz", "frame", "excitation"])  # fmt: skip
    from crankfe.core.dynamics.quantities import UNITS

    for r in study.responses:
        for qi, q in enumerate(r.quantities):
            for ji, j in enumerate(r.journals):
                w.writerow([r.load_case, j, q, UNITS[q], *map(repr, r.rms[qi, ji].tolist()),
                            *map(repr, r.zero_crossing[qi, ji].tolist()),
                            study.table.frame(q), study.table.excitation])  # fmt: skip
    return buf.getvalue()


def firing_markdown(title: str, table: RmsTable) -> str:
    """The Fig. 8 table: radial RMS of the reported quantity per journal per load case."""
    from crankfe.core.dynamics.quantities import UNITS

    q = table.quantity
    lines = [f"# {title}: RMS {q} [{UNITS[q]}] at the main journals (radial)", "",
             f"Excitation: {table.excitation}.  Frame: {table.frame()}.", "",
             "| load case | " + " | ".join(table.journals) + " |",
             "|---|" + "---:|" * len(table.journals)]  # fmt: skip
    from .tables import number_format

    fmt = number_format(table.values())
    for lc, row in zip(table.load_cases, table.values()):
        lines.append(f"| {lc} | " + " | ".join(fmt(v) for v in row) + " |")
    hl = table.highest_load_case()
    lines += ["", f"Highest load case (at {table.compare_point}): **{hl}**; "
              f"journal of highest RMS under {hl}: **{table.highest_journal()}** "
              f"(method {table.method})."]  # fmt: skip
    return "\n".join(lines) + "\n"


def write_firing_outputs(
    out_dir: str | Path,
    case: Case,
    model: FEModel,
    modal: ModalResult,
    study: FiringStudy,
    stem: str | None = None,
    extra: Callable[[h5py.File], None] | None = None,
    kind: str = "firing",
) -> FiringFiles:
    """Write ``<stem>.h5`` (/model, /modal, /loads, /response, /rms, + ``extra(f)``),
    ``<stem>_rms.csv`` and ``<stem>_rms.md`` atomically (default stem ``<case>_firing``)."""
    out = Path(out_dir)
    stem = stem or f"{case.name}_firing"
    files = FiringFiles(out / f"{stem}.h5", out / f"{stem}_rms.csv", out / f"{stem}_rms.md")
    with staged([files.h5, files.csv, files.markdown]) as (h5_tmp, csv_tmp, md_tmp):
        write_h5_file(h5_tmp, case, model, modal, kind)
        with h5py.File(h5_tmp, "a") as f:
            f.attrs["analysis"] = "firing response, " + ("free-free" if case.free else "installed")
            write_firing_groups(f, study)
            if extra is not None:
                extra(f)
        csv_tmp.write_text(firing_csv(study), encoding="utf-8")
        md_tmp.write_text(firing_markdown(case.title or case.name, study.table), encoding="utf-8")
    return files


class SweepStore:
    """A sweep's results, safe against interruption at any instant.

    Each finished variant is first written as its own small JSON file in
    ``<stem>.parts/`` (temporary file, then ``os.replace``: a file is either whole or
    absent), then the HDF5 file ``/variants`` is rebuilt from all parts into a
    temporary file and renamed over the old one.  A kill therefore never loses a
    finished variant and never leaves a half-written HDF5 file; a rerun reads the
    parts and skips what is done.
    """

    FIELDS = ("rms", "static_unbalance", "couple_unbalance", "rejected", "ok", "error", "key",
              "t_build", "t_solve", "t_response", "description")  # fmt: skip

    def __init__(self, path: str | Path, attrs: dict[str, object]) -> None:
        self.path = Path(path)
        self.parts = self.path.with_suffix(".parts")
        self.parts.mkdir(parents=True, exist_ok=True)
        self.attrs = {k: v for k, v in attrs.items() if v is not None}
        attrs_file = self.parts / "_attrs.json"
        if attrs_file.exists():
            self.attrs = {**json.loads(attrs_file.read_text()), **self.attrs}
        _atomic_text(attrs_file, json.dumps(self.attrs, default=str))

    def finished(self) -> dict[str, dict[str, object]]:
        """name → fields (``name``, :attr:`FIELDS` and ``verdicts``) of every variant
        written so far."""
        out = {}
        for p in sorted(self.parts.glob("v_*.json")):
            a = json.loads(p.read_text())
            a["verdicts"] = verdicts_of(a.pop("requirements", []))
            out[a["name"]] = a
        return out

    def write(self, r: VariantResult) -> None:
        """Record variant ``r`` (replacing an earlier result of the same name)."""
        import hashlib

        key = hashlib.sha1(r.name.encode()).hexdigest()[:12]
        data = {"name": r.name, **{k: getattr(r, k) for k in self.FIELDS},
                "requirements": [dataclasses.asdict(v) for v in r.verdicts]}  # fmt: skip
        _atomic_text(self.parts / f"v_{key}.json", json.dumps(data))
        self._rebuild()

    def _rebuild(self) -> None:
        tmp = self.path.with_name(f".{self.path.name}.tmp")
        with h5py.File(tmp, "w") as f:
            f.attrs.update(
                {k: str(v) if not isinstance(v, (int, float)) else v for k, v in self.attrs.items()}
            )
            stamp(f, "sweep")
            v = f.create_group("variants")
            for name, res in self.finished().items():
                g = v.create_group(f"v{len(v):04d}")
                g.attrs["name"] = name
                for k in self.FIELDS:
                    g.attrs[k] = res[k]
                verdicts = res["verdicts"]
                assert isinstance(verdicts, tuple)
                g.attrs["requirements"] = json.dumps([dataclasses.asdict(x) for x in verdicts])
        finish(tmp, self.path)


def verdicts_of(data: object) -> tuple[Verdict, ...]:
    """Verdicts from their JSON form (a list of dicts, or its text; absent: none)."""
    items = json.loads(data) if isinstance(data, (str, bytes)) else data
    if not isinstance(items, list):
        return ()
    return tuple(Verdict(**{k: d[k] for k in VERDICT_KEYS}) for d in items)


VERDICT_KEYS = ("name", "kind", "value", "limit", "sense", "unit", "where")


def _atomic_text(path: Path, text: str) -> None:
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(text)
    finish(tmp, path)


__all__ += ["VERDICT_KEYS", "SweepStore", "verdicts_of"]


def sweep_markdown(result: SweepResult) -> str:
    """The ranked Fig. 10 table: variants lowest RMS first, then rejected and failed ones."""
    from .tables import number_format, unbalance_text

    fmt = number_format([row.variant.rms for row in result.ranking() if row.variant.ok], 5)
    lines = [f"# {result.plan_name}: RMS {result.quantity} at {result.target}, "
             f"{result.load_case} [{result.unit}]", "",
             f"Excitation: {result.excitation}.  Frame: {result.frame}.", "",
             "| rank | variant | RMS | vs original % | U static [kg m] | U couple [kg m²] "
             "| status |",
             "|---:|---|---:|---:|---:|---:|---|"]  # fmt: skip
    for row in result.ranking():
        r = row.variant
        rel = "-" if row.change_pct is None else f"{row.change_pct:+.2f}"
        status = f"failed: {r.error}" if row.status == "failed" else row.status
        if row.status == "fails requirements":
            status = "fails " + ", ".join(r.failed_requirements)
        rank = "-" if row.rank is None else str(row.rank)
        rms = fmt(r.rms) if r.ok else "-"
        lines.append(f"| {rank} | {r.name} | {rms} | {rel} | {unbalance_text(r.static_unbalance)}"
                     f" | {unbalance_text(r.couple_unbalance)} | {status} |")  # fmt: skip
    best = result.best
    lines += ["", f"Best variant: **{best.name}**." if best else "No acceptable variant."]
    return "\n".join(lines) + "\n"


__all__ += ["sweep_markdown"]


# --- reading back: `crankfe show` and `crankfe plot` on firing, run and sweep files -------


@dataclass(frozen=True)
class StoredResponse:
    """One load case's journal response as written: psd[q] (f, journal, 2)."""

    load_case: str
    kind: str
    frequencies: np.ndarray
    quantities: tuple[str, ...]
    psd: tuple[np.ndarray, ...]


@dataclass(frozen=True)
class StoredLoadCase:
    """A load case as written in /loads/<name>: its pin and direction."""

    name: str
    pin: int
    direction: str


@dataclass(frozen=True)
class StoredLoads:
    """The load cases of a firing file (as :class:`~crankfe.core.dynamics.loads.LoadSet`
    names them)."""

    cases: tuple[StoredLoadCase, ...]


@dataclass(frozen=True)
class StoredFiring:
    """A firing (or run) result read back: its RMS table (with the one ranking,
    :class:`~crankfe.core.dynamics.ranking.RmsTable`), each load case's spectra and
    its load cases' pins and directions."""

    table: RmsTable
    responses: tuple[StoredResponse, ...]
    loads: StoredLoads = StoredLoads(())


def read_firing(path: str | Path) -> StoredFiring:
    """The /loads, /response and /rms groups of a firing or run result file."""
    with h5py.File(path, "r") as f:
        rms_g, resp_g = f["rms"], f["response"]
        rms = {q: ds[()] for q, ds in rms_g.items()}
        first = next(iter(rms_g.values()))
        names = tuple(_text(v) for v in first.attrs["load_cases"])
        journals = tuple(_text(v) for v in first.attrs["journals"])
        responses, cases = [], []
        for lc in names:
            a = f["loads"][lc].attrs
            cases.append(StoredLoadCase(lc, int(a.get("pin", 0)), _text(a.get("direction", ""))))
            g = resp_g[lc]
            qs = tuple(k for k in g if isinstance(g[k], h5py.Group))
            responses.append(StoredResponse(lc, _text(f["loads"][lc].attrs["kind"]),
                                            g["frequencies"][()], qs,
                                            tuple(g[q]["psd"][()] for q in qs)))  # fmt: skip
        frames = {q: _text(ds.attrs.get("frame", "")) for q, ds in rms_g.items()}
        table = RmsTable(_text(rms_g.attrs["quantity"]), _text(rms_g.attrs["compare_point"]),
                         journals, names, rms, frames, _text(rms_g.attrs.get("excitation", "")),
                         _text(resp_g.attrs["method"]))  # fmt: skip
        return StoredFiring(table, tuple(responses), StoredLoads(tuple(cases)))


def read_sweep(path: str | Path) -> tuple[dict[str, object], list[dict[str, Any]]]:
    """(file attributes, one dict of fields per variant in the order written)."""
    with h5py.File(path, "r") as f:
        attrs = {k: _plain(v) for k, v in f.attrs.items()}
        rows = [{"name": _text(g.attrs["name"]),
                 **{k: _plain(g.attrs[k]) for k in SweepStore.FIELDS if k in g.attrs},
                 "verdicts": verdicts_of(_plain(g.attrs.get("requirements", "[]")))}
                for _, g in sorted(f["variants"].items())]  # fmt: skip
    return attrs, rows


def _text(v: object) -> str:
    return v.decode() if isinstance(v, bytes) else str(v)


def _plain(v: object) -> object:
    if isinstance(v, bytes):
        return v.decode()
    if isinstance(v, np.generic):
        return v.item()
    return v


__all__ += ["StoredFiring", "StoredLoadCase", "StoredLoads", "StoredResponse", "read_firing",
            "read_sweep"]  # fmt: skip
