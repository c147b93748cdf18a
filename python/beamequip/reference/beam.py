"""The simply supported uniform Euler–Bernoulli beam (the paper's §1)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from . import _validate as _v
from ._constants import NODE_TOLERANCE

__all__ = ["Beam"]


class Beam:
    r"""Simply supported uniform Euler–Bernoulli beam.

    Parameters
    ----------
    EI : float
        Bending stiffness [force · length²], > 0 and finite.
    rhoA : float
        Mass per unit length [mass / length], > 0 and finite.
    L : float
        Span [length], > 0 and finite.

    Notes
    -----
    The mass-normalized modes of the paper's Eq. 1.1 are
    :math:`\varphi_i(x) = \sqrt{2/(\rho A L)}\,\sin(i\pi x/L)` with angular
    frequencies :math:`\Omega_i = (i\pi/L)^2\sqrt{EI/\rho A}`, so that the
    generalized mass and stiffness below Eq. 1.2 are
    :math:`M_{ij} = \delta_{ij}` and :math:`K_{ij} = \Omega_i^2\delta_{ij}`.
    """

    __slots__ = ("_EI", "_rhoA", "_L", "_amp", "_wave")

    def __init__(self, EI: float, rhoA: float, L: float) -> None:
        self._EI = _v.positive("EI", EI)
        self._rhoA = _v.positive("rhoA", rhoA)
        self._L = _v.positive("L", L)
        self._amp = math.sqrt(2.0 / (self._rhoA * self._L))
        k = math.pi / self._L
        w1 = k * k * math.sqrt(self._EI / self._rhoA)
        if not (math.isfinite(w1) and w1 > 0.0 and math.isfinite(self._amp) and self._amp > 0.0):
            _v.fail(
                "EI",
                "such that Omega_1 = (pi/L)^2 sqrt(EI/rhoA) and sqrt(2/(rhoA L)) are "
                f"positive and finite (got Omega_1 = {_v.fmt(w1)})",
                self._EI,
            )
        self._wave = math.sqrt(self._EI / self._rhoA)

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

    def frequencies(self, n: int) -> np.ndarray:
        r"""Angular frequencies :math:`\Omega_i = (i\pi/L)^2\sqrt{EI/\rho A}`, i = 1..n.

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
        i = np.arange(1, n + 1, dtype=np.float64)
        return (i * math.pi / self._L) ** 2 * self._wave

    def mode_shape(self, i: int, x: Any) -> float | np.ndarray:
        r"""Mass-normalized mode :math:`\varphi_i(x) = \sqrt{2/(\rho A L)}\sin(i\pi x/L)`.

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
        if np.ndim(x) == 0:
            xs = _v.in_beam("x", x, self._L)
            return self._amp * math.sin(i * math.pi * xs / self._L)
        xa = _v.in_beam_array("x", x, self._L)
        return self._amp * np.sin(i * math.pi * xa / self._L)

    def mode_shapes(self, n: int, x: float) -> np.ndarray:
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
        xs = _v.in_beam("x", x, self._L)
        i = np.arange(1, n + 1, dtype=np.float64)
        return self._amp * np.sin(i * math.pi * xs / self._L)

    def mode_amplitude(self, i: int) -> float:
        """Largest |φ_i(x)| over the span: sqrt(2/(ρA L)) for every mode [1/sqrt(mass)]."""
        return self._amp

    def is_node_value(self, i: int, phi: float) -> bool:
        """The node test (the core's ``Beam::is_node_value``): a value φ = φ_i(x) of mode i is a
        node when |φ| <= NODE_TOLERANCE · mode_amplitude(i), i.e. |sin(iπx/L)| <= 1e-8."""
        return abs(phi) <= NODE_TOLERANCE * self.mode_amplitude(i)

    def is_node(self, i: int, x: float) -> bool:
        """True when x is a node of mode i (``is_node_value`` of φ_i(x))."""
        return self.is_node_value(i, float(self.mode_shape(i, x)))

    def __repr__(self) -> str:
        return f"Beam(EI={self._EI!r}, rhoA={self._rhoA!r}, L={self._L!r})"
