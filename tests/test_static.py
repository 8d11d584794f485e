"""Static equilibrium of the coupled vehicle-track system (MODEL.md 6, start state)."""

import numpy as np
import pytest

from slabtrack.config import G
from slabtrack.contact import hertz_compression
from slabtrack.solver.driver import Simulation

from .conftest import small_config


@pytest.mark.parametrize(
    "updates",
    [
        {},
        {"vehicle.axle_load": 20000.0, "slab.thickness": 0.2},
        {"vehicle.count": 2, "vehicle.spacing": 24.0, "track.length": 60.0},
        {
            "irregularity.type": "harmonic",
            "irregularity.amplitude": 2e-4,
            "irregularity.wavelength": 3.1,
        },
    ],
)
def test_each_wheelset_carries_its_axle_load(updates):
    """The vehicle is statically determinate on its wheelsets: each carries
    (Mc/4 + Mt/2 + Mw) g whatever the track does; the contact forces sum to the
    weight and the bearings return it to the foundation (rel 1e-9)."""
    sim = Simulation(small_config(**updates))
    cfg = sim.cfg
    axle = cfg.vehicle.axle_load * G
    np.testing.assert_allclose(sim.static.contact_force, axle, rtol=1e-9)
    weight = sim.vehicle.weight
    assert sim.static.contact_force.sum() == pytest.approx(weight, rel=1e-9)
    assert sim.track.foundation_stiffness @ sim.static.track == pytest.approx(weight, rel=1e-9)


def test_hertz_compression_and_geometry_at_rest():
    """Zw - w_rail - r equals (F / (2 C_H))^(2/3) for the two wheels in parallel."""
    sim = Simulation(small_config())
    f = sim.static.contact_force
    expected = hertz_compression(f, sim.coefficient)
    np.testing.assert_allclose(sim.static.compression, expected, rtol=1e-9)
    rail = np.array([sim.track.point_vector(x) @ sim.static.track for x in sim.wheel_x0])
    zw = sim.static.vehicle[sim.vehicle.wheel_dofs]
    np.testing.assert_allclose(zw - rail, expected, rtol=1e-9)
    assert sim.coefficient == pytest.approx(2 * 8.6e10, rel=0.01)


def test_vehicle_standing_still_stays_at_rest():
    """v = 0 from static equilibrium: nothing moves (relative drift below 1e-9)."""
    from slabtrack import simulate

    cfg = small_config(**{"vehicle.speed": 0.0, "solver.duration": 0.02})
    res = simulate(cfg)
    assert res.success
    force = res.dataset.contact_force.values
    np.testing.assert_allclose(force, cfg.vehicle.axle_load * G, rtol=1e-9)
    defl = res.dataset.rail_deflection.values
    np.testing.assert_allclose(defl, np.broadcast_to(defl[0], defl.shape), rtol=1e-9)
