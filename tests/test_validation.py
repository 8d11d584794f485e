"""FE engine against semi-analytic and classical solutions (theory §7.1; issue bars).

A reduced version of ``slabtrack validate``: it still fails if the FE drifts
from the reference by more than the bars (rail deflection 0.5 %, slab
deflection 1 %, bending moments 2 %).
"""

import numpy as np
import pytest

import slabtrack
from slabtrack import analytic, validation

from .conftest import expect_physics_warnings


@pytest.mark.parametrize("speed", [0.0, 150.0, 385.0])
def test_fe_matches_the_infinite_double_beam_within_the_bars(speed):
    """Hussein & Hunt track, 1 kN: FE maxima at the measuring point against the
    wavenumber-domain steady state (385 m/s is the critical speed, where the
    response builds up over ~400 m: the track length is chosen automatically)."""
    row = validation.validate_speed(speed)
    for name, bar in validation.BARS.items():
        assert abs(row.error(name)) <= bar, (name, row.error(name))
    # and the rail deflection, the quantity of the paper's Table 1, far better
    assert abs(row.error("rail_deflection")) < 0.1


def test_standing_vehicle_carries_its_axle_loads():
    """Issue 3 item 4: to 0.1 % (the vehicle is statically determinate)."""
    check = validation.standing_vehicle_check()
    assert check["max_error_percent"] < 0.1


def test_vehicle_at_80kmh_matches_superposed_moving_axle_loads():
    """Coupled run on the paper's smooth track against the sum of four semi-analytic
    moving loads of the static axle load: maxima within 0.5 % (measured -0.12 %
    rail, -0.03 % slab; the residual is the 0.5 m mesh and the finite 50 m track)."""
    check = validation.superposition_check()
    for name in ("rail_deflection", "slab_deflection"):
        assert abs(check[name]["error_percent"]) < 0.5, check


def test_moving_harmonic_load_matches_semi_analytic():
    """P cos(2 pi 10 Hz t) at 50 m/s: history at the measuring point within 0.1 %
    of its peak (measured 0.007 %)."""
    check = validation.harmonic_load_check()
    assert check["max_difference_percent_of_peak"] < 0.1, check


def _single_beam_config(**updates):
    return slabtrack.load_config(preset="hussein-hunt-2006").with_updates(
        {"pads.damping": 0.0, "bearings.damping": 0.0, **updates}
    )


@pytest.mark.parametrize("speed_ratio", [0.1, 0.3, 0.6])
def test_force_crossing_a_simply_supported_beam_matches_fryba(speed_ratio):
    """Fryba (1972, Vibration of solids and structures under moving loads, ch. 1):
    undamped simply supported beam crossed by a constant force, modal series.
    Built as rail + slab joined by very stiff pads (composite EI1 + EI2, m1 + m2)
    on negligible bearings, pinned ends, starting at rest.  Midspan deflection
    history within 0.05 % of its peak (measured 1e-4 .. 8e-6 of the peak; 20 m span,
    0.25 m elements, 4000 steps per crossing)."""
    span, ei, m = 20.0, 5e6, 100.0
    omega1 = (np.pi / span) ** 2 * np.sqrt(2 * ei / (2 * m))
    v_cr = omega1 * span / np.pi
    speed = speed_ratio * v_cr
    cfg = _single_beam_config(**{
        "track.length": span, "track.element_length": 0.25, "track.ends": "pinned",
        "rail.bending_stiffness": ei, "rail.mass": m,
        "slab.reference_bending_stiffness": ei, "slab.reference_mass": m,
        "pads.stiffness": 1e13, "bearings.stiffness": 1e-3,
        "vehicle.loads": [1e5], "vehicle.speed": speed, "vehicle.start_position": 0.0,
        "vehicle.end_position": span, "solver.start": "static",
        "solver.time_step": span / speed / 4000, "output.sensors": [span / 2],
    })  # fmt: skip
    # the infinite double beam on these negligible bearings has a critical speed of 1 m/s,
    # and the stiff pads a decay length of 0.04 m: both warnings are right, and beside
    # the point of a finite simply supported beam's deflection; so is the undamped track
    with expect_physics_warnings("above the track's lowest critical speed",
                                 r"element_length = 0\.25 m is long",
                                 "no layer of the track is damped"):
        ds = slabtrack.simulate(cfg).dataset
    t = ds.time.values
    fe = ds.rail_deflection.values[:, 0]
    ref = analytic.simply_supported_moving_force(2 * ei, 2 * m, span, speed, 1e5, span / 2, t)
    assert np.abs(fe - ref).max() < 5e-4 * np.abs(ref).max()


def test_beam_on_winkler_foundation_static_matches_hetenyi():
    """Hetenyi (1946): infinite beam on a Winkler foundation, w(0) = P beta / (2k),
    M(0) = P / (4 beta).  Rail on pads over a practically rigid slab (EI2, m2, k2
    huge); deflection within 0.05 % (measured 0.002 %), moment within 0.01 % (measured
    -5e-4 %, from element equilibrium; the curvature rule was -1.0 % here)."""
    cfg = _single_beam_config(**{
        "track.length": 60.0, "track.element_length": 0.25,
        "slab.reference_bending_stiffness": 1e16, "slab.reference_mass": 1e9,
        "bearings.stiffness": 1e16, "vehicle.loads": [1e5], "vehicle.speed": 0.0,
        "vehicle.start_position": 30.0, "solver.duration": 1e-4,
    })  # fmt: skip
    with expect_physics_warnings("no layer of the track is damped"):  # a static load
        res = slabtrack.simulate(cfg)
    k, ei = cfg.pads.stiffness, cfg.rail.bending_stiffness
    beta = (k / (4 * ei)) ** 0.25
    m = res.metrics()
    assert m["max_rail_deflection"] == pytest.approx(1e5 * beta / (2 * k), rel=5e-4)
    assert m["max_rail_moment"] == pytest.approx(1e5 / (4 * beta), rel=1e-4)


def test_beam_on_winkler_foundation_steady_state_below_critical_speed():
    """Moving load at 200 m/s (critical (4 k EI / m^2)^(1/4) = 632 m/s) on the rail
    over a rigid slab: max deflection within 0.1 % of the wavenumber solution."""
    speed = 200.0
    cfg = _single_beam_config(**{
        "track.length": 120.0, "track.element_length": 0.25, "pads.damping": 6.3e3,
        "slab.reference_bending_stiffness": 1e16, "slab.reference_mass": 1e9,
        "bearings.stiffness": 1e16, "vehicle.loads": [1e5], "vehicle.speed": speed,
        "vehicle.start_position": 10.0, "vehicle.end_position": 90.0,
        "solver.time_step": 0.25 / (20 * speed), "output.sensors": [80.0],
    })  # fmt: skip
    with expect_physics_warnings("kink under each wheel"):  # moments are not checked here
        m = slabtrack.simulate(cfg).metrics()
    s = np.linspace(-3, 3, 6001)
    w, _ = analytic.winkler_beam_steady(
        cfg.rail.bending_stiffness, cfg.rail.mass, cfg.pads.stiffness, 6.3e3, speed, 1e5, s
    )
    assert m["max_rail_deflection"] == pytest.approx(w.max(), rel=1e-3)


def _docs_generator():
    """docs/make_validation.py, the generator of docs/validation.md, as a module."""
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parent.parent / "docs" / "make_validation.py"
    spec = importlib.util.spec_from_file_location("make_validation", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_validation_page_measures_what_validate_measures():
    """docs/make_validation.py's FE runs are validate's: at the setup validate chooses
    (v = 0, 0.5 m elements) its maxima equal validation.validate_speed's to the bit, and
    its observed rate is the least-squares slope (exact on a power law)."""
    gen = _docs_generator()
    base = slabtrack.load_config(preset="hussein-hunt-2006")
    setup = validation.choose_setup(validation.double_beam(base), 0.0, 0.5)
    run = gen.moving_load_run(0.0, 0.5, setup.time_step, decay=1e-3)  # choose_setup default
    row = validation.validate_speed(0.0, base=base, element_length=0.5)
    assert run["fe"] == row.fe
    steps = np.array([1.0, 0.5, 0.25, 0.125])
    assert gen.observed_rate(steps, -3e-3 * steps**4) == pytest.approx(4.0, abs=1e-12)
