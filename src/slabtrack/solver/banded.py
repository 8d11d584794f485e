"""Banded storage, Cholesky factor and triangular solves of the track matrices.

The effective track matrix ``K + a1 M + a2 C`` is symmetric positive definite
and banded; it is factorised once by LAPACK (``scipy.linalg.cholesky_banded``)
and every step reuses the factor through the compiled substitutions below.

Row storage used throughout: ``rows[i, k] = A[i, i - k]`` for ``k = 0..bw``
(the lower band, one matrix row per array row, contiguous in memory).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg
import scipy.sparse as sp
from numba import njit


def bandwidth(matrix: sp.spmatrix) -> int:
    """Lower bandwidth ``max(i - j)`` over the non-zeros of ``matrix``."""
    coo = matrix.tocoo()
    return int(np.max(coo.row - coo.col)) if coo.nnz else 0


def to_rows(matrix: sp.spmatrix, bw: int) -> np.ndarray:
    """Lower band of a symmetric sparse matrix in row storage, shape (n, bw + 1)."""
    coo = matrix.tocoo()
    keep = (coo.row - coo.col >= 0) & (coo.row - coo.col <= bw)
    rows = np.zeros((matrix.shape[0], bw + 1))
    np.add.at(rows, (coo.row[keep], coo.row[keep] - coo.col[keep]), coo.data[keep])
    return rows


def cholesky_rows(matrix: sp.spmatrix, bw: int) -> np.ndarray:
    """Cholesky factor L (A = L L^T) of a banded SPD matrix, in row storage.

    Raises
    ------
    numpy.linalg.LinAlgError
        When the matrix is not positive definite.
    """
    rows = to_rows(matrix, bw)
    n = rows.shape[0]
    lower = np.zeros((bw + 1, n))  # LAPACK lower form: lower[k, j] = A[j + k, j]
    for k in range(bw + 1):
        lower[k, : n - k] = rows[k:, k]
    factor = scipy.linalg.cholesky_banded(lower, lower=True, check_finite=True)
    out = np.zeros_like(rows)
    for k in range(bw + 1):
        out[k:, k] = factor[k, : n - k]
    return out


@njit(cache=True)
def forward_substitution(factor: np.ndarray, b: np.ndarray, y: np.ndarray, start: int) -> None:
    """Solve ``L y = b`` in place for rows ``start..n-1``, with ``b[i] = 0`` for ``i < start``.

    ``y`` may alias ``b``.  Entries of ``y`` before ``start`` are left untouched
    and must be zero in the caller's view.
    """
    n, width = factor.shape
    for i in range(start, n):
        s = b[i]
        kmax = min(width - 1, i - start)
        for k in range(1, kmax + 1):
            s -= factor[i, k] * y[i - k]
        y[i] = s / factor[i, 0]


@njit(cache=True)
def back_substitution(factor: np.ndarray, y: np.ndarray, x: np.ndarray) -> None:
    """Solve ``L^T x = y`` in place (``x`` may alias ``y``)."""
    n, width = factor.shape
    for i in range(n - 1, -1, -1):
        s = y[i]
        kmax = min(width - 1, n - 1 - i)
        for k in range(1, kmax + 1):
            s -= factor[i + k, k] * x[i + k]
        x[i] = s / factor[i, 0]


@njit(cache=True)
def symmetric_band_matvec2(
    a_rows: np.ndarray, x: np.ndarray, b_rows: np.ndarray, y: np.ndarray, out: np.ndarray
) -> None:
    """``out[:n] = A x + B y`` for symmetric banded A, B of equal width in row storage."""
    n, width = a_rows.shape
    for i in range(n):
        out[i] = a_rows[i, 0] * x[i] + b_rows[i, 0] * y[i]
    for i in range(n):
        kmax = min(width - 1, i)
        s = 0.0
        xi = x[i]
        yi = y[i]
        for k in range(1, kmax + 1):
            a = a_rows[i, k]
            b = b_rows[i, k]
            s += a * x[i - k] + b * y[i - k]
            out[i - k] += a * xi + b * yi
        out[i] += s
