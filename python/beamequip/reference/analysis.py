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
from . import envelope as _envelope
from . import exact as _exact
from . import response as _response
from ._advice import Advice
from ._constants import DEFAULT_TUNING_THRESHOLD, ENVELOPE_TOLERANCE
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


class _Options(NamedTuple):
    """The options of the estimates (the core's AnalysisOptions)."""

    tuning_threshold: float
    spectrum: str
    modes: str
    t_end: float | None
    tolerance: float
    envelope_bound: bool = True  # peak_response and the guard do without the bound


class _EstimateMethod(NamedTuple):
    estimate: Callable[[Any, Any, _Options], list[Any]]
    advice: Callable[[Any, Any, _Options, list[Any]], list[Advice]]


def _envelope_of(system: Any, load: Any, o: _Options) -> list[Any]:
    return _envelope.envelope_estimate(
        system,
        load,
        modes=o.modes,
        t_end=o.t_end,
        tuning_threshold=o.tuning_threshold,
        tolerance=o.tolerance,
        bound=o.envelope_bound,
    )


def _spectrum_estimates(system: Any, load: Any, o: _Options) -> list[Any]:
    return _response.peak_estimate(
        system, load, tuning_threshold=o.tuning_threshold, spectrum=o.spectrum
    )


def _spectrum_advice(system: Any, load: Any, o: _Options, est: list[Any]) -> list[Advice]:
    """W1, W2, W8, W4 and the guard W6 (the envelope estimate checks the paper's formula)."""
    return (
        _advice.perturbation_advice(system, o.tuning_threshold)
        + _advice.damping_advice(system, o.tuning_threshold)
        + _advice.truncation_advice(system, load)
        + _advice.spectrum_guard_advice(
            est, _envelope_of(system, load, o._replace(envelope_bound=False))
        )
    )


def _envelope_advice(system: Any, load: Any, o: _Options, est: list[Any]) -> list[Advice]:
    """W5/W7 and W4 (the perturbation's W1/W2 do not apply: the poles that matter are exact)."""
    return _advice.envelope_advice(est) + _advice.truncation_advice(system, load)


# the estimate methods: the one table (the core's kEstimateMethods)
_ESTIMATES: dict[str, _EstimateMethod] = {
    "spectrum": _EstimateMethod(_spectrum_estimates, _spectrum_advice),
    "envelope": _EstimateMethod(_envelope_of, _envelope_advice),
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
    modes: str = "perturbation",
    t_end: float | None = None,
    tolerance: float = ENVELOPE_TOLERANCE,
    envelope_bound: bool = True,
) -> Advised:
    """Peak estimate of every item by an estimate method, with its advice (``envelope_bound``
    False: the envelope's records without their bound, as peak_response needs)."""
    _v.choice("method", method, ESTIMATE_METHODS)
    e = _ESTIMATES[method]
    o = _Options(tuning_threshold, spectrum, modes, t_end, tolerance, envelope_bound)
    result = e.estimate(system, load, o)
    return Advised(result, e.advice(system, load, o, result))


def peak_response(
    system: Any,
    load: Any,
    method: str = "newmark",
    dt: float = 1e-4,
    t_end: float | None = None,
    tuning_threshold: float = DEFAULT_TUNING_THRESHOLD,
    spectrum: str = "residual_psv",
    modes: str = "perturbation",
    tolerance: float = ENVELOPE_TOLERANCE,
) -> Advised:
    """Peak |u_r| of every item (an array (m,)) by method, with its advice."""
    _v.choice("method", method, PEAK_METHODS)
    if method in _ESTIMATES:
        est = peak_estimate(
            system, load, method, tuning_threshold, spectrum, modes, t_end, tolerance, False
        )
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
            + _advice.damping_advice(system, tuning_threshold)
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
