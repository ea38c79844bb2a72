"""Run-up: the harmonic response at every engine speed, order cuts, Campbell diagram.

At speed n [rpm] engine order k excites f = k n / 60 with the pressure trace's line
F_gas,k (the same trace at every speed, scaled as for ``crankfe firing``) plus the inertia
forces, whose lines grow as ω² (F_in,k(n) = (n / n₀)² F_in,k(n₀)).  The response of every
journal channel c to order k is X_ck(n) = T_c(f) · F_k(n) (T from the FRF, as in
:mod:`.response`), its mean square ½ |X_ck|², and the RMS at speed n is
ψ(n) = sqrt(Σ_k ½ |X_ck(n)|²) (the lines have distinct frequencies).  An uncorrelated
LC3 is its vertical and lateral parts, whose mean squares add.  The modes come from the
installed model once; the FRF is evaluated at all n_speeds × n_orders line frequencies
in chunks.  Critical speeds: :mod:`crankfe.core.dynamics.campbell`.

The torsional view: θx at the pulley (the nose), the flywheel (the flange) and the
shaft's twist between them, Θ_k(n) = T_θ(f) · F_k(n) the same way — each order's
amplitude |Θ_k| (√2 × its RMS) and the overall RMS sqrt(Σ_k ½ |Θ_k|²)
(:class:`~crankfe.core.dynamics.records.AngularVibration`).  The torque comes from the
load case's forces off the axis (the side thrust on a pin at the throw radius).

With ``runup.gyroscopic``, the speed-dependent natural frequencies on the same modes,
their forward and backward whirl and the orders' crossings with them
(:mod:`crankfe.core.dynamics.gyroscopic`); the responses stay those of the modes at rest.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from crankfe.core.dynamics.campbell import CriticalSpeed, critical_speeds
from crankfe.core.dynamics.frf import Damping, dof_index
from crankfe.core.dynamics.gyroscopic import WhirlCampbell, whirl_campbell, whirl_critical_speeds
from crankfe.core.dynamics.loads import (
    CrankInfo,
    HarmonicExcitation,
    LoadCase,
    LoadSet,
    force_spectrum,
    pressure_orders,
)
from crankfe.core.dynamics.modal import ModalResult, ModalSettings
from crankfe.core.dynamics.records import AngularVibration, RunupStudy
from crankfe.core.model.assembly import SystemMatrices
from crankfe.core.model.dofmap import PointDof
from crankfe.core.model.model import FEModel
from crankfe.core.runtime.progress import stage

from .inputs import CaseInputs, InputError
from .response import QUANTITIES, Observation, journal_observation, receptance

__all__ = [
    "ANGULAR_CHANNELS",
    "RunupStudy",
    "angular_observation",
    "run_runup",
    "runup_load_case",
    "runup_modes",
    "runup_settings",
]

_REF_RPM = 1000.0
_CHUNK = 512


def runup_load_case(loads: LoadSet) -> LoadCase:
    """The run-up's load case: ``runup.load_case``, else LC3 if present, else the first."""
    name = loads.runup.load_case if loads.runup is not None else None
    if name is None:
        name = "LC3" if any(c.name == "LC3" for c in loads.cases) else loads.cases[0].name
    return loads.case(name)


def _parts(lc: LoadCase) -> tuple[LoadCase, ...]:
    """Correlated pieces whose mean squares add: the case, or its two uncorrelated parts."""
    if lc.correlated or lc.direction != "both":
        return (lc,)
    return tuple(replace(lc, direction=d, correlated=True) for d in ("vertical", "lateral"))


def _lines(
    lc: LoadCase, loads: LoadSet, crank: CrankInfo
) -> tuple[tuple[tuple[str, str], ...], np.ndarray, np.ndarray]:
    """(inputs, gas lines (n_o, n_in), inertia lines at _REF_RPM (n_o, n_in)) of ``lc``."""
    exc = loads.excitation
    assert isinstance(exc, HarmonicExcitation)
    gas = force_spectrum(lc, replace(loads, excitation=replace(exc, inertia=None)), crank)
    gas_orders, gas_lines = gas.lines()
    inputs = list(gas.inputs)
    if exc.inertia is None:
        return tuple(inputs), gas_lines, np.zeros_like(gas_lines)
    ref = replace(loads, excitation=replace(exc, rpm=_REF_RPM))
    iner = force_spectrum(replace(lc, gas_pressure=0.0), ref, crank)
    inputs += [i for i in iner.inputs if i not in inputs]
    g = np.zeros((gas_orders.size, len(inputs)), dtype=np.complex128)
    h = np.zeros_like(g)
    g[:, [inputs.index(i) for i in gas.inputs]] = gas_lines
    h[:, [inputs.index(i) for i in iner.inputs]] = iner.lines()[1]
    return tuple(inputs), g, h


def _channel_ms(
    obs: list[Observation], dofs: np.ndarray, x: np.ndarray, w: np.ndarray
) -> list[np.ndarray]:
    """½ |A(ω) x|² (n_f, n_ch) per observation, x (n_f, n_dofs) the DOF responses."""
    pos = {int(d): i for i, d in enumerate(dofs)}
    out = []
    for o in obs:
        xs = x[:, [pos[int(d)] for d in o.dofs]]
        xc = xs @ o.A0.T + 1j * w[:, None] * (xs @ o.A1.T) - (w**2)[:, None] * (xs @ o.A2.T)
        out.append(0.5 * np.abs(xc) ** 2)
    return out


def _mean_squares(
    model: FEModel,
    mats: SystemMatrices,
    modes: ModalResult | None,
    damping: Damping,
    parts: tuple[LoadCase, ...],
    loads: LoadSet,
    crank: CrankInfo,
    rpm: np.ndarray,
    obs: list[Observation],
    dofs: np.ndarray,
) -> tuple[np.ndarray, list[np.ndarray]]:
    """(orders, per observation (n_r·n_o, n_ch) mean squares of every channel at every
    line, parts added)."""
    exc = loads.excitation
    assert isinstance(exc, HarmonicExcitation)
    orders = pressure_orders(exc)[0]
    f = (orders[None, :] * rpm[:, None] / 60.0).ravel()
    scale = ((rpm / _REF_RPM) ** 2)[:, None, None]
    ms = [np.zeros((f.size, o.A0.shape[0])) for o in obs]
    with stage("run-up", total=len(parts) * f.size, detail=f"{rpm.size} speeds") as s:
        for part in parts:
            inputs, g, h = _lines(part, loads, crank)
            F = (g[None] + scale * h[None]).reshape(f.size, -1)
            cols = np.array([dof_index(model, p, d) for p, d in inputs])
            for k in range(0, f.size, _CHUNK):
                sl = slice(k, min(k + _CHUNK, f.size))
                H = receptance(model, mats, modes, f[sl], cols, dofs, damping).receptance
                x = np.einsum("fdi,fi->fd", H, F[sl])
                for q, m in enumerate(_channel_ms(obs, dofs, x, 2 * np.pi * f[sl])):
                    ms[q][sl] += m
                s.advance(sl.stop - sl.start)
    return orders, ms


ANGULAR_CHANNELS = ("pulley", "flywheel", "twist")


def angular_observation(model: FEModel) -> Observation:
    """θx at the nose (the pulley), at the flange (the flywheel) and their difference
    (the shaft's twist): channels :data:`ANGULAR_CHANNELS` [rad]."""
    dofs = model.dofmap.indices([PointDof("nose", "rx"), PointDof("flange", "rx")])
    order = np.argsort(dofs)
    A0 = np.array([[1.0, 0.0], [0.0, 1.0], [1.0, -1.0]])[:, order]
    zero = np.zeros_like(A0)
    return Observation(dofs[order], ANGULAR_CHANNELS, A0, zero, zero)


def _angular(ms: np.ndarray, n_rpm: int, n_orders: int) -> AngularVibration:
    """The angular vibration from its mean squares (n_r·n_o, n_c) [rad²]."""
    order_ms = ms.reshape(n_rpm, n_orders, -1)
    return AngularVibration(ANGULAR_CHANNELS, np.sqrt(order_ms.sum(axis=1)),
                            np.sqrt(2.0 * order_ms))  # fmt: skip


def runup_settings(loads: LoadSet, rigid_tol: float = 1.0) -> ModalSettings:
    """The installed modes up to twice the highest line, k_max · rpm_max / 60."""
    exc, runup = loads.excitation, loads.runup
    assert isinstance(exc, HarmonicExcitation) and runup is not None
    f_top = exc.max_order * float(runup.speeds()[-1]) / 60.0
    return ModalSettings(n_modes=None, f_max=2.0 * f_top, rigid_tol=rigid_tol)


def runup_modes(model: FEModel, loads: LoadSet, free: bool) -> ModalResult:
    """The modes of :func:`runup_settings`, solved."""
    from crankfe.core.dynamics.modal import solve_modes

    return solve_modes(model, runup_settings(loads), free)


def run_runup(
    case: CaseInputs,
    model: FEModel,
    mats: SystemMatrices | None = None,
    modes: ModalResult | None = None,
) -> RunupStudy:
    """The run-up of ``case.load_cases`` (its ``runup`` speeds) on ``model``: modal FRFs
    (or direct with ``method: direct``), the modes also giving the Campbell diagram."""
    from crankfe.core.model.assembly import assemble

    from .pipeline import crank_info, firing_loads, journal_names

    loads = firing_loads(case)
    runup = loads.runup
    if runup is None:
        raise InputError(("load_cases", "runup"), "missing required key (the run-up speeds)")
    exc = loads.excitation
    assert isinstance(exc, HarmonicExcitation)
    mats = mats if mats is not None else assemble(model)
    modes = modes if modes is not None else runup_modes(model, loads, case.free)
    lc = runup_load_case(loads)
    rpm = runup.speeds()
    journals = journal_names(model)
    obs = [journal_observation(model, q, journals) for q in QUANTITIES]
    obs.append(angular_observation(model))
    dofs = np.array(sorted(set().union(*(set(o.dofs.tolist()) for o in obs))))
    frf_modes = None if loads.method == "direct" else modes
    orders, per_obs = _mean_squares(model, mats, frf_modes, case.damping, _parts(lc), loads,
                                    crank_info(case), rpm, obs, dofs)  # fmt: skip
    angular = _angular(per_obs.pop(), rpm.size, orders.size)
    ms = np.stack(per_obs).reshape(len(QUANTITIES), rpm.size, orders.size, len(journals), 2)
    order_ms = np.concatenate([ms, ms.sum(axis=-1, keepdims=True)], axis=-1)
    crit = critical_speeds(modes.frequencies, modes.families, orders, (rpm[0], rpm[-1]))
    label = (f"pressure trace at every speed, engine orders 0.5–{exc.max_order:g}"
             + (", inertia forces ∝ ω²" if exc.inertia is not None else ""))  # fmt: skip
    whirl, whirl_crit = _whirl(model, modes, rpm, orders) if runup.gyroscopic else (None, ())
    return RunupStudy(lc.name, label, loads.quantity, rpm, orders, journals, QUANTITIES,
                      np.sqrt(order_ms.sum(axis=2)), np.sqrt(order_ms), modes.frequencies,
                      tuple(modes.families), crit, angular, whirl, whirl_crit)  # fmt: skip


WHIRL_SPEEDS = 61  # speeds of the gyroscopic Campbell diagram over the run-up's range


def _whirl(
    model: FEModel, modes: ModalResult, rpm: np.ndarray, orders: np.ndarray
) -> tuple[WhirlCampbell, tuple[CriticalSpeed, ...]]:
    """The speed-dependent modes on the run-up's modes at ``WHIRL_SPEEDS`` speeds from 0
    to the top speed (:mod:`crankfe.core.dynamics.gyroscopic`), and the orders' crossings
    with them inside the run-up's range."""
    grid = np.linspace(0.0, float(rpm[-1]), WHIRL_SPEEDS)
    with stage("whirl", detail=f"{grid.size} speeds, {modes.n_modes} modes"):
        c = whirl_campbell(model, modes.frequencies, modes.shapes, grid)
    crossings = whirl_critical_speeds(c, orders)
    return c, tuple(x for x in crossings if rpm[0] <= x.rpm <= rpm[-1])
