"""HDF5 result files and summary tables, written atomically (temporary file, then rename).

Layout of ``<case>.h5`` (all SI; frequencies in Hz)::

    /                 attrs: kind (modal, frf, firing, run, runup, sweep, correlation,
                             update), schema_version, crankfe_version, units, created_utc,
                             case_name, case_title, case_file, case_text, analysis, dof_order
    /model            nodes (n,3), dof_start (n,), dof_size (n,), node_kind (n,), node_name
                      (n,) (the DOF map, docs/results-format.md: node n's DOF are
                      dof_start[n] …, ux … rz of a "displacement" node, the amplitudes of a
                      "generalised" one), beam_nodes (e,2), beam_section (e,),
                      beam_orientation (e,3)
                      attrs: E, nu, rho, planar, n_dof
    /model/sections   name, shape, dims (s,2; NaN padded), A, Iy, Iz, J, ky, kz
    /model/superelements   name, kind (web, segment), node_offsets, nodes (flattened);
                           <i>/K, <i>/M
    /model/point_masses    name, node, mass, inertia (p,3,3), offset (p,3), directions (p,3),
                           axis (p,3: the unit vector of a mass moving along it only, else 0)
    /model/springs         name, node_a, offset_a, node_b (-1 = ground), offset_b, direction,
                           k, c, role (bearing, mount, tie), journal (a bearing's: "J2")
    /model/dampers         (a torsional damper only) name, hub, ring_dof, inertia, k, c, mass
    /model/parts           name, kind, dof_offsets, dofs (each part's global DOF)
    /model/named_points    name, node, kind, xyz (q,3)
    /modal            frequencies, shapes (n_dof, n_modes), families, energy_fractions
                      (attr components), effective_mass (attr components), rigid_frequencies,
                      rigid_shapes (n_dof, n_rigid); attrs orthogonality_error, free
    /modal/mass_properties   mass, cg, inertia of the crankshaft alone (attr covers)
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from datetime import datetime, timezone
from pathlib import Path
from typing import TYPE_CHECKING

import h5py
import numpy as np

from crankfe.core.model.dofmap import DofMap
from crankfe.core.model.model import DOF_NAMES, FEModel
from crankfe.core.runtime.atomic import finish
from crankfe.version import __version__

from .errors import ResultFileError
from .h5data import h5_strings, put
from .results_model import write_model
from .tables import EFFECTIVE_MASS_LABELS, ENERGY_LABELS, mode_rows, modes_csv, modes_markdown

if TYPE_CHECKING:
    from crankfe.core.dynamics.modal import ModalResult

    from .case import Case

__all__ = [
    "DOF_UNITS",
    "ENERGY_NOTE",
    "KINDS",
    "NORMALISATION",
    "SCHEMA_VERSION",
    "OutputFiles",
    "ResultFileError",
    "ResultSummary",
    "file_dofmap",
    "put",
    "read_kind",
    "read_modal",
    "read_summary",
    "stamp",
    "summary_of",
    "write_modal_h5",
    "write_outputs",
]

#: The layout of every result file this version writes; a reader opens only files of
#: a schema it knows (:func:`read_kind`), never guessing a kind from the groups present.
SCHEMA_VERSION = 1
KINDS = ("modal", "frf", "firing", "run", "runup", "sweep", "correlation", "update", "optimize")

_MAX_ATTR = 60_000

#: ``units`` of a mode shape's rows (docs/results-format.md: the DOF map says which is which)
DOF_UNITS = "m (ux, uy, uz rows), rad (rx, ry, rz rows), 1 (generalised amplitudes)"
#: how /modal/shapes is scaled
NORMALISATION = "mass: shapes.T @ M @ shapes = I (modal mass 1 in SI units)"
#: what /modal/mass_properties covers (its attribute covers)
MASS_PROPERTIES_COVER = (
    "the crankshaft alone: its solid and rigid attachments (lumped masses, added "
    "counterweights); not the reciprocating or rotating masses, nor the engine block"
)
#: what a row of /modal/energy_fractions is
ENERGY_NOTE = (
    "each component's share of the mode's kinetic energy, E_g / sum(E_g) with "
    "E_g = phi_g' M_gg phi_g over the group's DOF alone: each in [0, 1], a row sums to 1"
)


@dataclass(frozen=True)
class OutputFiles:
    """Paths of the files one ``crankfe modal`` run writes."""

    h5: Path
    csv: Path
    markdown: Path


@dataclass(frozen=True)
class ResultSummary:
    """What a result file holds (for ``crankfe show``); ``path`` None: of a result not
    yet saved (:func:`summary_of`)."""

    path: Path | None
    crankfe_version: str
    created_utc: str
    case_name: str
    case_title: str
    analysis: str
    n_nodes: int
    n_beams: int
    n_superelements: int
    n_point_masses: int
    n_springs: int
    n_dof: int
    named_points: tuple[str, ...]
    mass: float
    cg: np.ndarray
    inertia: np.ndarray
    free: bool
    frequencies: np.ndarray
    families: tuple[str, ...]
    energy_fractions: np.ndarray
    effective_mass: np.ndarray
    rigid_frequencies: np.ndarray
    orthogonality_error: float
    datasets: tuple[str, ...]


def stamp(f: h5py.File, kind: str) -> None:
    """Mark an open result file as of ``kind``, in this version's schema."""
    assert kind in KINDS, kind
    f.attrs.update(kind=kind, schema_version=SCHEMA_VERSION, crankfe_version=__version__)


def read_kind(path: str | Path) -> str:
    """The ``kind`` of a result file, read from its ``kind`` and ``schema_version``
    attributes (:class:`ResultFileError` if it is none, or of a schema not read here)."""
    p = Path(path)
    if not p.exists():
        raise ResultFileError(p, "no such file")
    if not p.is_file():
        raise ResultFileError(p, "not a regular file")
    try:
        with h5py.File(p, "r") as f:
            attrs = {k: f.attrs[k] for k in ("kind", "schema_version", "crankfe_version")
                     if k in f.attrs}  # fmt: skip
    except OSError as exc:
        raise ResultFileError(p, f"not a crankfe result file (not HDF5: {exc})") from None
    if "kind" not in attrs or "schema_version" not in attrs:
        who = attrs.get("crankfe_version")
        by = f" (written by crankfe {_plain_text(who)})" if who is not None else ""
        why = f"a file of before schema 1{by}, or none of crankfe's: no kind and schema_version"
        raise ResultFileError(p, f"{why}; rerun the command that wrote it")
    kind, version = _plain_text(attrs["kind"]), _schema_number(attrs["schema_version"])
    if version != SCHEMA_VERSION or kind not in KINDS:
        raise ResultFileError(p, f"written by crankfe {_plain_text(attrs.get('crankfe_version'))} "
                                 f"as {kind!r}, schema {version}; this crankfe {__version__} "
                                 f"reads schema {SCHEMA_VERSION}")  # fmt: skip
    return kind


def _schema_number(v: object) -> int:
    """A file's ``schema_version`` as an integer (−1 if it is none, e.g. a string)."""
    try:
        return int(str(_plain_text(v)))
    except ValueError:
        return -1


def _plain_text(v: object) -> str:
    return v.decode() if isinstance(v, bytes) else str(v)


def _as_columns(shapes: np.ndarray, n_dof: int) -> np.ndarray:
    """Mode shapes as (n_dof, n_modes) whichever way the solver stored them."""
    a = np.asarray(shapes, dtype=float)
    if a.ndim == 2 and a.shape[0] != n_dof and a.shape[1] == n_dof:
        return a.T
    return a.reshape(n_dof, -1) if a.size == 0 else a


def _write_modal(f: h5py.File, model: FEModel, result: ModalResult) -> None:
    g = f.create_group("modal")
    g.attrs.update(orthogonality_error=float(result.orthogonality_error), free=bool(result.free))
    put(g, "frequencies", np.asarray(result.frequencies, dtype=float), "Hz")
    sh = put(g, "shapes", _as_columns(result.shapes, model.n_dof), DOF_UNITS)
    sh.attrs["normalisation"] = NORMALISATION
    put(g, "families", h5_strings(result.families), None)
    ef = put(g, "energy_fractions", np.asarray(result.energy_fractions, float), "1")
    ef.attrs["components"] = h5_strings(ENERGY_LABELS)
    ef.attrs["note"] = ENERGY_NOTE
    em = put(g, "effective_mass", np.asarray(result.effective_mass, float),
             "kg (x, y, z); kg m^2 (rx, ry, rz about the CG)")  # fmt: skip
    em.attrs["components"] = h5_strings(EFFECTIVE_MASS_LABELS)
    put(g, "rigid_frequencies", np.asarray(result.rigid_frequencies, float), "Hz")
    rs = put(g, "rigid_shapes", _as_columns(result.rigid_shapes, model.n_dof), DOF_UNITS)
    rs.attrs["normalisation"] = NORMALISATION
    mp = g.create_group("mass_properties")
    mp.attrs["covers"] = MASS_PROPERTIES_COVER
    put(mp, "mass", float(result.mass_properties.mass), "kg")
    put(mp, "cg", np.asarray(result.mass_properties.cg, dtype=float), "m")
    put(mp, "inertia", np.asarray(result.mass_properties.inertia, dtype=float), "kg m^2")


def write_h5_file(
    path: Path, case: Case, model: FEModel, result: ModalResult, kind: str = "modal"
) -> None:
    """A new result file of ``kind``: root attributes, /model and /modal."""
    with h5py.File(path, "w") as f:
        stamp(f, kind)
        f.attrs.update(
            units="SI",
            created_utc=datetime.now(timezone.utc).isoformat(timespec="seconds"),
            case_name=case.name,
            case_title=case.title or case.name,
            case_file=str(case.path),
            analysis="modal, free-free" if result.free else "modal, installed",
            dof_order=" ".join(DOF_NAMES),
        )
        if len(case.text.encode("utf-8")) < _MAX_ATTR:
            f.attrs["case_text"] = case.text
        else:  # HDF5 attributes are limited to 64 kB: keep long case files as a dataset
            f.attrs["case_text"] = "(see dataset /case_text)"
            f.create_dataset("case_text", data=case.text, dtype=h5py.string_dtype())
        write_model(f, model)
        _write_modal(f, model, result)


@contextlib.contextmanager
def staged(targets: list[Path]) -> Iterator[list[Path]]:
    """Temporary files next to ``targets``; renamed onto them only if the block succeeds."""
    temps: list[Path] = []
    try:
        for target in targets:
            target.parent.mkdir(parents=True, exist_ok=True)
            fd, name = tempfile.mkstemp(dir=target.parent, prefix=f".{target.name}.", suffix=".tmp")
            os.close(fd)
            temps.append(Path(name))
        yield temps
        for target in targets:  # what would stop a rename, before the first one
            if target.is_dir():
                raise IsADirectoryError(f"{target}: is a directory, not a file")
        for tmp, target in zip(temps, targets, strict=True):
            finish(tmp, target)  # the umask's mode (mkstemp alone gives 0600), then rename
    finally:
        for tmp in temps:
            tmp.unlink(missing_ok=True)


def _atomic(path: Path, write: Callable[[Path], None]) -> None:
    with staged([path]) as (tmp,):
        write(tmp)


def write_modal_h5(path: str | Path, case: Case, model: FEModel, result: ModalResult) -> None:
    """Write the HDF5 result file atomically."""
    _atomic(Path(path), lambda tmp: write_h5_file(tmp, case, model, result))


def write_outputs(
    out_dir: str | Path, case: Case, model: FEModel, result: ModalResult
) -> OutputFiles:
    """Write ``<case>.h5``, ``<case>_modes.csv`` and ``<case>_modes.md`` into ``out_dir``.

    All three are staged as temporary files first: on any failure none is written.
    """
    out = Path(out_dir)
    files = OutputFiles(out / f"{case.name}.h5", out / f"{case.name}_modes.csv",
                        out / f"{case.name}_modes.md")  # fmt: skip
    rows = mode_rows(result.frequencies, result.families, result.energy_fractions,
                     result.effective_mass)  # fmt: skip
    title = case.title or case.name
    n_rigid = int(np.asarray(result.rigid_frequencies).size)
    mp = result.mass_properties
    scale = (float(mp.mass), float(np.trace(np.asarray(mp.inertia))))
    md = modes_markdown(title, rows, n_rigid, float(result.orthogonality_error), scale)
    with staged([files.h5, files.csv, files.markdown]) as (h5_tmp, csv_tmp, md_tmp):
        write_h5_file(h5_tmp, case, model, result)
        csv_tmp.write_text(modes_csv(rows), encoding="utf-8")
        md_tmp.write_text(md, encoding="utf-8")
    return files


def _str_tuple(ds: h5py.Dataset) -> tuple[str, ...]:
    return tuple(v.decode() if isinstance(v, bytes) else str(v) for v in ds[()])


def read_summary(path: str | Path) -> ResultSummary:
    """Read the summary of a result file (raises OSError / KeyError if it is not one)."""
    with h5py.File(path, "r") as f:
        a, m, r = f.attrs, f["model"], f["modal"]
        names: list[str] = []
        f.visit(lambda n: names.append(n) if isinstance(f[n], h5py.Dataset) else None)
        return ResultSummary(
            path=Path(path),
            crankfe_version=str(a["crankfe_version"]),
            created_utc=str(a["created_utc"]),
            case_name=str(a["case_name"]),
            case_title=str(a["case_title"]),
            analysis=str(a["analysis"]),
            n_nodes=int(m["nodes"].shape[0]),
            n_beams=int(m["beam_nodes"].shape[0]),
            n_superelements=int(m["superelements/name"].shape[0]),
            n_point_masses=int(m["point_masses/name"].shape[0]),
            n_springs=int(m["springs/name"].shape[0]),
            n_dof=int(m.attrs["n_dof"]),
            named_points=_str_tuple(m["named_points/name"]),
            mass=float(r["mass_properties/mass"][()]),
            cg=r["mass_properties/cg"][()],
            inertia=r["mass_properties/inertia"][()],
            free=bool(r.attrs["free"]),
            frequencies=r["frequencies"][()],
            families=_str_tuple(r["families"]),
            energy_fractions=r["energy_fractions"][()],
            effective_mass=r["effective_mass"][()],
            rigid_frequencies=r["rigid_frequencies"][()],
            orthogonality_error=float(r.attrs["orthogonality_error"]),
            datasets=tuple(names),
        )


def read_modal(path: str | Path) -> ModalResult:
    """The /modal group of a result file as the :class:`ModalResult` that was written."""
    from crankfe.core.dynamics.modal import ModalResult
    from crankfe.core.geometry.massprops import MassProperties

    with h5py.File(path, "r") as f:
        r = f["modal"]
        mp = r["mass_properties"]
        return ModalResult(
            frequencies=r["frequencies"][()],
            shapes=r["shapes"][()],
            families=_str_tuple(r["families"]),
            energy_fractions=r["energy_fractions"][()],
            effective_mass=r["effective_mass"][()],
            rigid_frequencies=r["rigid_frequencies"][()],
            rigid_shapes=r["rigid_shapes"][()],
            orthogonality_error=float(r.attrs["orthogonality_error"]),
            mass_properties=MassProperties(float(mp["mass"][()]), mp["cg"][()], mp["inertia"][()]),
            free=bool(r.attrs["free"]),
        )


def summary_of(case: Case, model: FEModel, result: ModalResult, analysis: str) -> ResultSummary:
    """The summary that :func:`read_summary` gives of a file of ``model`` and ``result``
    (not yet written: no path, version stamp or datasets)."""
    mp = result.mass_properties
    return ResultSummary(
        path=None,
        crankfe_version=__version__,
        created_utc="",
        case_name=case.name,
        case_title=case.title or case.name,
        analysis=analysis,
        n_nodes=model.n_nodes,
        n_beams=model.n_beams,
        n_superelements=len(model.superelements),
        n_point_masses=len(model.point_masses),
        n_springs=len(model.springs),
        n_dof=model.n_dof,
        named_points=tuple(p.name for p in model.named_points),
        mass=float(mp.mass),
        cg=np.asarray(mp.cg),
        inertia=np.asarray(mp.inertia),
        free=bool(result.free),
        frequencies=np.asarray(result.frequencies),
        families=tuple(result.families),
        energy_fractions=np.asarray(result.energy_fractions),
        effective_mass=np.asarray(result.effective_mass),
        rigid_frequencies=np.asarray(result.rigid_frequencies),
        orthogonality_error=float(result.orthogonality_error),
        datasets=(),
    )


def file_dofmap(model: h5py.Group) -> DofMap:
    """The DOF map of a result file's ``/model`` (dof_size and node_kind: see
    docs/results-format.md).  A file older than node_kind reads as displacement nodes of
    its dof_size; one older than dof_size, as 6 DOF on every node (as it was written)."""
    n = int(model["nodes"].shape[0])
    if "dof_size" not in model:
        return DofMap.of(n, {})
    kinds = _str_tuple(model["node_kind"]) if "node_kind" in model else ["displacement"] * n
    return DofMap(model["dof_size"][()], np.array([k == "generalised" for k in kinds]))
