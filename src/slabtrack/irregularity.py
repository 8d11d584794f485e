"""Rail surface irregularity profiles r(x): spectra, seeded synthesis, isolated defects.

Every profile is a function of the track coordinate x [m] returning the rail surface
irregularity r(x) [m], **positive downward** (a dip is r > 0), as it enters the Hertz
compression delta = Z_w - w_rail - r (MODEL.md sections 1, 4 and 5).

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
Dispatch
    `make_profile(kind, **params)` for the kinds in `PROFILE_KINDS`.

References
----------
The spectra and the synthesis are those of MODEL.md section 5. Both spectra are
tabulated in this form, with these constants, e.g. in W. Zhai, *Vehicle-Track Coupled
Dynamics: Theory and Applications*, Springer (2020), chapter on track irregularities.
"""

from __future__ import annotations

import math
import operator
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from functools import partial
from os import PathLike
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import signal

FloatArray = NDArray[np.float64]
Profile = Callable[[ArrayLike], FloatArray]
"""A rail irregularity profile: x [m] -> r(x) [m], same shape, positive downward."""

FRA_K = 0.25
"""FRA spectrum safety factor k [-] (MODEL.md 5)."""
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
    MODEL.md section 5; the same form and constants are tabulated e.g. in Zhai (2020).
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
    MODEL.md section 5; the same form and constants are tabulated e.g. in Zhai (2020).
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
    if not p.exists():
        raise ValueError(f"{name}: file does not exist")
    try:
        text = p.read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as err:
        raise ValueError(f"{name}: file cannot be read ({err})") from err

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
# dispatch
# ---------------------------------------------------------------------------
_RANDOM_PARAMS = ("wavelength_min", "wavelength_max", "n_waves", "seed")

PROFILE_KINDS: Mapping[str, tuple[tuple[str, ...], tuple[str, ...]]] = MappingProxyType(
    {
        "smooth": ((), ()),
        "harmonic": (("amplitude", "wavelength"), ("phase",)),
        "cosine_dip": (("depth", "length", "position"), ()),
        "cosine_bump": (("depth", "length", "position"), ()),
        "dipped_joint": (("position", "angle_total", "length"), ()),
        "fra": (("track_class", *_RANDOM_PARAMS), ()),
        "german": (("level", *_RANDOM_PARAMS), ()),
        "csv": (("path",), ()),
    }
)
"""Profile kinds accepted by `make_profile`: kind -> (required, optional) parameters."""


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
    elif kind in ("fra", "german"):
        psd = (
            partial(fra_psd, track_class=params["track_class"])
            if kind == "fra"
            else partial(german_psd, level=params["level"])
        )
        profile = random_profile(psd, *(params[k] for k in _RANDOM_PARAMS))
    else:
        profile = TabulatedProfile.from_csv(params["path"])
    profile(np.empty(0))  # checks the parameters now, not at the first time step
    return profile
