r"""Implicit Newmark integration of Eq. 1.6, step by step as in ``docs/api.md``.

The scheme (identical, operation for operation in intent, to the C++ core):

* ``n_steps = floor(t_end/dt + 1e-9)``, :math:`t_k = k\,dt`, zero initial
  conditions;
* the load on step k, :math:`[t_k, t_{k+1}]`, is the line
  :math:`(f_{0,k}, f_{1,k})` = ``load.step_moments(t_k, t_{k+1})`` with the
  same impulse and first moment as p(t); the force vector is :math:`P f`;
* :math:`a_0 = M^{-1} P f_{0,0}`;
* :math:`K_{eff} = K + \frac{\gamma}{\beta dt} C + \frac{1}{\beta dt^2} M`
  is Cholesky-factored once; each step solves
  :math:`K_{eff} u' = P f_{1,k} + M(\frac{u}{\beta dt^2} + \frac{v}{\beta dt}
  + (\frac{1}{2\beta}-1)a) + C(\frac{\gamma}{\beta dt}u + (\frac{\gamma}{\beta}-1)v
  + dt(\frac{\gamma}{2\beta}-1)a)` with two triangular solves, then
  :math:`a' = \frac{u'-u}{\beta dt^2} - \frac{v}{\beta dt} - (\frac{1}{2\beta}-1)a`,
  :math:`v' = v + dt((1-\gamma)a + \gamma a')`;
* before the next step the acceleration jumps with the load:
  :math:`a' \mathrel{+}= M^{-1}P(f_{0,k+1} - f_{1,k})`.

This is a plain Python loop over steps with NumPy vectors: the slow, readable
reference that the compiled core is checked and benchmarked against.
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np

from .load import ImpactLoad

__all__ = ["integrate"]

_CHUNK = 4096  # steps whose load moments are computed at once (bounded memory)


def _load_chunks(
    load: ImpactLoad, dt: float, n_steps: int
) -> Iterator[tuple[int, np.ndarray, np.ndarray]]:
    """Yield ``(k0, f0, f1)``: step moments for steps k0 .. k0+len(f1)-1.

    ``f0`` has one more entry than ``f1`` when a next step exists (its f0 is
    needed for the acceleration jump at the chunk's end).
    """
    for k0 in range(0, n_steps, _CHUNK):
        k1 = min(n_steps, k0 + _CHUNK)  # steps k0..k1-1 are this chunk's
        last = min(n_steps - 1, k1)  # also the first step of the next chunk
        k = np.arange(k0, last + 2, dtype=np.float64)
        t = k * dt
        f0, f1 = load._step_moments_array(t[:-1], t[1:])
        yield k0, f0, f1[: k1 - k0]


def _solve_cholesky(lower: np.ndarray, upper: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """Solve ``L Lᵀ x = rhs`` with the two triangular factors (forward, back)."""
    return np.linalg.solve(upper, np.linalg.solve(lower, rhs))


def integrate(
    M: np.ndarray,
    C: np.ndarray,
    K: np.ndarray,
    P: np.ndarray,
    load: ImpactLoad,
    dt: float,
    n_steps: int,
    beta: float,
    gamma: float,
    history: bool,
    n_peak: int = 0,
) -> tuple[np.ndarray, np.ndarray, np.ndarray] | np.ndarray:
    """Run the Newmark scheme of the module docstring (inputs already validated).

    Parameters
    ----------
    M, C, K : ndarray, shape (N, N)
        Eq. 1.6 matrices; M diagonal.
    P : ndarray, shape (N,)
        Load vector (force per unit p).
    load : ImpactLoad
        p(t).
    dt : float
        Step [time].
    n_steps : int
        Number of steps (>= 1).
    beta, gamma : float
        Newmark parameters.
    history : bool
        True: return ``(u, v, a)`` arrays of shape (n_steps + 1, N).
        False: return only the running peak of ``|Y_j|`` for j < ``n_peak``
        (O(N) memory).
    n_peak : int
        Number of leading DOFs whose peak is tracked when ``history`` is False.
    """
    N = M.shape[0]
    mdiag = np.diag(M).copy()
    c0 = 1.0 / (beta * dt * dt)
    c1 = 1.0 / (beta * dt)
    c2 = 1.0 / (2.0 * beta) - 1.0
    c3 = gamma / (beta * dt)
    c4 = gamma / beta - 1.0
    c5 = dt * (gamma / (2.0 * beta) - 1.0)
    g1 = 1.0 - gamma

    keff = K + c3 * C + c0 * M
    lower = np.linalg.cholesky(keff)
    upper = np.ascontiguousarray(lower.T)
    minv_p = P / mdiag

    u = np.zeros(N)
    v = np.zeros(N)
    a = np.zeros(N)
    if history:
        U = np.empty((n_steps + 1, N))
        V = np.empty((n_steps + 1, N))
        A = np.empty((n_steps + 1, N))
    peak = np.zeros(n_peak)

    started = False
    for k0, f0, f1 in _load_chunks(load, dt, n_steps):
        if not started:
            a = minv_p * f0[0]
            if history:
                U[0], V[0], A[0] = u, v, a
            started = True
        nloc = f1.size
        for j in range(nloc):
            k = k0 + j
            f1k = f1[j]
            rhs = P * f1k + mdiag * (c0 * u + c1 * v + c2 * a) + C @ (c3 * u + c4 * v + c5 * a)
            un = _solve_cholesky(lower, upper, rhs)
            an = (un - u) * c0 - v * c1 - c2 * a
            vn = v + dt * (g1 * a + gamma * an)
            if k + 1 < n_steps:
                an = an + minv_p * (f0[j + 1] - f1k)
            u, v, a = un, vn, an
            if history:
                U[k + 1], V[k + 1], A[k + 1] = u, v, a
            elif n_peak:
                np.maximum(peak, np.abs(u[:n_peak]), out=peak)
    if history:
        return U, V, A
    return peak
