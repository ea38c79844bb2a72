"""A study of one case: the model built once, its matrices assembled once, its modes
solved once and shared by every analysis (as ROSS's ``rotor.run_modal()`` feels).

>>> study = crankfe.Study.from_file("cases/i4_reference.yaml")
>>> study.modal().frequencies[0]          # Hz

Bad input raises :class:`crankfe.CaseError` (one line, ``file:line: key: what``);
an analysis that ran but cannot be trusted raises :class:`crankfe.AnalysisError`.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import replace
from functools import cached_property
from pathlib import Path
from typing import TYPE_CHECKING, TypeVar

import numpy as np

if TYPE_CHECKING:
    from collections.abc import Callable

    from crankfe.api.check import CaseSummary
    from crankfe.api.results import (
        CorrelationResults,
        FiringResults,
        FRFResults,
        ModalResults,
        Result,
        RunResults,
        RunupResults,
        UpdateResults,
    )
    from crankfe.core.dynamics.modal import ModalResult, ModalSettings
    from crankfe.core.model.assembly import SystemMatrices
    from crankfe.core.model.model import FEModel
    from crankfe.io.case import Case

__all__ = ["Study", "load_case", "use_cache"]

R = TypeVar("R", bound="Result")


def load_case(path: str | Path) -> Case:
    """The case file ``path``, checked (:class:`crankfe.CaseError` on bad input)."""
    from crankfe.io.case import load_case as _load

    return _load(Path(path))


def use_cache(cache: bool | str | Path = True) -> None:
    """Keep condensed parts between runs: True the user cache directory (as the command
    line: ``CRANKFE_CACHE_DIR``, ``CRANKFE_NO_CACHE``), a directory, or False (none)."""
    from crankfe.io.webcache import setup_cache

    if cache is False:
        setup_cache(no_cache=True)
    elif cache is True:
        setup_cache()
    else:
        setup_cache(Path(cache))


def covers(have: ModalResult, settings: ModalSettings, asked: ModalSettings) -> bool:
    """Whether modes solved with ``settings`` hold every mode ``asked`` selects: the
    lowest ``n`` (``n_modes``) or all below ``f_max``.  Solved modes are the lowest ones
    and complete up to ``settings.f_max``, or up to their last one when the count was cut
    or no f_max was given."""
    if asked.rigid_tol != settings.rigid_tol:
        return False
    f = np.asarray(have.frequencies)
    cut = settings.f_max is None or (settings.n_modes is not None and f.size >= settings.n_modes)
    complete_below = (float(f[-1]) if f.size else 0.0) if cut else float(settings.f_max or 0.0)
    picked = _pick(f, asked)
    if asked.n_modes is not None and picked.size == asked.n_modes:
        return True
    return asked.f_max is not None and asked.f_max <= complete_below


def _pick(f: np.ndarray, asked: ModalSettings) -> np.ndarray:
    """Indices of the modes ``asked`` selects among ascending frequencies ``f``."""
    idx = np.arange(f.size)
    if asked.f_max is not None:
        idx = idx[f < asked.f_max]
    return idx if asked.n_modes is None else idx[: asked.n_modes]


class Study:
    """One case and what is computed on it, each piece once.

    ``model``, ``matrices`` and the solved mode sets are kept: :meth:`modes` serves a
    request from a solved set that holds it (:func:`covers`), so ``run`` solves the
    eigenproblem once for its modal table, FRFs and firing response.  ``counts`` tells
    how often the model was assembled (``"assemble"``) and solved (``"modes"``).
    ``cache``: as :func:`use_cache`; None leaves the process's cache as it is (the
    command line sets it up from its options).
    """

    def __init__(self, case: Case, *, cache: bool | str | Path | None = True) -> None:
        if cache is not None:
            use_cache(cache)
        self.case = case
        self.counts: Counter[str] = Counter()
        self._solved: list[tuple[ModalSettings, ModalResult]] = []

    @classmethod
    def from_file(cls, path: str | Path, *, cache: bool | str | Path | None = True) -> Study:
        """The study of the case file ``path``."""
        return cls(load_case(path), cache=cache)

    def __repr__(self) -> str:
        return f"Study({self.case.name!r}, built={'model' in self.__dict__})"

    @cached_property
    def model(self) -> FEModel:
        """The FE model, every 3D part condensed (through the cache)."""
        return self._build(condense=True)

    @cached_property
    def layout(self) -> FEModel:
        """The model's layout: every node, element and DOF, no part condensed."""
        return self._build(condense=False)

    def _build(self, *, condense: bool) -> FEModel:
        from crankfe.core.geometry.geometry import GeometryError
        from crankfe.core.model.build import build_model
        from crankfe.io.bounds import modes_problem

        c = self.case
        try:
            model = build_model(c.crankshaft, c.supports, c.mesh, c.points, condense=condense)
        except GeometryError as exc:
            raise c.locate(exc) from None
        too_many = modes_problem(c.modal.n_modes, model.n_dof, model.expected_rigid_modes)
        if too_many is not None:
            raise c.source.error(("analysis", "n_modes"), too_many)
        return model

    @cached_property
    def matrices(self) -> SystemMatrices:
        """K, M (and C) of the whole model, assembled once."""
        from crankfe.core.model.assembly import assemble

        self.counts["assemble"] += 1
        return assemble(self.model)

    def modes(self, settings: ModalSettings | None = None) -> ModalResult:
        """The elastic modes ``settings`` asks for (default: the case's ``analysis``),
        from a solved set when one holds them, else solved now."""
        asked = settings or self.case.modal
        for have_settings, have in self._solved:
            if covers(have, have_settings, asked):
                return self._subset(have, _pick(np.asarray(have.frequencies), asked))
        result = self._solve(asked)
        self._solved.append((asked, result))
        return result

    def _solve(self, settings: ModalSettings) -> ModalResult:
        from crankfe.api.analyses import solve

        self.counts["modes"] += 1
        return solve(self.model, self.matrices, settings, self.case.free)

    def _subset(self, have: ModalResult, idx: np.ndarray) -> ModalResult:
        """Modes ``idx`` of ``have``; the orthogonality error is that of the subset."""
        if idx.size == np.asarray(have.frequencies).size:
            return have
        shapes = np.asarray(have.shapes)[:, idx]
        gram = shapes.T @ (self.matrices.M @ shapes)
        ortho = float(np.max(np.abs(gram - np.eye(idx.size)), initial=0.0))
        return replace(
            have,
            frequencies=np.asarray(have.frequencies)[idx],
            shapes=shapes,
            families=tuple(have.families[i] for i in idx),
            energy_fractions=np.asarray(have.energy_fractions)[idx],
            effective_mass=np.asarray(have.effective_mass)[idx],
            orthogonality_error=ortho,
        )

    def check(self) -> CaseSummary:
        """What ``crankfe check`` prints, from the layout and the geometry (nothing
        condensed or solved): counts, exact mass properties, webs, unbalance."""
        from crankfe.api.check import summarize

        return summarize(self)

    def _judged(self, result: R) -> R:
        """``result`` with the case's requirements judged on it (none: as it is, and
        the requirements' code is not even imported)."""
        if not self.case.requirements:
            return result
        from crankfe.api.requirements import judged

        return judged(result, self.case.requirements)

    # the analyses (crankfe.api.analyses), each returning a result object

    def modal(self) -> ModalResults:
        """Modal analysis: the modes of the case's ``analysis`` section."""
        from crankfe.api import analyses

        return self._judged(analyses.modal(self))

    def frf(self, method: str | None = None) -> FRFResults:
        """FRFs from the case's excitation to every measurement point (``method``:
        modal, direct or auto; default the case's ``frf.method``)."""
        from crankfe.api import analyses

        return self._judged(analyses.frf(self, method))

    def firing(self) -> FiringResults:
        """The firing load cases: response and RMS at every main journal (paper §5.3)."""
        from crankfe.api import analyses

        return self._judged(analyses.firing(self))

    def run(self) -> RunResults:
        """Modal, FRF and firing on one assembly and one eigensolution."""
        from crankfe.api import analyses

        return self._judged(analyses.run(self))

    def runup(self) -> RunupResults:
        """The run-up over ``load_cases.runup``: RMS against speed, Campbell, criticals."""
        from crankfe.api import analyses

        return self._judged(analyses.runup(self))

    def correlate(self, test: str | Path) -> CorrelationResults:
        """Correlation with the test data file ``test`` (YAML, CSV, UFF; paper Table 1)."""
        from crankfe.api import testing

        return testing.correlate(self, Path(test))

    def update(
        self,
        test: str | Path,
        params: list[str],
        max_evals: int = 12,
        log: Callable[[str], None] | None = None,
    ) -> UpdateResults:
        """Update the case keys ``params`` (``key[=lo:hi]``) to the test frequencies."""
        from crankfe.api import testing

        return testing.update(self, Path(test), params, max_evals, log)
