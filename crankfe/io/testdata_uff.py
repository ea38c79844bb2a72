"""Universal File Format (UFF) test data via pyuff: datasets 164 (units), 15/2411
(nodes), 55 (mode shapes), 58 (FRFs).  Node coordinates (in the file's 164 length unit)
are mapped to crankfe's named points (nearest point within ``tol``); directions use UFF
codes 1…6 = +X, +Y, +Z, +θX, +θY, +θZ.  58 ordinate type 12/11/8 = acceleration/
velocity/displacement → accelerance, mobility, receptance, converted to SI from the
record's unit labels or exponents and dataset 164 (:mod:`crankfe.io.uff_units`).
Reference: SDRC/Siemens "Universal File Datasets Summary".
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from types import ModuleType
from typing import SupportsInt

import numpy as np

from crankfe.core.dynamics.testdata import MeasuredFRF, TestData
from crankfe.core.model.model import DOF_NAMES as DIRECTIONS

from .errors import CaseError
from .uff_units import frf_to_si, length_factor

__all__ = ["read_uff", "write_uff"]

_KIND = {12: "accelerance", 11: "mobility", 8: "receptance"}
_ORD = {v: k for k, v in _KIND.items()}
_SI_LABEL = {"accelerance": "m/s^2", "mobility": "m/s", "receptance": "m"}


def _pyuff() -> ModuleType:
    try:
        import pyuff
    except ImportError:  # pragma: no cover - depends on the installation
        raise CaseError(
            "(uff)", 0, "(file)", 'UFF needs pyuff: pip install "crankfe[uff]"'
        ) from None
    return pyuff


def _node_names(
    p: Path, sets: list[dict], points: dict[str, np.ndarray], tol: float
) -> dict[int, str]:
    nodes = [s for s in sets if s.get("type") in (15, 2411)]
    if not nodes:
        raise CaseError(
            str(p), 0, "(uff)", "no node coordinates (dataset 15 or 2411) to map the test DOF"
        )
    names, xyz = list(points), np.array(list(points.values())).reshape(-1, 3)
    f_len = length_factor(p, sets)
    out: dict[int, str] = {}
    for s in nodes:
        for n, *c in zip(s["node_nums"], s["x"], s["y"], s["z"], strict=True):
            c = [float(v) / f_len for v in c]
            d = np.linalg.norm(xyz - np.array(c), axis=1)
            k = int(np.argmin(d))
            if d[k] > tol:
                raise CaseError(
                    str(p),
                    0,
                    f"(uff) node {int(n)}",
                    f"at {np.round(c, 4).tolist()} m is {1e3 * d[k]:.1f} mm from the "
                    f"nearest crankfe point {names[k]} (tolerance {1e3 * tol:g} mm)",
                )
            out[int(n)] = names[k]
    return out


def read_uff(p: Path, points: dict[str, np.ndarray], tol: float) -> TestData:
    """Modes from dataset 55 (and/or FRFs from 58); nodes mapped to named points."""
    try:
        sets = _pyuff().UFF(str(p)).read_sets()
    except CaseError:
        raise
    except Exception as exc:  # pyuff raises many kinds on bad files
        raise CaseError(str(p), 0, "(uff)", f"not a readable universal file: {exc}") from None
    sets = [sets] if isinstance(sets, dict) else list(sets)
    names = _node_names(p, sets, points, tol)
    modes = [s for s in sets if s.get("type") == 55]
    frfs = [s for s in sets if s.get("type") == 58]
    if not modes and not frfs:
        raise CaseError(str(p), 0, "(uff)", "no mode shapes (dataset 55) or FRFs (dataset 58)")
    frf = _frfs(p, frfs, names, sets) if frfs else None
    if not modes:
        return TestData(p.name, np.array([]), (), np.array([]), (), None, frf)
    return _modes(p, modes, names, frf)


def _modes(p: Path, modes: list[dict], names: dict[int, str], frf: MeasuredFRF | None) -> TestData:
    modes = sorted(modes, key=lambda s: float(s["freq"]))
    dofs: list[str] = []
    for s in modes:
        for n in s["node_nums"]:
            dofs += [
                f"{_name(p, names, n)}:{d}" for d in DIRECTIONS[: int(s.get("n_data_per_node", 3))]
            ]
    dofs = list(dict.fromkeys(dofs))
    shapes = np.full((len(dofs), len(modes)), np.nan)
    for j, s in enumerate(modes):
        for i, n in enumerate(s["node_nums"]):
            for k in range(int(s.get("n_data_per_node", 3))):
                v = np.asarray(s[f"r{k + 1}"])[i]
                shapes[dofs.index(f"{_name(p, names, n)}:{DIRECTIONS[k]}"), j] = np.real(v)
    freqs = np.array([float(s["freq"]) for s in modes])
    damp = np.array([float(s.get("modal_damp_vis", np.nan) or np.nan) for s in modes])
    return TestData(p.name, freqs, (None,) * len(modes), damp, tuple(dofs), shapes, frf)


def _name(p: Path, names: dict[int, str], n: SupportsInt) -> str:
    if int(n) not in names:
        raise CaseError(str(p), 0, f"(uff) node {n}", "has no coordinates in dataset 15/2411")
    return names[int(n)]


def _frfs(p: Path, frfs: list[dict], names: dict[int, str], sets: list[dict]) -> MeasuredFRF:
    refs = {(int(s["ref_node"]), int(s["ref_dir"])) for s in frfs}
    if len(refs) != 1:
        raise CaseError(
            str(p), 0, "(uff)", f"FRFs from {len(refs)} inputs; give one input per file"
        )
    kinds = {_KIND.get(int(s.get("ordinate_spec_data_type", 12)), "?") for s in frfs}
    if len(kinds) != 1 or "?" in kinds:
        raise CaseError(str(p), 0, "(uff)", "FRFs must all be accelerance, mobility or receptance")
    f = np.asarray(frfs[0]["x"], dtype=float)
    if any(np.asarray(s["x"]).shape != f.shape or not np.allclose(s["x"], f) for s in frfs):
        raise CaseError(str(p), 0, "(uff)", "the FRFs do not share one frequency axis")
    kind = next(iter(kinds))
    H = np.column_stack([np.asarray(s["data"], dtype=complex) * frf_to_si(p, k, s, kind, sets)
                         for k, s in enumerate(frfs)])  # fmt: skip
    outs = tuple(
        f"{_name(p, names, s['rsp_node'])}:{DIRECTIONS[abs(int(s['rsp_dir'])) - 1]}" for s in frfs
    )
    ((rn, rd),) = refs
    return MeasuredFRF(f, H, outs, f"{_name(p, names, rn)}:{DIRECTIONS[abs(rd) - 1]}", kind)


def write_uff(
    path: str | Path,
    points: dict[str, np.ndarray],
    dofs: tuple[str, ...],
    frequencies: np.ndarray,
    shapes: np.ndarray | None = None,
    frf: MeasuredFRF | None = None,
) -> None:
    """2411 nodes (the named points numbered 1… in order), 55 real shapes, 58 FRFs."""
    pyuff = _pyuff()
    num = {name: k + 1 for k, name in enumerate(points)}
    xyz = np.array(list(points.values()), dtype=float).reshape(-1, 3)
    si = dict(units_code=1, units_description="SI", temp_mode=2, length=1.0, force=1.0,
              temp=1.0, temp_offset=273.15, return_full_dict=False)  # fmt: skip
    sets = [
        pyuff.prepare_164(**si),
        pyuff.prepare_2411(
            node_nums=np.arange(1, len(points) + 1),
            def_cs=np.zeros(len(points), dtype=int),
            disp_cs=np.zeros(len(points), dtype=int),
            color=np.ones(len(points), dtype=int),
            x=xyz[:, 0],
            y=xyz[:, 1],
            z=xyz[:, 2],
            return_full_dict=False,
        ),
    ]
    if shapes is not None:
        sets += _shape_sets(pyuff, num, dofs, frequencies, shapes)
    if frf is not None:
        sets += _frf_sets(pyuff, num, frf)
    from crankfe.core.runtime.atomic import staged

    with staged(Path(path)) as tmp:  # whole or absent, umask's mode (as every output)
        pyuff.UFF(str(tmp)).write_sets(sets, mode="add")


def _shape_sets(
    pyuff: ModuleType,
    num: dict[str, int],
    dofs: Sequence[str],
    frequencies: np.ndarray,
    shapes: np.ndarray,
) -> list[dict]:
    pts = list(dict.fromkeys(d.split(":")[0] for d in dofs))
    out = []
    for j, f in enumerate(frequencies):
        r = np.zeros((3, len(pts)))
        for i, d in enumerate(dofs):
            name, di = d.split(":")
            if di in DIRECTIONS[:3]:
                r[DIRECTIONS.index(di), pts.index(name)] = shapes[i, j]
        out.append(
            pyuff.prepare_55(
                id1="crankfe mode shape",
                id2=f"mode {j + 1}",
                id3="NONE",
                id4="NONE",
                id5="NONE",
                model_type=1,
                analysis_type=2,
                data_ch=2,
                spec_data_type=8,
                data_type=2,
                n_data_per_node=3,
                r1=r[0],
                r2=r[1],
                r3=r[2],
                load_case=1,
                mode_n=j + 1,
                freq=float(f),
                modal_m=1.0,
                modal_damp_vis=0.0,
                modal_damp_his=0.0,
                node_nums=np.array([num[n] for n in pts]),
                return_full_dict=False,
            )
        )
    return out


def _frf_sets(pyuff: ModuleType, num: dict[str, int], frf: MeasuredFRF) -> list[dict]:
    rn, rd = frf.input.split(":")
    out = []
    for k, lab in enumerate(frf.outputs):
        n, d = lab.split(":")
        out.append(
            pyuff.prepare_58(
                binary=0,
                id1=f"crankfe {frf.kind} {lab}/{frf.input}",
                id2="NONE",
                id3="NONE",
                id4="NONE",
                id5="NONE",
                func_type=4,
                rsp_node=num[n],
                rsp_dir=DIRECTIONS.index(d) + 1,
                ref_node=num[rn],
                ref_dir=DIRECTIONS.index(rd) + 1,
                ord_data_type=6,
                ordinate_spec_data_type=_ORD[frf.kind],
                abscissa_spec_data_type=18,
                orddenom_spec_data_type=13,
                ordinate_axis_units_lab=_SI_LABEL[frf.kind],
                orddenom_axis_units_lab="N",
                rsp_ent_name="crankfe",
                ref_ent_name="crankfe",
                data=np.asarray(frf.H[:, k], dtype=complex),
                x=np.asarray(frf.frequencies, dtype=float),
                abscissa_spacing=0,
                return_full_dict=False,
            )
        )
    return out
