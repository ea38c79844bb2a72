"""What a study needs of a case, and its one error type for bad input.

Studies never import :mod:`crankfe.io`: a case reaches them as any object with the
attributes of :class:`CaseInputs` (:class:`crankfe.io.case.Case` has them), and bad input
found while running is an :class:`InputError` carrying the key path, which the command
line turns into the case file's one-line ``file:line: key: what`` error.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Protocol

if TYPE_CHECKING:
    from crankfe.core.dynamics.frf import Damping
    from crankfe.core.dynamics.frf_settings import FRFSettings
    from crankfe.core.dynamics.loads import LoadSet
    from crankfe.core.dynamics.modal import ModalSettings
    from crankfe.core.geometry.geometry import Crankshaft
    from crankfe.core.model.supports import MeasurementPoint, MeshControl, Supports

__all__ = ["CaseInputs", "InputError"]


class CaseInputs(Protocol):
    """The parts of a case a study reads."""

    @property
    def crankshaft(self) -> Crankshaft: ...
    @property
    def supports(self) -> Supports: ...
    @property
    def mesh(self) -> MeshControl: ...
    @property
    def points(self) -> tuple[MeasurementPoint, ...] | None: ...
    @property
    def modal(self) -> ModalSettings: ...
    @property
    def damping(self) -> Damping: ...
    @property
    def frf(self) -> FRFSettings: ...
    @property
    def load_cases(self) -> LoadSet | None: ...
    @property
    def free(self) -> bool: ...


class InputError(ValueError):
    """Bad input: ``message`` about key ``path`` of the case file, or, when ``file`` is
    given, about key ``path[0]`` of that other file (test data) as a whole."""

    def __init__(self, path: tuple[str | int, ...], message: str, file: str | None = None):
        self.path = path
        self.message = message
        self.file = file
        super().__init__(message)
