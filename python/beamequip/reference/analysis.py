"""The twin of the core's analysis layer (``cpp/src/analysis.cpp``): every computation by
method, each returning its result with its accuracy advice. Which advice goes with which
method is decided here and nowhere else; :class:`~beamequip.reference.System` only checks its
arguments, calls these functions and issues the advice as warnings.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, NamedTuple

import numpy as np

from . import _advice
from . import _validate as _v
from . import exact as _exact
from . import response as _response
from ._advice import Advice
from ._constants import DEFAULT_TUNING_THRESHOLD
from .newmark import integrate
from .perturbation import perturbation_modes
from .results import TimeHistory

__all__ = [
    "ESTIMATE_METHODS",
    "MODE_METHODS",
    "PEAK_METHODS",
    "RESPONSE_METHODS",
    "Advised",
    "modes",
    "newmark_response",
    "peak_estimate",
    "peak_response",
    "response",
]


class Advised(NamedTuple):
    """A result and the advice that goes with it."""

    result: Any
    advice: list[Advice]


class _EstimateMethod(NamedTuple):
    estimate: Callable[..., list[Any]]
    advice: Callable[..., list[Advice]]


def _spectrum_estimates(
    system: Any, load: Any, tuning_threshold: float, spectrum: str
) -> list[Any]:
    return _response.peak_estimate(
        system, load, tuning_threshold=tuning_threshold, spectrum=spectrum
    )


def _perturbation_and_truncation(
    system: Any, load: Any, tuning_threshold: float, spectrum: str
) -> list[Advice]:
    return _advice.perturbation_advice(system, tuning_threshold) + _advice.truncation_advice(
        system, load
    )


# the estimate methods: the one table (the core's kEstimateMethods)
_ESTIMATES: dict[str, _EstimateMethod] = {
    "spectrum": _EstimateMethod(_spectrum_estimates, _perturbation_and_truncation),
}

MODE_METHODS: tuple[str, ...] = ("exact", "perturbation")
ESTIMATE_METHODS: tuple[str, ...] = tuple(_ESTIMATES)
PEAK_METHODS: tuple[str, ...] = ("newmark", "exact") + ESTIMATE_METHODS
RESPONSE_METHODS: tuple[str, ...] = ("exact", "closed_form")


def _grid_advice(system: Any, load: Any, dt: float) -> list[Advice]:
    return _advice.time_step_advice(system, dt) + _advice.truncation_advice(system, load)


def modes(
    system: Any, method: str = "exact", tuning_threshold: float = DEFAULT_TUNING_THRESHOLD
) -> Advised:
    """Modal properties by method; "perturbation" carries W1/W2."""
    _v.choice("method", method, MODE_METHODS)
    if method == "perturbation":
        return Advised(
            perturbation_modes(system, tuning_threshold),
            _advice.perturbation_advice(system, tuning_threshold),
        )
    return Advised(system._exact_modes(), [])


def peak_estimate(
    system: Any,
    load: Any,
    method: str = "spectrum",
    tuning_threshold: float = DEFAULT_TUNING_THRESHOLD,
    spectrum: str = "residual_psv",
) -> Advised:
    """Peak estimate of every item by an estimate method, with its advice."""
    _v.choice("method", method, ESTIMATE_METHODS)
    e = _ESTIMATES[method]
    return Advised(
        e.estimate(system, load, tuning_threshold, spectrum),
        e.advice(system, load, tuning_threshold, spectrum),
    )


def peak_response(
    system: Any,
    load: Any,
    method: str = "newmark",
    dt: float = 1e-4,
    t_end: float | None = None,
    tuning_threshold: float = DEFAULT_TUNING_THRESHOLD,
    spectrum: str = "residual_psv",
) -> Advised:
    """Peak |u_r| of every item (an array (m,)) by method, with its advice."""
    _v.choice("method", method, PEAK_METHODS)
    if method in _ESTIMATES:
        est = peak_estimate(system, load, method, tuning_threshold, spectrum)
        return Advised(np.array([r.estimate for r in est.result], dtype=np.float64), est.advice)
    if t_end is None:
        t_end = system.default_t_end(load)
    dtv, te, b, g, n_steps, P = system._check_run(load, dt, t_end, 0.25, 0.5)
    peaks: Any
    if system.n_equipment == 0:
        peaks = np.zeros(0)
    elif method == "exact":
        peaks = _exact.exact_peak(system, load, dtv, te)
    else:
        peaks = integrate(
            system.M,
            system.C,
            system.K,
            P,
            load,
            dtv,
            n_steps,
            b,
            g,
            history=False,
            n_peak=system.n_equipment,
        )
    return Advised(peaks, _grid_advice(system, load, dtv))


def response(
    system: Any,
    load: Any,
    t: Any,
    method: str = "exact",
    tuning_threshold: float = DEFAULT_TUNING_THRESHOLD,
) -> Advised:
    """Time history at the times t by method, with its advice."""
    _v.choice("method", method, RESPONSE_METHODS)
    if method == "closed_form":
        h = _response.closed_form_response(system, load, t, tuning_threshold)
        return Advised(
            h,
            _advice.perturbation_advice(system, tuning_threshold)
            + _advice.truncation_advice(system, load),
        )
    return Advised(_exact.exact_response(system, load, t), _advice.truncation_advice(system, load))


def newmark_response(
    system: Any, load: Any, dt: float, t_end: float, beta: float = 0.25, gamma: float = 0.5
) -> Advised:
    """Newmark time history, with W3 and W4."""
    dtv, _, b, g, n_steps, P = system._check_run(load, dt, t_end, beta, gamma)
    U, V, A = integrate(system.M, system.C, system.K, P, load, dtv, n_steps, b, g, history=True)
    t = np.arange(n_steps + 1, dtype=np.float64) * dtv
    return Advised(TimeHistory(t, U, V, A, system, "newmark"), _grid_advice(system, load, dtv))
