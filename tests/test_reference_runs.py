"""The step loop against stored runs of the loop before its grouped solves (issue 20).

``tests/data/reference_runs.npz`` holds five runs written by commit 9e24107
(``tests/data/make_reference_runs.py``): the paper's base case, discrete pads and bearings,
a beam invert, a route and a moving harmonic load.  A faster loop must give the same
numbers to rounding.  Each variable's largest difference is taken relative to the largest
magnitude of its family in the run (``rail_deflection`` with its envelope, its range and
its values under the wheels: a sensor far from the load sees only the tail of the field).

The rounding floor, measured: the reference loop itself, with only its summation order
changed (numba's ``fastmath`` off in the row substitutions and the Newmark update), differs
from its own stored runs by up to 2.1e-10 in the rail acceleration, 1.6e-11 in the slab
acceleration, 1.2e-11 in the slab shear (element equilibrium: it holds the inertia and
damping forces), 9.5e-12 in the velocities, 1.7e-12 in the moments and under 1e-12 in
every deflection.  Average-acceleration Newmark carries an undamped mode in the velocities
and accelerations (``v_(n+1) = -v_n + (2 / dt) du``, ``a_(n+1) = -a_n + ...``), so a
rounding difference there persists instead of dying out.  No loop that sums in another
order can meet 1e-12 on those.  The tolerances: 1e-9 for velocities, accelerations and
shear forces, 1e-11 for everything else (deflections, moments, contact and foundation
forces); the grouped loop's largest are 1.9e-10, 3.9e-11, 2.1e-11 and 7.5e-12.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

import numpy as np
import pytest

DATA = Path(__file__).resolve().parent / "data"
sys.path.insert(0, str(DATA))
from make_reference_runs import CASES, reference_case  # noqa: E402

RATE_TOLERANCE = 1e-9
"""For velocities, accelerations and shear forces (see the module notes)."""
TOLERANCE = 1e-11
"""Largest difference allowed, relative to the largest magnitude of the variable's family."""

_SUFFIX = re.compile(r"(_under_(wheel|load))?(_max|_min|_range|_passing_range)?$")


def family(key: str) -> str:
    """The physical quantity of a variable: ``rail_moment_under_wheel_range`` ->
    ``rail_moment``."""
    return _SUFFIX.sub("", key)


@pytest.fixture(scope="module")
def stored() -> dict[str, np.ndarray]:
    with np.load(DATA / "reference_runs.npz") as data:
        return {key: data[key] for key in data.files}


def test_family_names():
    assert family("rail_moment_under_wheel_range") == "rail_moment"
    assert family("rail_deflection_passing_range") == "rail_deflection"
    assert family("slab_deflection_max") == "slab_deflection"
    assert family("contact_force") == "contact_force"


@pytest.mark.parametrize("name", sorted(CASES))
def test_step_loop_equals_the_stored_reference_run(name, stored):
    now = reference_case(name)
    keys = sorted(k.split("/", 1)[1] for k in stored if k.startswith(f"{name}/"))
    assert sorted(now) == keys  # the same variables
    size: dict[str, float] = {}
    for key in keys:
        ref = stored[f"{name}/{key}"]
        if np.any(np.isfinite(ref)):
            size[family(key)] = max(size.get(family(key), 0.0), float(np.nanmax(np.abs(ref))))
    bad = {}
    for key in keys:
        ref, got = stored[f"{name}/{key}"], now[key]
        assert got.shape == ref.shape, key
        assert np.array_equal(np.isnan(got), np.isnan(ref)), key
        scale = size.get(family(key), 0.0)
        if scale == 0.0:
            assert np.array_equal(got, ref), key
            continue
        finite = np.isfinite(ref)  # a sensor no wheel passed: NaN in both
        worst = float(np.max(np.abs(got[finite] - ref[finite]), initial=0.0)) / scale
        rate = any(word in key for word in ("velocity", "acceleration", "shear"))
        allowed = RATE_TOLERANCE if rate else TOLERANCE
        if not worst <= allowed:
            bad[key] = worst
    assert not bad, f"{name}: beyond the tolerance: {bad}"
