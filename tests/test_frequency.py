"""Physics-first tests of the frequency-domain model (harmonic track, vehicle, contact).

Every test states its reference and its tolerance.  Conventions as in the module:
harmonic time dependence e^{i omega t}, displacements and forces positive downward.

Track references
    * the per-metre two-mass system (an exact identity for the total invert force of a
      free-ended FE track with continuous layers, test group 1);
    * the infinite double beam / Winkler beam of :mod:`slabtrack.analytic`
      (closed-form receptances, test group 2);
    * Maxwell-Betti reciprocity (symmetric dynamic stiffness, group 3);
    * the Hermite quadrature of the invert force density (group 4).
Vehicle and contact references
    * a free rigid mass, -1/(M omega^2), and the free-body (rigid bounce + pitch) limit
      of the 10-DOF vehicle (group 5);
    * the closed-form single-wheelset roughness force (group 6);
    * the single-degree-of-freedom isolator (sqrt(2) f0 crossover, group 7).
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse.linalg as spla

import slabtrack
from slabtrack import analytic, validation
from slabtrack.contact import linearised_stiffness
from slabtrack.isolation.response import track_response
from slabtrack.isolation.two_mass import (
    natural_frequencies,
    slab_frequency,
    two_mass_transmissibility,
)
from slabtrack.isolation.vehicle_response import roughness_forces, vehicle_receptance
from slabtrack.track import assemble_track
from slabtrack.vehicle import build_vehicle


def config(**overrides):
    """The paper preset (base-case track data) with dotted-key overrides.

    ``vehicle.model = wheelset`` unless given, so that short tracks validate (the
    10-DOF train does not fit on a 10 m track); the track matrices do not depend on it.
    """
    updates = {"vehicle.model": "wheelset"}
    updates.update({key.replace("__", "."): value for key, value in overrides.items()})
    return slabtrack.load_config(overrides=updates)


def rel(a, b):
    """Elementwise relative difference |a - b| / |b|."""
    return np.abs(np.asarray(a) - np.asarray(b)) / np.abs(np.asarray(b))


# --------------------------------------------------------------------------------------------
# 1. Total invert force = per-metre two-mass system (exact identity)
# --------------------------------------------------------------------------------------------

F_IDENTITY = np.linspace(0.5, 300.0, 200)

IDENTITY_CASES = {
    "L10_l1": ({"track__length": 10, "track__element_length": 1.0}, [5.0, 0.3, 4.5, 9.7]),
    "L10_l0.5": ({"track__length": 10, "track__element_length": 0.5}, [5.0, 0.1, 3.3]),
    "L50_l0.5": ({"track__length": 50, "track__element_length": 0.5}, [25.0, 0.2, 12.37]),
    "L51_l0.3": ({"track__length": 51, "track__element_length": 0.3}, [25.5, 0.05, 12.37]),
    "L50_segmented6": (
        {"track__length": 50, "slab__segment_length": 6.0},
        [25.0, 0.2, 12.37, 24.0],  # 24.0: on a slab joint
    ),
    "L50_direct_fixation": (
        {"track__length": 50, "track__type": "direct_fixation"},
        [25.0, 0.2, 12.37],
    ),
    "L10_direct_fixation_l0.3": (
        {"track__length": 9.9, "track__element_length": 0.3, "track__type": "direct_fixation"},
        [4.95, 0.1, 7.77],
    ),
}


@pytest.mark.parametrize("case", IDENTITY_CASES, ids=list(IDENTITY_CASES))
def test_total_invert_force_is_two_mass_system_exactly(case):
    r"""Free ends, continuous layers: F_inv / F = two-mass transmissibility to 1e-8 relative.

    Why it is exact (not an approximation improving with the mesh): add up the
    translational rows of the FE equations, i.e. multiply them by the rigid translation
    vector t of each beam (1 on every w DOF, 0 on every theta DOF).

    * A rigid translation is a zero-energy mode of every Euler-Bernoulli element, so
      t^T K_beam = 0 (bending stiffness drops out; at a slab joint each segment
      translates rigidly on its own, still zero energy).
    * The consistent mass and layer matrices integrate the Hermite interpolant exactly,
      and t interpolates w = 1 exactly, so t^T M u = m \int w dx and
      t^T S u = \int w dx: with W_j = \int w_j dx the inertia and layer terms are
      -omega^2 m_j W_j and z_j (W_1 - W_2), z_2 W_2.
    * The Hermite w-shape functions sum to 1 at every point (N_1 + N_3 = 1), so a
      unit point force anywhere (on a node, between nodes, near an end) contributes
      exactly 1.

    Hence (-omega^2 m1 + z1) W1 - z1 W2 = 1, -z1 W1 + (-omega^2 m2 + z1 + z2) W2 = 0,
    F_inv = z2 W2: the per-metre two-mass system whatever the mesh, the track length and
    the force position.  Only rounding separates the two (measured <= 3e-11).
    Reference: module notes of slabtrack.isolation.two_mass; tolerance 1e-8 relative.
    """
    overrides, positions = IDENTITY_CASES[case]
    cfg = config(**overrides)
    response = track_response(cfg, F_IDENTITY, positions)
    expected = two_mass_transmissibility(cfg, F_IDENTITY)
    assert response.invert_force.shape == (F_IDENTITY.size, len(positions))
    assert np.max(rel(response.invert_force, expected[:, None])) < 1e-8


NOT_EXACT_CASES = {
    "discrete_bearings": {"bearings__layout": "discrete"},
    "discrete_pads": {"pads__layout": "discrete"},
    "pinned_ends": {"track__ends": "pinned"},
    "clamped_ends": {"track__ends": "clamped"},
    "direct_fixation_discrete_pads": {
        "track__type": "direct_fixation",
        "pads__layout": "discrete",
    },
}


@pytest.mark.parametrize("case", NOT_EXACT_CASES, ids=list(NOT_EXACT_CASES))
def test_two_mass_identity_fails_without_its_assumptions(case):
    """Discrete supports or constrained ends break the identity: deviation > 1e-3 somewhere.

    Discrete springs sum k s w(x_i) instead of k \\int w dx; pinned or clamped ends take
    part of the load into end reactions that are not bearing forces.  The deviation is
    orders of magnitude above the 1e-8 tolerance of the exact test (measured 0.18 to
    5.2, near 280 Hz where the net invert force is small), which shows that test can fail.
    """
    cfg = config(track__length=50, **NOT_EXACT_CASES[case])
    response = track_response(cfg, F_IDENTITY, [25.0, 12.37])
    expected = two_mass_transmissibility(cfg, F_IDENTITY)
    assert np.max(rel(response.invert_force, expected[:, None])) > 1e-3


# --------------------------------------------------------------------------------------------
# 2. Long damped track vs the infinite double beam / Winkler beam
# --------------------------------------------------------------------------------------------

F_INFINITE = np.geomspace(2.0, 250.0, 60)


def _base_case_beam():
    cfg = config()
    beam = validation.double_beam(cfg)
    assert (beam.rail_bending_stiffness, beam.rail_mass) == (6.65e6, 60.34)
    assert (beam.pad_stiffness, beam.pad_damping) == (40e6, 6.3e3)
    assert (beam.slab_bending_stiffness, beam.slab_mass) == pytest.approx((233.3e6, 3500.0))
    assert (beam.bearing_stiffness, beam.bearing_damping) == (50e6, 41.8e3)
    return beam


def test_rail_receptance_matches_infinite_double_beam():
    r"""Floating slab, 400 m, 0.5 m elements, free ends, force and response at mid-track.

    Reference: :func:`slabtrack.analytic.double_beam_receptance` (infinite double beam,
    paper base case EI1 = 6.65e6, m1 = 60.34, k1 = 40e6, c1 = 6.3e3, EI2 = 233.3e6,
    m2 = 3500, k2 = 50e6, c2 = 41.8e3).  Tolerance: 2 % in |alpha| and 1 degree in phase
    at each of 60 log-spaced frequencies 2-250 Hz.

    Measured (mesh/length study): worst 0.12 % in magnitude (near 50-80 Hz), 0.07 deg.
    200 m gives 1.2 % (at 41 Hz: waves reflected by the free ends, weakly damped just
    above the slab frequency), 100 m 5.6 %, 50 m 20 %; 1 m elements give 1.8 % at
    250 Hz (rail wavelength ~ 2.4 m there), so the 0.5 m mesh is needed at 400 m.
    """
    beam = _base_case_beam()
    cfg = config(track__length=400, track__element_length=0.5)
    fe = track_response(cfg, F_INFINITE, [200.0]).rail[:, 0, 0]
    exact = analytic.double_beam_receptance(beam, F_INFINITE).rail
    assert np.max(np.abs(np.abs(fe) / np.abs(exact) - 1)) < 0.02
    assert np.max(np.abs(np.angle(fe / exact, deg=True))) < 1.0
    # the receptance is not trivially small or constant over the band
    assert np.ptp(np.abs(exact)) > 0.5 * np.max(np.abs(exact))


def test_slab_receptance_matches_infinite_double_beam():
    """Slab deflection under the rail force, 800 m, 0.5 m elements, mid-track.

    Reference: ``double_beam_receptance(...).slab`` at x = 0.  Tolerance 3 % in magnitude
    and 3 degrees in phase, 60 log-spaced points 2-250 Hz.  The slab needs a longer track
    than the rail: its bending waves are damped only by the bearings, decay rate
    c2 / (2 m2) = 6 1/s, while their group velocity reaches ~1100 m/s at 200 Hz, so the
    end reflections decay by only exp(-sigma L / c_g).  Measured: 1.7 % and 1.7 deg
    (at 230-250 Hz, where the slab response is 1e-3 of the rail's); 400 m gives 13 %.
    """
    beam = _base_case_beam()
    cfg = config(track__length=800, track__element_length=0.5)
    fe = track_response(cfg, F_INFINITE, [400.0]).slab[:, 0, 0]
    exact = analytic.double_beam_receptance(beam, F_INFINITE).slab
    assert np.max(np.abs(np.abs(fe) / np.abs(exact) - 1)) < 0.03
    assert np.max(np.abs(np.angle(fe / exact, deg=True))) < 3.0


def test_rail_receptance_direct_fixation_matches_winkler_beam():
    """Direct fixation, 200 m, 0.5 m elements, free ends, mid-track.

    Reference: :func:`slabtrack.analytic.winkler_beam_receptance` (generalised Hetenyi
    solution; rail EI1, m1 on the pads k1, c1 on a rigid base).  Tolerance 2 % in
    magnitude and 1 degree in phase, 60 log-spaced points 2-250 Hz.  Measured: 0.11 %
    and 0.01 deg (worst at 250 Hz, a mesh effect: 0.25 m elements give 0.01 %).
    """
    cfg = config(track__length=200, track__element_length=0.5, track__type="direct_fixation")
    fe = track_response(cfg, F_INFINITE, [100.0]).rail[:, 0, 0]
    exact = analytic.winkler_beam_receptance(
        cfg.rail.bending_stiffness, cfg.rail.mass, cfg.pads.stiffness, cfg.pads.damping,
        F_INFINITE,
    )  # fmt: skip
    assert np.max(np.abs(np.abs(fe) / np.abs(exact) - 1)) < 0.02
    assert np.max(np.abs(np.angle(fe / exact, deg=True))) < 1.0
    assert track_response(cfg, F_INFINITE[:3], [100.0]).slab is None


def test_short_track_is_not_infinite():
    """Control: a 50 m floating slab track deviates from the infinite beam by > 5 %.

    (Measured 20 % at 23 Hz, the slab bouncing on the bearings: a finite slab is a
    rigid-body resonator there.)  Shows the 2 % comparison discriminates.
    """
    cfg = config(track__length=50, track__element_length=0.5)
    fe = track_response(cfg, F_INFINITE, [25.0]).rail[:, 0, 0]
    exact = analytic.double_beam_receptance(validation.double_beam(cfg), F_INFINITE).rail
    assert np.max(np.abs(np.abs(fe) / np.abs(exact) - 1)) > 0.05


# --------------------------------------------------------------------------------------------
# 3. Reciprocity
# --------------------------------------------------------------------------------------------


def test_rail_transfer_receptance_is_reciprocal():
    """alpha(x_a, x_b) = alpha(x_b, x_a): Maxwell-Betti, the dynamic stiffness
    K + i omega C - omega^2 M is complex symmetric.

    Track with discrete pads (0.6 m), discrete bearings (1 m), a slab in 6 m segments,
    positions between nodes and on a slab joint.  Tolerance 1e-10 relative (rounding of
    one banded LU solve; measured 1.3e-12).  The transfer terms are checked to be far from
    zero relative to the point receptances, so the test compares real numbers.
    """
    cfg = config(
        track__length=60, track__element_length=0.5, slab__segment_length=6.0,
        pads__layout="discrete", bearings__layout="discrete",
    )  # fmt: skip
    x = [13.37, 17.9, 24.0, 30.25]
    f = np.geomspace(1.0, 300.0, 40)
    alpha = track_response(cfg, f, x).rail  # (nf, response, force)
    swapped = np.swapaxes(alpha, 1, 2)
    assert np.max(np.abs(alpha - swapped) / np.abs(alpha)) < 1e-10
    # response positions given separately: the same matrix
    alpha2 = track_response(cfg, f, x[:2], x[2:]).rail  # response at x[2:], force at x[:2]
    np.testing.assert_allclose(alpha2, alpha[:, 2:, :2], rtol=1e-12)
    # non-trivial: a 4.5 m transfer receptance is a sizeable fraction of the point one
    assert np.max(np.abs(alpha[:, 0, 1]) / np.abs(alpha[:, 0, 0])) > 0.1


# --------------------------------------------------------------------------------------------
# 4. Invert force density
# --------------------------------------------------------------------------------------------


def _end_slopes(cfg, track, x, frequency):
    """End slopes (theta_0, theta_N) of the beam standing on the invert, by a direct
    sparse solve (independent of the banded solve of track_response)."""
    if track.has_slab:
        d0, dn = track.slab_dofs[0, 1], track.slab_dofs[-1, 3]
    else:
        d0, dn = track.rail_dofs[0, 1], track.rail_dofs[-1, 1]
    rhs = track.point_vector(x).astype(complex)
    out = []
    for omega in 2 * np.pi * np.atleast_1d(frequency):
        dyn = (track.stiffness + 1j * omega * track.damping - omega**2 * track.mass).tocsc()
        u = spla.spsolve(dyn, rhs)
        out.append((u[d0], u[dn]))
    return np.array(out)


DENSITY_CONTINUOUS = {
    "slab_L50": {"track__length": 50},
    "slab_L10_l1": {"track__length": 10, "track__element_length": 1.0},
    "direct_fixation_L50": {"track__length": 50, "track__type": "direct_fixation"},
    "direct_fixation_L9.9_l0.3": {
        "track__length": 9.9,
        "track__element_length": 0.3,
        "track__type": "direct_fixation",
    },
}


@pytest.mark.parametrize("case", DENSITY_CONTINUOUS, ids=list(DENSITY_CONTINUOUS))
def test_density_trapezoid_plus_end_correction_is_exact(case):
    r"""Continuous support layer: trapezoid on the nodes + (l^2/12)(theta_0 - theta_N) z
    equals the total invert force, to 1e-10 relative.

    For a Hermite cubic on one element
    \int_0^l w dx = (l/2)(w_0 + w_1) + (l^2/12)(theta_0 - theta_1), so on a continuous beam
    the trapezoid on the nodes misses only the end term (interior slopes cancel).  The
    density is z w(node) (z = k + i omega c of the layer), the total z \int w dx.  The end
    slopes come from an independent sparse solve.  Frequencies 0.5-300 Hz, force at
    mid-track and 1.3 m from an end.  Measured ~1e-14.
    """
    cfg = config(**DENSITY_CONTINUOUS[case])
    track = assemble_track(cfg)
    f = np.geomspace(0.5, 300.0, 25)
    positions = [cfg.track.length / 2, 1.3]
    response = track_response(cfg, f, positions, track=track, density=True)
    np.testing.assert_array_equal(response.invert_x, track.node_x)
    trapezoid = np.trapezoid(response.invert_force_density, response.invert_x, axis=1)
    if track.has_slab:
        k, c = cfg.bearings.stiffness, cfg.bearings.damping
    else:
        k, c = cfg.pads.stiffness, cfg.pads.damping
    z = k + 2j * np.pi * f * c
    le = cfg.track.element_length
    for j, x in enumerate(positions):
        theta = _end_slopes(cfg, track, x, f)
        corrected = trapezoid[:, j] + z * le**2 / 12 * (theta[:, 0] - theta[:, 1])
        assert np.max(rel(corrected, response.invert_force[:, j])) < 1e-10


@pytest.mark.parametrize(
    ("overrides", "f_max", "tol"),
    [
        ({"track__length": 50}, 15.0, 1e-5),
        ({"track__length": 50, "track__type": "direct_fixation"}, 100.0, 1e-9),
    ],
    ids=["floating_slab_below_f0", "direct_fixation_below_cut_on"],
)
def test_density_trapezoid_alone_below_cut_on(overrides, f_max, tol):
    """Plain trapezoid of the density = total invert force, on a 50 m free track with the
    force at mid-track, below the cut-on of the beam on the invert.

    Below cut-on (slab on bearings: f0 ~ 19 Hz; rail on pads: sqrt(k1/m1)/2pi = 130 Hz)
    the waves are evanescent, so the ends 25 m away barely rotate and the missed end term
    (l^2/12)(theta_0 - theta_N) is tiny.  Tolerances: 1e-5 (slab, measured 4e-7: the
    stiff slab decays slowly, over ~10 m) and 1e-9 (rail, measured 4e-11).  Above cut-on
    the waves reach the ends and the plain trapezoid is off by percent (measured 22 % on
    the slab track at high frequency, where the net invert force is small), which is why
    the exact test above carries the end correction.
    """
    cfg = config(**overrides)
    f = np.geomspace(0.5, f_max, 20)
    response = track_response(cfg, f, [25.0], density=True)
    trapezoid = np.trapezoid(response.invert_force_density[:, :, 0], response.invert_x, axis=1)
    assert np.max(rel(trapezoid, response.invert_force[:, 0])) < tol


DENSITY_DISCRETE = {
    "discrete_bearings": ({"bearings__layout": "discrete"}, "bearings"),
    "discrete_everything_segmented": (
        {"bearings__layout": "discrete", "pads__layout": "discrete", "slab__segment_length": 6.0},
        "bearings",
    ),
    "discrete_bearings_offset_0.3_spacing_1.2": (
        {"bearings__layout": "discrete", "bearings__spacing": 1.2, "bearings__offset": 0.3},
        "bearings",
    ),
    "direct_fixation_discrete_pads": (
        {"track__type": "direct_fixation", "pads__layout": "discrete"},
        "pads",
    ),
}


@pytest.mark.parametrize("case", DENSITY_DISCRETE, ids=list(DENSITY_DISCRETE))
def test_density_of_discrete_supports_sums_to_total(case):
    """Discrete supports: the density is per metre at each support, so its sum times the
    spacing is the total invert force, exactly (each support is a spring k s and dashpot
    c s at x_i).  Tolerance 1e-10 relative (measured ~1e-15); the positions are the
    configured supports, offset + i spacing.
    """
    overrides, layer = DENSITY_DISCRETE[case]
    cfg = config(track__length=50, **overrides)
    section = getattr(cfg, layer)
    f = np.geomspace(0.5, 300.0, 30)
    response = track_response(cfg, f, [25.0, 1.3, 12.37], density=True)
    first = section.spacing / 2 if section.offset == "auto" else section.offset
    np.testing.assert_allclose(response.invert_x[0], first)
    np.testing.assert_allclose(np.diff(response.invert_x), section.spacing)
    assert response.invert_x[-1] <= cfg.track.length
    total = response.invert_force_density.sum(axis=1) * section.spacing
    assert np.max(rel(total, response.invert_force)) < 1e-10


def test_density_is_none_unless_asked():
    cfg = config(track__length=10, track__element_length=1.0)
    response = track_response(cfg, [10.0], [5.0])
    assert response.invert_x is None and response.invert_force_density is None


# --------------------------------------------------------------------------------------------
# 5. Vehicle receptance
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("count", [1, 3])
def test_wheelset_vehicle_receptance_is_free_mass(count):
    """vehicle.model = wheelset: H = -1/(Mw omega^2) I exactly (a free unsprung mass;
    a train of them is uncoupled).  Tolerance 1e-14 relative, off-diagonals exactly 0."""
    cfg = config(vehicle__count=count, vehicle__spacing=20.0, track__length=100)
    vehicle = build_vehicle(cfg)
    f = np.geomspace(0.5, 2000.0, 50)
    h = vehicle_receptance(vehicle, f)
    omega = 2 * np.pi * f
    assert h.shape == (f.size, count, count)
    expected = -1.0 / (cfg.vehicle.wheelset_mass * omega**2)
    for j in range(count):
        assert np.max(rel(h[:, j, j], expected)) < 1e-14
    assert np.all(h[:, ~np.eye(count, dtype=bool)] == 0)


def test_manchester_wheel_receptance_tends_to_free_wheelset():
    r"""10-DOF vehicle, 500-1000 Hz: each wheel point receptance -> -1/(Mw omega^2).

    Above the primary-suspension resonance the bogie is blocked and the wheelset hangs on
    z_p = Kp + i omega Cp; H_jj ~ 1/(-Mw omega^2 + z_p), so the relative deviation from the
    free mass is ~ |z_p| / (Mw omega^2) (1.4e-3 at 500 Hz, mostly Cp / (Mw omega)).
    Tolerance: 2 |z_p| / (Mw omega^2) at each frequency, and the deviation must decrease
    with frequency (roughly as 1/f: ratio 500 Hz / 1000 Hz between 1.5 and 2.5).
    Off-diagonal (wheel-to-wheel) terms < 1e-4 of the diagonal: they pass through
    the bogie (second order in z_p / (Mw omega^2)).
    """
    cfg = config(vehicle__model="manchester")
    v = cfg.vehicle
    vehicle = build_vehicle(cfg)
    f = np.array([500.0, 700.0, 1000.0])
    omega = 2 * np.pi * f
    h = vehicle_receptance(vehicle, f)
    assert h.shape == (3, 4, 4)
    free = -1.0 / (v.wheelset_mass * omega**2)
    bound = (
        2
        * np.abs(v.primary_stiffness + 1j * omega * v.primary_damping)
        / (v.wheelset_mass * omega**2)
    )
    deviation = np.array([rel(h[:, j, j], free) for j in range(4)])  # (4, nf)
    assert np.all(deviation < bound[None, :])
    assert np.all(deviation > 1e-6)  # not identically the free mass
    ratio = deviation[:, 0] / deviation[:, -1]
    assert np.all((ratio > 1.5) & (ratio < 2.5))
    off = ~np.eye(4, dtype=bool)
    assert np.max(np.abs(h[:, off]) / np.abs(free)[:, None]) < 1e-4


def test_manchester_receptance_symmetric_and_free_body_limit():
    r"""10-DOF vehicle at low frequency.

    * Reciprocity: H = H^T (symmetric M, C, K), 0.2-20 Hz, to 1e-10 relative to max |H|.
    * Free-body limit: the vehicle is not attached to the ground, and the secondary
      suspension acts at the bogie centres, so it has four rigid-body modes: bounce, pitch
      of the whole vehicle, and the pitch of each bogie with its wheelsets (DOF order
      Zc, phic, Zt1, phit1, Zt2, phit2, Zw1..4; displacement at x is Z + x phi).  As
      omega -> 0 these dominate: omega^2 H -> -Phi_w (Phi^T M Phi)^-1 Phi_w^T, Phi the
      modes written out below (K Phi = 0 is checked).  At 1 mHz the elastic modes
      (>= ~1 Hz) contribute ~ (f / f_n)^2 ~ 1e-6; tolerance 1e-4 relative to the largest
      entry.  In particular the bounce term is 1 / M_tot with M_tot = 4 x axle load.
    """
    cfg = config(vehicle__model="manchester")
    v = cfg.vehicle
    vehicle = build_vehicle(cfg)
    f = np.geomspace(0.2, 20.0, 30)
    h = vehicle_receptance(vehicle, f)
    scale = np.max(np.abs(h), axis=(1, 2))[:, None, None]
    assert np.max(np.abs(h - np.swapaxes(h, 1, 2)) / scale) < 1e-10
    assert np.max(np.abs(h[:, 0, 3]) / scale[:, 0, 0]) > 1e-3  # coupled, not diagonal

    lc, lt = v.bogie_semi_spacing, v.semi_wheelbase
    x = np.array([lc + lt, lc - lt, -lc + lt, -lc - lt])
    np.testing.assert_allclose(vehicle.wheel_offsets, x)
    bounce = np.array([1, 0, 1, 0, 1, 0, 1, 1, 1, 1], dtype=float)
    pitch = np.array([0, 1, lc, 1, -lc, 1, *x])
    bogie1 = np.array([0, 0, 0, 1, 0, 0, lt, -lt, 0, 0])
    bogie2 = np.array([0, 0, 0, 0, 0, 1, 0, 0, lt, -lt])
    phi = np.stack([bounce, pitch, bogie1, bogie2], axis=1)
    assert np.max(np.abs(vehicle.stiffness @ phi)) < 1e-9 * np.max(np.abs(vehicle.stiffness))
    assert np.max(np.abs(vehicle.damping @ phi)) < 1e-9 * np.max(np.abs(vehicle.damping))
    assert (bounce @ vehicle.mass @ bounce) == pytest.approx(4 * v.axle_load)
    w = vehicle.wheel_dofs
    expected = -phi[w] @ np.linalg.solve(phi.T @ vehicle.mass @ phi, phi[w].T)
    f0 = 1e-3
    h0 = vehicle_receptance(vehicle, f0)[0] * (2 * np.pi * f0) ** 2
    assert np.max(np.abs(h0 - expected)) < 1e-4 * np.max(np.abs(expected))


# --------------------------------------------------------------------------------------------
# 6. Roughness forces
# --------------------------------------------------------------------------------------------


def _hertz(cfg):
    from slabtrack.contact import axle_coefficient

    return linearised_stiffness(axle_coefficient(cfg.contact), cfg.vehicle.static_axle_force)


def test_single_wheelset_on_rigid_rail_closed_form():
    r"""One free wheelset on a rigid rail (alpha_r = 0): F = -r / (1/k_H - 1/(Mw omega^2)).

    Thompson (2009) ch. 11: the contact spring in series with the wheel mobility.  Exact
    to 1e-13; with a delay tau the roughness seen is r e^{-i omega tau}, so F is
    multiplied by e^{-i omega tau} and |F| unchanged.  Physical sanity: below the
    wheel-on-contact-spring resonance sqrt(k_H / Mw) / 2pi the force is ~ Mw omega^2 r
    (mass-controlled), far above it -> -k_H r (the wheel stands still).
    """
    cfg = config()
    k_h = _hertz(cfg)
    mw = cfg.vehicle.wheelset_mass
    assert 1e9 < k_h < 3e9  # a plausible linearised Hertz stiffness of a wheelset
    f = np.geomspace(1.0, 5000.0, 80)
    omega = 2 * np.pi * f
    h_v = vehicle_receptance(build_vehicle(cfg), f)
    zero = np.zeros_like(h_v)
    force = roughness_forces(zero, h_v, [k_h], [0.0], f)
    expected = -1.0 / (1.0 / k_h - 1.0 / (mw * omega**2))
    assert force.shape == (f.size, 1)
    assert np.max(rel(force[:, 0], expected)) < 1e-13

    tau = 0.0137
    delayed = roughness_forces(zero, h_v, [k_h], [tau], f)
    np.testing.assert_allclose(np.abs(delayed), np.abs(force), rtol=1e-13)
    np.testing.assert_allclose(delayed[:, 0], force[:, 0] * np.exp(-1j * omega * tau), rtol=1e-12)

    f_res = np.sqrt(k_h / mw) / (2 * np.pi)
    low = f < f_res / 30
    np.testing.assert_allclose(force[low, 0], mw * omega[low] ** 2, rtol=2e-3)
    f_high = [1e5]  # Mw omega^2 / k_H ~ 3e5
    h_high = vehicle_receptance(build_vehicle(cfg), f_high)
    high = roughness_forces(np.zeros_like(h_high), h_high, [k_h], [0.0], f_high)
    assert rel(high[0, 0], -k_h) < 1e-4


def test_two_distant_wheelsets_on_stiff_track_are_independent():
    r"""Two wheelsets 40 m apart on a direct-fixation track (rail on pads on a rigid base).

    Below the rail's cut-on sqrt(k1 / m1) / 2pi = 130 Hz the rail waves are evanescent,
    decaying as exp(-beta x) with beta ~ (k1 / 4 EI1)^(1/4) ~ 1.1 1/m: over 40 m the rail
    transfer receptance is ~ e^-40 of the point one, so each contact force equals the
    single-wheelset force on the same track (own point receptance only).  Tolerance 1e-6
    relative, 5-100 Hz.  The trailing force carries its delay:
    F_2 / F_1 = e^{-i omega tau} (same point receptances, to 1e-6; the two wheels are
    placed symmetrically about mid-track).
    Control, showing the coupled solve is used: above cut-on (200-300 Hz) propagating
    rail waves couple the wheelsets (measured 17 %); the test asks > 1e-3.
    """
    cfg = config(track__length=120, track__element_length=0.5, track__type="direct_fixation",
                 vehicle__count=2, vehicle__spacing=40.0)  # fmt: skip
    k_h = _hertz(cfg)
    x = np.array([80.0, 40.0])  # leading wheelset first, symmetric about 60 m
    delays = (x[0] - x) / 20.0  # 20 m/s

    def forces(f):
        a_r = track_response(cfg, f, x).rail
        h_v = vehicle_receptance(build_vehicle(cfg), f)
        both = roughness_forces(a_r, h_v, [k_h, k_h], delays, f)
        alone = np.stack([
            roughness_forces(a_r[:, j:j + 1, j:j + 1], h_v[:, j:j + 1, j:j + 1], [k_h],
                             [delays[j]], f)[:, 0]
            for j in range(2)
        ], axis=1)  # fmt: skip
        return both, alone

    low = np.geomspace(5.0, 100.0, 20)
    both, alone = forces(low)
    assert np.max(rel(both, alone)) < 1e-6
    np.testing.assert_allclose(both[:, 1] / both[:, 0], np.exp(-2j * np.pi * low * delays[1]),
                               rtol=1e-6)  # fmt: skip
    high = np.linspace(200.0, 300.0, 11)
    both, alone = forces(high)
    assert np.max(rel(both, alone)) > 1e-3


# --------------------------------------------------------------------------------------------
# 7. Natural frequencies and transmissibility
# --------------------------------------------------------------------------------------------


def test_base_case_slab_frequency():
    """Base case f0 = 18.86 Hz: the lower root of the two-mass system
    det([[k1 - m1 w^2, -k1], [-k1, k1 + k2 - m2 w^2]]) = 0, solved here by the quadratic
    formula (independent of the eigensolver), to 1e-10; within 1 % of sqrt(k2 / m2) / 2pi
    = 19.02 Hz (the slab alone on its bearings), and, by Rayleigh's principle (the pad
    flexibility can only lower it), just below sqrt(k2 / (m1 + m2)) / 2pi = 18.861 Hz
    (rail and slab rigidly joined).  Direct fixation: sqrt(k1 / m1) / 2pi = 129.6 Hz."""
    cfg = config()
    m1, k1, m2, k2 = cfg.rail.mass, cfg.pads.stiffness, cfg.slab.mass, cfg.bearings.stiffness
    # (m1 m2) w^4 - (k1 m2 + (k1 + k2) m1) w^2 + k1 k2 = 0
    a, b, c = m1 * m2, -(k1 * m2 + (k1 + k2) * m1), k1 * k2
    disc = np.sqrt(b * b - 4 * a * c)
    roots = np.sort(np.sqrt(np.array([2 * c / (-b + disc), (-b + disc) / (2 * a)]))) / (2 * np.pi)
    f0 = slab_frequency(cfg)
    assert f0 == pytest.approx(18.86, abs=0.005)
    np.testing.assert_allclose(natural_frequencies(cfg), roots, rtol=1e-10)
    assert f0 == pytest.approx(np.sqrt(k2 / m2) / (2 * np.pi), rel=0.01)
    assert f0 < np.sqrt(k2 / (m1 + m2)) / (2 * np.pi) < np.sqrt(k2 / m2) / (2 * np.pi)
    df = config(track__type="direct_fixation")
    np.testing.assert_allclose(natural_frequencies(df), [np.sqrt(k1 / m1) / (2 * np.pi)])


@pytest.mark.parametrize("track_type", ["floating_slab", "direct_fixation"])
def test_lightly_damped_transmissibility_peaks_at_natural_frequencies(track_type):
    """With the damping divided by 1000, |T| peaks within 1 % (and within 0.1 %) of each
    natural frequency (resonance of the per-metre system; a fine 0.001 Hz grid).  Also
    T(0) = 1 (static load all reaches the invert)."""
    cfg = config(track__type=track_type, pads__damping=6.3, bearings__damping=41.8)
    for fn in natural_frequencies(cfg):
        f = np.arange(0.8 * fn, 1.2 * fn, 1e-3)
        t = np.abs(two_mass_transmissibility(cfg, f))
        peak = f[np.argmax(t)]
        assert peak == pytest.approx(fn, rel=1e-3)
        assert t.max() > 100  # a sharp resonance
    assert two_mass_transmissibility(cfg, 1e-9) == pytest.approx(1.0, abs=1e-9)


@pytest.mark.parametrize("damping", [0.0, 41.8e3, 400e3])
def test_rigid_mass_limit_isolates_above_sqrt2_f0(damping):
    """Rigid-mass limit (k1 -> 1e14: rail welded to slab, c1 = 0): the single-degree-of-
    freedom isolator T = z2 / (z2 - (m1 + m2) w^2).  Classical result (Den Hartog,
    Mechanical Vibrations): |T| = 1 at sqrt(2) f0 for every damping, |T| > 1 below,
    |T| < 1 above.  f0 = slab_frequency -> sqrt(k2 / (m1 + m2)) / 2pi (to 1e-8).
    Tolerance on |T(sqrt 2 f0)| = 1: 1e-6 (the finite k1 leaves ~ m w^2 / k1 ~ 2e-8;
    measured 1.8e-8).  A larger k1 makes eigh lose the small eigenvalue to rounding.
    """
    cfg = config(pads__stiffness=1e14, pads__damping=0.0, bearings__damping=damping)
    m, k2 = cfg.rail.mass + cfg.slab.mass, cfg.bearings.stiffness
    f0 = slab_frequency(cfg)
    assert f0 == pytest.approx(np.sqrt(k2 / m) / (2 * np.pi), rel=1e-8)
    cross = np.sqrt(2) * f0
    assert abs(two_mass_transmissibility(cfg, cross)) == pytest.approx(1.0, abs=1e-6)
    below = np.linspace(0.01, 0.999, 100) * cross
    above = np.geomspace(1.001, 100.0, 200) * cross
    assert np.all(np.abs(two_mass_transmissibility(cfg, below)) > 1)
    assert np.all(np.abs(two_mass_transmissibility(cfg, above)) < 1)


def test_two_mass_transmissibility_matches_analytic_ground_force():
    """Cross-check of two implementations of the same closed form:
    ``analytic.double_beam_receptance(...).ground_force`` (infinite double beam at
    wavenumber 0) = ``two_mass_transmissibility``, 1e-12 relative, 0.5-300 Hz."""
    cfg = config()
    f = np.geomspace(0.5, 300.0, 50)
    ground = analytic.double_beam_receptance(validation.double_beam(cfg), f).ground_force
    assert np.max(rel(two_mass_transmissibility(cfg, f), ground)) < 1e-12


# --------------------------------------------------------------------------------------------
# 8. Input errors
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "bad",
    [[0.0], [-1.0], [np.nan], [np.inf], [10.0, np.nan], [], [5.0, 0.0]],
    ids=["zero", "negative", "nan", "inf", "one_nan", "empty", "one_zero"],
)
def test_track_response_rejects_bad_frequencies(bad):
    """track_response: frequencies must be finite and > 0 Hz, and at least one given;
    a ValueError naming the frequencies (brief item 8; module docstring)."""
    cfg = config(track__length=10, track__element_length=1.0)
    with pytest.raises(ValueError, match="frequenc"):
        track_response(cfg, bad, [5.0])


# Input checks of the other public functions (found missing by the first version of
# these tests: NaN gave NaN, a negative frequency a silent result).


def _vehicle_call(f):
    vehicle = build_vehicle(config())
    return vehicle_receptance(vehicle, f)


def _roughness_call(f):
    h = -np.full((len(f), 1, 1), 1e-6, dtype=complex)
    return roughness_forces(np.zeros_like(h), h, [1e9], [0.01], f)


def _two_mass_call(f):
    return two_mass_transmissibility(config(), f)


@pytest.mark.filterwarnings("ignore:invalid value encountered:RuntimeWarning")
@pytest.mark.parametrize(
    ("call", "bad"),
    [
        (_vehicle_call, [np.nan]),
        (_vehicle_call, [-10.0]),
        (_vehicle_call, [0.0]),
        (_roughness_call, [np.nan]),
        (_roughness_call, [-10.0]),
        (_roughness_call, [0.0]),
        (_two_mass_call, [np.nan]),
        (_two_mass_call, [-10.0]),
    ],
    ids=[
        "vehicle-nan", "vehicle-negative", "vehicle-zero",
        "roughness-nan", "roughness-negative", "roughness-zero",
        "two_mass-nan", "two_mass-negative",
    ],
)  # fmt: skip
def test_frequency_functions_reject_bad_frequencies(call, bad):
    """Like track_response, the other public functions of the module should reject
    frequencies that are NaN or <= 0 (two_mass_transmissibility: f = 0 is the static
    limit T = 1 and is allowed) with a ValueError naming the frequency."""
    try:
        call(bad)
    except ValueError as exc:
        assert "frequenc" in str(exc).lower(), f"unclear error: {exc!r}"
    else:
        raise AssertionError(f"no ValueError for frequency {bad}")


@pytest.mark.parametrize(
    ("forces", "responses"),
    [([-5.0], None), ([15.0], None), ([5.0], [10.5])],
    ids=["force-before-start", "force-beyond-end", "response-beyond-end"],
)
def test_track_response_rejects_positions_off_the_track(forces, responses):
    """Positions must lie on the track, 0 <= x <= L: expect a ValueError."""
    cfg = config(track__length=10, track__element_length=1.0)
    try:
        track_response(cfg, [10.0], forces, responses)
    except ValueError:
        return
    raise AssertionError(f"no ValueError for positions {forces}, {responses}")


def test_track_responses_are_reused_only_for_the_same_track():
    """A sweep's cases share their reference track: the response is solved once per track
    and inputs (kept read-only), and a change to any track key, or to the inputs, solves
    anew; the vehicle does not enter, nor do the slab and bearings of a direct fixation
    track, which has neither."""
    from slabtrack.isolation import response

    cfg = slabtrack.load_config(preset="paper")
    f, x = np.array([5.0, 40.0, 120.0]), [25.0]
    first = track_response(cfg, f, x)
    assert track_response(cfg.with_updates({"vehicle.axle_load": 20e3}), f, x) is first
    with pytest.raises(ValueError):
        first.rail[0, 0, 0] = 1.0  # read-only: nobody changes what others reuse
    for changed, inputs in (({"bearings.stiffness": 60e6}, (f, x)),
                            ({"slab.thickness": 0.25}, (f, x)), ({}, (f[:2], x)),
                            ({}, (f, [26.0]))):  # fmt: skip
        other = track_response(cfg.with_updates(changed), *inputs)
        assert other is not first
        response._RESPONSES.clear()
        fresh = track_response(cfg.with_updates(changed), *inputs)
        np.testing.assert_array_equal(fresh.rail, other.rail)
    direct = cfg.with_updates({"track.type": "direct_fixation"})
    shared = track_response(direct, f, x)
    for changed in ({"bearings.stiffness": 60e6}, {"slab.thickness": 0.25}):
        assert track_response(direct.with_updates(changed), f, x) is shared
    assert track_response(direct.with_updates({"pads.stiffness": 30e6}), f, x) is not shared
