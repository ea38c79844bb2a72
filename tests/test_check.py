"""``crankfe check`` builds the layout only: the same counts as the full build, no
condensation, and mass properties from the geometry that equal the full model's.

The full builds (several seconds each: every web and segment condensed) run once per
case file (module-scoped fixture); the layout build (``build_model(..., condense=False)``)
runs the same placement code with :func:`crankfe.core.model.placement.layout_only` in place of
the condensation."""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from crankfe import cli
from crankfe.core.geometry.crankmass import geometry_mass_properties
from crankfe.core.geometry.geometry import Crankshaft, Cylinder, Material, Throw, Web
from crankfe.core.model.assembly import model_mass_properties
from crankfe.core.model.build import build_model
from crankfe.core.model.model import FEModel
from crankfe.core.model.supports import MeshControl, Supports
from crankfe.io.case import Case, load_case

ROOT = Path(__file__).resolve().parent.parent
CASES = {name: ROOT / "cases" / f"{name}.yaml" for name in ("i4_reference", "i4_installed")}

runner = CliRunner()


@dataclass(frozen=True)
class Built:
    path: Path
    case: Case
    full: FEModel
    layout: FEModel


def _build(case: Case, condense: bool) -> FEModel:
    return build_model(case.crankshaft, case.supports, case.mesh, case.points, condense=condense)


@pytest.fixture(scope="module", params=sorted(CASES))
def built(request: pytest.FixtureRequest) -> Built:
    path = CASES[request.param]
    case = load_case(path)
    return Built(path, case, _build(case, True), _build(case, False))


def assert_same_layout(full: FEModel, layout: FEModel) -> None:
    """Everything but the superelements' K and M is identical; those have equal sizes."""
    assert layout.n_nodes == full.n_nodes and layout.n_dof == full.n_dof
    assert layout.n_beams == full.n_beams
    np.testing.assert_array_equal(layout.nodes, full.nodes)
    np.testing.assert_array_equal(layout.beam_nodes, full.beam_nodes)
    np.testing.assert_array_equal(layout.beam_section, full.beam_section)
    assert layout.sections == full.sections
    assert layout.generalised_nodes == full.generalised_nodes
    assert [(s.name, s.kind, s.nodes, s.Ke.shape, s.Me.shape) for s in layout.superelements] == [
        (s.name, s.kind, s.nodes, s.Ke.shape, s.Me.shape) for s in full.superelements
    ]
    assert [(p.name, p.node, p.mass, p.part, p.directions) for p in layout.point_masses] == [
        (p.name, p.node, p.mass, p.part, p.directions) for p in full.point_masses
    ]
    for a, b in zip(layout.point_masses, full.point_masses):
        np.testing.assert_array_equal(a.offset, b.offset)
        np.testing.assert_array_equal(a.inertia, b.inertia)
    assert [(s.name, s.node_a, s.node_b, s.k, s.c) for s in layout.springs] == [
        (s.name, s.node_a, s.node_b, s.k, s.c) for s in full.springs
    ]
    assert layout.named_points == full.named_points
    assert layout.planar == full.planar
    assert layout.expected_rigid_modes == full.expected_rigid_modes


def test_layout_build_equals_full_build(built: Built) -> None:
    assert_same_layout(built.full, built.layout)
    kinds = [s.kind for s in built.layout.superelements]
    assert kinds.count("web") == 8 and kinds.count("segment") == 6


def test_layout_matrices_cannot_be_solved_by_mistake(built: Built) -> None:
    """A layout model's superelement matrices are NaN, not plausible numbers."""
    for se in built.layout.superelements:
        assert np.isnan(se.Ke).all() and np.isnan(se.Me).all()
    for se in built.full.superelements:
        assert np.isfinite(se.Ke).all() and np.isfinite(se.Me).all()


def test_full_model_mass_properties_equal_the_geometry(built: Built) -> None:
    """What ``check`` prints (geometry_mass_properties: solid, lumped masses, added
    counterweights) is the full model's crankshaft part, with the pulley, gear and
    flywheel of the case files; reciprocating masses and the block stay out.  The plain
    solid is covered in test_assembly_invariants."""
    mp = model_mass_properties(built.full)
    ex = geometry_mass_properties(built.case.crankshaft)
    length = float(np.ptp(built.full.nodes[:, 0]))
    assert mp.mass == pytest.approx(ex.mass, rel=1e-9)
    assert np.abs(mp.cg - ex.cg).max() <= 1e-9 * length
    assert np.abs(mp.inertia - ex.inertia).max() <= 1e-9 * np.abs(ex.inertia).max()


@pytest.fixture
def no_condensation(monkeypatch: pytest.MonkeyPatch) -> None:
    """Every way to a condensed (K, M) raises."""
    import crankfe.core.model.placement as placement
    import crankfe.core.reduction.segment as segment
    import crankfe.core.reduction.store as store
    import crankfe.core.reduction.web as web

    def refuse(*_: object, **__: object) -> None:
        raise AssertionError("check condensed a part")

    for module, name in [
        (web, "condensed_web"), (segment, "condensed_cylinder"), (store, "condensed"),
        (placement, "condensed_web"), (placement, "condensed_cylinder"),
        (placement, "condensed"),
    ]:  # fmt: skip
        monkeypatch.setattr(module, name, refuse)


def _field(out: str, label: str) -> str:
    match = re.search(rf"^  {label}\s+(.+)$", out, re.MULTILINE)
    assert match is not None, (label, out)
    return match[1]


def test_check_prints_the_full_builds_counts_without_condensing(
    built: Built, no_condensation: None
) -> None:
    result = runner.invoke(cli.app, ["check", str(built.path)])
    assert result.exit_code == 0, result.output
    out, m = result.stdout, built.full
    n_webs = sum(s.kind == "web" for s in m.superelements)
    assert _field(out, "nodes") == str(m.n_nodes)
    assert _field(out, "beam elements") == str(m.n_beams)
    assert _field(out, "superelements") == (
        f"{len(m.superelements)} ({n_webs} webs, {len(m.superelements) - n_webs} segments)"
    )
    assert _field(out, "point masses") == str(len(m.point_masses))
    assert _field(out, "springs") == str(len(m.springs))
    assert _field(out, "DOF") == str(m.n_dof)
    for kind in {p.kind for p in m.named_points}:
        names = " ".join(p.name for p in m.named_points if p.kind == kind)
        assert _field(out, f"{kind} points") == names
    ex = geometry_mass_properties(built.case.crankshaft)
    assert _field(out, "mass").startswith(f"{ex.mass:.6g} kg  (exact, geometry: solid + 3 ")
    assert _field(out, "CG") == cli._app.vec(ex.cg) + " m"
    recip = [t.reciprocating_mass for t in built.case.crankshaft.throws]
    if any(recip):
        assert _field(out, "reciprocating").startswith(f"{sum(recip):.6g} kg  (0.55 kg at P1 P")
    else:
        assert "reciprocating" not in out


# --- other mesh settings: every term of part_dof, on a small crank ----------------------

STEEL = Material(210e9, 0.3, 7850.0)
WEB = Web(0.015, 0.062, 0.025, 0.040)


def small_crank() -> Crankshaft:
    """Two throws, one with an added counterweight; end journals longer than the cap,
    so segments are made too."""
    from crankfe.core.geometry.geometry import AddedCounterweight

    cw = AddedCounterweight(0.3, 0.03)
    pin = Cylinder(0.040, 0.022)
    throws = (
        Throw(0.0, pin, WEB, WEB, front_counterweight=cw, reciprocating_mass=0.4),
        Throw(math.pi, pin, WEB, WEB),
    )
    journals = tuple(Cylinder(0.045, L) for L in (0.04, 0.02, 0.04))
    return Crankshaft(STEEL, 0.035, journals, throws, Cylinder(0.03, 0.035), None)


@pytest.mark.parametrize(("degree", "modes"), [(1, 0), (2, 12), (3, 6)])
def test_layout_equals_full_build_for_other_meshes(degree: int, modes: int) -> None:
    mesh = MeshControl(0.01, 0.015, web_modes=modes, interface_degree=degree)
    crank = small_crank()
    full = build_model(crank, Supports(), mesh)
    layout = build_model(crank, Supports(), mesh, condense=False)
    assert_same_layout(full, layout)
    assert any(s.kind == "segment" for s in full.superelements)
