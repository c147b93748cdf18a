"""Impact force histories p(t): piecewise-linear loads at one point of the structure."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from . import _validate as _v

__all__ = ["ImpactLoad"]


class ImpactLoad:
    r"""A piecewise-linear force history :math:`p(t)` applied at the point ``x``.

    The load is defined by knots :math:`(t_k, p_k)`, ``t`` strictly
    increasing and :math:`t_0 \ge 0`; it is linear between knots and zero
    before :math:`t_0` and after :math:`t_{last}` (a nonzero :math:`p_0` or
    :math:`p_{last}` is a jump). It is the :math:`p(t)` of
    :math:`P = (0, p\,\varphi_i(x_p))^T` in Eq. 1.6.

    Parameters
    ----------
    t : array_like, shape (n,)
        Knot times [time], n >= 2, finite, strictly increasing, t[0] >= 0.
    p : array_like, shape (n,)
        Knot values [force], finite.
    x : float or str
        Point of application :math:`x_p`: a coordinate [length], finite (checked against
        [0, L] where the load is used on a beam), or the name of a point of a
        :class:`~beamequip.reference.ModalStructure`.

    Notes
    -----
    Use the factories :meth:`rectangular`, :meth:`half_sine`,
    :meth:`triangular` and :meth:`sampled`; the constructor is
    :meth:`sampled` under another name.
    """

    __slots__ = ("_t", "_p", "_x")

    def __init__(self, t: Any, p: Any, x: float | str) -> None:
        ta = _v.finite_array("t", t)
        pa = _v.finite_array("p", p)
        if ta.ndim != 1:
            _v.fail("t", "one-dimensional", f"{ta.ndim} dimensions")
        if pa.ndim != 1:
            _v.fail("p", "one-dimensional", f"{pa.ndim} dimensions")
        if ta.size < 2:
            _v.fail("t", "of length >= 2", ta.size, shown=str(ta.size))
        if pa.size != ta.size:
            _v.fail("p", f"of the same length as t ({ta.size})", pa.size, shown=str(pa.size))
        if ta[0] < 0.0:
            _v.fail("t[0]", "non-negative and finite", ta[0])
        steps = np.diff(ta)
        if not (steps > 0.0).all():
            k = int(np.flatnonzero(~(steps > 0.0))[0]) + 1
            _v.fail(
                "t",
                f"strictly increasing (t[{k}] = {_v.fmt(ta[k])} after {_v.fmt(ta[k - 1])})",
                ta[k],
            )
        self._t = ta
        self._p = pa
        self._x = _v.point("x", x)
        self._t.flags.writeable = False
        self._p.flags.writeable = False

    # ------------------------------------------------------------------ factories
    @staticmethod
    def rectangular(amplitude: float, duration: float, x: float | str) -> ImpactLoad:
        """Rectangular pulse: knots t = (0, duration), p = (A, A).

        Parameters
        ----------
        amplitude : float
            A [force], finite (zero allowed).
        duration : float
            Pulse length [time], > 0 and finite.
        x : float or str
            Point of application: a coordinate [length] or a point name.
        """
        a = _v.finite("amplitude", amplitude)
        td = _v.positive("duration", duration)
        return ImpactLoad([0.0, td], [a, a], x)

    @staticmethod
    def half_sine(
        amplitude: float, duration: float, x: float | str, n_segments: int = 256
    ) -> ImpactLoad:
        r"""Half-sine pulse, as its piecewise-linear interpolant.

        Knots :math:`t_k = k\,t_d/n`, :math:`p_k = A\sin(\pi k/n)` (:math:`p_n = 0` exactly),
        k = 0..n (computed as ``k * duration / n``).

        Parameters
        ----------
        amplitude : float
            A [force], finite.
        duration : float
            :math:`t_d` [time], > 0 and finite.
        x : float or str
            Point of application: a coordinate [length] or a point name.
        n_segments : int, optional
            Number of linear segments n, >= 2 (one is the zero load).
        """
        a = _v.finite("amplitude", amplitude)
        td = _v.positive("duration", duration)
        n = _v.integer_at_least("n_segments", n_segments, 1)
        if n < 2:  # one segment joins sin 0 = 0 to sin pi = 0: the zero load
            _v.fail("n_segments", ">= 2 (one segment is the zero load)", n)
        k = np.arange(n + 1, dtype=np.float64)
        t = k * td / n
        p = a * np.sin(math.pi * k / n)
        p[-1] = 0.0  # sin(pi) is 1e-16, not 0: keep the end exact
        return ImpactLoad(t, p, x)

    @staticmethod
    def triangular(amplitude: float, duration: float, x: float | str) -> ImpactLoad:
        """Symmetric triangular pulse: knots (0, td/2, td), p = (0, A, 0).

        Parameters
        ----------
        amplitude : float
            Peak A [force], finite.
        duration : float
            td [time], > 0 and finite.
        x : float or str
            Point of application: a coordinate [length] or a point name.
        """
        a = _v.finite("amplitude", amplitude)
        td = _v.positive("duration", duration)
        return ImpactLoad([0.0, 0.5 * td, td], [0.0, a, 0.0], x)

    @staticmethod
    def sampled(t: Any, p: Any, x: float | str) -> ImpactLoad:
        """A measured history: linear between samples, zero outside [t[0], t[-1]].

        Parameters
        ----------
        t : array_like
            Sample times [time]: length >= 2, finite, strictly increasing, t[0] >= 0.
        p : array_like
            Sample values [force], same length as ``t``, finite.
        x : float or str
            Point of application: a coordinate [length] or a point name.
        """
        return ImpactLoad(t, p, x)

    # ------------------------------------------------------------------ attributes
    @property
    def x(self) -> float | str:
        """Point of application :math:`x_p`: a coordinate [length] or a point name."""
        return self._x

    @property
    def times(self) -> np.ndarray:
        """Knot times [time] (read-only array)."""
        return self._t

    @property
    def values(self) -> np.ndarray:
        """Knot values [force] (read-only array)."""
        return self._p

    @property
    def duration(self) -> float:
        """Time of the last knot, :math:`t_{last}` [time]."""
        return float(self._t[-1])

    # ------------------------------------------------------------------ evaluation
    def evaluate(self, t: Any) -> float | np.ndarray:
        """The force p(t) [force].

        Right-continuous at the jump at :math:`t_0`; at :math:`t_{last}` it
        returns :math:`p_{last}`, after it 0, before :math:`t_0` 0.

        Parameters
        ----------
        t : float or array_like
            Time(s) [time], finite.
        """
        scalar = np.ndim(t) == 0
        ta = np.atleast_1d(_v.finite_array("t", t))
        tk, pk = self._t, self._p
        j = np.searchsorted(tk, ta, side="right") - 1
        out = np.zeros(ta.shape)
        inner = (j >= 0) & (j < tk.size - 1)
        ji = j[inner]
        theta = (ta[inner] - tk[ji]) / (tk[ji + 1] - tk[ji])
        out[inner] = pk[ji] + (pk[ji + 1] - pk[ji]) * theta
        out[ta == tk[-1]] = pk[-1]
        return float(out[0]) if scalar else out

    def _moments(self, a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        r"""Exact :math:`I_0 = \int_a^b p\,dt` and :math:`I_1 = \int_a^b p\,(t-a)\,dt`.

        Vectorized over intervals ``[a[k], b[k]]`` (``a < b``, validated by the
        caller). Each interval is cut at the knots strictly inside it; on each
        piece p is linear, so with :math:`d_0, d_1` the piece's ends measured
        from ``a`` and :math:`p_0, p_1` its end values,
        :math:`\int p = w(p_0+p_1)/2` and
        :math:`\int p\,(t-a) = w[p_0(2d_0+d_1) + p_1(d_0+2d_1)]/6`, w = d1 - d0.
        Everything is local to the interval, so there is no cancellation of
        large running integrals.
        """
        tk, pk = self._t, self._p
        nk = tk.size
        lo = np.searchsorted(tk, a, side="right")  # first knot > a
        hi = np.searchsorted(tk, b, side="left")  # first knot >= b
        count = np.maximum(hi - lo, 0)  # knots strictly inside (a, b)
        npieces = count + 1
        total = int(npieces.sum())
        owner = np.repeat(np.arange(a.size), npieces)
        starts = np.concatenate(([0], np.cumsum(npieces)[:-1]))
        rank = np.arange(total) - starts[owner]  # piece index within its interval
        # piece boundaries: a, inner knots..., b
        left = np.where(rank == 0, a[owner], 0.0)
        knot_left = lo[owner] + rank - 1
        has_knot_left = rank > 0
        left[has_knot_left] = tk[knot_left[has_knot_left]]
        is_last = rank == count[owner]
        right = np.where(is_last, b[owner], 0.0)
        knot_right = lo[owner] + rank
        right[~is_last] = tk[knot_right[~is_last]]
        # segment of the load that covers the piece
        seg = np.searchsorted(tk, left, side="right") - 1
        live = (seg >= 0) & (seg < nk - 1)
        p0 = np.zeros(total)
        p1 = np.zeros(total)
        s = seg[live]
        t0, t1, q0, q1 = tk[s], tk[s + 1], pk[s], pk[s + 1]
        slope_base = (q1 - q0) / (t1 - t0)
        p0[live] = q0 + slope_base * (left[live] - t0)
        p1[live] = q0 + slope_base * (right[live] - t0)
        w = right - left
        d0 = left - a[owner]
        d1 = right - a[owner]
        i0 = 0.5 * w * (p0 + p1)
        i1 = w * (p0 * (2.0 * d0 + d1) + p1 * (d0 + 2.0 * d1)) / 6.0
        I0 = np.add.reduceat(i0, starts)
        I1 = np.add.reduceat(i1, starts)
        return I0, I1

    def _step_moments_array(self, a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Vectorized :meth:`step_moments` (no validation; ``a < b`` elementwise)."""
        I0, I1 = self._moments(a, b)
        h = b - a
        f1 = 6.0 * I1 / (h * h) - 2.0 * I0 / h
        f0 = 4.0 * I0 / h - 6.0 * I1 / (h * h)
        return f0, f1

    def step_moments(self, a: float, b: float) -> tuple[float, float]:
        r"""The linear function on [a, b] with the load's first two moments.

        With h = b − a, :math:`I_0 = \int_a^b p\,dt` and
        :math:`I_1 = \int_a^b p\,(t-a)\,dt` (exact for the piecewise-linear
        load, including the zero outside :math:`[t_0, t_{last}]` and the jumps
        at its ends), returns :math:`f_0 = 4I_0/h - 6I_1/h^2` and
        :math:`f_1 = 6I_1/h^2 - 2I_0/h`: the end values of the line with the
        same :math:`\int f` and :math:`\int f\,(t-a)`. These are the step
        loads of the Newmark scheme in ``docs/api.md``.

        Parameters
        ----------
        a, b : float
            Step ends [time], finite, b > a.

        Returns
        -------
        (float, float)
            (f0, f1) [force].
        """
        av = _v.finite("a", a)
        bv = _v.finite("b", b)
        if not bv > av:
            _v.fail("b", f"> a ({_v.fmt(av)})", bv)
        f0, f1 = self._step_moments_array(np.array([av]), np.array([bv]))
        return float(f0[0]), float(f1[0])

    def __repr__(self) -> str:
        return f"ImpactLoad(t={self._t.tolist()!r}, p={self._p.tolist()!r}, x={self._x!r})"
