"""The coupled Newmark step loop (theory §6), compiled by numba.

One step from t_n to t_{n+1}:

1. Track free response: ``Keff du = R`` with ``R = A v + B a + loads`` (the incremental
   Newmark right-hand side, :mod:`slabtrack.solver.grouped`).  With the factor
   ``Keff = L L^T`` only the forward half is done: ``z = L^-1 R``.
2. For each wheel k at x_k(t_{n+1}): ``y_k = L^-1 N_k^T`` (forward substitution
   from the wheel's first DOF).  Then rail deflection under wheel j is
   ``w_j = y_j . z + sum_k (y_j . y_k) F_k``: the compliance ``G = Y^T Y`` is
   exact, with no dense inverse.
3. Vehicle free response with the (tiny, constant) inverse of its effective
   matrix; wheel compliance ``H``.
4. Hertz: ``delta = delta0 - (G + H) f(delta)``, solved by Newton on delta.
5. Track: ``u = L^-T (z + sum_k y_k F_k)``; vehicle likewise; Newmark update.

All state vectors of the track have trailing slots that stay zero (from ``n`` to
:func:`~slabtrack.solver.grouped.padded_size`): constrained DOFs point at slot ``n``, so
the loops need no branches, and the grouped solves take whole groups of rows.

The same function runs interpreted (``run_steps.py_func``) as the plain-Python
twin that the tests compare against the compiled one.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from slabtrack.contact import contact_force, contact_stiffness
from slabtrack.solver.banded import forward_substitution_decaying
from slabtrack.solver.grouped import GROUP, back_grouped_update, forward_grouped
from slabtrack.solver.recording import record_moments, record_state
from slabtrack.status import Code
from slabtrack.track.elements import BEAM_DOFS, element_at, hermite_into

WHEEL_CUTOFF = 1e-20
"""Relative size below which a wheel's influence vector y_k is taken as decayed."""


OK, NEWTON_FAILED, NOT_FINITE, EXPLODED = (
    int(Code.COMPLETE), int(Code.NEWTON_FAILED), int(Code.NOT_FINITE), int(Code.EXPLODED)
)


class Track(NamedTuple):
    """The constant track operators and the integration constants.

    Constrained DOFs point at the trailing slot ``n`` of every state vector (see the
    module docstring).
    """

    dt: float
    """Time step [s]."""
    newmark: np.ndarray
    """Newmark constants ``a1 .. a6`` (:func:`slabtrack.solver.driver.newmark_constants`)."""
    factor: np.ndarray
    """The forward substitution rows of the banded Cholesky factor of ``Keff``, (1, n,
    bw + 1) (:mod:`slabtrack.solver.banded`), for the wheels' influence vectors (the back
    rows are not needed: the step's sweeps use ``band``)."""
    band: object
    """The grouped blocks of the step's solves and of ``A v + B a``
    (:class:`slabtrack.solver.grouped.GroupedBand`)."""
    rail_el: np.ndarray
    """Rail DOFs (w_i, theta_i, w_j, theta_j) of each element, (n_elements, 4)."""
    element_length: float
    """Element length l [m]."""
    foundation_k: np.ndarray
    """g with foundation force ``g . u + h . v`` [N/m per DOF], (n + 1,)."""
    foundation_c: np.ndarray
    """h of the foundation force [N s/m per DOF], (n + 1,)."""
    limit: float
    """Displacement beyond which the run counts as exploding [m]."""


class State(NamedTuple):
    """Track (u, v, a over the free DOFs plus the trailing slot) and vehicle (z, z', z'')
    displacements, velocities and accelerations, updated in place."""

    u: np.ndarray
    v: np.ndarray
    a: np.ndarray
    z: np.ndarray
    zd: np.ndarray
    zdd: np.ndarray


class Motion(NamedTuple):
    """Where the wheels and the moving loads are: ``x(t) = x0 + speed t``."""

    speed: float
    """Vehicle speed [m/s]."""
    wheel_x0: np.ndarray
    """Wheelset positions at t = 0 [m]."""
    load_x0: np.ndarray
    """Moving load positions at t = 0 [m] (the ``moving_load`` model)."""
    load_p: np.ndarray
    """Moving load magnitudes [N]; they vary as ``cos(load_omega t)``."""
    load_omega: float
    """Circular frequency of the moving loads [rad/s]."""
    track_length: float
    """Length of the track [m]; a moving load off it does not act."""


class Vehicle(NamedTuple):
    """Each vehicle's matrices, stacked over the vehicles of the train (a consist's differ;
    every vehicle has the same DOFs and wheelsets)."""

    kinv: np.ndarray
    """Inverse of each effective matrix ``K + a1 M + a2 C``, (vehicles, DOFs, DOFs)."""
    mass: np.ndarray
    """Diagonal of each M, (vehicles, DOFs)."""
    damping: np.ndarray
    stiffness: np.ndarray
    gravity: np.ndarray
    """Weight of each DOF [N], (vehicles, DOFs)."""
    wheel_local: np.ndarray
    """The wheelset DOFs among the vehicle's DOFs."""


class Contact(NamedTuple):
    """The Hertz contact of the wheelsets over one call of :func:`run_steps`."""

    irregularity: np.ndarray
    """Rail irregularity under each wheelset at each step of the call, (steps, wheels)."""
    coefficient: float
    """Hertz constant of one wheelset [N/m^1.5]."""
    tolerance: float
    """Newton tolerance on the compression [m]."""
    max_iter: int
    """Newton iterations before the step fails."""
    delta: np.ndarray
    """Compression of each wheelset [m]: the initial guess and the solution."""


@njit(cache=True)
def _add_point_force(out, x, force, length, rail_el, shape):  # noqa: ANN001, ANN202
    """out += force N(x)^T on the rail DOFs of the element at x; returns the element."""
    e = element_at(x, length, rail_el.shape[0])
    hermite_into((x - e * length) / length, length, shape)
    for q in range(BEAM_DOFS):
        out[rail_el[e, q]] += force * shape[q]
    return e


@njit(cache=True)
def solve_dense(a: np.ndarray, b: np.ndarray, m: int) -> None:
    """Solve the leading m x m system ``a x = b`` in place (partial pivoting); b <- x."""
    for col in range(m):
        piv = col
        big = abs(a[col, col])
        for r in range(col + 1, m):
            if abs(a[r, col]) > big:
                big = abs(a[r, col])
                piv = r
        if piv != col:
            for c in range(m):
                a[col, c], a[piv, c] = a[piv, c], a[col, c]
            b[col], b[piv] = b[piv], b[col]
        inv = 1.0 / a[col, col]
        for r in range(col + 1, m):
            f = a[r, col] * inv
            if f != 0.0:
                for c in range(col + 1, m):
                    a[r, c] -= f * a[col, c]
                b[r] -= f * b[col]
    for r in range(m - 1, -1, -1):
        s = b[r]
        for c in range(r + 1, m):
            s -= a[r, c] * b[c]
        b[r] = s / a[r, r]


@njit(cache=True)
def _contact_residual(delta, delta0, comp, coef, force, res, nw):  # noqa: ANN001, ANN202
    """res = delta - delta0 + comp f(delta); returns max |res|."""
    for k in range(nw):
        d = delta[k]
        force[k] = contact_force(d, coef)
    worst = 0.0
    for j in range(nw):
        s = delta[j] - delta0[j]
        for k in range(nw):
            s += comp[j, k] * force[k]
        res[j] = s
        worst = max(worst, abs(s))
    return worst


@njit(cache=True)
def solve_contact(delta, delta0, comp, coef, tol, max_iter, work_j, work_r, force, trial):  # noqa: ANN001, ANN201
    """Newton on ``delta - delta0 + comp f(delta) = 0``, f = coef max(delta,0)^1.5.

    ``delta`` holds the initial guess and receives the solution; ``force`` the
    contact forces.  Backtracks when a full step does not reduce the residual.
    Returns the number of iterations, or -1 if not converged.
    """
    nw = delta.shape[0]
    norm = _contact_residual(delta, delta0, comp, coef, force, work_r, nw)
    for it in range(max_iter):
        for j in range(nw):
            for k in range(nw):
                tangent = contact_stiffness(delta[k], coef)
                work_j[j, k] = comp[j, k] * tangent + (1.0 if j == k else 0.0)
        for j in range(nw):
            work_r[j] = -work_r[j]
        solve_dense(work_j, work_r, nw)  # work_r <- Newton step
        step = 0.0
        for j in range(nw):
            step = max(step, abs(work_r[j]))
        scale = 1.0
        for _ in range(40):
            for j in range(nw):
                trial[j] = delta[j] + scale * work_r[j]
            new_norm = _contact_residual(trial, delta0, comp, coef, force, work_j[0], nw)
            if new_norm <= norm or scale < 1e-9:
                break
            scale *= 0.5
        for j in range(nw):
            delta[j] = trial[j]
        norm = _contact_residual(delta, delta0, comp, coef, force, work_r, nw)
        if scale * step <= tol:
            return it + 1
    return -1


@njit(cache=True, fastmath={"reassoc", "contract"})
def _foundation_force(u, v, found_k, found_c, n):  # noqa: ANN001, ANN202
    """Total bearing force g . u + h . v [N]."""
    s = 0.0
    for i in range(n):
        s += found_k[i] * u[i] + found_c[i] * v[i]
    return s


@njit(cache=True)
def run_steps(first_step, n_steps, track, motion, vehicle, contact, state, recorder, moments):  # noqa: ANN001, ANN201, E501
    """Advance the coupled system ``n_steps`` steps from global step ``first_step``.

    The arguments are the named tuples :class:`Track`, :class:`Motion`,
    :class:`Vehicle`, :class:`Contact`, :class:`State` (updated in place),
    :class:`~slabtrack.solver.recording.Recorder` and
    :class:`~slabtrack.solver.recording.MomentRecorder`, assembled by
    :class:`slabtrack.solver.driver.Simulation`.

    Returns ``(status, steps_done)`` with status OK, NEWTON_FAILED, NOT_FINITE or
    EXPLODED (a displacement beyond ``track.limit``).
    """
    dt, nm, factor, limit = track.dt, track.newmark, track.factor, track.limit
    band, rail_el = track.band, track.rail_el
    length = track.element_length
    found_k, found_c = track.foundation_k, track.foundation_c
    u, v, a, z, zd, zdd = state
    speed, wheel_x0, load_x0 = motion.speed, motion.wheel_x0, motion.load_x0
    load_p, load_omega, track_length = motion.load_p, motion.load_omega, motion.track_length
    irregularity, coef, delta = contact.irregularity, contact.coefficient, contact.delta
    tol, max_iter = contact.tolerance, contact.max_iter
    veh_kinv, veh_m, veh_c = vehicle.kinv, vehicle.mass, vehicle.damping
    veh_k, veh_w, wheel_local = vehicle.stiffness, vehicle.gravity, vehicle.wheel_local
    sample_every, counters = recorder.sample_every, recorder.newton_iterations
    deflection_idx, envelope = recorder.deflection_idx, recorder.envelope
    a1, a2, a3, a4, a5, a6 = nm[0], nm[1], nm[2], nm[3], nm[4], nm[5]
    n = factor.shape[1]
    size = band.kind.shape[0] * GROUP  # the state vectors' length
    n_el = rail_el.shape[0]
    nw = wheel_x0.shape[0]
    nd = veh_m.shape[1]  # DOFs of one vehicle
    nwv = wheel_local.shape[0]  # wheelsets of one vehicle
    n_veh = z.shape[0] // nd
    rhs = np.zeros(size)
    extra = np.zeros(size)
    touched = np.zeros(2 * load_x0.shape[0] + nw, dtype=np.int64)
    ys = np.zeros((nw, n + 1))
    starts = np.zeros(nw, dtype=np.int64)
    ends = np.zeros(nw, dtype=np.int64)
    wdofs = np.zeros(BEAM_DOFS, dtype=np.int64)
    comp = np.zeros((nw, nw))
    delta0 = np.zeros(nw)
    force = np.zeros(nw)
    work_j = np.zeros((max(nw, 1), max(nw, 1)))
    work_r = np.zeros(max(nw, 1))
    trial = np.zeros(max(nw, 1))
    shape = np.zeros(BEAM_DOFS)
    vrhs = np.zeros(nd)
    vtilde = np.zeros(nd)
    vfree = np.zeros(z.shape[0])
    for k in range(nw):
        force[k] = contact_force(delta[k], coef)
    if first_step == 0:
        fsum = _foundation_force(u, v, found_k, found_c, n)
        # the same argument types as in the loop below (variables, not literals: numba
        # would compile a second copy of each recorder for the literal 0 and True)
        first, stored = first_step, first_step == 0
        record_state(state, force, fsum, recorder, first, stored)
        record_moments(state, force, first * dt, length, motion, moments, deflection_idx,
                       envelope, first, stored)  # fmt: skip
    for step in range(first_step, first_step + n_steps):
        t = (step + 1) * dt
        local = step - first_step
        # 1. track free increment (incremental form: Keff du = dF + A v + B a), forward half
        amp_new = math.cos(load_omega * t)
        amp_old = math.cos(load_omega * (t - dt))
        n_touched = 0
        for p in range(load_x0.shape[0]):
            for side in range(2):
                x = load_x0[p] + speed * (t - side * dt)
                if 0.0 <= x <= track_length:
                    f = load_p[p] * (amp_new if side == 0 else -amp_old)
                    touched[n_touched] = _add_point_force(extra, x, f, length, rail_el, shape)
                    n_touched += 1
        for k in range(nw):  # remove the contact forces of t_n at their positions
            x = wheel_x0[k] + speed * (t - dt)
            touched[n_touched] = _add_point_force(extra, x, -force[k], length, rail_el, shape)
            n_touched += 1
        extra[n] = 0.0
        forward_grouped(band, v, a, extra, rhs)
        for j in range(n_touched):  # the load terms are sparse: clear them again
            for q in range(BEAM_DOFS):
                extra[rail_el[touched[j], q]] = 0.0
        # 2. wheel compliances; rail under each wheel before the increment
        for k in range(nw):
            x = wheel_x0[k] + speed * t
            e = element_at(x, length, n_el)
            hermite_into((x - e * length) / length, length, shape)
            w_old = 0.0
            for q in range(BEAM_DOFS):
                dof = rail_el[e, q]
                w_old += shape[q] * u[dof]
                wdofs[q] = dof
            starts[k], ends[k] = forward_substitution_decaying(
                factor, ys[k], wdofs, shape, WHEEL_CUTOFF
            )
            delta0[k] = -w_old - irregularity[local, k]
        for j in range(nw):
            sj = starts[j]
            acc = 0.0
            for i in range(sj, ends[j]):
                acc += ys[j, i] * rhs[i]
            delta0[j] -= acc
            for k in range(j, nw):
                s0 = max(sj, starts[k])
                s1 = min(ends[j], ends[k])
                acc = 0.0
                for i in range(s0, s1):
                    acc += ys[j, i] * ys[k, i]
                comp[j, k] = acc
                comp[k, j] = acc
        # 3. vehicle free response
        for b in range(n_veh):  # incremental form: no a1 z cancellation at small dt
            o = nd * b
            ow = nwv * b
            for i in range(nd):
                vtilde[i] = a5 * zd[o + i] + a6 * zdd[o + i]
            for i in range(nd):
                s = veh_w[b, i] + veh_m[b, i] * (a3 * zd[o + i] + a4 * zdd[o + i])
                for c in range(nd):
                    s += veh_c[b, i, c] * vtilde[c] - veh_k[b, i, c] * z[o + c]
                vrhs[i] = s
            for i in range(nd):
                s = 0.0
                for c in range(nd):
                    s += veh_kinv[b, i, c] * vrhs[c]
                vfree[o + i] = s  # free increment
            for j in range(nwv):
                delta0[ow + j] += z[o + wheel_local[j]] + vfree[o + wheel_local[j]]
                for k in range(nwv):
                    comp[ow + j, ow + k] += veh_kinv[b, wheel_local[j], wheel_local[k]]
        # 4. Hertz contact, exactly at t_{n+1}
        if nw > 0:
            iters = solve_contact(
                delta, delta0, comp, coef, tol, max_iter, work_j, work_r, force, trial
            )
            if iters < 0:
                return NEWTON_FAILED, local
            counters[0] += iters
        # 5. back substitution and Newmark update
        for k in range(nw):
            fk = force[k]
            if fk != 0.0:
                for i in range(starts[k], ends[k]):
                    rhs[i] += fk * ys[k, i]
        biggest, fsum = back_grouped_update(band, rhs, u, v, a, nm)
        for b in range(n_veh):
            o = nd * b
            for i in range(nd):
                du = vfree[o + i]
                for j in range(nwv):
                    du -= veh_kinv[b, i, wheel_local[j]] * force[nwv * b + j]
                anew = a1 * du - a3 * zd[o + i] - a4 * zdd[o + i]
                zd[o + i] = a2 * du - a5 * zd[o + i] - a6 * zdd[o + i]
                zdd[o + i] = anew
                z[o + i] += du
                fsum += 0.0 * z[o + i]  # a NaN or infinity anywhere shows in fsum
                biggest = max(biggest, abs(z[o + i]))
        if not math.isfinite(fsum):
            return NOT_FINITE, local
        if biggest > limit:
            return EXPLODED, local
        done = step + 1
        sample, sampled = done // sample_every, done % sample_every == 0
        record_state(state, force, fsum, recorder, sample, sampled)
        record_moments(state, force, t, length, motion, moments, deflection_idx, envelope, sample,
                       sampled)  # fmt: skip
    return OK, n_steps
