r"""Frequency-domain response of the track, the vehicle and the wheel-rail contact.

Harmonic time dependence :math:`e^{i\omega t}`, displacements and forces positive
downward as everywhere in slabtrack.

Track
    The assembled finite track (any layout: continuous or discrete pads and
    bearings, segmented slab, any end condition) under a unit downward force on
    the rail at :math:`x_k`: :math:`(K + i\omega C - \omega^2 M)\,u = N(x_k)^T`,
    one complex banded solve per frequency (LAPACK ``gbsv`` through
    :func:`scipy.linalg.solve_banded`, all force positions at once).  Rail and
    slab receptances follow from the shape functions, the total force on the
    invert from the support layer (bearings, or pads for direct fixation):
    :math:`F_{inv} = (g + i\omega h)\cdot u` with the vectors of
    :class:`~slabtrack.track.TrackModel`.
Two-mass system
    Summing the translational equations of a free-ended track with continuous
    layers (a rigid translation is a zero-energy mode of every beam element, and
    the consistent layer and mass matrices integrate a translation exactly) gives
    the per-metre two-mass system for the integrals :math:`W_j = \int w_j dx`,
    whatever the mesh, the track length or the force position:

    .. math::

        (-\omega^2 m_1 + z_1) W_1 - z_1 W_2 = 1, \quad
        -z_1 W_1 + (-\omega^2 m_2 + z_1 + z_2) W_2 = 0, \quad
        F_{inv} = z_2 W_2,

    with :math:`z_j = k_j + i\omega c_j`.  :func:`two_mass_transmissibility`
    is that closed form; the tests hold the FE track to it.
Vehicle and contact
    :func:`vehicle_receptance` is the wheel-DOF block of
    :math:`(K_v + i\omega C_v - \omega^2 M_v)^{-1}`;
    :func:`slabtrack.contact.linearised_stiffness` the Hertz tangent at the
    static load.
Moving roughness
    :func:`roughness_forces`: wheelset :math:`j`, :math:`a_j` behind the
    leading one, sees :math:`\hat r_j = \hat r\, e^{-i\omega a_j / v}`; the
    contact forces per unit roughness solve
    :math:`(A_c + H_v + A_r)\,F = -\hat r` (Thompson, *Railway Noise and
    Vibration*, 2009, ch. 11; Sheng, Jones & Thompson, J. Sound Vib. 267 (2003)
    621-635), the rail receptances taken at the wheel positions (stationary
    wheels: the Doppler effect is neglected).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np
import scipy.linalg
import scipy.sparse as sp
from numpy.typing import ArrayLike

from .config import SimulationConfig
from .track import TrackModel
from .vehicle import VehicleModel


@dataclass(frozen=True, eq=False)
class TrackResponse:
    """Harmonic response of a finite track to unit rail forces.

    Attributes
    ----------
    frequency : ndarray, shape (nf,)
        Frequencies [Hz].
    force_positions : ndarray, shape (m,)
        Positions of the unit downward rail forces [m].
    response_positions : ndarray, shape (p,)
        Positions where the rail and slab responses are taken [m].
    rail : ndarray, shape (nf, p, m)
        Rail receptance [m/N]: rail deflection at ``response_positions[i]`` per
        unit force at ``force_positions[k]``.
    slab : ndarray or None, shape (nf, p, m)
        Slab deflection per unit rail force [m/N]; None without a slab.
    invert_force : ndarray, shape (nf, m)
        Total force on the invert per unit rail force (force transmissibility) [-].
    invert_x : ndarray or None
        Positions of ``invert_force_density`` [m]: the nodes (continuous support
        layer) or the discrete supports.
    invert_force_density : ndarray or None, shape (nf, len(invert_x), m)
        Force on the invert per metre of track per unit rail force [1/m].
    """

    frequency: np.ndarray
    force_positions: np.ndarray
    response_positions: np.ndarray
    rail: np.ndarray
    slab: np.ndarray | None
    invert_force: np.ndarray
    invert_x: np.ndarray | None = None
    invert_force_density: np.ndarray | None = None


def _band_storage(matrix: sp.spmatrix, bw: int) -> np.ndarray:
    """``ab[bw + i - j, j] = A[i, j]``: the storage of :func:`scipy.linalg.solve_banded`."""
    coo = matrix.tocoo()
    ab = np.zeros((2 * bw + 1, matrix.shape[0]))
    np.add.at(ab, (bw + coo.row - coo.col, coo.col), coo.data)
    return ab


def _support_layer(cfg: SimulationConfig) -> tuple[str, str, float, float]:
    """(beam standing on the invert, layer section, k, c) of the track."""
    if cfg.track.type == "direct_fixation":
        return "rail", "pads", cfg.pads.stiffness, cfg.pads.damping
    return "slab", "bearings", cfg.bearings.stiffness, cfg.bearings.damping


def support_positions(cfg: SimulationConfig, track: TrackModel) -> np.ndarray:
    """Where the invert force density is given: nodes, or the discrete supports [m]."""
    from .track.model import discrete_positions

    _, layer, _, _ = _support_layer(cfg)
    section = getattr(cfg, layer)
    if section.layout == "continuous":
        return track.node_x.copy()
    return discrete_positions(section.spacing, section.offset, cfg.track.length)


def track_response(
    cfg: SimulationConfig,
    frequency: ArrayLike,
    force_positions: ArrayLike,
    response_positions: ArrayLike | None = None,
    *,
    track: TrackModel | None = None,
    density: bool = False,
) -> TrackResponse:
    """Receptances and invert force of the finite FE track, one banded solve per frequency.

    The solves run in the compiled kernel
    :func:`slabtrack.solver.harmonic.solve_frequencies` (banded LDL^T, guarded,
    with LAPACK ``gbsv`` for the frequencies the guard rejects).

    Parameters
    ----------
    cfg : SimulationConfig
        The track (``[track]``, ``[rail]``, ``[pads]``, ``[slab]``, ``[bearings]``).
    frequency : array_like
        Frequencies [Hz], > 0.
    force_positions : array_like
        Positions of unit downward forces on the rail [m].
    response_positions : array_like, optional
        Where rail (and slab) deflections are taken [m]; default the force positions.
    track : TrackModel, optional
        The assembled track, if already at hand.
    density : bool
        Also return the invert force per metre along the track.

    Returns
    -------
    TrackResponse
    """
    from .solver.harmonic import solve_frequencies

    track, f, xf, xr, bw, (kb, cb, mb), rhs, rail_rows, slab_rows, (k_s, c_s), x_inv, inv_rows = (
        _response_setup(cfg, frequency, force_positions, response_positions, track, density))
    omega = 2 * np.pi * f
    g = sp.csr_matrix(np.stack([track.foundation_stiffness, track.foundation_damping]))
    parts = [rail_rows, g] + ([slab_rows] if slab_rows is not None else [])
    parts += [inv_rows] if density else []
    out, _ = solve_frequencies(kb, cb, mb, omega, rhs, sp.vstack(parts).tocsr())
    p = xr.size
    rail = out[:, :p]
    invert = out[:, p] + 1j * omega[:, None] * out[:, p + 1]
    slab = out[:, p + 2 : 2 * p + 2] if slab_rows is not None else None
    dens = None
    if density:
        start = p + 2 + (p if slab_rows is not None else 0)
        dens = (k_s + 1j * omega[:, None, None] * c_s) * out[:, start:]
    return TrackResponse(
        frequency=f, force_positions=xf, response_positions=np.asarray(xr, dtype=float),
        rail=rail, slab=slab, invert_force=invert,
        invert_x=x_inv, invert_force_density=dens,
    )  # fmt: skip


class _ResponseSetup(NamedTuple):
    """What both solvers of the harmonic track response start from."""

    track: TrackModel
    frequency: np.ndarray  # [Hz], checked
    force_x: np.ndarray  # unit-force positions [m], checked
    response_x: np.ndarray  # response positions [m], checked
    bandwidth: int
    bands: tuple[np.ndarray, np.ndarray, np.ndarray]  # band storage of K, C, M
    rhs: np.ndarray  # one unit force per column
    rail_rows: Any  # rows reading the rail deflections at response_x
    slab_rows: Any  # the same for the slab, None without one
    support: tuple[Any, Any]  # k and c of the support layer
    invert_x: np.ndarray | None  # support positions (with density, else None)
    invert_rows: Any  # their rows (with density, else None)


def _response_setup(cfg, frequency, force_positions, response_positions, track, density):  # noqa: ANN001, ANN202
    """The :class:`_ResponseSetup` of a harmonic track response."""
    from .solver.banded import bandwidth

    track = track or _assemble(cfg)
    f = frequencies(frequency)
    xf = _positions(force_positions, cfg.track.length, "force")
    xr = xf if response_positions is None else _positions(
        response_positions, cfg.track.length, "response")  # fmt: skip
    bw = bandwidth(abs(track.stiffness) + abs(track.mass) + abs(track.damping))
    bands = tuple(_band_storage(a, bw) for a in (track.stiffness, track.damping, track.mass))
    rhs = np.stack([track.point_vector(x) for x in xf], axis=1)
    rail_rows = _rows(track, xr, "rail")
    slab_rows = _rows(track, xr, "slab") if track.has_slab else None
    beam, _, k_s, c_s = _support_layer(cfg)
    x_inv = support_positions(cfg, track) if density else None
    inv_rows = _rows(track, x_inv, beam) if density else None
    return _ResponseSetup(track, f, xf, xr, bw, bands, rhs, rail_rows, slab_rows, (k_s, c_s),
                          x_inv, inv_rows)  # fmt: skip


def _track_response_loop(
    cfg: SimulationConfig,
    frequency: ArrayLike,
    force_positions: ArrayLike,
    response_positions: ArrayLike | None = None,
    *,
    track: TrackModel | None = None,
    density: bool = False,
) -> TrackResponse:
    """Reference for :func:`track_response`: one LAPACK ``gbsv`` per frequency (the tests)."""
    track, f, xf, xr, bw, (kb, cb, mb), rhs, rail_rows, slab_rows, (k_s, c_s), x_inv, inv_rows = (
        _response_setup(cfg, frequency, force_positions, response_positions, track, density))
    rhs = rhs.astype(complex)
    n_f, m = f.size, xf.size
    rail = np.empty((n_f, xr.size, m), dtype=complex)
    slab = np.empty_like(rail) if slab_rows is not None else None
    invert = np.empty((n_f, m), dtype=complex)
    dens = np.empty((n_f, len(x_inv), m), dtype=complex) if density else None
    for i, omega in enumerate(2 * np.pi * f):
        ab = kb + (1j * omega) * cb - omega**2 * mb
        u = scipy.linalg.solve_banded((bw, bw), ab, rhs, overwrite_ab=True, check_finite=False)
        rail[i] = rail_rows @ u
        if slab is not None:
            slab[i] = slab_rows @ u
        invert[i] = (track.foundation_stiffness + 1j * omega * track.foundation_damping) @ u
        if dens is not None:
            dens[i] = (k_s + 1j * omega * c_s) * (inv_rows @ u)
    return TrackResponse(
        frequency=f, force_positions=xf, response_positions=np.asarray(xr, dtype=float),
        rail=rail, slab=slab, invert_force=invert,
        invert_x=x_inv, invert_force_density=dens,
    )  # fmt: skip


def frequencies(frequency: ArrayLike, *, allow_zero: bool = False) -> np.ndarray:
    """Frequencies [Hz] as a 1-D array, checked: finite, > 0 (>= 0 with ``allow_zero``).

    Raises
    ------
    ValueError
        Naming the offending frequencies.
    """
    f = np.atleast_1d(np.asarray(frequency, dtype=float))
    bad = ~np.isfinite(f) | ((f < 0) if allow_zero else (f <= 0))
    if f.size == 0 or np.any(bad):
        what = ">= 0" if allow_zero else "> 0"
        raise ValueError(f"frequencies must be finite and {what} Hz; got {f[bad][:3]}"
                         if f.size else "frequencies: none given")  # fmt: skip
    return f


def _positions(values: ArrayLike, length: float, what: str) -> np.ndarray:
    x = np.atleast_1d(np.asarray(values, dtype=float))
    bad = ~np.isfinite(x) | (x < 0) | (x > length)
    if x.size == 0 or np.any(bad):
        raise ValueError(f"{what} positions must lie on the track, 0 .. {length:g} m; got "
                         f"{x[bad][:3] if x.size else 'none'}")  # fmt: skip
    return x


def _rows(track: TrackModel, positions: np.ndarray, beam: str) -> sp.csr_matrix:
    """Sparse rows interpolating the deflection of ``beam`` at ``positions``."""
    return sp.csr_matrix(np.array([track.point_vector(x, beam) for x in positions]))


def _assemble(cfg: SimulationConfig) -> TrackModel:
    from .track import assemble_track

    return assemble_track(cfg)


def two_mass_transmissibility(cfg: SimulationConfig, frequency: ArrayLike) -> np.ndarray:
    """Invert force per unit rail force of the per-metre two-mass system (closed form).

    Floating slab: rail mass m1 on pads (k1, c1) on slab mass m2 on bearings
    (k2, c2); direct fixation: m1 on the pads on the invert.  Exact for the FE
    total invert force of a free-ended track with continuous layers (module notes).
    """
    omega = 2 * np.pi * frequencies(frequency, allow_zero=True)
    m1 = cfg.rail.mass
    z1 = cfg.pads.stiffness + 1j * omega * cfg.pads.damping
    if cfg.track.type == "direct_fixation":
        return z1 / (z1 - omega**2 * m1)
    m2 = cfg.slab.mass
    z2 = cfg.bearings.stiffness + 1j * omega * cfg.bearings.damping
    d11, d22 = z1 - omega**2 * m1, z1 + z2 - omega**2 * m2
    return z2 * z1 / (d11 * d22 - z1**2)


def natural_frequencies(cfg: SimulationConfig) -> np.ndarray:
    """Undamped natural frequencies [Hz] of the per-metre two-mass (or one-mass) system.

    The lower one of the floating slab is the slab frequency f0 (slab and rail
    bouncing together on the bearings); isolation starts above sqrt(2) f0.
    """
    m1, k1 = cfg.rail.mass, cfg.pads.stiffness
    if cfg.track.type == "direct_fixation":
        return np.array([np.sqrt(k1 / m1) / (2 * np.pi)])
    m2, k2 = cfg.slab.mass, cfg.bearings.stiffness
    stiffness = np.array([[k1, -k1], [-k1, k1 + k2]])
    eig = scipy.linalg.eigh(stiffness, np.diag([m1, m2]), eigvals_only=True)
    return np.sqrt(eig) / (2 * np.pi)


def slab_frequency(cfg: SimulationConfig) -> float:
    """f0 [Hz]: the lower natural frequency of the per-metre two-mass system."""
    return float(natural_frequencies(cfg)[0])


def vehicle_receptance(vehicle: VehicleModel, frequency: ArrayLike) -> np.ndarray:
    """Wheel-DOF block of ``(K_v + i w C_v - w^2 M_v)^-1`` [m/N], shape (nf, nw, nw).

    Entry (j, k) is the downward displacement of wheelset j per unit downward
    force on wheelset k (a free wheelset: -1 / (Mw w^2)).
    """
    omega = 2 * np.pi * frequencies(frequency)
    w = vehicle.wheel_dofs
    om = omega[:, None, None]
    dyn = vehicle.stiffness + 1j * om * vehicle.damping - om**2 * vehicle.mass
    return np.linalg.inv(dyn)[:, w[:, None], w[None, :]]


def roughness_forces(
    rail_receptance: np.ndarray,
    vehicle_receptance: np.ndarray,
    contact_stiffness: ArrayLike,
    delays: ArrayLike,
    frequency: ArrayLike,
) -> np.ndarray:
    """Wheel-rail forces per unit roughness amplitude at the leading wheelset [N/m].

    Solves ``(A_c + H_v + A_r) F = -r`` with ``A_c = diag(1 / k_H)`` and
    ``r_j = exp(-i w tau_j)``.

    Parameters
    ----------
    rail_receptance : ndarray, shape (nf, nw, nw)
        Rail receptances between the wheel positions [m/N].
    vehicle_receptance : ndarray, shape (nf, nw, nw)
        Wheel receptances of the vehicle [m/N].
    contact_stiffness : array_like, shape (nw,)
        Linearised Hertz stiffness of each wheelset [N/m].
    delays : array_like, shape (nw,)
        Time after the leading wheelset at which each wheelset passes a point [s].
    frequency : array_like, shape (nf,)
        Frequencies [Hz].

    Returns
    -------
    ndarray, shape (nf, nw)
        Contact forces (compression positive) per unit roughness [N/m].
    """
    omega = 2 * np.pi * frequencies(frequency)
    k_h = np.asarray(contact_stiffness, dtype=float)
    system = rail_receptance + vehicle_receptance + np.diag(1.0 / k_h)[None]
    rhs = -np.exp(-1j * omega[:, None] * np.asarray(delays, dtype=float)[None, :])
    return np.linalg.solve(system, rhs[..., None])[..., 0]
