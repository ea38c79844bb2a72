"""Independent solid-FE (gmsh + CalculiX C3D10) modal reference for bare crankshafts.

Usage::

    python validation/solid_reference.py [names...] [--sizes 0.010 0.008 0.0065] [--modes 16]
                                         [--refine 1.0] [--reuse]
    python validation/solid_reference.py --cylinder      # pipeline sanity check

Default sizes are DEFAULT_SIZE_FACTORS × the mean web thickness of each geometry.

For every geometry of :data:`validation.geometries.GEOMETRIES` the solid is built
from the primitives (OCC cylinders and boxes fused into one volume), meshed with
quadratic tetrahedra at several element sizes, solved free-free with ``ccx``
(*FREQUENCY), and the elastic modes are written to ``validation/reference/<name>.json``
with frequencies per mesh, a Richardson estimate, mode family (planar cranks) and
cross-section descriptors (mean translation + best-fit rotation of the slices at the
centres of the main journals and crank pins) for MAC pairing with the beam model.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import os
import re
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import gmsh
import numpy as np
from scipy.integrate import quad
from scipy.optimize import linear_sum_assignment

HERE = Path(__file__).resolve().parent
sys.path[:0] = [str(HERE), str(HERE.parent)]

from geometries import GEOMETRIES, STEEL  # noqa: E402

from crankfe.core.geometry.geometry import (  # noqa: E402
    Crankshaft,
    journal_spans,
    pin_spans,
    shaft_length,
    unit_radial,
    web_placements,
)
from crankfe.core.geometry.webshape import FanWeb  # noqa: E402

WORK = HERE / "work"
OUT = HERE / "reference"
N_RIGID = 6
REUSE = False  # set by --reuse: take mesh and results from an existing work directory
REFINE_AT = "circles"  # set by --refine-at: which circular edges --refine grades
# default element sizes relative to the mean web thickness (i4_reference: 10, 8, 6.5 mm)
DEFAULT_SIZE_FACTORS = (0.53, 0.42, 0.34)
# gmsh tet10 edge order 01,12,20,30,32,31  ->  CalculiX/Abaqus C3D10 01,12,20,03,13,23
GMSH_TO_CCX_TET10 = [0, 1, 2, 3, 4, 5, 6, 7, 9, 8]
TET10_EDGES_CCX = [(0, 1), (1, 2), (2, 0), (0, 3), (1, 3), (2, 3)]


@dataclass
class Mesh:
    """Quadratic tetrahedral mesh: node ids/coords, C3D10 connectivity (CalculiX order)."""

    node_ids: np.ndarray  # (n,)
    coords: np.ndarray  # (n, 3)
    elems: np.ndarray  # (m, 10) node *indices* (0-based rows of coords)
    n_volumes: int
    n_graded_curves: int | None = None  # circular curves graded by --refine


@dataclass
class Slice:
    """Cross-section slice at the axial centre of a journal or pin."""

    name: str
    x: float
    centre: np.ndarray  # point on the part axis at x
    nodes: np.ndarray  # node indices


# --------------------------------------------------------------------------- geometry


def _add_x_cylinder(
    x0: float, cyl_len: float, radius: float, y: float = 0.0, z: float = 0.0
) -> int:
    return gmsh.model.occ.addCylinder(x0, y, z, cyl_len, 0.0, 0.0, radius)


def _add_web(x0: float, x1: float, web, angle: float, r: float) -> list[int]:
    """Web built at angle 0 (radial = +y, tangential = +z), rotated about x.

    A rectangular :class:`Web` is one box; a :class:`FanWeb` is its parts (they overlap
    and are fused with everything else later).
    """
    if isinstance(web, FanWeb):
        tags = _add_fan_web_parts(x0, x1, web, r)
    else:
        s0 = -web.counterweight_extent
        tags = [
            gmsh.model.occ.addBox(
                x0, s0, -0.5 * web.width, x1 - x0, r + web.pin_extent - s0, web.width
            )
        ]
    gmsh.model.occ.rotate([(3, t) for t in tags], 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, angle)
    return tags


def _add_fan_web_parts(x0: float, x1: float, web: FanWeb, r: float) -> list[int]:
    """Fan web at angle 0: arm box s ∈ [0, r], |τ| ≤ arm_width/2; pin boss and journal
    boss cylinders; the counterweight sector about the axis, centred on −s (−y), its
    thickness centred on the web's mid-plane."""
    occ = gmsh.model.occ
    t = x1 - x0
    w = web.arm_width
    tags = [
        occ.addBox(x0, 0.0, -0.5 * w, t, r, w),
        _add_x_cylinder(x0, t, web.pin_boss_radius, r, 0.0),
        _add_x_cylinder(x0, t, web.journal_boss_radius),
    ]
    cw = web.counterweight
    if cw is not None:
        tc = t if cw.thickness is None else cw.thickness
        xc = 0.5 * (x0 + x1) - 0.5 * tc
        sector = occ.addCylinder(xc, 0.0, 0.0, tc, 0.0, 0.0, cw.radius, angle=2 * cw.half_angle)
        # OCC picks the sector's start direction itself: turn its bisector onto −y
        _, cy, cz = occ.getCenterOfMass(3, sector)
        if math.hypot(cy, cz) < 1e-3 * cw.radius:
            raise RuntimeError("counterweight sector centroid on the axis")
        occ.rotate([(3, sector)], 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, math.pi - math.atan2(cz, cy))
        tags.append(sector)
    return tags


def build_crank_occ(crank: Crankshaft) -> list[int]:
    """Add every primitive of the crankshaft to the OCC model; return volume tags."""
    tags = []
    if crank.nose is not None:
        tags.append(_add_x_cylinder(0.0, crank.nose.length, crank.nose.radius))
    for (a, b), j in zip(journal_spans(crank), crank.journals, strict=True):
        tags.append(_add_x_cylinder(a, b - a, j.radius))
    for (a, b), t in zip(pin_spans(crank), crank.throws, strict=True):
        c = crank.crank_radius * unit_radial(t.angle)
        tags.append(_add_x_cylinder(a, b - a, t.pin.radius, c[1], c[2]))
    for wp in web_placements(crank):
        tags.extend(_add_web(wp.x0, wp.x1, wp.web, wp.angle, crank.crank_radius))
    if crank.flange is not None:
        x_end = journal_spans(crank)[-1][1]
        tags.append(_add_x_cylinder(x_end, crank.flange.length, crank.flange.radius))
    return tags


def _union_length(intervals: list[tuple[float, float]]) -> float:
    """Total length of a union of closed intervals (empty ones, lo ≥ hi, ignored)."""
    total, end = 0.0, -math.inf
    for lo, hi in sorted(iv for iv in intervals if iv[1] > iv[0]):
        if hi > end:
            total += hi - max(lo, end)
            end = hi
    return total


def fan_web_area(web: FanWeb, r: float, with_counterweight: bool = True) -> float:
    """Area of a fan web's outline in the (s, τ) plane [m²], independently of crankfe.

    Every part is convex (the sector too, as its half-angle is ≤ 90°), so at each τ it
    covers one interval of s; the union's length is integrated over τ (adaptive
    quadrature, break points at the parts' τ limits).
    """
    cw = web.counterweight if with_counterweight else None
    if cw is not None and not 0.0 < cw.half_angle <= 0.5 * math.pi:
        raise ValueError("counterweight half-angle must lie in (0, 90°]")
    rp, rj, hw = web.pin_boss_radius, web.journal_boss_radius, 0.5 * web.arm_width

    def disk(c: float, rad: float, tau: float) -> tuple[float, float]:
        if abs(tau) >= rad:
            return (0.0, 0.0)
        d = math.sqrt(rad * rad - tau * tau)
        return (c - d, c + d)

    def length(tau: float) -> float:
        iv = [disk(r, rp, tau), disk(0.0, rj, tau)]
        if abs(tau) <= hw:
            iv.append((0.0, r))
        if cw is not None and abs(tau) < cw.radius:
            # polar angle φ from −s: s = −ρ cos φ, τ = ρ sin φ, |φ| ≤ half_angle, ρ ≤ R
            far = -math.sqrt(cw.radius**2 - tau * tau)
            near = -abs(tau) / math.tan(cw.half_angle) if cw.half_angle < 0.5 * math.pi else 0.0
            iv.append((far, near))
        return _union_length(iv)

    reach = [rp, rj, hw] + ([cw.radius, cw.radius * math.sin(cw.half_angle)] if cw else [])
    top = max(reach)
    pts = sorted({p for p in reach if p < top})
    area, err = quad(length, 0.0, top, points=pts or None, limit=500, epsabs=0.0, epsrel=1e-12)
    if err > 1e-9 * area:
        raise RuntimeError(f"fan web area quadrature error {err:.2e} of {area:.6e}")
    return 2.0 * area  # symmetric in τ


def web_volume(web, thickness_span: float, r: float) -> float:
    """Volume of one web [m³] (closed form for a block, quadrature for a fan web)."""
    if isinstance(web, FanWeb):
        full = fan_web_area(web, r, with_counterweight=False)
        cw = web.counterweight
        if cw is None:
            return thickness_span * full
        tc = thickness_span if cw.thickness is None else cw.thickness
        if tc > thickness_span:
            raise NotImplementedError("counterweight thicker than its web")
        return thickness_span * full + tc * (fan_web_area(web, r) - full)
    return thickness_span * web.width * (r + web.pin_extent + web.counterweight_extent)


def occ_web_volume(wp, r: float) -> float:
    """The same web's volume from OpenCASCADE (its parts fused alone, ``getMass``)."""
    gmsh.initialize()
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.model.add("web")
        tags = _add_web(wp.x0, wp.x1, wp.web, wp.angle, r)
        _fuse_all(tags)
        vols = gmsh.model.getEntities(3)
        return sum(gmsh.model.occ.getMass(3, t) for _, t in vols)
    finally:
        gmsh.finalize()


def exact_volume(crank: Crankshaft) -> float:
    """Volume of the primitives [m³]: journals, pins, nose and flange touch the webs
    face to face (no overlap); each web's own volume from :func:`web_volume`."""
    cyls = list(crank.journals) + [t.pin for t in crank.throws]
    cyls += [c for c in (crank.nose, crank.flange) if c is not None]
    v = sum(math.pi * c.radius**2 * c.length for c in cyls)
    for wp in web_placements(crank):
        v += web_volume(wp.web, wp.x1 - wp.x0, crank.crank_radius)
    return v


def web_records(crank: Crankshaft) -> list[dict]:
    """Per web: kind, axial span, volume by quadrature / closed form and by OCC."""
    out = []
    for wp in web_placements(crank):
        v = web_volume(wp.web, wp.x1 - wp.x0, crank.crank_radius)
        v_occ = occ_web_volume(wp, crank.crank_radius)
        if abs(v_occ / v - 1.0) > 1e-6:
            raise RuntimeError(f"web {wp.throw} {wp.side}: volume {v:.9e} vs OCC {v_occ:.9e}")
        out.append(
            dict(
                throw=wp.throw,
                side=wp.side,
                kind=type(wp.web).__name__,
                x0=wp.x0,
                x1=wp.x1,
                volume=v,
                volume_occ=v_occ,
            )
        )
    return out


# --------------------------------------------------------------------------- meshing


def _fuse_all(tags: list[int]) -> None:
    occ = gmsh.model.occ
    if len(tags) > 1:
        occ.fuse([(3, tags[0])], [(3, t) for t in tags[1:]])
    occ.removeAllDuplicates()
    occ.synchronize()


def _set_mesh_options(h: float) -> None:
    opt = gmsh.option.setNumber
    opt("General.Terminal", 0)
    opt("General.NumThreads", 1)  # deterministic meshes
    opt("Mesh.MeshSizeMax", h)
    opt("Mesh.MeshSizeMin", 0.1 * h)
    opt("Mesh.MeshSizeFromCurvature", 0)
    opt("Mesh.Algorithm", 6)
    opt("Mesh.Algorithm3D", 1)  # Delaunay: deterministic
    opt("Mesh.ElementOrder", 2)
    opt("Mesh.HighOrderOptimize", 0)


def _circle_of(tag: int) -> tuple[float, np.ndarray, float]:
    """(x, centre (y, z), radius) of a circular curve normal to x, from three points."""
    lo, hi = gmsh.model.getParametrizationBounds(1, tag)
    u = (
        np.linspace(lo[0], hi[0], 3)
        if hi[0] - lo[0] < 2 * math.pi - 1e-9
        else np.array([0.0, 2.0, 4.0])
    )
    p = np.array(gmsh.model.getValue(1, tag, list(u))).reshape(-1, 3)
    if np.ptp(p[:, 0]) > 1e-9:
        return math.nan, np.full(2, math.nan), math.nan
    a, b, c = p[:, 1:]
    d = 2.0 * (a[0] * (b[1] - c[1]) + b[0] * (c[1] - a[1]) + c[0] * (a[1] - b[1]))
    sq = [q @ q for q in (a, b, c)]
    cen = (
        np.array(
            [
                sq[0] * (b[1] - c[1]) + sq[1] * (c[1] - a[1]) + sq[2] * (a[1] - b[1]),
                sq[0] * (c[0] - b[0]) + sq[1] * (a[0] - c[0]) + sq[2] * (b[0] - a[0]),
            ]
        )
        / d
    )
    return float(p[0, 0]), cen, float(np.linalg.norm(a - cen))


def junction_selector(crank: Crankshaft):
    """Predicate on circular curves: True for the re-entrant circles only, i.e. those
    of a journal, pin or nose radius about their own axis (journal/pin–web junctions,
    nose and flange steps) and, for fan webs with a thinner counterweight, the journal
    boss arcs at the counterweight's faces (the steps from the boss to the
    counterweight).  Leaves out the convex boss, counterweight and flange rims."""
    tol = 1e-6
    on_axis = {round(c.radius, 9) for c in crank.journals}
    if crank.nose is not None:
        on_axis.add(round(crank.nose.radius, 9))
    pins = [(crank.crank_radius * unit_radial(t.angle)[1:], t.pin.radius) for t in crank.throws]
    steps = []  # (x0, x1, boss radius) of webs whose counterweight is thinner
    for wp in web_placements(crank):
        cw = getattr(wp.web, "counterweight", None)
        if cw is not None and cw.thickness is not None and cw.thickness < wp.x1 - wp.x0:
            steps.append((wp.x0, wp.x1, wp.web.journal_boss_radius))

    def select(tag: int) -> bool:
        x, cen, rad = _circle_of(tag)
        if not math.isfinite(rad):
            return False
        if np.linalg.norm(cen) < tol:
            if any(abs(rad - ra) < tol for ra in on_axis):
                return True
            return any(x0 + tol < x < x1 - tol and abs(rad - rb) < tol for x0, x1, rb in steps)
        return any(np.linalg.norm(cen - pc) < tol and abs(rad - rp) < tol for pc, rp in pins)

    return select


def _refine_circles(h: float, factor: float, select=None) -> int:
    """Grade the size down to ``factor`` × h near every circular edge (or those for
    which ``select(tag)`` is true); returns the number of curves graded.

    The journal/pin–web junctions and the diameter steps are re-entrant edges whose
    stress singularity makes uniform meshes converge slowly (∝ h^~1 in frequency).
    """
    if factor >= 1.0:
        return 0
    curves = [t for _, t in gmsh.model.getEntities(1) if gmsh.model.getType(1, t) == "Circle"]
    if select is not None:
        curves = [t for t in curves if select(t)]
    fld = gmsh.model.mesh.field
    dist = fld.add("Distance")
    fld.setNumbers(dist, "CurvesList", curves)
    fld.setNumber(dist, "Sampling", 200)
    thr = fld.add("Threshold")
    fld.setNumber(thr, "InField", dist)
    fld.setNumber(thr, "SizeMin", factor * h)
    fld.setNumber(thr, "SizeMax", h)
    fld.setNumber(thr, "DistMin", 0.5 * factor * h)
    fld.setNumber(thr, "DistMax", 1.5 * h)
    fld.setAsBackgroundMesh(thr)
    return len(curves)


def _extract_mesh() -> Mesh:
    tags, xyz, _ = gmsh.model.mesh.getNodes()
    coords = xyz.reshape(-1, 3)
    lookup = np.full(int(tags.max()) + 1, -1, dtype=np.int64)
    lookup[tags.astype(np.int64)] = np.arange(len(tags))
    etypes, _, enodes = gmsh.model.mesh.getElements(dim=3)
    if list(etypes) != [11]:
        raise RuntimeError(f"expected only tet10 (gmsh type 11), got {list(etypes)}")
    conn = lookup[enodes[0].astype(np.int64)].reshape(-1, 10)[:, GMSH_TO_CCX_TET10]
    used = np.unique(conn)
    remap = np.full(len(tags), -1, dtype=np.int64)
    remap[used] = np.arange(len(used))
    n_vol = len(gmsh.model.getEntities(3))
    return Mesh(np.arange(1, len(used) + 1), coords[used], remap[conn], n_vol)


def mesh_model(build, h: float, refine: float = 1.0, select=None) -> Mesh:
    """Build with ``build()`` (adds OCC volumes, returns tags), fuse, mesh at size h.

    ``refine`` < 1 grades the size to refine × h at circular (re-entrant) edges
    (those ``select`` accepts, if given: :func:`junction_selector`).
    """
    gmsh.initialize()
    try:
        gmsh.model.add("solid")
        _set_mesh_options(h)
        _fuse_all(build())
        n_vol = len(gmsh.model.getEntities(3))
        if n_vol != 1:
            raise RuntimeError(f"the fused solid has {n_vol} volumes, expected 1")
        n_graded = _refine_circles(h, refine, select)
        gmsh.model.mesh.generate(3)
        mesh = _extract_mesh()
        mesh.n_graded_curves = n_graded
        return mesh
    finally:
        gmsh.finalize()


def check_tet10_ordering(mesh: Mesh) -> float:
    """Max distance of a mid-side node from the midpoint of its CalculiX edge / edge length.

    Curved boundary edges give small non-zero values; a wrong ordering gives ~0.5+.
    """
    c = mesh.coords[mesh.elems]
    worst = 0.0
    for k, (a, b) in enumerate(TET10_EDGES_CCX):
        mid = 0.5 * (c[:, a] + c[:, b])
        length = np.linalg.norm(c[:, a] - c[:, b], axis=1)
        worst = max(worst, float(np.max(np.linalg.norm(c[:, 4 + k] - mid, axis=1) / length)))
    return worst


# 5-point degree-3 rule on the unit tetrahedron (barycentric coordinates, weights sum 1)
_Q_PTS = np.array([[0.25] * 4] + [[0.5 if i == j else 1 / 6 for j in range(4)] for i in range(4)])
_Q_W = np.array([-0.8] + [0.45] * 4)


def _tet10_dn(lam: np.ndarray) -> np.ndarray:
    """d N / d (L1, L2, L3) for the tet10 in CalculiX order; L0 = 1 - L1 - L2 - L3."""
    dn = np.zeros((10, 3))
    dl = np.array([[-1, -1, -1], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
    for i in range(4):
        dn[i] = (4 * lam[i] - 1) * dl[i]
    for k, (a, b) in enumerate(TET10_EDGES_CCX):
        dn[4 + k] = 4 * (lam[a] * dl[b] + lam[b] * dl[a])
    return dn


def element_volumes(mesh: Mesh) -> np.ndarray:
    """Exact volumes of the (curved) tet10 elements; raises on a non-positive Jacobian."""
    c = mesh.coords[mesh.elems]  # (m, 10, 3)
    vol = np.zeros(len(c))
    for lam, w in zip(_Q_PTS, _Q_W, strict=True):
        jac = np.einsum("enx,nd->exd", c, _tet10_dn(lam))
        det = np.linalg.det(jac)
        if np.any(det <= 0.0):
            raise RuntimeError("non-positive tet10 Jacobian: node ordering or mesh broken")
        vol += w * det / 6.0
    return vol


def corner_masses(mesh: Mesh, rho: float, vol: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Vertex-lumped masses: element mass split equally over its 4 corner nodes.

    Returns (corner node indices, their masses [kg]); used for energy fractions only.
    """
    m = np.zeros(len(mesh.coords))
    np.add.at(m, mesh.elems[:, :4].ravel(), np.repeat(rho * vol / 4.0, 4))
    corners = np.unique(mesh.elems[:, :4])
    return corners, m[corners]


# --------------------------------------------------------------------------- CalculiX


def _write_ids(f, ids: np.ndarray, per_line: int = 16) -> None:
    for k in range(0, len(ids), per_line):
        f.write(", ".join(str(int(i)) for i in ids[k : k + per_line]) + "\n")


def write_inp(path: Path, mesh: Mesh, material, n_eig: int, out_nodes: np.ndarray) -> None:
    """Free-free *FREQUENCY deck; displacements of ``out_nodes`` printed to the .dat."""
    with open(path, "w") as f:
        f.write("*HEADING\ncrankfe solid reference (gmsh C3D10)\n*NODE, NSET=NALL\n")
        np.savetxt(
            f,
            np.column_stack([mesh.node_ids, mesh.coords]),
            fmt=["%d", "%.10e", "%.10e", "%.10e"],
            delimiter=", ",
        )
        f.write("*ELEMENT, TYPE=C3D10, ELSET=EALL\n")
        eids = np.arange(1, len(mesh.elems) + 1)
        np.savetxt(f, np.column_stack([eids, mesh.node_ids[mesh.elems]]), fmt="%d", delimiter=", ")
        f.write("*NSET, NSET=NOUT\n")
        _write_ids(f, mesh.node_ids[out_nodes])
        f.write(
            f"*MATERIAL, NAME=STEEL\n*ELASTIC\n{material.E:.6e}, {material.nu}\n"
            f"*DENSITY\n{material.rho}\n*SOLID SECTION, ELSET=EALL, MATERIAL=STEEL\n"
        )
        f.write(f"*STEP\n*FREQUENCY\n{n_eig}\n*NODE PRINT, NSET=NOUT\nU\n*END STEP\n")


def run_ccx(workdir: Path, job: str = "job") -> float:
    """Run ``ccx -i job`` in ``workdir``; return the wall time [s]."""
    env = dict(os.environ, OMP_NUM_THREADS="2", CCX_NPROC_EQUATION_SOLVER="2")
    t0 = time.perf_counter()
    with open(workdir / "ccx.log", "w") as log:
        proc = subprocess.run(
            ["ccx", "-i", job],
            cwd=workdir,
            env=env,
            stdout=log,
            stderr=subprocess.STDOUT,
            check=False,
        )
    if proc.returncode != 0 or not (workdir / f"{job}.dat").exists():
        raise RuntimeError(f"ccx failed (rc={proc.returncode}); see {workdir / 'ccx.log'}")
    return time.perf_counter() - t0


_FLOAT = r"[-+]?\d*\.?\d+(?:[eE][-+]?\d+)?"


def parse_eigenvalues(text: str) -> np.ndarray:
    """Eigenvalues ω² of the E I G E N V A L U E   O U T P U T block of a .dat file."""
    start = text.index("E I G E N V A L U E   O U T P U T")
    lines = text[start:].splitlines()[1:]
    vals, seen = [], False
    for ln in lines:
        m = re.match(rf"\s*(\d+)\s+({_FLOAT})\s+({_FLOAT})\s+({_FLOAT})", ln)
        if m:
            vals.append(float(m.group(2)))
            seen = True
        elif seen and ln.strip() and not re.match(r"\s*\d", ln):
            break
    return np.array(vals)


def freq_from_eig(lam: np.ndarray) -> np.ndarray:
    """Signed frequency [Hz]: sign(λ) sqrt(|λ|) / 2π (negative λ = rigid-body round-off)."""
    return np.sign(lam) * np.sqrt(np.abs(lam)) / (2.0 * math.pi)


def parse_displacements(text: str, n_nodes: int) -> np.ndarray:
    """Mode shapes from the *NODE PRINT blocks: array (modes, n_nodes, 3), file order."""
    blocks = text.split(" displacements (vx,vy,vz)")[1:]
    shapes = []
    for blk in blocks:
        body = blk.split("\n", 2)[2]
        arr = np.fromstring(body, sep=" ", count=4 * n_nodes)
        shapes.append(arr.reshape(n_nodes, 4)[:, 1:])
    return np.array(shapes)


def ccx_version() -> str:
    """The ``ccx -v`` banner, e.g. ``Version 2.20``."""
    out = subprocess.run(["ccx", "-v"], capture_output=True, text=True, check=False).stdout
    m = re.search(r"Version\s+\S+", out)
    return m.group(0) if m else out.strip()


# --------------------------------------------------------------------------- descriptors


def find_slices(crank: Crankshaft, coords: np.ndarray, frac: float = 0.3) -> list[Slice]:
    """Nodes within ``frac`` × length of the axial centre of every main journal and pin."""
    jparts = zip(journal_spans(crank), crank.journals, strict=True)
    pparts = zip(pin_spans(crank), crank.throws, strict=True)
    r = crank.crank_radius
    parts = [(f"J{i + 1}", span, j.radius, np.zeros(3)) for i, (span, j) in enumerate(jparts)]
    parts += [
        (f"P{i + 1}", span, t.pin.radius, r * unit_radial(t.angle))
        for i, (span, t) in enumerate(pparts)
    ]
    out = []
    for name, (a, b), radius, axis in parts:
        xc = 0.5 * (a + b)
        rad = np.hypot(coords[:, 1] - axis[1], coords[:, 2] - axis[2])
        sel = (np.abs(coords[:, 0] - xc) < frac * (b - a)) & (rad <= radius * (1 + 1e-6))
        nodes = np.flatnonzero(sel)
        if len(nodes) < 10:
            raise RuntimeError(f"slice {name} has only {len(nodes)} nodes")
        out.append(Slice(name, xc, np.array([xc, axis[1], axis[2]]), nodes))
    return out


def rigid_fit(p: np.ndarray, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Least-squares u ≈ t + θ × (p − c), c the centroid; returns (t, θ)."""
    d = p - p.mean(axis=0)
    t = u.mean(axis=0)
    # θ × d = −[d]× θ
    a = np.zeros((len(d), 3, 3))
    a[:, 0, 1], a[:, 0, 2] = d[:, 2], -d[:, 1]
    a[:, 1, 0], a[:, 1, 2] = -d[:, 2], d[:, 0]
    a[:, 2, 0], a[:, 2, 1] = d[:, 1], -d[:, 0]
    theta = np.linalg.lstsq(a.reshape(-1, 3), (u - t).ravel(), rcond=None)[0]
    return t, theta


def slice_descriptors(slices: list[Slice], coords: np.ndarray, shape_of) -> np.ndarray:
    """(n_slices, 6) array [ux, uy, uz, θx, θy, θz] of one mode; ``shape_of(nodes)`` → u."""
    rows = [np.concatenate(rigid_fit(coords[s.nodes], shape_of(s.nodes))) for s in slices]
    return np.array(rows)


def normalise_descriptor(desc: np.ndarray) -> np.ndarray:
    """Scale so the largest-magnitude *translation* component over all slices is +1."""
    tr = desc[:, :3].ravel()
    return desc / tr[np.argmax(np.abs(tr))]


def mac_vector(desc: np.ndarray, length: float) -> np.ndarray:
    """Flattened descriptor with rotations × ``length`` so units match (for MAC)."""
    return np.concatenate([desc[:, :3], desc[:, 3:] * length], axis=1).ravel()


def mac_matrix(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """MAC between the rows of a and b (real vectors)."""
    num = (a @ b.T) ** 2
    return num / np.outer(np.sum(a * a, axis=1), np.sum(b * b, axis=1))


def z_fraction(u: np.ndarray, m: np.ndarray) -> float:
    """Kinetic-energy-like fraction Σ m uz² / Σ m |u|² of one mode."""
    return float(np.sum(m * u[:, 2] ** 2) / np.sum(m[:, None] * u**2))


def mirror_map(p: np.ndarray, k: int = 4) -> tuple[np.ndarray, np.ndarray]:
    """Interpolation of a nodal field at the mirror images (x, y, −z) of the nodes p:
    (indices (n, k), inverse-distance weights (n, k)) of the k nearest nodes."""
    from scipy.spatial import cKDTree

    dist, idx = cKDTree(p).query(p * np.array([1.0, 1.0, -1.0]), k=k)
    w = 1.0 / np.maximum(dist, 1e-9 * np.max(np.ptp(p, axis=0)))
    return idx, w / w.sum(axis=1, keepdims=True)


def symmetric_fraction(
    u: np.ndarray, m: np.ndarray, mirror: tuple[np.ndarray, np.ndarray]
) -> float:
    """Fraction of a mode that is symmetric about the x–y plane (u(x, y, −z) =
    (ux, uy, −uz)(x, y, z)): Σ m |S|² / Σ m (|S|² + |A|²), S, A = (u ± R u∘mirror) / 2,
    R = diag(1, 1, −1).  1 for an in-plane mode, 0 for an out-plane one (planar crank,
    solid symmetric about z = 0); the mesh is not, so the image is interpolated."""
    idx, w = mirror
    um = np.einsum("nk,nkd->nd", w, u[idx]) * np.array([1.0, 1.0, -1.0])
    sym = np.sum(m[:, None] * (u + um) ** 2)
    anti = np.sum(m[:, None] * (u - um) ** 2)
    return float(sym / (sym + anti))


def is_planar(crank: Crankshaft, tol: float = 1e-9) -> bool:
    """All throw angles 0 or 180° (mod 360°)."""
    return all(abs(math.sin(t.angle)) < tol for t in crank.throws)


# --------------------------------------------------------------------------- convergence


def _ratio(p: float, h: tuple[float, float, float]) -> float:
    return (h[0] ** p - h[1] ** p) / (h[1] ** p - h[2] ** p)


def richardson(
    f: tuple[float, float, float],
    h: tuple[float, float, float],
    p_lim: tuple[float, float] = (1.0, 4.0),
) -> tuple[float, float | None]:
    """Extrapolate f(h) = f∞ + C h^p from three meshes (h coarse → fine); p clipped.

    Returns (f∞, p); for non-monotone convergence returns (finest f, None).
    """
    d12, d23 = f[0] - f[1], f[1] - f[2]
    if d23 == 0.0 or d12 * d23 <= 0.0:
        return f[2], None
    target = d12 / d23
    lo, hi = p_lim
    if target <= _ratio(lo, h):
        p = lo
    elif target >= _ratio(hi, h):
        p = hi
    else:
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if _ratio(mid, h) < target else (lo, mid)
        p = 0.5 * (lo + hi)
    c = d23 / (h[1] ** p - h[2] ** p)
    return f[2] - c * h[2] ** p, p


# --------------------------------------------------------------------------- one solve


def read_inp_mesh(path: Path) -> Mesh:
    """Read back the mesh of a deck written by :func:`write_inp` (ids 1..n in order)."""
    text = path.read_text()
    nodes = text.split("*NODE, NSET=NALL\n", 1)[1].split("*ELEMENT", 1)[0]
    elems = text.split("ELSET=EALL\n", 1)[1].split("*NSET", 1)[0]
    xyz = np.array(nodes.replace(",", " ").split(), dtype=float).reshape(-1, 4)
    conn = np.array(elems.replace(",", " ").split(), dtype=np.int64).reshape(-1, 11)
    return Mesh(xyz[:, 0].astype(np.int64), xyz[:, 1:], conn[:, 1:] - 1, 1)


def cached_run(workdir: Path, n_eig: int) -> tuple[Mesh, float] | None:
    """(mesh, ccx time) of a finished earlier run in ``workdir`` with n_eig modes, or None."""
    inp, dat, log = workdir / "job.inp", workdir / "job.dat", workdir / "ccx.log"
    if not (inp.exists() and dat.exists() and log.exists()):
        return None
    m = re.search(r"Total CalculiX Time:\s*(\S+)", log.read_text())
    if not m or f"*FREQUENCY\n{n_eig}\n" not in inp.read_text():
        return None
    print(f"  reusing {dat}", flush=True)
    return read_inp_mesh(inp), float(m.group(1))


def split_rigid(freqs: np.ndarray, tol_hz: float = 1.0) -> int:
    """Check exactly 6 rigid-body modes (|f| < tol, far below the first elastic); → 6."""
    n_low = int(np.sum(np.abs(freqs) < tol_hz))
    if n_low != N_RIGID or not np.all(np.abs(freqs[:N_RIGID]) < tol_hz):
        raise RuntimeError(
            f"expected {N_RIGID} rigid modes below {tol_hz} Hz, got {n_low}: {freqs[:8]}"
        )
    if freqs[N_RIGID] < 100.0 * np.max(np.abs(freqs[:N_RIGID])):
        raise RuntimeError(f"first elastic mode {freqs[N_RIGID]} Hz not well separated")
    return N_RIGID


def solve(
    build,
    material,
    h: float,
    n_eig: int,
    workdir: Path,
    slice_fn=None,
    refine: float = 1.0,
    select=None,
) -> dict:
    """Mesh with size h, solve with ccx, return frequencies, shapes and mesh data."""
    t0 = time.perf_counter()
    cached = cached_run(workdir, n_eig) if REUSE else None
    mesh = cached[0] if cached else mesh_model(build, h, refine, select)
    t_mesh = time.perf_counter() - t0
    vol = element_volumes(mesh)
    corners, m_corner = corner_masses(mesh, material.rho, vol)
    slices = slice_fn(mesh.coords) if slice_fn else []
    out = np.unique(np.concatenate([corners] + [s.nodes for s in slices]))
    if cached:
        t_ccx = cached[1]
    else:
        workdir.mkdir(parents=True, exist_ok=True)
        write_inp(workdir / "job.inp", mesh, material, n_eig, out)
        t_ccx = run_ccx(workdir)
    text = (workdir / "job.dat").read_text()
    freqs = freq_from_eig(parse_eigenvalues(text))
    shapes = parse_displacements(text, len(out))
    if len(freqs) < n_eig or len(shapes) != len(freqs):
        raise RuntimeError(f"parsed {len(freqs)} eigenvalues / {len(shapes)} shapes")
    return dict(
        h=h,
        mesh=mesh,
        volume=float(vol.sum()),
        freqs=freqs,
        shapes=shapes,
        out=out,
        corner_pos=np.searchsorted(out, corners),
        m_corner=m_corner,
        slices=slices,
        t_mesh=t_mesh,
        t_ccx=t_ccx,
        reused=bool(cached),
        midside_dev=check_tet10_ordering(mesh),
    )


def elastic_data(res: dict, length: float) -> dict:
    """Elastic frequencies, normalised slice descriptors, MAC vectors, z-fractions."""
    n0 = split_rigid(res["freqs"])
    out, coords = res["out"], res["mesh"].coords
    descs, macv, zf, sf = [], [], [], []
    mirror = mirror_map(coords[out][res["corner_pos"]])
    for u in res["shapes"][n0:]:
        d = slice_descriptors(
            res["slices"], coords, lambda nodes, u=u: u[np.searchsorted(out, nodes)]
        )
        d = normalise_descriptor(d)
        descs.append(d)
        macv.append(mac_vector(d, length))
        zf.append(z_fraction(u[res["corner_pos"]], res["m_corner"]))
        sf.append(symmetric_fraction(u[res["corner_pos"]], res["m_corner"], mirror))
    return dict(
        f=res["freqs"][n0:],
        rigid=res["freqs"][:n0],
        desc=np.array(descs),
        macv=np.array(macv),
        zfrac=np.array(zf),
        symfrac=np.array(sf),
    )


# --------------------------------------------------------------------------- per geometry


def pair_to_finest(finest: dict, other: dict) -> tuple[np.ndarray, np.ndarray]:
    """Permutation of ``other``'s elastic modes onto the finest mesh's by MAC (Hungarian)."""
    mac = mac_matrix(finest["macv"], other["macv"])
    rows, cols = linear_sum_assignment(-mac)
    order = np.full(len(finest["f"]), -1)
    order[rows] = cols
    return order, mac[rows, cols]


def convergence_table(runs: list[dict], n_modes: int) -> list[dict]:
    """Per elastic mode of the finest mesh: f per mesh (MAC paired), Richardson, change."""
    fine = runs[-1]
    pairs = [pair_to_finest(fine, r) for r in runs]
    hs = tuple(r["h"] for r in runs)
    table = []
    for k in range(min(n_modes, len(fine["f"]))):
        fk = [float(r["f"][order[k]]) for r, (order, _) in zip(runs, pairs, strict=True)]
        macs = [float(mac[k]) for _, mac in pairs]
        f_ext, p = richardson(tuple(fk[-3:]), hs[-3:]) if len(fk) >= 3 else (fk[-1], None)
        change = (fk[-2] - fk[-1]) / fk[-1] if len(fk) >= 2 else None
        table.append(
            dict(
                f_per_mesh=fk,
                mac_to_finest=macs,
                f_extrapolated=float(f_ext),
                p=p,
                rel_change_two_finest=change,
            )
        )
    return table


def family_of(symfrac: float) -> str:
    """Planar crank: in-plane when the mode is symmetric about the x–y plane (as
    crankfe's ux, uy, θz), out-plane when antisymmetric.  A fraction between 0.1 and
    0.9 (two near-equal modes mixed by the unsymmetric mesh) is warned about.

    (The z-energy fraction, the criterion before fan webs, is still recorded: it
    agrees for rectangular webs but not for fan-web modes in which the counterweights
    move mostly in x and y while the shaft moves out of plane.)"""
    if 0.1 < symfrac < 0.9:
        print(f"  warning: mode neither symmetric nor antisymmetric ({symfrac:.3f})", flush=True)
    return "in-plane" if symfrac > 0.5 else "out-plane"


def mode_records(crank: Crankshaft, fine: dict, table: list[dict]) -> list[dict]:
    """JSON records of the elastic modes of the finest mesh."""
    planar = is_planar(crank)
    recs = []
    for k, row in enumerate(table):
        rec = dict(mode=k + 1, f_reference=row["f_per_mesh"][-1], **row)
        if planar:
            rec["family"] = family_of(fine["symfrac"][k])
            rec["symmetric_fraction"] = round(float(fine["symfrac"][k]), 5)
        rec["z_energy_fraction"] = round(float(fine["zfrac"][k]), 5)
        rec["slices"] = {
            s.name: [round(float(v), 6) for v in fine["desc"][k, i]]
            for i, s in enumerate(fine["slices"])
        }
        recs.append(rec)
    return recs


def mesh_record(res: dict, rho: float) -> dict:
    """Mesh statistics and timings of one run."""
    return dict(
        h=res["h"],
        nodes=len(res["mesh"].coords),
        elements=len(res["mesh"].elems),
        volumes_after_fuse=res["mesh"].n_volumes,
        volume=res["volume"],
        graded_curves=res["mesh"].n_graded_curves,
        mass=res["volume"] * rho,
        max_midside_offset=round(res["midside_dev"], 4),
        mesh_time_s=None if res["reused"] else round(res["t_mesh"], 2),
        ccx_time_s=round(res["t_ccx"], 2),
        rigid_mode_freqs_hz=[round(float(f), 6) for f in res["rigid"]],
        elastic_freqs_hz=[round(float(f), 4) for f in res["f"]],
    )


def run_geometry(
    name: str, crank: Crankshaft, sizes: list[float], n_modes: int, refine: float = 1.0
) -> dict:
    """All meshes of one crankshaft → the reference JSON dictionary (also written)."""
    mat = crank.material
    runs = []
    select = junction_selector(crank) if refine < 1.0 and REFINE_AT == "junctions" else None
    for h in sorted(sizes, reverse=True):
        tag = f"{name}_{h:g}" if refine >= 1.0 else f"{name}_{h:g}_r{refine:g}_{REFINE_AT}"
        res = solve(
            lambda: build_crank_occ(crank),
            mat,
            h,
            n_modes + N_RIGID + 6,
            WORK / tag,
            lambda xyz: find_slices(crank, xyz),
            refine,
            select,
        )
        res.update(elastic_data(res, crank.crank_radius))
        del res["shapes"]
        runs.append(res)
        print(
            f"  {name} h={h:g}: {len(res['mesh'].coords)} nodes, "
            f"ccx {res['t_ccx']:.0f} s, f1..4 = {np.round(res['f'][:4], 1)}",
            flush=True,
        )
    table = convergence_table(runs, n_modes)
    v_exact = exact_volume(crank)
    fine = runs[-1]
    first10 = [abs(r["rel_change_two_finest"] or 0.0) for r in table[:10]]
    doc = dict(
        name=name,
        ccx_version=ccx_version(),
        gmsh_version=gmsh.__version__,
        element="C3D10 (gmsh 2nd-order tets, curved boundary nodes)",
        boundary_conditions="free-free; 6 rigid-body modes discarded",
        planar=is_planar(crank),
        family_basis=(
            "planar cranks: symmetric_fraction (mirror parity about z = 0, "
            "image interpolated from the 4 nearest corner nodes) > 0.5 in-plane, "
            "< 0.5 out-plane; z_energy_fraction recorded for information"
        ),
        throw_angles_deg=[round(math.degrees(t.angle), 6) for t in crank.throws],
        geometry=dataclasses.asdict(crank),
        shaft_length=shaft_length(crank),
        mesh_sizes=[r["h"] for r in runs],
        edge_refinement=refine,
        edge_refinement_curves=None
        if refine >= 1.0
        else (
            "all circular edges"
            if REFINE_AT == "circles"
            else "re-entrant circles only (junction_selector)"
        ),
        meshes=[mesh_record(r, mat.rho) for r in runs],
        exact_volume=v_exact,
        exact_mass=v_exact * mat.rho,
        exact_volume_method=(
            "cylinders pi r^2 L; rectangular webs closed form; fan webs: thickness x area "
            "of the union of arm, bosses and sector, integrated over tau (scipy quad), "
            "checked against OpenCASCADE getMass of each web built alone (webs[].volume_occ)"
        ),
        webs=web_records(crank),
        mass_rel_error_finest=fine["volume"] / v_exact - 1.0,
        reference_frequency_basis="finest_mesh",
        worst_rel_change_two_finest_first10=max(first10),
        descriptor_convention=(
            "per slice [ux, uy, uz, thx, thy, thz]: mean translation and best-fit small "
            "rotation (u = t + theta x (p - c)) of the nodes within 0.3 x length of the "
            "journal/pin axial centre; mode scaled so the largest translation component "
            "over all slices is +1; for MAC multiply rotations by crank_radius"
        ),
        slices=[
            dict(name=s.name, x=s.x, axis_point=s.centre.tolist(), n_nodes=len(s.nodes))
            for s in fine["slices"]
        ],
        modes=mode_records(crank, fine, table),
    )
    OUT.mkdir(exist_ok=True)
    if refine < 1.0:  # an edge-refined check: kept beside the uniform reference
        doc.update(kind="edge-refined check", elastic_freqs_hz=fine["f"][:n_modes].tolist(),
                   families=[m.get("family") for m in doc["modes"]])  # fmt: skip
        (OUT / f"{name}.edge_refined.json").write_text(json.dumps(doc, indent=1))
    else:
        (OUT / f"{name}.json").write_text(json.dumps(doc, indent=1))
    return doc


# --------------------------------------------------------------------------- cylinder check


def timoshenko_free_free(material, d: float, length: float, n_el: int = 600) -> float:
    """First free-free bending frequency [Hz] of a Timoshenko beam (rotary inertia + shear).

    Linear elements, reduced (1-point) shear integration, consistent mass; κ (Cowper)
    = 6(1+ν)/(7+6ν) for a solid circle.
    """
    from scipy.linalg import eigh

    e, g, rho = material.E, material.G, material.rho
    area, inertia = math.pi * d**2 / 4, math.pi * d**4 / 64
    kappa = 6 * (1 + material.nu) / (7 + 6 * material.nu)
    le = length / n_el
    bb = np.array([0.0, -1 / le, 0.0, 1 / le])
    bs = np.array([-1 / le, -0.5, 1 / le, -0.5])
    ke = e * inertia * le * np.outer(bb, bb) + kappa * g * area * le * np.outer(bs, bs)
    mm = le / 6 * np.array([[2.0, 1.0], [1.0, 2.0]])
    me = np.zeros((4, 4))
    me[np.ix_([0, 2], [0, 2])] = rho * area * mm
    me[np.ix_([1, 3], [1, 3])] = rho * inertia * mm
    n = 2 * (n_el + 1)
    kk, mg = np.zeros((n, n)), np.zeros((n, n))
    for i in range(n_el):
        sl = slice(2 * i, 2 * i + 4)
        kk[sl, sl] += ke
        mg[sl, sl] += me
    lam = eigh(kk, mg, eigvals_only=True, subset_by_index=[0, 2])
    return math.sqrt(lam[2]) / (2 * math.pi)


def closed_form_cylinder(material, d: float, length: float) -> dict:
    """Euler–Bernoulli, Timoshenko bending; torsion and axial bar frequencies [Hz]."""
    e, rho = material.E, material.rho
    area, inertia = math.pi * d**2 / 4, math.pi * d**4 / 64
    return dict(
        bending_euler_bernoulli=4.730041**2
        / (2 * math.pi * length**2)
        * math.sqrt(e * inertia / (rho * area)),
        bending_timoshenko=timoshenko_free_free(material, d, length),
        torsion=math.sqrt(material.G / rho) / (2 * length),
        axial=math.sqrt(e / rho) / (2 * length),
    )


def classify_cylinder_modes(res: dict) -> list[str]:
    """'torsion' / 'axial' / 'bending' by energy fractions of the elastic modes."""
    p = res["mesh"].coords[res["out"]][res["corner_pos"]]
    rho_ = np.hypot(p[:, 1], p[:, 2]) + 1e-12
    e_t = np.column_stack([np.zeros(len(p)), -p[:, 2] / rho_, p[:, 1] / rho_])
    m = res["m_corner"]
    kinds = []
    for u in res["shapes"][N_RIGID:]:
        u = u[res["corner_pos"]]
        tot = np.sum(m[:, None] * u**2)
        tors = np.sum(m * np.sum(u * e_t, axis=1) ** 2) / tot
        ax = np.sum(m * u[:, 0] ** 2) / tot
        kinds.append("torsion" if tors > 0.9 else "axial" if ax > 0.9 else "bending")
    return kinds


def cylinder_check(sizes: list[float], d: float = 0.05, length: float = 0.5) -> dict:
    """Run the pipeline on a free-free steel cylinder and compare with closed form."""
    exact = closed_form_cylinder(STEEL, d, length)
    rows = []
    for h in sorted(sizes, reverse=True):
        res = solve(
            lambda: [_add_x_cylinder(0.0, length, 0.5 * d)], STEEL, h, 20, WORK / f"cylinder_{h:g}"
        )
        split_rigid(res["freqs"])
        kinds = classify_cylinder_modes(res)
        f = res["freqs"][N_RIGID:]
        first = {k: float(f[kinds.index(k)]) for k in ("bending", "torsion", "axial")}
        rows.append(
            dict(
                h=h,
                nodes=len(res["mesh"].coords),
                ccx_time_s=round(res["t_ccx"], 1),
                volume_rel_error=res["volume"] / (math.pi * d**2 / 4 * length) - 1,
                max_midside_offset=res["midside_dev"],
                first=first,
                elastic_modes=[[round(float(x), 3), k] for x, k in zip(f, kinds, strict=True)],
            )
        )
        print(f"  cylinder h={h:g}: {first}", flush=True)
    doc = dict(
        diameter=d,
        length=length,
        material=dataclasses.asdict(STEEL),
        closed_form=exact,
        runs=rows,
        ccx_version=ccx_version(),
    )
    OUT.mkdir(exist_ok=True)
    (OUT / "cylinder_check.json").write_text(json.dumps(doc, indent=1))
    return doc


# --------------------------------------------------------------------------- CLI


def default_sizes(crank: Crankshaft) -> list[float]:
    """Element sizes scaled with the mean web thickness, rounded to 0.1 mm."""
    webs = [w.web.thickness for w in web_placements(crank)]
    t_mean = sum(webs) / len(webs)
    return [round(f * t_mean, 4) for f in DEFAULT_SIZE_FACTORS]


def main(argv: list[str] | None = None) -> int:
    """Command-line entry point."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("names", nargs="*", help=f"geometries (default all: {list(GEOMETRIES)})")
    ap.add_argument(
        "--sizes",
        nargs="+",
        type=float,
        default=None,
        help="element sizes [m] (default: DEFAULT_SIZE_FACTORS × mean web thickness)",
    )
    ap.add_argument("--modes", type=int, default=16, help="elastic modes to keep")
    ap.add_argument(
        "--refine",
        type=float,
        default=1.0,
        help="grade size to refine*h at circular edges (1 = uniform mesh)",
    )
    ap.add_argument(
        "--refine-at",
        choices=("circles", "junctions"),
        default="circles",
        help="with --refine: grade at every circular edge (default) or at the "
        "re-entrant ones only (journal/pin-web junctions, diameter and "
        "counterweight steps; leaves out convex boss and rim circles)",
    )
    ap.add_argument("--cylinder", action="store_true", help="run the cylinder sanity check")
    ap.add_argument(
        "--reuse",
        action="store_true",
        help="reuse finished ccx runs (mesh read back from work/<name>_<h>/job.inp)",
    )
    args = ap.parse_args(argv)
    global REUSE, REFINE_AT
    REUSE = args.reuse
    REFINE_AT = args.refine_at
    if args.cylinder:
        cylinder_check(args.sizes or [0.010, 0.008, 0.0065])
        return 0
    for name in args.names or list(GEOMETRIES):
        t0 = time.perf_counter()
        sizes = args.sizes or default_sizes(GEOMETRIES[name])
        doc = run_geometry(name, GEOMETRIES[name], sizes, args.modes, args.refine)
        print(
            f"{name}: {time.perf_counter() - t0:.0f} s, mass error "
            f"{doc['mass_rel_error_finest']:.2e}, worst change (10 modes) "
            f"{100 * doc['worst_rel_change_two_finest_first10']:.3f} %",
            flush=True,
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
