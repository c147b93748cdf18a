r"""The envelope estimate of each item's peak (the twin of ``envelope.hpp``).

The same estimate as the core's — the phased sum of the poles that matter, the same rule for
which poles are summed — reached by independent routes where that is possible: the summed
poles are made exact by the dense eigen-solution (:func:`~.poles.refine`) instead of Newton's
method, and the maximum of the sum is found by a dense scan (32 samples per period of the
fastest summed pole, every local maximum near the top refined by golden-section search on the
exact sum) instead of the core's sparse scan with Newton refinement and envelope cut-off.
``docs/derivation.md (Part IV)``.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from . import _validate as _v
from ._constants import (
    CANCELLATION,
    DOMINANT_SHARE,
    ENVELOPE_TOLERANCE,
    FIRST_ORDER_MARGIN,
    NEAR_DOUBLE,
    UNCOUPLED,
)
from .poles import PoleModel, exact_pole_model, first_order_pole_model, refine, with_groups
from .response import _convolve

__all__ = [
    "EnvelopeEstimate",
    "envelope_estimate",
    "envelope_peak",
    "beat_window",
    "ENVELOPE_MODES",
]

ENVELOPE_MODES = ("perturbation", "exact")
_SCAN = 32  # samples per period of the fastest summed pole
# why the refined model is refused (the core's fallback messages)
_NOT_REFINED = (
    "a first-order pole that carries the peak is too far off its exact root to be "
    "refined, or its exact roots are of the other kind (real for a complex pole: "
    "damping near critical)"
)
_NEAR_DOUBLE = (
    f"a summed pole's term cancels against a pole within a relative {_v.fmt(NEAR_DOUBLE)} of "
    "it (a nearly double pair: a damped tuned pair near its exceptional point, or damping near "
    "critical), where the refined residues lose their digits"
)
_UNCOUPLED = (
    f"a summed beam-mode pole lies within a relative {_v.fmt(UNCOUPLED)} of the mode's "
    "uncoupled pole (the items all but uncoupled from it: an item within a few 1e-6 L of a "
    "support), where the refined residues lose their digits"
)


class EnvelopeEstimate:
    """The envelope estimate of one item's peak; the attributes of the core's record."""

    __slots__ = (
        "item",
        "estimate",
        "bound",
        "time",
        "during_pulse",
        "t_end",
        "neglected",
        "n_poles",
        "frequencies",
        "damping_ratios",
        "shares",
        "states",
        "modes",
        "fallback",
        "first_order_error",
        "refined",
    )

    def __init__(self, item: int) -> None:
        self.item = item
        self.estimate = 0.0
        self.bound = 0.0
        self.time = 0.0
        self.during_pulse = False
        self.t_end = 0.0
        self.neglected = 0.0
        self.n_poles = 0
        self.frequencies = np.zeros(0)
        self.damping_ratios = np.zeros(0)
        self.shares = np.zeros(0)
        self.states: list[int] = []
        self.modes = ""
        self.fallback = ""
        self.first_order_error = 0.0
        self.refined = True

    def __repr__(self) -> str:
        return (
            f"EnvelopeEstimate(item={self.item}, estimate={_v.fmt(self.estimate)}, "
            f"bound={_v.fmt(self.bound)}, time={_v.fmt(self.time)}, n_poles={self.n_poles})"
        )


def beat_window(frequencies: Any, duration: float) -> float:
    """The rule of ``default_t_end``: duration + max(10 T_1, 2π/Δω_min), ≤ duration + 1000 T_1."""
    w = np.sort(np.asarray(frequencies, dtype=float))
    T1 = 2.0 * math.pi / w[0]
    gaps = np.diff(w)
    gaps = gaps[gaps > 0.0]  # exactly equal frequencies are independent modes: no beat
    window = 10.0 * T1
    if gaps.size:
        window = max(window, 2.0 * math.pi / float(gaps.min()))
    return duration + min(window, 1000.0 * T1)


def _pulse(load: Any) -> tuple[np.ndarray, np.ndarray, float, float]:
    t = np.asarray(load.times, dtype=float)
    p = np.asarray(load.values, dtype=float)
    a, b, h = p[:-1], p[1:], np.diff(t)
    aa, ab = np.abs(a), np.abs(b)
    same = (np.sign(a) * np.sign(b)) >= 0.0
    # where p changes sign inside a piece: h (a² + b²) / (2 (|a| + |b|)), no square formed
    with np.errstate(invalid="ignore", divide="ignore"):
        cross = 0.5 * h * (aa * (aa / (aa + ab)) + ab * (ab / (aa + ab)))
    abs_impulse = float(np.sum(np.where(same, 0.5 * h * (aa + ab), cross)))
    variation = float(abs(p[0]) + abs(p[-1]) + np.sum(np.abs(np.diff(p))))
    return t, p, abs_impulse, variation


def _cancels_with_a_near_pole(
    model: PoleModel, summed: list[int], c: np.ndarray, estimate: float
) -> bool:
    """A summed pole carrying more than CANCELLATION times the estimate within NEAR_DOUBLE |s|
    of another pole (or of its own conjugate): a nearly double pair whose residues cancel
    (Part IV §5), which the refined model's residues do not resolve."""
    s = np.asarray(model.poles)
    big = [j for j in summed if c[j] > CANCELLATION * estimate]
    for j in big:
        others = np.delete(s, j)
        if model.weights[j] == 2.0:
            others = np.append(others, np.conj(s[j]))
        if others.size and np.abs(others - s[j]).min() < NEAR_DOUBLE * abs(s[j]):
            return True
    return False


def _beside_its_uncoupled_pole(
    system: Any, model: PoleModel, summed: list[int], c: np.ndarray, floor: float
) -> bool:
    """A summed beam-mode pole carrying at least ``floor`` within UNCOUPLED |s| of the mode's
    uncoupled pole −ζΩ + iΩ(1 − ζ²)^½: the items all but uncoupled from the mode (Part IV §5),
    where the core's refined residues are unreliable (the twin takes the same model)."""
    m = system.n_equipment
    omega = np.asarray(system.structure.frequencies(system.n_modes))
    zeta = np.asarray(system.damping_ratios)
    for j in summed:
        i = model.states[j] - m
        if i < 0 or model.weights[j] != 2.0 or not c[j] >= floor or not zeta[i] < 1.0:
            continue
        s0 = omega[i] * complex(-zeta[i], math.sqrt(1.0 - zeta[i] ** 2))
        if abs(model.poles[j] - s0) < UNCOUPLED * abs(model.poles[j]):
            return True
    return False


def _sum(
    s: np.ndarray, wR: np.ndarray, t: np.ndarray, p: np.ndarray, times: np.ndarray
) -> np.ndarray:
    """u = Re Σ wR_j q_j at the given times (exact)."""
    return (_convolve(s, t, p, times) @ wR).real


def _scan(
    s: np.ndarray, wR: np.ndarray, t: np.ndarray, p: np.ndarray, t_end: float
) -> tuple[float, float]:
    h = 2.0 * math.pi / (_SCAN * float(np.max(np.abs(s))))
    grid = np.arange(0.0, t_end, h)
    grid = np.append(grid, [t_end])
    u = np.abs(_sum(s, wR, t, p, grid))
    best = int(np.argmax(u))
    top = u[best]
    # every local maximum within 2% of the top (cos(π/32) = 0.995 covers the sampling)
    lm = np.flatnonzero((u >= 0.98 * top) & (u >= np.roll(u, 1)) & (u >= np.roll(u, -1)))
    value, when = float(top), float(grid[best])
    if lm.size == 0:
        return value, when
    # golden-section search on every bracket at once (one vectorized sum per step: an undamped
    # beat can leave thousands of maxima within 2 %)
    g = (math.sqrt(5.0) - 1.0) / 2.0
    a = grid[np.maximum(lm - 1, 0)]
    b = grid[np.minimum(lm + 1, grid.size - 1)]

    def f(x: np.ndarray) -> np.ndarray:
        return np.abs(_sum(s, wR, t, p, x))

    x1, x2 = b - g * (b - a), a + g * (b - a)
    f1, f2 = f(x1), f(x2)
    for _ in range(40):
        left = f1 > f2  # the maximum lies in [a, x2]
        b = np.where(left, x2, b)
        a = np.where(left, a, x1)
        x1n = np.where(left, b - g * (b - a), x2)
        x2n = np.where(left, x1, a + g * (b - a))
        fx = f(np.where(left, x1n, x2n))
        f1, f2 = np.where(left, fx, f2), np.where(left, f1, fx)
        x1, x2 = x1n, x2n
    for x, fx in ((x1, f1), (x2, f2)):
        k = int(np.argmax(fx))
        if fx[k] > value:
            value, when = float(fx[k]), float(x[k])
    return value, when


def envelope_estimate(
    system: Any,
    load: Any,
    modes: str = "perturbation",
    t_end: Any = None,
    tuning_threshold: float = 3.0,
    tolerance: float = ENVELOPE_TOLERANCE,
    bound: bool = True,
) -> list[EnvelopeEstimate]:
    """Envelope estimate of every item (the API of the core's ``envelope_estimate``)."""
    _v.choice("modes", modes, ENVELOPE_MODES)
    te = 0.0 if t_end is None else _v.positive("t_end", t_end)
    tau = _v.positive("tuning_threshold", tuning_threshold)
    tol = _v.finite("tolerance", tolerance)
    if not 0.0 < tol < 1.0:
        raise ValueError(f"tolerance must be in (0, 1), got {_v.fmt(tol)}")
    xp = load.x
    system.load_vector(xp)  # checks the position before any fallback
    exact = exact_pole_model(system, xp)
    pulse = _pulse(load)
    # the default window is default_t_end's: the undamped exact frequencies (here from the
    # dense eigen-solution; the core refines the few that fix it by Newton)
    te = te if te > 0.0 else float(system.default_t_end(load))
    if modes == "exact":
        out = _estimate_with(system, exact, None, pulse, te, tol, "", bound)
        assert not isinstance(out, str)
        return out
    try:
        first = first_order_pole_model(system, xp, tau)
    except ValueError as err:  # the perturbation analysis refuses the system
        fallback = str(err)
    else:
        out = _estimate_with(system, first, exact, pulse, te, tol, "", bound)
        if not isinstance(out, str):
            return out
        fallback = out
    out = _estimate_with(system, exact, None, pulse, te, tol, fallback, bound)
    assert not isinstance(out, str)
    return out


def _estimate_with(
    system: Any,
    model: PoleModel,
    exact: PoleModel | None,
    pulse: tuple[np.ndarray, np.ndarray, float, float],
    te: float,
    tol: float,
    fallback: str,
    bound: bool = True,
) -> list[EnvelopeEstimate] | str:
    """The estimates with ``model`` (refined from ``exact`` where it matters), or why the
    refined model is refused: a pole that matters could not be refined, or a summed pair is
    nearly double and cancels (:func:`_cancels_with_a_near_pole`)."""
    t, p, abs_impulse, variation = pulse
    duration = float(t[-1])
    nP = len(model)
    m = system.n_equipment
    out = [EnvelopeEstimate(r) for r in range(m)]
    if nP == 0:
        return out
    window = te
    # residues without a first-order bound: every pole exact before any is judged
    if exact is not None and model.strong_coupling and not refine(model, range(nP), exact):
        return _NOT_REFINED

    def contributions(r: int) -> np.ndarray:
        """w_j |R_rj| max|q_j|: the bound of what each pole can add (Part IV §4)."""
        bound_q = np.minimum(abs_impulse, variation / np.abs(model.poles))
        return model.weights * np.abs(model.residues[r]) * bound_q

    summed_sets: list[list[int]] = [[] for _ in range(m)]
    for r in range(m):
        e = out[r]
        e.t_end, e.modes, e.fallback = window, model.method, fallback
        c = contributions(r)
        total = float(c.sum())
        if total == 0.0:
            continue
        order = list(np.argsort(-c, kind="stable"))
        k, acc = 0, 0.0
        while k < nP and (acc < 0.5 * total or k < 2):
            acc += c[order[k]]
            k += 1
        while True:
            summed = order[:k]
            if exact is not None:  # with their Ritz groups (a dark member may be under-ranked)
                if not refine(model, with_groups(model, summed), exact):
                    return _NOT_REFINED
                c = contributions(r)
            rest = float(sum(c[j] for j in order[k:]))
            s = model.poles[summed]
            wR = model.weights[summed] * model.residues[r, summed]
            value, when = _scan(s, wR, t, p, window)
            if k == nP:
                break
            # first-order residues do not decide what is negligible: the poles left out that
            # could carry more than tolerance/FIRST_ORDER_MARGIN of it are made exact first, and
            # every pole of an item's mode (state < m), whose first-order residues can be
            # thousands of times too small (Part IV §3)
            if exact is not None:
                doubtful = [
                    j
                    for j in order[k:]
                    if not model.exact[j]
                    and (model.states[j] < m or c[j] * FIRST_ORDER_MARGIN > tol * value)
                ]
                if doubtful:
                    if not refine(model, doubtful, exact):
                        return _NOT_REFINED
                    c = contributions(r)
            rest = float(sum(c[j] for j in order[k:]))
            if rest <= tol * value:
                break
            order = order[:k] + sorted(order[k:], key=lambda j: -c[j])
            while k < nP and rest > tol * value:
                rest -= c[order[k]]
                k += 1
            rest = max(rest, 0.0)
        e.estimate, e.time = value, when
        e.during_pulse = when < duration
        e.n_poles, e.neglected = k, rest
        summed_sets[r] = list(summed)
        e.refined = all(model.exact[j] for j in summed)
        e.first_order_error = max([0.0] + [float(model.first_order_error[j]) for j in summed])
        if exact is not None and _cancels_with_a_near_pole(model, list(summed), c, value):
            return _NEAR_DOUBLE
        if exact is not None and _beside_its_uncoupled_pole(
            system, model, list(summed), c, tol * value
        ):
            return _UNCOUPLED
        parts = (_convolve(s, t, p, np.array([when]))[0] * wR).real
        u = float(parts.sum())
        rank = np.argsort(-np.abs(parts), kind="stable")
        dom = [int(q) for q in rank if q == rank[0] or abs(parts[q]) >= DOMINANT_SHARE * abs(u)]
        idx = [summed[q] for q in dom]
        e.frequencies = np.array([model.frequency(j) for j in idx])
        e.damping_ratios = np.array([model.damping_ratio(j) for j in idx])
        e.shares = np.array([parts[q] / u if u != 0.0 else 0.0 for q in dom])
        e.states = [model.states[j] for j in idx]
    # the bound with every pole exact, after the search (Part IV §4)
    if not bound:
        return out
    if exact is not None and not refine(model, range(nP), exact):
        return _NOT_REFINED
    for r in range(m):
        c = contributions(r)
        out[r].bound = float(c.sum())
        if summed_sets[r]:
            out[r].neglected = float(sum(c[j] for j in range(nP) if j not in summed_sets[r]))
    return out


def envelope_peak(system: Any, load: Any, **kw: Any) -> np.ndarray:
    """The estimates of :func:`envelope_estimate` as an array (m,) [length]."""
    return np.array([e.estimate for e in envelope_estimate(system, load, **kw)], dtype=float)
