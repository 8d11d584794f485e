"""Regenerate ``docs/validation.md`` and its figures.

Run from the repository root (or anywhere)::

    python docs/make_validation.py

It does three things and prints its progress:

1. the paper's Table 1 comparison (``slabtrack validate`` through
   :func:`slabtrack.validation.run_validation`, in a temporary folder): the
   FE maxima of a moving 1 kN load on the Hussein & Hunt double beam against
   the semi-analytic steady state of the infinite double beam, and the
   coupled-model checks; its Figure 4 is copied to
   ``docs/validation_figure4.png``;
2. mesh convergence: the same FE maxima at v = 0 and 150 m/s for element
   lengths 1, 0.5, 0.25 and 0.125 m with a time step small enough that its
   error is negligible, against :func:`slabtrack.analytic.max_response`;
3. time-step convergence: the FE maxima at v = 150 m/s with 0.25 m elements
   for five time steps, against a run with a much smaller one and against
   the semi-analytic value; and the mid-track rail deflection history of the
   coupled vehicle-track model (paper preset over a harmonic irregularity)
   against a run with a much smaller time step.

The observed rates are slopes of least-squares lines through log(error)
against log(l) or log(dt) (:func:`numpy.polyfit`).  Outputs:
``docs/validation.md``, ``docs/convergence.png``, ``docs/validation_figure4.png``.
The FE runs use two worker processes; the whole script takes a few minutes.
"""

from __future__ import annotations

import json
import shutil
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import replace
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

import slabtrack  # noqa: E402
from slabtrack import analytic, validation  # noqa: E402

DOCS = Path(__file__).resolve().parent
WORKERS = 2
QUANTITIES = analytic.QUANTITIES
LABELS = {
    "rail_deflection": "rail deflection",
    "slab_deflection": "slab deflection",
    "rail_moment": "rail moment",
    "slab_moment": "slab moment",
}

MESH_SPEEDS = (0.0, 150.0)
"""Load speeds of the mesh study [m/s]."""
MESH_LENGTHS = (1.0, 0.5, 0.25, 0.125)
"""Element lengths of the mesh study [m]."""
MESH_STEPS_PER_FINEST_ELEMENT = 40
"""Mesh study time step: the load moves 1/40 of the finest element per step."""

TIME_SPEED = 150.0
"""Load speed of the moving-load time-step study [m/s]."""
TIME_ELEMENT = 0.25
"""Element length of the time-step studies' moving-load runs [m]."""
TIME_DIVISIONS = (5, 10, 20, 40, 80)
"""Time steps dt = l / (n v) of the moving-load time-step study."""
TIME_REFERENCE_DIVISION = 320
"""The reference run of the time-step study: dt = l / (320 v)."""

COUPLED_STEPS = (2.5e-5, 1.25e-5, 6.25e-6, 3.125e-6)
"""Time steps of the coupled-model study [s]."""
COUPLED_REFERENCE_STEP = 7.8125e-7
"""Time step of the coupled-model reference run [s]."""
COUPLED_UPDATES = {
    "track.length": 40.0,
    "vehicle.start_position": 2.0,
    "solver.duration": 0.03,
    "output.sample_interval": 2e-3,
    "irregularity.type": "harmonic",
    "irregularity.amplitude": 1e-4,
    "irregularity.wavelength": 0.9,
}
"""The coupled run (as tests/test_solver.py::_mid_history): paper preset on a 40 m track,
vehicle at 80 km/h over a 0.1 mm, 0.9 m harmonic irregularity for 0.03 s."""


# ---- FE runs (executed in worker processes) --------------------------------------------------
def moving_load_maxima(speed: float, element_length: float, time_step: float) -> dict:
    """FE maxima per kN at the measuring point of the validation setup for ``speed``,
    with the given element length and time step (everything else as in
    :func:`slabtrack.validation.validate_speed`)."""
    base = slabtrack.load_config(preset="hussein-hunt-2006")
    beam = validation.double_beam(base)
    setup = replace(validation.choose_setup(beam, speed, element_length), time_step=time_step)
    fe, steps, seconds = validation.fe_maxima(validation.moving_load_config(base, setup))
    return {"fe": fe, "steps": steps, "seconds": seconds, "track_length": setup.track_length}


def coupled_history(time_step: float) -> np.ndarray:
    """Mid-track rail deflection history [m] of the coupled run with ``time_step``,
    sampled every 2 ms."""
    cfg = slabtrack.load_config(preset="paper").with_updates(
        {**COUPLED_UPDATES, "solver.time_step": time_step}
    )
    return slabtrack.simulate(cfg).dataset.rail_deflection.values[:, 0]


def _task(job: tuple) -> tuple:
    kind, key, args = job
    started = time.perf_counter()
    out = moving_load_maxima(*args) if kind == "moving" else coupled_history(*args)
    return kind, key, out, time.perf_counter() - started


def run_jobs(jobs: list[tuple], workers: int = WORKERS) -> dict:
    """Run ``(kind, key, args)`` jobs in parallel; results by ``(kind, key)``."""
    results = {}
    with ProcessPoolExecutor(max_workers=workers) as pool:
        futures = [pool.submit(_task, job) for job in jobs]
        for done, future in enumerate(as_completed(futures), 1):
            kind, key, out, seconds = future.result()
            results[kind, key] = out
            print(f"  [{done}/{len(jobs)}] {kind} {key}: {seconds:.1f} s", flush=True)
    return results


# ---- analysis ---------------------------------------------------------------------------------
def observed_rate(steps: np.ndarray, errors: np.ndarray) -> float:
    """Slope of the least-squares line through (log step, log |error|)."""
    return float(np.polyfit(np.log(steps), np.log(np.abs(errors)), 1)[0])


def mesh_study(results: dict, beam: analytic.DoubleBeam) -> dict:
    """Relative errors [-] of the FE maxima against the semi-analytic values, per speed."""
    out = {}
    for speed in MESH_SPEEDS:
        ref = analytic.max_response(beam, speed, load=1000.0)
        errors = {
            q: np.array([results["moving", (speed, le)]["fe"][q] / ref[q] - 1
                         for le in MESH_LENGTHS])
            for q in QUANTITIES
        }  # fmt: skip
        out[speed] = {
            "reference": {q: ref[q] for q in QUANTITIES},
            "errors": errors,
            "rates": {q: observed_rate(np.array(MESH_LENGTHS), errors[q]) for q in QUANTITIES},
        }
    return out


def time_study(results: dict, beam: analytic.DoubleBeam) -> dict:
    """Relative errors [-] of the FE maxima against the reference-step run (time error
    alone) and against the semi-analytic values (time and mesh error)."""
    dts = np.array([TIME_ELEMENT / (n * TIME_SPEED) for n in TIME_DIVISIONS])
    fine = results["moving", ("time", TIME_REFERENCE_DIVISION)]["fe"]
    ref = analytic.max_response(beam, TIME_SPEED, load=1000.0)
    runs = [results["moving", ("time", n)]["fe"] for n in TIME_DIVISIONS]
    time_err = {q: np.array([r[q] / fine[q] - 1 for r in runs]) for q in QUANTITIES}
    total_err = {q: np.array([r[q] / ref[q] - 1 for r in runs]) for q in QUANTITIES}
    return {
        "dt": dts,
        "reference_dt": TIME_ELEMENT / (TIME_REFERENCE_DIVISION * TIME_SPEED),
        "time_errors": time_err,
        "total_errors": total_err,
        "mesh_error": {q: fine[q] / ref[q] - 1 for q in QUANTITIES},
        "rates": {q: observed_rate(dts, time_err[q]) for q in QUANTITIES},
    }


def coupled_study(results: dict) -> dict:
    """Largest difference of the mid-track rail deflection history from the reference
    run, absolute [m] and relative to the reference history's peak."""
    ref = results["coupled", COUPLED_REFERENCE_STEP]
    dts = np.array(COUPLED_STEPS)
    errors = np.array([np.abs(results["coupled", dt] - ref).max() for dt in COUPLED_STEPS])
    return {
        "dt": dts,
        "errors": errors,
        "relative": errors / np.abs(ref).max(),
        "peak": float(np.abs(ref).max()),
        "rate_all": observed_rate(dts, errors),
        "rate_coarse": observed_rate(dts[:3], errors[:3]),
        "rate_fine": observed_rate(dts[-3:], errors[-3:]),
    }


# ---- figure ------------------------------------------------------------------------------------
def _slope_line(ax, x: np.ndarray, y0: float, order: int, label: str) -> None:  # noqa: ANN001
    """A reference line of slope ``order`` through (x[0], y0)."""
    ax.plot(x, y0 * (x / x[0]) ** order, color="0.55", ls=":", lw=1.2)
    ax.annotate(label, (x[-1], y0 * (x[-1] / x[0]) ** order), color="0.4", fontsize=8,
                xytext=(3, -3), textcoords="offset points")  # fmt: skip


def plot_convergence(mesh: dict, timing: dict, coupled: dict, path: Path) -> None:
    """Three log-log panels: error against l, against dt (moving load), against dt
    (coupled model), with reference slopes."""
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.6), constrained_layout=True)
    colors = dict(zip(QUANTITIES, ("C0", "C1", "C2", "C3"), strict=True))
    le = np.array(MESH_LENGTHS)

    ax = axes[0]
    for speed, style in zip(MESH_SPEEDS, ("o-", "s--"), strict=True):
        for q in QUANTITIES:
            ax.loglog(le, 100 * np.abs(mesh[speed]["errors"][q]), style, color=colors[q],
                      ms=4, mfc="none" if speed else colors[q],
                      label=f"{LABELS[q]}, v = {speed:g} m/s")  # fmt: skip
    top = max(100 * np.abs(mesh[s]["errors"][q][0]) for s in MESH_SPEEDS for q in QUANTITIES)
    low = min(100 * np.abs(mesh[s]["errors"]["rail_deflection"][0]) for s in MESH_SPEEDS)
    _slope_line(ax, le, 1.5 * top, 2, "$l^2$")
    _slope_line(ax, le, 0.5 * low, 4, "$l^4$")
    ax.set_xlabel("element length l [m]")
    ax.set_ylabel("|FE max / semi-analytic max - 1| [%]")
    ax.set_title("mesh (moving 1 kN load, dt negligible)", fontsize=10)
    ax.legend(fontsize=7, ncol=1, loc="lower right")

    ax = axes[1]
    dts = timing["dt"]
    for q in QUANTITIES:
        ax.loglog(dts, 100 * np.abs(timing["time_errors"][q]), "o-", color=colors[q], ms=4,
                  label=f"{LABELS[q]}: vs dt = {timing['reference_dt']:.2g} s")  # fmt: skip
    ax.loglog(dts, 100 * np.abs(timing["total_errors"]["rail_deflection"]), "x--",
              color=colors["rail_deflection"], label="rail deflection: vs semi-analytic")  # fmt: skip
    top = max(100 * np.abs(timing["time_errors"][q][0]) for q in QUANTITIES)
    _slope_line(ax, dts, 1.5 * top, 2, "$dt^2$")
    ax.set_xlabel("time step dt [s]")
    ax.set_ylabel("|FE max / reference - 1| [%]")
    ax.set_title(f"time step (moving load, v = {TIME_SPEED:g} m/s, l = {TIME_ELEMENT:g} m)",
                 fontsize=10)  # fmt: skip
    ax.legend(fontsize=7, loc="lower right")

    ax = axes[2]
    ax.loglog(coupled["dt"], 100 * coupled["relative"], "o-", color="C4",
              label="mid-track rail deflection history")  # fmt: skip
    _slope_line(ax, coupled["dt"], 1.5 * 100 * coupled["relative"][0], 2, "$dt^2$")
    ax.set_xlabel("time step dt [s]")
    ax.set_ylabel(f"max |w - w_ref| / max |w_ref| [%] (dt_ref = {COUPLED_REFERENCE_STEP:g} s)")
    ax.set_title("time step (coupled vehicle, harmonic irregularity)", fontsize=10)
    ax.legend(fontsize=7, loc="lower right")
    for ax in axes:
        ax.grid(alpha=0.3, which="both")
    fig.savefig(path, dpi=110)
    plt.close(fig)


# ---- markdown ----------------------------------------------------------------------------------
def _md_table(header: list[str], rows: list[list[str]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---:" for _ in header) + "|"]
    lines += ["| " + " | ".join(row) + " |" for row in rows]
    return "\n".join(lines)


def _pct(x: float, digits: int = 2) -> str:
    return f"{100 * x:+.{digits}e} %" if abs(100 * x) < 1e-2 else f"{100 * x:+.4f} %"


def table1_markdown(frame: pd.DataFrame) -> str:
    """The Table 1 comparison and the FE errors of the four quantities."""
    rows1, rows2 = [], []
    for r in frame.to_dict("records"):
        rows1.append([
            f"{r['speed_m_s']:g}", f"{r['paper_reference_mm_per_kN']:.5f}",
            f"{r['paper_fem_mm_per_kN']:.5f}", f"{r['semi_analytic_rail_deflection']:.5f}",
            f"{r['fe_rail_deflection']:.5f}",
            f"{r['semi_analytic_vs_paper_reference_percent']:+.2f}",
            f"{r['paper_fem_vs_semi_analytic_percent']:+.2f}",
            f"{r['fe_error_rail_deflection_percent']:+.4f}",
        ])  # fmt: skip
        rows2.append(
            [f"{r['speed_m_s']:g}"]
            + [f"{r[f'semi_analytic_{q}']:.5g}" for q in QUANTITIES[1:]]
            + [f"{r[f'fe_error_{q}_percent']:+.4f}" for q in QUANTITIES]
            + [f"{r['track_length_m']:.1f}", f"{r['time_step_s']:.3g}", f"{r['steps']:d}"]
        )
    t1 = _md_table(
        ["v [m/s]", "paper reference", "paper FEM", "semi-analytic", "slabtrack FE",
         "semi-an. vs paper ref. [%]", "paper FEM vs semi-an. [%]", "FE vs semi-an. [%]"],
        rows1,
    )  # fmt: skip
    t2 = _md_table(
        ["v [m/s]", "slab defl. [mm/kN]", "rail moment [N m/kN]", "slab moment [N m/kN]",
         "FE err. rail defl. [%]", "FE err. slab defl. [%]", "FE err. rail moment [%]",
         "FE err. slab moment [%]", "track [m]", "dt [s]", "steps"],
        rows2,
    )  # fmt: skip
    return t1, t2


def mesh_markdown(mesh: dict) -> str:
    """One table per speed: relative errors per element length and the fitted rates."""
    parts = []
    for speed in MESH_SPEEDS:
        m = mesh[speed]
        rows = [[f"{le:g}"] + [_pct(m["errors"][q][i]) for q in QUANTITIES]
                for i, le in enumerate(MESH_LENGTHS)]  # fmt: skip
        rows.append(["**observed rate**"] + [f"**{m['rates'][q]:.2f}**" for q in QUANTITIES])
        ref = m["reference"]
        parts.append(
            f"v = {speed:g} m/s (semi-analytic maxima per kN: rail "
            f"{ref['rail_deflection'] * 1e3:.6f} mm, slab {ref['slab_deflection'] * 1e3:.6f} mm, "
            f"rail moment {ref['rail_moment']:.3f} N m, slab moment {ref['slab_moment']:.3f} N m)"
            "\n\n" + _md_table(["l [m]"] + [LABELS[q] for q in QUANTITIES], rows)
        )
    return "\n\n".join(parts)


def time_markdown(timing: dict, coupled: dict) -> tuple[str, str]:
    """The moving-load and coupled time-step tables."""
    rows = []
    for i, (n, dt) in enumerate(zip(TIME_DIVISIONS, timing["dt"], strict=True)):
        rows.append([f"l/({n} v) = {dt:.4g}"]
                    + [_pct(timing["time_errors"][q][i]) for q in QUANTITIES]
                    + [_pct(timing["total_errors"]["rail_deflection"][i])])  # fmt: skip
    rows.append(["**observed rate**"] + [f"**{timing['rates'][q]:.2f}**" for q in QUANTITIES]
                + [""])  # fmt: skip
    t1 = _md_table(["dt [s]"] + [f"{LABELS[q]} vs fine dt" for q in QUANTITIES]
                   + ["rail deflection vs semi-analytic"], rows)  # fmt: skip
    rows = [[f"{dt:.5g}", f"{e * 1e9:.4g}", f"{100 * r:.3e} %"]
            for dt, e, r in zip(coupled["dt"], coupled["errors"], coupled["relative"],
                                strict=True)]  # fmt: skip
    t2 = _md_table(["dt [s]", "max abs difference [nm]", "relative to peak"], rows)
    return t1, t2


def write_markdown(path: Path, frame: pd.DataFrame, summary: dict, mesh: dict, timing: dict,
                   coupled: dict, seconds: dict) -> None:  # fmt: skip
    """Assemble docs/validation.md from the measured numbers."""
    t1, t2 = table1_markdown(frame)
    tm1, tm2 = time_markdown(timing, coupled)
    worst = summary["worst_fe_error_percent"]
    checks = summary["checks"]
    sv, sp, hl = checks["standing_vehicle"], checks["superposition_80kmh"], checks["harmonic_10Hz"]
    mr = {s: mesh[s]["rates"] for s in MESH_SPEEDS}
    text = TEMPLATE.format(
        table1=t1,
        table1_errors=t2,
        element_length=summary["element_length"],
        worst="\n".join(
            f"- {LABELS[q]}: {worst[q]['error']:.4f} % at {worst[q]['speed']:g} m/s "
            f"(bar {summary['bars_percent'][q]:g} %)"
            for q in QUANTITIES
        ),
        within="within" if summary["within_tolerance"] else "NOT within",
        sv_err=sv["max_error_percent"],
        sv_axle=sv["axle_load_N"] / 1e3,
        sp_rail=sp["rail_deflection"]["error_percent"],
        sp_slab=sp["slab_deflection"]["error_percent"],
        sp_hist=sp["rail_deflection"]["max_history_difference_percent_of_peak"],
        hl_err=hl["max_difference_percent_of_peak"],
        mesh_tables=mesh_markdown(mesh),
        mesh_dt=min(MESH_LENGTHS) / (MESH_STEPS_PER_FINEST_ELEMENT * max(MESH_SPEEDS)),
        lengths=", ".join(f"{le:g}" for le in MESH_LENGTHS),
        r0w=mr[0.0]["rail_deflection"], r0s=mr[0.0]["slab_deflection"],
        r0m=mr[0.0]["rail_moment"], r0n=mr[0.0]["slab_moment"],
        r1w=mr[150.0]["rail_deflection"], r1s=mr[150.0]["slab_deflection"],
        r1m=mr[150.0]["rail_moment"], r1n=mr[150.0]["slab_moment"],
        time_table=tm1,
        coupled_table=tm2,
        t_speed=TIME_SPEED,
        t_le=TIME_ELEMENT,
        t_ref=timing["reference_dt"],
        t_ref_n=TIME_REFERENCE_DIVISION,
        t_rates=", ".join(f"{LABELS[q]} {timing['rates'][q]:.2f}" for q in QUANTITIES),
        t_mesh=", ".join(f"{LABELS[q]} {_pct(timing['mesh_error'][q])}" for q in QUANTITIES),
        c_steps=", ".join(f"{dt:g}" for dt in COUPLED_STEPS),
        c_ref=COUPLED_REFERENCE_STEP,
        c_peak=coupled["peak"] * 1e3,
        c_all=coupled["rate_all"],
        c_coarse=coupled["rate_coarse"],
        c_fine=coupled["rate_fine"],
        s_val=seconds["validation"],
        s_conv=seconds["convergence"],
        s_total=seconds["total"],
        mesh_comment="", time_comment="", coupled_comment="",
    )  # fmt: skip
    path.write_text(text)


TEMPLATE = """\
# Validation and convergence

*Generated by `python docs/make_validation.py` (do not edit by hand; rerun it). Every number
below is measured by that script.*

## Method

**Reference.** A constant 1 kN load moves at speed v over the Hussein & Hunt (2006) double
beam of MODEL.md 7.1 (rail EI1 = 10 MN m², m1 = 100 kg/m on pads k1 = 40 MN/m²,
c1 = 6.3 kN s/m²; slab EI2 = 1430 MN m², m2 = 3500 kg/m on bearings k2 = 50 MN/m²,
c2 = 41.8 kN s/m²). The semi-analytic reference is the steady state of the *infinite* double
beam in the moving coordinate s = x − v t: the inverse Fourier transform of the wavenumber
transfer functions W1, W2, EI1 ξ² W1, EI2 ξ² W2 (MODEL.md 7.1), evaluated as an exact sum of
residues at the eight poles of the rational integrand (adaptive QUADPACK quadrature of the
wavenumber integral when poles nearly coincide; both are in `slabtrack.analytic`). Its
"max" is the largest value over s (`analytic.max_response`: a grid over the decay lengths of
the poles, then a bounded 1-D maximisation).

**FE.** `slabtrack.validation.choose_setup` builds a finite track, free ends, long enough for
a steady-state measurement: the load starts v ln(1000)/σ (at least 30 m) before the
measuring point, σ = (c1 + c2)/(2(m1 + m2)) being the slowest decay rate of the track, so that
the start-up transient has decayed to 1e-3; the track extends max(40 m, 0.35 s × v) beyond
the measuring point so that waves reflected at the far end arrive after the load has passed.
The measuring point is a node. The FE "max" is the largest value over **every time step** of
the response at that node (deflection positive downward, sagging moment positive; the
moment at a node is the mean of the Hermite curvatures of the two adjacent elements, times
−EI). At a steady state the largest value in time at a fixed point equals the largest value
over s of the moving-frame solution, so the two maxima are comparable. At v = 0 the FE run is
one step from the static equilibrium with the load at the node.

## Table 1 (the paper's section 4.1)

`slabtrack validate` with {element_length:g} m elements and dt = l/(20 v) (at most 1e-4 s).
Max rail deflection in mm/kN:

{table1}

The other three quantities (semi-analytic maxima per kN) and the FE errors of all four,
with the finite track used:

{table1_errors}

Largest |FE − semi-analytic| per quantity (issue bars in brackets), {within} the bars:

{worst}

![Figure 4: max rail deflection against speed](validation_figure4.png)

Coupled-model checks of the same run: a vehicle standing still carries its axle load
{sv_axle:.2f} kN per wheelset to {sv_err:.1e} %; on the paper's smooth track at 80 km/h
the FE maxima at mid-track differ from four superposed semi-analytic moving axle loads by
{sp_rail:+.3f} % (rail) and {sp_slab:+.3f} % (slab), largest rail-history difference
{sp_hist:.3f} % of the peak; a moving 10 Hz harmonic load at 50 m/s matches the
semi-analytic history to {hl_err:.4f} % of its peak.

## Convergence

![Convergence: error against element length and time step](convergence.png)

### Element length

The setup above with element lengths l = {lengths} m and a time step fixed at
dt = l_min/(40 v) = {mesh_dt:.3g} s (at v = 150 m/s), so that the time error is far below
the mesh error. Relative error of the FE maximum against the semi-analytic maximum:

{mesh_tables}

Observed rates (slope of log error against log l over all four lengths): at v = 0 rail
deflection {r0w:.2f}, slab deflection {r0s:.2f}, rail moment {r0m:.2f}, slab moment {r0n:.2f};
at v = 150 m/s {r1w:.2f}, {r1s:.2f}, {r1m:.2f}, {r1n:.2f}.

{mesh_comment}

### Time step

Moving load at v = {t_speed:g} m/s, l = {t_le:g} m, dt = l/(n v). Relative error of the FE
maximum against the run with dt = l/({t_ref_n} v) = {t_ref:.3g} s (the time error alone), and
of the rail deflection against the semi-analytic value (time and mesh error):

{time_table}

Observed rates (all five steps): {t_rates}. The remaining mesh error at l = {t_le:g} m (finest
dt against semi-analytic): {t_mesh}.

{time_comment}

Coupled vehicle–track model: the paper preset on a 40 m track, the Manchester vehicle at
80 km/h over a harmonic irregularity of amplitude 0.1 mm and wavelength 0.9 m, 0.03 s from
the static equilibrium, mid-track rail deflection history sampled every 2 ms; largest
difference from the run with dt = {c_ref:g} s (peak {c_peak:.4f} mm), for dt = {c_steps} s:

{coupled_table}

Observed rate: {c_all:.2f} over all four steps; {c_coarse:.2f} over the three coarsest,
{c_fine:.2f} over the three finest.

{coupled_comment}

## Regenerate

```bash
python docs/make_validation.py
```

It runs `slabtrack.validation.run_validation` (what `slabtrack validate --out DIR` runs) in
a temporary folder, the convergence runs on two processes, and writes this file,
`docs/convergence.png` and `docs/validation_figure4.png`. Last run: {s_total:.0f} s in all
({s_val:.0f} s validation, {s_conv:.0f} s convergence runs) on a 2-core machine.
"""


# ---- main ---------------------------------------------------------------------------------------
def main() -> int:
    """Run everything and write the outputs."""
    started = time.perf_counter()
    beam = validation.double_beam(slabtrack.load_config(preset="hussein-hunt-2006"))

    print("1/3 Table 1 validation (slabtrack.validation.run_validation) ...", flush=True)
    with tempfile.TemporaryDirectory() as tmp:
        ok = validation.run_validation(tmp, workers=WORKERS, echo=lambda s: print("  " + s))
        frame = pd.read_csv(Path(tmp) / "validation.csv")
        summary = json.loads((Path(tmp) / "validation.json").read_text())
        shutil.copyfile(Path(tmp) / "figure4.png", DOCS / "validation_figure4.png")
    t_val = time.perf_counter() - started

    print("2/3 mesh and time-step convergence runs ...", flush=True)
    dt_mesh = min(MESH_LENGTHS) / (MESH_STEPS_PER_FINEST_ELEMENT * max(MESH_SPEEDS))
    jobs = [("moving", ("time", TIME_REFERENCE_DIVISION),
             (TIME_SPEED, TIME_ELEMENT, TIME_ELEMENT / (TIME_REFERENCE_DIVISION * TIME_SPEED)))]
    jobs += [("coupled", COUPLED_REFERENCE_STEP, (COUPLED_REFERENCE_STEP,))]
    jobs += [("moving", (speed, le), (speed, le, dt_mesh if speed else 1e-4))
             for speed in MESH_SPEEDS for le in sorted(MESH_LENGTHS)]
    jobs += [("moving", ("time", n), (TIME_SPEED, TIME_ELEMENT, TIME_ELEMENT / (n * TIME_SPEED)))
             for n in TIME_DIVISIONS]
    jobs += [("coupled", dt, (dt,)) for dt in COUPLED_STEPS]  # fmt: skip
    t0 = time.perf_counter()
    results = run_jobs(jobs)
    t_conv = time.perf_counter() - t0

    print("3/3 analysis, figure and markdown ...", flush=True)
    mesh = mesh_study(results, beam)
    timing = time_study(results, beam)
    coupled = coupled_study(results)
    plot_convergence(mesh, timing, coupled, DOCS / "convergence.png")
    seconds = {"validation": t_val, "convergence": t_conv, "total": time.perf_counter() - started}
    write_markdown(DOCS / "validation.md", frame, summary, mesh, timing, coupled, seconds)
    for speed in MESH_SPEEDS:
        rates = ", ".join(f"{q} {r:.2f}" for q, r in mesh[speed]["rates"].items())
        print(f"  mesh rates at v = {speed:g} m/s: {rates}")
    print("  time-step rates (moving load): "
          + ", ".join(f"{q} {r:.2f}" for q, r in timing["rates"].items()))  # fmt: skip
    print(f"  time-step rate (coupled history): {coupled['rate_all']:.2f} "
          f"(coarse {coupled['rate_coarse']:.2f}, fine {coupled['rate_fine']:.2f})")
    print(f"Wrote {DOCS / 'validation.md'}, convergence.png, validation_figure4.png in "
          f"{seconds['total']:.0f} s (validation {'passed' if ok else 'FAILED'}).")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
