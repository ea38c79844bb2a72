"""Where each node's degrees of freedom are in the global vector (the DOF map).

A displacement node carries 6 DOF (ux, uy, uz, θx, θy, θz); a generalised node carries the
amplitudes of a part's own shapes — a web's Craig–Bampton modes, a deformable section's
fields — as many as the part has (:mod:`crankfe.core.model.placement`).  Node n's DOF are
``start[n] … start[n] + size[n] − 1``; every global index goes through this map (as
scikit-fem's elements declare their DOFs and its assembly only reads that map).

A DOF is named by a value — :class:`DofRef` (node, component) or :class:`PointDof`
(named point, direction) — and only this map turns it into a global index
(:meth:`DofMap.index`) or a global index back into a reference or a label
(:meth:`DofMap.ref`, :meth:`DofMap.label`: "J2:uy", "node 12:uz", "block:ux",
"web3 mode 2").
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field

import numpy as np

__all__ = ["COMPONENTS", "DOF_PER_NODE", "DofMap", "DofRef", "PointDof"]

DOF_PER_NODE = 6
COMPONENTS = ("ux", "uy", "uz", "rx", "ry", "rz")  # a displacement node's DOF, in order


@dataclass(frozen=True)
class DofRef:
    """DOF ``component`` of ``node``: 0 … 5 for ux … rz of a displacement node, the
    amplitude's index (0-based) on a generalised node."""

    node: int
    component: int


@dataclass(frozen=True)
class PointDof:
    """Direction ``component`` (ux … rz; "x", "y", "z" mean ux, uy, uz) of the named
    point ``point``.  ``str()`` is its label, "J2:uy"; :meth:`parse` reads one back."""

    point: str
    component: str

    def __post_init__(self) -> None:
        c = self.component if self.component in COMPONENTS else f"u{self.component}"
        if c not in COMPONENTS:
            raise KeyError(
                f"unknown direction {self.component!r}; use one of {', '.join(COMPONENTS)}"
            )
        object.__setattr__(self, "component", c)

    @classmethod
    def parse(cls, label: str) -> PointDof:
        """The reference of a label "point:dir" (from a file: test data, a result)."""
        point, sep, direction = label.rpartition(":")
        if not sep:
            raise KeyError(f"{label!r} is not a 'point:direction' label")
        return cls(point, direction)

    def __str__(self) -> str:
        return f"{self.point}:{self.component}"


@dataclass(frozen=True)
class DofMap:
    """sizes (n_nodes,): the DOF of each node (6 for a displacement node); generalised:
    whether each node holds amplitudes rather than displacements; names (n_nodes,): what
    a label calls each node (empty: "node n"); points: (name, node) of the named points."""

    sizes: np.ndarray
    generalised: np.ndarray
    names: tuple[str, ...] = ()
    points: tuple[tuple[str, int], ...] = ()
    start: np.ndarray = field(init=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "start", np.concatenate([[0], np.cumsum(self.sizes)]))

    @classmethod
    def of(
        cls,
        n_nodes: int,
        generalised: dict[int, int],
        names: tuple[str, ...] = (),
        points: tuple[tuple[str, int], ...] = (),
    ) -> DofMap:
        """n_nodes nodes, 6 DOF each but for the generalised ones ({node: size})."""
        sizes = np.full(n_nodes, DOF_PER_NODE, dtype=np.int64)
        flags = np.zeros(n_nodes, dtype=bool)
        for node, size in generalised.items():
            sizes[node], flags[node] = size, True
        return cls(sizes, flags, names, points)

    @property
    def n_dof(self) -> int:
        return int(self.start[-1])

    def dof(self, node: int, k: int) -> int:
        """Global index of DOF k (0 … size − 1) of ``node``."""
        if not 0 <= k < self.sizes[node]:
            raise IndexError(f"node {node} has {self.sizes[node]} DOF, not a DOF {k}")
        return int(self.start[node] + k)

    def node_of(self, point: str) -> int:
        """The node of the named point ``point`` (KeyError if there is none)."""
        for name, node in self.points:
            if name == point:
                return node
        raise KeyError(point)

    def index(self, ref: DofRef | PointDof) -> int:
        """Global index of a reference (a named point's direction: its node's DOF)."""
        if isinstance(ref, DofRef):
            return self.dof(ref.node, ref.component)
        node = self.node_of(ref.point)
        if self.generalised[node]:
            raise KeyError(f"{ref.point!r} is a generalised node, it has no {ref.component}")
        return self.dof(node, COMPONENTS.index(ref.component))

    def indices(self, refs: Iterable[DofRef | PointDof]) -> np.ndarray:
        """Global indices of ``refs``, in order."""
        return np.array([self.index(r) for r in refs], dtype=np.int64)

    def ref(self, dof: int) -> DofRef:
        """The (node, component) of global DOF ``dof``: the inverse of :meth:`index`."""
        if not 0 <= dof < self.n_dof:
            raise IndexError(f"DOF {dof} not in 0 … {self.n_dof - 1}")
        node = int(np.searchsorted(self.start, dof, side="right")) - 1
        return DofRef(node, int(dof - self.start[node]))

    def node_name(self, node: int) -> str:
        """What labels call ``node``: its first named point or part, else "node n"."""
        return self.names[node] if self.names else f"node {node}"

    def label(self, dof: int) -> str:
        """The label of global DOF ``dof``: "J2:uy", "node 12:uz", "block:ux" for a
        displacement; "web3 mode 2" (1-based) for an amplitude of a generalised node."""
        r = self.ref(dof)
        name = self.node_name(r.node)
        if self.generalised[r.node]:
            return f"{name} {r.component + 1}"
        return f"{name}:{COMPONENTS[r.component]}"

    def labels(self, dofs: Iterable[int]) -> tuple[str, ...]:
        """:meth:`label` of every DOF of ``dofs``."""
        return tuple(self.label(int(d)) for d in dofs)

    def kinds(self) -> tuple[str, ...]:
        """(n_nodes,) "displacement" or "generalised" for every node."""
        return tuple("generalised" if g else "displacement" for g in self.generalised)

    def dofs(self, nodes: np.ndarray | list[int] | tuple[int, ...]) -> np.ndarray:
        """The DOF of ``nodes``, node after node, in order."""
        nodes = np.asarray(nodes, dtype=np.int64).ravel()
        if nodes.size == 0:
            return nodes
        return np.concatenate([np.arange(self.start[n], self.start[n + 1]) for n in nodes])

    def node_dofs(self, nodes: np.ndarray) -> np.ndarray:
        """(n_el, k·6) DOF of elements on displacement nodes only (beams, masses)."""
        nodes = np.asarray(nodes, dtype=np.int64)
        if np.any(self.generalised[nodes]):
            raise ValueError("node_dofs: a generalised node in an element of displacement nodes")
        d = self.start[nodes][..., None] + np.arange(DOF_PER_NODE)
        return d.reshape(nodes.shape[0], -1)

    def component(self) -> np.ndarray:
        """(n_dof,) 0 … 5 for the ux … θz of a displacement node, −1 for an amplitude."""
        out = np.full(self.n_dof, -1, dtype=np.int64)
        phys = np.flatnonzero(~self.generalised)
        out[(self.start[phys][:, None] + np.arange(DOF_PER_NODE)).ravel()] = np.tile(
            np.arange(DOF_PER_NODE), phys.size
        )
        return out

    def physical(self) -> np.ndarray:
        """(n_dof,) True for displacements and rotations, False for amplitudes."""
        return self.component() >= 0

    def node_mask(self, nodes: list[int] | np.ndarray) -> np.ndarray:
        """(n_dof,) True on every DOF of ``nodes``."""
        mask = np.zeros(self.n_dof, dtype=bool)
        mask[self.dofs(nodes)] = True
        return mask
