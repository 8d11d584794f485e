"""The step loop's band solves, four rows at a time.

Each step solves ``Keff du = A v + B a + loads`` with the constant factor
``Keff = L L^T`` (``A = a3 M + (1 + a5) C`` and ``B = (1 + a4) M + a6 C`` carry the
incremental Newmark right-hand side of theory §6.1 on the current v and a).  The rows are
taken in groups of :data:`GROUP` consecutive rows.  For group g (rows ``i0 .. i0 + 3``)
the forward substitution ``L y = b`` reads

    y_g = L_gg^-1 b_g - (L_gg^-1 L_g,prev) y_prev,

with ``prev`` the ``bw`` rows before ``i0``, and the back substitution ``L^T x = y``

    x_g = L_gg^-T y_g - (L_gg^-T (L^T)_g,next) x_next.

The 4 x 4 inverses and the products with the coupling blocks are formed once, so every
group is a few short dense products whose four rows run side by side in the processor's
vector lanes, and the substitution's chain of dependent operations is one product per
group instead of one per row.  The matrix-vector product ``A v + B a`` is a dense
``4 x (4 + 2 bw)`` panel per group.

Along a uniform track every group's blocks are the same: the factor's rows repeat to
the last bit about ten rows from either end (LAPACK's recurrence reaches its fixed
point).  So the blocks are stored once per distinct group ("kind", compared bit for
bit) and each group keeps the index of its kind: about a dozen kinds on a uniform
floating slab, a few more on a route, one per group where discrete supports fall
irregularly.  The tables then stay in the first-level cache whatever the track length.

The system is padded to a multiple of :data:`GROUP` rows with identity rows (zero load,
zero state): the state vectors of the step loop have :func:`padded_size` entries, the
slots from ``n`` on staying zero.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import scipy.sparse as sp
from numba import njit, uintp

from slabtrack.solver.banded import UNDERFLOW, full_band

GROUP = 4
"""Rows per group: the four float64 lanes of an AVX2 vector."""

_U = tuple(np.uint64(k) for k in range(17))
"""Unsigned offsets: numba types ``uintp + 1`` as a signed integer, and the negative-index
wrap-around checks that come with it turn the table loads into gathers (see banded)."""


class GroupedBand(NamedTuple):
    """The blocks of the grouped solves (module notes), one set per distinct kind."""

    kind: np.ndarray
    """Kind of each group, (groups,)."""
    panel_v: np.ndarray
    """Rows of A over the panel's columns, (kinds, width, 4): ``[p, c, r]`` is
    ``A[i0 + r, i0 + panel_offset + c]`` (column by column, the four rows side by side in
    the vector lanes, as the coupling blocks: no horizontal sums)."""
    panel_a: np.ndarray
    """The same for B."""
    panel_offset: int
    """First panel column relative to the group's first row."""
    forward_diag: np.ndarray
    """``L_gg^-1`` as ``[p, c, r]`` (column c, row r), (kinds, 4, 4)."""
    forward_prev: np.ndarray
    """``L_gg^-1 L_g,prev`` as ``[p, c, r]`` over the previous rows from
    ``i0 + prev_offset``, (kinds, width, 4)."""
    prev_offset: int
    """First previous row relative to the group's first row (negative)."""
    back_diag: np.ndarray
    """``L_gg^-T`` as ``[p, c, r]``."""
    back_next: np.ndarray
    """``L_gg^-T (L^T)_g,next`` as ``[p, c, r]`` over the rows from ``i0 + 4``."""
    foundation_k: np.ndarray
    """g of the foundation force ``g . u + h . v`` on the group's rows, (kinds, 4)."""
    foundation_c: np.ndarray
    """h of the same."""


def padded_size(n: int) -> int:
    """Length of the step loop's state vectors for ``n`` DOFs: ``n`` plus the spare slot
    of the constrained DOFs, rounded up to whole groups."""
    return -(-(n + 1) // GROUP) * GROUP


def distinct_rows(keys: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The distinct rows of ``keys`` (n, ...), compared as numbers, as :func:`numpy.unique`
    with ``axis=0`` finds them (the same sets, in the same sorted order), but with the sort
    over the first row of each run of equal consecutive rows only: along a track the rows
    repeat in long runs, and sorting them all took most of the setup of a long track.

    Returns
    -------
    first : ndarray of int64
        The first row of each distinct set, in the sets' sorted order.
    which : ndarray of int64
        The set of each row.
    """
    if len(keys) == 0:
        return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)
    flat = keys.reshape(len(keys), -1)
    starts = np.flatnonzero(np.concatenate([[True], np.any(flat[1:] != flat[:-1], axis=1)]))
    _, first, of_run = np.unique(flat[starts], axis=0, return_index=True,
                                 return_inverse=True)  # fmt: skip
    run = np.repeat(np.arange(len(starts)), np.diff(np.append(starts, len(flat))))
    return starts[first].astype(np.int64), of_run.reshape(-1)[run].astype(np.int64)


def _trim(table: np.ndarray, axis: int) -> tuple[int, int]:
    """First and one-past-last index along ``axis`` where any entry of ``table`` is
    non-zero (the whole range when none is)."""
    others = tuple(i for i in range(table.ndim) if i != axis)
    used = np.flatnonzero(np.any(table != 0.0, axis=others))
    return (int(used[0]), int(used[-1]) + 1) if used.size else (0, table.shape[axis])


def grouped_band(factor_rows: np.ndarray, on_v: sp.spmatrix, on_a: sp.spmatrix,
                 foundation_k: np.ndarray, foundation_c: np.ndarray) -> GroupedBand:  # fmt: skip
    """The grouped blocks of ``Keff = L L^T`` (the rows of L,
    :func:`~slabtrack.solver.banded.cholesky_lower_rows`), of the products ``on_v`` (A)
    and ``on_a`` (B) within the factor's bandwidth, and of the foundation rows
    ``foundation_k``, ``foundation_c`` (n each)."""
    n, bw = factor_rows.shape[0], factor_rows.shape[1] - 1
    size = padded_size(n)
    groups = size // GROUP
    lrows = np.zeros((size, bw + 1))  # lrows[i, k] = L[i, i - k]; identity past n
    lrows[:n] = factor_rows
    lrows[n:, 0] = 1.0

    def factor_at(i: np.ndarray, k: np.ndarray) -> np.ndarray:
        """L[i, i - k] on broadcast index arrays, zero outside the band and the matrix."""
        inside = (k >= 0) & (k <= bw) & (i < size) & (i - k >= 0)
        return np.where(inside, lrows[np.clip(i, 0, size - 1), np.clip(k, 0, bw)], 0.0)

    first = (np.arange(groups) * GROUP)[:, None, None]
    r = np.arange(GROUP)[None, :, None]
    c4, cb = np.arange(GROUP)[None, None, :], np.arange(bw)[None, None, :]
    diag = factor_at(first + r, r - c4)  # [g, r, c] = L[i0 + r, i0 + c]
    prev = factor_at(first + r, r + bw - cb)  # L[i0 + r, i0 - bw + c]
    nxt = factor_at(first + GROUP + cb, GROUP + cb - r)  # L[i0 + 4 + c, i0 + r]
    inverse = np.linalg.solve(diag, np.broadcast_to(np.eye(GROUP), diag.shape))
    fwd_prev = inverse @ prev  # [g, r, c]
    back = np.swapaxes(inverse, 1, 2)
    back_next = back @ nxt

    width = GROUP + 2 * bw  # panel columns i0 - bw .. i0 + 3 + bw
    cw = np.arange(width)[None, None, :]
    rows, k = np.broadcast_arrays(first + r, cw - r)
    inside = (k >= 0) & (k <= 2 * bw) & (rows < n)
    panels = []
    for matrix in (on_v, on_a):
        full = full_band(matrix, bw)
        panels.append(np.where(inside, full[np.clip(rows, 0, n - 1), np.clip(k, 0, 2 * bw)],
                               0.0))  # fmt: skip
    found = np.zeros((2, size))
    found[0, :n], found[1, :n] = foundation_k, foundation_c
    parts = [panels[0], panels[1], np.swapaxes(inverse, 1, 2), np.swapaxes(fwd_prev, 1, 2),
             inverse, np.swapaxes(back_next, 1, 2), found[0].reshape(groups, GROUP),
             found[1].reshape(groups, GROUP)]  # fmt: skip
    shapes = [p.shape[1:] for p in parts]
    features = np.concatenate([p.reshape(groups, -1) for p in parts], axis=1)
    first_of_kind, kind = distinct_rows(features)
    kinds = features[first_of_kind]
    tables, start = [], 0
    for shape in shapes:
        size_of = int(np.prod(shape))
        tables.append(np.ascontiguousarray(kinds[:, start:start + size_of].reshape(-1, *shape)))
        start += size_of
    pv, pa, fdiag, fprev, bdiag, bnext, fk, fc = tables
    c0, c1 = _trim(np.concatenate([pv, pa], axis=1), 2)
    p0, _ = _trim(fprev, 1)
    _, n1 = _trim(bnext, 1)
    return GroupedBand(
        kind=kind,
        panel_v=np.ascontiguousarray(np.swapaxes(pv[:, :, c0:c1], 1, 2)),
        panel_a=np.ascontiguousarray(np.swapaxes(pa[:, :, c0:c1], 1, 2)), panel_offset=c0 - bw,
        forward_diag=fdiag, forward_prev=np.ascontiguousarray(fprev[:, p0:]),
        prev_offset=p0 - bw, back_diag=bdiag, back_next=np.ascontiguousarray(bnext[:, :n1]),
        foundation_k=fk, foundation_c=fc,
    )  # fmt: skip


@njit(cache=True, inline="always", fastmath={"reassoc", "contract"})
def _coupling_product(table, o, x, b, width):  # noqa: ANN001, ANN202
    """The four rows of a coupling block (``table`` from ``o``, ``[c, r]`` order) times
    ``x[b:b + width]``; scalar results, inlined into the sweeps."""
    t0 = t1 = t2 = t3 = 0.0
    for c in range(width):
        xc = x[b + c]
        q = o + c * _U[4]
        t0 += table[q] * xc
        t1 += table[q + _U[1]] * xc
        t2 += table[q + _U[2]] * xc
        t3 += table[q + _U[3]] * xc
    return t0, t1, t2, t3


@njit(cache=True, fastmath={"reassoc", "contract"})
def forward_grouped(band, v, a, loads, z):  # noqa: ANN001, ANN201
    """``z = L^-1 (A v + B a + loads)`` (the :class:`GroupedBand` ``band``; vectors of
    :func:`padded_size`).  Entries below :data:`~slabtrack.solver.banded.UNDERFLOW` are set
    to zero."""
    kind, pv, pa, fdiag, fprev = band.kind, band.panel_v, band.panel_a, band.forward_diag, \
        band.forward_prev  # fmt: skip
    p_off, f_off = band.panel_offset, band.prev_offset
    size = kind.shape[0] * GROUP
    wc, wf = pv.shape[1], fprev.shape[1]
    fv, fa, fd, fp = pv.reshape(-1), pa.reshape(-1), fdiag.reshape(-1), fprev.reshape(-1)
    window_v, window_a, window_y = np.zeros(wc), np.zeros(wc), np.zeros(max(wf, 1))
    uwc, uwf = uintp(wc), uintp(wf)
    for g in range(kind.shape[0]):
        i0 = g * GROUP
        iu, p = uintp(i0), uintp(kind[g])
        lo = i0 + p_off
        if lo >= 0 and lo + wc <= size:  # the panel's columns inside the vectors
            sv, sa, b = v, a, uintp(lo)
        else:  # the first and last groups: a window with zeros outside
            for c in range(wc):
                inside = 0 <= lo + c < size
                window_v[c] = v[lo + c] if inside else 0.0
                window_a[c] = a[lo + c] if inside else 0.0
            sv, sa, b = window_v, window_a, uintp(0)
        o = p * uwc * _U[4]
        s0, s1, s2, s3 = _coupling_product(fv, o, sv, b, uwc)  # A v, B a: two chains
        e0, e1, e2, e3 = _coupling_product(fa, o, sa, b, uwc)
        s0 = loads[iu] + s0 + e0
        s1 = loads[iu + _U[1]] + s1 + e1
        s2 = loads[iu + _U[2]] + s2 + e2
        s3 = loads[iu + _U[3]] + s3 + e3
        lo = i0 + f_off
        if lo >= 0:
            sy, b = z, uintp(lo)
        else:
            for c in range(wf):
                window_y[c] = z[lo + c] if lo + c >= 0 else 0.0
            sy, b = window_y, uintp(0)
        t0, t1, t2, t3 = _coupling_product(fp, p * uwf * _U[4], sy, b, uwf)
        q = p * _U[16]  # L_gg^-1 is lower triangular: [c, r] at q + 4 c + r
        y0 = fd[q] * s0 - t0
        y1 = fd[q + _U[1]] * s0 + fd[q + _U[5]] * s1 - t1
        y2 = fd[q + _U[2]] * s0 + fd[q + _U[6]] * s1 + fd[q + _U[10]] * s2 - t2
        y3 = (fd[q + _U[3]] * s0 + fd[q + _U[7]] * s1 + fd[q + _U[11]] * s2
              + fd[q + _U[15]] * s3 - t3)  # fmt: skip
        z[iu] = y0 if abs(y0) >= UNDERFLOW else 0.0
        z[iu + _U[1]] = y1 if abs(y1) >= UNDERFLOW else 0.0
        z[iu + _U[2]] = y2 if abs(y2) >= UNDERFLOW else 0.0
        z[iu + _U[3]] = y3 if abs(y3) >= UNDERFLOW else 0.0


@njit(cache=True, fastmath={"reassoc", "contract"})
def back_grouped_update(band, z, u, v, a, nm):  # noqa: ANN001, ANN201
    """``du = L^-T z`` in place in ``z`` and, group by group as ``du`` is known, the
    Newmark update of u, v, a and the foundation force.  Increments and states below
    :data:`~slabtrack.solver.banded.UNDERFLOW` are set to zero.

    Returns (max |u|, foundation force); the force is NaN if any state is.
    """
    a1, a2, a3, a4, a5, a6 = nm[0], nm[1], nm[2], nm[3], nm[4], nm[5]
    kind, bdiag, bnext = band.kind, band.back_diag, band.back_next
    size = kind.shape[0] * GROUP
    wb = bnext.shape[1]
    bd, bn = bdiag.reshape(-1), bnext.reshape(-1)
    fk, fc = band.foundation_k.reshape(-1), band.foundation_c.reshape(-1)
    window = np.zeros(max(wb, 1))
    uwb = uintp(wb)
    biggest = 0.0
    fsum = 0.0
    for g in range(kind.shape[0] - 1, -1, -1):
        i0 = g * GROUP
        iu, p = uintp(i0), uintp(kind[g])
        if i0 + GROUP + wb <= size:
            sx, b = z, iu + _U[4]
        else:
            for c in range(wb):
                j = i0 + GROUP + c
                window[c] = z[j] if j < size else 0.0
            sx, b = window, uintp(0)
        t0, t1, t2, t3 = _coupling_product(bn, p * uwb * _U[4], sx, b, uwb)
        y0, y1, y2, y3 = z[iu], z[iu + _U[1]], z[iu + _U[2]], z[iu + _U[3]]
        q = p * _U[16]  # L_gg^-T is upper triangular: [c, r] at q + 4 c + r
        d0 = bd[q] * y0 + bd[q + _U[4]] * y1 + bd[q + _U[8]] * y2 + bd[q + _U[12]] * y3 - t0
        d1 = bd[q + _U[5]] * y1 + bd[q + _U[9]] * y2 + bd[q + _U[13]] * y3 - t1
        d2 = bd[q + _U[10]] * y2 + bd[q + _U[14]] * y3 - t2
        d3 = bd[q + _U[15]] * y3 - t3
        z[iu] = d0 if abs(d0) >= UNDERFLOW else 0.0
        z[iu + _U[1]] = d1 if abs(d1) >= UNDERFLOW else 0.0
        z[iu + _U[2]] = d2 if abs(d2) >= UNDERFLOW else 0.0
        z[iu + _U[3]] = d3 if abs(d3) >= UNDERFLOW else 0.0
        q = p * _U[4]
        for r in range(_U[4]):  # the four rows' updates side by side
            i = iu + r
            d, vi, ai = z[i], v[i], a[i]
            anew = a1 * d - a3 * vi - a4 * ai
            vnew = a2 * d - a5 * vi - a6 * ai
            unew = u[i] + d
            anew = anew if abs(anew) >= UNDERFLOW else 0.0
            vnew = vnew if abs(vnew) >= UNDERFLOW else 0.0
            unew = unew if abs(unew) >= UNDERFLOW else 0.0
            u[i] = unew
            v[i] = vnew
            a[i] = anew
            biggest = max(biggest, abs(unew))
            fsum += fk[q + r] * unew + fc[q + r] * vnew
    return biggest, fsum
