"""The ``[solver]`` and ``[output]`` sections: time integration, what is recorded (§6, §8)."""

from __future__ import annotations

from typing import Literal

from pydantic import (
    Field,
)

from slabtrack.config.base import _Section
from slabtrack.config.quantities import Length, Time, _auto_quantity, _is_zero, _quantity_list


class SolverConfig(_Section):
    """Time integration (Newmark) and contact iteration settings."""

    time_step: Time = Field(1e-4, gt=0, description="Newmark time step dt [s]")
    beta: float = Field(0.25, gt=0, le=0.5, description="Newmark beta (1/4: average acceleration)")
    gamma: float = Field(
        0.5, ge=0.5, le=1.0, description="Newmark gamma (1/2: no numerical damping)"
    )
    duration: _auto_quantity(
        "s", meaning="run until the leading axle reaches vehicle.end_position", minimum=0.0,
        legacy=("solver.duration", _is_zero, "0"),
    ) = Field(
        "auto",
        description="simulated time [s]; auto: until the leading axle reaches end_position",
    )  # fmt: skip
    start: Literal["moving", "static"] = Field(
        "moving",
        description="initial state: static equilibrium with the quasi-static velocities of "
        "the moving load (moving), or static equilibrium at rest (static)",
    )
    contact_tolerance: float = Field(
        1e-12, gt=0, lt=1e-3, description="Newton tolerance on the Hertz compression (relative)"
    )
    max_iterations: int = Field(50, ge=1, le=1000, description="Newton iterations per step")
    displacement_limit: Length = Field(
        1.0, gt=0, description="a displacement beyond this [m] stops the run as diverged"
    )
    backend: Literal["numba", "python"] = Field(
        "numba", description="numba: compiled step loop; python: the same loop, interpreted"
    )


class OutputConfig(_Section):
    """What is recorded."""

    sensors: _quantity_list("m") = Field(
        [], description="sensor positions along the track [m]; empty: mid-track"
    )
    sample_interval: _auto_quantity(
        "s", meaning="a sample every time step", minimum=0.0,
        legacy=("output.sample_interval", _is_zero, "0"),
    ) = Field("auto", description="output sampling interval [s]; auto: every time step")
    moment_recovery: Literal["equilibrium", "curvature"] = Field(
        "equilibrium",
        description="bending moments from element equilibrium (end forces and the element's "
        "own loads; accurate to about O(l^4)), or from the Hermite curvature -EI w'' "
        "(mean of the two elements at a node; O(l^2), 4 % low on the rail at 0.5 m), "
        "the rule of slabtrack 0.1.0 and of most beam-element post-processors, kept "
        "for comparison with them",
    )
    envelopes: bool = Field(
        True,
        description="the envelopes along the track (every node's every-step max and min of "
        "the rail and slab deflection and moment); false skips them and reports them as "
        "NaN, for runs that need only the histories (the isolation pass-bys, where they "
        "took a quarter to a half of each step)",
    )
