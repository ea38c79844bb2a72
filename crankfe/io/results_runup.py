"""Run-up result files (``crankfe runup``).

``<case>_runup.h5``: /model and /modal as in :mod:`.results`, plus (SI, Hz, rpm)::

    /runup             rpm (r,), orders (o,); attrs load_case, excitation, quantity,
                       journals, peak_journal, peak_rpm, peak_rms
    /runup/rms/<quantity>        (r, j, 3) RMS in y, z, radial; attrs units, frame
    /runup/orders_rms/<quantity> (r, o, j, 3) each order's RMS (order cuts); attrs units, frame
    /runup/campbell    natural_frequencies (m,), families (m,); critical speeds as columns
                       mode, frequency, family, order, rpm
    /runup/angular     rms (r, c) overall RMS, order_amplitude (r, o, c) each order's
                       amplitude (0-peak), both in deg (units "deg"); attrs channels
                       (pulley = nose θx, flywheel = flange θx, twist = pulley − flywheel)
    /runup/whirl       (``runup.gyroscopic``) rpm (s,), frequencies (s, m) Hz, whirl (s, m)
                       +1 forward / −1 backward / 0 none, polar_inertia (2,) covered and
                       whole [kg m^2]; /runup/whirl/critical: mode, frequency, whirl,
                       order, rpm of every crossing with an engine order

``<case>_runup_rms.csv``: rpm, journal, quantity, unit, rms_y, rms_z, rms_radial, frame;
``<case>_critical_speeds.csv``: mode, frequency_Hz, family, order, rpm;
``<case>_runup_angular.csv``: rpm, channel, rms_deg, then amplitude_deg_order_<k> per order;
``<case>_runup.md``: the peak of every journal, the angular vibration and the critical speeds.
"""

from __future__ import annotations

import csv
import io
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import h5py
import numpy as np

from .results import h5_strings, put, staged, write_h5_file

if TYPE_CHECKING:
    from crankfe.core.dynamics.campbell import CriticalSpeed
    from crankfe.core.dynamics.gyroscopic import WhirlCampbell
    from crankfe.core.dynamics.modal import ModalResult
    from crankfe.core.dynamics.records import AngularVibration, RunupStudy
    from crankfe.core.model.model import FEModel

    from .case import Case

__all__ = [
    "RunupFiles",
    "angular_csv",
    "read_runup",
    "runup_csv",
    "runup_markdown",
    "write_runup_group",
    "write_runup_outputs",
]


@dataclass(frozen=True)
class RunupFiles:
    """Paths one run-up writes."""

    h5: Path
    csv: Path
    critical_csv: Path
    markdown: Path
    angular_csv: Path


def write_runup_group(f: h5py.File, s: RunupStudy) -> None:
    """Add /runup to an open result file."""
    from crankfe.core.dynamics.quantities import FRAMES, UNITS

    g = f.create_group("runup")
    j, rpm, v = s.peak()
    g.attrs.update(load_case=s.load_case, excitation=s.excitation, quantity=s.quantity,
                   journals=h5_strings(s.journals), components=h5_strings(("y", "z", "radial")),
                   peak_journal=j, peak_rpm=rpm, peak_rms=v)  # fmt: skip
    put(g, "rpm", s.rpm, "rpm")
    put(g, "orders", s.orders, "1")
    for name, data in (("rms", s.rms), ("orders_rms", s.order_rms)):
        sub = g.create_group(name)
        for qi, q in enumerate(s.quantities):
            put(sub, q, data[qi], UNITS[q]).attrs["frame"] = FRAMES[q]
    c = g.create_group("campbell")
    put(c, "natural_frequencies", s.natural_frequencies, "Hz")
    put(c, "families", h5_strings(s.families), None)
    crit = s.critical
    put(c, "mode", np.array([x.mode for x in crit], dtype=int), "1")
    put(c, "frequency", np.array([x.frequency for x in crit], dtype=float), "Hz")
    put(c, "family", h5_strings(x.family for x in crit), None)
    put(c, "order", np.array([x.order for x in crit], dtype=float), "1")
    put(c, "rpm", np.array([x.rpm for x in crit], dtype=float), "rpm")
    if s.angular is not None:
        a = g.create_group("angular")
        a.attrs["channels"] = h5_strings(s.angular.channels)
        put(a, "rms", np.degrees(s.angular.rms), "deg")
        put(a, "order_amplitude", np.degrees(s.angular.order_amplitude), "deg")
    if s.whirl is not None:
        _write_whirl(g.create_group("whirl"), s)


def _write_whirl(w: h5py.Group, s: RunupStudy) -> None:
    """/runup/whirl: the speed-dependent modes and their crossings."""
    c = s.whirl
    assert c is not None
    put(w, "rpm", c.rpm, "rpm")
    put(w, "frequencies", c.frequencies, "Hz")
    put(w, "whirl", c.whirl.astype(int), "1")
    put(w, "polar_inertia", np.array([c.covered, c.total]), "kg m^2")
    k = w.create_group("critical")
    crit = s.whirl_critical
    put(k, "mode", np.array([x.mode for x in crit], dtype=int), "1")
    put(k, "frequency", np.array([x.frequency for x in crit], dtype=float), "Hz")
    put(k, "whirl", h5_strings(x.family for x in crit), None)
    put(k, "order", np.array([x.order for x in crit], dtype=float), "1")
    put(k, "rpm", np.array([x.rpm for x in crit], dtype=float), "rpm")


def angular_csv(s: RunupStudy) -> str:
    """rpm, channel, rms_deg, amplitude_deg_order_<k> … (full precision; the header only
    for a file written before the angular vibration existed)."""
    a = s.angular
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["rpm", "channel", "rms_deg", *(f"amplitude_deg_order_{k:g}" for k in s.orders)])
    if a is None:
        return buf.getvalue()
    rms, amp = np.degrees(a.rms), np.degrees(a.order_amplitude)
    for ci, ch in enumerate(a.channels):
        for ri, n in enumerate(s.rpm):
            w.writerow([repr(float(n)), ch, repr(float(rms[ri, ci])),
                        *map(repr, amp[ri, :, ci].tolist())])  # fmt: skip
    return buf.getvalue()


def _angular_lines(s: RunupStudy) -> list[str]:
    """The Markdown rows of the angular vibration: each channel's peak overall RMS and
    its largest order amplitude [deg], with their speeds."""
    a = s.angular
    if a is None:
        return []
    rms, amp = np.degrees(a.rms), np.degrees(a.order_amplitude)
    lines = ["", "Angular vibration about the crank axis (pulley = nose, flywheel = flange, "
             "twist = pulley − flywheel):", "",
             "| channel | peak RMS [deg] | at rpm | largest order amplitude [deg] | order | "
             "at rpm |", "|---|---:|---:|---:|---:|---:|"]  # fmt: skip
    for ci, ch in enumerate(a.channels):
        r = int(np.argmax(rms[:, ci]))
        ro, o = np.unravel_index(int(np.argmax(amp[:, :, ci])), amp.shape[:2])
        lines.append(f"| {ch} | {rms[r, ci]:.4g} | {s.rpm[r]:g} | {amp[ro, o, ci]:.4g} | "
                     f"{s.orders[o]:g} | {s.rpm[ro]:g} |")  # fmt: skip
    return lines


def runup_csv(s: RunupStudy) -> str:
    """rpm, journal, quantity, unit, rms_y, rms_z, rms_radial, frame (full precision)."""
    from crankfe.core.dynamics.quantities import FRAMES, UNITS

    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["rpm", "journal", "quantity", "unit", "rms_y", "rms_z", "rms_radial", "frame"])
    for qi, q in enumerate(s.quantities):
        for ri, n in enumerate(s.rpm):
            for ji, j in enumerate(s.journals):
                w.writerow([repr(float(n)), j, q, UNITS[q], *map(repr, s.rms[qi, ri, ji].tolist()),
                            FRAMES[q]])  # fmt: skip
    return buf.getvalue()


def critical_csv(s: RunupStudy) -> str:
    """mode, frequency_Hz, family, order, rpm of every crossing in the speed range."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["mode", "frequency_Hz", "family", "order", "rpm"])
    for c in s.critical:
        w.writerow([c.mode, repr(c.frequency), c.family, repr(c.order), repr(c.rpm)])
    return buf.getvalue()


def runup_markdown(title: str, s: RunupStudy) -> str:
    """Peak RMS per journal (ranking quantity) and the critical speeds."""
    from crankfe.core.dynamics.quantities import FRAMES, UNITS

    from .tables import number_format

    q = s.quantity
    t = s.table()
    lines = [f"# {title}: run-up {s.rpm[0]:g}–{s.rpm[-1]:g} rpm, {s.load_case}", "",
             f"Excitation: {s.excitation}.  Frame: {FRAMES[q]}.", "",
             f"| journal | peak RMS {q} [{UNITS[q]}] | at rpm |", "|---|---:|---:|"]  # fmt: skip
    fmt = number_format(t.max(axis=0))
    for ji, j in enumerate(s.journals):
        r = int(np.argmax(t[:, ji]))
        lines.append(f"| {j} | {fmt(t[r, ji])} | {s.rpm[r]:g} |")
    lines += ["", "Critical speeds (engine order k meets mode f_n at 60 f_n / k):", "",
              "| rpm | order | mode | f_n [Hz] | family |",
              "|---:|---:|---:|---:|---|"]  # fmt: skip
    lines += [f"| {c.rpm:.0f} | {c.order:g} | {c.mode} | {c.frequency:.1f} | {c.family} |"
              for c in s.critical]  # fmt: skip
    return "\n".join(lines + _angular_lines(s)) + "\n"


def write_runup_outputs(
    out_dir: str | Path, case: Case, model: FEModel, modal: ModalResult, s: RunupStudy
) -> RunupFiles:
    """Write the five files atomically (all or none)."""
    out = Path(out_dir)
    stem = f"{case.name}_runup"
    files = RunupFiles(out / f"{stem}.h5", out / f"{stem}_rms.csv",
                       out / f"{case.name}_critical_speeds.csv", out / f"{stem}.md",
                       out / f"{stem}_angular.csv")  # fmt: skip
    with staged([files.h5, files.csv, files.critical_csv, files.markdown,
                 files.angular_csv]) as tmp:  # fmt: skip
        write_h5_file(tmp[0], case, model, modal, "runup")
        with h5py.File(tmp[0], "a") as f:
            f.attrs["analysis"] = "run-up, " + ("free-free" if case.free else "installed")
            write_runup_group(f, s)
        tmp[1].write_text(runup_csv(s), encoding="utf-8")
        tmp[2].write_text(critical_csv(s), encoding="utf-8")
        tmp[3].write_text(runup_markdown(case.title or case.name, s), encoding="utf-8")
        tmp[4].write_text(angular_csv(s), encoding="utf-8")
    return files


def read_runup(path: str | Path) -> RunupStudy:
    """The /runup group of a run-up result file as the study that was written."""
    from crankfe.core.dynamics.campbell import CriticalSpeed
    from crankfe.core.dynamics.records import RunupStudy

    with h5py.File(path, "r") as f:
        g = f["runup"]
        quantities = tuple(g["rms"])
        c = g["campbell"]
        crit = tuple(
            CriticalSpeed(int(m), float(fr), _text(fa), float(o), float(r))
            for m, fr, fa, o, r in zip(
                c["mode"][()], c["frequency"][()], c["family"][()], c["order"][()], c["rpm"][()]
            )
        )
        return RunupStudy(
            load_case=_text(g.attrs["load_case"]),
            excitation=_text(g.attrs["excitation"]),
            quantity=_text(g.attrs["quantity"]),
            rpm=g["rpm"][()],
            orders=g["orders"][()],
            journals=tuple(_text(j) for j in g.attrs["journals"]),
            quantities=quantities,
            rms=np.stack([g["rms"][q][()] for q in quantities]),
            order_rms=np.stack([g["orders_rms"][q][()] for q in quantities]),
            natural_frequencies=c["natural_frequencies"][()],
            families=tuple(_text(x) for x in c["families"][()]),
            critical=crit,
            angular=_read_angular(g),
            whirl=_read_whirl(g),
            whirl_critical=_read_whirl_critical(g),
        )


def _read_whirl(g: h5py.Group) -> WhirlCampbell | None:
    """/runup/whirl back (None without ``gyroscopic``)."""
    from crankfe.core.dynamics.gyroscopic import WhirlCampbell

    if "whirl" not in g:
        return None
    w = g["whirl"]
    covered, total = (float(v) for v in w["polar_inertia"][()])
    return WhirlCampbell(w["rpm"][()], w["frequencies"][()], w["whirl"][()], covered, total)


def _read_whirl_critical(g: h5py.Group) -> tuple[CriticalSpeed, ...]:
    from crankfe.core.dynamics.campbell import CriticalSpeed

    if "whirl" not in g:
        return ()
    k = g["whirl/critical"]
    return tuple(CriticalSpeed(int(m), float(fr), _text(wh), float(o), float(r)) for m, fr, wh, o, r
                 in zip(k["mode"][()], k["frequency"][()], k["whirl"][()], k["order"][()],
                        k["rpm"][()]))  # fmt: skip


def _read_angular(g: h5py.Group) -> AngularVibration | None:
    """/runup/angular back in rad (None in a file written before it existed)."""
    from crankfe.core.dynamics.records import AngularVibration

    if "angular" not in g:
        return None
    a = g["angular"]
    channels = tuple(_text(c) for c in a.attrs["channels"])
    return AngularVibration(channels, np.radians(a["rms"][()]),
                            np.radians(a["order_amplitude"][()]))  # fmt: skip


def _text(v: object) -> str:
    return v.decode() if isinstance(v, bytes) else str(v)
