"""Sparse operators applied to blocks of vectors without forming them: a variant's coupled
mass matrix (:func:`crankfe.core.reduction.twolevel.couple`) as the sum of the reduced
core's M̂ (its free block a view, :class:`TrailingBlock`) and the changing bricks' part
(:class:`SparseSum`)."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import scipy.sparse as sp

__all__ = ["SparseSum", "TrailingBlock"]


@dataclass(frozen=True)
class TrailingBlock:
    """A[m:, m:] of a square CSR matrix A as the leading block of an (n, n) matrix,
    applied as A's rows from m on (views of A's arrays) times [0; X]: the m leading
    columns meet zeros, so each product is bit-identical to one with a copied block."""

    A: sp.csr_matrix
    m: int
    n: int

    @property
    def shape(self) -> tuple[int, int]:
        return self.n, self.n

    @cached_property
    def rows(self) -> sp.csr_matrix:
        """A's rows from m on, every column (its data and indices are views of A's)."""
        A, m = self.A, self.m
        a = A.indptr[m]
        parts = (A.data[a:], A.indices[a:], A.indptr[m:] - a)
        return sp.csr_matrix(parts, shape=(A.shape[0] - m, A.shape[1]))

    def __matmul__(self, X: np.ndarray) -> np.ndarray:
        n_rows, n_cols = self.rows.shape
        padded = np.zeros((n_cols, *X.shape[1:]))
        padded[self.m :] = X[: n_cols - self.m]
        out = np.zeros((self.n, *X.shape[1:]))
        out[:n_rows] = self.rows @ padded
        return out

    def toarray(self) -> np.ndarray:
        out = np.zeros((self.n, self.n))
        k = self.A.shape[0] - self.m
        out[:k, :k] = self.A[self.m :, self.m :].toarray()
        return out


@dataclass(frozen=True)
class SparseSum:
    """A₁ + A₂ + … of sparse matrices of one shape, applied to blocks of vectors without
    forming the sum: a variant's coupled M is the core's M̂, the same in every variant
    (referenced, not copied: ~10 MB a fan half), plus its changing bricks'."""

    parts: tuple[sp.csr_matrix | TrailingBlock, ...]

    @property
    def shape(self) -> tuple[int, int]:
        rows, cols = self.parts[0].shape
        return rows, cols

    def __matmul__(self, X: np.ndarray) -> np.ndarray:
        out = np.asarray(self.parts[0] @ X)
        for A in self.parts[1:]:
            out += A @ X
        return out

    def toarray(self) -> np.ndarray:
        return np.sum([A.toarray() for A in self.parts], axis=0)
