"""Validation against the semi-analytic solutions (the paper's section 4.1, theory §7.1).

The FE engine runs a moving load on a finite track chosen long enough that the
start-up transient has died out and the ends do not matter at the measuring
point; its maxima there are compared with the steady state of the infinite
double beam (:mod:`slabtrack.analytic`).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from . import analytic
from .config import SimulationConfig, load_config
from .track.model import double_beam

if TYPE_CHECKING:
    from .results import Result

TABLE1_SPEEDS = (0.0, 50.0, 100.0, 150.0, 200.0, 250.0, 300.0, 350.0, 385.0, 400.0, 450.0)
"""Speeds of the paper's Table 1 [m/s]."""

TABLE1_REFERENCE = dict(
    zip(TABLE1_SPEEDS, (0.0155, 0.0152, 0.01573, 0.0161, 0.0167, 0.0176, 0.0192, 0.022,
                        0.025, 0.0196, 0.0179), strict=True)
)  # fmt: skip
"""The paper's 'Refereed' column, max rail deflection [mm/kN]."""

TABLE1_PAPER_FEM = dict(
    zip(TABLE1_SPEEDS, (0.0155, 0.015, 0.0157, 0.016, 0.0164, 0.0171, 0.0196, 0.021, 0.023,
                        0.0195, 0.0182), strict=True)
)  # fmt: skip
"""The paper's 'Simulated' (its FEM) column [mm/kN]."""

BARS = {"rail_deflection": 0.5, "slab_deflection": 1.0, "rail_moment": 2.0, "slab_moment": 2.0}
"""Largest allowed FE - semi-analytic difference [%] per quantity (issue bars)."""

QUANTITIES = analytic.QUANTITIES


def slowest_decay_rate(beam: analytic.DoubleBeam) -> float:
    """Decay rate [1/s] of free vibration in which rail and slab move together,
    sigma = (c1 + c2) / (2 (m1 + m2)), the slowest of the track (its start-up
    transient travels with the load near the critical speed)."""
    return (beam.pad_damping + beam.bearing_damping) / (2 * (beam.rail_mass + beam.slab_mass))


@dataclass(frozen=True)
class Setup:
    """The finite track chosen for one speed."""

    speed: float
    track_length: float
    start: float
    measure: float
    end: float
    element_length: float
    time_step: float


def choose_setup(
    beam: analytic.DoubleBeam,
    speed: float,
    element_length: float = 0.25,
    decay: float = 1e-3,
    steps_per_element: int = 20,
) -> Setup:
    """Track length and load path for a steady-state measurement at ``speed``.

    The load starts ``v ln(1/decay) / sigma`` (at least 30 m) before the
    measuring point so the start-up transient has decayed by ``decay``.  The
    track extends ``max(40 m, v * 0.35 s)`` beyond the measuring point, so that
    waves running ahead of the load (above the critical speed, faster than it)
    and reflected at the free end arrive only after the load has passed; and
    10 m behind the start.  The load stops 10 m past the measuring point.  The
    time step moves the load a whole fraction 1/n of an element per step, n >= 20,
    with dt at most 1e-4 s: the load is then on the measuring node at one of the
    steps, which matters for the rail moment, whose peak under the load is a cusp
    (missing it by d lowers the maximum by about 2 d / L_rail, L_rail the rail's
    decay length: 1 % for d = 4 mm on the Hussein & Hunt track).
    """
    if speed == 0:
        build_up = 30.0
    else:
        build_up = max(30.0, speed * math.log(1 / decay) / slowest_decay_rate(beam))
    le = element_length
    start = 10.0
    measure = start + math.ceil(build_up / le) * le
    length = measure + math.ceil(max(40.0, 0.35 * speed) / le) * le
    per_element = max(steps_per_element, math.ceil(le / (1e-4 * speed) - 1e-9)) if speed else 1
    dt = 1e-4 if speed == 0 else le / (per_element * speed)
    return Setup(speed, length, start, measure, measure + 10.0, le, dt)


def moving_load_config(base: SimulationConfig, setup: Setup) -> SimulationConfig:
    """The moving 1 kN load configuration for a setup (continuous layers, free ends)."""
    updates = {
        "track.length": setup.track_length,
        "track.element_length": setup.element_length,
        "track.ends": "free",
        "vehicle.model": "moving_load",
        "vehicle.loads": [1000.0],
        "vehicle.load_offsets": [0.0],
        "vehicle.load_frequency": 0.0,
        "vehicle.speed": setup.speed,
        "vehicle.start_position": setup.start if setup.speed else setup.measure,
        "vehicle.end_position": setup.end if setup.speed else "auto",
        "solver.time_step": setup.time_step,
        "solver.duration": "auto" if setup.speed else setup.time_step,
        "output.sensors": [setup.measure],
        "output.sample_interval": "auto" if setup.speed == 0 else max(setup.time_step, 1e-3),
    }
    return base.with_updates(updates)


@dataclass(frozen=True)
class SpeedRow:
    """FE and semi-analytic maxima at one speed (per kN; SI units)."""

    speed: float
    track_length: float
    element_length: float
    time_step: float
    steps: int
    fe_seconds: float
    fe: dict
    reference: dict

    def error(self, name: str) -> float:
        """FE minus semi-analytic, in % of the semi-analytic value."""
        return 100.0 * (self.fe[name] / self.reference[name] - 1.0)


def fe_maxima(cfg: SimulationConfig) -> tuple[dict, int, float]:
    """Run ``cfg`` and return the every-step maxima at its first sensor, per kN."""
    from .simulate import simulate

    started = time.perf_counter()
    res = simulate(cfg, warn=False)  # long tracks near the critical speed are intended here
    if not res.success:
        raise RuntimeError(f"validation run failed: {res.message}")
    return maxima_per_kn(res), int(res.dataset.attrs["steps_done"]), time.perf_counter() - started


def maxima_per_kn(result: Result) -> dict[str, float]:
    """Every-step maxima at the first sensor of a moving-load run, per kN of its load.

    Parameters
    ----------
    result : Result
        A run of one constant moving load (``vehicle.loads``).

    Returns
    -------
    dict[str, float]
        ``rail_deflection``, ``slab_deflection`` [m per kN], ``rail_moment``,
        ``slab_moment`` [N m per kN] (the quantities of :data:`analytic.QUANTITIES`).
    """
    m = result.metrics()
    scale = 1000.0 / result.config.vehicle.loads[0]
    return {q: m[f"max_{q}"] * scale for q in analytic.QUANTITIES}


def validate_speed(
    speed: float, base: SimulationConfig | None = None, element_length: float = 0.25
) -> SpeedRow:
    """FE against the semi-analytic steady state for a 1 kN load at ``speed``."""
    base = base or load_config(preset="hussein-hunt-2006")
    beam = double_beam(base)
    setup = choose_setup(beam, speed, element_length)
    fe, steps, seconds = fe_maxima(moving_load_config(base, setup))
    ref = analytic.max_response(beam, speed, load=1000.0)
    reference = {name: ref[name] for name in QUANTITIES}
    return SpeedRow(speed, setup.track_length, element_length, setup.time_step, steps, seconds,
                    fe, reference)  # fmt: skip


def table_rows(rows: list[SpeedRow]) -> list[dict]:
    """Flat rows for CSV: Table 1 columns, our values and the differences (mm/kN, N m/kN)."""
    out = []
    for row in rows:
        r = {
            "speed_m_s": row.speed,
            "paper_reference_mm_per_kN": TABLE1_REFERENCE.get(row.speed, np.nan),
            "paper_fem_mm_per_kN": TABLE1_PAPER_FEM.get(row.speed, np.nan),
        }
        for name in QUANTITIES:
            unit = 1e3 if "deflection" in name else 1.0
            r[f"semi_analytic_{name}"] = row.reference[name] * unit
            r[f"fe_{name}"] = row.fe[name] * unit
            r[f"fe_error_{name}_percent"] = row.error(name)
        ref = r["paper_reference_mm_per_kN"]
        r["semi_analytic_vs_paper_reference_percent"] = 100 * (
            r["semi_analytic_rail_deflection"] / ref - 1
        )
        r["paper_fem_vs_semi_analytic_percent"] = 100 * (
            r["paper_fem_mm_per_kN"] / r["semi_analytic_rail_deflection"] - 1
        )
        r["track_length_m"] = row.track_length
        r["element_length_m"] = row.element_length
        r["time_step_s"] = row.time_step
        r["steps"] = row.steps
        r["fe_seconds"] = row.fe_seconds
        out.append(r)
    return out


def worst_errors(rows: list[SpeedRow]) -> dict[str, tuple[float, float]]:
    """Largest |FE error| [%] per quantity and the speed where it occurs."""
    worst = {}
    for name in QUANTITIES:
        errs = [(abs(r.error(name)), r.speed) for r in rows]
        worst[name] = max(errs)
    return worst


# ---- coupled-model checks -------------------------------------------------------
def standing_vehicle_check(cfg: SimulationConfig | None = None) -> dict:
    """Static vehicle: contact force of each wheelset against its axle load."""
    from .solver.driver import Simulation

    cfg = cfg or load_config(preset="paper")
    sim = Simulation(cfg.with_updates({"vehicle.speed": 0.0, "solver.duration": 1e-3}))
    axle = cfg.vehicle.static_axle_force
    forces = sim.static.contact_force
    return {
        "axle_load_N": axle,
        "contact_forces_N": forces.tolist(),
        "max_error_percent": float(100 * np.max(np.abs(forces / axle - 1))),
    }


def superposition_check(cfg: SimulationConfig | None = None) -> dict:
    """Smooth track at the configured speed: mid-track rail and slab deflection and
    bending moment of the coupled FE run against the superposed semi-analytic moving
    axle loads (the static axle loads at the wheelset positions, infinite double beam).

    The deflections are interpolated from a fine grid in the moving coordinate; the
    moments, which have a cusp under each wheel, are evaluated at the wheels' exact
    distances from the sensor at every stored time.
    """
    from .simulate import simulate

    cfg = cfg or load_config(preset="paper")
    res = simulate(cfg)
    ds = res.dataset
    beam = double_beam(cfg)
    x_sensor = float(ds.sensor[0])
    pos = ds.wheel_position.values
    axle = cfg.vehicle.static_axle_force
    # moving coordinate of the sensor relative to each wheel: s = x_sensor - x_wheel
    s = np.linspace((x_sensor - pos).min(), (x_sensor - pos).max(), 4001)
    unit = analytic.moving_load_response(beam, cfg.vehicle.speed, s, load=1.0)
    exact = analytic.moving_load_response(beam, cfg.vehicle.speed, x_sensor - pos, load=1.0)
    out = {}
    for name in ("rail_deflection", "slab_deflection", "rail_moment", "slab_moment"):
        if "deflection" in name:
            ref = axle * np.interp(x_sensor - pos, s, getattr(unit, name)).sum(axis=1)
        else:
            ref = axle * getattr(exact, name).sum(axis=1)
        fe = ds[name].values[:, 0]
        scale, unit_name = (1e3, "mm") if "deflection" in name else (1e-3, "kNm")
        out[name] = {
            f"fe_max_{unit_name}": float(fe.max() * scale),
            f"semi_analytic_max_{unit_name}": float(ref.max() * scale),
            "error_percent": float(100 * (fe.max() / ref.max() - 1)),
            "max_history_difference_percent_of_peak": float(
                100 * np.abs(fe - ref).max() / ref.max()
            ),
        }
    return out


def harmonic_load_check(
    speed: float = 50.0, frequency: float = 10.0, base: SimulationConfig | None = None,
    element_length: float = 0.25, ahead: float = 0.0,
) -> dict:  # fmt: skip
    """Moving harmonic load P cos(2 pi f t): FE rail deflection history at the measuring
    point, while the load passes it, against the semi-analytic steady state.

    Above the track's bounce cut-on frequency sqrt(k2 / (m1 + m2)) / 2 pi (18.8 Hz
    on the Hussein & Hunt track) the load radiates waves that reflect at the
    finite track's ends: give them ``ahead`` more metres of track to run.
    """
    from .simulate import simulate

    base = base or load_config(preset="hussein-hunt-2006")
    beam = double_beam(base)
    setup = choose_setup(beam, speed, element_length)
    setup = replace(setup, track_length=setup.track_length + ahead)
    cfg = moving_load_config(base, setup).with_updates(
        {"vehicle.load_frequency": frequency, "output.sample_interval": "auto"}
    )
    ds = simulate(cfg).dataset
    t = ds.time.values
    x_load = ds.load_position.values[:, 0]
    near = np.flatnonzero(np.abs(setup.measure - x_load) <= 8.0)
    near = near[:: max(1, len(near) // 200)]
    s = setup.measure - x_load[near]
    fe = ds.rail_deflection.values[near, 0]
    ref = np.array([
        analytic.moving_load_response(beam, speed, np.array([si]), load=1000.0,
                                      frequency=frequency, t=ti).rail_deflection[0]
        for si, ti in zip(s, t[near], strict=True)
    ])  # fmt: skip
    peak = np.abs(ref).max()
    return {
        "speed_m_s": speed,
        "frequency_hz": frequency,
        "max_difference_percent_of_peak": float(100 * np.abs(fe - ref).max() / peak),
        "fe_peak_mm": float(np.abs(fe).max() * 1e3),
        "semi_analytic_peak_mm": float(peak * 1e3),
    }


def _validate_speed_task(args: tuple) -> SpeedRow:
    speed, element_length = args
    return validate_speed(speed, element_length=element_length)


MOMENT_LENGTHS = (0.5, 0.25)
"""Element lengths [m] at which ``validate`` reports the bending-moment errors."""


def moment_rows(rows_by_length: dict[float, list[SpeedRow]]) -> list[dict]:
    """Flat rows: speed, and rail and slab moment FE errors [%] at each element length."""
    speeds = sorted({r.speed for rows in rows_by_length.values() for r in rows})
    out = []
    for v in speeds:
        row: dict = {"speed_m_s": v}
        for le, rows in rows_by_length.items():
            hit = [r for r in rows if r.speed == v]
            for name in ("rail_moment", "slab_moment"):
                row[f"fe_error_{name}_percent_l{le:g}"] = hit[0].error(name) if hit else np.nan
        out.append(row)
    return out


@dataclass
class Validation:
    """The outcome of :func:`compute_validation` (nothing printed, nothing written).

    Attributes
    ----------
    rows : list of SpeedRow
        FE and semi-analytic maxima per speed (fastest first, as computed).
    table : list of dict
        :func:`table_rows`, slowest first: the CSV and the printed table.
    checks : dict
        The coupled-model checks (standing vehicle, superposition, harmonic load).
    worst : dict
        :func:`worst_errors`.
    ok : bool
        Every FE error within :data:`BARS` and the standing vehicle within 0.1 %.
    seconds : float
        Wall time.
    element_length : float
        FE element length [m].
    moments : list of dict
        :func:`moment_rows`: rail and slab moment errors at every :data:`MOMENT_LENGTHS`.
    worst_moment : dict
        Largest moment error [%] per element length and beam.
    """

    rows: list
    table: list
    checks: dict
    worst: dict
    ok: bool
    seconds: float
    element_length: float
    moments: list
    worst_moment: dict

    def summary(self) -> dict:
        """The JSON summary: worst errors, bars, checks, verdict, wall time."""
        return {
            "worst_fe_error_percent": {k: {"error": e, "speed": v}
                                       for k, (e, v) in self.worst.items()},
            "bars_percent": BARS,
            "checks": self.checks,
            "within_tolerance": bool(self.ok),
            "wall_seconds": self.seconds,
            "element_length": self.element_length,
            "worst_moment_error_percent_by_element_length": self.worst_moment,
            "moment_errors_percent": self.moments,
        }  # fmt: skip


def compute_validation(
    speeds: list[float] | None = None,
    element_length: float = 0.25,
    workers: int = 2,
    progress=None,  # noqa: ANN001
) -> Validation:
    """The whole validation: Table 1 rows (FE in parallel processes), the bending-moment
    errors also at the other :data:`MOMENT_LENGTHS`, and the coupled checks.

    Parameters
    ----------
    speeds : list of float, optional
        Load speeds [m/s]; default :data:`TABLE1_SPEEDS`.
    element_length : float
        FE element length [m].
    workers : int
        Parallel processes for the speeds (1: in this process).
    progress : callable, optional
        ``progress(done, total)`` after each speed and each coupled check.

    Returns
    -------
    Validation
    """
    from concurrent.futures import ProcessPoolExecutor, as_completed

    speeds = sorted(speeds, reverse=True) if speeds else sorted(TABLE1_SPEEDS, reverse=True)
    started = time.perf_counter()
    lengths = [element_length] + [le for le in MOMENT_LENGTHS if le != element_length]
    tasks = [(v, le) for le in lengths for v in speeds]
    total, done = len(tasks) + 3, 0

    def tick() -> None:
        nonlocal done
        done += 1
        if progress is not None:
            progress(done, total)

    if progress is not None:
        progress(0, total)
    if workers > 1:
        with ProcessPoolExecutor(max_workers=workers) as pool:
            futures = {pool.submit(_validate_speed_task, t): i for i, t in enumerate(tasks)}
            by_index = {}
            for future in as_completed(futures):
                by_index[futures[future]] = future.result()
                tick()
        done_rows = [by_index[i] for i in range(len(tasks))]
    else:
        done_rows = []
        for t in tasks:
            done_rows.append(_validate_speed_task(t))
            tick()
    by_length = {le: [r for r, t in zip(done_rows, tasks, strict=True) if t[1] == le]
                 for le in lengths}  # fmt: skip
    rows = by_length[element_length]
    moments = moment_rows({le: by_length[le] for le in sorted(lengths, reverse=True)})
    worst_moment = {
        f"{le:g}": {name: max(abs(r.error(name)) for r in by_length[le])
                    for name in ("rail_moment", "slab_moment")}
        for le in lengths
    }  # fmt: skip
    table = sorted(table_rows(rows), key=lambda r: r["speed_m_s"])
    checks = {}
    for name, check in (("standing_vehicle", standing_vehicle_check),
                        ("superposition_80kmh", superposition_check),
                        ("harmonic_10Hz", harmonic_load_check)):  # fmt: skip
        checks[name] = check()
        tick()
    worst = worst_errors(rows)
    ok = all(worst[name][0] <= BARS[name] for name in QUANTITIES)
    ok &= all(err <= BARS[name] for le in worst_moment.values() for name, err in le.items())
    ok &= checks["standing_vehicle"]["max_error_percent"] <= 0.1
    return Validation(rows, table, checks, worst, bool(ok), time.perf_counter() - started,
                      element_length, moments, worst_moment)  # fmt: skip


def write_validation(validation: Validation, out_dir) -> dict:  # noqa: ANN001
    """Write ``validation.csv`` (SI and per-kN columns named with their units),
    ``validation.json`` and ``figure4.png`` into ``out_dir``, each atomically.

    Returns
    -------
    dict
        File name to path.
    """
    import json
    from pathlib import Path

    import pandas as pd

    from .outputs import atomic_write
    from .plotting import plot_validation

    out_dir = Path(out_dir)
    frame = pd.DataFrame(validation.table)
    base = load_config(preset="hussein-hunt-2006")
    summary = validation.summary()
    return {
        "validation.csv": atomic_write(out_dir / "validation.csv",
                                       lambda p: frame.to_csv(p, index=False)),
        "figure4.png": atomic_write(out_dir / "figure4.png",
                                    lambda p: plot_validation(validation.table, double_beam(base),
                                                              p)),
        "validation.json": atomic_write(out_dir / "validation.json",
                                        lambda p: p.write_text(json.dumps(summary, indent=2))),
        "validation_moments.csv": atomic_write(
            out_dir / "validation_moments.csv",
            lambda p: pd.DataFrame(validation.moments).to_csv(p, index=False)),
    }  # fmt: skip


def validation_lines(validation: Validation) -> list[str]:
    """The validation as text for a console: the Table 1 comparison (units in the
    headers), the coupled checks and the verdict (plain text, no markup)."""
    table, checks = validation.table, validation.checks
    lines = [
        "Moving 1 kN load on the Hussein & Hunt double beam (paper Table 1); deflections in "
        "mm per kN:",
        f"{'v [m/s]':>7} {'paper ref':>9} {'paper FEM':>9} {'semi-an.':>9} {'FE':>9} "
        f"{'ref %':>7} {'pFEM %':>7} | FE error %: {'w_rail':>7} {'w_slab':>7} "
        f"{'M_rail':>7} {'M_slab':>7} {'L [m]':>7}",
    ]  # fmt: skip
    columns = (
        ("speed_m_s", "7.0f"), ("paper_reference_mm_per_kN", "9.5f"),
        ("paper_fem_mm_per_kN", "9.5f"), ("semi_analytic_rail_deflection", "9.5f"),
        ("fe_rail_deflection", "9.5f"), ("semi_analytic_vs_paper_reference_percent", "+7.2f"),
        ("paper_fem_vs_semi_analytic_percent", "+7.2f"),
    ) + tuple((f"fe_error_{q}_percent", "+7.3f") for q in QUANTITIES)  # fmt: skip
    for r in table:
        cells = [format(r[key], spec) for key, spec in columns]
        lines.append(" ".join(cells[:7]) + " | " + " " * 12 + " ".join(cells[7:])
                     + f" {r['track_length_m']:7.1f}")  # fmt: skip
    lines.append("(v: load speed; ref %: semi-analytic vs the paper's reference; pFEM %: the "
                 "paper's FEM vs semi-analytic; L: FE track length)")  # fmt: skip
    moments = validation.moments
    lines.append("Bending moments from element equilibrium, FE error % against semi-analytic:")
    keys = [k for k in moments[0] if k != "speed_m_s"]
    labels = [f"M_{k.split('_')[2]} l={k.rsplit('_l', 1)[1]} m" for k in keys]
    lines.append(f"{'v [m/s]':>7} " + " ".join(f"{label:>16}" for label in labels))
    for r in moments:
        lines.append(f"{r['speed_m_s']:7.0f} " + " ".join(f"{r[k]:+16.4f}" for k in keys))
    sv, sp, hl = checks["standing_vehicle"], checks["superposition_80kmh"], checks["harmonic_10Hz"]
    lines.append("Coupled-model checks:")
    lines.append(f"  vehicle standing still: largest wheelset load error "
                 f"{sv['max_error_percent']:.2e} % of the axle load {sv['axle_load_N'] / 1e3:.2f} "
                 "kN (bar 0.1 %)")  # fmt: skip
    for name, item in sp.items():
        unit = "mm" if "deflection" in name else "kNm"
        shown = "kN m" if unit == "kNm" else unit
        lines.append(f"  80 km/h smooth track, {name} at mid-track: FE "
                     f"{item[f'fe_max_{unit}']:.4f} {shown}, superposed semi-analytic axle loads "
                     f"{item[f'semi_analytic_max_{unit}']:.4f} {shown} "
                     f"({item['error_percent']:+.3f} %)")  # fmt: skip
    lines.append(
        f"  moving harmonic load ({hl['frequency_hz']:g} Hz at {hl['speed_m_s']:g} m/s): "
        f"largest history difference {hl['max_difference_percent_of_peak']:.4f} % of peak"
    )
    name, (err, speed) = max(validation.worst.items(), key=lambda kv: kv[1][0] / BARS[kv[0]])
    lines.append(
        f"Largest FE error: {err:.3f} % ({name} at {speed:g} m/s; bars: "
        + ", ".join(f"{k} {b} %" for k, b in BARS.items())
        + f") -> {'within' if validation.ok else 'OUTSIDE'} tolerance; "
        f"{validation.seconds:.0f} s"
    )
    return lines


def run_validation(
    out_dir,  # noqa: ANN001
    speeds: list[float] | None = None,
    element_length: float = 0.25,
    workers: int = 2,
    echo=print,  # noqa: ANN001
    progress=None,  # noqa: ANN001
) -> bool:
    """For scripts: :func:`compute_validation` (``progress(done, total)`` as it goes),
    :func:`write_validation` into ``out_dir`` and :func:`validation_lines` through
    ``echo``.  Returns True when every FE error is within :data:`BARS`
    (``slabtrack validate`` calls the three itself)."""
    validation = compute_validation(speeds, element_length, workers, progress)
    write_validation(validation, out_dir)
    for line in validation_lines(validation):
        echo(line)
    echo(f"written to {out_dir}/")
    return validation.ok
