"""The frequency-response study of a case: DOF selection, method choice, FRFs.

Excitation and outputs come from the case's ``frf:`` section (default: force at the
nose in y and in z — the free front end, an antinode of every free-free bending
mode — responses at every measurement point in ux, uy, uz).  For a planar crank the
two excitations separate the paper's Fig. 5 sets: in-plane = uy responses to the y
force, out-plane = uz responses to the z force.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from crankfe.core.dynamics.frf import Damping, frf_direct, frf_modal
from crankfe.core.dynamics.frf_settings import FRFSettings
from crankfe.core.dynamics.modal import ModalResult, ModalSettings, solve_modes
from crankfe.core.dynamics.records import FRFStudy
from crankfe.core.model.assembly import SystemMatrices, assemble
from crankfe.core.model.dofmap import PointDof
from crankfe.core.model.model import FEModel

from .inputs import CaseInputs, InputError

__all__ = ["FRFStudy", "choose_method", "plane_set", "run_frf", "select_dofs", "select_refs"]


def select_refs(
    case: CaseInputs, model: FEModel, s: FRFSettings
) -> tuple[tuple[PointDof, ...], tuple[PointDof, ...], tuple[str, ...]]:
    """(inputs, outputs, output point names); unknown names are InputErrors."""
    names = {p.name for p in model.named_points}
    known = ", ".join(p.name for p in model.named_points)
    for i, e in enumerate(s.excitation):
        if e.point not in names:
            raise _err(
                case, ("frf", "excitation", i, "point"), f"no point {e.point!r}; known: {known}"
            )
    if s.outputs is None:
        points = tuple(p.name for p in model.named_points if p.kind == "measurement")
    else:
        for i, name in enumerate(s.outputs):
            if name not in names:
                raise _err(case, ("frf", "outputs", i), f"no point {name!r}; known: {known}")
        points = s.outputs
    inputs = tuple(PointDof(e.point, e.direction) for e in s.excitation)
    return inputs, tuple(PointDof(p, d) for p in points for d in s.directions), points


def select_dofs(
    case: CaseInputs, model: FEModel, s: FRFSettings
) -> tuple[np.ndarray, np.ndarray, tuple[str, ...]]:
    """(input DOF, output DOF, output point names), resolved by the DOF map."""
    inputs, outputs, points = select_refs(case, model, s)
    return model.dofmap.indices(inputs), model.dofmap.indices(outputs), points


def _err(case: CaseInputs, path: tuple[str | int, ...], message: str) -> InputError:
    return InputError(path, message)


def choose_method(requested: str, damping: Damping, mats: SystemMatrices) -> tuple[str, str]:
    """(method, reason).  auto: direct if discrete dashpots act (non-proportional), else modal.

    Raises ValueError for direct with modal damping ratios (they have no matrix form).
    """
    has_modal = np.any(np.asarray(damping.modal_ratio, dtype=float) > 0)
    dashpots = damping.discrete and mats.C.nnz > 0 and abs(mats.C).max() > 0
    if requested == "direct" and has_modal:
        raise ValueError(
            "the direct method cannot use modal damping ratios (no matrix form); "
            "use --method modal, or Rayleigh damping or a loss factor"
        )
    if requested not in ("auto", "modal", "direct"):
        raise ValueError(f"must be modal, direct or auto, got {requested!r}")
    if requested != "auto":
        return requested, "requested"
    if dashpots and not has_modal:
        return "direct", "discrete dashpots (non-proportional damping): exact direct solve"
    if dashpots:
        return "modal", "modal damping ratios given; dashpots coupled through the reduced ΦᵀCΦ"
    return "modal", "proportional damping: modal superposition with residual flexibility"


def run_frf(
    case: CaseInputs,
    model: FEModel,
    method: str | None = None,
    mats: SystemMatrices | None = None,
    modes: ModalResult | None = None,
) -> FRFStudy:
    """Modes up to ``modes_up_to × f_max`` (``modes``, if at hand), then the FRFs by the
    chosen method; ``mats``: the assembled matrices, if at hand."""
    s = case.frf if method is None else replace(case.frf, method=method)
    refs_in, refs_out, points = select_refs(case, model, s)
    inputs, outputs = model.dofmap.indices(refs_in), model.dofmap.indices(refs_out)
    mats = assemble(model) if mats is None else mats
    used, reason = choose_method(s.method, case.damping, mats)
    if modes is None:
        settings = ModalSettings(
            n_modes=None, f_max=s.modes_up_to * s.f_max, rigid_tol=case.modal.rigid_tol
        )
        modes = solve_modes(model, settings, free=case.free, mats=mats)
    f = s.frequencies()
    if used == "direct":
        res = frf_direct(model, mats, f, inputs, outputs, case.damping)
    else:
        res = frf_modal(model, mats, modes, f, inputs, outputs, case.damping, residual=s.residual)
    # label by the points asked for (the core labels a node by its first named point)
    res = replace(res, outputs=tuple(map(str, refs_out)), inputs=tuple(map(str, refs_in)))
    xyz = np.asarray(model.nodes)[[model.dofmap.node_of(p) for p in points]]
    return FRFStudy(res, used, reason, case.damping, modes, points, s.directions, xyz,
                    s.residual, refs_in, refs_out, tuple(int(d) for d in outputs))  # fmt: skip


def plane_set(study: FRFStudy, direction: str) -> tuple[int, np.ndarray] | None:
    """(input column, output rows) of the responses in ``direction`` to a force in it.

    ``uy`` is the paper's in-plane set (Fig. 5a/b), ``uz`` the out-plane set (5c/d);
    None if there is no excitation or no output in that direction.
    """
    col = next((i for i, r in enumerate(study.excitation) if r.component == direction), None)
    if col is None or direction not in study.directions:
        return None
    k = study.directions.index(direction)
    rows = np.arange(len(study.points)) * len(study.directions) + k
    return col, rows
