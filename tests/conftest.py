"""Shared fixtures: small, fast configurations built from the paper preset."""

from __future__ import annotations

import pytest

import slabtrack


def small_config(**updates):
    """The paper's base case shortened: 30 m track, a short run, for quick tests."""
    base = {
        "track.length": 40.0,
        "vehicle.start_position": 2.0,
        "solver.duration": 0.05,
    }
    base.update(updates)
    return slabtrack.load_config(preset="paper").with_updates(base)


@pytest.fixture
def paper_config():
    return slabtrack.load_config(preset="paper")
