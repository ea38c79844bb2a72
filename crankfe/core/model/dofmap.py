"""Where each node's degrees of freedom are in the global vector (the DOF map).

A displacement node carries 6 DOF (ux, uy, uz, θx, θy, θz); a generalised node carries the
amplitudes of a part's own shapes — a web's Craig–Bampton modes, a deformable section's
fields — as many as the part has (:mod:`crankfe.core.model.placement`).  Node n's DOF are
``start[n] … start[n] + size[n] − 1``; every global index goes through this map (as
scikit-fem's elements declare their DOFs and its assembly only reads that map).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["DOF_PER_NODE", "DofMap"]

DOF_PER_NODE = 6


@dataclass(frozen=True)
class DofMap:
    """sizes (n_nodes,): the DOF of each node (6 for a displacement node); generalised:
    whether each node holds amplitudes rather than displacements."""

    sizes: np.ndarray
    generalised: np.ndarray
    start: np.ndarray = field(init=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "start", np.concatenate([[0], np.cumsum(self.sizes)]))

    @classmethod
    def of(cls, n_nodes: int, generalised: dict[int, int]) -> DofMap:
        """n_nodes nodes, 6 DOF each but for the generalised ones ({node: size})."""
        sizes = np.full(n_nodes, DOF_PER_NODE, dtype=np.int64)
        flags = np.zeros(n_nodes, dtype=bool)
        for node, size in generalised.items():
            sizes[node], flags[node] = size, True
        return cls(sizes, flags)

    @property
    def n_dof(self) -> int:
        return int(self.start[-1])

    def dof(self, node: int, k: int) -> int:
        """Global index of DOF k (0 … size − 1) of ``node``."""
        if not 0 <= k < self.sizes[node]:
            raise IndexError(f"node {node} has {self.sizes[node]} DOF, not a DOF {k}")
        return int(self.start[node] + k)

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
