"""Banded storage, Cholesky factor and triangular solves of the track matrices.

The effective track matrix ``K + a1 M + a2 C`` is symmetric positive definite
and banded; it is factorised once by LAPACK (``scipy.linalg.cholesky_banded``)
and the step loop reuses it through the grouped solves of :mod:`slabtrack.solver.grouped`.
The row substitutions here solve for a wheel's influence vector (a point load, which
decays within a few hundred rows) and serve the tests as the plain reference.

Row storage used throughout: ``rows[i, k] = A[i, i - k]`` for ``k = 0..bw``
(the lower band, one matrix row per array row, contiguous in memory).  The
Cholesky factor ``A = L L^T`` is kept as two unit-diagonal row arrays,
``factor[0][i, k] = L[i, i-k] / L[i, i]`` for the forward sweep and
``factor[1][i, k] = L[i+k, i] / L[i, i]`` for the backward one, each with
``1 / L[i, i]`` in column 0: every row of either substitution is then
``x_i = b_i / L_ii - sum_k f[i, k] x_(i -+ k)``, one fused multiply-add per row on
the chain from one row to the next instead of a multiply-add and a multiply.
Both halves of a band are ``full[i, bw + k] = A[i, i + k]`` for ``k = -bw..bw``.

The compiled loops may reassociate sums (``fastmath`` with ``reassoc`` and
``contract`` only: NaN and infinity keep their IEEE meaning, so divergence is
still detected).  Results are deterministic for a given build.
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


def full_band(matrix: sp.spmatrix, bw: int) -> np.ndarray:
    """Both halves of the band of a sparse matrix, shape (n, 2 bw + 1):
    ``full[i, bw + k] = A[i, i + k]`` (zero outside the matrix)."""
    coo = matrix.tocoo()
    keep = np.abs(coo.col - coo.row) <= bw
    full = np.zeros((matrix.shape[0], 2 * bw + 1))
    np.add.at(full, (coo.row[keep], bw + coo.col[keep] - coo.row[keep]), coo.data[keep])
    return full


def cholesky_lower_rows(matrix: sp.spmatrix, bw: int) -> np.ndarray:
    """Cholesky factor L (A = L L^T) of a banded SPD matrix by LAPACK
    (``scipy.linalg.cholesky_banded``), in row storage: ``[i, k] = L[i, i - k]``,
    shape (n, bw + 1).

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
    out = np.zeros((n, bw + 1))
    for k in range(bw + 1):
        out[k:, k] = factor[k, : n - k]
    return out


def substitution_rows(lower_rows: np.ndarray) -> np.ndarray:
    """The two unit-diagonal row arrays of the substitutions (see the module notes),
    shape (2, n, bw + 1), from the factor's rows :func:`cholesky_lower_rows`."""
    n, width = lower_rows.shape
    diag = lower_rows[:, 0]
    out = np.zeros((2, n, width))
    out[:, :, 0] = 1.0 / diag
    for k in range(1, width):
        out[0, k:, k] = lower_rows[k:, k] / diag[k:]  # L[i, i-k] / L[i, i]
        out[1, : n - k, k] = lower_rows[k:, k] / diag[: n - k]  # L[i+k, i] / L[i, i]
    return out


def cholesky_rows(matrix: sp.spmatrix, bw: int) -> np.ndarray:
    """Cholesky factor L (A = L L^T) of a banded SPD matrix as the two unit-diagonal
    row arrays of the substitutions, shape (2, n, bw + 1) (see the module notes).

    Raises
    ------
    numpy.linalg.LinAlgError
        When the matrix is not positive definite.
    """
    return substitution_rows(cholesky_lower_rows(matrix, bw))


_FAST = {"reassoc", "contract"}

UNDERFLOW = 1e-200
"""Magnitude below which the step loop sets a track quantity to exactly zero.

Far from the loads the response decays exponentially along the track; on a long
track it would pass through subnormal numbers, which cost about a hundred normal
operations each on x86.  Measured: a 2000 m track ran 3.5 times slower per DOF
than an 800 m one until these entries were flushed.  1e-200 (in SI units) is
far below anything physical and far enough above the subnormal range (2.2e-308)
that no product of the flushed values with matrix entries reaches it."""


@njit(cache=True, fastmath=_FAST)
def forward_substitution(factor: np.ndarray, b: np.ndarray, y: np.ndarray, start: int) -> None:
    """Solve ``L y = b`` in place for rows ``start..n-1``, with ``b[i] = 0`` for ``i < start``.

    ``y`` may alias ``b``.  Entries of ``y`` before ``start`` are left untouched
    and must be zero in the caller's view.  In the interior the terms that do not
    depend on ``y[i-1]`` are summed first, which leaves one multiply-add on the
    chain from one row to the next.
    """
    low = factor[0]
    n, width = low.shape
    w1 = width - 1
    for i in range(start, min(n, start + w1)):
        s = b[i] * low[i, 0]
        for k in range(1, i - start + 1):
            s -= low[i, k] * y[i - k]
        y[i] = s
    for i in range(start + w1, n):
        acc = 0.0
        for k in range(2, width):
            acc += low[i, k] * y[i - k]
        y[i] = (b[i] * low[i, 0] - acc) - low[i, 1] * y[i - 1]


@njit(cache=True, fastmath=_FAST)
def forward_substitution_decaying(
    factor: np.ndarray, y: np.ndarray, dofs: np.ndarray, values: np.ndarray, cutoff: float
) -> tuple[int, int]:
    """``y = L^-1 b`` for a point load ``b`` (``values`` at the rows ``dofs``; rows equal
    to ``n`` are ignored), stopped where the solution has decayed below ``cutoff``
    times its largest entry over a whole band width.  Returns ``(start, end)``:
    ``y[start:end]`` is written, and the solution is zero before ``start``.

    Past ``end`` the true entries are below ``cutoff * max|y|`` and keep decaying
    (the rows beyond are a stable homogeneous recurrence), so with ``cutoff`` far
    below the double-precision epsilon the truncation is invisible in the sums
    that use ``y``.
    """
    low = factor[0]
    n, width = low.shape
    start, last = n, -1
    for q in range(dofs.shape[0]):
        if dofs[q] < n:
            start = min(start, dofs[q])
            last = max(last, dofs[q])
    if last < 0:
        return n, n
    biggest = 0.0
    head = min(n, max(last + 1, start + width - 1))
    for i in range(start, head):  # rows with load terms or a short band
        s = 0.0
        for q in range(dofs.shape[0]):
            if dofs[q] == i:
                s += values[q]
        s *= low[i, 0]
        for k in range(1, min(width - 1, i - start) + 1):
            s -= low[i, k] * y[i - k]
        y[i] = s
        biggest = max(biggest, abs(s))
    threshold = cutoff * biggest
    small = 0
    for i in range(head, n):  # homogeneous recurrence, full band
        acc = 0.0
        for k in range(2, width):
            acc += low[i, k] * y[i - k]
        s = -acc - low[i, 1] * y[i - 1]
        y[i] = s
        if abs(s) <= threshold:
            small += 1
            if small >= width:
                return start, i + 1
        else:
            small = 0
            if abs(s) > biggest:
                biggest = abs(s)
                threshold = cutoff * biggest
    return start, n


@njit(cache=True, fastmath=_FAST)
def back_substitution(factor: np.ndarray, y: np.ndarray, x: np.ndarray) -> None:
    """Solve ``L^T x = y`` in place (``x`` may alias ``y``)."""
    up = factor[1]
    n, width = up.shape
    w1 = width - 1
    for i in range(n - 1, max(n - 1 - w1, -1), -1):
        s = y[i] * up[i, 0]
        for k in range(1, n - i):
            s -= up[i, k] * x[i + k]
        x[i] = s
    for i in range(n - 1 - w1, -1, -1):
        acc = 0.0
        for k in range(2, width):
            acc += up[i, k] * x[i + k]
        x[i] = (y[i] * up[i, 0] - acc) - up[i, 1] * x[i + 1]
