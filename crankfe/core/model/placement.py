"""The 3D parts of the model: web superelements and short journal/pin segments.

Around every web, the journal and pin are 3D solid as far as beam theory fails: to
the mid-plane of a journal or pin with webs on both sides, over the whole of an end
journal, and never more than half a diameter from the web (:func:`solid_lengths`).
The web's own stubs have one length per crank (the shortest of those reaches), so
webs of equal dimensions share one condensation; what is left of each reach is a
cylinder segment (:mod:`crankfe.core.reduction.segment`).  Neighbouring parts meet at
deformable sections (:mod:`crankfe.core.elements.interface`) whose shape amplitudes are shared
generalised nodes; where a beam continues, the section is rigid.
"""

from __future__ import annotations

import itertools
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Literal

import numpy as np

from crankfe.core.elements.interface import SUPPORTED_DEGREES, interface_transform, n_extra
from crankfe.core.geometry.geometry import (
    AddedCounterweight,
    Crankshaft,
    GeometryError,
    Web,
    WebPlacement,
    local_frame,
    web_placements,
)
from crankfe.core.model.model import PointMass, Superelement
from crankfe.core.model.parts import SolidPlacement
from crankfe.core.model.supports import MeshControl
from crankfe.core.reduction.matscale import at_reference, scaled
from crankfe.core.reduction.reuse import keeps_cores, varies
from crankfe.core.reduction.segment import CylinderSpec, condensed_cylinder
from crankfe.core.reduction.store import condensed, lookup, remember
from crankfe.core.reduction.web import WebSpec, condensed_web, sweep_cut, tip_point
from crankfe.core.runtime.parallel import run_pair
from crankfe.core.runtime.progress import stage

if TYPE_CHECKING:
    from crankfe.core.model.builder import ModelBuilder

__all__ = [
    "Condenser",
    "add_solid_parts",
    "journal_of",
    "layout_only",
    "part_dof",
    "reach_stations",
    "solid_lengths",
    "varying_cut_keys",
    "web_size",
    "web_specs",
    "web_stubs",
]


def journal_of(wp: WebPlacement) -> int:
    """Index of the main journal beside a web (front web of throw i: journal i)."""
    return wp.throw if wp.side == "front" else wp.throw + 1


def _towards_pin(wp: WebPlacement) -> float:
    """+1 when the web runs from its journal face to its pin face along +x, else −1."""
    return 1.0 if wp.pin_face_x > wp.journal_face_x else -1.0


def solid_lengths(crank: Crankshaft) -> list[tuple[float, float]]:
    """(journal reach, pin reach) of the 3D region beside each web (web_placements order):
    to the mid-plane of a journal with webs on both sides or the end of an end journal,
    at most half a diameter (:func:`_reach`), and to the mid-plane of the pin."""
    wps = web_placements(crank)
    webs_at: dict[int, int] = {}
    for wp in wps:
        webs_at[journal_of(wp)] = webs_at.get(journal_of(wp), 0) + 1
    out = []
    for wp in wps:
        share = 0.5 if webs_at[journal_of(wp)] == 2 else 1.0
        lj = _reach(share * wp.journal.length, 0.5 * wp.journal.diameter)
        out.append((lj, _reach(0.5 * wp.pin.length, 0.5 * wp.pin.diameter)))
    return out


def _reach(available: float, cap: float) -> float:
    """min(available, cap), unless the beam left over would be shorter than 5 % of
    the cap (a sliver of beam is ill-conditioned): then all that is available."""
    return available if available < 1.05 * cap else cap


def web_stubs(crank: Crankshaft) -> tuple[float, float]:
    """Common journal and pin stub lengths of the web models: the shortest reaches,
    and no longer than half any journal, so a journal centre is never inside a web."""
    reach = solid_lengths(crank)
    half = min(0.5 * j.length for j in crank.journals)
    return min(min(r[0] for r in reach), half), min(r[1] for r in reach)


def _stations_from_face(points: list[float], h: float) -> list[float]:
    """Sorted distances from a web face where 3D parts meet: the first is the web's
    stub, the others the ends of segments.  Points closer than h/20 are merged (the
    later kept), so no segment is a sliver; the web then gets a stub of its own."""
    out: list[float] = []
    for x in sorted(points):
        if out and x - out[-1] < 0.05 * h:
            out[-1] = x
        else:
            out.append(x)
    return out


def reach_stations(crank: Crankshaft, mesh: MeshControl) -> list[tuple[list[float], list[float]]]:
    """Per web: (journal stations, pin stations), distances from the web's faces.

    Journal: the common stub, the journal centre if it lies inside the reach, the
    reach; pin: the common stub and the reach (:func:`solid_lengths`)."""
    lj, lp = web_stubs(crank)
    out = []
    for wp, (rj, rp) in zip(web_placements(crank), solid_lengths(crank)):
        h = web_size(mesh, wp.web.thickness)
        centre = 0.5 * wp.journal.length
        js = [lj, rj] + ([centre] if lj < centre < rj else [])
        out.append((_stations_from_face(js, h), _stations_from_face([lp, rp], h)))
    return out


_Matrices = tuple[np.ndarray, np.ndarray]
# how a part's (K, M) is obtained from its spec and its condensation function:
# crankfe.core.reduction.store.condensed (the real build) or layout_only (no condensation)
Condenser = Callable[[Any, Callable[[Any], _Matrices]], _Matrices]


def part_dof(spec: WebSpec | CylinderSpec) -> int:
    """Size of a part's condensed (K, M): 6 per physical node (web: A, B, W; segment:
    its two section centres), the shape amplitudes of its two sections, then a web's
    modal amplitudes (:func:`crankfe.core.reduction.web.condensed_web`,
    :func:`crankfe.core.reduction.segment.condensed_cylinder`)."""
    shapes = 2 * n_extra(spec.interface_degree)
    if isinstance(spec, WebSpec):
        return 18 + shapes + spec.n_modes
    return 12 + shapes


def layout_only(spec: WebSpec | CylinderSpec, _condense: Callable[[Any], _Matrices]) -> _Matrices:
    """A :data:`Condenser` that condenses nothing: NaN (K, M) of the part's size, so
    a model built with it has every node, DOF and part of the real one but matrices
    that poison any analysis (``build_model(..., condense=False)``)."""
    n = part_dof(spec)
    K = np.full((n, n), np.nan)
    K.setflags(write=False)
    return K, K


def _matrices(
    spec: WebSpec | CylinderSpec, condense: Callable[[Any], _Matrices], condenser: Condenser
) -> _Matrices:
    """(K, M) of a part through ``condenser``, checked against :func:`part_dof`."""
    K, M = condenser(spec, condense)
    n = part_dof(spec)
    if K.shape != (n, n) or M.shape != (n, n):
        raise AssertionError(f"{type(spec).__name__}: (K, M) is {K.shape}, expected {(n, n)}")
    return K, M


@dataclass(frozen=True)
class _Part:
    """A condensed 3D part: DOF = 6 per physical node, then n_ψ per section, then
    modal amplitudes; T6 maps global to local for the physical DOF."""

    name: str
    K: np.ndarray
    M: np.ndarray
    nodes: tuple[int, ...]
    T6: np.ndarray
    sections: tuple[tuple[int, np.ndarray], ...]  # (node, L: global → local shapes)
    n_modal: int
    kind: Literal["web", "segment"]
    frame: tuple[WebSpec | CylinderSpec, np.ndarray, np.ndarray]  # spec, rotation, origin


def web_size(mesh: MeshControl, thickness: float) -> float:
    """Element size of a 3D web model: a third of that web's thickness by default.

    Each web is meshed on its own; the sections it shares with its neighbours are
    polynomial fields, so neighbouring meshes need not match (docs/web-model.md)."""
    return thickness / 3.0 if mesh.web_element_size is None else mesh.web_element_size


def _web_spec(
    crank: Crankshaft, wp: WebPlacement, stubs: tuple[float, float], mesh: MeshControl
) -> WebSpec:
    """The 3D model of the web at ``wp`` with journal and pin stubs of lengths ``stubs``
    (a fan or outline web: its bounding box in width, s_min, s_max, and its shape)."""
    m, web, r = crank.material, wp.web, crank.crank_radius
    lj, lp = (_metres(v) for v in stubs)
    if isinstance(web, Web):
        width, s_min, s_max, shape = web.width, -web.counterweight_extent, r + web.pin_extent, None
    else:
        from crankfe.core.geometry.webregion import mirrored_outline, web_bounds
        from crankfe.core.geometry.webshape import OutlineWeb

        if isinstance(web, OutlineWeb) and _towards_pin(wp) < 0:
            web = mirrored_outline(web)  # the web's local τ is −e_t on a rear web
        lo, hi = web_bounds(web, r)
        width, s_min, s_max, shape = (
            2.0 * float(max(-lo[1], hi[1])),
            float(lo[0]),
            float(hi[0]),
            web,
        )
    return WebSpec(
        web.thickness, width, s_min, s_max, r, wp.journal.radius,
        wp.pin.radius, lj, lp, web_size(mesh, web.thickness), m.E, m.nu, m.rho,
        n_modes=mesh.web_modes, interface_degree=mesh.interface_degree, shape=shape,
    )  # fmt: skip


def _web_part(
    b: ModelBuilder, k: int, wp: WebPlacement, stubs: tuple[float, float], spec: WebSpec,
    KM: _Matrices,
) -> _Part:  # fmt: skip
    """Web k on nodes A and B on the beam lines and a new observation node W."""
    K, M = KM
    lj, lp = stubs
    sense = _towards_pin(wp)
    Q = local_frame(wp.angle, sense)
    na = b.axis_node(wp.journal_face_x - sense * lj)
    nb = b.pin_node(wp.throw, wp.pin_face_x + sense * lp)
    tip = tip_point(spec)
    nw = b.add_node(np.array([wp.journal_face_x + sense * tip[0], 0.0, 0.0]) + tip[1] * Q[:, 1])
    b.add_web_point(f"W{k + 1}", nw)
    L = interface_transform(Q, spec.interface_degree)[6:, 6:]
    n_modal = K.shape[0] - 18 - 2 * L.shape[0]
    T6 = np.kron(np.eye(6), Q.T)
    frame = (spec, Q, np.array([wp.journal_face_x, 0.0, 0.0]))
    sections = ((na, L), (nb, L))
    return _Part(f"web{k + 1}", K, M, (na, nb, nw), T6, sections, n_modal, "web", frame)


_Span = tuple[int, int, float, float, float, float]


def _segment_spans(
    crank: Crankshaft, stations: list[tuple[list[float], list[float]]]
) -> list[_Span]:
    """(web index, throw or −1, x0, x1, radius, web thickness) of every cylinder
    segment between consecutive reach stations (throw −1: on the crank axis)."""
    out = []
    for k, (wp, (js, ps)) in enumerate(zip(web_placements(crank), stations)):
        sense = _towards_pin(wp)
        t = wp.web.thickness
        for a, e in itertools.pairwise(js):
            x0, x1 = sorted([wp.journal_face_x - sense * a, wp.journal_face_x - sense * e])
            out.append((k, -1, x0, x1, wp.journal.radius, t))
        for a, e in itertools.pairwise(ps):
            x0, x1 = sorted([wp.pin_face_x + sense * a, wp.pin_face_x + sense * e])
            out.append((k, wp.throw, x0, x1, wp.pin.radius, t))
    return out


def _cylinder_spec(crank: Crankshaft, span: _Span, mesh: MeshControl) -> CylinderSpec:
    _k, _throw, x0, x1, radius, t = span
    m = crank.material
    return CylinderSpec(radius, _metres(x1 - x0), web_size(mesh, t), m.E, m.nu, m.rho,
                        mesh.interface_degree)  # fmt: skip


def _metres(length: float) -> float:
    """A length computed as a difference of stations, to 1e-12 m: segments (and stubs)
    equal but for round-off (12.499999999999997 and 12.500000000000011 mm) then share
    one condensation."""
    return round(length, 12)


def _segment_part(b: ModelBuilder, n: int, span: _Span, spec: CylinderSpec, KM: _Matrices) -> _Part:
    _k, throw, x0, x1, _radius, _t = span
    K, M = KM
    node = b.axis_node if throw < 0 else (lambda x: b.pin_node(throw, x))
    n0, n1 = node(x0), node(x1)
    eye = np.eye(n_extra(spec.interface_degree))
    sections = ((n0, eye), (n1, eye))
    frame = (spec, np.eye(3), b.position(n0))
    return _Part(f"segment{n + 1}", K, M, (n0, n1), np.eye(12), sections, 0, "segment", frame)


def _names(kind: str, numbers: list[int]) -> str:
    """The parts one condensation serves: ``web 3`` or ``webs 1, 4, 5, 8``."""
    if len(numbers) == 1:
        return f"{kind} {numbers[0]}"
    return f"{kind}s {', '.join(str(n) for n in numbers)}"


_Spec = WebSpec | CylinderSpec
# a condensation to run: (what the stage reports, the part, its condensation function)
_Job = tuple[str, _Spec, Callable[[Any], _Matrices]]


def _jobs(webs: list[WebSpec], segments: list[CylinderSpec]) -> list[_Job]:
    """One job per distinct web and segment (equal dimensions share one condensation),
    its detail the parts that use it, ``webs 1, 4, 5, 8`` (the count k of n is the
    stage's own)."""
    groups: tuple[tuple[str, Sequence[_Spec], Callable[[Any], _Matrices]], ...] = (
        ("web", webs, condensed_web),
        ("segment", segments, condensed_cylinder),
    )
    jobs: list[_Job] = []
    for kind, specs, condense in groups:
        users: dict[_Spec, list[int]] = {}
        for n, spec in enumerate(specs):
            users.setdefault(spec, []).append(n + 1)
        jobs += [(_names(kind, numbers), spec, condense) for spec, numbers in users.items()]
    return jobs


def _cores_last(jobs: list[_Job]) -> list[_Job]:
    """The webs whose cores a study keeps (:func:`crankfe.core.reduction.reuse.varies`)
    after the others, in order: the others' halves then fork from a parent that holds no
    reduced core yet (the fan optimisation's base case: a peak ~40 MB lower)."""

    def keeps(job: _Job) -> bool:
        cut = sweep_cut(job[1]) if isinstance(job[1], WebSpec) else None
        return keeps_cores() and cut is not None and varies(cut.key)

    return sorted(jobs, key=keeps)


def _condense_all(
    webs: list[WebSpec], segments: list[CylinderSpec], condenser: Condenser
) -> dict[_Spec, _Matrices]:
    """(K, M) of every distinct web and segment, each condensed once (:func:`_jobs`),
    reported as the stage "condensing".  One that a cache holds (this process's, or
    ``--web-cache``) is reported too and passes at once: whether it is held is not known
    beforehand."""
    out: dict[_Spec, _Matrices] = {}
    jobs = _jobs(webs, segments)
    with stage("condensing", total=len(jobs)) as s:

        def run(todo: list[_Job]) -> list[_Matrices]:
            done = []
            for detail, spec, condense in todo:
                s.note(detail)
                done.append(_matrices(spec, condense, condenser))
                s.advance()
            return done

        here = _cores_last([j for j in jobs if isinstance(j[1], WebSpec)])
        there = [j for j in jobs if not isinstance(j[1], WebSpec)]
        forkable = condenser is condensed and bool(here)
        if forkable:  # segments held already are taken here: no child for them
            held = [(j, lookup(j[1])) for j in there]
            for (_, spec, _), km in held:
                if km is not None:
                    out[spec] = km
                    s.advance()
            there = [j for j, km in held if km is None]
        if forkable and there:
            # the segments on a forked child (if allowed) while the webs are condensed here
            pid = os.getpid()
            (_, mine), (child, theirs) = run_pair(
                lambda: (pid, run(here)), lambda: (os.getpid(), run(there))
            )
            if child != pid:  # its stage was silent there
                for (_, spec, _), (K, M) in zip(there, theirs):
                    remember(spec, K, M)
                s.advance(len(there))
        else:
            mine, theirs = run(here + there), []
        for (_, spec, _), km in zip(here + there, mine + theirs):
            out[spec] = km
    return out


def _condensed_parts(
    webs: list[WebSpec], segments: list[CylinderSpec], condenser: Condenser
) -> dict[_Spec, _Matrices]:
    """(K, M) of every web and segment: each condensed in the reference material
    (:mod:`crankfe.core.reduction.matscale`, so parts that differ in E or ρ alone are condensed
    once) and scaled to its own."""
    km = _condense_all([at_reference(w) for w in webs],
                       [at_reference(c) for c in segments], condenser)  # fmt: skip
    out: dict[_Spec, _Matrices] = {}
    specs: list[_Spec] = [*webs, *segments]
    for spec in specs:
        K, M = km[at_reference(spec)]
        n_modal = spec.n_modes if isinstance(spec, WebSpec) else 0
        out[spec] = scaled(K, M, n_modal, spec.E, spec.rho)
    return out


def _deformable_sections(b: ModelBuilder, parts: list[_Part]) -> set[int]:
    """Section nodes where no beam continues: where two parts meet they share the
    section's shapes (crankfe.core.elements.interface); a free end face (one part) deforms
    freely.  Where a beam continues, the section is rigid."""
    on_beams = {n for e in b.beams for n in e[:2]}
    return {n for part in parts for n, _ in part.sections if n not in on_beams}


def _generalised(b: ModelBuilder, at: np.ndarray, n_dof: int, name: str) -> list[int]:
    """One new generalised node of n_dof amplitudes placed at ``at`` (none for 0)."""
    return [b.add_generalised(at, n_dof, name)] if n_dof else []


def _attach(
    b: ModelBuilder, part: _Part, deformable: set[int], shapes: dict[int, list[int]]
) -> None:
    """The part in global axes.  Shape amplitudes of a deformable section ride on
    generalised nodes common to the parts there; at a rigid section they are held at
    zero.  Modal amplitudes get generalised nodes of their own."""
    n6 = part.T6.shape[0]
    keep, nodes, blocks = list(range(n6)), list(part.nodes), [part.T6]
    start, held = n6, []
    for n, L in part.sections:
        ne = L.shape[0]
        held.append(-1)
        if n in deformable and ne:
            if n not in shapes:
                shapes[n] = _generalised(b, b.position(n), ne, f"node {n} section shape")
            nodes += shapes[n]
            held[-1] = shapes[n][0]
            keep += range(start, start + ne)
            blocks.append(L)
        start += ne
    keep += range(start, start + part.n_modal)
    where = np.mean([b.position(n) for n, _ in part.sections], axis=0)
    nodes += _generalised(b, where, part.n_modal, f"{part.name} mode")
    blocks.append(np.eye(part.n_modal))
    from scipy.linalg import block_diag

    T = block_diag(*blocks)  # local = T @ global
    idx = np.array(keep)
    K, M = part.K[np.ix_(idx, idx)], part.M[np.ix_(idx, idx)]
    spec, Q, origin = part.frame
    where_3d = SolidPlacement(spec, Q, origin, tuple(held), tuple(L for _, L in part.sections))
    b.add_superelement(
        Superelement(
            part.name, tuple(nodes), T.T @ K @ T, T.T @ M @ T, part.kind, placement=where_3d
        )
    )


def add_solid_parts(b: ModelBuilder, mesh: MeshControl, condenser: Condenser | None = None) -> None:
    """Every web and segment, condensed by ``condenser`` (default: the store's
    :func:`crankfe.core.reduction.store.condensed`) and attached (after the beams are in place)."""
    crank = b.crank
    if mesh.interface_degree not in SUPPORTED_DEGREES:
        raise GeometryError(("mesh", "interface_degree"), f"must be one of {SUPPORTED_DEGREES}")
    wps = web_placements(crank)
    stations = reach_stations(crank, mesh)
    stubs = [(js[0], ps[0]) for js, ps in stations]
    webs = [_web_spec(crank, wp, st, mesh) for wp, st in zip(wps, stubs)]
    spans = _segment_spans(crank, stations)
    cylinders = [_cylinder_spec(crank, s, mesh) for s in spans]
    km = _condensed_parts(webs, cylinders, condensed if condenser is None else condenser)
    parts = [
        _web_part(b, k, wp, st, spec, km[spec])
        for k, (wp, st, spec) in enumerate(zip(wps, stubs, webs))
    ]
    parts += [_segment_part(b, n, s, c, km[c]) for n, (s, c) in enumerate(zip(spans, cylinders))]
    deformable = _deformable_sections(b, parts)
    shapes: dict[int, list[int]] = {}
    for part in parts:
        _attach(b, part, deformable, shapes)
    for part, wp in zip(parts, wps):
        cw = getattr(crank.throws[wp.throw], f"{wp.side}_counterweight")
        if cw is not None:
            _add_counterweight(b, part.name, part.nodes[0], wp, cw)


def web_specs(crank: Crankshaft, mesh: MeshControl) -> list[WebSpec]:
    """Every web's 3D model, as :func:`add_solid_parts` condenses it (reference material)."""
    stubs = [(js[0], ps[0]) for js, ps in reach_stations(crank, mesh)]
    return [at_reference(_web_spec(crank, wp, st, mesh))
            for wp, st in zip(web_placements(crank), stubs)]  # fmt: skip


def varying_cut_keys(cranks: Sequence[Crankshaft], mesh: MeshControl) -> frozenset[object]:
    """The cores (:func:`crankfe.core.reduction.web.sweep_cut` keys) that the crankshafts
    of a study share between webs that differ beyond the cut: the parts worth keeping a
    core for (:func:`crankfe.core.reduction.reuse.keep_cores`).  A web the study never
    changes (the plain arms of a fan crank) has one spec for its key and is left out: a
    reduced fan web core costs ~5 s of CPU a half, used by no variant."""
    specs: dict[object, set[WebSpec]] = {}
    for crank in cranks:
        for spec in web_specs(crank, mesh):
            cut = sweep_cut(spec)
            if cut is not None:
                specs.setdefault(cut.key, set()).add(spec)
    return frozenset(key for key, seen in specs.items() if len(seen) > 1)


def _add_counterweight(
    b: ModelBuilder, web: str, node: int, wp: WebPlacement, cw: AddedCounterweight
) -> None:
    Q = local_frame(wp.angle, 1.0)
    x_mid = 0.5 * (wp.x0 + wp.x1)
    offset = np.array([x_mid, 0.0, 0.0]) - b.position(node) - cw.centroid_radius * Q[:, 1]
    inertia = Q @ np.asarray(cw.inertia, dtype=float) @ Q.T
    b.add_point_mass(PointMass(f"{web}_counterweight", node, cw.mass, inertia, offset))
