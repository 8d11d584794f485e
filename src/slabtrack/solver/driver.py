"""``simulate(config) -> Result``: build the models, start from static equilibrium, step.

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

from ..config import SimulationConfig
from ..contact import hertz_coefficient
from ..config import IrregularityConfig
from ..irregularity import make_profile
from ..track import TrackModel, assemble_track
from ..vehicle import VehicleModel, build_vehicle
from .banded import bandwidth, cholesky_rows, to_rows
from .kernel import NEWTON_FAILED, NOT_FINITE, OK, run_steps
from .static import static_equilibrium

CHUNK_STEPS = 4096
"""Steps per call of the compiled loop (progress and interrupts act between calls)."""


def newmark_constants(dt: float, beta: float = 0.25, gamma: float = 0.5) -> np.ndarray:
    """``a1..a6`` of MODEL.md 6 (beta, gamma in the usual notation)."""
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
    probe_extremes: np.ndarray  # (2, probes)
    force_extremes: np.ndarray
    foundation_extremes: np.ndarray
    n_steps: int
    steps_done: int
    status: str
    message: str
    newton_iterations: int
    static_iterations: int
    wall_time: float
    solver_time: float
    bandwidth: int


def _probe_table(track: TrackModel, sensors: list[float]) -> tuple[np.ndarray, np.ndarray]:
    """Sparse rows (index, weight; 8 entries) of rail w, slab w, rail w'', slab w'' per sensor."""
    rows = []
    for kind, derivative in (("rail", 0), ("slab", 0), ("rail", 2), ("slab", 2)):
        rows += [track.point_vector(x, kind, derivative) for x in sensors]
    idx = np.full((len(rows), 8), track.n_dofs, dtype=np.int64)
    wgt = np.zeros((len(rows), 8))
    for p, row in enumerate(rows):
        nz = np.flatnonzero(row)
        idx[p, : len(nz)] = nz
        wgt[p, : len(nz)] = row[nz]
    return idx, wgt


def irregularity_profile(irr: IrregularityConfig) -> Callable[[np.ndarray], np.ndarray]:
    """The rail irregularity r(x) [m] (positive down) that ``irr`` describes."""
    random = {
        "wavelength_min": irr.wavelength_min,
        "wavelength_max": irr.wavelength_max,
        "n_waves": irr.n_waves,
        "seed": irr.seed,
    }
    params: dict[str, dict] = {
        "smooth": {},
        "harmonic": {"amplitude": irr.amplitude, "wavelength": irr.wavelength},
        "cosine_dip": {"depth": irr.depth, "length": irr.length, "position": irr.position},
        "cosine_bump": {"depth": irr.depth, "length": irr.length, "position": irr.position},
        "dipped_joint": {"position": irr.position, "angle_total": irr.angle, "length": irr.length},
        "fra": {"track_class": irr.track_class, **random},
        "german": {"level": irr.level, **random},
        "csv": {"path": irr.file},
    }
    return make_profile(irr.type, **params[irr.type])


def _initial_positions(cfg: SimulationConfig, vehicle: VehicleModel | None):  # noqa: ANN202
    """Wheelset and load positions at t = 0, rearmost at ``vehicle.start_position``."""
    rear = cfg.vehicle.start_position
    if vehicle is not None:
        offsets = vehicle.wheel_offsets
        return rear - offsets.min() + offsets, np.zeros(0), np.zeros(0)
    offsets = np.asarray(cfg.vehicle.load_offsets)
    front = rear + offsets.max()
    return np.zeros(0), front - offsets, np.asarray(cfg.vehicle.loads, dtype=float)


def _load_vector(track: TrackModel, x0: np.ndarray, loads: np.ndarray) -> np.ndarray:
    f = np.zeros(track.n_dofs)
    for x, p in zip(x0, loads, strict=True):
        if 0.0 <= x <= track.node_x[-1]:
            f += p * track.point_vector(x)
    return f


def run(
    cfg: SimulationConfig,
    progress: Callable[[int, int], None] | None = None,
) -> RawRun:
    """Run the simulation described by ``cfg`` and return the unlabelled arrays."""
    started = time.perf_counter()
    track = assemble_track(cfg)
    vehicle = build_vehicle(cfg) if cfg.vehicle.model == "manchester" else None
    dt = cfg.solver.time_step
    nm = newmark_constants(dt, cfg.solver.beta, cfg.solver.gamma)
    keff = track.stiffness + nm[0] * track.mass + nm[1] * track.damping
    bw = bandwidth(abs(track.stiffness) + abs(track.mass) + abs(track.damping))
    factor = cholesky_rows(keff, bw)
    m_rows, c_rows = to_rows(track.mass, bw), to_rows(track.damping, bw)

    wheel_x0, load_x0, loads = _initial_positions(cfg, vehicle)
    profile = irregularity_profile(cfg.irregularity)
    per_wheel = cfg.contact.coefficient or hertz_coefficient(
        cfg.contact.wheel_radius, cfg.contact.profile
    )
    coef = cfg.contact.wheels_per_axle * per_wheel
    static = static_equilibrium(
        track, vehicle, wheel_x0, profile(wheel_x0), coef, _load_vector(track, load_x0, loads)
    )
    n = track.n_dofs
    u = np.append(static.track, 0.0)
    v, a = np.zeros(n + 1), np.zeros(n + 1)
    if vehicle is not None:
        veh = vehicle.n_dofs // vehicle.count
        veh_m = np.diag(vehicle.mass)[:veh].copy()
        veh_c = vehicle.damping[:veh, :veh].copy()
        veh_k = vehicle.stiffness[:veh, :veh]
        veh_kinv = np.linalg.inv(veh_k + nm[0] * np.diag(veh_m) + nm[1] * veh_c)
        veh_w = vehicle.gravity[:veh].copy()
        wheel_local = vehicle.wheel_dofs[:4].copy()
        delta_ref = float(np.mean(static.compression))
    else:
        veh_m, veh_c, veh_kinv, veh_w = np.zeros(10), np.zeros((10, 10)), np.zeros((10, 10)), np.zeros(10)
        wheel_local = np.zeros(4, dtype=np.int64)
        delta_ref = 1.0
    z = static.vehicle.copy()
    zd, zdd = np.zeros_like(z), np.zeros_like(z)
    delta = static.compression.copy()

    n_steps = int(np.floor(cfg.duration / dt + 1e-9))
    every = max(1, round(cfg.output.sample_interval / dt)) if cfg.output.sample_interval else 1
    n_samples = n_steps // every + 1
    sensors = cfg.sensors
    probe_idx, probe_w = _probe_table(track, sensors)
    nw, nv = len(wheel_x0), len(z)
    out_probe = np.full((n_samples, 3, len(probe_idx)), np.nan)
    out_found = np.full(n_samples, np.nan)
    out_force = np.full((n_samples, nw), np.nan)
    out_z = np.full((n_samples, nv), np.nan)
    out_zdd = np.full((n_samples, nv), np.nan)
    env = np.tile(np.array([[-np.inf], [np.inf]]), (4, track.n_elements + 1))
    ext_probe = np.tile(np.array([[-np.inf], [np.inf]]), (1, len(probe_idx)))
    ext_force = np.tile(np.array([[-np.inf], [np.inf]]), (1, nw))
    ext_found = np.array([-np.inf, np.inf])
    counters = np.zeros(2, dtype=np.int64)
    found_k = np.append(track.foundation_stiffness, 0.0)
    found_c = np.append(track.foundation_damping, 0.0)
    kernel = run_steps if cfg.solver.backend == "numba" else run_steps.py_func
    rail_el = np.where(track.rail_element_dofs < 0, n, track.rail_element_dofs)
    slab_el = np.where(track.slab_dofs < 0, n, track.slab_dofs)
    tol = cfg.solver.contact_tolerance * delta_ref
    speed = cfg.vehicle.speed
    omega = 2 * np.pi * cfg.vehicle.load_frequency

    status, message, done = "complete", "", 0
    solver_started = time.perf_counter()
    try:
        while done < n_steps or (done == 0 and n_steps == 0):
            count = min(CHUNK_STEPS, n_steps - done)
            t_next = (done + 1 + np.arange(count)) * dt
            if nw and cfg.irregularity.type != "smooth":
                r = profile(wheel_x0[None, :] + speed * t_next[:, None])
            else:
                r = np.zeros((count, nw))
            code, steps, _ = kernel(
                done, count, dt, nm, factor, m_rows, c_rows, u, v, a,
                rail_el, slab_el, track.element_length, speed,
                wheel_x0, np.ascontiguousarray(r, dtype=float), coef, tol,
                cfg.solver.max_iterations, delta,
                veh_kinv, veh_m, veh_c, veh_w, wheel_local, z, zd, zdd,
                load_x0, loads, omega,
                probe_idx, probe_w, found_k, found_c, every,
                out_probe, out_found, out_force, out_z, out_zdd, env, ext_probe, ext_force,
                ext_found, counters,
            )  # fmt: skip
            done += steps
            if code != OK:
                status = "failed"
                message = _failure_message(code, done, dt, wheel_x0, speed, cfg)
                break
            if progress is not None:
                progress(done, n_steps)
            if n_steps == 0:
                break
    except KeyboardInterrupt:
        status = "interrupted"
        message = f"interrupted after {done} of {n_steps} steps (t = {done * dt:.6g} s)"
    solver_time = time.perf_counter() - solver_started
    kept = done // every + 1
    return RawRun(
        config=cfg,
        track=track,
        vehicle=vehicle,
        time=np.arange(kept) * every * dt,
        wheel_x0=wheel_x0,
        load_x0=load_x0,
        probes=out_probe[:kept],
        foundation=out_found[:kept],
        contact_force=out_force[:kept],
        vehicle_state=out_z[:kept],
        vehicle_acceleration=out_zdd[:kept],
        envelope=env,
        probe_extremes=ext_probe,
        force_extremes=ext_force,
        foundation_extremes=ext_found,
        n_steps=n_steps,
        steps_done=done,
        status=status,
        message=message,
        newton_iterations=int(counters[0]),
        static_iterations=static.iterations,
        wall_time=time.perf_counter() - started,
        solver_time=solver_time,
        bandwidth=bw,
    )


def _failure_message(code: int, done: int, dt: float, wheel_x0, speed, cfg) -> str:  # noqa: ANN001
    t = (done + 1) * dt
    where = ""
    if len(wheel_x0):
        where = f", leading wheelset at x = {wheel_x0.max() + speed * t:.4g} m"
    if code == NEWTON_FAILED:
        what = (
            f"the wheel-rail contact Newton iteration did not converge in "
            f"{cfg.solver.max_iterations} iterations"
        )
    elif code == NOT_FINITE:
        what = "the response became infinite or NaN (the integration diverged)"
    else:  # pragma: no cover - defensive
        what = f"the solver stopped with code {code}"
    return (
        f"{what} at step {done + 1} (t = {t:.6g} s{where}); try a smaller "
        f"solver.time_step (now {dt:g} s) or check the irregularity and the parameters"
    )
