"""The run: build the models, start from static equilibrium, step in chunks, collect.

The driver validates nothing itself (the configuration is validated when it
is made); it assembles the constant matrices, factorises the effective track
matrix once, and runs the compiled step loop in chunks so that a progress
callback can report and an interrupt (Ctrl-C) keeps every finished step.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from slabtrack._collector import fewer_collections
from slabtrack.config.simulation import SimulationConfig
from slabtrack.contact import axle_coefficient
from slabtrack.irregularity.profiles import irregularity_profile, profile_on_grid
from slabtrack.solver.banded import UNDERFLOW, bandwidth
from slabtrack.solver.grouped import padded_size
from slabtrack.solver.kernel import (
    Contact,
    Motion,
    State,
    run_steps,
)
from slabtrack.solver.setup import (
    initial_positions,
    load_vector,
    moment_recorder,
    recorder,
    track_arguments,
    vehicle_arguments,
)
from slabtrack.solver.static import static_equilibrium
from slabtrack.solver.warm import compile_on_two_cores, get_ready
from slabtrack.status import Code, message
from slabtrack.track import TrackModel, assemble_track
from slabtrack.vehicle import VehicleModel, build_vehicle

CHUNK_STEPS = 4096
"""Steps per call of the compiled loop (progress and interrupts act between calls)."""


def _compiles(kernel: Callable) -> bool:
    """Whether calling ``kernel`` compiles the step loop (the first run after an install)."""
    return kernel is run_steps and not run_steps.overloads and not compiled_and_cached()


def _run(kernel: Callable, args: tuple) -> tuple[int, int]:
    """``kernel(*args)``.  The first run after an install compiles the step loop first, on
    two cores (:mod:`slabtrack.solver.warm`; the second process was started with the run's
    setup), with the collector running less often
    (:func:`slabtrack._collector.fewer_collections`: numba's compile makes many objects)."""
    if not _compiles(kernel):
        return kernel(*args)
    with fewer_collections():
        compile_on_two_cores(args)
        return kernel(*args)


def compiled_and_cached() -> bool:
    """Whether numba's on-disk cache holds the step loop compiled from this source by this
    numba: False before the first run after an install, which compiles it (once, on two
    cores: :mod:`slabtrack.solver.warm`).  Reads numba's cache index (private API): True
    when that changes, so that nothing false is said."""
    try:
        return bool(run_steps._cache._cache_file._load_index())
    except Exception:  # noqa: BLE001 - numba internals
        return True


def newmark_constants(dt: float, beta: float = 0.25, gamma: float = 0.5) -> np.ndarray:
    """``a1..a6`` of theory §6.1 (beta, gamma in the usual notation)."""
    return np.array(
        [
            1.0 / (beta * dt**2),
            gamma / (beta * dt),
            1.0 / (beta * dt),
            1.0 / (2.0 * beta) - 1.0,
            gamma / beta - 1.0,
            dt / 2.0 * (gamma / beta - 2.0),
        ]
    )


@dataclass
class RawRun:
    """Arrays produced by a run, before labelling (see :mod:`slabtrack.results`)."""

    config: SimulationConfig
    track: TrackModel
    vehicle: VehicleModel | None
    time: np.ndarray
    wheel_x0: np.ndarray
    load_x0: np.ndarray
    probes: np.ndarray  # (samples, 3 [u, v, a], probes)
    foundation: np.ndarray
    contact_force: np.ndarray
    vehicle_state: np.ndarray
    vehicle_acceleration: np.ndarray
    envelope: np.ndarray  # (8, nodes): rail w max/min, slab w, rail w'', slab w''
    moments: np.ndarray  # (samples, 4, sensors): rail M, slab M, rail V, slab V (equilibrium)
    moment_extremes: np.ndarray  # (2, 4, sensors): every-step max, min of the above
    moment_envelope: np.ndarray  # (4, nodes): rail M max/min, slab M max/min (equilibrium)
    under: np.ndarray  # (samples, 2, wheels + loads): rail w, rail M under each
    under_extremes: np.ndarray  # (2, 2, wheels + loads): every-step max, min of the above
    passing: np.ndarray  # (2, 2, sensors): the same under any wheel or load passing a sensor
    probe_extremes: np.ndarray  # (2, probes)
    force_extremes: np.ndarray
    foundation_extremes: np.ndarray
    soil: np.ndarray  # (samples,) the force into the soil; empty on a rigid invert
    soil_extremes: np.ndarray  # (2,)
    n_steps: int
    steps_done: int
    code: Code
    message: str
    newton_iterations: int
    static_iterations: int
    wall_time: float
    solver_time: float
    bandwidth: int


class Simulation:
    """A prepared run: constant matrices factorised, static equilibrium found,
    output arrays allocated.  :meth:`advance` steps it; :meth:`raw` collects.

    Parameters
    ----------
    cfg : SimulationConfig
        The validated configuration.
    """

    def __init__(self, cfg: SimulationConfig):
        self.started = time.perf_counter()
        self.cfg = cfg
        self.kernel = run_steps if cfg.solver.backend == "numba" else run_steps.py_func
        if _compiles(self.kernel):
            get_ready()  # the compile's second process: numba loads in it during the setup
        self.track = track = assemble_track(cfg)
        self.vehicle = vehicle = build_vehicle(cfg) if cfg.vehicle.model != "moving_load" else None
        self.dt = dt = cfg.solver.time_step
        nm = newmark_constants(dt, cfg.solver.beta, cfg.solver.gamma)
        keff = track.stiffness + nm[0] * track.mass + nm[1] * track.damping
        self.bandwidth = bw = bandwidth(
            abs(track.stiffness) + abs(track.mass) + abs(track.damping)
        )
        self.wheel_x0, self.load_x0, self.loads = initial_positions(cfg, vehicle)
        self.profile = irregularity_profile(cfg.irregularity)
        self.coefficient = axle_coefficient(cfg.contact)
        self.static = static = self._static_at(0.0)
        n = track.n_dofs
        size = padded_size(n)  # trailing slots that stay zero (solver.grouped)
        self.u = np.zeros(size)
        self.u[:n] = static.track
        self.v, self.a = np.zeros(size), np.zeros(size)
        self.zd = self._quasi_static_velocity(n)
        for x in (self.u, self.v, self.a):  # no subnormal numbers (see banded.UNDERFLOW)
            x[np.abs(x) < UNDERFLOW] = 0.0
        self.z = static.vehicle.copy()
        self.zdd = np.zeros_like(self.z)
        if vehicle is not None:
            self.zdd = -np.linalg.solve(vehicle.mass, vehicle.damping @ self.zd)
        self.delta = static.compression.copy()
        delta_ref = float(np.mean(static.compression)) if vehicle is not None else 1.0
        self.tolerance = cfg.solver.contact_tolerance * delta_ref

        self.n_steps = int(np.floor(cfg.duration / dt + 1e-9))
        self.every = max(1, round(cfg.sample_interval / dt))
        self.track_args = track_arguments(track, dt, nm, keff, bw, cfg.solver.displacement_limit)
        self.motion = Motion(
            speed=cfg.vehicle.speed, wheel_x0=self.wheel_x0, load_x0=self.load_x0,
            load_p=self.loads, load_omega=2 * np.pi * cfg.vehicle.load_frequency,
            track_length=track.node_x[-1],
        )  # fmt: skip
        self.vehicle_args = vehicle_arguments(vehicle, nm)
        self.state = State(self.u, self.v, self.a, self.z, self.zd, self.zdd)
        samples, points = self.n_steps // self.every + 1, len(self.wheel_x0) + len(self.load_x0)
        self.recorder = recorder(cfg, track, self.every, samples, len(self.wheel_x0), len(self.z))
        self.moments = moment_recorder(cfg, track, samples, points)
        self.steps_done = 0
        self.code, self.message = Code.COMPLETE, ""
        self.solver_time = 0.0

    def _static_at(self, shift: float):  # noqa: ANN202
        """Static equilibrium with every wheelset and load moved ``shift`` metres ahead."""
        wheels, loads = self.wheel_x0 + shift, self.load_x0 + shift
        return static_equilibrium(
            self.track, self.vehicle, wheels, self.profile(wheels), self.coefficient,
            load_vector(self.track, loads, self.loads),
        )  # fmt: skip

    def _quasi_static_velocity(self, n: int) -> np.ndarray:
        """Start on the moving quasi-static state: rates ``v d(static)/dx`` by central
        differences, and the accelerations that balance them (``M a0 = -C v0``).

        Starting at rest instead would jolt the system by ``v w'(x0)`` under each wheel.
        """
        speed = self.cfg.vehicle.speed
        if speed == 0 or self.cfg.solver.start == "static":
            return np.zeros_like(self.static.vehicle)
        h = 1e-3 * self.track.element_length
        ahead, behind = self._static_at(h), self._static_at(-h)
        self.v[:n] = speed * (ahead.track - behind.track) / (2 * h)
        import scipy.sparse.linalg as spla

        self.a[:n] = spla.spsolve(self.track.mass.tocsc(), -(self.track.damping @ self.v[:n]))
        return speed * (ahead.vehicle - behind.vehicle) / (2 * h)

    def irregularity_under_wheels(self, first: int, count: int) -> np.ndarray:
        """r at every wheelset for steps ``first+1 .. first+count``, shape (count, nw)."""
        nw = len(self.wheel_x0)
        if nw == 0:
            return np.zeros((count, nw))
        step = self.cfg.vehicle.speed * self.dt
        return profile_on_grid(self.profile, self.wheel_x0 + step * (first + 1), step, count)

    def advance(self, count: int) -> bool:
        """Take up to ``count`` more steps; False (with status, message) on failure."""
        count = min(count, self.n_steps - self.steps_done)
        if count <= 0 and self.steps_done > 0:
            return True
        cfg = self.cfg
        started = time.perf_counter()
        r = self.irregularity_under_wheels(self.steps_done, count)
        contact = Contact(irregularity=r, coefficient=self.coefficient,
                          tolerance=self.tolerance, max_iter=cfg.solver.max_iterations,
                          delta=self.delta)  # fmt: skip
        args = (self.steps_done, count, self.track_args, self.motion, self.vehicle_args,
                contact, self.state, self.recorder, self.moments)  # fmt: skip
        code, steps = _run(self.kernel, args)
        self.solver_time += time.perf_counter() - started
        self.steps_done += steps
        if code != Code.COMPLETE:
            self.code = Code(code)
            self.message = _failure_message(
                self.code, self.steps_done, self.dt, self.wheel_x0, cfg.vehicle.speed, cfg
            )
            return False
        return True

    def raw(self) -> RawRun:
        """The arrays computed so far (all of them once the run is complete)."""
        kept = self.steps_done // self.every + 1
        rec = self.recorder
        envelope, moment_envelope = rec.envelope, self.moments.envelope
        if not self.cfg.output.envelopes:  # not computed (output.envelopes)
            envelope, moment_envelope = (np.full_like(x, np.nan) for x in (envelope,
                                                                           moment_envelope))
        return RawRun(
            config=self.cfg,
            track=self.track,
            vehicle=self.vehicle,
            time=np.arange(kept) * self.every * self.dt,
            wheel_x0=self.wheel_x0,
            load_x0=self.load_x0,
            probes=rec.probes[:kept],
            foundation=rec.foundation[:kept],
            contact_force=rec.contact_force[:kept],
            vehicle_state=rec.vehicle_state[:kept],
            vehicle_acceleration=rec.vehicle_acceleration[:kept],
            envelope=envelope,
            moments=self.moments.moments[:kept],
            moment_extremes=self.moments.extremes,
            moment_envelope=moment_envelope,
            under=self.moments.under[:kept],
            under_extremes=self.moments.under_extremes,
            passing=self.moments.passing,
            probe_extremes=rec.probe_extremes,
            force_extremes=rec.force_extremes,
            foundation_extremes=rec.foundation_extremes,
            soil=rec.soil[:kept],
            soil_extremes=rec.soil_extremes,
            n_steps=self.n_steps,
            steps_done=self.steps_done,
            code=self.code,
            message=self.message,
            newton_iterations=int(rec.newton_iterations[0]),
            static_iterations=self.static.iterations,
            wall_time=time.perf_counter() - self.started,
            solver_time=self.solver_time,
            bandwidth=self.bandwidth,
        )


def run(
    cfg: SimulationConfig,
    progress: Callable[[int, int], None] | None = None,
) -> RawRun:
    """Run the simulation described by ``cfg`` and return the unlabelled arrays.

    The loop runs in chunks of :data:`CHUNK_STEPS`; ``progress(done, total)`` is
    called before the first (``done = 0``) and after each.  A KeyboardInterrupt
    between chunks ends the run with status ``interrupted`` and keeps every step
    computed.
    """
    sim = Simulation(cfg)
    try:
        if progress is not None:  # the total is known from the start
            progress(0, sim.n_steps)
        while sim.advance(CHUNK_STEPS) and sim.steps_done < sim.n_steps:
            if progress is not None:
                progress(sim.steps_done, sim.n_steps)
        if progress is not None:
            progress(sim.steps_done, sim.n_steps)
    except (KeyboardInterrupt, SystemError) as exc:
        # a signal that arrives inside a compiled call comes out as a SystemError whose
        # context is the handler's KeyboardInterrupt
        if isinstance(exc, SystemError) and not isinstance(exc.__context__, KeyboardInterrupt):
            raise
        sim.code = Code.INTERRUPTED
        sim.message = message(Code.INTERRUPTED, done=sim.steps_done, total=sim.n_steps,
                              time=sim.steps_done * sim.dt)  # fmt: skip
    return sim.raw()


def _failure_message(code: Code, done: int, dt: float, wheel_x0, speed, cfg) -> str:  # noqa: ANN001
    """The failure's message (:data:`slabtrack.status.MESSAGES`) with where and when it
    happened and what to change."""
    t = (done + 1) * dt
    where = ""
    if len(wheel_x0):
        where = f", leading wheelset at x = {wheel_x0.max() + speed * t:.4g} m"
    what = message(code, max_iterations=cfg.solver.max_iterations,
                   limit=cfg.solver.displacement_limit)  # fmt: skip
    return (
        f"{what} at step {done + 1} (t = {t:.6g} s{where}); try a smaller "
        f"solver.time_step (now {dt:g} s) or check the irregularity and the parameters"
    )
