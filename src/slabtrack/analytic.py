r"""Closed-form and wavenumber-domain reference solutions.

These are the references the finite-element model is validated against
(theory §7.1): the steady-state response of an infinite visco-elastic
double Euler-Bernoulli beam to a moving constant or harmonic load, the
critical speeds of that beam, its receptances to a stationary harmonic force,
Hetényi's infinite beam on a Winkler foundation (static and harmonic) and Fryba's modal
series for a force crossing a simply supported beam.

Conventions (theory §1): deflections and loads are positive
downward; the bending moment is :math:`M = -EI\,w''` (sagging positive, so
:math:`M > 0` under a downward load). The moving coordinate is
:math:`s = x - v t`; the load sits at :math:`s = 0` and moves toward
:math:`+s`.

Steady state of the double beam
-------------------------------
Rail (1) on pads :math:`k_1, c_1` over slab (2) on bearings :math:`k_2, c_2`
over rigid ground, loaded by :math:`P \cos(\Omega t)\,\delta(x - v t)`. In the
moving frame the response is :math:`w(s, t) = \mathrm{Re}[e^{i\Omega t}\,
\hat w(s)]` with

.. math::

    \hat w(s) = \frac{1}{2\pi}\int_{-\infty}^{\infty} W(\xi)\, e^{i\xi s}\,d\xi,

so that :math:`\partial/\partial x \to i\xi` and
:math:`\partial/\partial t \to i(\Omega - v\xi)`. With
:math:`\omega_r = \Omega - v\xi` (the frequency seen by a material point),

.. math::

    D_{11} &= EI_1\xi^4 - m_1\omega_r^2 + k_1 + i c_1\omega_r, \qquad
    D_{12} = -(k_1 + i c_1\omega_r), \\
    D_{22} &= EI_2\xi^4 - m_2\omega_r^2 + k_1 + k_2 + i (c_1 + c_2)\omega_r, \\
    W_1 &= \frac{P D_{22}}{D_{11}D_{22} - D_{12}^2}, \qquad
    W_2 = \frac{-P D_{12}}{D_{11}D_{22} - D_{12}^2},

and the moments are :math:`M_j = (1/2\pi)\int EI_j\,\xi^2 W_j e^{i\xi s}
d\xi`. At :math:`\Omega = 0` this is exactly theory §7.1 (there
:math:`\omega_r = -v\xi`).

Two independent ways to evaluate the integral are provided:

``"residue"`` (default)
    Every transfer function is rational in :math:`\xi` (denominator of degree
    8), so the integral is a finite sum of residues, evaluated to machine
    precision: for :math:`s > 0` close the contour in the upper half plane,
    :math:`\hat w = i\sum_{\mathrm{Im}\,\xi_k > 0} r_k e^{i\xi_k s}`, for
    :math:`s < 0` in the lower one, :math:`\hat w = -i\sum_{\mathrm{Im}\,\xi_k
    < 0} r_k e^{i\xi_k s}`, with :math:`r_k = N(\xi_k)/D'(\xi_k)`. Light
    damping only moves the poles close to the real axis; it does not make
    this less accurate. Nearly coincident poles would, so then the code falls
    back to quadrature.
``"quadrature"``
    Adaptive QUADPACK quadrature on :math:`[0, \infty)` after folding
    :math:`\xi \to -\xi`: ``scipy.integrate.quad`` with ``weight='cos'`` /
    ``'sin'`` (QAWO) on a finite range split at the near-poles
    :math:`|\mathrm{Re}\,\xi_k|` (and at a few half-widths
    :math:`|\mathrm{Im}\,\xi_k|` either side), plus a QAWF tail.

Stationary harmonic load: receptances
-------------------------------------
For :math:`v = 0` and a force :math:`\mathrm{Re}[e^{i\omega t}]\,\delta(x)` on the rail,
the receptance :math:`\alpha(x)` [m/N] is the complex deflection amplitude per unit force
(:func:`double_beam_receptance`; :func:`winkler_beam_receptance` for a rail on pads over
a rigid invert). The symbols then depend on :math:`u = \xi^4` only:
:math:`\det D = EI_1 EI_2(u + \lambda_1)(u + \lambda_2)`, where :math:`\lambda_{1,2}(\omega)`
are the eigenvalues of :math:`E^{-1/2}K(\omega)E^{-1/2}`, :math:`K(\omega) = K_0 + i\omega C
- \omega^2 M` (a quadratic in :math:`u`, solved in closed form and vectorised over
frequency). By partial fractions in :math:`u` each receptance is a combination of two
Hetényi beams with complex foundation stiffness, :math:`e^{-\beta|x|}(\cos\beta|x| +
\sin\beta|x|)/(8\beta^3)` with :math:`\beta^4 = \lambda/4` and :math:`|\arg\beta| < \pi/4`
(waves decay away from the load). Since the dampers only add a positive semi-definite
imaginary part, :math:`\mathrm{Im}\,\lambda \ge 0` for :math:`\omega \ge 0`; an undamped
:math:`\lambda < 0` is taken as :math:`\lambda + i0`, the limit of vanishing damping
(outgoing waves). The mean power delivered by the force is
:math:`-\tfrac{1}{2}\omega\,\mathrm{Im}\,\alpha(0) \ge 0`, so a passive track has
:math:`\mathrm{Im}\,\alpha(0) \le 0` in this convention (e^{i omega t}, downward
positive). Where :math:`\lambda_1 \approx \lambda_2` (double poles) the integral is
evaluated by quadrature instead.

References
----------
.. [1] M. Hetényi, *Beams on Elastic Foundation*, University of Michigan
   Press, 1946, ch. 2.
.. [2] M. F. M. Hussein, H. E. M. Hunt, "Modelling of floating-slab tracks
   with continuous slabs under oscillating moving loads", J. Sound Vib. 297
   (2006) 37-54.
.. [3] L. Fryba, *Vibration of Solids and Structures under Moving Loads*, 3rd
   ed., Thomas Telford, 1999, ch. 1.
.. [4] D. J. Thompson, *Railway Noise and Vibration: Mechanisms, Modelling and Means of
   Control*, Elsevier, 2009, ch. 3 (track dynamics, track receptance).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable
from dataclasses import dataclass, fields
from typing import Literal

import numpy as np
from numpy.polynomial import Polynomial
from numpy.typing import ArrayLike

__all__ = [
    "DoubleBeam",
    "DoubleBeamReceptance",
    "MovingLoadResponse",
    "critical_speeds",
    "double_beam_receptance",
    "double_beam_static",
    "double_beam_transfer",
    "max_response",
    "moving_load_response",
    "simply_supported_moving_force",
    "winkler_beam_receptance",
    "winkler_beam_static",
    "winkler_beam_steady",
]

Method = Literal["residue", "quadrature"]

#: Names of the four response quantities, in the order the kernels return them.
QUANTITIES = ("rail_deflection", "slab_deflection", "rail_moment", "slab_moment")

# A pole closer than this (relative to the largest pole) to the real axis makes
# the steady state undefined; poles closer than this to each other make the
# residue sum ill-conditioned.
_REAL_AXIS_TOL = 1e-10
_COINCIDENT_TOL = 1e-6


@dataclass(frozen=True)
class DoubleBeam:
    """Infinite visco-elastic double Euler-Bernoulli beam (rail over slab).

    All values are per metre of track and represent the whole track
    cross-section (theory §1).

    Attributes
    ----------
    rail_bending_stiffness : float
        EI1, rail bending stiffness [N m^2].
    rail_mass : float
        m1, rail mass per length [kg/m].
    pad_stiffness : float
        k1, rail pad stiffness per length [N/m^2].
    pad_damping : float
        c1, rail pad damping per length [N s/m^2].
    slab_bending_stiffness : float
        EI2, slab bending stiffness [N m^2].
    slab_mass : float
        m2, slab mass per length [kg/m].
    bearing_stiffness : float
        k2, slab bearing stiffness per length [N/m^2].
    bearing_damping : float
        c2, slab bearing damping per length [N s/m^2].
    """

    rail_bending_stiffness: float
    rail_mass: float
    pad_stiffness: float
    pad_damping: float
    slab_bending_stiffness: float
    slab_mass: float
    bearing_stiffness: float
    bearing_damping: float

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if not math.isfinite(value) or value < 0.0:
                raise ValueError(f"DoubleBeam.{f.name} must be finite and >= 0, got {value!r}.")
        for name in ("rail_bending_stiffness", "slab_bending_stiffness"):
            if getattr(self, name) == 0.0:
                raise ValueError(f"DoubleBeam.{name} must be > 0 (Euler-Bernoulli beam).")

    @classmethod
    def hussein_hunt_2006(cls) -> DoubleBeam:
        """Return the validation track of theory §7.1 (Hussein & Hunt 2006 [2]_).

        EI1 = 10 MN m^2, m1 = 100 kg/m, k1 = 40 MN/m^2, c1 = 6.3 kN s/m^2,
        EI2 = 1430 MN m^2, m2 = 3500 kg/m, k2 = 50 MN/m^2, c2 = 41.8 kN s/m^2.
        """
        return cls(
            rail_bending_stiffness=10e6,
            rail_mass=100.0,
            pad_stiffness=40e6,
            pad_damping=6.3e3,
            slab_bending_stiffness=1430e6,
            slab_mass=3500.0,
            bearing_stiffness=50e6,
            bearing_damping=41.8e3,
        )


@dataclass(frozen=True, eq=False)
class MovingLoadResponse:
    """Response of an infinite beam along the moving coordinate s = x - v t.

    Attributes
    ----------
    s : numpy.ndarray
        Moving coordinate [m]; the load is at s = 0 and moves toward +s.
    rail_deflection, slab_deflection : numpy.ndarray
        Deflections, positive downward [m].
    rail_moment, slab_moment : numpy.ndarray
        Bending moments M = -EI w'', sagging positive [N m].
    speed : float
        Load speed v [m/s].
    load : float
        Load amplitude P, positive downward [N].
    frequency : float
        Load frequency Omega / (2 pi) [Hz]; 0 for a constant load.
    t : float
        Time at which a harmonic response is sampled [s].
    method : str
        How the wavenumber integral was evaluated.
    """

    s: np.ndarray
    rail_deflection: np.ndarray
    slab_deflection: np.ndarray
    rail_moment: np.ndarray
    slab_moment: np.ndarray
    speed: float = 0.0
    load: float = 1.0
    frequency: float = 0.0
    t: float = 0.0
    method: str = "residue"


# --------------------------------------------------------------------------------------------
# Transfer functions (one copy; evaluated at floats for quadrature, at the polynomial
# variable xi for the residue method)
# --------------------------------------------------------------------------------------------

Symbols = Callable[[object], tuple[list, object]]


def _double_beam_symbols(beam: DoubleBeam, speed: float, omega: float, load: float) -> Symbols:
    """Numerators (W1, W2, EI1 xi^2 W1, EI2 xi^2 W2) and denominator of the double beam."""
    ei1, m1, k1, c1 = (
        beam.rail_bending_stiffness,
        beam.rail_mass,
        beam.pad_stiffness,
        beam.pad_damping,
    )
    ei2, m2, k2, c2 = (
        beam.slab_bending_stiffness,
        beam.slab_mass,
        beam.bearing_stiffness,
        beam.bearing_damping,
    )

    def symbols(xi):
        rel = omega - speed * xi  # frequency seen by a material point
        d11 = ei1 * xi**4 - m1 * rel**2 + k1 + 1j * c1 * rel
        d12 = -(k1 + 1j * c1 * rel)
        d22 = ei2 * xi**4 - m2 * rel**2 + (k1 + k2) + 1j * (c1 + c2) * rel
        det = d11 * d22 - d12**2
        n1 = load * d22
        n2 = -load * d12
        return [n1, n2, ei1 * xi**2 * n1, ei2 * xi**2 * n2], det

    return symbols


def _single_beam_symbols(
    bending_stiffness: float,
    mass: float,
    stiffness: float,
    damping: float,
    speed: float,
    omega: float,
    load: float,
) -> Symbols:
    """Numerators (W, EI xi^2 W) and denominator of a single beam on a Winkler layer."""

    def symbols(xi):
        rel = omega - speed * xi
        den = bending_stiffness * xi**4 - mass * rel**2 + stiffness + 1j * damping * rel
        return [load + 0.0 * xi, bending_stiffness * load * xi**2], den

    return symbols


def double_beam_transfer(
    beam: DoubleBeam,
    speed: float,
    xi: ArrayLike,
    load: float = 1.0,
    frequency: float = 0.0,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    r"""Wavenumber-domain transfer functions of the double beam.

    Parameters
    ----------
    beam : DoubleBeam
        Track parameters.
    speed : float
        Load speed v [m/s].
    xi : array_like
        Wavenumbers [rad/m].
    load : float, optional
        Load amplitude P [N].
    frequency : float, optional
        Load frequency Omega / (2 pi) [Hz].

    Returns
    -------
    W1, W2, M1, M2 : numpy.ndarray
        :math:`W_1, W_2` [m^2] and :math:`EI_1\xi^2 W_1, EI_2\xi^2 W_2` [N m^2]
        (see the module docstring); :math:`k_2 W_2(0) = P` at :math:`\Omega = 0`.
    """
    xi = np.asarray(xi, dtype=float)
    nums, den = _double_beam_symbols(beam, speed, 2 * np.pi * frequency, load)(xi)
    w1, w2, m1, m2 = (np.asarray(n / den) for n in nums)
    return w1, w2, m1, m2


# --------------------------------------------------------------------------------------------
# Residue method
# --------------------------------------------------------------------------------------------


class _IllConditioned(Exception):
    """Raised when nearly coincident poles make the residue sum inaccurate."""


@dataclass(frozen=True)
class _PoleExpansion:
    r"""Exact inverse transform :math:`\hat w_q(s)` as a sum over poles."""

    poles: np.ndarray  # (n,) complex
    residues: np.ndarray  # (q, n) complex

    def __call__(self, s: np.ndarray) -> np.ndarray:
        s = np.atleast_1d(np.asarray(s, dtype=float))
        upper = self.poles.imag > 0
        out = np.empty((self.residues.shape[0], s.size), dtype=complex)
        pos, neg = s > 0, s < 0
        out[:, pos] = 1j * (
            self.residues[:, upper] @ np.exp(1j * np.outer(self.poles[upper], s[pos]))
        )
        out[:, neg] = -1j * (
            self.residues[:, ~upper] @ np.exp(1j * np.outer(self.poles[~upper], s[neg]))
        )
        # Both closures are valid at s = 0 (every integrand decays at least like xi^-2).
        at_zero = 0.5j * (
            self.residues[:, upper].sum(axis=1) - self.residues[:, ~upper].sum(axis=1)
        )
        out[:, s == 0] = at_zero[:, None]
        return out


def _poles(den: Polynomial) -> np.ndarray:
    """Roots of the denominator, computed on a balanced scale and Newton-polished."""
    den = den.trim()
    coef = np.asarray(den.coef, dtype=complex)
    n = coef.size - 1
    scale = abs(coef[0] / coef[-1]) ** (1.0 / n) if coef[0] != 0 else 1.0
    eta = Polynomial(coef * scale ** np.arange(n + 1)).roots()
    roots = eta * scale
    dden = den.deriv()
    for _ in range(3):
        step = den(roots) / dden(roots)
        roots = roots - step
    size = np.max(np.abs(roots))
    on_axis = np.abs(roots.imag) <= _REAL_AXIS_TOL * size
    if np.any(on_axis):
        raise ValueError(
            "The transfer function has a pole on the real wavenumber axis "
            f"(xi = {roots[on_axis].real} rad/m): the steady state is undefined. This happens "
            "for an undamped beam at or above a critical speed, for an undamped harmonic "
            "load, or without foundation stiffness. Add damping or foundation stiffness."
        )
    return roots


def _pole_expansion(symbols: Symbols) -> _PoleExpansion:
    nums, den = symbols(Polynomial([0.0, 1.0]))
    poles = _poles(den)
    gaps = np.abs(poles[:, None] - poles[None, :])
    np.fill_diagonal(gaps, np.inf)
    if np.min(gaps) < _COINCIDENT_TOL * np.max(np.abs(poles)):
        raise _IllConditioned
    dden = den.deriv()(poles)
    residues = np.array([num(poles) / dden for num in nums])
    return _PoleExpansion(poles=poles, residues=residues)


# --------------------------------------------------------------------------------------------
# Quadrature method
# --------------------------------------------------------------------------------------------


def _breakpoints(poles: np.ndarray, xi_top: float) -> np.ndarray:
    """Subinterval edges on [0, xi_top]: the near-poles and a few half-widths around them."""
    centre = np.abs(poles.real)
    width = np.abs(poles.imag)
    pts = [0.0, xi_top]
    for factor in (0.0, 0.3, 1.0, 3.0, 10.0):
        pts.extend(centre - factor * width)
        pts.extend(centre + factor * width)
    pts = np.unique(np.clip(pts, 0.0, xi_top))
    keep = np.concatenate([[True], np.diff(pts) > 1e-9 * xi_top])  # no sliver intervals
    pts = pts[keep]
    pts[-1] = xi_top
    return pts


def _quadrature(
    symbols: Symbols,
    poles: np.ndarray,
    s: np.ndarray,
    real_load: bool,
    epsrel: float,
    xi_max_factor: float,
    limit: int = 200,
) -> np.ndarray:
    r"""Inverse transform by adaptive quadrature on :math:`[0, \infty)`.

    :math:`\hat w(s) = \frac{1}{2\pi}\int_0^\infty [A(\xi)\cos\xi s + B(\xi)\sin\xi s]\,d\xi`
    with :math:`A = W(\xi) + W(-\xi)` and :math:`B = i(W(\xi) - W(-\xi))`; for a
    real (constant) load :math:`A = 2\,\mathrm{Re}\,W`, :math:`B = -2\,\mathrm{Im}\,W`.
    """
    from scipy import integrate  # here, not at the top: 0.2 s of start-up a run does not need

    def transfer(x: float) -> np.ndarray:
        nums, den = symbols(x)
        return np.array(nums, dtype=complex) / den

    def cos_sin_parts(x: float) -> np.ndarray:
        wp, wm = transfer(x), transfer(-x)
        a, b = wp + wm, 1j * (wp - wm)
        return np.array([a.real, a.imag, b.real, b.imag])  # (4, q)

    xi_top = xi_max_factor * float(np.max(np.abs(poles)))
    edges = _breakpoints(poles, xi_top)
    n_q = len(symbols(0.5)[0])

    # Absolute tolerance from a coarse estimate of the size of each integral.
    fine = np.unique(
        np.concatenate([np.linspace(a, b, 41) for a, b in zip(edges[:-1], edges[1:], strict=True)])
    )
    parts = np.array([cos_sin_parts(x) for x in fine])  # (n, 4, q)
    size = np.trapezoid(np.abs(parts).sum(axis=1), fine, axis=0)  # (q,)
    epsabs = epsrel * np.maximum(size, np.finfo(float).tiny) / edges.size

    components = (
        [(0, "cos"), (2, "sin")] if real_load else [(0, "cos"), (1, "cos"), (2, "sin"), (3, "sin")]
    )
    out = np.zeros((n_q, s.size), dtype=complex)
    for iq in range(n_q):
        for comp, weight in components:

            def f(x, comp=comp, iq=iq):
                return cos_sin_parts(x)[comp, iq]

            unit = 1j if comp in (1, 3) else 1.0
            for js, sj in enumerate(s):
                omega, sign = abs(sj), (np.sign(sj) if weight == "sin" else 1.0)
                if omega == 0.0 and weight == "sin":
                    continue
                kw = dict(epsabs=epsabs[iq], epsrel=epsrel, limit=limit)
                total = 0.0
                for a, b in zip(edges[:-1], edges[1:], strict=True):
                    if omega == 0.0:
                        total += integrate.quad(f, a, b, **kw)[0]
                    else:
                        total += integrate.quad(f, a, b, weight=weight, wvar=omega, **kw)[0]
                if omega == 0.0:
                    total += integrate.quad(f, xi_top, np.inf, **kw)[0]
                else:
                    # QAWF wants many cycles per decay length: for tiny |s| integrate the
                    # first 10 periods of the tail with QAWO, decade by decade.
                    start = max(xi_top, 20 * np.pi / omega)
                    n_dec = int(np.ceil(np.log10(start / xi_top)))
                    decades = np.geomspace(xi_top, start, n_dec + 1) if n_dec else [xi_top]
                    for a, b in itertools.pairwise(decades):
                        total += integrate.quad(f, a, b, weight=weight, wvar=omega, **kw)[0]
                    total += integrate.quad(
                        f,
                        start,
                        np.inf,
                        weight=weight,
                        wvar=omega,
                        epsabs=epsabs[iq],
                        limlst=100,
                    )[0]
                out[iq, js] += unit * sign * total / (2 * np.pi)
    return out


def _inverse_transform(
    symbols: Symbols,
    s: np.ndarray,
    real_load: bool,
    method: Method,
    epsrel: float,
    xi_max_factor: float,
) -> tuple[np.ndarray, str]:
    """Complex amplitudes (q, len(s)) and the name of the method actually used."""
    if method not in ("residue", "quadrature"):
        raise ValueError(f"method must be 'residue' or 'quadrature', got {method!r}.")
    if method == "residue":
        try:
            return _pole_expansion(symbols)(s), "residue"
        except _IllConditioned:
            method = "quadrature"
    poles = _poles(symbols(Polynomial([0.0, 1.0]))[1])
    return _quadrature(symbols, poles, s, real_load, epsrel, xi_max_factor), method


def _check_finite(**values: float) -> None:
    for name, value in values.items():
        if not math.isfinite(value):
            raise ValueError(f"{name} must be finite, got {value!r}.")


# --------------------------------------------------------------------------------------------
# Public API: double beam
# --------------------------------------------------------------------------------------------


def moving_load_response(
    beam: DoubleBeam,
    speed: float,
    s: ArrayLike,
    load: float = 1.0,
    frequency: float = 0.0,
    t: float = 0.0,
    *,
    method: Method = "residue",
    epsrel: float = 1e-10,
    xi_max_factor: float = 50.0,
) -> MovingLoadResponse:
    r"""Steady-state response of the infinite double beam to a moving load.

    The load :math:`P\cos(\Omega t)` moves at speed :math:`v` (:math:`\Omega = 2\pi f`);
    the response :math:`w(s, t) = \mathrm{Re}[e^{i\Omega t}\,\hat w(s)]` is given
    in the moving coordinate :math:`s = x - v t` (see the module docstring for
    :math:`W_1, W_2`). For a constant load (``frequency=0``),

    .. math:: w(s) = \frac{1}{\pi}\int_0^\infty [\mathrm{Re}\,W\cos\xi s
              - \mathrm{Im}\,W\sin\xi s]\,d\xi,

    and with damping the response lags the load (its peak is at :math:`s < 0`
    for :math:`v > 0`).

    Parameters
    ----------
    beam : DoubleBeam
        Track parameters.
    speed : float
        Load speed v [m/s] (0 gives the static response).
    s : array_like
        Moving coordinate s = x - v t [m].
    load : float, optional
        Load amplitude P, positive downward [N].
    frequency : float, optional
        Load frequency Omega / (2 pi) [Hz].
    t : float, optional
        Time [s] at which the harmonic response is sampled (irrelevant when
        ``frequency == 0``).
    method : {"residue", "quadrature"}, optional
        Evaluation of the wavenumber integral (module docstring). The residue
        method is exact up to rounding; it falls back to quadrature if poles
        nearly coincide (the result's ``method`` says which was used).
    epsrel : float, optional
        Relative tolerance of the quadrature.
    xi_max_factor : float, optional
        The quadrature switches from QAWO to the QAWF tail at this multiple of
        the largest pole modulus.

    Returns
    -------
    MovingLoadResponse
        Rail and slab deflection [m] and bending moment [N m] along ``s``.

    Raises
    ------
    ValueError
        If the steady state is undefined (a pole on the real axis: undamped
        beam at or above a critical speed, or undamped harmonic load).
    """
    _check_finite(speed=speed, load=load, frequency=frequency, t=t)
    s_arr = np.atleast_1d(np.asarray(s, dtype=float))
    omega = 2 * np.pi * frequency
    symbols = _double_beam_symbols(beam, speed, omega, load)
    amp, used = _inverse_transform(
        symbols, s_arr.ravel(), frequency == 0.0, method, epsrel, xi_max_factor
    )
    values = np.real(amp * np.exp(1j * omega * t)).reshape((4, *s_arr.shape))
    return MovingLoadResponse(
        s_arr, *values, speed=speed, load=load, frequency=frequency, t=t, method=used
    )


def double_beam_static(beam: DoubleBeam, x: ArrayLike, load: float = 1.0) -> MovingLoadResponse:
    r"""Static response of the infinite double beam by modal decoupling (closed form).

    With :math:`E = \mathrm{diag}(EI_1, EI_2)` and
    :math:`K = [[k_1, -k_1], [-k_1, k_1 + k_2]]` the static equations
    :math:`E w'''' + K w = P\delta(x) e_1` become, for :math:`w = E^{-1/2}\Phi q`
    with :math:`E^{-1/2} K E^{-1/2} = \Phi\Lambda\Phi^T`, two uncoupled unit-EI
    Winkler beams :math:`q_j'''' + \lambda_j q_j = P\,\Phi_{1j}\,EI_1^{-1/2}\,\delta(x)`,
    each solved by Hetényi's formula (:func:`winkler_beam_static`); the
    moments are :math:`M = -E w'' = E^{1/2}\Phi(-q'')`. Independent of the
    wavenumber integral, hence a check on it.

    Parameters
    ----------
    beam : DoubleBeam
        Track parameters (masses and dampers play no part).
    x : array_like
        Distance from the load [m].
    load : float, optional
        Load P, positive downward [N].

    Returns
    -------
    MovingLoadResponse
        Deflections [m] and moments [N m] at ``x`` (``speed = 0``).
    """
    if beam.bearing_stiffness <= 0.0:
        raise ValueError("double_beam_static needs bearing_stiffness > 0 (else no equilibrium).")
    x = np.atleast_1d(np.asarray(x, dtype=float))
    k1, k2 = beam.pad_stiffness, beam.bearing_stiffness
    root_ei = np.sqrt([beam.rail_bending_stiffness, beam.slab_bending_stiffness])
    stiffness = np.array([[k1, -k1], [-k1, k1 + k2]])
    lam, phi = np.linalg.eigh(stiffness / np.outer(root_ei, root_ei))
    w = np.zeros((2, *x.shape))
    m = np.zeros((2, *x.shape))
    for j in range(2):
        qj, mqj = winkler_beam_static(1.0, lam[j], load * phi[0, j] / root_ei[0], x)
        w += np.multiply.outer(phi[:, j] / root_ei, qj)
        m += np.multiply.outer(phi[:, j] * root_ei, mqj)
    return MovingLoadResponse(x, w[0], w[1], m[0], m[1], load=load, method="modal closed form")


# --------------------------------------------------------------------------------------------
# Stationary harmonic load: receptances
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class DoubleBeamReceptance:
    r"""Receptances of the infinite double beam to a stationary harmonic rail force.

    The force :math:`\mathrm{Re}[e^{i\omega t}]\,\delta(x)` [N] acts downward on the
    rail at x = 0; every field is the complex amplitude per unit force
    (e^{i omega t} convention, downward positive).

    Attributes
    ----------
    frequency : numpy.ndarray
        Frequencies f = omega / (2 pi) [Hz], shape ``F``.
    x : numpy.ndarray
        Distances from the force [m], shape ``X``.
    rail : numpy.ndarray
        Rail receptance (point receptance at x = 0) [m/N], shape ``F + X``.
    slab : numpy.ndarray
        Slab transfer receptance [m/N], shape ``F + X``.
    ground_force : numpy.ndarray
        Total force on the rigid ground per unit applied force [N/N], shape ``F``.
    quadrature : numpy.ndarray
        Boolean, shape ``F``: True where nearly coincident poles made the closed form
        ill-conditioned and the wavenumber integral was evaluated by quadrature.
    """

    frequency: np.ndarray
    x: np.ndarray
    rail: np.ndarray
    slab: np.ndarray
    ground_force: np.ndarray
    quadrature: np.ndarray


def _frequency_array(frequency: ArrayLike) -> np.ndarray:
    f = np.asarray(frequency, dtype=float)
    if not np.all(np.isfinite(f)) or np.any(f < 0.0):
        raise ValueError("frequency must be finite and >= 0 [Hz].")
    return f


def _quartic_root(lam: np.ndarray) -> np.ndarray:
    r"""beta = (lam/4)^(1/4) on the branch |arg beta| < pi/4 (waves decay away from the load).

    For omega >= 0 every lam has Im lam >= 0 (dampers only add a positive semi-definite
    imaginary part); rounding noise below the real axis is clipped, so an undamped lam < 0
    takes arg = pi, the limit of vanishing damping (outgoing, radiating waves).
    """
    lam = lam.real + 1j * np.maximum(lam.imag, 0.0)
    return (lam / 4.0) ** 0.25


def _hetenyi_green(lam: np.ndarray, x: np.ndarray) -> np.ndarray:
    r"""Inverse transform of :math:`1/(\xi^4 + \lambda)`: unit-EI Hetényi beam, complex lam.

    :math:`g = e^{-\beta|x|}(\cos\beta|x| + \sin\beta|x|)/(8\beta^3)`, written as the two
    exponentials :math:`\tfrac{1 \mp i}{2} e^{-(1 \mp i)\beta|x|}`, both decaying (no overflow
    at large |x|). ``lam`` and ``x`` broadcast.
    """
    beta = _quartic_root(lam)
    bx = beta * np.abs(x)
    return (0.5 * (1 - 1j) * np.exp(-(1 - 1j) * bx) + 0.5 * (1 + 1j) * np.exp(-(1 + 1j) * bx)) / (
        8.0 * beta**3
    )


def winkler_beam_receptance(
    bending_stiffness: float,
    mass: float,
    stiffness: float,
    damping: float,
    frequency: ArrayLike,
    x: ArrayLike = 0.0,
) -> np.ndarray:
    r"""Receptance of an infinite beam on a visco-elastic Winkler layer (stationary force).

    Generalised Hetényi solution [1]_ (track receptance, Thompson [4]_ ch. 3): for the force
    :math:`\mathrm{Re}[e^{i\omega t}]\,\delta(x)`,

    .. math::

        \alpha(x) = \frac{e^{-\beta|x|}(\cos\beta|x| + \sin\beta|x|)}{8 EI \beta^3},
        \qquad \beta^4 = \frac{k + i\omega c - m\omega^2}{4 EI},

    with the root :math:`|\arg\beta| < \pi/4`, for which both waves decay away from the
    load; :math:`\alpha(0) = 1/(8EI\beta^3)`. For ``damping == 0`` above the cut-on
    frequency :math:`\sqrt{k/m}/(2\pi)` this is the limit of vanishing damping (outgoing
    waves). At ``frequency == 0`` it is :func:`winkler_beam_static` per unit load.

    Parameters
    ----------
    bending_stiffness : float
        EI [N m^2], > 0.
    mass : float
        Mass per length m [kg/m].
    stiffness : float
        Foundation (pad) stiffness per length k [N/m^2].
    damping : float
        Foundation viscous damping per length c [N s/m^2].
    frequency : array_like
        Frequencies f = omega / (2 pi) [Hz], >= 0; shape ``F``.
    x : array_like, optional
        Distances from the force [m]; shape ``X``.

    Returns
    -------
    numpy.ndarray
        Complex receptance [m/N], downward positive, shape ``F + X``;
        :math:`\mathrm{Im}\,\alpha(0) \le 0` (the force does positive work).
    """
    _check_finite(
        bending_stiffness=bending_stiffness, mass=mass, stiffness=stiffness, damping=damping
    )
    if bending_stiffness <= 0.0 or mass < 0.0 or stiffness < 0.0 or damping < 0.0:
        raise ValueError("winkler_beam_receptance needs EI > 0 and m, k, c >= 0.")
    f = _frequency_array(frequency)
    x_arr = np.asarray(x, dtype=float)
    omega = 2 * np.pi * f
    dynamic = stiffness + 1j * omega * damping - mass * omega**2
    if np.any(dynamic == 0.0):
        raise ValueError("Zero dynamic stiffness (k = 0 at f = 0, or an undamped cut-on).")
    lam = np.reshape(dynamic / bending_stiffness, f.shape + (1,) * x_arr.ndim)
    return _hetenyi_green(lam, x_arr) / bending_stiffness


def _double_beam_modal_stiffness(
    beam: DoubleBeam, omega: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    r"""lam_1, lam_2 (|lam_1| >= |lam_2|), q = b/EI2 and the pad stiffness kp = k1 + i omega c1.

    The lam_j are the eigenvalues of :math:`E^{-1/2}K(\omega)E^{-1/2}`, i.e.
    :math:`\det D = EI_1 EI_2(\xi^4 + \lambda_1)(\xi^4 + \lambda_2)`. The larger root comes
    from the quadratic formula with the sign that avoids cancellation, the smaller from the
    product, :math:`\lambda_1\lambda_2 = \det D(0)/(EI_1 EI_2)`, which is evaluated as
    :math:`k_p(z_1 + z_2) + z_1 z_2` (free-rail and slab-on-bearing dynamic stiffnesses
    :math:`z_1 = -m_1\omega^2`, :math:`z_2 = k_2 + i\omega c_2 - m_2\omega^2`).
    """
    ei1, ei2 = beam.rail_bending_stiffness, beam.slab_bending_stiffness
    kp = beam.pad_stiffness + 1j * omega * beam.pad_damping
    z1 = -beam.rail_mass * omega**2 + 0j
    z2 = beam.bearing_stiffness + 1j * omega * beam.bearing_damping - beam.slab_mass * omega**2
    p = (kp + z1) / ei1
    q = (kp + z2) / ei2
    product = (kp * (z1 + z2) + z1 * z2) / (ei1 * ei2)
    mean = 0.5 * (p + q)
    root = np.sqrt((0.5 * (p - q)) ** 2 + kp**2 / (ei1 * ei2))
    sign = np.where((np.conj(mean) * root).real >= 0.0, 1.0, -1.0)
    big = mean + sign * root
    if np.any(big == 0.0) or np.any(product == 0.0):
        raise ValueError(
            "The double beam has zero dynamic stiffness at xi = 0 (bearing_stiffness = 0 at "
            "f = 0, or an undamped cut-on frequency): the receptance is infinite."
        )
    return big, product / big, q, kp


def double_beam_receptance(
    beam: DoubleBeam,
    frequency: ArrayLike,
    x: ArrayLike = 0.0,
) -> DoubleBeamReceptance:
    r"""Receptances of the infinite double beam to a stationary harmonic force on the rail.

    At :math:`v = 0` the transfer functions depend on :math:`u = \xi^4` only:
    :math:`\det D = EI_1 EI_2(u + \lambda_1)(u + \lambda_2)`, so by partial fractions

    .. math::

        W_1 = \frac{u + q}{EI_1(u + \lambda_1)(u + \lambda_2)}
            = \sum_j \frac{A_j}{u + \lambda_j}, \quad
        A_1 = \frac{q - \lambda_1}{EI_1(\lambda_2 - \lambda_1)}, \quad
        A_2 = \frac{q - \lambda_2}{EI_1(\lambda_1 - \lambda_2)}, \\
        W_2 = \frac{k_p}{EI_1 EI_2(u + \lambda_1)(u + \lambda_2)}, \qquad
        q = \frac{k_p + k_2 + i\omega c_2 - m_2\omega^2}{EI_2},\ k_p = k_1 + i\omega c_1,

    and each :math:`1/(u + \lambda)` inverts to the unit-EI Hetényi beam with complex
    stiffness :math:`\lambda` (as in :func:`winkler_beam_receptance`). The eight poles
    :math:`\xi^4 = -\lambda_j` are thus found in closed form (no polynomial root finding).
    Where :math:`|\lambda_1 - \lambda_2| < 10^{-6}\,|\lambda_1|` (nearly coincident poles:
    the partial fractions cancel) the integral is evaluated by quadrature instead, as in
    :func:`moving_load_response`. The total force on the rigid ground per unit applied
    force is :math:`(k_2 + i\omega c_2) W_2(\xi = 0)`,

    .. math::

        T = \frac{(k_2 + i\omega c_2)\,k_p}{k_p(z_1 + z_2) + z_1 z_2}, \qquad
        z_1 = -m_1\omega^2,\ z_2 = k_2 + i\omega c_2 - m_2\omega^2,

    the force transmissibility of the per-metre two-mass system (rail on pad on slab on
    bearing); :math:`T(0) = 1`.

    Parameters
    ----------
    beam : DoubleBeam
        Track parameters.
    frequency : array_like
        Frequencies f [Hz], >= 0 (0 gives :func:`double_beam_static` per unit load);
        shape ``F``.
    x : array_like, optional
        Distances from the force [m]; shape ``X``.

    Returns
    -------
    DoubleBeamReceptance
        Complex rail and slab receptances [m/N] (shape ``F + X``) and ground force
        [N/N] (shape ``F``). For an undamped track above a cut-on frequency the result is
        the limit of vanishing damping (outgoing waves).

    Raises
    ------
    ValueError
        For negative or non-finite frequencies, or where the dynamic stiffness of the
        track at :math:`\xi = 0` vanishes (``bearing_stiffness = 0`` at f = 0, an undamped
        cut-on frequency).
    """
    f = _frequency_array(frequency)
    x_arr = np.asarray(x, dtype=float)
    if not np.all(np.isfinite(x_arr)):
        raise ValueError("x must be finite [m].")
    omega = 2 * np.pi * f.ravel()
    lam1, lam2, q, kp = _double_beam_modal_stiffness(beam, omega)
    ei1, ei2 = beam.rail_bending_stiffness, beam.slab_bending_stiffness
    bearing = beam.bearing_stiffness + 1j * omega * beam.bearing_damping
    ground = bearing * kp / (ei1 * ei2 * lam1 * lam2)

    gap = lam1 - lam2
    close = np.abs(gap) < _COINCIDENT_TOL * np.abs(lam1)
    safe_gap = np.where(close, 1.0, gap)
    xs = x_arr.ravel()[None, :]
    g1 = _hetenyi_green(lam1[:, None], xs)
    g2 = _hetenyi_green(lam2[:, None], xs)
    rail = ((q - lam2)[:, None] * g2 - (q - lam1)[:, None] * g1) / (ei1 * safe_gap[:, None])
    slab = (kp / (ei1 * ei2 * safe_gap))[:, None] * (g2 - g1)

    for i in np.flatnonzero(close):
        symbols = _double_beam_symbols(beam, 0.0, float(omega[i]), 1.0)

        def deflections(xi, symbols=symbols):
            nums, den = symbols(xi)
            return nums[:2], den

        poles = _poles(deflections(Polynomial([0.0, 1.0]))[1])
        rail[i], slab[i] = _quadrature(deflections, poles, xs[0], False, 1e-11, 50.0)

    shape = f.shape + x_arr.shape
    return DoubleBeamReceptance(
        frequency=f,
        x=x_arr,
        rail=rail.reshape(shape),
        slab=slab.reshape(shape),
        ground_force=ground.reshape(f.shape),
        quadrature=close.reshape(f.shape),
    )


def _search_grid(poles: np.ndarray) -> np.ndarray:
    """Symmetric grid through s = 0 resolving the shortest wave and the slowest decay."""
    size = np.abs(poles)
    step = 2 * np.pi / np.max(size) / 64
    half_length = min(12.0 / np.min(np.abs(poles.imag)), 2000.0 / np.min(size))
    n = min(int(np.ceil(half_length / step)), 200_000)
    return step * np.arange(-n, n + 1)


def max_response(beam: DoubleBeam, speed: float, load: float = 1.0) -> dict[str, float]:
    """Maxima over s of the steady-state response to a constant moving load.

    The maxima (largest downward deflection, largest sagging moment) are
    bracketed on a grid that resolves the shortest wavelength and spans a dozen
    decay lengths of the slowest-decaying wave, then refined with a bounded
    scalar optimiser (``scipy.optimize.minimize_scalar``) between the grid
    neighbours of the best point. The rail moment peaks in a cusp at s = 0,
    which is a grid point.

    Parameters
    ----------
    beam : DoubleBeam
        Track parameters.
    speed : float
        Load speed v [m/s].
    load : float, optional
        Load P, positive downward [N].

    Returns
    -------
    dict[str, float]
        ``rail_deflection``, ``slab_deflection`` [m], ``rail_moment``,
        ``slab_moment`` [N m], and for each the position of the maximum,
        ``<name>_position`` [m] (s < 0: behind the load).
    """
    from scipy import optimize  # here, not at the top (see _quadrature)

    _check_finite(speed=speed, load=load)
    symbols = _double_beam_symbols(beam, speed, 0.0, load)
    try:
        expansion = _pole_expansion(symbols)
    except _IllConditioned:
        poles = _poles(symbols(Polynomial([0.0, 1.0]))[1])

        def evaluate(s_values: np.ndarray) -> np.ndarray:
            return _quadrature(symbols, poles, np.atleast_1d(s_values), True, 1e-10, 50.0).real

        # Quadrature costs ~10 ms per point: bracket on +-2 of the longest wavelengths.
        half = 4 * np.pi / np.min(np.abs(poles))
        grid = np.linspace(-half, half, 81)
    else:

        def evaluate(s_values: np.ndarray) -> np.ndarray:
            return expansion(s_values).real

        grid = _search_grid(expansion.poles)
    values = evaluate(grid)
    out: dict[str, float] = {}
    for iq, name in enumerate(QUANTITIES):
        i = int(np.argmax(values[iq]))
        best_s, best = float(grid[i]), float(values[iq, i])
        if 0 < i < grid.size - 1:
            res = optimize.minimize_scalar(
                lambda x, iq=iq: -evaluate(np.array([x]))[iq, 0],
                bounds=(grid[i - 1], grid[i + 1]),
                method="bounded",
                options={"xatol": 1e-9 * (grid[1] - grid[0])},
            )
            if -res.fun > best:
                best_s, best = float(res.x), float(-res.fun)
        out[name] = best
        out[f"{name}_position"] = best_s
    return out


def critical_speeds(beam: DoubleBeam) -> np.ndarray:
    r"""Critical speeds of the undamped double beam under a constant moving load.

    The dispersion branches :math:`\omega_n(\xi)`, :math:`n = 1, 2`, are the
    square roots of the eigenvalues of :math:`M^{-1}K(\xi)` with
    :math:`K = [[EI_1\xi^4 + k_1, -k_1], [-k_1, EI_2\xi^4 + k_1 + k_2]]`,
    :math:`M = \mathrm{diag}(m_1, m_2)`. A constant load moving at :math:`v`
    resonates with the waves whose phase velocity :math:`\omega_n(\xi)/\xi`
    equals :math:`v` with zero group-velocity difference, i.e. at the local
    minima of the phase velocity over :math:`\xi > 0`. (The branches are
    sorted by frequency, so if they cross, as they can at k1 = 0, the kink of
    the upper branch at the crossing may also count as a minimum.)

    Each minimum is bracketed on 6001 points of :math:`\log\xi` over six decades
    around the track's length scales and refined by the vertex of the parabola
    through the three grid points: a smooth minimum to round-off (the Winkler
    limit to 1e-9 in the tests), a kink to the grid's resolution (about 1e-3).

    Parameters
    ----------
    beam : DoubleBeam
        Track parameters (dampers play no part); masses must be > 0.

    Returns
    -------
    numpy.ndarray
        Sorted critical speeds [m/s]; a branch without a minimum contributes
        nothing. For a single beam on a Winkler layer this is
        :math:`(4 k EI/m^2)^{1/4}`.
    """
    m1, m2 = beam.rail_mass, beam.slab_mass
    if m1 <= 0.0 or m2 <= 0.0:
        raise ValueError("critical_speeds needs rail_mass > 0 and slab_mass > 0.")
    ei1, ei2 = beam.rail_bending_stiffness, beam.slab_bending_stiffness
    k1, k2 = beam.pad_stiffness, beam.bearing_stiffness

    def phase_velocity(xi: np.ndarray, branch: int) -> np.ndarray:
        x4 = xi**4
        a = (ei1 * x4 + k1) / m1
        d = (ei2 * x4 + k1 + k2) / m2
        upper = 0.5 * (a + d) + np.sqrt(0.25 * (a - d) ** 2 + k1**2 / (m1 * m2))
        # lower = det / upper avoids cancellation; det expanded has no subtraction
        det = (ei1 * ei2 * x4**2 + (ei1 * (k1 + k2) + ei2 * k1) * x4 + k1 * k2) / (m1 * m2)
        lam = upper if branch == 1 else det / upper
        return np.sqrt(lam) / xi

    scales = [(k / ei) ** 0.25 for k in (k1, k2, k1 + k2) for ei in (ei1, ei2) if k > 0]
    if not scales:
        return np.empty(0)
    log_xi, h = np.linspace(np.log(min(scales) * 1e-3), np.log(max(scales) * 1e3), 6001,
                            retstep=True)  # fmt: skip
    found: list[float] = []
    for branch in (0, 1):
        c = phase_velocity(np.exp(log_xi), branch)
        for i in np.flatnonzero((c[1:-1] < c[:-2]) & (c[1:-1] <= c[2:])) + 1:
            # the vertex of the parabola through the three grid values (c[i] below its
            # left and not above its right neighbour, so the curvature is > 0 and the
            # step within h/2): its abscissa is off the minimum by O(h^2), so c there is
            # the minimum to O(h^4), 1e-10 here
            curvature = c[i - 1] - 2.0 * c[i] + c[i + 1]
            vertex = log_xi[i] + 0.5 * h * (c[i - 1] - c[i + 1]) / curvature
            found.append(float(min(phase_velocity(np.exp(np.array([vertex])), branch)[0], c[i])))
    return np.sort(np.asarray(found))


# --------------------------------------------------------------------------------------------
# Single beams
# --------------------------------------------------------------------------------------------


def winkler_beam_static(
    EI: float, k: float, P: float, x: ArrayLike
) -> tuple[np.ndarray, np.ndarray]:
    r"""Hetényi's infinite beam on a Winkler foundation under a point load [1]_.

    .. math::

        w(x) = \frac{P\beta}{2k} e^{-\beta|x|}(\cos\beta x + \sin\beta|x|), \qquad
        M(x) = \frac{P}{4\beta} e^{-\beta|x|}(\cos\beta x - \sin\beta|x|),

    with :math:`\beta = (k/4EI)^{1/4}` (|x| in the sine: the solution is even).

    Parameters
    ----------
    EI : float
        Bending stiffness [N m^2].
    k : float
        Foundation stiffness per length [N/m^2].
    P : float
        Load, positive downward [N].
    x : array_like
        Distance from the load [m].

    Returns
    -------
    deflection, moment : numpy.ndarray
        Deflection [m] (downward positive) and moment M = -EI w'' [N m].
    """
    if EI <= 0.0 or k <= 0.0:
        raise ValueError(f"winkler_beam_static needs EI > 0 and k > 0, got EI={EI}, k={k}.")
    x = np.abs(np.asarray(x, dtype=float))
    beta = (k / (4.0 * EI)) ** 0.25
    decay = np.exp(-beta * x)
    w = P * beta / (2.0 * k) * decay * (np.cos(beta * x) + np.sin(beta * x))
    m = P / (4.0 * beta) * decay * (np.cos(beta * x) - np.sin(beta * x))
    return w, m


def winkler_beam_steady(
    EI: float,
    m: float,
    k: float,
    c: float,
    v: float,
    P: float,
    s: ArrayLike,
    *,
    method: Method = "residue",
    epsrel: float = 1e-10,
    xi_max_factor: float = 50.0,
) -> tuple[np.ndarray, np.ndarray]:
    r"""Steady state of an infinite beam on a visco-elastic Winkler layer, moving load.

    :math:`W(\xi) = P / (EI\xi^4 - m v^2\xi^2 + k - i c v\xi)`, inverted as in
    :func:`moving_load_response` (same sign conventions, s = x - v t).

    Parameters
    ----------
    EI : float
        Bending stiffness [N m^2].
    m : float
        Mass per length [kg/m].
    k : float
        Foundation stiffness per length [N/m^2].
    c : float
        Foundation damping per length [N s/m^2].
    v : float
        Load speed [m/s]; if ``c == 0`` it must be below the critical speed
        :math:`(4kEI/m^2)^{1/4}`.
    P : float
        Load, positive downward [N].
    s : array_like
        Moving coordinate [m].
    method, epsrel, xi_max_factor
        As in :func:`moving_load_response`.

    Returns
    -------
    deflection, moment : numpy.ndarray
        Deflection [m] and moment M = -EI w'' [N m] along ``s``.
    """
    _check_finite(EI=EI, m=m, k=k, c=c, v=v, P=P)
    if EI <= 0.0 or m < 0.0 or k < 0.0 or c < 0.0:
        raise ValueError("winkler_beam_steady needs EI > 0 and m, k, c >= 0.")
    s_arr = np.atleast_1d(np.asarray(s, dtype=float))
    symbols = _single_beam_symbols(EI, m, k, c, v, 0.0, P)
    amp, _ = _inverse_transform(symbols, s_arr.ravel(), True, method, epsrel, xi_max_factor)
    w, moment = amp.real.reshape((2, *s_arr.shape))
    return w, moment


def simply_supported_moving_force(
    EI: float,
    m: float,
    L: float,
    v: float,
    P: float,
    x: ArrayLike,
    t: ArrayLike,
    n_modes: int = 200,
) -> np.ndarray:
    r"""Undamped simply supported beam crossed by a constant force (Fryba [3]_).

    .. math::

        w(x, t) = \sum_{n=1}^{N} \frac{2P}{mL}
            \frac{\sin(n\pi x/L)}{\omega_n^2 - \Omega_n^2}
            \left[\sin\Omega_n t - \frac{\Omega_n}{\omega_n}\sin\omega_n t\right],

    with :math:`\omega_n = (n\pi/L)^2\sqrt{EI/m}` and :math:`\Omega_n = n\pi v/L`;
    the force enters at x = 0 at t = 0 with the beam at rest, and the series
    holds while :math:`0 \le v t \le L`. At resonance (:math:`\Omega_n =
    \omega_n`) the term takes its limit
    :math:`(\sin\omega_n t/\omega_n - t\cos\omega_n t)/(2\omega_n)`.
    As :math:`v \to 0` it tends to the static deflection under a load at
    :math:`vt`, e.g. :math:`PL^3/48EI` at midspan.

    Parameters
    ----------
    EI : float
        Bending stiffness [N m^2].
    m : float
        Mass per length [kg/m].
    L : float
        Span [m].
    v : float
        Force speed [m/s], > 0.
    P : float
        Force, positive downward [N].
    x, t : array_like
        Positions [m] and times [s] (broadcast together).
    n_modes : int, optional
        Number of modes N.

    Returns
    -------
    numpy.ndarray
        Deflection [m], positive downward, with the broadcast shape of x and t.
    """
    _check_finite(EI=EI, m=m, L=L, v=v, P=P)
    if EI <= 0 or m <= 0 or L <= 0 or v <= 0 or n_modes < 1:
        raise ValueError("simply_supported_moving_force needs EI, m, L, v > 0 and n_modes >= 1.")
    x, t = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(t, dtype=float))
    if np.any(t < 0) or np.any(v * t > L * (1 + 1e-12)):
        raise ValueError("The series holds only while the force is on the span: 0 <= v t <= L.")
    n = np.arange(1, n_modes + 1).reshape((-1,) + (1,) * x.ndim)
    wn = (n * np.pi / L) ** 2 * np.sqrt(EI / m)
    forcing = n * np.pi * v / L
    gap = wn**2 - forcing**2
    resonant = np.abs(wn - forcing) < 1e-9 * wn
    safe_gap = np.where(resonant, 1.0, gap)
    regular = (np.sin(forcing * t) - forcing / wn * np.sin(wn * t)) / safe_gap
    limit = (np.sin(wn * t) / wn - t * np.cos(wn * t)) / (2 * wn)
    terms = np.where(resonant, limit, regular) * np.sin(n * np.pi * x / L)
    return 2 * P / (m * L) * terms.sum(axis=0)
