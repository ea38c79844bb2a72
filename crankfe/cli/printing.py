"""What the commands print: one printer per result type, shared by the analysis
commands and by ``crankfe show`` (which dispatches on the type ``crankfe.open`` gives).

Tables fit 80 columns; user text (case titles, variant names) prints as written, never
as rich markup (:func:`crankfe.cli._app.console`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ._app import console, vec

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
    from crankfe.core.dynamics.records import RunupStudy, SweepResult

__all__ = ["print_firing", "print_modes", "print_result", "print_runup", "print_sweep"]


def print_modes(title: str, modes: ModalResult) -> None:
    """The elastic modes as a table that fits 80 columns: frequency, family (in / out /
    mixed) and kinetic-energy shares [%] (no block column without a block)."""
    import numpy as np
    from rich.table import Table

    from crankfe.io.tables import ENERGY_SHORT, FAMILY_SHORT, has_block

    e = np.clip(100.0 * np.asarray(modes.energy_fractions), 0.0, 100.0)
    n_e = 5 if has_block(modes.energy_fractions) else 4
    caption = "family: in = in-plane, out = out-plane; kinetic energy shares %"
    table = Table(title=f"{title}: elastic modes", caption=caption)
    for col in ("mode", "f [Hz]", "family", *ENERGY_SHORT[:n_e]):
        table.add_column(col, justify="left" if col == "family" else "right", no_wrap=True)
    for i, f in enumerate(modes.frequencies):
        fam = FAMILY_SHORT.get(modes.families[i], modes.families[i])
        table.add_row(str(i + 1), f"{f:.1f}", fam, *(f"{v:.1f}" for v in e[i, :n_e]))
    con = console()
    con.print(table)
    n_rigid = len(modes.rigid_frequencies)
    if n_rigid:
        con.print(f"{n_rigid} rigid-body modes (reported apart)")
    con.print(f"orthogonality error {modes.orthogonality_error:.2e}")


def print_firing(title: str, t: RmsTable) -> None:
    """The RMS table (paper Fig. 8) and the ranking: highest load case and journal."""
    from rich.table import Table

    from crankfe.core.dynamics.quantities import UNITS

    q = t.quantity
    table = Table(title=f"{title}: RMS {q} [{UNITS[q]}] at the main journals (radial)")
    table.add_column("load case")
    for j in t.journals:
        table.add_column(j, justify="right")
    for lc, row in zip(t.load_cases, t.values()):
        table.add_row(lc, *(f"{v:.4g}" for v in row))
    con = console()
    con.print(table)
    con.print(f"excitation: {t.excitation}; frame: {t.frame()}")
    hl = t.highest_load_case()
    con.print(
        f"highest load case at {t.compare_point}: {hl}; "
        f"journal of highest RMS under {hl}: {t.highest_journal()} (method {t.method})"
    )


def print_runup(title: str, s: RunupStudy) -> None:
    """Peak RMS per journal over the run-up, the peak and the critical speed behind it."""
    from rich.table import Table

    from crankfe.core.dynamics.quantities import FRAMES, UNITS

    q = s.quantity
    t = s.table()
    table = Table(
        title=f"{title}: run-up {s.rpm[0]:g}–{s.rpm[-1]:g} rpm ({s.rpm.size} "
        f"speeds × {s.orders.size} orders), {s.load_case}"
    )
    for col in ("journal", f"peak RMS {q} [{UNITS[q]}]", "at rpm"):
        table.add_column(col, justify="left" if col == "journal" else "right")
    for ji, j in enumerate(s.journals):
        r = int(t[:, ji].argmax())
        table.add_row(j, f"{t[r, ji]:.4g}", f"{s.rpm[r]:g}")
    con = console()
    con.print(table)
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


def print_sweep(result: SweepResult) -> None:
    """The ranking (paper Fig. 10) as a table that fits 80 columns; long names wrap."""
    from rich.table import Table

    from crankfe.io.tables import unbalance_text

    table = Table(
        title=f"{result.plan_name}: RMS {result.quantity} at {result.target}, "
        f"{result.load_case} [{result.unit}]",
        caption="Δ: vs the original; U_s static [kg m], U_c couple [kg m²] unbalance",
    )
    for col in ("#", "variant", "RMS", "Δ %", "U_s", "U_c", "status"):
        left = col in ("variant", "status")
        table.add_column(col, justify="left" if left else "right", no_wrap=col != "variant",
                         overflow="fold", max_width=24 if col == "variant" else None)  # fmt: skip
    for row in result.ranking():
        r = row.variant
        rel = "-" if row.change_pct is None else f"{row.change_pct:+.2f}"
        table.add_row("-" if row.rank is None else str(row.rank), r.name,
                      f"{r.rms:.5g}" if r.ok else "-", rel, unbalance_text(r.static_unbalance),
                      unbalance_text(r.couple_unbalance), row.status)  # fmt: skip
    con = console()
    con.print(table)
    con.print(f"excitation: {result.excitation}; frame: {result.frame}", soft_wrap=True)
    best = result.best
    con.print(
        f"best variant: {best.name} ({best.rms:.5g} {result.unit})"
        if best
        else "no acceptable variant"
    )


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
        from rich.table import Table

        table = Table(title="critical speeds (engine order k meets mode f_n at 60 f_n / k)")
        for col in ("rpm", "order", "mode", "f_n [Hz]", "family"):
            table.add_column(col, justify="left" if col == "family" else "right")
        for c in crit:
            table.add_row(f"{c.rpm:.0f}", f"{c.order:g}", str(c.mode), f"{c.frequency:.1f}",
                          c.family)  # fmt: skip
        console().print(table)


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


def print_result(r: Result) -> None:
    """Everything ``crankfe show`` prints of a result, by its type."""
    from crankfe.api import results as res

    show: dict[type, Callable[[Any], None]] = {
            res.RunResults: _show_firing, res.FiringResults: _show_firing,
            res.RunupResults: _show_runup, res.FRFResults: _show_model,
            res.ModalResults: _show_model, res.SweepResults: _show_sweep,
            res.CorrelationResults: _show_correlation, res.UpdateResults: _show_update}  # fmt: skip
    show[type(r)](r)
    if r.info.source is not None:
        import h5py

        with h5py.File(r.info.source, "r") as f:
            names: list[str] = []
            f.visit(lambda n: names.append(n) if isinstance(f[n], h5py.Dataset) else None)
        groups = sorted({d.split("/")[0] for d in names})
        console().print(f"groups: {', '.join(groups)} ({len(names)} datasets)", soft_wrap=True)
