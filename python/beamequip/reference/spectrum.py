r"""Exact response spectrum of a piecewise-linear force history (issue 4, §4).

The spectrum "describing the impact force" is that of the unit-mass
oscillator

.. math::  \ddot x + 2\xi\omega\dot x + \omega^2 x = p(t), \qquad x(0)=\dot x(0)=0,

(``docs/derivation.md`` Part I §7; :math:`S_D` has units of force·time², and
:math:`\varphi_i(x_p)\varphi_i(x_r)` [1/mass] turns it into a displacement).
For the piecewise-linear :class:`~beamequip.reference.ImpactLoad` the
response over each segment is known in closed form, so the spectrum is
computed by an exact step recurrence over the load's knots (no time-stepping
integrator), and the peaks are located exactly:

* extrema of :math:`\dot x` lie where :math:`\ddot x = 0`; on a linear-load
  segment :math:`\ddot x` is a pure damped sinusoid, whose zeros are known
  analytically, and only the first two zeros of a segment can hold the
  segment's largest :math:`|\dot x|` (the extrema of a damped sinusoid
  decrease in magnitude);
* extrema of :math:`x` lie where :math:`\dot x = B + y'(\tau) = 0`; between
  two consecutive zeros of :math:`\ddot x` (known analytically) the function
  :math:`\dot x` is monotone, so each such bracket holds at most one root, found
  by a bracketed (safeguarded) Newton iteration to round-off;
* after the load the motion is a free damped vibration: for ξ = 0 the peak is
  the amplitude :math:`\sqrt{x^2 + (\dot x/\omega)^2}`, for ξ > 0 the first
  extremum after the end (found analytically) is the largest.

The derivation is in ``docs/derivation.md (Part III)`` §1.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from . import _validate as _v

__all__ = ["ResponseSpectrum", "response_spectrum"]

_EPS = np.finfo(np.float64).eps
# largest number of (omega, bracket) pairs handled at once in the root search
_CHUNK = 1 << 21


def _ro(a: np.ndarray) -> np.ndarray:
    a = np.array(a, dtype=np.float64)
    a.flags.writeable = False
    return a


class ResponseSpectrum:
    r"""Peaks of the unit-mass oscillator under p(t), one per frequency.

    Attributes
    ----------
    omega : ndarray
        Oscillator frequencies ω [rad/s].
    SD : ndarray
        Peak :math:`|x|` [force·time²] (per unit mass).
    SV : ndarray
        Peak relative velocity :math:`|\dot x|` [force·time].
    PSV : ndarray
        Pseudo-velocity ω·SD.
    PSA : ndarray
        Pseudo-acceleration ω²·SD.
    damping_ratio : float
        ξ of the oscillator.
    residual : bool
        True: the peaks are those of the free vibration after the load ends
        (t >= t_last) only; False: over the whole history t >= 0.
    """

    __slots__ = ("_w", "_sd", "_sv", "_xi", "_res")

    def __init__(self, omega: Any, SD: Any, SV: Any, damping_ratio: float, residual: bool):
        self._w = _ro(omega)
        self._sd = _ro(SD)
        self._sv = _ro(SV)
        self._xi = float(damping_ratio)
        self._res = bool(residual)

    @property
    def omega(self) -> np.ndarray:
        """Frequencies ω [rad/s]."""
        return self._w

    @property
    def SD(self) -> np.ndarray:
        """Spectral displacement, peak |x|."""
        return self._sd

    @property
    def SV(self) -> np.ndarray:
        """Relative-velocity spectrum, peak |x'|."""
        return self._sv

    @property
    def PSV(self) -> np.ndarray:
        """Pseudo-velocity ω·SD (Eq. 4.1.6)."""
        return _ro(self._w * self._sd)

    @property
    def PSA(self) -> np.ndarray:
        """Pseudo-acceleration ω²·SD (Eq. 4.1.6)."""
        return _ro(self._w * self._w * self._sd)

    @property
    def damping_ratio(self) -> float:
        """ξ."""
        return self._xi

    @property
    def residual(self) -> bool:
        """True for the spectrum of the free vibration after the load."""
        return self._res

    def __repr__(self) -> str:
        return (
            f"ResponseSpectrum(n={self._w.size}, damping_ratio={self._xi!r}, "
            f"residual={self._res!r})"
        )


# ---------------------------------------------------------------------- helpers
def _deriv(c1: Any, c2: Any, sig: Any, wd: Any) -> tuple[Any, Any]:
    r"""Coefficients of f' for :math:`f = e^{-\sigma\tau}(c_1\cos\omega_d\tau + c_2\sin\omega_d\tau)`."""
    return -sig * c1 + wd * c2, -sig * c2 - wd * c1


def _damped(c1: Any, c2: Any, sig: Any, wd: Any, tau: Any) -> Any:
    """Evaluate e^{-sig tau}(c1 cos(wd tau) + c2 sin(wd tau))."""
    ph = wd * tau
    return np.exp(-sig * tau) * (c1 * np.cos(ph) + c2 * np.sin(ph))


def _first_zero(q1: Any, q2: Any, wd: Any) -> Any:
    r"""Smallest τ >= 0 with :math:`q_1\cos\omega_d\tau + q_2\sin\omega_d\tau = 0`.

    The sinusoid is :math:`Q\cos(\omega_d\tau - \phi)`, φ = atan2(q2, q1), whose
    zeros are :math:`\omega_d\tau = \phi + \pi/2 + n\pi`; they are π/ω_d apart.
    """
    phase = np.mod(np.arctan2(q2, q1) + 0.5 * math.pi, math.pi)
    return phase / wd


def _segment_peaks(
    x0: Any, v0: Any, a: float, b: float, h: float, w: np.ndarray, xi: float
) -> tuple[Any, Any, Any, Any]:
    r"""Exact state at the end of one linear-load segment and its peaks.

    On the segment p(t_k + τ) = a + bτ, 0 <= τ <= h, the solution is
    :math:`x = A + B\tau + y(\tau)` with the particular part
    :math:`A = a/\omega^2 - 2\xi b/\omega^3`, :math:`B = b/\omega^2` and the free
    vibration :math:`y` with :math:`y(0) = x_0 - A`, :math:`y'(0) = v_0 - B`.

    Returns (x(h), v(h), max|x| on [0, h], max|x'| on [0, h]), vectorized over w.
    """
    w2 = w * w
    sig = xi * w
    wd = w * math.sqrt(1.0 - xi * xi)
    B = b / w2
    A = a / w2 - 2.0 * xi * b / (w2 * w)
    y0 = x0 - A
    yv0 = v0 - B
    c1, c2 = y0, (yv0 + sig * y0) / wd  # y
    d1, d2 = _deriv(c1, c2, sig, wd)  # y'
    e1, e2 = _deriv(d1, d2, sig, wd)  # y'' (= x'')
    xh = A + B * h + _damped(c1, c2, sig, wd, h)
    vh = B + _damped(d1, d2, sig, wd, h)
    sd = np.maximum(np.abs(x0), np.abs(xh))
    sv = np.maximum(np.abs(v0), np.abs(vh))

    # --- velocity: x' = B + y'; its extrema are the zeros of y'' (analytic).
    # The extrema of the damped sinusoid y' alternate in sign with
    # non-increasing magnitude, so the first maximum and the first minimum in
    # (0, h) -- the first two zeros of y'' -- bound B + y' from above and below.
    z0 = _first_zero(e1, e2, wd)
    half = math.pi / wd
    for tz in (z0, z0 + half):
        inside = tz < h
        if inside.any():
            vz = B + _damped(d1, d2, sig, wd, np.where(inside, tz, 0.0))
            sv = np.where(inside, np.maximum(sv, np.abs(vz)), sv)

    # --- displacement: extrema where F = B + y' = 0. Between consecutive zeros
    # of y'' (z0 + j pi/wd) F is monotone: at most one root per bracket.
    nz = np.where(z0 < h, np.ceil((h - z0) / half), 0.0)  # zeros of y'' in [0, h)
    nz = nz.astype(np.int64)
    nb = nz + 1  # brackets per omega
    idx_all = np.arange(w.size)
    start = 0
    cum = np.cumsum(nb)
    while start < w.size:
        base = cum[start - 1] if start else 0
        stop = int(np.searchsorted(cum, base + _CHUNK, side="right"))
        stop = max(stop, start + 1)
        sel = idx_all[start:stop]
        cnt = nb[sel]
        owner = np.repeat(sel, cnt)
        offs = np.concatenate(([0], np.cumsum(cnt)[:-1]))
        j = np.arange(int(cnt.sum())) - np.repeat(offs, cnt)
        hq = half[owner]
        zq = z0[owner]
        lo = np.where(j == 0, 0.0, zq + (j - 1) * hq)
        hi = np.where(j == nz[owner], h, np.minimum(zq + j * hq, h))
        lo = np.minimum(lo, h)
        sd_sel = _bracket_roots(
            lo,
            hi,
            B[owner],
            A[owner],
            c1[owner],
            c2[owner],
            d1[owner],
            d2[owner],
            e1[owner],
            e2[owner],
            sig[owner],
            wd[owner],
            h,
        )
        # reduce per omega
        best = np.zeros(w.size)
        np.maximum.at(best, owner, sd_sel)
        sd = np.maximum(sd, best)
        start = stop
    return xh, vh, sd, sv


def _bracket_roots(
    lo: Any,
    hi: Any,
    B: Any,
    A: Any,
    c1: Any,
    c2: Any,
    d1: Any,
    d2: Any,
    e1: Any,
    e2: Any,
    sig: Any,
    wd: Any,
    h: float,
) -> Any:
    r"""|x| at the root of F = B + y' in each bracket [lo, hi] (0 where none).

    F is monotone on every bracket (its derivative y'' keeps one sign between
    consecutive zeros), so a root exists iff F changes sign and it is unique.
    A Newton step is taken when it stays inside the current bracket, a
    bisection otherwise; the bracket shrinks every iteration, so the iteration
    converges, and near the root it is Newton's (quadratic). It stops when the
    step is below a few ulps of h. An error δτ in the root changes the peak
    by :math:`|x''|\delta\tau^2/2` only, i.e. by round-off.
    """
    F = lambda t: B + _damped(d1, d2, sig, wd, t)  # noqa: E731
    flo = F(lo)
    fhi = F(hi)
    has = (np.sign(flo) != np.sign(fhi)) | (flo == 0.0) | (fhi == 0.0)
    has &= hi > lo
    out = np.zeros(lo.size)
    if not has.any():
        return out
    k = np.flatnonzero(has)
    lo, hi, flo = lo[k], hi[k], flo[k]
    B, A, c1, c2, d1, d2, e1, e2, sig, wd = (
        B[k],
        A[k],
        c1[k],
        c2[k],
        d1[k],
        d2[k],
        e1[k],
        e2[k],
        sig[k],
        wd[k],
    )
    fl = B + _damped(d1, d2, sig, wd, lo)
    fh = B + _damped(d1, d2, sig, wd, hi)
    # start from the secant (regula falsi) point
    den = fh - fl
    t = np.where(den != 0.0, lo - fl * (hi - lo) / np.where(den != 0.0, den, 1.0), 0.5 * (lo + hi))
    t = np.clip(t, lo, hi)
    tol = 4.0 * _EPS * max(h, 1e-300)
    active = np.ones(t.size, dtype=bool)
    slo = np.sign(fl)
    for _ in range(200):
        ia = np.flatnonzero(active)
        if ia.size == 0:
            break
        ta = t[ia]
        f = B[ia] + _damped(d1[ia], d2[ia], sig[ia], wd[ia], ta)
        fp = _damped(e1[ia], e2[ia], sig[ia], wd[ia], ta)
        same = np.sign(f) == slo[ia]
        lo[ia] = np.where(same, ta, lo[ia])
        hi[ia] = np.where(same, hi[ia], ta)
        with np.errstate(divide="ignore", invalid="ignore"):
            tn = ta - f / fp
        ok = np.isfinite(tn) & (tn > lo[ia]) & (tn < hi[ia])
        tn = np.where(ok, tn, 0.5 * (lo[ia] + hi[ia]))
        conv = (np.abs(tn - ta) <= tol) | (hi[ia] - lo[ia] <= tol) | (f == 0.0)
        t[ia] = np.where(f == 0.0, ta, tn)
        active[ia[conv]] = False
    x = A + B * t + _damped(c1, c2, sig, wd, t)
    out[k] = np.abs(x)
    return out


def _free_peaks(x: Any, v: Any, w: np.ndarray, xi: float) -> tuple[Any, Any]:
    r"""Peaks of the free vibration from (x, v) for τ >= 0 (p = 0).

    ξ = 0: the amplitudes :math:`\sqrt{x^2 + (v/\omega)^2}` and
    :math:`\sqrt{v^2 + \omega^2 x^2}`. ξ > 0: the free motion and its
    derivative are damped sinusoids whose extrema (the zeros of the next
    derivative, π/ω_d apart) shrink by :math:`e^{-\xi\omega\pi/\omega_d}` from
    one to the next, so the largest magnitude over τ >= 0 is at τ = 0 or at
    the first extremum after it.
    """
    if xi == 0.0:
        return np.hypot(x, v / w), np.hypot(v, w * x)
    sig = xi * w
    wd = w * math.sqrt(1.0 - xi * xi)
    c1, c2 = x, (v + sig * x) / wd
    d1, d2 = _deriv(c1, c2, sig, wd)
    e1, e2 = _deriv(d1, d2, sig, wd)
    half = math.pi / wd
    tx = _first_zero(d1, d2, wd)
    tv = _first_zero(e1, e2, wd)
    sd = np.abs(x)
    sv = np.abs(v)
    for k in (0.0, 1.0):  # the second one only guards a root rounded to tau ~ 0
        sd = np.maximum(sd, np.abs(_damped(c1, c2, sig, wd, tx + k * half)))
        sv = np.maximum(sv, np.abs(_damped(d1, d2, sig, wd, tv + k * half)))
    return sd, sv


def _state_at_end(
    times: np.ndarray, values: np.ndarray, w: np.ndarray, xi: float
) -> tuple[Any, Any, Any, Any]:
    """Run the exact recurrence over all segments; (x, v, SD, SV) at t_last."""
    x = np.zeros(w.size)
    v = np.zeros(w.size)
    sd = np.zeros(w.size)
    sv = np.zeros(w.size)
    for k in range(times.size - 1):
        h = float(times[k + 1] - times[k])
        a = float(values[k])
        b = float(values[k + 1] - values[k]) / h
        x, v, sdk, svk = _segment_peaks(x, v, a, b, h, w, xi)
        sd = np.maximum(sd, sdk)
        sv = np.maximum(sv, svk)
    return x, v, sd, sv


def response_spectrum(
    load: Any, omega: Any, damping_ratio: float, residual: bool = False, threads: int = 1
) -> ResponseSpectrum:
    r"""Exact response spectrum of a piecewise-linear load (unit-mass oscillator).

    Parameters
    ----------
    load : ImpactLoad
        p(t) (only ``times`` and ``values`` are used; p = 0 before the first
        and after the last knot).
    omega : float or array_like
        Oscillator frequencies ω [rad/s], each positive and finite.
    damping_ratio : float
        ξ in [0, 1) (under-damped oscillators).
    residual : bool, optional
        False (default): peaks over the whole history t >= 0, the free
        vibration after the load included. True: peaks of the free vibration
        alone (t >= t_last), the "residual spectrum".
    threads : int, optional
        Accepted for the core's signature (>= 0); the reference is vectorized over the
        frequencies on one thread.

    Returns
    -------
    ResponseSpectrum
        Arrays of omega's length (one entry for a scalar).
    """
    times = getattr(load, "times", None)
    values = getattr(load, "values", None)
    if times is None or values is None:
        raise TypeError(f"load must be an ImpactLoad, got {type(load).__name__}")
    times = np.asarray(times, dtype=np.float64)
    values = np.asarray(values, dtype=np.float64)
    w = np.atleast_1d(_v.finite_array("omega", omega)).astype(np.float64)
    if w.ndim != 1:  # as the core: a spectrum is a function of one frequency axis
        _v.fail("omega", "a one-dimensional array", f"shape {w.shape}")
    if w.size == 0:
        _v.fail("omega", "a non-empty array", "an empty array")
    shape = w.shape
    bad = ~(w > 0.0)
    if bad.any():
        _v.fail("omega", "positive and finite", w[np.flatnonzero(bad)[0]])
    xi = _v.finite("damping_ratio", damping_ratio)
    if not (0.0 <= xi < 1.0):
        _v.fail("damping_ratio", "in [0, 1)", xi)
    if not isinstance(residual, (bool, np.bool_)):
        raise TypeError(f"residual must be a bool, got {residual!r}")
    if int(threads) != threads or threads < 0:
        raise ValueError(f"threads must be >= 0 (0: all hardware threads), got {_v.fmt(threads)}")
    x, v, sd, sv = _state_at_end(times, values, w, xi)
    sdr, svr = _free_peaks(x, v, w, xi)
    if residual:
        sd, sv = sdr, svr
    else:
        sd = np.maximum(sd, sdr)
        sv = np.maximum(sv, svr)
    return ResponseSpectrum(
        w.reshape(shape), sd.reshape(shape), sv.reshape(shape), xi, bool(residual)
    )
