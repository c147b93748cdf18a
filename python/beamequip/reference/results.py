"""Plain result objects returned by :class:`~beamequip.reference.System`."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from . import _validate as _v

if TYPE_CHECKING:  # pragma: no cover
    from .system import System

__all__ = ["ModalResult", "TimeHistory"]


def _readonly(a: np.ndarray) -> np.ndarray:
    a = np.array(a, dtype=np.float64)
    a.flags.writeable = False
    return a


class ModalResult:
    r"""Natural frequencies and mass-normalized mode shapes of the combined system.

    Parameters
    ----------
    frequencies : array_like, shape (N,)
        Angular frequencies :math:`\omega_j` [rad/s], ascending.
    shapes : array_like, shape (N, N)
        Column j is mode j, normalized so that :math:`\Phi^T \bar M \Phi = I`
        (Eq. 1.7 in the original coordinates Y).
    method : str
        How they were obtained ("exact", "perturbation").
    tuned_pairs : sequence, optional
        Tuned equipment/beam-mode pairs found by the perturbation method
        (empty for "exact").

    Notes
    -----
    Sign convention: in each column, the entry of largest
    :math:`|\bar M^{1/2}\varphi|` is positive (the first such index when
    several are equal within 1e-12 relative).
    """

    __slots__ = ("_f", "_s", "_method", "_pairs")

    def __init__(
        self,
        frequencies: Any,
        shapes: Any,
        method: str,
        tuned_pairs: Sequence[Any] = (),
    ) -> None:
        self._f = _readonly(frequencies)
        self._s = _readonly(shapes)
        self._method = str(method)
        self._pairs = list(tuned_pairs)

    @property
    def frequencies(self) -> np.ndarray:
        """Angular frequencies [rad/s], ascending, shape (N,)."""
        return self._f

    @property
    def shapes(self) -> np.ndarray:
        """Mode shapes, one per column, mass-normalized, shape (N, N)."""
        return self._s

    @property
    def periods(self) -> np.ndarray:
        """Periods :math:`2\\pi/\\omega_j` [time], shape (N,)."""
        return 2.0 * math.pi / self._f

    @property
    def method(self) -> str:
        """The method that produced the result."""
        return self._method

    @property
    def tuned_pairs(self) -> list:
        """Tuned pairs (a copy of the list; empty for the exact method)."""
        return list(self._pairs)

    @property
    def clusters(self) -> list:
        """Blocks of more than one state solved together: none here (the exact method).

        :class:`~beamequip.reference.perturbation.PerturbationResult` overrides it.
        """
        return []

    def __repr__(self) -> str:
        return f"ModalResult(method={self._method!r}, n={self._f.size})"


class TimeHistory:
    r"""A response history :math:`Y(t_k)`, :math:`\dot Y(t_k)`, :math:`\ddot Y(t_k)`.

    Parameters
    ----------
    t : array_like, shape (nt,)
        Sample times [time].
    displacement, velocity, acceleration : array_like, shape (nt, N)
        Y = (u_1..u_m, U_1..U_n) and its derivatives at the sample times
        [length, length/time, length/time²; modal coordinates U_i in
        length · sqrt(mass)].
    system : System
        The system that produced it (gives the structure, m and the item positions).
    method : str
        How it was computed ("newmark", ...).
    """

    __slots__ = ("_t", "_d", "_v", "_a", "_structure", "_m", "_n", "_phi_r", "_method")

    def __init__(
        self,
        t: Any,
        displacement: Any,
        velocity: Any,
        acceleration: Any,
        system: System,
        method: str,
    ) -> None:
        self._t = _readonly(t)
        self._d = _readonly(displacement)
        self._v = _readonly(velocity)
        self._a = _readonly(acceleration)
        self._structure = system.structure
        self._m = system.n_equipment
        self._n = system.n_modes
        # phi_i(x_r), shape (m, n)
        self._phi_r = np.array(
            [self._structure.mode_shapes(self._n, e.x) for e in system.equipment]
        ).reshape(self._m, self._n)
        self._method = str(method)

    @property
    def t(self) -> np.ndarray:
        """Sample times [time], shape (nt,)."""
        return self._t

    @property
    def displacement(self) -> np.ndarray:
        """Y(t_k), shape (nt, N)."""
        return self._d

    @property
    def velocity(self) -> np.ndarray:
        """dY/dt at t_k, shape (nt, N)."""
        return self._v

    @property
    def acceleration(self) -> np.ndarray:
        """d²Y/dt² at t_k, shape (nt, N)."""
        return self._a

    @property
    def method(self) -> str:
        """The method that produced the history."""
        return self._method

    @property
    def envelope(self) -> np.ndarray | None:
        """The closed form's envelope (see ``ClosedFormHistory``); None for other methods."""
        return None

    @property
    def equipment_envelope(self) -> np.ndarray | None:
        """envelope[:, :m], or None."""
        return None

    @property
    def equipment_displacement(self) -> np.ndarray:
        """u_r(t_k) relative to the fixed supports [length], shape (nt, m)."""
        return self._d[:, : self._m]

    @property
    def equipment_relative_displacement(self) -> np.ndarray:
        r"""Spring stretch :math:`u_r - y(x_r, t)` [length], shape (nt, m).

        :math:`y(x_r,t) = \sum_i \varphi_i(x_r) U_i(t)` (Eq. 1.1).
        """
        u = self._d[:, : self._m]
        y = self._d[:, self._m :] @ self._phi_r.T
        return u - y

    def beam_displacement(self, x: Any) -> np.ndarray:
        r"""Deflection of the structure :math:`y(x,t) = \sum_{i=1}^n \varphi_i(x) U_i(t)`
        (Eq. 1.1).

        Parameters
        ----------
        x : float, str or array_like
            A point of the structure (a coordinate in [0, L] of a beam, a point name of a
            ModalStructure), or an array of coordinates.

        Returns
        -------
        ndarray
            [length]; shape (nt,) for scalar ``x``, (nt, len(x)) for an array.
        """
        modal = self._d[:, self._m :]
        st = self._structure
        if isinstance(x, str) or np.ndim(x) == 0:
            return modal @ st.mode_shapes(self._n, x)
        xa = _v.finite_array("x", x)
        if xa.ndim != 1:  # as the core: positions along the structure, one axis
            _v.fail("x", "a one-dimensional array", f"shape {xa.shape}")
        phi = np.array([st.mode_shapes(self._n, float(v)) for v in xa]).reshape(xa.size, self._n)
        return modal @ phi.T  # (nt, len(x))

    def __repr__(self) -> str:
        return (
            f"TimeHistory(method={self._method!r}, nt={self._t.size}, "
            f"n_dof={self._d.shape[1] if self._d.ndim == 2 else 0})"
        )
