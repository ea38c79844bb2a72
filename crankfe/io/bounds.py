"""Upper bounds on every input size that sets an array's length, checked from an estimate
*before* anything is allocated; each refusal says what the input would need and how to
get under the bound.

Estimates (upper bounds of what the builders create):

* beam elements: shaft length / ``max_element_length``;
* nodes of one web's 3D model (27-node bricks of size h, :func:`crankfe.core.reduction.web.web_grid`
  and ``stub_mesh``): block (2⌈t/h⌉+1)(2⌈s/h⌉+1)(2⌈w/h⌉+1) with s the radial span, plus
  the journal and pin stubs (2⌈2r/h⌉+1)²(2⌈l/h⌉+1); the graded mesh has fewer;
* frequency lines: (f_max − f_min)/df + 1 of a load case or an FRF, and for the FRF
  lines × outputs × inputs × 16 bytes × 3 (receptance, mobility, accelerance).

The bounds are far above the bundled cases (I4: 12 beam elements, ~9 000 nodes per web,
2 000 lines) and far below what exhausts a workstation.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from crankfe.core.geometry.geometry import AnyWeb, Crankshaft, GeometryError, Web
from crankfe.core.geometry.webshape import CorePath, FanWeb, OutlineWeb
from crankfe.core.model.placement import solid_lengths, web_placements, web_size
from crankfe.core.model.supports import MeshControl

if TYPE_CHECKING:
    from .case import Case
    from .errors import CaseError

__all__ = [
    "MAX_BEAM_ELEMENTS", "MAX_FREQUENCIES", "MAX_FRF_BYTES", "MAX_WEB_NODES",
    "case_problem", "check_web_scale", "frequency_problem", "frf_bytes_problem",
    "mesh_problem", "modes_problem",
]  # fmt: skip

MAX_BEAM_ELEMENTS = 5_000
MAX_WEB_NODES = 60_000  # per web (DOF = 3 × nodes); the I4 reference web has ~9 000
MAX_FREQUENCIES = 200_000
MAX_FRF_BYTES = 2 * 1024**3


def _n(length: float, h: float) -> float:
    """Quadratic-element node lines along ``length`` at element size ``h`` (float: no overflow)."""
    return 2.0 * math.ceil(min(length / h, 1e15)) + 1.0


WEB_SCALE = 100.0  # a shaped web's lengths: at most this many crank radii (meshable: ~30)
ARC_SCALE = 1e6  # an arc's radius: at most this many crank radii (else: a straight edge)


def _bounded(path: CorePath, value: float, limit: float, hint: str) -> None:
    if abs(value) > limit:
        raise GeometryError(path, f"{abs(value):.3g} m is more than {limit:.3g} m ({hint})")


def check_web_scale(crank: Crankshaft) -> None:
    """Raise :class:`GeometryError` for a fan or outline web length beyond
    :data:`WEB_SCALE` crank radii (an arc's radius: :data:`ARC_SCALE`; the crank radius:
    WEB_SCALE pin radii): far beyond any meshable web, and refused before the plane
    geometry squares it (1e300 m overflows)."""
    r = crank.crank_radius
    big, hint = WEB_SCALE * r, f"{WEB_SCALE:g} crank radii: check the units"
    for wp in web_placements(crank):
        w, path = wp.web, ("throws", wp.throw, f"{wp.side}_web")
        if not isinstance(w, Web):  # the crank radius is a length of the web's plane too
            _bounded(("crank_radius",), r, WEB_SCALE * wp.pin.radius,
                     f"{WEB_SCALE:g} pin radii: check the units")  # fmt: skip
        if isinstance(w, FanWeb):
            for key in ("arm_width", "pin_boss_radius", "journal_boss_radius"):
                _bounded((*path, key), getattr(w, key), big, hint)
            if w.counterweight is not None:
                _bounded((*path, "counterweight", "radius"), w.counterweight.radius, big, hint)
        if not isinstance(w, OutlineWeb):
            continue
        for i, v in enumerate(w.vertices):
            for key, point in (("point", v.point), ("through", v.through)):
                for x in point or ():
                    _bounded((*path, "vertices", i, key), x, big, hint)
            if v.radius is not None:
                _bounded((*path, "vertices", i, "radius"), v.radius, ARC_SCALE * r,
                         f"{ARC_SCALE:g} crank radii: make the edge straight")  # fmt: skip


def _web_box(web: AnyWeb, r: float) -> tuple[float, float]:
    """(radial span, tangential width) of a web's block: a fan or outline web's bounding
    box, which its 3D model's grid covers."""
    if isinstance(web, Web):
        return web.counterweight_extent + r + web.pin_extent, web.width
    from crankfe.core.geometry.webregion import web_bounds

    lo, hi = web_bounds(web, r)
    return float(hi[0] - lo[0]), 2.0 * float(max(-lo[1], hi[1]))


def web_nodes(crank: Crankshaft, mesh: MeshControl) -> list[float]:
    """Estimated nodes of each web's 3D model (block + journal and pin stubs)."""
    out = []
    for wp, (lj, lp) in zip(web_placements(crank), solid_lengths(crank), strict=True):
        w = wp.web
        h = web_size(mesh, w.thickness)
        span, width = _web_box(w, crank.crank_radius)
        block = _n(w.thickness, h) * _n(span, h) * _n(width, h)
        stubs = sum(
            _n(c.diameter, h) ** 2 * _n(ln, h) for c, ln in ((wp.journal, lj), (wp.pin, lp))
        )
        out.append(block + stubs)
    return out


def _round_up(x: float) -> str:
    """``x`` rounded up to two significant digits, in mm when below 1 m."""
    e = math.floor(math.log10(x)) - 1
    v = math.ceil(x / 10.0**e) * 10.0**e
    return f"{v * 1e3:.3g} mm" if v < 1.0 else f"{v:.3g} m"


def mesh_problem(crank: Crankshaft, mesh: MeshControl) -> tuple[str, str] | None:
    """(mesh key, message) if the mesh would exceed a bound, else None."""
    from crankfe.core.geometry.geometry import shaft_length

    length = shaft_length(crank)
    n_beam = length / mesh.max_element_length
    if n_beam > MAX_BEAM_ELEMENTS:
        need = _round_up(length / MAX_BEAM_ELEMENTS)
        return "max_element_length", (
            f"gives {n_beam:.3g} beam elements on a {length:.4g} m shaft; the bound is "
            f"{MAX_BEAM_ELEMENTS}: use max_element_length >= {need}")  # fmt: skip
    nodes = web_nodes(crank, mesh)
    k = max(range(len(nodes)), key=nodes.__getitem__)
    if nodes[k] > MAX_WEB_NODES:
        h = web_size(mesh, web_placements(crank)[k].web.thickness)
        need = _round_up(h * (nodes[k] / MAX_WEB_NODES) ** (1.0 / 3.0))
        how = f"use web_element_size >= {need}"
        if mesh.web_element_size is None:
            how = f"set mesh.web_element_size >= {need}, or check the web dimensions"
        return "web_element_size", (
            f"the 3D model of web {k + 1} would need about {nodes[k]:.3g} nodes "
            f"(element size {h * 1e3:.4g} mm); the bound is {MAX_WEB_NODES}: {how}")  # fmt: skip
    return None


def frequency_problem(f_min: float, f_max: float, df: float) -> str | None:
    """A message if the grid f_min : df : f_max has more than :data:`MAX_FREQUENCIES` lines."""
    n = (f_max - f_min) / df + 1.0
    if n > MAX_FREQUENCIES:
        need = (f_max - f_min) / (MAX_FREQUENCIES - 1)
        return (f"gives {n:.3g} frequency lines from {f_min:g} to {f_max:g} Hz; the bound is "
                f"{MAX_FREQUENCIES}: use df >= {need:.3g} Hz")  # fmt: skip
    return None


def frf_bytes_problem(n_freq: float, n_outputs: int, n_inputs: int) -> str | None:
    """A message if the FRF arrays (3 complex kinds) would exceed :data:`MAX_FRF_BYTES`."""
    size = n_freq * n_outputs * n_inputs * 16.0 * 3.0
    if size > MAX_FRF_BYTES:
        return (f"{n_freq:.3g} frequencies × {n_outputs} outputs × {n_inputs} inputs need "
                f"{size / 1024**3:.3g} GiB of FRFs; the bound is {MAX_FRF_BYTES / 1024**3:g} "
                "GiB: use fewer frequencies (df, n_points) or outputs")  # fmt: skip
    return None


def modes_problem(n_modes: int | None, n_dof: int, n_rigid: int) -> str | None:
    """A message if ``n_modes`` asks for more elastic modes than the model has."""
    if n_modes is not None and n_modes > n_dof - n_rigid:
        return (f"{n_modes} modes asked, but this model has {n_dof} DOF and so at most "
                f"{n_dof - n_rigid} elastic modes: ask for fewer (or use f_max)")  # fmt: skip
    return None


MAX_THROWS = 24
MAX_POINTS = 1_000  # measurement points: each adds a beam node
MAX_SPRING_SETS = 100
MAX_LOAD_CASES = 100


def _count_problem(case: Case) -> CaseError | None:
    """Counts that multiply the model or the work: throws, points, spring sets, load cases."""
    n_sets = max((b.n_sets for b in case.supports.bearings), default=1)
    loads = case.load_cases.cases if case.load_cases is not None else ()
    for key, n, bound in (
        (("crankshaft", "throw_angles"), case.crankshaft.n_throws, MAX_THROWS),
        (("measurement_points",), len(case.points or ()), MAX_POINTS),
        (("boundary", "bearings", "n_sets"), n_sets, MAX_SPRING_SETS),
        (("load_cases", "cases"), len(loads), MAX_LOAD_CASES),
    ):
        if n > bound:
            return case.source.error(key, f"{n} given; the bound is {bound}")
    return None


def case_problem(case: Case) -> CaseError | None:
    """The first size bound a loaded case exceeds (counts, mesh, load-case lines, FRF)."""
    src = case.source
    counts = _count_problem(case)
    if counts is not None:
        return counts
    mesh = mesh_problem(case.crankshaft, case.mesh)
    if mesh is not None:
        return src.error(("mesh", mesh[0]), mesh[1])
    loads = case.load_cases
    exc = getattr(loads, "excitation", None)
    if exc is not None and hasattr(exc, "df"):
        msg = frequency_problem(exc.f_min, exc.f_max, exc.df)
        if msg is not None:
            return src.error(("load_cases", "excitation", "df"), msg)
    return _frf_problem(case)


def _frf_problem(case: Case) -> CaseError | None:
    s = case.frf
    key = "n_points" if s.n_points is not None else "df"
    n = float(s.n_points) if s.n_points is not None else (s.f_max - s.f_min) / (s.df or 1.0) + 1
    msg = (f"gives {n:.3g} frequency lines; the bound is {MAX_FREQUENCIES}: use fewer"
           if n > MAX_FREQUENCIES else None)  # fmt: skip
    if msg is None:
        n_points = len(s.outputs) if s.outputs is not None else 64  # the default set: ~40
        msg = frf_bytes_problem(n, n_points * len(s.directions), len(s.excitation))
    return None if msg is None else case.source.error(("frf", key), msg)
