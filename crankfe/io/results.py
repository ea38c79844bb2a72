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
from collections.abc import Callable, Iterable, Iterator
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

_STR = h5py.string_dtype()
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
_K_UNITS = "N/m, N/rad, N m/rad by row and column DOF (generalised amplitudes: their own)"
_M_UNITS = "kg, kg m, kg m^2 by row and column DOF (generalised amplitudes: their own)"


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


def h5_strings(values: Iterable[object]) -> np.ndarray:
    """Strings as an HDF5 variable-length string array."""
    return np.array([str(v) for v in values], dtype=_STR)


def put(g: h5py.Group, name: str, data: object, units: str | None, **kw: object) -> h5py.Dataset:
    """Dataset ``name`` in ``g`` with its ``units`` attribute: an SI unit, ``"1"`` for a
    dimensionless number, count, index or flag; None only for text (docs/results-format.md)."""
    ds = g.create_dataset(name, data=data, **kw)
    if units is not None:
        ds.attrs["units"] = units
    return ds


def _columns(group: h5py.Group, columns: dict[str, object], units: dict[str, str]) -> None:
    """One dataset per column; a column not in ``units`` is text."""
    for name, data in columns.items():
        put(group, name, data, units.get(name))


def _write_sections(g: h5py.Group, model: FEModel) -> None:
    secs = model.sections
    dims = np.full((len(secs), 2), np.nan)
    for i, sec in enumerate(secs):
        dims[i, : len(sec.dims)] = sec.dims[:2]
    cols: dict[str, object] = {"name": h5_strings(s.name for s in secs)}
    cols["shape"] = h5_strings(s.shape for s in secs)
    cols["dims"] = dims
    for attr in ("A", "Iy", "Iz", "J", "ky", "kz"):
        cols[attr] = np.array([getattr(s, attr) for s in secs], dtype=float)
    units = {"dims": "m", "A": "m^2", "Iy": "m^4", "Iz": "m^4", "J": "m^4", "ky": "1", "kz": "1"}
    _columns(g.create_group("sections"), cols, units)


def _write_superelements(g: h5py.Group, model: FEModel) -> None:
    ses = model.superelements
    grp = g.create_group("superelements")
    sizes = [len(se.nodes) for se in ses]
    grp.create_dataset("name", data=h5_strings(se.name for se in ses))
    grp.create_dataset("kind", data=h5_strings(se.kind for se in ses))  # web or segment
    put(grp, "node_offsets", np.concatenate([[0], np.cumsum(sizes)]).astype(int), "1")
    put(grp, "nodes", np.array([n for se in ses for n in se.nodes], dtype=int), "1")
    for i, se in enumerate(ses):
        sub = grp.create_group(str(i))
        sub.attrs["name"] = se.name
        sub.attrs["kind"] = se.kind
        put(sub, "K", np.asarray(se.Ke), _K_UNITS)
        put(sub, "M", np.asarray(se.Me), _M_UNITS)


def _write_point_masses(g: h5py.Group, model: FEModel) -> None:
    pms = model.point_masses
    directions = np.array([pm.along() > 0.0 for pm in pms], dtype=bool).reshape(-1, 3)
    axis = np.array([pm.axis or (0.0, 0.0, 0.0) for pm in pms], dtype=float).reshape(-1, 3)
    cols: dict[str, object] = {
        "name": h5_strings(p.name for p in pms),
        "node": np.array([p.node for p in pms], dtype=int),
        "mass": np.array([p.mass for p in pms], dtype=float),
        "inertia": np.array([np.asarray(p.inertia) for p in pms], dtype=float).reshape(-1, 3, 3),
        "offset": np.array([np.asarray(p.offset) for p in pms], dtype=float).reshape(-1, 3),
        "directions": directions,
        "axis": axis,
    }
    units = {"node": "1", "mass": "kg", "inertia": "kg m^2", "offset": "m", "directions": "1",
             "axis": "1"}  # fmt: skip
    _columns(g.create_group("point_masses"), cols, units)


def _write_springs(g: h5py.Group, model: FEModel) -> None:
    sps = model.springs

    def vec(attr: str) -> np.ndarray:
        return np.array([np.asarray(getattr(s, attr)) for s in sps], dtype=float).reshape(-1, 3)

    cols: dict[str, object] = {
        "name": h5_strings(s.name for s in sps),
        "node_a": np.array([s.node_a for s in sps], dtype=int),
        "node_b": np.array([s.node_b for s in sps], dtype=int),
        "offset_a": vec("offset_a"),
        "offset_b": vec("offset_b"),
        "direction": vec("direction"),
        "k": np.array([s.k for s in sps], dtype=float),
        "c": np.array([s.c for s in sps], dtype=float),
        "role": h5_strings(s.role for s in sps),  # bearing, mount or tie
        "journal": h5_strings(s.journal for s in sps),  # a bearing's journal ("J2"), else ""
    }
    units = {"node_a": "1", "node_b": "1", "offset_a": "m", "offset_b": "m", "direction": "1",
             "k": "N/m", "c": "N s/m"}  # fmt: skip
    _columns(g.create_group("springs"), cols, units)


def _write_dampers(g: h5py.Group, model: FEModel) -> None:
    """/model/dampers (only with one): the torsional dampers' hub node, ring DOF, ring
    inertia, coupling stiffness and damping, ring mass."""
    ds = model.dampers
    if not ds:
        return
    cols: dict[str, object] = {
        "name": h5_strings(d.name for d in ds),
        "hub": np.array([d.hub for d in ds], dtype=int),
        "ring_dof": np.array([d.ring_dof(model.dofmap) for d in ds], dtype=int),
        "inertia": np.array([d.inertia for d in ds], dtype=float),
        "k": np.array([d.k for d in ds], dtype=float),
        "c": np.array([d.c for d in ds], dtype=float),
        "mass": np.array([d.mass for d in ds], dtype=float),
    }
    units = {"hub": "1", "ring_dof": "1", "inertia": "kg m^2", "k": "N m/rad", "c": "N m s/rad",
             "mass": "kg"}  # fmt: skip
    _columns(g.create_group("dampers"), cols, units)


def _write_parts(g: h5py.Group, model: FEModel) -> None:
    """/model/parts: every part's name, kind and the global DOF it acts on (its
    elements' DOF one after another: ``dofs[dof_offsets[i] : dof_offsets[i + 1]]``)."""
    parts, dm = model.parts, model.dofmap
    dofs = [p.dofs(dm).ravel() for p in parts]
    sizes = [d.size for d in dofs]
    cols: dict[str, object] = {
        "name": h5_strings(p.name for p in parts),
        "kind": h5_strings(p.kind for p in parts),
        "dof_offsets": np.concatenate([[0], np.cumsum(sizes)]).astype(int),
        "dofs": np.concatenate([*dofs, np.zeros(0, int)]).astype(int),
    }
    _columns(g.create_group("parts"), cols, {"dof_offsets": "1", "dofs": "1"})


def _write_model(f: h5py.File, model: FEModel) -> None:
    g = f.create_group("model")
    g.attrs.update(E=model.material.E, nu=model.material.nu, rho=model.material.rho)
    g.attrs.update(planar=bool(model.planar), n_dof=int(model.n_dof))
    put(g, "nodes", np.asarray(model.nodes, dtype=float), "m")
    # the DOF map (docs/results-format.md): node n's DOF are dof_start[n] … + dof_size[n] − 1,
    # ux … rz of a "displacement" node, the amplitudes of a "generalised" one
    dm = model.dofmap
    put(g, "dof_start", dm.start[:-1].astype(int), "1")
    put(g, "dof_size", dm.sizes.astype(int), "1")
    put(g, "node_kind", h5_strings(dm.kinds()), None)
    put(g, "node_name", h5_strings(dm.node_name(n) for n in range(model.n_nodes)), None)
    put(g, "beam_nodes", np.asarray(model.beam_nodes, dtype=int).reshape(-1, 2), "1")
    put(g, "beam_section", np.asarray(model.beam_section, dtype=int), "1")
    put(g, "beam_orientation", np.asarray(model.beam_orientation, dtype=float), "1")
    _write_sections(g, model)
    _write_superelements(g, model)
    _write_point_masses(g, model)
    _write_springs(g, model)
    _write_dampers(g, model)
    _write_parts(g, model)
    pts = model.named_points
    _columns(
        g.create_group("named_points"),
        {
            "name": h5_strings(p.name for p in pts),
            "node": np.array([p.node for p in pts], dtype=int),
            "kind": h5_strings(p.kind for p in pts),
            "xyz": np.asarray(model.nodes, dtype=float)[[p.node for p in pts]].reshape(-1, 3),
        },
        {"node": "1", "xyz": "m"},
    )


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
            f.create_dataset("case_text", data=case.text, dtype=_STR)
        _write_model(f, model)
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
