"""Labelled results, findings, figures and report of the isolation analysis."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from .bands import Bands, level_db, summed_level_difference
from .results import labelled

_ISO_14837_RANGES = ((1.0, 80.0, "ground-borne vibration (ISO 14837-1: 1-80 Hz)"),
                     (16.0, 250.0, "ground-borne noise (ISO 14837-1: 16-250 Hz)"))  # fmt: skip
"""Frequency ranges shaded on the IL chart [Hz]: perception of ground-borne vibration
and of ground-borne noise, ISO 14837-1:2005, clauses 5.2 and 5.3."""


def build_dataset(cfg, ref_cfg, roughness, s_r, bands: Bands, freq, preds, power,  # noqa: ANN001
                  runs, spread=None, realised=None) -> xr.Dataset:  # fmt: skip
    """``isolation.nc``: coordinates frequency, band, track; both models; units everywhere."""
    from ._version import __version__
    from .frequency import natural_frequencies, slab_frequency

    tracks = ("slab", "reference")
    stack = lambda name: np.stack([getattr(preds[t], name) for t in tracks])  # noqa: E731
    receptance, trans = stack("receptance"), stack("transmissibility")
    invert = stack("invert_force")
    level = np.stack([level_db(power[t]) for t in tracks])
    with np.errstate(invalid="ignore"):
        il = level[1] - level[0]
        il_f = 20 * np.log10(np.abs(invert[1]) / np.abs(invert[0]))
    from .bands import band_power

    contact = np.stack([level_db(band_power(freq, np.abs(preds[t].contact_force.sum(axis=1))
                                            ** 2 * s_r, bands)) for t in tracks])  # fmt: skip
    data = {
        "contact_force_level": labelled(("track", "band"), contact, "dB re 1 N",
                                    "1/3-octave level of the summed wheel-rail forces"),
        "receptance": labelled(("track", "frequency"), np.abs(receptance), "m/N",
                           "rail point receptance magnitude at the first sensor"),
        "receptance_phase": labelled(("track", "frequency"), np.angle(receptance), "rad",
                                 "rail point receptance phase (e^{i omega t}, down +)"),
        "receptance_infinite": labelled(
            ("track", "frequency"), np.abs(np.stack([infinite_receptance(c, freq)
                                                     for c in (cfg, ref_cfg)])), "m/N",
            "rail point receptance of the infinite track with the same (smeared) supports"),
        "transmissibility": labelled(("track", "frequency"), np.abs(trans), "1",
                                 "total invert force per unit rail force at the first sensor"),
        "transmissibility_phase": labelled(("track", "frequency"), np.angle(trans), "rad",
                                       "phase of the force transmissibility"),
        "invert_force_per_roughness": labelled(
            ("track", "frequency"), np.abs(invert), "N/m",
            "total invert force per unit roughness amplitude (moving-roughness model)"),
        "force_level": labelled(("track", "band"), level, "dB re 1 N",
                            "1/3-octave invert force level, frequency-domain model"),
        "insertion_loss": labelled(("band",), il, "dB",
                               "insertion loss L_ref - L_slab per band, frequency domain"),
        "insertion_loss_spectrum": labelled(("frequency",), il_f, "dB",
                                        "narrow-band insertion loss 20 log10|F_ref / F_slab|"),
        "roughness_psd": labelled(("frequency",), s_r, "m^2/Hz",
                              "rail roughness as the moving wheel sees it, S_r(k) / v"),
    }  # fmt: skip
    attrs: dict[str, Any] = {}
    if runs:
        lp = np.stack([level_db(runs[t].power) for t in tracks])
        with np.errstate(invalid="ignore"):
            il_p = lp[1] - lp[0]
        il_p = np.where(np.isfinite(il), il_p, np.nan)  # no roughness input there
        data["force_level_passby"] = labelled(("track", "band"), lp, "dB re 1 N",
                                          "1/3-octave invert force level, time-domain pass-by")
        data["insertion_loss_passby"] = labelled(("band",), il_p, "dB",
                                             "insertion loss per band, time-domain pass-by")
        attrs["insertion_loss_20_100_passby"] = summed_level_difference(
            bands, runs["reference"].power, runs["slab"].power, 20, 100)
        for t in tracks:
            attrs[f"passby_{t}_element_length"] = runs[t].element_length
            attrs[f"passby_{t}_time_step"] = runs[t].time_step
            attrs[f"passby_{t}_window"] = np.array(runs[t].window)
        attrs["passby_welch_resolution"] = float(runs["slab"].frequency[1])
        attrs["passby_welch_segments"] = runs["slab"].segments
        attrs["passby_contact_variation"] = max(r.contact_variation for r in runs.values())
        attrs["passby_contact_min"] = min(r.contact_min for r in runs.values())
        lr = np.stack([level_db(realised[t]) for t in tracks])
        with np.errstate(invalid="ignore"):
            data["insertion_loss_realised"] = labelled(
                ("band",), np.where(np.isfinite(il_p), lr[1] - lr[0], np.nan), "dB",
                "frequency-domain IL driven by the roughness the pass-by met (its Welch PSD)")
        attrs["insertion_loss_20_100_realised"] = summed_level_difference(
            bands, realised["reference"], realised["slab"], 20, 100)
        data["force_level_realised"] = labelled(
            ("track", "band"), lr, "dB re 1 N",
            "frequency-domain band level driven by the roughness the pass-by met")
        data["insertion_loss_position_spread"] = labelled(
            ("band",), spread, "dB", "largest change of the frequency-domain band IL when the "
            "train moves a quarter of the pass-by window along the finite track")
        attrs["passby_mesh_passing_frequency"] = cfg.vehicle.speed / runs["slab"].element_length
    f0 = slab_frequency(cfg) if cfg.track.type != "direct_fixation" else math.nan
    coords = {
        "frequency": labelled(("frequency",), freq, "Hz", "frequency"),
        "band": labelled(("band",), bands.nominal, "Hz", "1/3-octave band, nominal centre"),
        "band_centre": labelled(("band",), bands.centre, "Hz", "exact band centre (IEC 61260-1)"),
        "band_lower": labelled(("band",), bands.lower, "Hz", "band lower edge"),
        "band_upper": labelled(("band",), bands.upper, "Hz", "band upper edge"),
        "track": ("track", list(tracks)),
    }
    attrs.update({
        "title": "slabtrack vibration isolation: floating slab against a reference track",
        "slabtrack_version": __version__,
        "slab_frequency": f0,
        "slab_frequency_units": "Hz",
        "isolation_onset": math.sqrt(2) * f0,
        "isolation_onset_units": "Hz",
        "insertion_loss_20_100": summed_level_difference(bands, power["reference"], power["slab"],
                                                20, 100),
        "insertion_loss_20_100_units": "dB",
        "insertion_loss_20_100_definition": "10 log10 of the ratio of the reference to the "
        "slab invert force power summed over the 20-100 Hz bands",
        "reference_natural_frequencies": natural_frequencies(ref_cfg),
        "roughness": roughness.description,
        "rail_wave_speed_factor": (cfg.rail.bending_stiffness / cfg.rail.mass) ** 0.25,
        "wheel_positions": preds["slab"].wheel_x,
        "sensor": cfg.sensors[0],
        "speed": cfg.vehicle.speed,
        "config_toml": cfg.to_toml(),
        "reference_config_toml": ref_cfg.to_toml(),
        "sign_convention": "e^{i omega t}; displacements and forces positive downward",
    })  # fmt: skip
    return xr.Dataset(data, coords=coords, attrs=attrs)


def infinite_receptance(cfg, frequency: np.ndarray) -> np.ndarray:  # noqa: ANN001
    """Rail point receptance [m/N] of the infinite track of ``cfg`` (wavenumber integral
    for the double beam, 1 / (8 EI beta^3) for direct fixation); discrete supports are
    smeared to their per-metre values."""
    from . import analytic
    from .track.model import double_beam

    if cfg.track.type == "direct_fixation":
        return analytic.winkler_beam_receptance(cfg.rail.bending_stiffness, cfg.rail.mass,
                                                cfg.pads.stiffness, cfg.pads.damping,
                                                frequency)  # fmt: skip
    return analytic.double_beam_receptance(double_beam(cfg), frequency).rail


def _band_list(values: np.ndarray) -> str:
    return ", ".join(f"{v:g}" for v in values) if len(values) else "none"


def findings(ds: xr.Dataset) -> list[str]:
    """Sentences for the report: f0, onset, IL 20-100 Hz, where IL is negative and why."""
    f0, onset = ds.attrs["slab_frequency"], ds.attrs["isolation_onset"]
    il = ds.insertion_loss.values
    bands = ds.band.values
    finite = np.isfinite(il)
    out = []
    if math.isfinite(f0):
        out.append(
            f"Slab natural frequency f0 = {f0:.2f} Hz (rail and slab bouncing together on "
            f"the bearings, per-metre two-mass system); isolation onset sqrt(2) f0 = "
            f"{onset:.2f} Hz."
        )
    out.append(f"Insertion loss over 20-100 Hz: {ds.attrs['insertion_loss_20_100']:.1f} dB "
               "(frequency-domain model).")  # fmt: skip
    neg = finite & (il < 0)
    if np.any(neg):
        worst = int(np.nanargmin(np.where(finite, il, np.nan)))
        out.append(f"IL is negative (the slab track passes more force to the invert) in the "
                   f"bands {_band_list(bands[neg])} Hz, worst {il[worst]:.1f} dB at "
                   f"{bands[worst]:g} Hz.")  # fmt: skip
        low = neg & (bands <= onset * 10 ** 0.05) if math.isfinite(onset) else neg & False
        if np.any(low):
            out.append(
                f"Below the isolation onset ({_band_list(bands[low])} Hz) this is the slab "
                "itself: rail and slab bounce on the bearings as a resonator (f0), and the "
                "invert force per unit wheel force exceeds the reference's (two-mass "
                "transmissibility above 1)."
            )
        contact = ds.contact_force_level.values
        for k in np.flatnonzero(neg & ~low):
            rise = contact[0, k] - contact[1, k]
            out.append(
                f"At {bands[k]:g} Hz, above the onset, the wheel-rail force on the slab track "
                f"is {rise:.1f} dB higher than on the reference (the unsprung mass resonates on "
                "the softer slab track: wheel-track resonance), which outweighs the "
                f"{rise + il[k]:.1f} dB of isolation by the bearings there."
            )
    pos = bands[finite & (il > 0)]
    if len(pos):
        out.append(f"IL is positive in the bands {_band_list(pos)} Hz.")
    if not np.all(finite):
        out.append(f"No IL in the bands {_band_list(bands[~finite])} Hz: the roughness "
                   "spectrum gives no input there (outside its wavelength range at this speed).")
    if "insertion_loss_passby" in ds:
        ilp = ds.insertion_loss_passby.values
        both = finite & np.isfinite(ilp)
        if np.any(both):
            diff = np.abs(ilp - il)
            k = int(np.nanargmax(np.where(both, diff, np.nan)))
            out.append(
                f"Time-domain pass-by against frequency domain: bands {bands[both][0]:g}-"
                f"{bands[both][-1]:g} Hz compared, largest difference {diff[k]:.1f} dB at "
                f"{bands[k]:g} Hz; IL 20-100 Hz {ds.attrs['insertion_loss_20_100_passby']:.1f} "
                f"dB from the pass-by ({ds.attrs['insertion_loss_20_100_realised']:.1f} dB from "
                "the frequency model driven by the roughness the runs met: the energy sum is "
                "dominated by the loudest band of each track, so it depends on the one "
                "roughness realisation more than any band IL does)."
            )
        out += _differences(ds, diff, both)
        f_mesh = ds.attrs["passby_mesh_passing_frequency"]
        inside = np.flatnonzero((ds.band_lower.values <= f_mesh) & (ds.band_upper.values > f_mesh))
        if len(inside) and both[inside[0]]:
            k = inside[0]
            others = np.delete(diff, k)[np.delete(both, k)]
            out.append(
                f"The pass-by mesh passes the wheels at v / l = {f_mesh:.1f} Hz, inside the "
                f"{bands[k]:g} Hz band: there the two models differ by {diff[k]:.2f} dB, "
                f"against a median of {np.median(others):.2f} dB in the other bands"
                + (" -- the mesh-passing line does not matter." if diff[k] <= max(
                    1.0, 2 * np.median(others)) else
                   " -- the line may matter: refine isolation.passby_element_length.")
            )  # fmt: skip
        elif not len(inside):
            out.append(f"The pass-by mesh passes the wheels at v / l = {f_mesh:.1f} Hz, outside "
                       "the reported bands.")  # fmt: skip
        unresolved = bands[finite & ~np.isfinite(ilp)]
        if len(unresolved):
            out.append(
                f"The pass-by does not resolve the bands {_band_list(unresolved)} Hz (fewer than "
                f"3 Welch bins in the band even with one segment over the whole "
                f"{np.diff(ds.attrs['passby_slab_window'])[0]:.1f} s window: lengthen the "
                "track)."
            )
    return out


AGREEMENT_DB = 2.0
"""Band IL differences between the two models above this are explained in the report."""


def _differences(ds: xr.Dataset, diff: np.ndarray, both: np.ndarray) -> list[str]:
    """Why the pass-by and the frequency model differ where they differ by > 2 dB."""
    bands = ds.band.values
    widths = ds.band_upper.values - ds.band_lower.values
    bins = widths / ds.attrs["passby_welch_resolution"]
    segments = ds.attrs["passby_welch_segments"]
    spread = ds.insertion_loss_position_spread.values
    variation = ds.attrs["passby_contact_variation"]
    rail = ds.attrs["rail_wave_speed_factor"]
    out = []
    for k in np.flatnonzero(both & (diff > AGREEMENT_DB)):
        error = 10 * np.log10(np.e) / np.sqrt(max(bins[k], 1) * segments)
        doppler = ds.attrs["speed"] / (rail * np.sqrt(2 * np.pi * ds.band_centre.values[k]))
        realised = abs(ds.insertion_loss_passby.values[k] - ds.insertion_loss_realised.values[k])
        out.append(
            f"At {bands[k]:g} Hz the models differ by {diff[k]:.1f} dB. Estimate variance: "
            f"driven by the roughness this run actually met (one realisation, "
            f"{bins[k]:.0f} Welch bins x {segments} segments, nominal standard error "
            f"{error:.1f} dB per level) the frequency model's IL is "
            f"{ds.insertion_loss_realised.values[k]:.1f} dB, {realised:.1f} dB from the "
            "pass-by's; moving the stationary train of the "
            f"frequency model along the track changes its IL by up to {spread[k]:.1f} dB "
            "(finite track: waves reflected at the ends); the contact forces vary by "
            f"{100 * variation:.0f} % of their mean (nonlinear Hertz contact; "
            f"{'contact was lost' if ds.attrs['passby_contact_min'] <= 0 else 'never lost'}); "
            f"Doppler: v is {100 * doppler:.1f} % of the rail's bending wave speed there."
        )
    if not out and np.any(both):
        out.append(f"The two models agree within {AGREEMENT_DB:g} dB in every band compared; "
                   f"the contact forces vary by {100 * variation:.0f} % of their mean "
                   f"(smallest {ds.attrs['passby_contact_min'] / 1e3:.1f} kN: the contact "
                   "stays closed).")  # fmt: skip
    return out


def case_text(cfg, ref_cfg, roughness, source: str, reference: str) -> str:  # noqa: ANN001
    """Which case an isolation analysis is, in three lines (figures and report.md):
    source, train and slab track; the reference track; the roughness used."""
    from .plotting import irregularity_text, load_text, track_text

    used = irregularity_text(cfg.with_updates(roughness.updates))
    if roughness.updates:  # a smooth rail: isolation.roughness gave the spectrum
        used += f" (isolation.roughness = {cfg.isolation.roughness!r})"
    against = track_text(ref_cfg)  # "direct fixation: ..." names itself
    if not against.startswith(reference):
        against = f"{reference}: {against}"
    return (f"{source}: {load_text(cfg)} at {cfg.vehicle.speed * 3.6:.4g} km/h on "
            f"{cfg.track.length:g} m, {track_text(cfg)}\n"
            f"against {against}\nroughness: {used}")


def plot_isolation(ds: xr.Dataset, out_dir: Path) -> dict[str, Path]:
    """Receptance, transmissibility and IL bar chart figures (PNG), each titled with the
    case (``ds.attrs["case"]``)."""
    from .plotting import _pyplot, _wrap

    plt = _pyplot()
    case = _wrap(ds.attrs.get("case", ""), 110)
    f = ds.frequency.values
    paths = {}
    labels = {"slab": "floating slab", "reference": "reference"}
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8, 7), sharex=True, constrained_layout=True)
    for t in ds.track.values:
        ax1.loglog(f, ds.receptance.sel(track=t), label=f"FE, {labels[t]}")
        ax2.semilogx(f, np.degrees(ds.receptance_phase.sel(track=t)))
    for i, t in enumerate(ds.track.values):
        ax1.loglog(f, ds.receptance_infinite.sel(track=t), "--", lw=0.9, color=f"C{i}",
                   label=f"infinite track, {labels[t]}")  # fmt: skip
    ax1.set_ylabel("rail point receptance [m/N]")
    ax1.legend(fontsize="small")
    ax2.set_ylabel("phase [deg]")
    ax2.set_xlabel("frequency [Hz]")
    ax1.set_title(f"rail receptance at x = {ds.attrs['sensor']:g} m")
    for ax in (ax1, ax2):
        ax.grid(alpha=0.3, which="both")
    fig.suptitle(case, fontsize="small")
    paths["receptance"] = out_dir / "receptance.png"
    fig.savefig(paths["receptance"], dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(8, 4.5), constrained_layout=True)
    for t in ds.track.values:
        ax.loglog(f, ds.transmissibility.sel(track=t), label=labels[t])
    f0, onset = ds.attrs["slab_frequency"], ds.attrs["isolation_onset"]
    if math.isfinite(f0):
        ax.axvline(f0, color="C3", ls="--", lw=1, label=f"f0 = {f0:.1f} Hz")
        ax.axvline(onset, color="C2", ls=":", lw=1.2, label=f"sqrt(2) f0 = {onset:.1f} Hz")
    ax.axhline(1.0, color="0.5", lw=0.8)
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("invert force / rail force [-]")
    ax.set_title("force transmissibility to the invert")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize="small")
    fig.suptitle(case, fontsize="small")
    paths["transmissibility"] = out_dir / "transmissibility.png"
    fig.savefig(paths["transmissibility"], dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(9, 4.8), constrained_layout=True)
    bands = ds.band.values
    pos = np.arange(len(bands))
    width = 0.4 if "insertion_loss_passby" in ds else 0.8
    for lo, hi, label in _ISO_14837_RANGES:
        sel = np.flatnonzero((bands >= lo) & (bands <= hi))
        if len(sel):
            ax.axvspan(sel[0] - 0.5, sel[-1] + 0.5, color="C7" if lo < 10 else "C9",
                       alpha=0.12, label=label)  # fmt: skip
    ax.bar(pos - (width / 2 if width < 0.8 else 0), ds.insertion_loss, width,
           label="frequency domain")  # fmt: skip
    if "insertion_loss_passby" in ds:
        ax.bar(pos + width / 2, ds.insertion_loss_passby, width, label="time-domain pass-by")
    ax.axhline(0, color="k", lw=0.8)
    ax.set_xticks(pos, [f"{b:g}" for b in bands], rotation=60)
    ax.set_xlabel("1/3-octave band [Hz]")
    ax.set_ylabel("insertion loss [dB]")
    ax.set_title(
        f"insertion loss of the floating slab against the reference (f0 = {f0:.1f} Hz, IL "
        f"20-100 Hz = {ds.attrs['insertion_loss_20_100']:.1f} dB)"
    )
    ax.grid(alpha=0.3, axis="y")
    ax.legend(fontsize="small")
    fig.suptitle(case, fontsize="small")
    paths["insertion_loss"] = out_dir / "insertion_loss.png"
    fig.savefig(paths["insertion_loss"], dpi=110)
    plt.close(fig)
    return paths


def write_isolation_outputs(result, out_dir: Path, *, force: bool = False) -> dict[str, Path]:  # noqa: ANN001
    """isolation.nc, bands.csv, figures and report.md in ``out_dir``."""
    from .outputs import atomic_write

    out_dir.mkdir(parents=True, exist_ok=True)
    ds = result.dataset
    paths = {"netcdf": result.to_netcdf(out_dir / "isolation.nc", force=force)}
    table = result.band_table()
    paths["bands"] = atomic_write(out_dir / "bands.csv",
                                  lambda tmp: table.to_csv(tmp, index=False, float_format="%.3f"),
                                  force=force)  # fmt: skip
    paths.update(plot_isolation(ds, out_dir))
    text = report_text(result)
    paths["report"] = atomic_write(out_dir / "report.md", lambda tmp: tmp.write_text(text),
                                   force=force)  # fmt: skip
    return paths


def report_text(result) -> str:  # noqa: ANN001
    """report.md: the headline numbers, the findings and the band table."""
    ds = result.dataset
    lines = [
        "# Vibration isolation of the floating slab",
        "",
        *(["## Case", "", *[f"- {line}" for line in ds.attrs["case"].splitlines()], "",
           "## Results", ""] if "case" in ds.attrs else []),  # fmt: skip
        f"- slab natural frequency f0: {ds.attrs['slab_frequency']:.2f} Hz",
        f"- isolation onset sqrt(2) f0: {ds.attrs['isolation_onset']:.2f} Hz",
        f"- insertion loss 20-100 Hz: {ds.attrs['insertion_loss_20_100']:.1f} dB "
        "(frequency domain)",
    ]
    if "insertion_loss_20_100_passby" in ds.attrs:
        lines.append(f"- insertion loss 20-100 Hz: {ds.attrs['insertion_loss_20_100_passby']:.1f}"
                     " dB (time-domain pass-by)")  # fmt: skip
    lines += [
        f"- roughness: {ds.attrs['roughness']}",
        f"- speed {ds.attrs['speed'] * 3.6:.1f} km/h; wheelsets (frequency domain) at x = "
        + ", ".join(f"{x:.2f}" for x in np.atleast_1d(ds.attrs["wheel_positions"])) + " m",
        "",
        "## Findings",
        "",
        *[f"- {n}" for n in result.notes],
        "",
        "## Bands",
        "",
    ]
    table = result.band_table()
    cols = list(table.columns)
    lines.append("| " + " | ".join(cols) + " |")
    lines.append("|" + "---|" * len(cols))
    for _, row in table.iterrows():
        lines.append("| " + " | ".join(f"{row[c]:.3g}" if c == "band_Hz" else f"{row[c]:.1f}"
                                       for c in cols) + " |")  # fmt: skip
    return "\n".join(lines) + "\n"
