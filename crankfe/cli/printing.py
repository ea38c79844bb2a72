"""What the commands print: one printer per result type, shared by the analysis
commands and by ``crankfe show`` (which dispatches on the type ``crankfe.open`` gives).

Tables are boxed when they fit the width, else plain (:mod:`crankfe.cli.grid`: no
number or word is ever cut); user text (case titles, variant names) prints as written, never
as rich markup (:func:`crankfe.cli._app.console`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ._app import console, vec
from .grid import Grid, emit

if TYPE_CHECKING:
    from collections.abc import Callable

    from crankfe.api.results import (
        CorrelationResults,
        FiringResults,
        ModelResult,
        Result,
        RunupResults,
        SweepResults,
        UpdateResults,
    )
    from crankfe.core.dynamics.modal import ModalResult
    from crankfe.core.dynamics.ranking import RmsTable
    from crankfe.core.dynamics.records import RankedVariant, RunupStudy, SweepResult

__all__ = [
    "print_firing",
    "print_modes",
    "print_result",
    "print_runup",
    "print_sweep",
    "status_text",
]


def print_modes(title: str, modes: ModalResult) -> None:
    """The elastic modes as a table that fits 80 columns: frequency, family (in / out /
    tors. / axial / mixed) and kinetic-energy shares [%] (no block column without a block)."""
    import numpy as np

    from crankfe.io.tables import ENERGY_SHORT, FAMILY_SHORT, has_block

    e = np.clip(100.0 * np.asarray(modes.energy_fractions), 0.0, 100.0)
    n_e = 5 if has_block(modes.energy_fractions) else 4
    caption = "family: in = in-plane, out = out-plane, tors. = torsion; kinetic energy %"
    grid = Grid(f"{title}: elastic modes", ("mode", "f [Hz]", "family", *ENERGY_SHORT[:n_e]),
                left=frozenset({"family"}), caption=caption)  # fmt: skip
    for i, f in enumerate(modes.frequencies):
        fam = FAMILY_SHORT.get(modes.families[i], modes.families[i])
        grid.add(str(i + 1), f"{f:.1f}", fam, *(f"{v:.1f}" for v in e[i, :n_e]))
    emit(grid)
    con = console()
    n_rigid = len(modes.rigid_frequencies)
    if n_rigid:
        con.print(f"{n_rigid} rigid-body modes (reported apart)")
    con.print(f"orthogonality error {modes.orthogonality_error:.2e}")


def print_firing(title: str, t: RmsTable) -> None:
    """The RMS table (paper Fig. 8) and the ranking: highest load case and journal."""
    from crankfe.core.dynamics.quantities import UNITS
    from crankfe.io.tables import number_format

    q = t.quantity
    grid = Grid(f"{title}: RMS {q} [{UNITS[q]}] at the main journals (radial)",
                ("load case", *t.journals), left=frozenset({"load case"}))  # fmt: skip
    fmt = number_format(t.values())  # the format of the _rms.md table
    for lc, row in zip(t.load_cases, t.values()):
        grid.add(lc, *(fmt(v) for v in row))
    emit(grid)
    con = console()
    con.print(f"excitation: {t.excitation}; frame: {t.frame()}")
    hl = t.highest_load_case()
    con.print(
        f"highest load case at {t.compare_point}: {hl}; "
        f"journal of highest RMS under {hl}: {t.highest_journal()} (method {t.method})"
    )


def print_runup(title: str, s: RunupStudy) -> None:
    """Peak RMS per journal over the run-up, the peak and the critical speed behind it."""
    from crankfe.core.dynamics.quantities import FRAMES, UNITS
    from crankfe.io.tables import number_format

    q = s.quantity
    t = s.table()
    grid = Grid(f"{title}: run-up {s.rpm[0]:g}–{s.rpm[-1]:g} rpm ({s.rpm.size} "
                f"speeds × {s.orders.size} orders), {s.load_case}",
                ("journal", f"peak RMS {q} [{UNITS[q]}]", "at rpm"),
                left=frozenset({"journal"}))  # fmt: skip
    fmt = number_format(t.max(axis=0))  # the format of the _runup.md table
    for ji, j in enumerate(s.journals):
        r = int(t[:, ji].argmax())
        grid.add(j, fmt(t[r, ji]), f"{s.rpm[r]:g}")
    emit(grid)
    con = console()
    con.print(f"excitation: {s.excitation}; frame: {FRAMES[q]}", soft_wrap=True)
    j, rpm, _ = s.peak()
    crit = s.dominant_crossing()
    why = (
        ""
        if crit is None
        else f" (order {crit.order:g} × mode {crit.mode}, {crit.frequency:.1f} Hz "
        f"{crit.family}, critical at {crit.rpm:.0f} rpm)"
    )
    con.print(
        f"{len(s.critical)} critical speeds in the range; peak at {j}, {rpm:g} rpm{why}",
        soft_wrap=True,
    )
    print_angular(s)
    if s.whirl is not None:
        by = {w: sum(c.family == w for c in s.whirl_critical) for w in ("forward", "backward")}
        con.print(f"gyroscopic: {by['forward']} forward- and {by['backward']} backward-whirl "
                  f"crossings up to {s.whirl.rpm[-1]:g} rpm (polar inertia {s.whirl.covered:.3g} "
                  "kg m²: the shaft, its attachments and the big ends)",
                  soft_wrap=True)  # fmt: skip


def print_angular(s: RunupStudy) -> None:
    """The angular vibration about the crank axis: each channel's peak overall RMS and
    largest order amplitude [deg] with their speeds (nothing for an older file)."""
    import numpy as np

    a = s.angular
    if a is None:
        return
    rms, amp = np.degrees(a.rms), np.degrees(a.order_amplitude)
    grid = Grid("angular vibration θx [deg] (twist = pulley − flywheel)",
                ("channel", "peak RMS", "at rpm", "max order amp.", "order", "at rpm"),
                left=frozenset({"channel"}))  # fmt: skip
    for ci, ch in enumerate(a.channels):
        r = int(np.argmax(rms[:, ci]))
        ro, o = np.unravel_index(int(np.argmax(amp[:, :, ci])), amp.shape[:2])
        grid.add(ch, f"{rms[r, ci]:.4g}", f"{s.rpm[r]:g}", f"{amp[ro, o, ci]:.4g}",
                 f"{s.orders[o]:g}", f"{s.rpm[ro]:g}")  # fmt: skip
    emit(grid)


def print_sweep(result: SweepResult) -> None:
    """The ranking (paper Fig. 10) as a table that fits 80 columns; long names wrap."""
    from crankfe.io.tables import number_format, unbalance_text

    grid = Grid(
        f"{result.plan_name}: RMS {result.quantity} at {result.target}, "
        f"{result.load_case} [{result.unit}]",
        ("#", "variant", "RMS", "Δ %", "U_s", "U_c", "status"),
        left=frozenset({"variant", "status"}),
        caption="Δ: vs the original; U_s static [kg m], U_c couple [kg m²] unbalance",
    )
    ranking = result.ranking()
    fmt = number_format([row.variant.rms for row in ranking if row.variant.ok], 5)
    for row in ranking:
        r = row.variant
        rel = "-" if row.change_pct is None else f"{row.change_pct:+.2f}"
        grid.add("-" if row.rank is None else str(row.rank), r.name,
                 fmt(r.rms) if r.ok else "-", rel, unbalance_text(r.static_unbalance),
                 unbalance_text(r.couple_unbalance), status_text(row))  # fmt: skip
    emit(grid)
    con = console()
    con.print(f"excitation: {result.excitation}; frame: {result.frame}", soft_wrap=True)
    best = result.best
    con.print(
        f"best variant: {best.name} ({best.rms:.5g} {result.unit})"
        if best
        else "no acceptable variant"
    )


def status_text(row: RankedVariant) -> str:
    """A ranking row's status; a variant failing requirements names them."""
    if row.status == "fails requirements":
        return "fails " + ", ".join(row.variant.failed_requirements)
    return row.status


def _print_header(r: Result) -> None:
    from rich.text import Text

    con = console()
    i = r.info
    con.print(Text.assemble((i.case_title, "bold"), f"  case {i.case_name}, {i.analysis}"))
    con.print(f"  written by crankfe {i.crankfe_version} at {i.created_utc} (units SI)")


def _print_model(r: ModelResult) -> None:
    s = r.summary
    con = console()
    con.print(f"  model: {s.n_nodes} nodes, {s.n_beams} beam elements, "
              f"{s.n_superelements} superelements, {s.n_point_masses} point masses, "
              f"{s.n_springs} springs, {s.n_dof} DOF")  # fmt: skip
    con.print(f"  mass {s.mass:.6g} kg, CG {vec(s.cg)} m")
    con.print(f"  named points: {' '.join(s.named_points)}", soft_wrap=True)
    print_modes(r.info.case_title, r.modes)


def _show_model(r: ModelResult) -> None:
    _print_header(r)
    _print_model(r)


def _show_firing(r: FiringResults) -> None:
    _show_model(r)
    print_firing(r.info.case_title, r.table)


def _show_runup(r: RunupResults) -> None:
    _show_model(r)
    print_runup(r.info.case_title, r.runup)
    crit = r.runup.critical
    if crit:
        grid = Grid(
            "critical speeds (engine order k meets mode f_n at 60 f_n / k)",
            ("rpm", "order", "mode", "f_n [Hz]", "family"),
            left=frozenset({"family"}),
        )
        for c in crit:
            grid.add(f"{c.rpm:.0f}", f"{c.order:g}", str(c.mode), f"{c.frequency:.1f}", c.family)
        emit(grid)


def _show_sweep(r: SweepResults) -> None:
    print_sweep(r.sweep)


def _show_correlation(r: CorrelationResults) -> None:
    _print_header(r)
    for line in r.notes:
        if line:
            console().print(line, soft_wrap=True)
    console().print(r.markdown)


def _show_update(r: UpdateResults) -> None:
    _print_header(r)
    console().print(r.report)


def _show_optimize(r: Any) -> None:
    from .optimize import print_optimize

    print_optimize(r)


def print_result(r: Result) -> None:
    """Everything ``crankfe show`` prints of a result, by its type."""
    from crankfe.api import results as res

    show: dict[type, Callable[[Any], None]] = {
            res.RunResults: _show_firing, res.FiringResults: _show_firing,
            res.RunupResults: _show_runup, res.FRFResults: _show_model,
            res.ModalResults: _show_model, res.SweepResults: _show_sweep,
            res.CorrelationResults: _show_correlation, res.UpdateResults: _show_update,
            res.OptimizeResults: _show_optimize}  # fmt: skip
    show[type(r)](r)
    if r.requirements is not None:  # as judged when the file was written
        from .gate import print_requirements

        print_requirements(r.requirements)
    if r.info.source is not None:
        import h5py

        with h5py.File(r.info.source, "r") as f:
            names: list[str] = []
            f.visit(lambda n: names.append(n) if isinstance(f[n], h5py.Dataset) else None)
        groups = sorted({d.split("/")[0] for d in names})
        console().print(f"groups: {', '.join(groups)} ({len(names)} datasets)", soft_wrap=True)
