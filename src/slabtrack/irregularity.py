"""Rail surface irregularity profiles r(x): spectra, seeded synthesis, isolated defects.

Every profile is a function of the track coordinate x [m] returning the rail surface
irregularity r(x) [m], **positive downward** (a dip is r > 0), as it enters the Hertz
compression delta = Z_w - w_rail - r (theory §1, §4 and §5).

Contents
--------
Spectra (one-sided, S(Omega) in m^2/(rad/m), Omega in rad/m)
    `fra_psd`, `german_psd`.
Random profiles
    `RandomProfile` (phases drawn once, evaluated for any x), `random_profile`,
    `synthesize`, and `psd_estimate` (Welch estimate, for checks).
Deterministic profiles
    `smooth`, `harmonic`, `cosine_defect`, `dipped_joint`.
Measured profiles
    `read_profile_csv`, `tabulated`, `TabulatedProfile`.
Short-wave rail roughness (one-third-octave wavelength band levels, dB re 1 um)
    `RoughnessSpectrum` (`from_name` for `ROUGHNESS_SPECTRA`, `from_csv` for measured
    EN 15610-style band levels), with `psd` S_r(k) in m^2/(1/m), k in cycles/m, and
    `omega_psd` S(Omega) in the convention above.
Sums
    `combined_profile` / `SumProfile` (e.g. geometry + roughness).
Dispatch
    `make_profile(kind, **params)` for the kinds in `PROFILE_KINDS`.

References
----------
The geometry spectra and the synthesis are those of theory §5.2. Both spectra are
tabulated in this form, with these constants, e.g. in W. Zhai, *Vehicle-Track Coupled
Dynamics: Theory and Applications*, Springer (2020), chapter on track irregularities.
"""

from __future__ import annotations

import math
import operator
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from functools import partial
from os import PathLike
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import bands as _bands

FloatArray = NDArray[np.float64]
Profile = Callable[[ArrayLike], FloatArray]
"""A rail irregularity profile: x [m] -> r(x) [m], same shape, positive downward."""

FRA_K = 0.25
"""FRA spectrum safety factor k [-] (theory §5.2)."""
FRA_OMEGA_C = 0.8245
"""FRA spectrum cut-off wavenumber Omega_c [rad/m]."""
FRA_AV: Mapping[int, float] = MappingProxyType(
    {1: 1.2107e-4, 2: 1.0181e-4, 3: 0.6816e-4, 4: 0.5376e-4, 5: 0.2095e-4, 6: 0.0339e-4}
)
"""FRA roughness coefficient A_v [m^2 rad/m] per track class (cm^2 rad/m x 1e-4)."""

GERMAN_OMEGA_C = 0.8246
"""German spectrum cut-off wavenumber Omega_c [rad/m]."""
GERMAN_OMEGA_R = 0.0206
"""German spectrum lower corner wavenumber Omega_r [rad/m]."""
GERMAN_AV: Mapping[str, float] = MappingProxyType({"low": 4.032e-7, "high": 10.80e-7})
"""German roughness coefficient A_v [m^2 rad/m] per disturbance level."""

_CHUNK_ELEMENTS = 1 << 20
"""Largest (points x waves) block evaluated at once by `RandomProfile` (8 MB of float64)."""


# ---------------------------------------------------------------------------
# validation helpers
# ---------------------------------------------------------------------------
def _finite(name: str, value: Any) -> float:
    try:
        out = float(value)
    except (TypeError, ValueError) as err:
        raise ValueError(f"{name} must be a real number; got {value!r}") from err
    if not math.isfinite(out):
        raise ValueError(f"{name} must be finite; got {value!r}")
    return out


def _positive(name: str, value: Any) -> float:
    out = _finite(name, value)
    if out <= 0.0:
        raise ValueError(f"{name} must be > 0; got {value!r}")
    return out


def _non_negative(name: str, value: Any) -> float:
    out = _finite(name, value)
    if out < 0.0:
        raise ValueError(f"{name} must be >= 0; got {value!r}")
    return out


def _integer(name: str, value: Any, minimum: int) -> int:
    if isinstance(value, bool):
        raise ValueError(f"{name} must be an integer >= {minimum}; got {value!r}")
    try:
        out = operator.index(value)
    except TypeError as err:
        raise ValueError(f"{name} must be an integer >= {minimum}; got {value!r}") from err
    if out < minimum:
        raise ValueError(f"{name} must be an integer >= {minimum}; got {value!r}")
    return out


def _wavenumbers(omega: ArrayLike, allow_zero: bool) -> FloatArray:
    om = np.asarray(omega, dtype=float)
    bad = ~np.isfinite(om) | (om < 0.0 if allow_zero else om <= 0.0)
    if np.any(bad):
        need = ">= 0" if allow_zero else "> 0"
        raise ValueError(
            f"wavenumbers Omega must be finite and {need} rad/m; got {om[bad].ravel()[:3]}"
        )
    return om


# ---------------------------------------------------------------------------
# spectra
# ---------------------------------------------------------------------------
def fra_psd(omega: ArrayLike, track_class: int) -> FloatArray:
    r"""US FRA vertical profile spectrum, one-sided.

    .. math:: S(\Omega) = \frac{k A_v \Omega_c^2}{\Omega^2 (\Omega^2 + \Omega_c^2)}

    with k = 0.25, Omega_c = 0.8245 rad/m and A_v = 1.2107, 1.0181, 0.6816, 0.5376,
    0.2095, 0.0339 cm^2 rad/m for classes 1..6 (`FRA_AV`, in m^2 rad/m). Class 1 is
    the roughest track, class 6 the smoothest.

    Parameters
    ----------
    omega : array_like
        Spatial angular wavenumbers Omega = 2 pi / wavelength [rad/m], > 0 (S is
        singular at Omega = 0).
    track_class : int
        FRA track class, one of 1, 2, 3, 4, 5, 6.

    Returns
    -------
    ndarray
        S(Omega) [m^2/(rad/m)], the shape of `omega`.

    Raises
    ------
    ValueError
        If `track_class` is not one of 1..6, or an Omega is not finite and > 0.

    References
    ----------
    theory §5.2; the same form and constants are tabulated e.g. in Zhai (2020).
    """
    if isinstance(track_class, bool) or not isinstance(track_class, int | np.integer):
        cls = None
    else:
        cls = int(track_class)
    if cls not in FRA_AV:
        allowed = ", ".join(str(c) for c in FRA_AV)
        raise ValueError(
            f"track_class must be one of the FRA classes {allowed}; got {track_class!r}"
        )
    om2 = _wavenumbers(omega, allow_zero=False) ** 2
    wc2 = FRA_OMEGA_C**2
    return FRA_K * FRA_AV[cls] * wc2 / (om2 * (om2 + wc2))


def german_psd(omega: ArrayLike, level: str) -> FloatArray:
    r"""German high-speed track vertical profile spectrum, one-sided.

    .. math:: S(\Omega) = \frac{A_v \Omega_c^2}{(\Omega^2 + \Omega_r^2)(\Omega^2 + \Omega_c^2)}

    with Omega_c = 0.8246 rad/m, Omega_r = 0.0206 rad/m and A_v = 4.032e-7 (low
    disturbance) or 10.80e-7 m^2 rad/m (high disturbance), `GERMAN_AV`.

    Parameters
    ----------
    omega : array_like
        Spatial angular wavenumbers [rad/m], >= 0.
    level : {"low", "high"}
        Disturbance level.

    Returns
    -------
    ndarray
        S(Omega) [m^2/(rad/m)], the shape of `omega`.

    Raises
    ------
    ValueError
        If `level` is not "low" or "high", or an Omega is not finite and >= 0.

    References
    ----------
    theory §5.2; the same form and constants are tabulated e.g. in Zhai (2020).
    """
    if not isinstance(level, str) or level not in GERMAN_AV:
        allowed = ", ".join(repr(k) for k in GERMAN_AV)
        raise ValueError(f"level must be one of {allowed}; got {level!r}")
    om2 = _wavenumbers(omega, allow_zero=True) ** 2
    return (
        GERMAN_AV[level]
        * GERMAN_OMEGA_C**2
        / ((om2 + GERMAN_OMEGA_R**2) * (om2 + GERMAN_OMEGA_C**2))
    )


# ---------------------------------------------------------------------------
# random profiles
# ---------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class RandomProfile:
    r"""One realisation of a random profile: a finite sum of cosines.

    .. math:: r(x) = \sum_{k=1}^{N} A_k \cos(\Omega_k x + \phi_k),
              \qquad A_k = \sqrt{2 S(\Omega_k)\, \Delta\Omega}

    The phases are fixed at construction, so the profile is the same realisation
    whatever x it is evaluated at. Build it with `RandomProfile.from_psd` or
    `random_profile`.

    Attributes
    ----------
    wavenumbers : ndarray
        Omega_k [rad/m], shape (N,).
    amplitudes : ndarray
        A_k [m], shape (N,).
    phases : ndarray
        phi_k [rad], shape (N,).
    wavenumber_step : float
        Delta Omega [rad/m], the width of each wavenumber bin.
    """

    wavenumbers: FloatArray
    amplitudes: FloatArray
    phases: FloatArray
    wavenumber_step: float

    def __post_init__(self) -> None:
        arrays = []
        for name in ("wavenumbers", "amplitudes", "phases"):
            a = np.array(getattr(self, name), dtype=float)  # private copy
            if a.ndim != 1 or a.size == 0 or not np.all(np.isfinite(a)):
                raise ValueError(f"{name} must be a non-empty 1-D array of finite numbers")
            a.setflags(write=False)
            object.__setattr__(self, name, a)
            arrays.append(a)
        if len({a.size for a in arrays}) != 1:
            raise ValueError("wavenumbers, amplitudes and phases must have the same length")

    @classmethod
    def from_psd(
        cls,
        psd: Callable[[FloatArray], ArrayLike],
        wavelength_min: float,
        wavelength_max: float,
        n_waves: int,
        seed: int,
    ) -> RandomProfile:
        """Draw a realisation of the one-sided spectrum `psd` over a wavelength band.

        The band [2 pi / wavelength_max, 2 pi / wavelength_min] is cut into `n_waves`
        equal bins of width Delta Omega; Omega_k is the midpoint of bin k and phi_k is
        uniform on [0, 2 pi), drawn by ``numpy.random.default_rng(seed)``.

        Parameters
        ----------
        psd : callable
            S(Omega) [m^2/(rad/m)] for an array of Omega [rad/m], e.g.
            ``functools.partial(fra_psd, track_class=4)``.
        wavelength_min, wavelength_max : float
            Shortest and longest wavelength of the band [m], 0 < min < max.
        n_waves : int
            Number of cosines N >= 1.
        seed : int
            Seed (>= 0) of the phase generator; the same seed gives the same profile,
            bit for bit.

        Returns
        -------
        RandomProfile
        """
        lam_min = _positive("wavelength_min", wavelength_min)
        lam_max = _positive("wavelength_max", wavelength_max)
        if lam_max <= lam_min:
            raise ValueError(
                f"wavelength_max ({wavelength_max!r} m) must exceed wavelength_min "
                f"({wavelength_min!r} m)"
            )
        n = _integer("n_waves", n_waves, 1)
        seed_ = _integer("seed", seed, 0)
        om_lo, om_hi = 2.0 * np.pi / lam_max, 2.0 * np.pi / lam_min
        d_om = (om_hi - om_lo) / n
        omega = om_lo + (np.arange(n) + 0.5) * d_om
        s = np.broadcast_to(np.asarray(psd(omega), dtype=float), omega.shape)
        if not np.all(np.isfinite(s)) or np.any(s < 0.0):
            raise ValueError("psd must return finite, non-negative values over the band")
        phases = np.random.default_rng(seed_).uniform(0.0, 2.0 * np.pi, n)
        return cls(omega, np.sqrt(2.0 * s * d_om), phases, float(d_om))

    @property
    def variance(self) -> float:
        """Mean square of the realisation [m^2]: sum A_k^2 / 2 = sum S(Omega_k) dOmega."""
        return float(0.5 * np.sum(self.amplitudes**2))

    def __call__(self, x: ArrayLike) -> FloatArray:
        """Evaluate r(x) [m] at positions `x` [m]; returns an array shaped like `x`.

        The sum is evaluated in blocks of at most `_CHUNK_ELEMENTS` (points x waves)
        values, each point's cosines summed in the same order whatever block it is in.
        """
        xa = np.asarray(x, dtype=float)
        flat = xa.ravel()
        out = np.empty(flat.shape)
        rows = max(1, _CHUNK_ELEMENTS // self.wavenumbers.size)
        for start in range(0, flat.size, rows):
            block = np.multiply.outer(flat[start : start + rows], self.wavenumbers)
            block += self.phases
            np.cos(block, out=block)
            block *= self.amplitudes
            out[start : start + rows] = block.sum(axis=1)
        return out.reshape(xa.shape)


def random_profile(
    psd: Callable[[FloatArray], ArrayLike],
    wavelength_min: float,
    wavelength_max: float,
    n_waves: int,
    seed: int,
) -> RandomProfile:
    """A seeded realisation of spectrum `psd`; see `RandomProfile.from_psd`."""
    return RandomProfile.from_psd(psd, wavelength_min, wavelength_max, n_waves, seed)


def synthesize(
    psd: Callable[[FloatArray], ArrayLike],
    x: ArrayLike,
    wavelength_min: float,
    wavelength_max: float,
    n_waves: int,
    seed: int,
) -> FloatArray:
    r"""Synthesise a random profile from a one-sided spectrum (harmonic superposition).

    .. math:: r(x) = \sum_{k=1}^{N} \sqrt{2 S(\Omega_k) \Delta\Omega}
              \cos(\Omega_k x + \phi_k)

    Omega_k are the midpoints of `n_waves` equal bins over
    [2 pi / wavelength_max, 2 pi / wavelength_min]; phi_k are uniform on [0, 2 pi) from
    ``numpy.random.default_rng(seed)``. The mean square of the realisation is
    sum S(Omega_k) dOmega, the midpoint rule for the integral of S over the band.
    The profile repeats with a period of at least 2 pi / dOmega; make it longer than the
    track (more waves) when that matters.

    Parameters
    ----------
    psd : callable
        S(Omega) [m^2/(rad/m)], Omega [rad/m] an array.
    x : array_like
        Positions along the track [m].
    wavelength_min, wavelength_max : float
        Wavelength band [m], 0 < min < max (e.g. 1 and 80 m).
    n_waves : int
        Number of cosines.
    seed : int
        Seed (>= 0); the same seed gives an identical profile, bit for bit.

    Returns
    -------
    ndarray
        r(x) [m], positive downward, shaped like `x`. Evaluated in blocks, so a long x
        with many waves never needs a len(x) x n_waves array.
    """
    return random_profile(psd, wavelength_min, wavelength_max, n_waves, seed)(x)


def psd_estimate(
    x: ArrayLike, r: ArrayLike, nperseg: int | None = None, window: str = "hann"
) -> tuple[FloatArray, FloatArray]:
    """Welch estimate of the one-sided spectrum S(Omega) of a uniformly sampled profile.

    ``scipy.signal.welch`` gives the one-sided density P(f) in m^2/(cycle/m) at
    f [cycle/m]; the returned S(Omega) = P(f) / (2 pi) at Omega = 2 pi f, so that both
    integrate to the variance.

    Parameters
    ----------
    x : array_like
        Uniformly spaced positions [m], 1-D, increasing.
    r : array_like
        Profile values [m] at `x`.
    nperseg : int, optional
        Samples per Welch segment (scipy's default when None).
    window : str, optional
        Window name passed to ``scipy.signal.welch``.

    Returns
    -------
    omega : ndarray
        Wavenumbers [rad/m], from 0 to the Nyquist wavenumber pi / dx.
    s : ndarray
        Estimated S(Omega) [m^2/(rad/m)].
    """
    xa = np.asarray(x, dtype=float)
    ra = np.asarray(r, dtype=float)
    if xa.ndim != 1 or xa.shape != ra.shape or xa.size < 2:
        raise ValueError("x and r must be 1-D arrays of the same length >= 2")
    steps = np.diff(xa)
    dx = (xa[-1] - xa[0]) / (xa.size - 1)
    if dx <= 0.0 or not np.allclose(steps, dx, rtol=1e-6, atol=0.0):
        raise ValueError("psd_estimate needs uniformly spaced, increasing x")
    from scipy import signal  # here: scipy.signal costs about a second to import

    f, p = signal.welch(ra, fs=1.0 / dx, window=window, nperseg=nperseg, detrend="constant")
    return 2.0 * np.pi * f, p / (2.0 * np.pi)


# ---------------------------------------------------------------------------
# deterministic profiles
# ---------------------------------------------------------------------------
def smooth(x: ArrayLike) -> FloatArray:
    """A perfectly smooth rail: r(x) = 0 [m], shaped like `x`."""
    return np.zeros(np.shape(x))


def harmonic(x: ArrayLike, amplitude: float, wavelength: float, phase: float = 0.0) -> FloatArray:
    r"""A harmonic (sinusoidal) irregularity.

    .. math:: r(x) = a \cos(2 \pi x / \lambda + \varphi)

    `amplitude` a is half the peak-to-peak value: r swings between -a and +a (a dip of
    a at x = 0 for phase 0, since r is positive downward). Use phase = -pi/2 for a
    profile r = a sin(2 pi x / lambda) that starts level at x = 0.

    Parameters
    ----------
    x : array_like
        Positions [m].
    amplitude : float
        Half peak-to-peak amplitude a [m].
    wavelength : float
        Wavelength lambda [m], > 0.
    phase : float, optional
        Phase phi [rad] at x = 0.

    Returns
    -------
    ndarray
        r(x) [m], shaped like `x`.
    """
    a = _finite("amplitude", amplitude)
    lam = _positive("wavelength", wavelength)
    phi = _finite("phase", phase)
    return a * np.cos(2.0 * np.pi * np.asarray(x, dtype=float) / lam + phi)


def cosine_defect(x: ArrayLike, depth: float, length: float, position: float) -> FloatArray:
    r"""An isolated one-cosine (versine) defect starting at `position`.

    .. math:: r(x) = \frac{d}{2}\left(1 - \cos\frac{2\pi (x - x_0)}{L}\right),
              \quad x_0 \le x \le x_0 + L, \qquad r = 0 \text{ elsewhere}

    r and dr/dx are continuous everywhere (zero at both ends); r reaches `depth` at the
    centre x_0 + L/2.

    Parameters
    ----------
    x : array_like
        Positions [m].
    depth : float
        Depth d [m] at the centre: > 0 is a dip, < 0 a bump (r is positive downward).
    length : float
        Length L [m] of the defect, > 0.
    position : float
        Start x_0 [m] of the defect (not its centre).

    Returns
    -------
    ndarray
        r(x) [m], shaped like `x`.
    """
    d = _finite("depth", depth)
    ell = _positive("length", length)
    x0 = _finite("position", position)
    s = (np.asarray(x, dtype=float) - x0) / ell
    inside = (s >= 0.0) & (s <= 1.0)
    return np.where(inside, 0.5 * d * (1.0 - np.cos(2.0 * np.pi * s)), 0.0)


def dipped_joint(x: ArrayLike, position: float, angle_total: float, length: float) -> FloatArray:
    r"""A dipped rail joint: a symmetric V-shaped dip centred at `position`.

    .. math:: r(x) = \alpha \left(\frac{L}{2} - |x - x_j|\right),
              \quad |x - x_j| \le L/2, \qquad r = 0 \text{ elsewhere}

    Each side is a straight ramp of slope alpha = angle_total / 2 over L/2, so the two
    ramps meet at the joint with a total change of slope 2 alpha = `angle_total`, and the
    dip depth at the joint is angle_total * L / 4. The slope is discontinuous at the joint
    and at both ends, as in the classic joint models that give P1 and P2 forces.

    Parameters
    ----------
    x : array_like
        Positions [m].
    position : float
        Joint position x_j [m] (centre of the dip).
    angle_total : float
        Total dip angle 2 alpha [rad] (> 0 a dip; < 0 gives a peaked joint).
    length : float
        Total length L [m] of the dipped zone, > 0.

    Returns
    -------
    ndarray
        r(x) [m], shaped like `x`.

    Notes
    -----
    The total joint angle 2 alpha as the defect parameter comes from Jenkins, H. H.,
    Stephenson, J. E., Clayton, G. A., Morland, G. W. and Lyon, D. (1974), "The effect of
    track and vehicle parameters on wheel/rail vertical dynamic forces", Railway
    Engineering Journal 3(1), 2-16; see also Mandal, N. K., Dhanasekar, M. and Sun, Y. Q.
    (2016), "Impact forces at dipped rail joints", Proc. IMechE Part F 230(1),
    doi:10.1177/0954409714537816. Total angles of the order of 10-20 mrad are often
    quoted for dipped joints, but that range could not be checked against those sources
    here, so no default value is given: take the angle and length from measurements.
    """
    xj = _finite("position", position)
    angle = _finite("angle_total", angle_total)
    half = 0.5 * _positive("length", length)
    s = np.abs(np.asarray(x, dtype=float) - xj)
    return np.where(s <= half, 0.5 * angle * (half - s), 0.0)


# ---------------------------------------------------------------------------
# measured profiles
# ---------------------------------------------------------------------------
def _read_text(path: Path, name: str) -> str:
    """The text of a data file (UTF-8, BOM allowed); ValueError naming ``name`` if not."""
    if not path.exists():
        raise ValueError(f"{name}: file does not exist")
    try:
        return path.read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as err:
        raise ValueError(f"{name}: file cannot be read ({err})") from err


def _parse_number(text: str) -> float | None:
    try:
        return float(text)
    except ValueError:
        return None


def read_profile_csv(path: str | PathLike[str]) -> tuple[FloatArray, FloatArray]:
    """Read a measured profile: two columns, x [m] and r [m] (positive downward).

    Columns are separated by a comma (or, in a line without commas, by whitespace).
    Blank lines and lines starting with ``#`` are skipped; the first remaining line may
    be a header (a line in which no field is a number).

    Parameters
    ----------
    path : str or path-like
        The CSV file.

    Returns
    -------
    x, r : ndarray
        Positions [m] (strictly increasing) and irregularity [m], 1-D, same length >= 2.

    Raises
    ------
    ValueError
        Naming the file and the problem, when the file is missing or unreadable, a line
        does not have two columns, a value is not a finite number, there are fewer than
        2 points, or x is not strictly increasing.
    """
    p = Path(path)
    name = f"irregularity profile {str(p)!r}"
    text = _read_text(p, name)

    values: list[tuple[float, float]] = []
    line_numbers: list[int] = []
    first = True
    for lineno, line in enumerate(text.splitlines(), start=1):
        stripped = line.strip()
        if not stripped or stripped.startswith("#"):
            continue
        fields = [f.strip() for f in stripped.split(",")] if "," in stripped else stripped.split()
        numbers = [_parse_number(f) for f in fields]
        if first and all(v is None for v in numbers):
            first = False  # header line
            continue
        first = False
        if len(fields) != 2:
            raise ValueError(
                f"{name}: line {lineno} has {len(fields)} field(s), expected 2 "
                f"(x [m], r [m]): {stripped!r}"
            )
        if any(v is None for v in numbers):
            raise ValueError(f"{name}: line {lineno} has a non-numeric value: {stripped!r}")
        xv, rv = float(fields[0]), float(fields[1])
        if not (math.isfinite(xv) and math.isfinite(rv)):
            raise ValueError(f"{name}: line {lineno} has a non-finite value: {stripped!r}")
        values.append((xv, rv))
        line_numbers.append(lineno)

    if len(values) < 2:
        raise ValueError(f"{name}: needs at least 2 data points (x, r); found {len(values)}")
    data = np.array(values)
    x, r = data[:, 0].copy(), data[:, 1].copy()
    bad = np.flatnonzero(np.diff(x) <= 0.0)
    if bad.size:
        i = int(bad[0])
        raise ValueError(
            f"{name}: x must be strictly increasing, but line {line_numbers[i + 1]} has "
            f"x = {float(x[i + 1])!r} after x = {float(x[i])!r} on line {line_numbers[i]}"
        )
    return x, r


def _check_table(x_data: ArrayLike, r_data: ArrayLike) -> tuple[FloatArray, FloatArray]:
    xd = np.array(x_data, dtype=float)
    rd = np.array(r_data, dtype=float)
    if xd.ndim != 1 or xd.shape != rd.shape or xd.size < 2:
        raise ValueError("x_data and r_data must be 1-D arrays of the same length >= 2")
    if not (np.all(np.isfinite(xd)) and np.all(np.isfinite(rd))):
        raise ValueError("x_data and r_data must be finite")
    if np.any(np.diff(xd) <= 0.0):
        raise ValueError("x_data must be strictly increasing")
    return xd, rd


def _interpolate(x: ArrayLike, xd: FloatArray, rd: FloatArray) -> FloatArray:
    xa = np.asarray(x, dtype=float)
    if xa.size:
        lo, hi = float(np.min(xa)), float(np.max(xa))
        if not (math.isfinite(lo) and math.isfinite(hi)):
            raise ValueError("x must be finite to evaluate a tabulated profile")
        if lo < xd[0] or hi > xd[-1]:
            raise ValueError(
                f"x from {lo!r} to {hi!r} m goes outside the tabulated range "
                f"[{float(xd[0])!r}, {float(xd[-1])!r}] m of the irregularity profile"
            )
    return np.interp(xa, xd, rd)


def tabulated(x: ArrayLike, x_data: ArrayLike, r_data: ArrayLike) -> FloatArray:
    """Evaluate a tabulated profile by linear interpolation.

    Parameters
    ----------
    x : array_like
        Positions [m], within [x_data[0], x_data[-1]].
    x_data : array_like
        Tabulated positions [m], 1-D, strictly increasing, at least 2.
    r_data : array_like
        Tabulated irregularity [m] at `x_data`.

    Returns
    -------
    ndarray
        r(x) [m], shaped like `x`.

    Raises
    ------
    ValueError
        If the table is malformed, or any x is outside the tabulated range (the error
        names the range); the profile is never extrapolated.
    """
    xd, rd = _check_table(x_data, r_data)
    return _interpolate(x, xd, rd)


@dataclass(frozen=True, eq=False)
class TabulatedProfile:
    """A tabulated profile, checked once and evaluated by linear interpolation.

    Attributes
    ----------
    x_data, r_data : ndarray
        Tabulated positions [m] (strictly increasing) and irregularity [m].
    source : str
        Where the table came from (e.g. the CSV path), for messages and records.
    """

    x_data: FloatArray
    r_data: FloatArray
    source: str = ""

    def __post_init__(self) -> None:
        xd, rd = _check_table(self.x_data, self.r_data)
        xd.setflags(write=False)
        rd.setflags(write=False)
        object.__setattr__(self, "x_data", xd)
        object.__setattr__(self, "r_data", rd)

    @classmethod
    def from_csv(cls, path: str | PathLike[str]) -> TabulatedProfile:
        """Read `path` with `read_profile_csv`."""
        x, r = read_profile_csv(path)
        return cls(x, r, str(path))

    def __call__(self, x: ArrayLike) -> FloatArray:
        """r(x) [m] by linear interpolation; ValueError outside the tabulated range."""
        try:
            return _interpolate(x, self.x_data, self.r_data)
        except ValueError as err:
            if self.source:
                raise ValueError(f"{err} ({self.source})") from err
            raise


# ---------------------------------------------------------------------------
# short-wave rail roughness (one-third-octave wavelength band levels)
# ---------------------------------------------------------------------------
ROUGHNESS_REFERENCE = 1e-6
"""Reference roughness amplitude [m] of the band levels L_r [dB re 1 um] (EN 15610)."""

CNOSSOS_WAVELENGTH_CM: tuple[float, ...] = (
    200, 160, 125, 100, 80, 63, 50, 40, 31.5, 25, 20, 16, 12.5, 10, 8, 6.3, 5, 4, 3.15,
    2.5, 2, 1.6, 1.25, 1, 0.8, 0.63, 0.5, 0.4, 0.315, 0.25, 0.2, 0.16, 0.125, 0.1, 0.08,
)  # fmt: skip
"""Nominal wavelengths [cm] of the CNOSSOS-EU rail roughness table, 2000 mm .. 0.8 mm."""

ISO3095_LEVELS_DB: tuple[float, ...] = (
    17.1, 17.1, 17.1, 17.1, 17.1, 17.1, 17.1, 17.1, 15.0, 13.0, 11.0, 9.0, 7.0, 4.9, 2.9,
    0.9, -1.1, -3.2, -5.0, -5.6, -6.2, -6.8, -7.4, -8.0, -8.6, -9.2, -9.8, -10.4, -11.0,
    -11.6, -12.2, -12.8, -13.4, -14.0, -14.0,
)  # fmt: skip
"""Rail roughness L_r [dB re 1 um] at `CNOSSOS_WAVELENGTH_CM`: CNOSSOS-EU column
"EN ISO 3095:2013 (well maintained and very smooth)" (see `roughness_spectrum_sources`)."""

CNOSSOS_AVERAGE_LEVELS_DB: tuple[float, ...] = (
    35.0, 31.0, 28.0, 25.0, 23.0, 20.0, 17.0, 13.5, 10.5, 9.0, 6.5, 5.5, 5.0, 3.5, 2.0,
    0.1, -0.2, -0.3, -0.8, -3.0, -5.0, -7.0, -8.0, -9.0, -10.0, -12.0, -13.0, -14.0,
    -15.0, -16.0, -17.0, -18.0, -19.0, -19.0, -19.0,
)  # fmt: skip
"""Rail roughness L_r [dB re 1 um] at `CNOSSOS_WAVELENGTH_CM`: CNOSSOS-EU column
"Average network (normally maintained smooth)" (see `roughness_spectrum_sources`)."""

_CNOSSOS_TABLE = (
    "Commission Directive (EU) 2015/996 of 19 May 2015 establishing common noise "
    "assessment methods according to Directive 2002/49/EC (CNOSSOS-EU), Annex, "
    "Appendix G 'Database for railway source', Table G-1 'Coefficients L_r,TR,i and "
    "L_r,VEH,i for rail and wheel roughness'"
)
_NOISEMODELLING = (
    "values for 2000 mm .. 0.8 mm as transcribed in the NoiseModelling project "
    "(Universite-Gustave-Eiffel/NoiseModelling, file noisemodelling-emission/src/main/"
    "resources/org/noise_planet/noisemodelling/emission/railway/RailwayCnossosEU_2020.json, "
    "commit 3862615365ac9ca8f5752a89d1a4c7308e397f49, Track/RailRoughness entries 3 and 4)"
)
_ROUGHNESS_TABLES: Mapping[str, tuple[tuple[float, ...], tuple[float, ...], str]] = (
    MappingProxyType(
        {
            "iso3095": (
                CNOSSOS_WAVELENGTH_CM,
                ISO3095_LEVELS_DB,
                f"{_CNOSSOS_TABLE}, column 'EN ISO 3095:2013 (Well maintained and very "
                f"smooth)'; {_NOISEMODELLING}",
            ),
            "cnossos_average": (
                CNOSSOS_WAVELENGTH_CM,
                CNOSSOS_AVERAGE_LEVELS_DB,
                f"{_CNOSSOS_TABLE}, column 'Average network (Normally maintained "
                f"smooth)'; {_NOISEMODELLING}",
            ),
        }
    )
)

ROUGHNESS_SPECTRA: tuple[str, ...] = tuple(_ROUGHNESS_TABLES)
"""Names accepted by `RoughnessSpectrum.from_name`.

``"iso3095"``
    EN ISO 3095:2013 rail roughness (the reference-track limit for type tests), as
    tabulated by CNOSSOS-EU, 2 m .. 0.8 mm (outer band edges 2.24 m .. 0.71 mm).
``"cnossos_average"``
    CNOSSOS-EU "average network (normally maintained smooth)" rail, 2 m .. 0.8 mm.

Sources and caveats
-------------------
Both columns are those of Commission Directive (EU) 2015/996 (CNOSSOS-EU), Annex,
Appendix G, Table G-1, "Coefficients L_r,TR,i ... for rail ... roughness", in dB re 1 um
at nominal one-third-octave wavelengths. The numbers here are the 35-band version
(2000 mm .. 0.8 mm) transcribed in the NoiseModelling project (file and commit in
`RoughnessSpectrum.source`). The text of the 2015 Directive as published on
legislation.gov.uk (eudr/2015/996, Appendix G) starts at 1000 mm and lists, for
1000 .. 400 mm, 17.1 dB in the EN ISO 3095:2013 column (the same as here) but 11.0 dB in
the average-network column, where the 35-band version has 25.0, 23.0, 20.0, 17.0,
13.5 dB: the long-wavelength average-network values therefore come from a later revision
of the table (believed to be the one of Commission Delegated Directive (EU) 2021/1226,
not checked against the Official Journal here); below 400 mm the two versions could not
be compared. EN ISO 3095:2013 itself could not be consulted here, so the wavelength
range over which the standard defines its limit is not checked; the flat 17.1 dB from
400 mm to 2000 mm reads as a continuation rather than a measured trend, so treat
"iso3095" as a smooth-rail reference, not a realistic long-wave roughness. (ISO/TS
14837-34, on roughness for ground-borne vibration, may hold longer-wave data; it could
not be consulted either.)

Longer wavelengths (the 8-20 Hz bands at 80 km/h need 1-3 m): neither table goes beyond
the 2000 mm band. Use the track-geometry spectra for those, either as a separate profile
summed with `combined_profile` (e.g. `german_psd` synthesised over 2.24 .. 80 m plus the
roughness over 0.03 .. 2.24 m: the band edges make the two ranges meet without overlap)
or as band levels appended with `RoughnessSpectrum.extended` and
`RoughnessSpectrum.from_omega_psd`. For orientation, the German low-disturbance
spectrum gives 32-33 dB re 1 um in the 2 m band, close to the 35.0 dB of
"cnossos_average" there (test_roughness.py checks the computed value).
"""


def _roughness_bands(
    wavelength_cm: ArrayLike, level_db: ArrayLike
) -> tuple[FloatArray, FloatArray, _bands.Bands]:
    lam = np.array(wavelength_cm, dtype=float)
    lev = np.array(level_db, dtype=float)
    if lam.ndim != 1 or lam.shape != lev.shape:
        raise ValueError("wavelength_cm and level_db must be 1-D arrays of the same length")
    if lam.size < 2:
        raise ValueError(f"a roughness spectrum needs at least 2 bands; got {lam.size}")
    if not np.all(np.isfinite(lev)):
        raise ValueError(f"roughness levels must be finite; got {lev[~np.isfinite(lev)][:3]}")
    index = np.array([_bands.wavelength_band_index(v) for v in lam])
    order = np.argsort(index, kind="stable")
    index, lev = index[order], lev[order]
    dup = np.flatnonzero(np.diff(index) == 0)
    if dup.size:
        label = _bands.wavelength_label_cm(int(index[dup[0]]))
        raise ValueError(f"wavelength {label:g} cm is given more than once")
    gap = np.flatnonzero(np.diff(index) != 1)
    if gap.size:
        i = int(gap[0])
        missing = [_bands.wavelength_label_cm(n) for n in range(index[i] + 1, index[i + 1])]
        raise ValueError(
            "the roughness bands must be contiguous; missing "
            f"{', '.join(f'{m:g}' for m in missing)} cm between "
            f"{_bands.wavelength_label_cm(int(index[i])):g} and "
            f"{_bands.wavelength_label_cm(int(index[i + 1])):g} cm"
        )
    b = _bands.wavelength_bands(
        _bands.wavelength_label_cm(int(index[-1])), _bands.wavelength_label_cm(int(index[0]))
    )
    return b.nominal_wavelength_cm.copy(), lev, b


@dataclass(frozen=True, eq=False)
class RoughnessSpectrum:
    r"""Rail roughness given as one-third-octave wavelength band levels.

    Each band has a level :math:`L_r = 10 \log_{10}(r_{rms}^2 / r_0^2)` [dB re
    r_0 = 1 um] (EN 15610 presentation), the band's mean square roughness being
    :math:`r_{rms}^2 = r_0^2\, 10^{L_r/10}`. The bands are the base-10 one-third-octave
    bands in wavenumber k = 1 / wavelength [1/m] (`slabtrack.bands.wavelength_bands`).

    The one-sided wavenumber spectrum is **piecewise constant per band**:

    .. math:: S_r(k) = \frac{r_{rms,j}^2}{k_{u,j} - k_{l,j}}, \qquad k_{l,j} \le k < k_{u,j}

    so the integral of S_r over each band is exactly that band's r_rms^2, adjacent bands
    meeting at common edges, and S_r = 0 outside the outermost band edges. (A smooth
    interpolation renormalised per band would still jump at the edges and change nothing
    in band terms; the step spectrum is the one whose band levels are exactly the data.)

    Attributes
    ----------
    wavelength_cm : ndarray
        Nominal wavelengths [cm] of the bands, from the longest to the shortest.
    level_db : ndarray
        L_r [dB re 1 um] per band, in the same order.
    source : str
        Where the levels come from (a citation or a file name).
    bands : slabtrack.bands.Bands
        The wavenumber bands [1/m] (increasing k, the same order as `wavelength_cm`).

    Notes
    -----
    The bands must be contiguous (a missing band would silently be a hole of zero
    roughness). Build with `from_name`, `from_csv`, `from_omega_psd` or directly from
    labels and levels (any order; they are sorted).
    """

    wavelength_cm: FloatArray
    level_db: FloatArray
    source: str = ""
    bands: _bands.Bands = field(init=False, repr=False)

    def __post_init__(self) -> None:
        lam, lev, b = _roughness_bands(self.wavelength_cm, self.level_db)
        lam.setflags(write=False)
        lev.setflags(write=False)
        object.__setattr__(self, "wavelength_cm", lam)
        object.__setattr__(self, "level_db", lev)
        object.__setattr__(self, "bands", b)

    # -- constructors -------------------------------------------------------
    @classmethod
    def from_name(cls, name: str) -> RoughnessSpectrum:
        """A literature spectrum, one of `ROUGHNESS_SPECTRA` (sources in its docstring).

        Raises
        ------
        ValueError
            For an unknown name, listing the known ones.
        """
        if not isinstance(name, str) or name not in _ROUGHNESS_TABLES:
            raise ValueError(
                f"unknown roughness spectrum {name!r}; known: {', '.join(ROUGHNESS_SPECTRA)}"
            )
        lam, lev, source = _ROUGHNESS_TABLES[name]
        return cls(np.array(lam), np.array(lev), f"{name}: {source}")

    @classmethod
    def from_csv(cls, path: str | PathLike[str]) -> RoughnessSpectrum:
        """Read measured roughness band levels (EN 15610 style) from a CSV file.

        The first line that is not blank or a ``#`` comment is the header, naming the
        wavelength unit: ``wavelength_cm,level_db`` or ``wavelength_m,level_db`` (case and
        surrounding spaces ignored). Each further line holds a nominal one-third-octave
        wavelength and its level L_r [dB re 1 um], separated by a comma (or, in a line
        without commas, by whitespace). Rows may be in any order.

        Parameters
        ----------
        path : str or path-like
            The CSV file.

        Returns
        -------
        RoughnessSpectrum
            With `source` the path.

        Raises
        ------
        ValueError
            Naming the file, the line and what is allowed, if the file is missing or
            unreadable, the header is not one of the two above, a line does not have 2
            fields, a value is not a number, a wavelength is not a nominal label (or not
            > 0), a level is not finite, a wavelength appears twice, there are fewer than
            2 bands, or the bands are not contiguous.
        """
        p = Path(path)
        name = f"roughness spectrum {str(p)!r}"
        text = _read_text(p, name)
        headers = {("wavelength_cm", "level_db"): 1.0, ("wavelength_m", "level_db"): 100.0}
        allowed_headers = " or ".join(repr(",".join(h)) for h in headers)
        to_cm: float | None = None
        seen: dict[int, int] = {}
        lam: list[float] = []
        lev: list[float] = []
        for lineno, line in enumerate(text.splitlines(), start=1):
            stripped = line.strip()
            if not stripped or stripped.startswith("#"):
                continue
            fields = (
                [f.strip() for f in stripped.split(",")] if "," in stripped else stripped.split()
            )
            if to_cm is None:
                key = tuple(f.lower() for f in fields)
                if key not in headers:
                    raise ValueError(
                        f"{name}: line {lineno} must be the header {allowed_headers}; "
                        f"got {stripped!r}"
                    )
                to_cm = headers[key]  # type: ignore[index]
                unit = "cm" if to_cm == 1.0 else "m"
                continue
            if len(fields) != 2:
                raise ValueError(
                    f"{name}: line {lineno} has {len(fields)} field(s), expected 2 "
                    f"(wavelength [{unit}], level [dB re 1 um]): {stripped!r}"
                )
            w, v = _parse_number(fields[0]), _parse_number(fields[1])
            if w is None or v is None:
                raise ValueError(f"{name}: line {lineno} has a non-numeric value: {stripped!r}")
            if not math.isfinite(v):
                raise ValueError(
                    f"{name}: line {lineno}: the level must be a finite number of dB; "
                    f"got {fields[1]!r}"
                )
            try:
                n = _bands.wavelength_band_index(w * to_cm)
            except ValueError:
                raise ValueError(
                    f"{name}: line {lineno}: wavelength {fields[0]} {unit} is not a nominal "
                    f"one-third-octave wavelength (allowed: 1, 1.25, 1.6, 2, 2.5, 3.15, 4, "
                    f"5, 6.3, 8 times a power of ten, in {unit})"
                ) from None
            if n in seen:
                raise ValueError(
                    f"{name}: line {lineno}: wavelength {fields[0]} {unit} was already "
                    f"given on line {seen[n]}; each band may appear once"
                )
            seen[n] = lineno
            lam.append(_bands.wavelength_label_cm(n))
            lev.append(v)
        if to_cm is None:
            raise ValueError(f"{name}: no header line ({allowed_headers}) and no data")
        if len(lam) < 2:
            raise ValueError(f"{name}: needs at least 2 bands; found {len(lam)}")
        try:
            return cls(np.array(lam), np.array(lev), str(p))
        except ValueError as err:
            raise ValueError(f"{name}: {err}") from err

    @classmethod
    def from_omega_psd(
        cls,
        psd: Callable[[FloatArray], ArrayLike],
        shortest_cm: float,
        longest_cm: float,
        source: str = "",
    ) -> RoughnessSpectrum:
        """Band levels of a one-sided spectrum S(Omega) [m^2/(rad/m)], e.g. `german_psd`.

        L_r of band j = 10 log10(int S dOmega / (1 um)^2) over 2 pi [k_l, k_u], the
        integral by adaptive quadrature (``scipy.integrate.quad``, relative tolerance
        1e-10).

        Parameters
        ----------
        psd : callable
            S(Omega) [m^2/(rad/m)] for an array of Omega [rad/m].
        shortest_cm, longest_cm : float
            Nominal wavelengths [cm] of the shortest and longest band.
        source : str, optional
            Description for `source`.

        Returns
        -------
        RoughnessSpectrum
        """
        from scipy import integrate  # here: importing it costs a run 0.3 s of start-up

        b = _bands.wavelength_bands(shortest_cm, longest_cm)

        def s(om: float) -> float:
            return float(np.asarray(psd(np.array([om])), dtype=float).ravel()[0])

        power = np.array(
            [
                integrate.quad(s, 2.0 * np.pi * lo, 2.0 * np.pi * hi, epsrel=1e-10)[0]
                for lo, hi in zip(b.lower, b.upper, strict=True)
            ]
        )
        if not np.all(np.isfinite(power)) or np.any(power <= 0.0):
            raise ValueError("psd must be finite and positive over the bands")
        return cls(b.nominal_wavelength_cm, _bands.level_db(power, ROUGHNESS_REFERENCE), source)

    def extended(self, other: RoughnessSpectrum) -> RoughnessSpectrum:
        """This spectrum with the bands of `other` that it lacks appended.

        Where both give a band, this spectrum's level is kept. The result must be
        contiguous (ValueError otherwise), so `other` has to reach this spectrum's edge.
        """
        lam = list(self.wavelength_cm)
        lev = list(self.level_db)
        own = set(self.bands.index.tolist())
        for n, v in zip(other.bands.index.tolist(), other.level_db, strict=True):
            if n not in own:
                lam.append(_bands.wavelength_label_cm(n))
                lev.append(float(v))
        return RoughnessSpectrum(
            np.array(lam), np.array(lev), f"{self.source}; extended by {other.source}"
        )

    # -- properties ---------------------------------------------------------
    @property
    def mean_square(self) -> FloatArray:
        """Band mean squares r_rms^2 [m^2] = (1 um)^2 10^(L_r/10), one per band."""
        return ROUGHNESS_REFERENCE**2 * 10.0 ** (self.level_db / 10.0)

    @property
    def variance(self) -> float:
        """Total mean square roughness over all bands [m^2] (the integral of S_r)."""
        return float(np.sum(self.mean_square))

    @property
    def wavelength_min(self) -> float:
        """Shortest wavelength [m]: 1 / the upper wavenumber edge of the shortest band."""
        return float(1.0 / self.bands.upper[-1])

    @property
    def wavelength_max(self) -> float:
        """Longest wavelength [m]: 1 / the lower wavenumber edge of the longest band."""
        return float(1.0 / self.bands.lower[0])

    def band_levels(self) -> tuple[FloatArray, FloatArray]:
        """(nominal wavelengths [cm], levels L_r [dB re 1 um]), longest wavelength first."""
        return self.wavelength_cm.copy(), self.level_db.copy()

    # -- spectra ------------------------------------------------------------
    def psd(self, k: ArrayLike) -> FloatArray:
        """One-sided wavenumber spectrum S_r(k) [m^2/(1/m)], piecewise constant per band.

        Parameters
        ----------
        k : array_like
            Wavenumbers k = 1 / wavelength [1/m] (cycles per metre), finite and >= 0.

        Returns
        -------
        ndarray
            S_r(k), shaped like `k`; 0 outside [k_l of the longest band, k_u of the
            shortest band). A k on an inner band edge belongs to the shorter-wavelength
            band.
        """
        ka = np.asarray(k, dtype=float)
        bad = ~np.isfinite(ka) | (ka < 0.0)
        if np.any(bad):
            raise ValueError(
                f"wavenumbers k must be finite and >= 0 1/m; got {ka[bad].ravel()[:3]}"
            )
        edges = np.concatenate((self.bands.lower, self.bands.upper[-1:]))
        density = self.mean_square / np.diff(edges)
        j = np.searchsorted(edges, ka, side="right") - 1
        inside = (j >= 0) & (j < density.size)
        return np.where(inside, density[np.clip(j, 0, density.size - 1)], 0.0)

    def omega_psd(self, omega: ArrayLike) -> FloatArray:
        """S(Omega) [m^2/(rad/m)] = S_r(Omega / 2 pi) / (2 pi), for `RandomProfile.from_psd`.

        Parameters
        ----------
        omega : array_like
            Angular wavenumbers Omega = 2 pi / wavelength [rad/m], finite and >= 0.
        """
        om = _wavenumbers(omega, allow_zero=True)
        return self.psd(om / (2.0 * np.pi)) / (2.0 * np.pi)

    def profile(
        self,
        wavelength_min: float | None,
        wavelength_max: float | None,
        n_waves: int,
        seed: int,
    ) -> RandomProfile:
        """A seeded realisation r(x) [m] of this roughness (`RandomProfile.from_psd`).

        Parameters
        ----------
        wavelength_min, wavelength_max : float or None
            Wavelength band [m] to synthesise; None takes `wavelength_min` /
            `wavelength_max` of the spectrum (its outer band edges). Outside the
            spectrum's bands the spectrum is zero.
        n_waves : int
            Number of cosines (equal bins in Omega; many are needed, since the bins are
            uniform in Omega and the bands are uniform in log k).
        seed : int
            Phase seed (>= 0).

        Returns
        -------
        RandomProfile
            Its variance is the midpoint-rule integral of S(Omega) over the band.
        """
        lam_min = self.wavelength_min if wavelength_min is None else wavelength_min
        lam_max = self.wavelength_max if wavelength_max is None else wavelength_max
        return RandomProfile.from_psd(self.omega_psd, lam_min, lam_max, n_waves, seed)


# ---------------------------------------------------------------------------
# sums of profiles
# ---------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class SumProfile:
    """The sum of several profiles, e.g. track geometry plus short-wave roughness.

    Evaluated lazily: each call evaluates every component at the given x and adds them.

    Attributes
    ----------
    profiles : tuple of callable
        The component profiles x [m] -> r(x) [m].
    """

    profiles: tuple[Profile, ...]

    def __post_init__(self) -> None:
        parts = tuple(self.profiles)
        if not parts:
            raise ValueError("combined_profile needs at least one profile")
        for i, prof in enumerate(parts):
            if not callable(prof):
                raise ValueError(f"profile {i} is not callable: {prof!r}")
        object.__setattr__(self, "profiles", parts)

    def __call__(self, x: ArrayLike) -> FloatArray:
        """r(x) [m] = sum of the components at `x` [m], shaped like `x`."""
        xa = np.asarray(x, dtype=float)
        total = np.zeros(xa.shape)
        for i, prof in enumerate(self.profiles):
            r = np.asarray(prof(xa), dtype=float)
            if r.shape != xa.shape:
                raise ValueError(f"profile {i} returned shape {r.shape} for x of shape {xa.shape}")
            total += r
        return total


def combined_profile(*profiles: Profile) -> SumProfile:
    """The sum r(x) = r_1(x) + r_2(x) + ... of profiles [m], evaluated lazily.

    Parameters
    ----------
    *profiles : callable
        Profiles x [m] -> r(x) [m] (e.g. a `RandomProfile` of a geometry spectrum and one
        of a `RoughnessSpectrum`), at least one.

    Returns
    -------
    SumProfile
    """
    return SumProfile(profiles)


# ---------------------------------------------------------------------------
# dispatch
# ---------------------------------------------------------------------------
_RANDOM_PARAMS = ("wavelength_min", "wavelength_max", "n_waves", "seed")

GEOMETRY_KINDS = ("fra", "german")
"""The kinds that are a track-geometry spectrum (random, seeded)."""

DEFECT_KINDS = ("cosine_dip", "cosine_bump", "dipped_joint")
"""The kinds that are one local defect of a given length."""

CONFIG_KINDS = ("smooth", "harmonic", *DEFECT_KINDS, *GEOMETRY_KINDS, "csv")
"""The kinds the configuration's ``irregularity.type`` names (the Literal of
`slabtrack.config.IrregularityConfig` is built from it); the roughness kinds are
chosen by ``irregularity.roughness`` instead."""

PROFILE_KINDS: Mapping[str, tuple[tuple[str, ...], tuple[str, ...]]] = MappingProxyType(
    {
        "smooth": ((), ()),
        "harmonic": (("amplitude", "wavelength"), ("phase",)),
        DEFECT_KINDS[0]: (("depth", "length", "position"), ()),
        DEFECT_KINDS[1]: (("depth", "length", "position"), ()),
        DEFECT_KINDS[2]: (("position", "angle_total", "length"), ()),
        GEOMETRY_KINDS[0]: (("track_class", *_RANDOM_PARAMS), ()),
        GEOMETRY_KINDS[1]: (("level", *_RANDOM_PARAMS), ()),
        "csv": (("path",), ()),
        "roughness": (("spectrum", *_RANDOM_PARAMS), ()),
        "roughness_csv": (("path", *_RANDOM_PARAMS), ()),
    }
)
"""Profile kinds accepted by `make_profile`: kind -> (required, optional) parameters.

The one list: the configuration's ``irregularity.type`` values, `CONFIG_KINDS`, are
the first eight (`slabtrack.profiles.irregularity_profile` takes each kind's
parameters from the ``[irregularity]`` keys of the same names); the roughness kinds
come from the ``irregularity.roughness`` keys."""

assert set(CONFIG_KINDS) <= set(PROFILE_KINDS)


def make_profile(kind: str, **params: Any) -> Profile:
    """Build a profile r(x) from its kind and parameters (SI units).

    ============  =========================================================================
    kind          parameters
    ============  =========================================================================
    smooth        (none): r = 0
    harmonic      amplitude [m], wavelength [m], phase [rad] (optional): `harmonic`
    cosine_dip    depth [m] >= 0, length [m], position [m] (start): `cosine_defect`
    cosine_bump   depth [m] >= 0 (the bump height), length, position: `cosine_defect`
                  with -depth
    dipped_joint  position [m] (centre), angle_total [rad], length [m]: `dipped_joint`
    fra           track_class, wavelength_min, wavelength_max [m], n_waves, seed
    german        level ("low"/"high"), wavelength_min, wavelength_max [m], n_waves, seed
    csv           path: `read_profile_csv`, evaluated by `tabulated`
    roughness     spectrum (a name in `ROUGHNESS_SPECTRA`), wavelength_min, wavelength_max
                  [m] (None: the spectrum's outer band edges), n_waves, seed:
                  `RoughnessSpectrum.profile`
    roughness_csv path (EN 15610-style band levels, `RoughnessSpectrum.from_csv`),
                  wavelength_min, wavelength_max [m] (or None), n_waves, seed
    ============  =========================================================================

    The parameters are checked here, once. Random profiles draw their phases here, so
    the returned function gives the same realisation whatever x it is called with; a
    CSV file is read here.

    Parameters
    ----------
    kind : str
        One of `PROFILE_KINDS`.
    **params
        The parameters of that kind; missing or unknown ones are an error.

    Returns
    -------
    callable
        x [m] (array_like) -> r(x) [m] (ndarray shaped like x), positive downward.

    Raises
    ------
    ValueError
        For an unknown kind (listing the allowed kinds), missing or unknown parameters
        (listing the accepted ones), or invalid parameter values.
    """
    if kind not in PROFILE_KINDS:
        raise ValueError(
            f"unknown irregularity kind {kind!r}; allowed kinds: {', '.join(PROFILE_KINDS)}"
        )
    required, optional = PROFILE_KINDS[kind]
    missing = [k for k in required if k not in params]
    unknown = sorted(set(params) - set(required) - set(optional))
    if missing or unknown:
        accepted = ", ".join((*required, *optional)) or "none"
        parts = []
        if missing:
            parts.append(f"missing {', '.join(missing)}")
        if unknown:
            parts.append(f"unknown {', '.join(unknown)}")
        raise ValueError(
            f"irregularity kind {kind!r}: {'; '.join(parts)} (accepted parameters: {accepted})"
        )

    profile: Profile
    if kind == "smooth":
        profile = smooth
    elif kind == "harmonic":
        profile = partial(harmonic, **params)
    elif kind in ("cosine_dip", "cosine_bump"):
        depth = _non_negative(f"{kind} depth", params["depth"])
        sign = 1.0 if kind == "cosine_dip" else -1.0
        profile = partial(
            cosine_defect,
            depth=sign * depth,
            length=params["length"],
            position=params["position"],
        )
    elif kind == "dipped_joint":
        profile = partial(dipped_joint, **params)
    elif kind in GEOMETRY_KINDS:
        psd = (
            partial(fra_psd, track_class=params["track_class"])
            if kind == "fra"
            else partial(german_psd, level=params["level"])
        )
        profile = random_profile(psd, *(params[k] for k in _RANDOM_PARAMS))
    elif kind in ("roughness", "roughness_csv"):
        spectrum = (
            RoughnessSpectrum.from_name(params["spectrum"])
            if kind == "roughness"
            else RoughnessSpectrum.from_csv(params["path"])
        )
        profile = spectrum.profile(*(params[k] for k in _RANDOM_PARAMS))
    else:
        profile = TabulatedProfile.from_csv(params["path"])
    profile(np.empty(0))  # checks the parameters now, not at the first time step
    return profile
