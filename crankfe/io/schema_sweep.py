"""The ``requirements:`` section of a sweep file (issue 21): the case's items
(:mod:`crankfe.io.schema_requirements`), judged on every variant.

A variant's evaluation computes one load case (the sweep's ``load_case``), its modes,
its journal responses, its unbalance and its mass; what it judges is limited to those:

* ``rms``, ``bearing_force``: at the sweep's load case (``load_case`` absent or the
  sweep's), at ``journal`` (absent: every main journal, the worst reported);
* ``first_mode``: the variant's crank's first elastic mode (block modes left out);
* ``static_unbalance``, ``couple_unbalance``, ``mass``.

``campbell_margin`` (a variant's modes are solved only up to twice the load case's band,
so a margin against higher orders would be judged on missing modes) and ``runup_peak``
(a sweep runs no run-up) are bad input, as is another load case.
"""

from __future__ import annotations

from pydantic import Field

from crankfe.core.requirements import Requirement

from .schema_loads import SweepSpec
from .schema_requirements import RequirementSpec, requirements_from_spec
from .yamlsrc import Source

__all__ = ["JUDGED", "SweepFileSpec", "sweep_requirements"]

#: the requirement quantities a sweep judges on each variant
JUDGED = ("first_mode", "rms", "bearing_force", "static_unbalance", "couple_unbalance", "mass")


class SweepFileSpec(SweepSpec):
    """A sweep file: :class:`~crankfe.io.schema_loads.SweepSpec` and its requirements."""

    requirements: list[RequirementSpec] = Field(default_factory=list)


def sweep_requirements(
    spec: SweepFileSpec, src: Source, n_journals: int, load_cases: tuple[str, ...]
) -> tuple[Requirement, ...]:
    """The core requirements of a sweep file; one a sweep cannot judge, a duplicate
    name, an unknown journal or load case is a CaseError on its key."""
    reqs = requirements_from_spec(list(spec.requirements), src, n_journals, load_cases)
    for i, r in enumerate(reqs):
        if r.kind not in JUDGED:
            raise src.error(("requirements", i, "quantity"), f"{r.kind} is not judged by a "
                            f"sweep (it judges {', '.join(JUDGED)})")  # fmt: skip
        if r.load_case not in (None, spec.load_case):
            raise src.error(("requirements", i, "load_case"), f"a sweep computes only its "
                            f"load case {spec.load_case!r}, got {r.load_case!r}")  # fmt: skip
    return reqs
