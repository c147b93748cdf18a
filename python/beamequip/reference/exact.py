r"""Exact state-space solution of Eq. 1.6 for a piecewise-linear load (issue 4).

With :math:`z = (Y, \dot Y)` the system :math:`\bar M\ddot Y + \bar C\dot Y +
\bar K Y = P\,p(t)` is :math:`\dot z = A z + B\,p(t)`,

.. math::  A = \begin{bmatrix}0 & I\\ -\bar M^{-1}\bar K & -\bar M^{-1}\bar C\end{bmatrix},
           \qquad B = \begin{bmatrix}0\\ \bar M^{-1}P\end{bmatrix}.

On an interval where the load is linear, :math:`p = q + s\,(t - t_a)`, the
augmented state :math:`w = (z, q, s)` obeys the *homogeneous* linear system
:math:`\dot w = \tilde A w` with

.. math::  \tilde A = \begin{bmatrix}A & B & 0\\ 0 & 0 & 1\\ 0 & 0 & 0\end{bmatrix},

so :math:`w(t_a + h) = e^{\tilde A h} w(t_a)` exactly: one matrix exponential
per distinct step length propagates the forced response without any
quadrature error. Every knot of the load is a breakpoint of the march (a step
that straddles a knot is split there, and the load's value and slope are
reset at the knot, which also handles the jumps at the first and last knot).
After the last knot the load is zero and the same recurrence is the exact free
vibration. The matrix exponential is a scaling-and-squaring Padé
approximant (Higham 2005), :func:`expm`, written here in NumPy.

Runs of equal steps are evaluated with a stack of powers
:math:`E, E^2, \dots, E^{L}` (one matrix-vector product per output point,
batched), which keeps long windows cheap.

Derivation: ``docs/derivation.md (Part III)`` §2.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

from . import _validate as _v

__all__ = ["expm", "exact_response", "exact_peak"]

# ---------------------------------------------------------------------- expm
# Padé coefficients b_j of r_m (Higham 2005, "The scaling and squaring method
# for the matrix exponential revisited", Table 2.3 / Eq. 2.3) and the 1-norm
# bounds theta_m below which r_m(A) = e^A to double precision (Table 2.3).
_PADE = {
    3: (120.0, 60.0, 12.0, 1.0),
    5: (30240.0, 15120.0, 3360.0, 420.0, 30.0, 1.0),
    7: (17297280.0, 8648640.0, 1995840.0, 277200.0, 25200.0, 1512.0, 56.0, 1.0),
    9: (
        17643225600.0,
        8821612800.0,
        2075673600.0,
        302702400.0,
        30270240.0,
        2162160.0,
        110880.0,
        3960.0,
        90.0,
        1.0,
    ),
    13: (
        64764752532480000.0,
        32382376266240000.0,
        7771770303897600.0,
        1187353796428800.0,
        129060195264000.0,
        10559470521600.0,
        670442572800.0,
        33522128640.0,
        1323241920.0,
        40840800.0,
        960960.0,
        16380.0,
        182.0,
        1.0,
    ),
}
_THETA = {
    3: 1.495585217958292e-2,
    5: 2.539398330063230e-1,
    7: 9.504178996162932e-1,
    9: 2.097847961257068e0,
    13: 5.371920351148152e0,
}


def _balance(A: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    r"""Diagonal similarity :math:`D^{-1}AD` with powers of two (Parlett–Reinsch).

    Equalizes the off-diagonal 1-norms of each row and column. The entries of
    D are powers of 2, so the scaling itself is exact. The state matrix of
    Eq. 1.6 mixes displacements and velocities, whose natural scales differ by
    the frequencies (up to :math:`\Omega_n \sim 10^4`): unbalanced, its 1-norm
    is :math:`\sim\Omega_n^2 h` instead of :math:`\sim\Omega_n h`, which forces
    needless squarings that amplify round-off.
    """
    B = A.copy()
    n = B.shape[0]
    d = np.ones(n)
    for _ in range(100):
        done = True
        for i in range(n):
            c = np.abs(B[:, i]).sum() - abs(B[i, i])
            r = np.abs(B[i, :]).sum() - abs(B[i, i])
            if c == 0.0 or r == 0.0:
                continue
            f = 1.0
            tot = c + r
            while c < r / 2.0:
                c *= 2.0
                r /= 2.0
                f *= 2.0
            while c >= r * 2.0:
                c /= 2.0
                r *= 2.0
                f /= 2.0
            if c + r < 0.95 * tot:
                done = False
                d[i] *= f
                B[:, i] *= f
                B[i, :] /= f
        if done:
            break
    return B, d


def expm(A: Any) -> np.ndarray:
    r"""Matrix exponential :math:`e^A` by scaling and squaring with Padé approximants.

    The matrix is first balanced by an exact power-of-two diagonal similarity
    (:func:`_balance`; :math:`e^A = D e^{D^{-1}AD} D^{-1}`). Then chooses the
    lowest Padé degree m in {3, 5, 7, 9, 13} with
    :math:`\|A\|_1 \le \theta_m`; otherwise scales :math:`A/2^s` so that
    :math:`\|A/2^s\|_1 \le \theta_{13}`, evaluates :math:`r_{13}` and squares s
    times. :math:`r_m = (V - U)^{-1}(V + U)` with U, V the odd and even parts
    of the numerator polynomial (Higham 2005, Alg. 2.3). Backward error at most
    the unit round-off for these θ_m.

    Parameters
    ----------
    A : array_like, shape (n, n)
        A finite square real matrix.
    """
    A = np.asarray(A, dtype=np.float64)
    if A.ndim != 2 or A.shape[0] != A.shape[1]:
        _v.fail("A", "a square matrix", f"shape {A.shape}")
    if not np.isfinite(A).all():
        _v.fail("A", "finite", "a non-finite entry")
    n = A.shape[0]
    if n == 0:
        return np.eye(0)
    B, d = _balance(A)
    # e^A = D e^B D^{-1}
    return _expm_core(B) * d[:, None] / d[None, :]


def _expm_core(A: np.ndarray) -> np.ndarray:
    """Scaling and squaring with Padé degree 3..13 (Higham 2005, Alg. 2.3)."""
    n = A.shape[0]
    ident = np.eye(n)
    norm = float(np.abs(A).sum(axis=0).max())
    for m in (3, 5, 7, 9):
        if norm <= _THETA[m]:
            b = _PADE[m]
            A2 = A @ A
            powers = [ident, A2]
            for _ in range(2, (m - 1) // 2 + 1):
                powers.append(powers[-1] @ A2)
            U = A @ sum(b[2 * j + 1] * powers[j] for j in range(len(powers)))
            V = sum(b[2 * j] * powers[j] for j in range(len(powers)))
            return np.linalg.solve(V - U, V + U)
    s = max(0, int(math.ceil(math.log2(norm / _THETA[13])))) if norm > 0 else 0
    As = A / (2.0**s)
    b = _PADE[13]
    A2 = As @ As
    A4 = A2 @ A2
    A6 = A4 @ A2
    U = As @ (
        A6 @ (b[13] * A6 + b[11] * A4 + b[9] * A2)
        + b[7] * A6
        + b[5] * A4
        + b[3] * A2
        + b[1] * ident
    )
    V = (
        A6 @ (b[12] * A6 + b[10] * A4 + b[8] * A2)
        + b[6] * A6
        + b[4] * A4
        + b[2] * A2
        + b[0] * ident
    )
    R = np.linalg.solve(V - U, V + U)
    for _ in range(s):
        R = R @ R
    return R


# ---------------------------------------------------------------------- march
_RUN_RTOL = 1e-9  # steps equal to this relative tolerance form one run (see _runs)
_CACHE_RTOL = 1e-12  # step lengths reuse a cached exponential within this tolerance
_BLOCK = 256  # length of the stack of powers E^1..E^L


class _Propagator:
    """Exact propagator of the augmented system for one (system, load point)."""

    def __init__(self, M: np.ndarray, C: np.ndarray, K: np.ndarray, P: np.ndarray):
        N = M.shape[0]
        Minv = np.linalg.inv(M)
        Aa = np.zeros((2 * N + 2, 2 * N + 2))
        Aa[:N, N : 2 * N] = np.eye(N)
        Aa[N : 2 * N, :N] = -Minv @ K
        Aa[N : 2 * N, N : 2 * N] = -Minv @ C
        Aa[N : 2 * N, 2 * N] = Minv @ P
        Aa[2 * N, 2 * N + 1] = 1.0
        self.N = N
        self.Aa = Aa
        self._cache: list[tuple[float, np.ndarray, list[np.ndarray]]] = []

    def _entry(self, h: float) -> tuple[np.ndarray, list[np.ndarray]]:
        for hc, E, pw in self._cache:
            if abs(hc - h) <= _CACHE_RTOL * h:
                return E, pw
        E = expm(self.Aa * h)
        pw = [E]
        self._cache.append((h, E, pw))
        if len(self._cache) > 4096:  # bound memory for pathological grids
            self._cache.pop(0)
        return E, pw

    def powers(self, h: float, L: int) -> np.ndarray:
        """Stack (L, n, n) of E^1..E^L for the step h (L <= _BLOCK)."""
        E, pw = self._entry(h)
        while len(pw) < L:
            pw.append(pw[-1] @ E)
        return np.stack(pw[:L])


def _runs(h: np.ndarray) -> list[tuple[int, int]]:
    """Split step lengths into runs [i, j) of equal steps (to _RUN_RTOL)."""
    out = []
    i = 0
    n = h.size
    while i < n:
        j = i + 1
        while j < n and abs(h[j] - h[i]) <= _RUN_RTOL * h[i]:
            j += 1
        out.append((i, j))
        i = j
    return out


def _pieces(times: np.ndarray, values: np.ndarray) -> list[tuple[float, float, float, float]]:
    """Intervals on which the load is linear: (start, end, p(start+), slope)."""
    pieces = []
    if times[0] > 0.0:
        pieces.append((0.0, float(times[0]), 0.0, 0.0))
    for j in range(times.size - 1):
        h = float(times[j + 1] - times[j])
        pieces.append(
            (
                float(times[j]),
                float(times[j + 1]),
                float(values[j]),
                float(values[j + 1] - values[j]) / h,
            )
        )
    pieces.append((float(times[-1]), math.inf, 0.0, 0.0))
    return pieces


def _march(
    prop: _Propagator,
    times: np.ndarray,
    values: np.ndarray,
    t_out: np.ndarray,
    emit: Callable[[np.ndarray, np.ndarray], None],
) -> None:
    r"""Propagate from rest at t = 0 and call ``emit(indices, Z)`` with the
    states z = (Y, Y') at the output times (ascending, >= 0), block by block."""
    N2 = 2 * prop.N
    w = np.zeros(N2 + 2)
    zero_idx = np.flatnonzero(t_out <= 0.0)
    if zero_idx.size:
        emit(zero_idx, np.zeros((zero_idx.size, N2)))
    tc = 0.0
    for start, end, q0, slope in _pieces(times, values):
        if t_out.size == 0 or (tc >= t_out[-1]):
            break
        w[N2] = q0
        w[N2 + 1] = slope
        lo = int(np.searchsorted(t_out, start, side="right"))
        hi = int(np.searchsorted(t_out, end, side="right"))
        targets = t_out[lo:hi]
        idx = np.arange(lo, hi)
        finite_end = math.isfinite(end)
        if finite_end and (targets.size == 0 or targets[-1] < end):
            targets = np.append(targets, end)
            idx = np.append(idx, -1)  # -1: an internal breakpoint, not emitted
        if targets.size == 0:
            continue
        steps = np.diff(np.concatenate(([tc], targets)))
        for i, j in _runs(steps):
            L = j - i
            t_from = tc if i == 0 else float(targets[i - 1])
            h = (float(targets[j - 1]) - t_from) / L if L > 1 else float(steps[i])
            if h <= 0.0:
                continue
            k = 0
            while k < L:
                nb = min(_BLOCK, L - k)
                Pw = prop.powers(h, nb)
                W = Pw @ w  # (nb, n)
                ii = idx[i + k : i + k + nb]
                keep = ii >= 0
                if keep.any():
                    emit(ii[keep], W[keep, :N2])
                w = W[-1].copy()
                k += nb
        tc = float(targets[-1])


def _check(system: Any, load: Any) -> tuple[Any, ...]:
    for name in ("M", "C", "K", "load_vector", "n_equipment"):
        if not hasattr(system, name):
            raise TypeError(f"system must be a System, got {type(system).__name__}")
    if not (hasattr(load, "times") and hasattr(load, "values") and hasattr(load, "x")):
        raise TypeError(f"load must be an ImpactLoad, got {type(load).__name__}")
    P = system.load_vector(system.structure.check_point("load.x", load.x))
    M = np.asarray(system.M, dtype=np.float64)
    C = np.asarray(system.C, dtype=np.float64)
    K = np.asarray(system.K, dtype=np.float64)
    return M, C, K, np.asarray(P, dtype=np.float64)


def exact_response(system: Any, load: Any, t: Any) -> Any:
    r"""Exact response history of Eq. 1.6 at the times ``t`` (from rest at t = 0).

    Parameters
    ----------
    system : System
    load : ImpactLoad
        p(t) at ``load.x``.
    t : array_like
        Output times [time], 1-D, finite, >= 0, non-decreasing (may be empty).

    Returns
    -------
    TimeHistory
        ``method == "exact"``; the acceleration is
        :math:`\bar M^{-1}(P p(t^+) - \bar C\dot Y - \bar K Y)` with the
        right limit :math:`p(t^+)` (0 at :math:`t_{last}`, like Newmark's
        recorded acceleration after the jump).
    """
    M, C, K, P = _check(system, load)
    ta = _v.finite_array("t", t)
    if ta.ndim != 1:
        _v.fail("t", "a one-dimensional array", f"shape {ta.shape}")
    if ta.size and ta[0] < 0.0:
        _v.fail("t", ">= 0", ta[0])
    if ta.size > 1 and not (np.diff(ta) >= 0.0).all():
        k = int(np.flatnonzero(~(np.diff(ta) >= 0.0))[0]) + 1
        _v.fail(
            "t",
            "non-decreasing",
            ta[k],
            shown=f"t[{k}] = {_v.fmt(ta[k])} after {_v.fmt(ta[k - 1])}",
        )
    prop = _Propagator(M, C, K, P)
    N = M.shape[0]
    # propagate to the distinct times (a repeated time is the same state)
    tu, back = np.unique(ta, return_inverse=True)
    Zu = np.zeros((tu.size, 2 * N))

    def emit(ii: Any, zz: np.ndarray) -> None:
        Zu[ii] = zz

    if tu.size:
        _march(prop, np.asarray(load.times, float), np.asarray(load.values, float), tu, emit)
    Z = Zu[back.reshape(-1)]
    d = Z[:, :N]
    v = Z[:, N:]
    # p(t+) (right limit): at t_last the load has already dropped to zero; this
    # matches the acceleration Newmark records after the jump (docs/api.md).
    p = np.asarray(load.evaluate(ta), dtype=np.float64)
    p = np.where(ta >= float(np.asarray(load.times)[-1]), 0.0, p)
    a = np.linalg.solve(M, (np.outer(p, P) - v @ C.T - d @ K.T).T).T
    from .results import TimeHistory

    return TimeHistory(ta, d, v, a, system, "exact")


def exact_peak(system: Any, load: Any, dt: Any, t_end: Any) -> np.ndarray:
    r"""Peak :math:`|u_r|` per item over the grid :math:`t_k = k\,dt`, k = 0..n_steps.

    ``n_steps = floor(t_end/dt + 1e-9)`` as for Newmark (``docs/api.md``); the
    states on the grid are exact (the sampling of the grid is the only
    approximation of the continuous peak: relative :math:`\le (\omega\,dt)^2/8`
    at frequency ω).

    Returns
    -------
    ndarray, shape (m,)
    """
    M, C, K, P = _check(system, load)
    n_steps = _v.step_count(dt, t_end)
    dtv = float(dt)
    m = int(system.n_equipment)
    peak = np.zeros(m)
    if m == 0:
        return peak
    grid = np.arange(n_steps + 1, dtype=np.float64) * dtv
    prop = _Propagator(M, C, K, P)

    def emit(ii: Any, zz: np.ndarray) -> None:
        np.maximum(peak, np.abs(zz[:, :m]).max(axis=0), out=peak)

    _march(prop, np.asarray(load.times, float), np.asarray(load.values, float), grid, emit)
    return peak
