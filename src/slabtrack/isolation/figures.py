"""Figures of the isolation analysis: receptance, transmissibility, insertion loss."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import xarray as xr

_ISO_14837_RANGES = ((1.0, 80.0, "ground-borne vibration (ISO 14837-1: 1-80 Hz)"),
                     (16.0, 250.0, "ground-borne noise (ISO 14837-1: 16-250 Hz)"))  # fmt: skip
"""Frequency ranges shaded on the IL chart [Hz]: perception of ground-borne vibration
and of ground-borne noise, ISO 14837-1:2005, clauses 5.2 and 5.3."""


def plot_isolation(ds: xr.Dataset, out_dir: Path, *, force: bool = True) -> dict[str, Path]:
    """Receptance, transmissibility and IL bar chart figures (PNG) in ``out_dir``, each
    titled with the case (``ds.attrs["case"]``), written atomically (an existing file is
    replaced only with ``force``)."""
    from slabtrack.io.figures import TITLE_Y, _pyplot, _wrap, fixed_margins, plain_log_labels
    from slabtrack.io.outputs import atomic_write

    plt = _pyplot()

    def save(name: str, fig) -> Path:  # noqa: ANN001
        path = atomic_write(out_dir / name, lambda tmp: fig.savefig(tmp, dpi=110), force=force)
        plt.close(fig)
        return path

    case = _wrap(ds.attrs.get("case", ""), 110)
    f = ds.frequency.values
    paths = {}
    labels = {"slab": "floating slab", "reference": "reference"}
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
    fixed_margins(fig, case, left=0.9, hspace=0.1)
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
    ax1.set_title(f"rail receptance at x = {ds.attrs['sensor']:g} m", y=TITLE_Y)
    for ax in (ax1, ax2):
        ax.grid(alpha=0.3, which="both")
    plain_log_labels(ax1, ax2)
    fig.suptitle(case, fontsize="small")
    paths["receptance"] = save("receptance.png", fig)

    fig, ax = plt.subplots(figsize=(8, 4.5))
    fixed_margins(fig, case)
    for t in ds.track.values:
        ax.loglog(f, ds.transmissibility.sel(track=t), label=labels[t])
    f0, onset = ds.attrs["slab_frequency"], ds.attrs["isolation_onset"]
    if math.isfinite(f0):
        ax.axvline(f0, color="C3", ls="--", lw=1, label=f"f0 = {f0:.1f} Hz")
        ax.axvline(onset, color="C2", ls=":", lw=1.2, label=f"sqrt(2) f0 = {onset:.1f} Hz")
    ax.axhline(1.0, color="0.5", lw=0.8)
    ax.set_xlabel("frequency [Hz]")
    ax.set_ylabel("invert force / rail force [-]")
    ax.set_title("force transmissibility to the invert", y=TITLE_Y)
    ax.grid(alpha=0.3, which="both")
    plain_log_labels(ax)
    ax.legend(fontsize="small")
    fig.suptitle(case, fontsize="small")
    paths["transmissibility"] = save("transmissibility.png", fig)

    fig, ax = plt.subplots(figsize=(9, 4.8))
    fixed_margins(fig, case, left=0.7, bottom=0.8)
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
        f"20-100 Hz = {ds.attrs['insertion_loss_20_100']:.1f} dB)", y=TITLE_Y,
    )
    ax.grid(alpha=0.3, axis="y")
    ax.legend(fontsize="small")
    fig.suptitle(case, fontsize="small")
    paths["insertion_loss"] = save("insertion_loss.png", fig)
    return paths
