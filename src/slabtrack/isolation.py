r"""Vibration isolation: how much less force reaches the tunnel invert than with a reference.

``isolation(config, reference)`` answers it two ways, each checking the other:

Frequency domain (the standard moving-roughness model)
    The train stands on the finite FE track, centred on the first sensor; the rail
    receptances between the wheel positions, the transmissibilities from each wheel
    to the invert, the vehicle's wheel receptances and the linearised Hertz springs
    give the contact forces and the invert force per unit roughness
    (:mod:`slabtrack.frequency`).  With the rail roughness spectrum
    :math:`S_r(k)` [m²/(1/m)] seen at :math:`f = v k`,
    :math:`S_r(f) = S_r(k)/v` and :math:`S_{inv}(f) = |F_{inv}/\hat r|^2 S_r(f)`.
    Band levels :math:`L = 10\log_{10}(\int_{band} S_{inv}\,df / 1\,N^2)` in
    1/3-octave bands (IEC 61260-1, base 10), insertion loss
    :math:`IL = L_{ref} - L_{slab}` per band, and narrow band
    :math:`IL(f) = 20\log_{10}|F_{inv,ref}/F_{inv,slab}|`.
Time domain (pass-by)
    The same vehicle runs over both tracks on the same seeded roughness
    (nonlinear Hertz contact, :func:`slabtrack.simulate`); the Welch spectrum of
    the dynamic invert force while every axle is at least ``end_margin`` from the
    track ends gives the same band levels and IL.

The reference is a direct-fixation track (the same rail on the same pads on a
rigid invert) or any configuration file whose track sections
(``[track]``, ``[rail]``, ``[pads]``, ``[slab]``, ``[bearings]``) replace the
slab track's; vehicle, contact, roughness, solver and output settings are always
the slab configuration's, so both tracks see the same excitation.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .bands import Bands, band_power, level_db, third_octave_bands
from .config import ConfigError, SimulationConfig, load_config

TRACK_SECTIONS = ("track", "rail", "pads", "slab", "bearings")
"""Sections a reference configuration file contributes; the rest is the slab track's."""

MESH_PASSING_MARGIN = 1.12
"""The pass-by mesh puts v / l at least this factor above the highest band's upper edge."""

MIN_AUTO_PASSBY_ELEMENT = 0.125
"""The automatic pass-by mesh is refined no further than this [m] (cost); where v / l then
falls inside the reported bands, the report compares the two models in that band."""

ELEMENTS_PER_WAVELENGTH = 4
"""Warn below this many elements per free rail bending wavelength at the top frequency
(measured: 0.12 % receptance error at 5.4 per wavelength, 1.8 % at 2.7, 250 Hz)."""

STEPS_PER_TOP_PERIOD = 10
"""Pass-by time steps per period of the highest band's upper edge (Newmark period error
(w dt)^2 / 12 = 3 % there)."""

MIN_WELCH_BINS = 3
"""A pass-by band level needs at least this many Welch bins inside the band."""

class IsolationWarning(UserWarning):
    """An isolation analysis that runs, but whose numbers need care."""


# --------------------------------------------------------------------------------------
# configurations
# --------------------------------------------------------------------------------------
def reference_config(
    cfg: SimulationConfig, reference: str | Path | SimulationConfig | None = None
) -> SimulationConfig:
    """The reference track: direct fixation, or the track sections of another configuration.

    Parameters
    ----------
    cfg : SimulationConfig
        The floating slab configuration.
    reference : "direct_fixation", path, SimulationConfig or None
        None: ``cfg.isolation.reference``.  A path or configuration contributes
        its :data:`TRACK_SECTIONS`; everything else stays ``cfg``'s.
    """
    reference = cfg.isolation.reference if reference is None else reference
    if isinstance(reference, str) and reference == "direct_fixation":
        return cfg.with_updates({"track.type": "direct_fixation"})
    if not isinstance(reference, SimulationConfig):
        try:
            reference = load_config(reference)
        except ConfigError as exc:
            raise _as_reference(exc.problems) from None
    data = cfg.model_dump()
    ref = reference.model_dump()
    for section in TRACK_SECTIONS:
        data[section] = ref[section]
    from .config import validate

    try:
        return validate(data)
    except ConfigError as exc:
        raise _as_reference(exc.problems) from None


def _as_reference(problems: list) -> ConfigError:
    """The problems of the reference configuration, each key marked as the reference's."""
    return ConfigError([(f"reference {key}", value, msg) for key, value, msg in problems])


@dataclass(frozen=True, eq=False)
class Roughness:
    """The rail irregularity spectrum the isolation analysis uses.

    Attributes
    ----------
    psd : callable
        One-sided wavenumber spectrum S_r(k) [m^2/(1/m)], k = 1 / wavelength [1/m].
    wavenumber_min, wavenumber_max : float
        Where it is non-zero [1/m].
    description : str
        What it is, for the report.
    updates : dict
        Configuration keys that give the same irregularity to the pass-by runs.
    """

    psd: Callable[[np.ndarray], np.ndarray]
    wavenumber_min: float
    wavenumber_max: float
    description: str
    updates: dict = field(default_factory=dict)


LITERATURE_ROUGHNESS = {
    "irregularity.roughness": "cnossos_average",
    "irregularity.type": "german",
    "irregularity.level": "low",
    "irregularity.wavelength_max": 80.0,
}
"""What ``isolation.roughness = "literature"`` gives a smooth rail: the CNOSSOS-EU
average-network rail roughness (wavelengths up to 2.24 m) and, above it, the German
low-disturbance track geometry spectrum up to 80 m."""


def rail_roughness(cfg: SimulationConfig) -> Roughness:
    """The rail irregularity spectrum of ``cfg`` (geometry spectrum + rail roughness).

    A smooth rail without roughness gets ``isolation.roughness``: ``literature``
    (:data:`LITERATURE_ROUGHNESS`) or a named roughness spectrum; the description
    says so.
    """
    from .irregularity import RoughnessSpectrum
    from .profiles import irregularity_spectrum

    irr = cfg.irregularity
    if irr.type not in ("smooth", "fra", "german"):
        raise ConfigError([(
            "irregularity.type", irr.type,
            "the isolation analysis needs a spectrum: smooth (plus irregularity.roughness), "
            "fra or german",
        )])  # fmt: skip
    updates: dict = {}
    note = ""
    if irr.type == "smooth" and irr.roughness == "none":
        name = cfg.isolation.roughness
        if name == "literature":
            longest = RoughnessSpectrum.from_name("cnossos_average").wavelength_max
            updates = {**LITERATURE_ROUGHNESS, "irregularity.wavelength_min": longest}
        else:
            updates = {"irregularity.roughness": name}
        irr = cfg.with_updates(updates).irregularity
        note = f" (the configuration has a smooth rail: isolation.roughness = {name!r} is used)"
    spectrum = irregularity_spectrum(irr)
    return Roughness(
        psd=spectrum.psd,
        wavenumber_min=spectrum.wavenumber_min,
        wavenumber_max=spectrum.wavenumber_max,
        description=spectrum.description + note,
        updates=updates,
    )


def analysis_frequencies(cfg: SimulationConfig, bands: Bands) -> np.ndarray:
    """Narrow-band grid [Hz] over the bands: uniform steps, at least 16 points per band.

    The step (``isolation.frequency_step``, auto: min(0.1 Hz, v / (10 x axle spread)))
    resolves the interference pattern of the axles, whose period in frequency is
    v / (axle distance).
    """
    step = cfg.isolation.frequency_step
    if step == "auto":
        spread = cfg.vehicle.axle_spread
        step = 0.1 if spread == 0 else min(0.1, cfg.vehicle.speed / (10 * spread))
    out = []
    for lo, hi in zip(bands.lower, bands.upper, strict=True):
        n = max(16, math.ceil((hi - lo) / step))
        out.append(lo + (np.arange(n) + 0.5) * (hi - lo) / n)
    f = np.concatenate(out)
    return np.concatenate(([bands.lower[0]], f, [bands.upper[-1]]))


# --------------------------------------------------------------------------------------
# frequency domain
# --------------------------------------------------------------------------------------
def wheel_positions(cfg: SimulationConfig, centre: float | None = None) -> np.ndarray:
    """Wheelset positions of the train centred on ``centre`` (default the first sensor),
    kept on the track [m]."""
    from .vehicle import build_vehicle

    offsets = build_vehicle(cfg).wheel_offsets
    centre = cfg.sensors[0] if centre is None else centre
    centre = centre - 0.5 * (offsets.max() + offsets.min())
    x = centre + offsets
    shift = max(0.0, -x.min()) - max(0.0, x.max() - cfg.track.length)
    return x + shift


@dataclass(frozen=True, eq=False)
class FrequencyPrediction:
    """Moving-roughness prediction on one track.

    Attributes
    ----------
    frequency : ndarray (nf,)
        [Hz].
    receptance : ndarray (nf,)
        Rail point receptance at the first sensor [m/N].
    transmissibility : ndarray (nf,)
        Total invert force per unit rail force at the first sensor [-].
    contact_force : ndarray (nf, nw)
        Contact forces per unit roughness at the leading wheelset [N/m].
    invert_force : ndarray (nf,)
        Total invert force per unit roughness [N/m].
    wheel_x : ndarray (nw,)
        Wheelset positions used [m].
    """

    frequency: np.ndarray
    receptance: np.ndarray
    transmissibility: np.ndarray
    contact_force: np.ndarray
    invert_force: np.ndarray
    wheel_x: np.ndarray


def predict(
    cfg: SimulationConfig, frequency: np.ndarray, centre: float | None = None
) -> FrequencyPrediction:
    """Moving-roughness prediction of the contact and invert forces on the track of ``cfg``,
    the train centred on ``centre`` (default the first sensor)."""
    from . import frequency as fd
    from .contact import static_contact_stiffness
    from .vehicle import build_vehicle

    if cfg.vehicle.model == "moving_load":
        raise ConfigError([(
            "vehicle.model", "moving_load",
            "the isolation analysis needs wheelsets on the rail: manchester or wheelset",
        )])  # fmt: skip
    if cfg.vehicle.speed <= 0:
        raise ConfigError([(
            "vehicle.speed", cfg.vehicle.speed,
            "must be > 0: a roughness only excites a moving wheel",
        )])  # fmt: skip
    x_w = wheel_positions(cfg, centre)
    nw = len(x_w)
    points = np.append(x_w, cfg.sensors[0])
    resp = fd.track_response(cfg, frequency, points, points)
    k_h = static_contact_stiffness(cfg)
    h_v = fd.vehicle_receptance(build_vehicle(cfg), frequency)
    delays = (x_w.max() - x_w) / cfg.vehicle.speed
    forces = fd.roughness_forces(resp.rail[:, :nw, :nw], h_v, np.full(nw, k_h), delays, frequency)
    invert = np.sum(resp.invert_force[:, :nw] * forces, axis=1)
    return FrequencyPrediction(
        frequency=np.asarray(frequency), receptance=resp.rail[:, nw, nw],
        transmissibility=resp.invert_force[:, nw], contact_force=forces, invert_force=invert,
        wheel_x=x_w,
    )  # fmt: skip


def roughness_psd_at(roughness: Roughness, frequency: np.ndarray, speed: float) -> np.ndarray:
    """S_r(f) = S_r(k = f / v) / v [m^2/Hz]: the roughness as a moving wheel sees it."""
    return np.asarray(roughness.psd(frequency / speed), dtype=float) / speed


# --------------------------------------------------------------------------------------
# time domain
# --------------------------------------------------------------------------------------
def passby_config(cfg: SimulationConfig, roughness: Roughness) -> tuple[SimulationConfig, dict]:
    """The configuration of a pass-by run and what was changed for it.

    The element length is refined by an integer factor until the mesh-passing
    frequency v / l lies above the highest band (``MESH_PASSING_MARGIN`` x its upper
    edge), but not below ``MIN_AUTO_PASSBY_ELEMENT``; the time step is the largest that
    keeps 1/10 of an element per step, 20 steps per contact period and
    ``STEPS_PER_TOP_PERIOD`` per period of the highest band's upper edge (whatever
    ``solver.time_step`` is; ``isolation.passby_time_step`` sets it).  Every step is
    recorded.
    """
    from .checks import STEPS_PER_CONTACT_PERIOD, STEPS_PER_ELEMENT, contact_frequency

    iso = cfg.isolation
    v = cfg.vehicle.speed
    f_top = top_frequency(cfg)
    le = cfg.track.element_length
    if iso.passby_element_length == "auto":
        needed = v / (MESH_PASSING_MARGIN * f_top)
        factor = math.ceil(le / needed - 1e-9)
        cap = max(1, math.floor(le / MIN_AUTO_PASSBY_ELEMENT + 1e-9))
        le = le / max(1, min(factor, cap))
    else:
        le = iso.passby_element_length
    if iso.passby_time_step == "auto":
        dt = min(
            le / (STEPS_PER_ELEMENT * v),
            1.0 / (STEPS_PER_CONTACT_PERIOD * contact_frequency(cfg)),
            1.0 / (STEPS_PER_TOP_PERIOD * f_top),
        )
    else:
        dt = iso.passby_time_step
    updates = {
        "track.element_length": le,
        "solver.time_step": dt,
        "output.sample_interval": "auto",
        # wavelengths shorter than v / f_top excite nothing that is reported
        "irregularity.roughness_wavelength_min": v / (MESH_PASSING_MARGIN * f_top),
        **roughness.updates,
    }
    return cfg.with_updates(updates), updates


@dataclass(frozen=True, eq=False)
class PassBy:
    """Dynamic invert force spectrum of a pass-by on one track.

    Attributes
    ----------
    frequency, psd : ndarray
        Welch one-sided PSD of the dynamic invert force [Hz, N^2/Hz].
    power : ndarray
        Band powers [N^2] (NaN where the band is not resolved).
    window : tuple of float
        Start and end time of the analysed part of the run [s].
    segments : int
        Welch segments averaged (50 % overlap).
    contact_variation : float
        Largest standard deviation of a contact force over its mean in the window [-].
    contact_min : float
        Smallest contact force in the window [N] (0: the wheel left the rail).
    roughness_psd : ndarray
        Welch PSD of the roughness the leading wheelset met in the window [m^2/Hz]
        (same segments as ``psd``): the realisation the run was driven by.
    long : tuple
        (frequency, psd, roughness_psd, bands) of one Welch segment over the whole
        window, used for the bands too narrow for ``psd`` (``bands`` marks them).
    element_length, time_step : float
        Mesh and time step of the run [m, s].
    """

    frequency: np.ndarray
    psd: np.ndarray
    power: np.ndarray
    window: tuple[float, float]
    segments: int
    contact_variation: float
    contact_min: float
    roughness_psd: np.ndarray
    element_length: float
    time_step: float
    long: tuple = ()


def passby_window(cfg: SimulationConfig, wheel_x0: np.ndarray) -> tuple[float, float]:
    """Times [s] between which every axle is ``end_margin`` from both track ends."""
    margin, v = cfg.isolation.end_margin, cfg.vehicle.speed
    start = max(0.0, (margin - wheel_x0.min()) / v)
    end = min(cfg.duration, (cfg.track.length - margin - wheel_x0.max()) / v)
    return start, end


def run_passby(
    cfg: SimulationConfig, bands: Bands, progress: Callable[[int, int], None] | None = None
) -> PassBy:
    """Run ``cfg`` (a :func:`passby_config`) and take the spectrum of its invert force."""
    from scipy import signal

    from .simulate import simulate

    # the physics guards were checked on the slab configuration
    result = simulate(cfg, progress=progress, warn=False)
    if not result.success:
        raise RuntimeError(f"pass-by on the {cfg.track.type} track: {result.message}")
    ds = result.dataset
    t = ds.time.values
    x0 = ds.wheel_position.isel(time=0).values
    start, end = passby_window(cfg, x0)
    keep = (t >= start) & (t <= end)
    force = ds.foundation_force.values[keep]
    dt = float(t[1] - t[0])
    segment = cfg.isolation.welch_segment
    window_length = end - start
    if segment == "auto":
        segment = min(window_length, 2.0)
    from .profiles import irregularity_profile

    lead = ds.wheel_position.values[keep].max(axis=1)
    rough = irregularity_profile(cfg.irregularity)(lead)

    def welch(signal_: np.ndarray, seconds: float) -> tuple[np.ndarray, np.ndarray, int]:
        nperseg = max(8, min(len(force), round(seconds / dt)))
        f, psd = signal.welch(signal_, fs=1.0 / dt, window="hann", nperseg=nperseg,
                              detrend="constant")  # fmt: skip
        return f, psd, max(1, (len(force) - nperseg) // (nperseg // 2) + 1)

    widths = bands.upper - bands.lower
    f, psd, segments = welch(force, segment)
    f_long, psd_long, _ = welch(force, window_length)  # one segment: the finest resolution
    short_ok = widths >= MIN_WELCH_BINS * f[1]
    long_ok = widths >= MIN_WELCH_BINS * f_long[1]
    power = np.where(short_ok, band_power(f, psd, bands),
                     np.where(long_ok, band_power(f_long, psd_long, bands), np.nan))  # fmt: skip
    contact = ds.contact_force.values[keep]
    return PassBy(
        frequency=f, psd=psd, power=power, window=(start, end), segments=segments,
        contact_variation=float(np.max(contact.std(axis=0) / contact.mean(axis=0))),
        contact_min=float(contact.min()), roughness_psd=welch(rough, segment)[1],
        element_length=cfg.track.element_length, time_step=cfg.solver.time_step,
        long=(f_long, psd_long, welch(rough, window_length)[1], ~short_ok & long_ok),
    )  # fmt: skip


def position_spread(cfg, ref_cfg, freq, s_r, bands, power) -> np.ndarray:  # noqa: ANN001
    """Largest change of the band IL [dB] when the stationary train of the frequency-domain
    model moves from the first sensor to a quarter of the pass-by window either side: the
    finite track's share of a difference between the two models."""
    x0 = wheel_positions(cfg)
    start, end = cfg.isolation.end_margin, cfg.track.length - cfg.isolation.end_margin
    spread_len = x0.max() - x0.min()
    lo, hi = start + spread_len / 2, end - spread_len / 2
    il = level_db(power["reference"]) - level_db(power["slab"])
    out = np.zeros(len(bands))
    if hi <= lo:
        return out
    for centre in (lo + 0.25 * (hi - lo), lo + 0.75 * (hi - lo)):
        p = {name: band_power(freq, np.abs(predict(c, freq, centre).invert_force) ** 2 * s_r,
                              bands)
             for name, c in (("slab", cfg), ("reference", ref_cfg))}  # fmt: skip
        with np.errstate(invalid="ignore"):
            out = np.fmax(out, np.abs(level_db(p["reference"]) - level_db(p["slab"]) - il))
    return out


# --------------------------------------------------------------------------------------
# the analysis
# --------------------------------------------------------------------------------------
def isolation_problems(cfg: SimulationConfig) -> list[tuple[str, Any, str]]:
    """Settings the isolation analysis cannot use (key, value, what is allowed)."""
    iso = cfg.isolation
    p: list[tuple[str, Any, str]] = []
    for key in ("band_min", "band_max"):
        try:
            third_octave_bands(getattr(iso, key), getattr(iso, key))
        except ValueError as exc:
            p.append((f"isolation.{key}", getattr(iso, key), f"must be a nominal 1/3-octave "
                      f"centre frequency (1, 1.25, 1.6, 2, 2.5, 3.15, 4, 5, 6.3, 8, 10, ... Hz): "
                      f"{exc}"))  # fmt: skip
    if not p and iso.band_min > iso.band_max:
        p.append(("isolation.band_min", iso.band_min,
                  f"must not exceed isolation.band_max = {iso.band_max} Hz"))  # fmt: skip
    for key in ("frequency_step", "passby_element_length", "passby_time_step", "welch_segment"):
        value = getattr(iso, key)
        if value != "auto" and not value > 0:
            p.append((f"isolation.{key}", value, "must be > 0 or \"auto\""))
    if p:
        return p
    f_top = top_frequency(cfg)
    v = cfg.vehicle.speed
    if iso.passby and v > 0:
        dt = cfg.solver.time_step if iso.passby_time_step == "auto" else iso.passby_time_step
        if f_top > 0.5 / dt and iso.passby_time_step != "auto":
            p.append(("isolation.passby_time_step", dt,
                      f"cannot resolve the top band's upper edge {f_top:.1f} Hz (Nyquist "
                      f"{0.5 / dt:.1f} Hz): use <= {0.1 / f_top:.2g} s"))  # fmt: skip
    wave = rail_bending_wavelength(cfg, f_top)
    if cfg.track.element_length > wave / 2:
        p.append(("track.element_length", cfg.track.element_length,
                  f"cannot resolve the rail's bending waves at the top band's upper edge "
                  f"{f_top:.1f} Hz (wavelength {wave:.2f} m): use <= {wave / 4:.3g} m or a "
                  f"lower isolation.band_max"))  # fmt: skip
    return p


def top_frequency(cfg: SimulationConfig) -> float:
    """Upper edge [Hz] of the highest band of the analysis (``isolation.band_max``)."""
    band = cfg.isolation.band_max
    return float(third_octave_bands(band, band).upper[0])


def rail_bending_wavelength(cfg: SimulationConfig, frequency: float) -> float:
    """Free bending wavelength of the rail, 2 pi (EI / (m w^2))^(1/4) [m]."""
    omega = 2 * math.pi * frequency
    return 2 * math.pi * (cfg.rail.bending_stiffness / (cfg.rail.mass * omega**2)) ** 0.25


def isolation_warnings(cfg: SimulationConfig) -> list[str]:
    """Sentences for settings that run but limit the isolation analysis."""
    out = []
    iso = cfg.isolation
    f_top = top_frequency(cfg)
    wave = rail_bending_wavelength(cfg, f_top)
    if cfg.track.element_length > wave / ELEMENTS_PER_WAVELENGTH:
        out.append(
            f"track.element_length = {cfg.track.element_length:g} m is coarse for the rail's "
            f"bending waves at {f_top:.0f} Hz (wavelength {wave:.2f} m, fewer than "
            f"{ELEMENTS_PER_WAVELENGTH} elements per wavelength; at 2.7 per wavelength the "
            f"rail receptance is 1.8 % off): use <= {wave / ELEMENTS_PER_WAVELENGTH:.3g} m "
            "for the top bands"
        )
    if iso.passby and iso.passby_time_step != "auto":
        steps = 1.0 / (iso.passby_time_step * f_top)
        if steps < STEPS_PER_TOP_PERIOD:
            out.append(
                f"isolation.passby_time_step = {iso.passby_time_step:g} s gives {steps:.1f} "
                f"steps per period at the top band's upper edge {f_top:.0f} Hz (Newmark period "
                f"error {100 * (2 * math.pi / steps) ** 2 / 12:.0f} %): use <= "
                f"{1 / (STEPS_PER_TOP_PERIOD * f_top):.2g} s or \"auto\""
            )
    if iso.passby:
        x0 = wheel_positions(cfg)
        window = (cfg.track.length - 2 * iso.end_margin - (x0.max() - x0.min())) / (
            cfg.vehicle.speed
        )
        if window < 2.0:
            out.append(
                f"the pass-by window is only {max(window, 0):.2f} s (a {cfg.track.length:g} m "
                f"track, {iso.end_margin:g} m end margins): bands narrower than "
                f"{MIN_WELCH_BINS / max(window, 1e-9):.2g} Hz are not resolved; lengthen the "
                "track (e.g. track.length = 200) for the low bands"
            )
    return out


@dataclass
class IsolationResult:
    """Outcome of :func:`isolation`.

    Attributes
    ----------
    dataset : xarray.Dataset
        ``isolation.nc``: receptance, transmissibility, band levels, insertion
        loss from both models, with units and the configurations in the attributes.
    notes : list of str
        Findings for the report (where IL is negative and why, what was changed).
    """

    dataset: Any
    notes: list[str]

    @property
    def insertion_loss_20_100(self) -> float:
        """Insertion loss of the energy summed over the 20-100 Hz bands [dB]."""
        return float(self.dataset.attrs["insertion_loss_20_100"])

    def band_table(self):  # noqa: ANN201
        """One row per band: levels of both tracks and IL, both models (pandas.DataFrame)."""
        import pandas as pd

        ds = self.dataset
        data = {
            "band_Hz": ds.band.values,
            "force_level_slab_dB": ds.force_level.sel(track="slab").values,
            "force_level_reference_dB": ds.force_level.sel(track="reference").values,
            "insertion_loss_dB": ds.insertion_loss.values,
        }
        if "force_level_passby" in ds:
            data["passby_force_level_slab_dB"] = ds.force_level_passby.sel(track="slab").values
            data["passby_force_level_reference_dB"] = ds.force_level_passby.sel(
                track="reference"
            ).values
            data["passby_insertion_loss_dB"] = ds.insertion_loss_passby.values
        return pd.DataFrame(data)

    def to_netcdf(self, path: str | Path, *, force: bool = True) -> Path:
        """Save ``isolation.nc`` atomically."""
        from .outputs import atomic_write, write_netcdf

        return atomic_write(path, lambda tmp: write_netcdf(self.dataset, tmp), force=force)

    def write(self, out_dir: str | Path, *, force: bool = False) -> dict[str, Path]:
        """Write isolation.nc, bands.csv, the figures and report.md into ``out_dir``."""
        from .isolation_report import write_isolation_outputs

        return write_isolation_outputs(self, Path(out_dir), force=force)


def isolation(
    config: SimulationConfig | str | Path | None = None,
    reference: str | Path | SimulationConfig | None = None,
    *,
    passby: bool | None = None,
    progress: Callable[[str, int, int], None] | None = None,
    source: str | None = None,
    warn: bool = True,
) -> IsolationResult:
    """Insertion loss of the floating slab of ``config`` against ``reference``.

    Parameters
    ----------
    config : SimulationConfig, path or None
        The floating slab track and the train (None: the paper's base case).
    reference : "direct_fixation", path, SimulationConfig or None
        The reference track (None: ``config.isolation.reference``).
    passby : bool, optional
        Run the time-domain pass-by on both tracks (None: ``config.isolation.passby``).
    progress : callable, optional
        ``progress(stage, done, total)`` during the pass-by runs.
    source : str, optional
        Where ``config`` comes from, for the figures and the report (default: the
        file's name, or the preset it equals or is nearest to).
    warn : bool, optional
        Emit the configuration's :class:`IsolationWarning` s
        (:func:`isolation_warnings`); False for a caller that needs none.

    Returns
    -------
    IsolationResult
    """
    if source is None and isinstance(config, str | Path):
        source = f"file {Path(config).name}"
    if not isinstance(config, SimulationConfig):
        config = load_config(config)
    cfg = config
    problems = isolation_problems(cfg)
    if problems:
        raise ConfigError(problems)
    passby = cfg.isolation.passby if passby is None else passby
    cfg = cfg.with_updates({"isolation.passby": passby})
    ref_cfg = reference_config(cfg, reference)
    problems = isolation_problems(ref_cfg)
    if problems:
        raise _as_reference(problems)
    for message in isolation_warnings(cfg) if warn else ():
        warnings.warn(message, IsolationWarning, stacklevel=2)
    roughness = rail_roughness(cfg)
    bands = third_octave_bands(cfg.isolation.band_min, cfg.isolation.band_max)
    freq = analysis_frequencies(cfg, bands)
    v = cfg.vehicle.speed
    s_r = roughness_psd_at(roughness, freq, v)
    preds = {"slab": predict(cfg, freq), "reference": predict(ref_cfg, freq)}
    power = {k: band_power(freq, np.abs(p.invert_force) ** 2 * s_r, bands)
             for k, p in preds.items()}  # fmt: skip
    runs: dict[str, PassBy] = {}
    spread = None
    if passby:
        spread = position_spread(cfg, ref_cfg, freq, s_r, bands, power)
        for name, c in (("slab", cfg), ("reference", ref_cfg)):
            run_cfg, _ = passby_config(c, roughness)
            stage = (lambda d, t, n=name: progress(n, d, t)) if progress else None
            runs[name] = run_passby(run_cfg, bands, stage)
    realised = None
    if runs:  # the frequency model driven by the roughness each run actually met
        def driven(name: str, f_run: np.ndarray, rough_psd: np.ndarray) -> np.ndarray:
            g2 = np.abs(preds[name].invert_force) ** 2
            return band_power(freq, g2 * np.interp(freq, f_run, rough_psd), bands)

        realised = {}
        for name, run in runs.items():
            f_long, _, rough_long, use_long = run.long
            realised[name] = np.where(use_long, driven(name, f_long, rough_long),
                                      driven(name, run.frequency, run.roughness_psd))  # fmt: skip
    from .isolation_report import build_dataset, case_text, findings
    from .plotting import config_source

    ds = build_dataset(cfg, ref_cfg, roughness, s_r, bands, freq, preds, power, runs, spread,
                       realised)  # fmt: skip
    ds.attrs["config_source"] = source or config_source(cfg)
    ds.attrs["reference_source"] = reference_source(cfg, reference)
    ds.attrs["case"] = case_text(cfg, ref_cfg, roughness, ds.attrs["config_source"],
                                 ds.attrs["reference_source"])  # fmt: skip
    return IsolationResult(dataset=ds, notes=findings(ds))


def reference_source(
    cfg: SimulationConfig, reference: str | Path | SimulationConfig | None
) -> str:
    """The reference track in a few words: ``direct fixation``, ``file stiff.toml`` or
    ``the given configuration`` (None: ``cfg.isolation.reference``)."""
    reference = cfg.isolation.reference if reference is None else reference
    if isinstance(reference, SimulationConfig):
        return "the given configuration"
    if reference == "direct_fixation":
        return "direct fixation"
    return f"file {Path(reference).name}"


def band_metric(label: float) -> str:
    """Name of the study metric of the band IL with nominal centre ``label`` [Hz]."""
    return f"insertion_loss_{label:g}Hz"


def isolation_metrics(cfg: SimulationConfig) -> dict[str, float]:
    """Study metrics of the frequency-domain isolation analysis of ``cfg``.

    ``slab_frequency`` f0 [Hz], ``insertion_loss_20_100`` [dB] and the band IL
    ``insertion_loss_<band>Hz`` [dB] for the bands of ``[isolation]``; empty when the
    configuration has no floating slab, no wheels, no speed or a deterministic
    irregularity (no spectrum to drive the model).  NaN marks a band without roughness
    input.
    """
    if (cfg.track.type != "floating_slab" or cfg.vehicle.model == "moving_load"
            or cfg.vehicle.speed <= 0
            or cfg.irregularity.type not in ("smooth", "fra", "german")):  # fmt: skip
        return {}
    ds = isolation(cfg, passby=False, warn=False).dataset
    out = {"slab_frequency": float(ds.attrs["slab_frequency"]),
           "insertion_loss_20_100": float(ds.attrs["insertion_loss_20_100"])}  # fmt: skip
    for label, value in zip(ds.band.values, ds.insertion_loss.values, strict=True):
        out[band_metric(float(label))] = float(value)
    return out
