"""The coupled Newmark solver (theory §6): invariants, convergence, twin paths."""

import numpy as np
import pytest
import scipy.linalg
import scipy.sparse.linalg as spla

import slabtrack
from slabtrack.solver.banded import (
    back_substitution,
    bandwidth,
    cholesky_lower_rows,
    cholesky_rows,
    forward_substitution,
    forward_substitution_decaying,
)
from slabtrack.solver.driver import Simulation, newmark_constants
from slabtrack.solver.grouped import (
    back_grouped_update,
    distinct_rows,
    forward_grouped,
    grouped_band,
    padded_size,
)
from slabtrack.track import assemble_track

from .conftest import COARSE_ROUGH, expect_physics_warnings, small_config


def moving_load_config(**updates):
    base = {
        "vehicle.model": "moving_load",
        "vehicle.loads": [1e5],
        "vehicle.load_offsets": [0.0],
        "vehicle.start_position": 10.0,
        "track.length": 40.0,
    }
    base.update(updates)
    return small_config(**base)


def test_newmark_constants_average_acceleration():
    """beta = 1/4, gamma = 1/2: a1 = 4/dt^2, a2 = 2/dt, a3 = 4/dt, a4 = 1, a5 = 1, a6 = 0."""
    dt = 1e-3
    np.testing.assert_allclose(
        newmark_constants(dt), [4 / dt**2, 2 / dt, 4 / dt, 1.0, 1.0, 0.0], rtol=1e-15
    )


@pytest.mark.parametrize("kernel", ["compiled", "python"])
def test_banded_cholesky_substitutions_match_scipy(kernel):
    """L L^T x = b through our row-storage substitutions equals scipy's dense solve
    (rel 1e-10); the band matvec equals the sparse product (rel 1e-13)."""
    track = assemble_track(small_config(**{"slab.segment_length": 6.0, "track.length": 36.0}))
    a = track.stiffness + 4e6 * track.mass
    bw = bandwidth(a)
    factor = cholesky_rows(a, bw)
    rng = np.random.default_rng(1)
    b = rng.standard_normal(a.shape[0])
    fwd = forward_substitution if kernel == "compiled" else forward_substitution.py_func
    back = back_substitution if kernel == "compiled" else back_substitution.py_func
    y = b.copy()
    fwd(factor, y, y, 0)
    x = np.empty_like(y)
    back(factor, y, x)
    np.testing.assert_allclose(x, scipy.linalg.solve(a.toarray(), b), rtol=1e-10)
    # a forward solve of a vector that starts at row s leaves rows < s alone
    s = 40
    e = np.zeros_like(b)
    e[s] = 1.0
    fwd(factor, e, e, s)
    full = np.zeros_like(b)
    full[s] = 1.0
    fwd(factor, full, full, 0)
    np.testing.assert_allclose(e, full, rtol=0, atol=1e-15 * np.abs(full).max())


GROUPED_TRACKS = {
    # floating slab, 4 DOFs a node, n = 404 (the groups fall on the nodes)
    "slab": {"slab.segment_length": 6.0, "track.length": 36.0},
    # discrete pads and bearings: the groups' blocks differ along the track
    "discrete": {"track.length": 36.0, "pads.layout": "discrete",
                 "bearings.layout": "discrete"},  # fmt: skip
    # a beam invert: 6 DOFs a node, bandwidth 11, the groups straddle the nodes
    "beam-invert": {"track.length": 30.0, "invert.type": "beam"},
    # direct fixation: 2 DOFs a node, bandwidth 3
    "direct-fixation": {"track.length": 30.0, "track.type": "direct_fixation"},
}


@pytest.mark.parametrize("kernel", ["compiled", "python"])
@pytest.mark.parametrize("name", sorted(GROUPED_TRACKS))
def test_grouped_solves_match_their_plain_parts(name, kernel):
    """The step loop's grouped sweeps do what the plain routines do: the forward sweep is
    L^-1 (A v + B a + loads) with scipy's sparse products and the row substitution, the
    back sweep the row back substitution followed by the Newmark update (to rounding:
    1e-13 of each vector's size); the padding slots stay zero."""
    track = assemble_track(small_config(**GROUPED_TRACKS[name]))
    nm = newmark_constants(1e-4)
    keff = track.stiffness + nm[0] * track.mass + nm[1] * track.damping
    bw = bandwidth(keff)
    on_v = nm[2] * track.mass + (1 + nm[4]) * track.damping
    on_a = (1 + nm[3]) * track.mass + nm[5] * track.damping
    rows = cholesky_lower_rows(keff, bw)
    factor = cholesky_rows(keff, bw)
    band = grouped_band(rows, on_v, on_a, track.foundation_stiffness, track.foundation_damping)
    n, size = keff.shape[0], padded_size(keff.shape[0])
    assert size % 4 == 0 and size > n
    fwd = forward_grouped if kernel == "compiled" else forward_grouped.py_func
    back = back_grouped_update if kernel == "compiled" else back_grouped_update.py_func

    rng = np.random.default_rng(3)
    v, a, loads = (np.zeros(size) for _ in range(3))
    for x in (v, a, loads):
        x[:n] = rng.standard_normal(n)
    z = np.full(size, np.nan)  # whatever was there is overwritten
    fwd(band, v, a, loads, z)
    plain = on_v @ v[:n] + on_a @ a[:n] + loads[:n]
    forward_substitution(factor, plain, plain, 0)
    np.testing.assert_allclose(z[:n], plain, rtol=0, atol=1e-13 * np.abs(plain).max())
    assert np.all(z[n:] == 0.0)

    u = np.zeros(size)
    u[:n] = rng.standard_normal(n)
    du_ref = np.zeros(n)
    back_substitution(factor, z[:n].copy(), du_ref)
    a_ref = nm[0] * du_ref - nm[2] * v[:n] - nm[3] * a[:n]
    v_ref = nm[1] * du_ref - nm[4] * v[:n] - nm[5] * a[:n]
    u_ref = u[:n] + du_ref
    biggest, fsum = back(band, z, u, v, a, nm)
    for got, ref in ((z, du_ref), (u, u_ref), (v, v_ref), (a, a_ref)):
        np.testing.assert_allclose(got[:n], ref, rtol=0, atol=1e-13 * np.abs(ref).max())
        assert np.all(got[n:] == 0.0)
    assert biggest == pytest.approx(np.abs(u_ref).max(), rel=1e-13)
    force = track.foundation_stiffness @ u_ref + track.foundation_damping @ v_ref
    assert fsum == pytest.approx(force, rel=1e-12, abs=1e-12 * np.abs(
        track.foundation_stiffness).max() * np.abs(u_ref).max())  # fmt: skip


def test_grouped_tables_do_not_grow_with_the_track():
    """Along a uniform track the groups repeat to the last bit: the same few kinds of
    blocks serve a 40 m and a 400 m track (the tables stay in cache)."""
    counts = []
    for length in (40.0, 400.0):
        track = assemble_track(small_config(**{"track.length": length}))
        nm = newmark_constants(1e-4)
        keff = track.stiffness + nm[0] * track.mass + nm[1] * track.damping
        band = grouped_band(cholesky_lower_rows(keff, bandwidth(keff)), track.mass,
                            track.damping, track.foundation_stiffness,
                            track.foundation_damping)  # fmt: skip
        assert band.kind.shape[0] == padded_size(keff.shape[0]) // 4
        counts.append(band.panel_v.shape[0])
    assert counts[0] == counts[1] < 20


@pytest.mark.parametrize("seed", range(4))
def test_distinct_rows_are_numpy_unique_rows(seed):
    """The sets found over the runs of equal rows are :func:`numpy.unique`'s over all the
    rows (axis 0): the same sets in the same order, each row in the same set, and the first
    row of each set; on rows repeating in runs, recurring later, and all distinct."""
    rng = np.random.default_rng(seed)
    patterns = rng.integers(0, 3, size=(5, 3, 2)).astype(float)
    runs = rng.integers(0, 5, size=40)
    keys = np.concatenate([np.repeat(patterns[[k]], rng.integers(1, 6), axis=0) for k in runs])
    for rows in (keys, keys[:1], rng.normal(size=(30, 3, 2))):
        first, which = distinct_rows(rows)
        sets, numpy_first, numpy_which = np.unique(rows.reshape(len(rows), -1), axis=0,
                                                   return_index=True, return_inverse=True)
        assert np.array_equal(rows.reshape(len(rows), -1)[first], sets)
        assert np.array_equal(first, numpy_first)
        assert np.array_equal(which, numpy_which.ravel())
    assert [len(x) for x in distinct_rows(np.zeros((0, 3, 2)))] == [0, 0]


def test_decaying_forward_substitution_is_exact_to_rounding():
    """A point-load vector y = L^-1 N^T decays away from the load: stopping where
    it is below 1e-20 of its peak changes y.y' and y.z by less than 1e-15."""
    track = assemble_track(small_config(**{"track.length": 120.0}))
    nm = newmark_constants(1e-4)
    a = track.stiffness + nm[0] * track.mass + nm[1] * track.damping
    factor = cholesky_rows(a, bandwidth(a))
    n = a.shape[0]
    e = track.rail_element_dofs[30]
    values = np.array([0.3, 0.01, 0.7, -0.02])
    full = np.zeros(n)
    full[e] = values
    forward_substitution(factor, full, full, int(e.min()))
    cut = np.full(n, np.nan)  # whatever was there before is not read
    start, end = forward_substitution_decaying(factor, cut, e, values, 1e-20)
    assert start == e.min() and end < n // 2  # it did stop early
    cut[:start] = 0.0
    z = np.random.default_rng(0).standard_normal(n)
    np.testing.assert_allclose(cut[start:end], full[start:end], rtol=1e-13, atol=1e-30)
    assert abs(cut[:end] @ z[:end] - full @ z) <= 1e-15 * np.abs(full).max() * np.abs(z).sum()
    assert abs(cut[:end] @ cut[:end] - full @ full) <= 1e-15 * (full @ full)


def test_slow_moving_load_follows_the_static_influence_line():
    """At v = 0.5 m/s inertia and damping forces are negligible: rail deflection at
    mid-track equals the static solution for the load at the same place (rel 2e-4
    of the peak; the quasi-static error is of order c v / k ~ 1e-4)."""
    cfg = moving_load_config(
        **{
            "vehicle.speed": 0.5,
            "solver.duration": 40.0,
            "solver.time_step": 2e-3,
            "output.sample_interval": 0.2,
        }
    )
    res = slabtrack.simulate(cfg)
    track = assemble_track(cfg)
    k = track.stiffness.tocsc()
    sensor = track.point_vector(20.0)
    xs = res.dataset.load_position.values[:, 0]
    static = np.array([sensor @ spla.spsolve(k, 1e5 * track.point_vector(x)) for x in xs])
    dyn = res.dataset.rail_deflection.values[:, 0]
    assert np.abs(dyn - static).max() < 2e-4 * static.max()


def test_one_rail_model_gives_the_same_deflections():
    """theory §1: halving every track value and the vehicle, with one wheel per axle,
    gives the same deflections and half the forces, to 1e-9 of each signal's peak."""
    cfg = small_config(
        **{
            "irregularity.type": "cosine_dip",
            "irregularity.depth": 5e-4,
            "irregularity.length": 2.0,
            "irregularity.position": 22.0,
            "solver.duration": 0.15,
        }
    )
    half = {}
    for section, keys in {
        "rail": ["bending_stiffness", "mass"],
        "pads": ["stiffness", "damping"],
        "slab": ["reference_bending_stiffness", "reference_mass"],
        "bearings": ["stiffness", "damping"],
        "vehicle": [
            "axle_load",
            "car_body_mass",
            "car_body_pitch_inertia",
            "bogie_mass",
            "bogie_pitch_inertia",
            "wheelset_mass",
            "primary_stiffness",
            "primary_damping",
            "secondary_stiffness",
            "secondary_damping",
        ],
    }.items():
        for key in keys:
            half[f"{section}.{key}"] = getattr(getattr(cfg, section), key) / 2
    half["contact.wheels_per_axle"] = 1
    with expect_physics_warnings(COARSE_ROUGH):
        whole = slabtrack.simulate(cfg).dataset
        one = slabtrack.simulate(cfg.with_updates(half)).dataset
    for name, factor in (
        ("rail_deflection", 1),
        ("slab_deflection", 1),
        ("vehicle_displacement", 1),
        ("contact_force", 2),
        ("rail_moment", 2),
        ("slab_moment", 2),
        ("foundation_force", 2),
    ):
        peak = float(np.abs(whole[name]).max())
        np.testing.assert_allclose(factor * one[name], whole[name], rtol=0, atol=1e-9 * peak)


def test_undamped_energy_balance_is_exact_for_average_acceleration():
    """Trapezoidal rule identity for M a + K u = f (no damping):
    E_{n+1} - E_n = (f_n + f_{n+1})/2 . (u_{n+1} - u_n), E = v.M v/2 + u.K u/2.
    A moving force does work; the identity holds to rounding (rel 1e-9 of E)."""
    cfg = moving_load_config(
        **{
            "pads.damping": 0.0,
            "bearings.damping": 0.0,
            "vehicle.speed": 60.0,
            "solver.time_step": 2e-4,
            "solver.duration": 0.1,
        }
    )
    sim = Simulation(cfg)
    m, k = sim.track.mass, sim.track.stiffness
    n = sim.track.n_dofs

    def load(step):
        x = sim.load_x0[0] + cfg.vehicle.speed * step * sim.dt
        return sim.loads[0] * sim.track.point_vector(x)

    def energy():
        u, v = sim.u[:n], sim.v[:n]
        return 0.5 * v @ (m @ v) + 0.5 * u @ (k @ u)

    e0 = energy()
    errors, total = [], 0.0
    for step in range(sim.n_steps):
        u_old, e_old = sim.u[:n].copy(), energy()
        assert sim.advance(1)
        work = 0.5 * (load(step) + load(step + 1)) @ (sim.u[:n] - u_old)
        total += work
        errors.append(energy() - e_old - work)
    assert abs(total) > 1e-3 * e0  # the load really did work
    assert np.abs(errors).max() < 1e-9 * e0


def _mid_history(dt, duration=0.03, **updates):
    cfg = small_config(
        **{
            "solver.time_step": dt,
            "solver.duration": duration,
            "output.sample_interval": 2e-3,
            "irregularity.type": "harmonic",
            "irregularity.amplitude": 1e-4,
            "irregularity.wavelength": 0.9,
            **updates,
        }
    )
    with expect_physics_warnings(COARSE_ROUGH):
        return slabtrack.simulate(cfg).dataset.rail_deflection.values[:, 0]


def _observed_rate(history, dts, dt_ref):
    ref = history(dt_ref)
    errs = [np.abs(history(dt) - ref).max() for dt in dts]
    return np.polyfit(np.log(dts), np.log(errs), 1)[0], errs


def test_time_step_convergence_of_the_coupled_run_is_second_order():
    """Vehicle at 80 km/h over a harmonic irregularity: the mid-track rail
    deflection converges at second order in dt (Newmark average acceleration: 2 for
    smooth forcing, as the next test shows to +-0.05).  Here the wheels cross element
    nodes, where the Hermite curvature jumps; in the asymptotic range dt = 2.5e-5 ..
    6.25e-6 (the rail's shortest element modes, ~1e5 rad/s, are resolved there) this
    keeps each halving's rate a little below 2: measured 1.87 and 1.85 (fit 1.86)
    against dt = 3.90625e-7.  That reference's own error (~3e-11 m, a floor: the errors
    of 7.8e-7 and 3.9e-7 against each other and against 1.95e-7 stay at 3-8e-11 m) is
    a sixth of the smallest error used; against the former reference 7.8125e-7 it was
    a quarter, and pulled the fitted rate down to 1.82.  Each halving's rate, and the
    fit, must lie in [1.8, 2.1]."""
    dts = np.array([2.5e-5, 1.25e-5, 6.25e-6])
    rate, errs = _observed_rate(_mid_history, dts, 3.90625e-7)
    local = np.diff(np.log(errs)) / np.diff(np.log(dts))
    assert np.all((local >= 1.8) & (local <= 2.1)), (errs, local)
    assert 1.8 <= rate <= 2.1, (errs, rate)


def test_time_step_convergence_with_smooth_forcing_is_exactly_second_order():
    """A fixed harmonic force (30 Hz, no node crossings): rate within [1.95, 2.05]."""

    def history(dt):
        cfg = small_config(
            **{
                "vehicle.model": "moving_load",
                "vehicle.loads": [1e5],
                "vehicle.load_offsets": [0.0],
                "vehicle.start_position": 17.3,
                "vehicle.speed": 0.0,
                "vehicle.load_frequency": 30.0,
                "solver.time_step": dt,
                "solver.duration": 0.08,
                "output.sample_interval": 4e-3,
            }
        )
        return slabtrack.simulate(cfg).dataset.rail_deflection.values[:, 0]

    rate, errs = _observed_rate(history, np.array([4e-4, 2e-4, 1e-4]), 6.25e-6)
    assert 1.95 <= rate <= 2.05, (errs, rate)


def test_compiled_loop_matches_its_python_twin():
    """The numba kernel and the same function interpreted give the same numbers to
    rounding: same algorithm, only compilation (and fastmath reassociation of sums)
    differs.  Within 1e-12 of each signal's peak; accelerations, which multiply
    increments by 4/dt^2, within 1e-10 (measured 2e-16 .. 5e-12)."""
    cfg = small_config(
        **{
            "solver.duration": 0.002,
            "irregularity.type": "harmonic",
            "irregularity.amplitude": 1e-4,
            "irregularity.wavelength": 1.3,
        }
    )
    with expect_physics_warnings(COARSE_ROUGH):
        fast = slabtrack.simulate(cfg).dataset
        slow = slabtrack.simulate(cfg.with_updates({"solver.backend": "python"})).dataset
    for name, rel in (
        ("rail_deflection", 1e-12),
        ("slab_moment", 1e-12),
        ("contact_force", 1e-12),
        ("rail_moment_max", 1e-12),
        ("foundation_force", 1e-12),
        ("vehicle_acceleration", 1e-10),
    ):
        peak = float(np.abs(fast[name]).max())
        np.testing.assert_allclose(slow[name], fast[name], rtol=0, atol=rel * peak)


def test_sampling_keeps_every_step_extremes_and_matches_full_output():
    """Stored samples every 5 steps equal every 5th step of a full run exactly,
    and the every-step extremes do not depend on the sampling."""
    cfg = small_config(**{"solver.duration": 0.02})
    full = slabtrack.simulate(cfg).dataset
    sampled = slabtrack.simulate(cfg.with_updates({"output.sample_interval": 5e-4})).dataset
    np.testing.assert_array_equal(sampled.rail_deflection, full.rail_deflection[::5])
    np.testing.assert_array_equal(sampled.rail_moment_range, full.rail_moment_range)


def test_interrupted_run_keeps_what_was_computed(monkeypatch):
    """Ctrl-C between chunks: status 'interrupted', the finished steps are kept."""
    from slabtrack.solver import driver

    monkeypatch.setattr(driver, "CHUNK_STEPS", 50)
    calls = []

    def progress(done, total):
        calls.append(done)
        if done >= 100:
            raise KeyboardInterrupt

    res = slabtrack.simulate(small_config(), progress=progress)
    assert res.status == "interrupted" and not res.success
    assert res.dataset.attrs["steps_done"] == 100
    assert res.dataset.sizes["time"] == 101
    assert np.all(np.isfinite(res.dataset.rail_deflection.values))


def test_same_configuration_gives_identical_results():
    """Bit for bit, with a seeded random irregularity."""
    cfg = small_config(
        **{"irregularity.type": "fra", "irregularity.n_waves": 200, "irregularity.seed": 7}
    )
    with expect_physics_warnings(COARSE_ROUGH):
        a = slabtrack.simulate(cfg).dataset
        b = slabtrack.simulate(cfg).dataset
    for name in ("rail_deflection", "contact_force", "rail_moment_max"):
        np.testing.assert_array_equal(a[name].values, b[name].values)


@pytest.mark.parametrize(
    "updates",
    [
        {
            "irregularity.type": "cosine_dip",
            "irregularity.depth": 5e-4,
            "irregularity.length": 1.0,
            "irregularity.position": 22.0,
        },
        {
            "irregularity.type": "cosine_bump",
            "irregularity.depth": 5e-4,
            "irregularity.length": 1.0,
            "irregularity.position": 22.0,
        },
        {
            "irregularity.type": "dipped_joint",
            "irregularity.angle": 0.01,
            "irregularity.length": 1.0,
            "irregularity.position": 22.5,
        },
        {"irregularity.type": "german", "irregularity.level": "high", "irregularity.n_waves": 200},
        {"irregularity.type": "fra", "irregularity.track_class": 3, "irregularity.n_waves": 200},
    ],
)
def test_every_irregularity_type_runs_and_excites_the_contact(updates):
    """Each irregularity kind reaches the wheels: the contact force departs from the
    smooth-track history by more than 0.1 % of the axle load somewhere."""
    smooth = slabtrack.simulate(small_config(**{"solver.duration": 0.08})).dataset
    with expect_physics_warnings(COARSE_ROUGH):
        rough = slabtrack.simulate(small_config(**{"solver.duration": 0.08, **updates})).dataset
    diff = np.abs(rough.contact_force.values - smooth.contact_force.values).max()
    assert diff > 1e-3 * 11000 * 9.81, diff
    assert np.all(np.isfinite(rough.rail_deflection.values))


def test_csv_profile_is_read_relative_to_the_config_file(tmp_path):
    """A measured profile (CSV of x, r) given by a path relative to the TOML file."""
    x = np.linspace(0.0, 40.0, 801)
    r = 3e-4 * np.exp(-(((x - 22.0) / 0.3) ** 2))
    (tmp_path / "profile.csv").write_text(
        "x,r\n" + "\n".join(f"{a},{b}" for a, b in zip(x, r, strict=True))
    )
    (tmp_path / "run.toml").write_text(
        "[track]\nlength = 40.0\n[vehicle]\nstart_position = 2.0\n[solver]\nduration = 0.08\n"
        '[irregularity]\ntype = "csv"\nfile = "profile.csv"\n'
    )
    with expect_physics_warnings(COARSE_ROUGH):
        res = slabtrack.simulate(slabtrack.load_config(tmp_path / "run.toml"))
    force = res.dataset.contact_force.values
    assert res.success and force.max() - force.min() > 1e3


def test_long_track_state_has_no_subnormal_numbers_and_flushing_changes_nothing():
    """On a 2000 m track the static tail far from the train decays below 1e-308;
    subnormal numbers made the loop 3.5x slower per DOF, so the loop flushes
    entries below banded.UNDERFLOW (1e-200) to zero.  Invariant: no subnormal
    entry in the state, before or after stepping.  And the flush is invisible: the
    first 20 ms on 2000 m equal those on 400 m (the far end is 1e-80 away in the
    track's static decay) to 1e-12 of each peak."""
    tiny = np.finfo(float).tiny
    runs = {}
    for length in (400.0, 2000.0):
        cfg = small_config(
            **{"track.length": length, "solver.duration": 0.02, "output.sensors": [15.0]}
        )
        sim = Simulation(cfg)
        states = [np.abs(x) for x in (sim.u, sim.v, sim.a)]
        assert sim.advance(1 << 30)
        states += [np.abs(x) for x in (sim.u, sim.v, sim.a)]
        for x in states:
            assert not np.any((x > 0) & (x < tiny))
        runs[length] = sim.raw()
    if not np.any(np.abs(runs[2000.0].vehicle_state) > 0):
        pytest.fail("no response")
    for name in ("probes", "contact_force", "vehicle_state", "foundation"):
        short, long_ = getattr(runs[400.0], name), getattr(runs[2000.0], name)
        peak = np.abs(long_).max()
        np.testing.assert_allclose(short, long_, rtol=0, atol=1e-12 * peak, err_msg=name)


def test_which_side_of_a_node_a_wheel_is_rounded_to_moves_nothing_beyond_rounding():
    """At 80 km/h, dt = 1e-4 s and 0.5 m elements the wheels land on a node every 225
    steps, a few ulps either side of it: the element rule (element_at, a node belongs to
    the element on its right) decides which element's shape functions place them.
    Shifting the whole train by 1e-12 m either way (below or above every such node)
    changes the contact forces, rail moments and deflections only at rounding level."""
    from slabtrack.solver.driver import run
    from slabtrack.track.elements import NODE_TOLERANCE

    cfg = small_config(**{"solver.duration": 0.03})
    raws = [run(cfg.with_updates({"vehicle.start_position": 2.0 + shift}))
            for shift in (0.0, -1e-12, 1e-12)]  # fmt: skip
    ref = raws[0]
    x = ref.wheel_x0[:, None] + cfg.vehicle.speed * ref.time[None, :]
    q = x / cfg.track.element_length
    assert np.sum(np.abs(q - np.round(q)) <= NODE_TOLERANCE) >= 4  # the rule is exercised
    for other in raws[1:]:
        np.testing.assert_allclose(other.contact_force, ref.contact_force, rtol=1e-9)
        np.testing.assert_allclose(other.moments, ref.moments, rtol=0,
                                   atol=1e-9 * np.abs(ref.moments).max())  # fmt: skip
        np.testing.assert_allclose(other.probes[:, 0], ref.probes[:, 0], rtol=0,
                                   atol=1e-9 * np.abs(ref.probes[:, 0]).max())  # fmt: skip


def test_without_envelopes_the_run_is_the_same_bit_for_bit():
    """``output.envelopes = false`` (the isolation pass-bys) skips the envelopes along the
    track: they are NaN, and every other variable equals the full run's exactly."""
    cfg = small_config()
    full = slabtrack.simulate(cfg).dataset
    bare = slabtrack.simulate(cfg.with_updates({"output.envelopes": False})).dataset
    envelopes = {f"{layer}_{quantity}_{side}" for layer in ("rail", "slab")
                 for quantity in ("deflection", "moment") for side in ("max", "min")}  # fmt: skip
    assert envelopes <= set(full.data_vars)
    for name in full.data_vars:
        if name in envelopes:
            assert np.all(np.isnan(bare[name].values)), name
            assert np.all(np.isfinite(full[name].values)), name
        else:
            np.testing.assert_array_equal(bare[name].values, full[name].values, err_msg=name)
