"""The ``/model`` group of a result file: nodes and their DOF map, beam sections,
superelements, point masses, springs, dampers and parts (the layout in
:mod:`crankfe.io.results`), each numeric column with its ``units``."""

from __future__ import annotations

import h5py
import numpy as np

from crankfe.core.model.model import FEModel

from .h5data import h5_strings, put

__all__ = ["write_model"]

_K_UNITS = "N/m, N/rad, N m/rad by row and column DOF (generalised amplitudes: their own)"
_M_UNITS = "kg, kg m, kg m^2 by row and column DOF (generalised amplitudes: their own)"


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


def write_model(f: h5py.File, model: FEModel) -> None:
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
