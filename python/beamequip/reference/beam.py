"""A uniform Euler–Bernoulli beam on one of four supports (the paper's §1: pinned-pinned),
the twin of the core's ``beam.cpp`` (the same formulas: docs/derivation.md, Part V)."""

from __future__ import annotations

import math
import sys
from typing import Any

import numpy as np

from . import _validate as _v
from ._constants import NEAR_CLAMPED_END, NEAR_PINNED_END
from .structure import Structure

__all__ = ["SUPPORTS", "Beam"]

SUPPORTS: tuple[str, ...] = ("pinned-pinned", "clamped-clamped", "clamped-pinned", "clamped-free")
"""The support cases, the first-named end at x = 0."""

# the asymptotic root (i + offset) pi of each case clamped at x = 0
_OFFSET = {"clamped-clamped": 0.5, "clamped-free": -0.5, "clamped-pinned": 0.25}


def _sech(z: float) -> float:
    e = math.exp(-z)
    return 2.0 * e / (1.0 + e * e)


def _characteristic(supports: str, z: float) -> tuple[float, float]:
    """f(z) and f'(z) of the characteristic equation in a form bounded for every z (cosh z
    divided out): cos z - sech z, cos z + sech z, sin z - cos z tanh z."""
    c, s, h, t = math.cos(z), math.sin(z), _sech(z), math.tanh(z)
    if supports == "clamped-clamped":
        return c - h, -s + h * t
    if supports == "clamped-free":
        return c + h, -s - h * t
    return s - c * t, c + s * t - c * h * h


def _clamped_root(supports: str, i: int) -> float:
    """β_i L by Newton's method from the asymptotic root (within e^{-z} of it)."""
    z = (i + _OFFSET[supports]) * math.pi
    for _ in range(100):
        f, df = _characteristic(supports, z)
        dz = f / df
        z -= dz
        if abs(dz) <= 4.0 * sys.float_info.epsilon * z:
            break
    return z


_Mode = tuple[float, float, float, float, float, float, float]


def _clamped_mode(supports: str, i: int) -> _Mode:
    """(z, σ, a, b, mirror, A, B) of mode i clamped at x = 0: (ρA L)^{1/2} φ(x) = a e^{-βx} +
    b e^{-β(L-x)} - cos βx + σ sin βx, with σ and b = (1 - σ) e^z / 2 written in E = e^{-z};
    mirror = (-1)^(i+1) on a clamped-clamped beam (φ(L - x) = mirror φ(x)), else 0; on a
    clamped-pinned beam (ρA L)^{1/2} φ = A sin t + B sinh t about the pinned end, t = β(L - x),
    A and B from the exponential form's slope and third derivative there (φ = φ″ = 0 at a pin
    leaves the sine and the sinh: β(A + B) and β³(B - A) are -φ′ and -φ‴ at x = L), else
    A = B = 0."""
    z = _clamped_root(supports, i)
    E, c, s = math.exp(-z), math.cos(z), math.sin(z)
    if supports == "clamped-free":
        D = 1.0 + E * E + 2.0 * E * c
        sigma = (1.0 - E * E - 2.0 * E * s) / D
        one_minus_sigma_ez = 2.0 * (E + c + s) / D
    else:
        D = 1.0 - E * E - 2.0 * E * s
        sigma = (1.0 + E * E - 2.0 * E * c) / D
        one_minus_sigma_ez = 2.0 * (c - s - E) / D
    mirror = (1.0 if i % 2 == 1 else -1.0) if supports == "clamped-clamped" else 0.0
    a, b = 0.5 * (1.0 + sigma), 0.5 * one_minus_sigma_ez
    A = B = 0.0
    if supports == "clamped-pinned":
        A = -(s + sigma * c)
        B = a * E - b
    return z, sigma, a, b, mirror, A, B


# 1 / (4k + 3)!, k = 0..4: sinh t - sin t = 2 Σ t^(4k+3) / (4k+3)!, the rest below t^23 / 23!
_SINH_SIN = tuple(1.0 / math.factorial(4 * k + 3) for k in range(5))


def _near_clamped_end(sigma: float, t: np.ndarray) -> np.ndarray:
    """cosh t - cos t - σ (sinh t - sin t) without cancellation for t <= 1: the first as
    2 (sinh²(t/2) + sin²(t/2)), the second by its series (an independent form of the core's,
    which takes both by their series)."""
    h = 0.5 * t
    cosh_cos = 2.0 * (np.sinh(h) ** 2 + np.sin(h) ** 2)
    t4 = t**4
    series = np.zeros_like(t)
    for c in reversed(_SINH_SIN):
        series = series * t4 + c
    return cosh_cos - sigma * 2.0 * t**3 * series


def _clamped_value(mode: _Mode, xi: Any, xi_far: Any) -> Any:
    """(ρA L)^{1/2} φ at xi = x/L (a float or an array); xi_far = (L - x)/L, formed from L - x
    (exact for x >= L/2) so that it keeps its digits next to x = L."""
    z, sigma, a, b, mirror, A, B = mode
    bx = z * np.asarray(xi, dtype=np.float64)
    far = z * np.asarray(xi_far, dtype=np.float64)
    out = a * np.exp(-bx) + b * np.exp(-(z - bx)) - np.cos(bx) + sigma * np.sin(bx)
    near = bx <= NEAR_CLAMPED_END
    out = np.where(near, _near_clamped_end(sigma, np.minimum(bx, NEAR_CLAMPED_END)), out)
    if mirror != 0.0:
        near_far = (far <= NEAR_CLAMPED_END) & ~near
        tail = mirror * _near_clamped_end(sigma, np.minimum(far, NEAR_CLAMPED_END))
        out = np.where(near_far, tail, out)
    if A != 0.0:
        t = np.minimum(far, NEAR_PINNED_END)
        out = np.where((far <= NEAR_PINNED_END) & ~near, A * np.sin(t) + B * np.sinh(t), out)
    return out


def _pinned_sine(i: Any, x: Any, length: float) -> Any:
    """sin(iπx/L) of a pinned-pinned beam from the nearer end: for x > L/2 as
    (-1)^(i+1) sin(iπ(L - x)/L), L - x exact there, so that φ keeps its digits next to x = L
    (the direct form holds it to eps L/(L - x) relative only)."""
    i = np.asarray(i, dtype=np.float64)
    x = np.asarray(x, dtype=np.float64)
    sign = np.where(np.mod(i, 2.0) == 1.0, 1.0, -1.0)
    far = sign * np.sin(i * math.pi * ((length - x) / length))
    return np.where(x > 0.5 * length, far, np.sin(i * math.pi * x / length))


class Beam(Structure):
    r"""Uniform Euler–Bernoulli beam on one of four supports.

    Parameters
    ----------
    EI : float
        Bending stiffness [force · length²], > 0 and finite.
    rhoA : float
        Mass per unit length [mass / length], > 0 and finite.
    L : float
        Span [length], > 0 and finite.
    supports : {"pinned-pinned", "clamped-clamped", "clamped-pinned", "clamped-free"}
        The supports, the first-named end at x = 0 (default: the paper's simply supported
        beam).

    Notes
    -----
    :math:`\Omega_i = (\beta_i L)^2/L^2\sqrt{EI/\rho A}` with :math:`\beta_i L` the i-th root
    of the characteristic equation (pinned-pinned: :math:`i\pi`). The mass-normalized modes
    are :math:`\varphi_i(x) = \sqrt{2/(\rho A L)}\,\sin(i\pi x/L)` (pinned-pinned) and
    :math:`(\rho A L)^{-1/2}[\cosh\beta x - \cos\beta x - \sigma_i(\sinh\beta x -
    \sin\beta x)]` (clamped at x = 0) in its decaying-exponential form, so that
    :math:`M_{ij} = \delta_{ij}` and :math:`K_{ij} = \Omega_i^2\delta_{ij}` (Eq. 1.2).
    """

    __slots__ = ("_EI", "_rhoA", "_L", "_amp", "_wave", "_supports")

    def __init__(self, EI: float, rhoA: float, L: float, supports: str = "pinned-pinned") -> None:
        if not isinstance(supports, str) or supports not in SUPPORTS:
            listed = ", ".join(repr(v) for v in SUPPORTS)
            shown = f"'{supports}'" if isinstance(supports, str) else repr(supports)
            _v.fail("supports", f"one of {listed}", shown)
        self._supports = supports
        self._EI = _v.positive("EI", EI)
        self._rhoA = _v.positive("rhoA", rhoA)
        self._L = _v.positive("L", L)
        self._amp = math.sqrt(2.0 / (self._rhoA * self._L))
        self._wave = math.sqrt(self._EI / self._rhoA)
        w1 = self.frequency(1)
        if not (math.isfinite(w1) and w1 > 0.0 and math.isfinite(self._amp) and self._amp > 0.0):
            omega1 = (
                "Omega_1 = (pi/L)^2 sqrt(EI/rhoA)"
                if supports == "pinned-pinned"
                else "Omega_1 = (beta_1 L/L)^2 sqrt(EI/rhoA)"
            )
            _v.fail(
                "EI",
                f"such that {omega1} and sqrt(2/(rhoA L)) are positive and finite (got "
                f"Omega_1 = {_v.fmt(w1)})",
                self._EI,
            )

    @property
    def EI(self) -> float:
        """Bending stiffness [force · length²]."""
        return self._EI

    @property
    def rhoA(self) -> float:
        """Mass per unit length [mass / length]."""
        return self._rhoA

    @property
    def L(self) -> float:
        """Span [length]."""
        return self._L

    @property
    def supports(self) -> str:
        """The support case ("pinned-pinned", ...)."""
        return self._supports

    @property
    def mode_count(self) -> int | None:
        """None: every mode number exists."""
        return None

    def _root(self, i: int) -> float:
        return (
            i * math.pi if self._supports == "pinned-pinned" else _clamped_root(self._supports, i)
        )

    def frequency(self, i: int) -> float:
        """Ω_i = (β_i L/L)² sqrt(EI/ρA) [rad/s]."""
        k = self._root(i) / self._L
        return k * k * self._wave

    def frequencies(self, n: int) -> np.ndarray:
        r"""Angular frequencies :math:`\Omega_i = (\beta_i L/L)^2\sqrt{EI/\rho A}`, i = 1..n.

        Parameters
        ----------
        n : int
            Number of modes, >= 1.

        Returns
        -------
        ndarray, shape (n,)
            :math:`\Omega_1 .. \Omega_n` [rad/s].
        """
        n = _v.integer_at_least("n", n, 1)
        if self._supports == "pinned-pinned":
            i = np.arange(1, n + 1, dtype=np.float64)
            return (i * math.pi / self._L) ** 2 * self._wave
        return np.array([self.frequency(i) for i in range(1, n + 1)], dtype=np.float64)

    def check_point(self, name: str, x: Any, item: int | None = None) -> float:
        """A coordinate in [0, L]; a point name is refused."""
        rng = f"in [0, L] = [0, {_v.fmt(self._L)}]"
        if isinstance(x, str):
            _v.fail(
                name,
                f"a coordinate {rng} (a named point needs a ModalStructure)",
                f"'{x}'",
                item=item,
            )
        v = _v.as_float(name, x)
        if not (math.isfinite(v) and 0.0 <= v <= self._L):
            _v.fail(name, rng, v, item=item)
        return v

    def _unit_shapes(self, n: int, xs: float) -> np.ndarray:
        """(φ_1 .. φ_n) at one checked coordinate."""
        if self._supports == "pinned-pinned":
            i = np.arange(1, n + 1, dtype=np.float64)
            return np.asarray(self._amp * _pinned_sine(i, xs, self._L))
        scale = 1.0 / math.sqrt(self._rhoA * self._L)
        return np.array(
            [
                scale
                * float(
                    _clamped_value(
                        _clamped_mode(self._supports, i), xs / self._L, (self._L - xs) / self._L
                    )
                )
                for i in range(1, n + 1)
            ],
            dtype=np.float64,
        )

    def mode_shape(self, i: int, x: Any) -> float | np.ndarray:
        r"""Mass-normalized mode :math:`\varphi_i(x)`.

        Parameters
        ----------
        i : int
            Mode number, >= 1.
        x : float or array_like
            Position(s) [length], each in [0, L].

        Returns
        -------
        float or ndarray
            :math:`\varphi_i(x)` [1/sqrt(mass)]; a float for scalar ``x``,
            an array of the shape of ``x`` otherwise.
        """
        i = _v.integer_at_least("i", i, 1)
        if isinstance(x, str) or np.ndim(x) == 0:
            xs = self.check_point("x", x)
            if self._supports == "pinned-pinned":
                return self._amp * float(_pinned_sine(i, xs, self._L))
            mode = _clamped_mode(self._supports, i)
            value = _clamped_value(mode, xs / self._L, (self._L - xs) / self._L)
            return float(value) / math.sqrt(self._rhoA * self._L)
        xa = _v.in_beam_array("x", x, self._L)
        if self._supports == "pinned-pinned":
            return np.asarray(self._amp * _pinned_sine(i, xa, self._L))
        mode = _clamped_mode(self._supports, i)
        value = _clamped_value(mode, xa / self._L, (self._L - xa) / self._L)
        return value / math.sqrt(self._rhoA * self._L)

    def mode_shapes(self, n: int, x: Any) -> np.ndarray:
        r"""All modes at one point: :math:`(\varphi_1(x), .., \varphi_n(x))`.

        Parameters
        ----------
        n : int
            Number of modes, >= 1.
        x : float
            Position [length] in [0, L].

        Returns
        -------
        ndarray, shape (n,)
            [1/sqrt(mass)].
        """
        n = _v.integer_at_least("n", n, 1)
        return self._unit_shapes(n, self.check_point("x", x))

    def mode_amplitude(self, i: int) -> float:
        """The interior amplitude of every mode, sqrt(2/(ρA L)) [1/sqrt(mass)] (the largest
        |φ_i| of a pinned-pinned beam)."""
        return self._amp

    def nodes(self, i: int) -> list[float]:
        """The nodes of mode i, ascending: every x in [0, L] with φ_i(x) = 0 (the pinned and
        clamped ends and the i - 1 interior zeros, to machine precision)."""
        i = _v.integer_at_least("i", i, 1)
        if self._supports == "pinned-pinned":
            return [k * self._L / i for k in range(i + 1)]
        mode = _clamped_mode(self._supports, i)
        out = [0.0]
        cells = 8 * (i + 1)
        lo, f_lo = 0.0, 0.0
        for k in range(1, cells):
            xi = k / cells
            f = float(_clamped_value(mode, xi, 1.0 - xi))
            if f == 0.0:
                out.append(xi * self._L)
            if k > 1 and ((f_lo < 0.0 < f) or (f < 0.0 < f_lo)):
                a, b, fa = lo, xi, f_lo
                for _ in range(200):
                    mid = 0.5 * (a + b)
                    if mid <= a or mid >= b:
                        break
                    fm = float(_clamped_value(mode, mid, 1.0 - mid))
                    if fm == 0.0:
                        a = b = mid
                        break
                    if (fm < 0.0) == (fa < 0.0):
                        a, fa = mid, fm
                    else:
                        b = mid
                out.append(0.5 * (a + b) * self._L)
            lo, f_lo = xi, f
        if self._supports != "clamped-free":
            out.append(self._L)
        return out

    def _tuned_mass(self, l: int, x: Any, mass_ratio: float) -> float:
        """γ/φ_l(x)²; on the simply supported beam in the paper's form γρAL/(2 sin²(lπx/L))."""
        if self._supports != "pinned-pinned":
            return super()._tuned_mass(l, x, mass_ratio)
        s = float(_pinned_sine(l, self.check_point("x", x), self._L))
        return mass_ratio * self._rhoA * self._L / (2.0 * s * s)

    def _units_hint(self) -> str:
        return (
            "EI, rhoA and L must be in one consistent system, e.g. N*m^2, kg/m and m, or "
            "lb*in^2, lb*s^2/in^2 and in"
        )

    def __repr__(self) -> str:
        extra = "" if self._supports == "pinned-pinned" else f", supports={self._supports!r}"
        return f"Beam(EI={self._EI!r}, rhoA={self._rhoA!r}, L={self._L!r}{extra})"
