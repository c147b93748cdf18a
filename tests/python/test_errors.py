"""Every input check and every accuracy warning of docs/errors.md, against both implementations.

Rows of docs/errors.md already covered by another test file are cited there and not repeated
here (test_foundation.py::test_bad_input_raises_value_error covers most constructor checks).
Each test here asserts, for both ``impl``s:

* a bad input raises ``ValueError`` whose message names the parameter (as a whole word, an
  index such as ``t[1]`` or a prefix such as ``equipment[0].`` allowed) and shows the bad
  value as ``%.6g``;
* each AccuracyWarning rule fires just past its threshold, at each entry point that applies
  it, and not just before it; the paper's default example issues none;
* extreme-but-valid inputs give finite results or a ValueError, never NaN or inf.

A check that is missing, or a bad input that gives NaN, a crash or the wrong exception type,
is a test marked xfail(strict=True) with the reason "BUG: ..." on the implementation(s) that
have the bug (``_bug``): it turns into a failure as soon as the bug is fixed, so that the mark
is removed with the fix.
"""

from __future__ import annotations

import math
import re
import warnings
from collections.abc import Callable
from types import ModuleType
from typing import Any

import numpy as np
import pytest

import beamequip
import beamequip.reference as _ref
from beamequip import AccuracyWarning, paper

EI, RHOA, L = 1.728e10, 0.3729, 120.0  # the paper's beam (§5.2): Ω_1 = 147.54 rad/s
NAN, INF = float("nan"), float("inf")
REF, CORE = "reference", "core"


# ------------------------------------------------------------------------------ helpers
def _which(I: ModuleType) -> str:
    return REF if I is _ref else CORE


def _bug(
    request: pytest.FixtureRequest, I: ModuleType, where: tuple[str, ...], reason: str
) -> None:
    """Mark the running test xfail(strict=True) if implementation I has the bug."""
    if where and _which(I) in where:
        request.applymarker(pytest.mark.xfail(strict=True, reason="BUG: " + reason))


def _beam(I):
    return I.Beam(EI, RHOA, L)


def _sys(I, n=10, zb=0.0, **kw):
    """One item tuned to mode 1 at L/4 (γ = 0.01, ξ = 0.01)."""
    b = _beam(I)
    item = I.Equipment.tuned(
        b,
        kw.pop("mode", 1),
        kw.pop("mass_ratio", 0.01),
        kw.pop("x", L / 4),
        detuning=kw.pop("detuning", 0.0),
        damping_ratio=kw.pop("xi", 0.01),
    )
    assert not kw
    return I.System(b, [item], n, zb)


def _rect(I, x=0.75 * L, amplitude=1.0):
    return I.ImpactLoad.rectangular(amplitude, 0.05, x)


def _t(*v):
    return np.array(v, dtype=float)


def _shown(value: Any) -> str:
    """How the value must appear in the message (%.6g for numbers)."""
    return value if isinstance(value, str) else f"{value:.6g}"


def _names(name: str) -> str:
    """Regex for the parameter as a whole word ("a|b": either spelling)."""
    alts = "|".join(re.escape(n) for n in name.split("|"))
    return rf"(?<![A-Za-z0-9_])(?:{alts})(?![A-Za-z0-9_])"


def _no_accuracy_warnings(f: Callable[[], Any]) -> list[str]:
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        f()
    return [str(w.message) for w in rec if issubclass(w.category, AccuracyWarning)]


# ====================================================================== 1. input checks
# (id, call, parameter name, bad value, implementations with a bug, reason)
Row = tuple[str, Callable[[Any], Any], str, Any, tuple[str, ...], str]
OK: tuple[str, ...] = ()

ROWS: list[Row] = [
    # ---- Beam (EI, rhoA, L > 0 finite; the rest in test_foundation.py)
    ("Beam rhoA inf", lambda I: I.Beam(EI, INF, L), "rhoA", INF, OK, ""),
    ("Beam L nan", lambda I: I.Beam(EI, RHOA, NAN), "L", NAN, OK, ""),
    ("Beam EI -inf", lambda I: I.Beam(-INF, RHOA, L), "EI", -INF, OK, ""),
    ("mode_shape x inf", lambda I: _beam(I).mode_shape(1, INF), "x", INF, OK, ""),
    (
        "mode_shape x nan in array",
        lambda I: _beam(I).mode_shape(1, _t(10.0, NAN)),
        "x",
        NAN,
        OK,
        "",
    ),
    ("mode_shapes n<1", lambda I: _beam(I).mode_shapes(0, 10.0), "n", 0, OK, ""),
    ("mode_shapes x nan", lambda I: _beam(I).mode_shapes(3, NAN), "x", NAN, OK, ""),
    # ---- Equipment (mass, stiffness > 0, damping >= 0, x finite)
    ("Equipment mass inf", lambda I: I.Equipment(INF, 1e3, 0.0, 30.0), "mass", INF, OK, ""),
    (
        "Equipment stiffness nan",
        lambda I: I.Equipment(1.0, NAN, 0.0, 30.0),
        "stiffness",
        NAN,
        OK,
        "",
    ),
    (
        "Equipment stiffness -inf",
        lambda I: I.Equipment(1.0, -INF, 0.0, 30.0),
        "stiffness",
        -INF,
        OK,
        "",
    ),
    ("Equipment damping inf", lambda I: I.Equipment(1.0, 1e3, INF, 30.0), "damping", INF, OK, ""),
    (
        "System item x=L+",
        lambda I: I.System(_beam(I), [I.Equipment(1.0, 1e3, 0.0, L * (1 + 1e-12))], 3),
        "x",
        L * (1 + 1e-12),
        OK,
        "",
    ),
    (
        "System second item x<0",
        lambda I: I.System(
            _beam(I), [I.Equipment(1.0, 1e3, 0.0, 30.0), I.Equipment(1.0, 1e3, 0.0, -0.5)], 3
        ),
        "equipment[1].x",
        -0.5,
        OK,
        "",
    ),
    # ---- Equipment.tuned
    (
        "tuned mass_ratio inf",
        lambda I: I.Equipment.tuned(_beam(I), 1, INF, 30.0),
        "mass_ratio",
        INF,
        OK,
        "",
    ),
    ("tuned x nan", lambda I: I.Equipment.tuned(_beam(I), 1, 0.01, NAN), "x", NAN, OK, ""),
    ("tuned x<0", lambda I: I.Equipment.tuned(_beam(I), 1, 0.01, -1.0), "x", -1.0, OK, ""),
    (
        "tuned x=L (node of every mode)",
        lambda I: I.Equipment.tuned(_beam(I), 1, 0.01, L),
        "x",
        L,
        OK,
        "",
    ),
    (
        "tuned x at node of mode 3",
        lambda I: I.Equipment.tuned(_beam(I), 3, 0.01, L / 3),
        "x",
        L / 3,
        OK,
        "",
    ),
    (
        "tuned detuning=-2",
        lambda I: I.Equipment.tuned(_beam(I), 1, 0.01, 30.0, detuning=-2.0),
        "detuning",
        -2.0,
        OK,
        "",
    ),
    (
        "tuned detuning inf",
        lambda I: I.Equipment.tuned(_beam(I), 1, 0.01, 30.0, detuning=INF),
        "detuning",
        INF,
        OK,
        "",
    ),
    (
        "tuned damping_ratio nan",
        lambda I: I.Equipment.tuned(_beam(I), 1, 0.01, 30.0, damping_ratio=NAN),
        "damping_ratio",
        NAN,
        OK,
        "",
    ),
    # ---- ImpactLoad
    (
        "rectangular amplitude inf",
        lambda I: I.ImpactLoad.rectangular(INF, 0.05, 90.0),
        "amplitude",
        INF,
        OK,
        "",
    ),
    (
        "half_sine duration nan",
        lambda I: I.ImpactLoad.half_sine(1.0, NAN, 90.0),
        "duration",
        NAN,
        OK,
        "",
    ),
    ("half_sine x nan", lambda I: I.ImpactLoad.half_sine(1.0, 0.05, NAN), "x", NAN, OK, ""),
    (
        "triangular amplitude nan",
        lambda I: I.ImpactLoad.triangular(NAN, 0.05, 90.0),
        "amplitude",
        NAN,
        OK,
        "",
    ),
    (
        "triangular duration inf",
        lambda I: I.ImpactLoad.triangular(1.0, INF, 90.0),
        "duration",
        INF,
        OK,
        "",
    ),
    ("triangular x inf", lambda I: I.ImpactLoad.triangular(1.0, 0.05, INF), "x", INF, OK, ""),
    (
        "sampled t -inf",
        lambda I: I.ImpactLoad.sampled(_t(-INF, 0.1), _t(1.0, 2.0), 90.0),
        "t",
        -INF,
        OK,
        "",
    ),
    (
        "sampled p -inf",
        lambda I: I.ImpactLoad.sampled(_t(0.0, 0.1), _t(-INF, 2.0), 90.0),
        "p",
        -INF,
        OK,
        "",
    ),
    ("sampled t empty", lambda I: I.ImpactLoad.sampled(_t(), _t(), 90.0), "t", 0, OK, ""),
    (
        "sampled t longer than p",
        lambda I: I.ImpactLoad.sampled(_t(0.0, 0.1), _t(1.0, 2.0, 3.0), 90.0),
        "p",
        3,
        OK,
        "",
    ),
    (
        "sampled t equal at start",
        lambda I: I.ImpactLoad.sampled(_t(0.0, 0.0, 0.1), _t(1.0, 2.0, 3.0), 90.0),
        "t",
        0.0,
        OK,
        "",
    ),
    ("evaluate t inf", lambda I: _rect(I).evaluate(INF), "t", INF, OK, ""),
    ("evaluate t nan in array", lambda I: _rect(I).evaluate(_t(0.0, NAN)), "t", NAN, OK, ""),
    ("step_moments b=a", lambda I: _rect(I).step_moments(0.1, 0.1), "b", 0.1, OK, ""),
    ("step_moments b inf", lambda I: _rect(I).step_moments(0.0, INF), "b", INF, OK, ""),
    ("step_moments a -inf", lambda I: _rect(I).step_moments(-INF, 0.0), "a", -INF, OK, ""),
    # ---- System
    (
        "beam_damping_ratio inf",
        lambda I: I.System(_beam(I), [], 3, beam_damping_ratio=INF),
        "beam_damping_ratio",
        INF,
        OK,
        "",
    ),
    ("load_vector x_p<0", lambda I: _sys(I).load_vector(-1e-9), "x_p", -1e-9, OK, ""),
    # ---- newmark (dt > 0, t_end >= dt, beta > 0, gamma >= 1/2, load.x in [0, L])
    ("newmark dt inf", lambda I: _sys(I).newmark(_rect(I), INF, 0.1), "dt", INF, OK, ""),
    (
        "newmark beta nan",
        lambda I: _sys(I).newmark(_rect(I), 1e-3, 0.01, beta=NAN),
        "beta",
        NAN,
        OK,
        "",
    ),
    (
        "newmark beta negative",
        lambda I: _sys(I).newmark(_rect(I), 1e-3, 0.01, beta=-0.25),
        "beta",
        -0.25,
        OK,
        "",
    ),
    (
        "newmark gamma nan",
        lambda I: _sys(I).newmark(_rect(I), 1e-3, 0.01, gamma=NAN),
        "gamma",
        NAN,
        OK,
        "",
    ),
    (
        "newmark gamma negative",
        lambda I: _sys(I).newmark(_rect(I), 1e-3, 0.01, gamma=-1.0),
        "gamma",
        -1.0,
        OK,
        "",
    ),
    (
        "newmark gamma<1/2",
        lambda I: _sys(I).newmark(_rect(I), 1e-3, 0.01, gamma=0.4),
        "gamma",
        0.4,
        OK,
        "",
    ),
    # steps beyond MAX_STEPS: the core's count overflowed and every peak came out 0
    (
        "newmark t_end beyond MAX_STEPS steps",
        lambda I: _sys(I).newmark(_rect(I), 1e-300, 1.0),
        "t_end",
        1.0,
        OK,
        "",
    ),
    # linear acceleration (beta = 1/6, gamma = 1/2) beyond its stability limit: inf and NaN
    (
        "newmark conditionally stable dt",
        lambda I: _sys(I).newmark(_rect(I), 1e-3, 0.01, beta=1.0 / 6.0, gamma=0.5),
        "dt",
        1e-3,
        OK,
        "",
    ),
    # ---- peak_response
    (
        "peak exact t_end beyond MAX_STEPS steps",
        lambda I: _sys(I).peak_response(_rect(I), method="exact", dt=1e-4, t_end=3e5),
        "t_end",
        3e5,
        OK,
        "",
    ),
    (
        "peak newmark t_end beyond MAX_STEPS steps",
        lambda I: _sys(I).peak_response(_rect(I), method="newmark", dt=1e-6, t_end=2200.0),
        "t_end",
        2200.0,
        OK,
        "",
    ),
    (
        "peak exact dt 0",
        lambda I: _sys(I).peak_response(_rect(I), method="exact", dt=0.0, t_end=0.1),
        "dt",
        0.0,
        OK,
        "",
    ),
    (
        "peak exact dt nan",
        lambda I: _sys(I).peak_response(_rect(I), method="exact", dt=NAN, t_end=0.1),
        "dt",
        NAN,
        OK,
        "",
    ),
    (
        "peak exact t_end<dt",
        lambda I: _sys(I).peak_response(_rect(I), method="exact", dt=1e-3, t_end=1e-4),
        "t_end",
        1e-4,
        OK,
        "",
    ),
    (
        "peak exact t_end nan",
        lambda I: _sys(I).peak_response(_rect(I), method="exact", dt=1e-3, t_end=NAN),
        "t_end",
        NAN,
        OK,
        "",
    ),
    (
        "peak exact t_end inf",
        lambda I: _sys(I).peak_response(_rect(I), method="exact", dt=1e-3, t_end=INF),
        "t_end",
        INF,
        OK,
        "",
    ),
    (
        "peak exact t_end negative",
        lambda I: _sys(I).peak_response(_rect(I), method="exact", dt=1e-3, t_end=-1.0),
        "t_end",
        -1.0,
        OK,
        "",
    ),
    # (0 was taken as the envelope's default window, where newmark and exact refuse it)
    (
        "peak envelope t_end 0",
        lambda I: _sys(I).peak_response(_rect(I), method="envelope", t_end=0.0),
        "t_end",
        0.0,
        OK,
        "",
    ),
    (
        "peak_estimate envelope t_end negative",
        lambda I: _sys(I).peak_estimate(_rect(I), method="envelope", t_end=-1.0),
        "t_end",
        -1.0,
        OK,
        "",
    ),
    (
        "peak newmark t_end inf",
        lambda I: _sys(I).peak_response(_rect(I), method="newmark", dt=1e-3, t_end=INF),
        "t_end",
        INF,
        OK,
        "",
    ),
    (
        "peak exact load.x<0",
        lambda I: _sys(I).peak_response(_rect(I, -1.0), method="exact", dt=1e-3, t_end=0.01),
        "load.x",
        -1.0,
        OK,
        "",
    ),
    (
        "peak spectrum load.x>L",
        lambda I: _sys(I).peak_response(_rect(I, 121.0), method="spectrum"),
        "load.x",
        121.0,
        OK,
        "",
    ),
    (
        "peak spectrum tuning_threshold 0",
        lambda I: _sys(I).peak_response(_rect(I), method="spectrum", tuning_threshold=0.0),
        "tuning_threshold",
        0.0,
        OK,
        "",
    ),
    (
        "peak spectrum tuning_threshold nan",
        lambda I: _sys(I).peak_response(_rect(I), method="spectrum", tuning_threshold=NAN),
        "tuning_threshold",
        NAN,
        OK,
        "",
    ),
    (
        "peak_estimate tuning_threshold inf",
        lambda I: _sys(I).peak_estimate(_rect(I), tuning_threshold=INF),
        "tuning_threshold",
        INF,
        OK,
        "",
    ),
    (
        "peak_estimate beam_damping_ratio>=1",
        lambda I: _sys(I, zb=1.0).peak_estimate(_rect(I)),
        "beam_damping_ratio",
        1.0,
        OK,
        "",
    ),
    (
        "peak_estimate equipment damping_ratio>=1",
        lambda I: _sys(I, xi=1.0).peak_estimate(_rect(I)),
        "equipment[0].damping_ratio",
        1.0,
        OK,
        "",
    ),
    # ---- response (t finite, >= 0; "exact": non-decreasing)
    ("response exact t nan", lambda I: _sys(I).response(_rect(I), _t(0.0, NAN)), "t", NAN, OK, ""),
    ("response exact t inf", lambda I: _sys(I).response(_rect(I), _t(0.0, INF)), "t", INF, OK, ""),
    ("response exact t<0", lambda I: _sys(I).response(_rect(I), _t(-0.1, 0.0)), "t", -0.1, OK, ""),
    (
        "response exact t decreasing",
        lambda I: _sys(I).response(_rect(I), _t(0.0, 0.2, 0.1)),
        "t",
        0.1,
        OK,
        "",
    ),
    (
        "response exact load.x>L",
        lambda I: _sys(I).response(_rect(I, 130.0), _t(0.0, 0.1)),
        "load.x",
        130.0,
        OK,
        "",
    ),
    (
        "response closed_form t inf",
        lambda I: _sys(I).response(_rect(I), _t(0.0, INF), method="closed_form"),
        "t",
        INF,
        OK,
        "",
    ),
    (
        "response closed_form load.x>L",
        lambda I: _sys(I).response(_rect(I, 130.0), _t(0.0), method="closed_form"),
        "load.x",
        130.0,
        OK,
        "",
    ),
    (
        "response closed_form beam_damping_ratio>=1",
        lambda I: _sys(I, zb=2.0).response(_rect(I), _t(0.0), method="closed_form"),
        "beam_damping_ratio",
        2.0,
        OK,
        "",
    ),
    # ---- perturbation checks reached through the other entry points (modes(): test_perturbation.py)
    (
        "n_modes below tuned mode: peak_estimate",
        lambda I: _sys(I, n=10, mode=12, x=0.3 * L).peak_estimate(_rect(I)),
        "n_modes",
        10,
        OK,
        "",
    ),
    (
        "n_modes below tuned mode: peak_response spectrum",
        lambda I: _sys(I, n=10, mode=12, x=0.3 * L).peak_response(_rect(I), method="spectrum"),
        "n_modes",
        10,
        OK,
        "",
    ),
    (
        "n_modes below tuned mode: closed_form",
        lambda I: _sys(I, n=10, mode=12, x=0.3 * L).response(
            _rect(I), _t(0.0), method="closed_form"
        ),
        "n_modes",
        10,
        OK,
        "",
    ),
    (
        "gamma too large: peak_estimate",
        lambda I: _sys(I, n=5, mass_ratio=1.5).peak_estimate(_rect(I)),
        "gamma",
        1.5,
        OK,
        "",
    ),
    (
        "gamma too large: closed_form",
        lambda I: _sys(I, n=5, mass_ratio=1.5).response(_rect(I), _t(0.0), method="closed_form"),
        "gamma",
        1.5,
        OK,
        "",
    ),
    # ---- response_spectrum (omega: non-empty, each > 0 finite; damping_ratio in [0, 1))
    (
        "spectrum omega 0",
        lambda I: I.response_spectrum(_rect(I), _t(1.0, 0.0), 0.0),
        "omega",
        0.0,
        OK,
        "",
    ),
    (
        "spectrum omega nan",
        lambda I: I.response_spectrum(_rect(I), _t(1.0, NAN), 0.0),
        "omega",
        NAN,
        OK,
        "",
    ),
    (
        "spectrum omega inf",
        lambda I: I.response_spectrum(_rect(I), _t(INF), 0.0),
        "omega",
        INF,
        OK,
        "",
    ),
    (
        "spectrum omega empty",
        lambda I: I.response_spectrum(_rect(I), _t(), 0.0),
        "omega",
        "empty",
        OK,
        "",
    ),
    (
        "spectrum damping_ratio<0",
        lambda I: I.response_spectrum(_rect(I), _t(10.0), -0.1),
        "damping_ratio",
        -0.1,
        OK,
        "",
    ),
    (
        "spectrum damping_ratio nan",
        lambda I: I.response_spectrum(_rect(I), _t(10.0), NAN),
        "damping_ratio",
        NAN,
        OK,
        "",
    ),
    (
        "spectrum damping_ratio inf",
        lambda I: I.response_spectrum(_rect(I), _t(10.0), INF),
        "damping_ratio",
        INF,
        OK,
        "",
    ),
]


@pytest.mark.parametrize(
    "call, name, value, where, reason", [r[1:] for r in ROWS], ids=[r[0] for r in ROWS]
)
def test_bad_input(request, impl, call, name, value, where, reason):
    _bug(request, impl, where, reason)
    with pytest.raises(ValueError, match=_names(name)) as info:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", AccuracyWarning)
            call(impl)
    assert _shown(value) in str(info.value), str(info.value)


# ---- counts beyond MAX_COUNT: the core's 2**63 failed in pybind11's cast ("Unable to cast",
# a RuntimeError), 2**31 said "must be >= 1", and the twin returned an empty array
BIG = [
    ("frequencies n 2**63", lambda I: _beam(I).frequencies(2**63), "n", "9223372036854775808"),
    ("frequencies n -2**63", lambda I: _beam(I).frequencies(-(2**63)), "n", "-9223372036854775808"),
    ("mode_shape i 2**31", lambda I: _beam(I).mode_shape(2**31, 30.0), "i", "2147483648"),
    ("System n_modes 1e10", lambda I: I.System(_beam(I), [], 1e10), "n_modes", "1e+10"),
    (
        "tuned mode MAX_COUNT + 1",
        lambda I: I.Equipment.tuned(_beam(I), I.MAX_COUNT + 1, 0.01, 30.0),
        "mode",
        "1000000001",
    ),
]


@pytest.mark.parametrize("call, name, shown", [c[1:] for c in BIG], ids=[c[0] for c in BIG])
def test_count_beyond_max_count(impl, call, name, shown):
    with pytest.raises(ValueError, match=_names(name)) as info:
        call(impl)
    msg = str(info.value)
    assert "got " + shown in msg, msg
    assert ("<= 1000000000" in msg) == (not shown.startswith("-")), msg


# ---- non-integer counts and non-numbers: TypeError from pybind11, ValueError in the reference
COUNTS = [
    ("System n_modes 1.5", lambda I: I.System(_beam(I), [], 1.5), "n_modes"),
    ("System n_modes nan", lambda I: I.System(_beam(I), [], NAN), "n_modes"),
    ("frequencies n 2.5", lambda I: _beam(I).frequencies(2.5), "n"),
    ("mode_shapes n 2.5", lambda I: _beam(I).mode_shapes(2.5, 10.0), "n"),
    ("tuned mode 1.5", lambda I: I.Equipment.tuned(_beam(I), 1.5, 0.01, 30.0), "mode"),
    (
        "half_sine n_segments 1.5",
        lambda I: I.ImpactLoad.half_sine(1.0, 0.05, 90.0, n_segments=1.5),
        "n_segments",
    ),
    ("Beam EI str", lambda I: I.Beam("big", RHOA, L), "EI"),
    ("System equipment float", lambda I: I.System(_beam(I), [1.0], 3), "equipment"),
]


@pytest.mark.parametrize("call, name", [c[1:] for c in COUNTS], ids=[c[0] for c in COUNTS])
def test_non_integer_count_or_non_number(impl, call, name):
    """Documented divergence: the reference raises ValueError ("must be an integer >= 1") or
    TypeError (not a number); the core's pybind11 layer refuses the argument with a TypeError
    ("incompatible function arguments") whose text lists the signature (with the name) and the
    call. Either way it is refused, and the parameter is named."""
    with pytest.raises((TypeError, ValueError)) as info:
        call(impl)
    assert re.search(_names(name), str(info.value)), str(info.value)


def test_non_integer_mode_number_is_refused(request, impl):
    b = _beam(impl)
    with pytest.raises((TypeError, ValueError), match=_names("i")):
        b.mode_shape(1.9, 30.0)


# ---- arrays of the wrong shape from Python
SHAPES = [
    ("response exact t 2-D", lambda I: _sys(I).response(_rect(I), np.zeros((2, 2))), "t"),
    (
        "response closed_form t 2-D",
        lambda I: _sys(I).response(_rect(I), np.zeros((2, 2)), method="closed_form"),
        "t",
    ),
    (
        "sampled t, p 2-D",
        lambda I: I.ImpactLoad.sampled(np.zeros((2, 2)), np.ones((2, 2)), 90.0),
        "t",
    ),
    (
        "sampled t 2-D, p 1-D",
        lambda I: I.ImpactLoad.sampled(np.array([[0.0, 0.1]]), _t(1.0, 2.0), 90.0),
        "t",
    ),
]


@pytest.mark.parametrize("call, name", [c[1:] for c in SHAPES], ids=[c[0] for c in SHAPES])
def test_wrong_dimension_array_is_a_value_error(request, impl, call, name):
    with pytest.raises(ValueError, match=_names(name)):
        call(impl)


def test_scalar_or_2d_omega(request, impl):
    """A scalar omega is a spectrum of one frequency; a 2-D omega is refused by both
    implementations with a ValueError naming omega (the twin returned omega's shape)."""
    load = _rect(impl)
    s = impl.response_spectrum(load, 30.0, 0.05)
    assert np.asarray(s.SD).shape == (1,) and np.all(np.isfinite(s.SD))
    with pytest.raises(ValueError, match=_names("omega") + ".*one-dimensional.*shape \\(2, 2\\)"):
        impl.response_spectrum(load, np.full((2, 2), 30.0), 0.05)


def test_beam_displacement_2d_positions(request, impl):
    """An array of positions is one axis: a 2-D one is refused naming x, in both."""
    h = _sys(impl, n=3).newmark(_rect(impl), 5e-4, 0.005)
    assert np.asarray(h.beam_displacement(np.full(4, 10.0))).shape == (h.t.size, 4)
    with pytest.raises(ValueError, match=_names("x") + ".*one-dimensional.*shape \\(2, 2\\)"):
        h.beam_displacement(np.full((2, 2), 10.0))


def test_non_numeric_times_are_a_type_error(impl):
    with pytest.raises(TypeError):
        _sys(impl).response(_rect(impl), "abc")
    with pytest.raises(TypeError):
        impl.ImpactLoad.sampled(["a", "b"], [1.0, 2.0], 90.0)


# ---- parity of the "exact" response's time checks (docs/api.md: non-decreasing times)
def test_exact_response_accepts_repeated_times(request, impl):
    h = _sys(impl).response(_rect(impl), _t(0.0, 0.01, 0.01, 0.02))
    d = np.asarray(h.displacement)
    assert np.all(np.isfinite(d)) and np.array_equal(d[1], d[2])


def test_exact_response_of_no_times(request, impl):
    for method in ("exact", "closed_form"):
        h = _sys(impl).response(_rect(impl), _t(), method=method)
        assert np.asarray(h.displacement).shape == (0, _sys(impl).n_dof)


# ---- the sweep (core only: the grid runs on C++ threads)
def _sweep(**kw):
    d: dict[str, Any] = dict(mass_ratio=[0.01], detuning=[0.0], methods=("spectrum",))
    d.update(kw)
    return beamequip.sweep(paper.system(), paper.load(), **d)


SWEEP_ROWS = [
    ("mass_ratio empty", dict(mass_ratio=[]), "mass_ratio", "(0,)"),
    ("mass_ratio 2-D", dict(mass_ratio=[[0.01, 0.02]]), "mass_ratio", "(1, 2)"),
    ("mass_ratio 0", dict(mass_ratio=[0.01, 0.0]), "mass_ratio", 0.0),
    ("mass_ratio nan", dict(mass_ratio=[NAN]), "mass_ratio", NAN),
    ("detuning 2", dict(detuning=[0.0, 2.0]), "detuning", 2.0),
    ("detuning nan", dict(detuning=[NAN]), "detuning", NAN),
    ("position > L", dict(position=[130.0]), "x|position", 130.0),
    ("position at a node", dict(position=[30.0, 0.0]), "x|position", 0.0),
    ("damping_ratio negative", dict(damping_ratio=[-0.1]), "damping_ratio", -0.1),
    ("damping_ratio inf", dict(damping_ratio=[INF]), "damping_ratio", INF),
    ("item out of range", dict(item=1), "item", 1),
    ("item negative", dict(item=-1), "item", -1),
    ("methods empty", dict(methods=()), "methods", "empty"),
    ("methods unknown", dict(methods=("spectrum", "foo")), "methods", "'foo'"),
    ("threads 0", dict(threads=0), "threads", 0),
    # (1.5 ran on one thread, a local run's chunk_size was not looked at)
    ("threads 1.5", dict(threads=1.5), "threads", "1.5"),
    ("chunk_size 0", dict(chunk_size=0), "chunk_size", "0"),
    ("dt 0", dict(dt=0.0, methods=("exact",)), "dt", 0.0),
    ("dt nan", dict(dt=NAN, methods=("exact",)), "dt", NAN),
    ("t_end negative", dict(t_end=-1.0, methods=("exact",)), "t_end", -1.0),
    # (the default window, 0.497844 s, was stretched to one step of dt: a peak of no meaning)
    ("dt above the default window", dict(dt=10.0, methods=("exact",)), "t_end", 0.497844),
    ("t_end inf", dict(t_end=INF, methods=("exact",)), "t_end", INF),
    ("tuning_threshold 0", dict(tuning_threshold=0.0), "tuning_threshold", 0.0),
    ("spectrum unknown", dict(spectrum="foo"), "spectrum", "'foo'"),
    ("mode above n_modes", dict(mode=30), "n_modes", 20),
    ("gamma too large", dict(mass_ratio=[5.0]), "gamma", 5.0),
]


@pytest.mark.parametrize(
    "kw, name, value", [r[1:] for r in SWEEP_ROWS], ids=[r[0] for r in SWEEP_ROWS]
)
def test_sweep_bad_grid(kw, name, value):
    with pytest.raises(ValueError, match=_names(name)) as info:
        _sweep(**kw)
    assert _shown(value) in str(info.value), str(info.value)


def test_sweep_of_another_type_is_a_type_error():
    """None failed on its first attribute (AttributeError: 'NoneType' object has no attribute
    'n_equipment'); now a TypeError naming the parameter, before any other check."""
    with pytest.raises(TypeError, match=r"^base_system must be a System, got NoneType$"):
        beamequip.sweep(None, paper.load(), mass_ratio=[0.01])
    with pytest.raises(TypeError, match=r"^load must be an ImpactLoad, got str$"):
        beamequip.sweep(paper.system(), "load", mass_ratio=[0.01])


def test_sweep_without_equipment():
    bare = beamequip.System(paper.beam(), [], 5)
    with pytest.raises(ValueError, match=r"item must be an index in \[0, 0\), got 0"):
        beamequip.sweep(bare, paper.load(), mass_ratio=[0.01], methods=("spectrum",))


def test_sweep_load_outside_the_beam():
    with pytest.raises(ValueError, match=r"load\.x.*130"):
        beamequip.sweep(
            paper.system(),
            beamequip.ImpactLoad.rectangular(1.0, 0.05, 130.0),
            mass_ratio=[0.01],
            methods=("spectrum",),
        )


def test_sweep_mode_below_one_names_mode():
    with pytest.raises(ValueError, match=_names("mode")):
        _sweep(mode=0)


@pytest.mark.parametrize("method", ["exact", "newmark"])
def test_sweep_t_end_below_dt(method):
    with pytest.raises(ValueError, match=r"t_end.*5e-05"):
        _sweep(methods=(method,), dt=1e-4, t_end=5e-5)


# ================================================================= 2. AccuracyWarning
def _paper(I, **kw):
    return paper.system(impl=I, **kw)


def _fires(f: Callable[[], Any], needle: str) -> list[str]:
    return [m for m in _no_accuracy_warnings(f) if needle in m]


# rule 1: a coupling gamma_ri > 0.1 (beyond Tables 1-2), perturbation results
PERTURBATION_ENTRIES = {
    "modes(perturbation)": lambda s, p: s.modes(method="perturbation"),
    "peak_estimate": lambda s, p: s.peak_estimate(p),
    "peak_response(spectrum)": lambda s, p: s.peak_response(p, method="spectrum"),
    "response(closed_form)": lambda s, p: s.response(p, _t(0.0, 0.05), method="closed_form"),
}


@pytest.mark.parametrize("entry", list(PERTURBATION_ENTRIES))
def test_warns_mass_ratio_beyond_the_tables(impl, entry):
    call = PERTURBATION_ENTRIES[entry]
    # at L/2 the item couples equally to modes 1, 3, 5, ... (at L/4 it would couple twice as
    # strongly to mode 2 as to mode 1: the rule reports the largest gamma_ri)
    s, p = _paper(impl, mass_ratio=0.11, position=L / 2), paper.load(impl=impl)
    with pytest.warns(
        AccuracyWarning,
        match=r"equipment\[0\] has the effective mass ratio gamma = 0\.11 "
        r"against beam mode 1",
    ):
        call(s, p)
    assert not _fires(
        lambda: call(_paper(impl, mass_ratio=0.09, position=L / 2), p), "effective mass ratio"
    )
    # the exact analyses have no such restriction
    assert not _fires(lambda: s.modes(), "effective mass ratio")


# rule 2: detuned with a < |alpha| <= 1.5 a, a = min(tau gamma^(1/2), 6 - 4 sqrt(2))
@pytest.mark.parametrize("entry", list(PERTURBATION_ENTRIES))
def test_warns_detuned_near_the_tuning_threshold(impl, entry):
    call = PERTURBATION_ENTRIES[entry]
    p = paper.load(impl=impl)
    a = 3.0 * math.sqrt(0.001)  # tau = 3, gamma = 0.001: the threshold 0.0949
    with pytest.warns(
        AccuracyWarning, match=r"equipment\[0\] is treated as detuned from beam mode 1"
    ):
        call(_paper(impl, mass_ratio=0.001, detuning=1.2 * a), p)
    for alpha in (0.9 * a, 1.6 * a):  # tuned; or far enough from the threshold
        assert not _fires(
            lambda: call(_paper(impl, mass_ratio=0.001, detuning=alpha), p), "detuned"
        )
    # the threshold moves with tuning_threshold (tau = 1: 1.2 a is beyond 1.5 x 1 sqrt(gamma))
    s = _paper(impl, mass_ratio=0.001, detuning=1.2 * a)
    assert not _fires(lambda: s.modes(method="perturbation", tuning_threshold=1.0), "detuned")


# rule 8: a tuned item damped beyond VALIDATED_DAMPING = 0.1, the closed form and §4 (not the
# perturbation's undamped modes, not the exact or envelope results)
@pytest.mark.parametrize("entry", [e for e in PERTURBATION_ENTRIES if e != "modes(perturbation)"])
def test_warns_tuned_item_damped_beyond_the_checks(impl, entry):
    call = PERTURBATION_ENTRIES[entry]
    p = paper.load(impl=impl)
    with pytest.warns(
        AccuracyWarning,
        match=r"equipment\[0\] has the damping ratio 0\.15 and is tuned to beam mode 1, beyond 0\.1",
    ):
        call(_paper(impl, damping_ratio=0.15), p)
    assert not _fires(lambda: call(_paper(impl, damping_ratio=0.09), p), "damping ratio")
    # a detuned item (alpha = 0.5, beyond the threshold 0.3 at gamma = 0.01) is not a tuned pair
    assert not _fires(
        lambda: call(_paper(impl, damping_ratio=0.5, detuning=0.5), p), "damping ratio"
    )
    s = _paper(impl, damping_ratio=0.15)
    for other in (
        lambda: s.modes(method="perturbation"),
        lambda: s.peak_response(p, method="exact"),
        lambda: s.peak_response(p, method="envelope"),
    ):
        assert not _fires(other, "damping ratio")


# rule 3: fewer than 20 steps per period for modes up to 3 max(item frequencies, Omega_1)
STEP_ENTRIES = {
    "newmark": lambda s, p, dt: s.newmark(p, dt, 0.06),
    "peak_response(newmark)": lambda s, p, dt: s.peak_response(
        p, method="newmark", dt=dt, t_end=0.06
    ),
    "peak_response(exact)": lambda s, p, dt: s.peak_response(p, method="exact", dt=dt, t_end=0.06),
}


@pytest.mark.parametrize("entry", list(STEP_ENTRIES))
def test_warns_coarse_time_step(impl, entry):
    call = STEP_ENTRIES[entry]
    s, p = _paper(impl), paper.load(impl=impl)
    w = max(s.equipment[0].frequency, float(s.beam.frequencies(1)[0]))
    dt_max = 2 * math.pi / (20 * 3 * w)  # 7.1e-4 s for the paper's example
    with pytest.warns(AccuracyWarning, match=r"steps per period"):
        call(s, p, 1.05 * dt_max)
    assert not _fires(lambda: call(s, p, 0.95 * dt_max), "steps per period")
    # a stiff item raises the frequency that must be resolved
    b = _beam(impl)
    stiff = impl.System(b, [impl.Equipment(0.01, 0.01 * (10 * w) ** 2, 0.0, L / 4)], 40)
    with pytest.warns(AccuracyWarning, match=r"steps per period"):
        call(stiff, p, 0.95 * dt_max)


# rule 4: Omega_n < max(3 x highest item frequency, 3 x 2 pi / t_rise)
TRUNCATION_ENTRIES = {
    "newmark": lambda s, p: s.newmark(p, 1e-4, 0.01),
    "peak_response(newmark)": lambda s, p: s.peak_response(
        p, method="newmark", dt=1e-4, t_end=0.01
    ),
    "peak_response(exact)": lambda s, p: s.peak_response(p, method="exact", dt=1e-4, t_end=0.01),
    "peak_response(spectrum)": lambda s, p: s.peak_response(p, method="spectrum"),
    "peak_estimate": lambda s, p: s.peak_estimate(p),
    "response(exact)": lambda s, p: s.response(p, _t(0.0, 0.01)),
    "response(closed_form)": lambda s, p: s.response(p, _t(0.0, 0.01), method="closed_form"),
}


@pytest.mark.parametrize("entry", list(TRUNCATION_ENTRIES))
def test_warns_too_few_beam_modes(impl, entry):
    call = TRUNCATION_ENTRIES[entry]
    p = paper.load(impl=impl)  # rectangular, 0.05 s: 3 x 2pi/0.05 = 377 rad/s
    # item at Omega_1 = 147.5: needed = max(442.6, 377) -> Omega_2 = 590 suffices
    with pytest.warns(
        AccuracyWarning, match=r"n_modes = 1 retains beam modes up to .*use n_modes >= 2"
    ):
        call(_paper(impl, n_modes=1), p)
    assert not _fires(lambda: call(_paper(impl, n_modes=2), p), "retains beam modes")
    # a fast load: a half-sine of 10 ms rises in td/pi = 3.2 ms -> 5922 rad/s -> n_modes >= 7
    fast = impl.ImpactLoad.half_sine(1.0, 0.01, 0.75 * L)
    with pytest.warns(AccuracyWarning, match=r"n_modes = 6 .*use n_modes >= 7"):
        call(_paper(impl, n_modes=6), fast)
    assert not _fires(lambda: call(_paper(impl, n_modes=7), fast), "retains beam modes")


def test_exact_modes_and_spectrum_never_warn(impl):
    s, p = _paper(impl, mass_ratio=0.5, n_modes=1), paper.load(impl=impl)
    assert _no_accuracy_warnings(lambda: s.modes()) == []
    assert _no_accuracy_warnings(lambda: impl.response_spectrum(p, _t(10.0, 100.0), 0.0)) == []


def test_the_warning_class_is_shared():
    assert beamequip.AccuracyWarning is beamequip._core.AccuracyWarning is AccuracyWarning
    assert issubclass(AccuracyWarning, UserWarning)


PAPER_CALLS = {
    "modes(exact)": lambda s, p: s.modes(),
    "modes(perturbation)": lambda s, p: s.modes(method="perturbation"),
    "default_t_end": lambda s, p: s.default_t_end(p),
    "newmark": lambda s, p: s.newmark(p, 1e-4, 0.1),
    "peak_response(newmark)": lambda s, p: s.peak_response(p, t_end=0.2),
    "peak_response(exact)": lambda s, p: s.peak_response(p, method="exact"),
    "peak_response(spectrum)": lambda s, p: s.peak_response(p, method="spectrum"),
    "peak_estimate": lambda s, p: s.peak_estimate(p),
    "response(exact)": lambda s, p: s.response(p, np.linspace(0.0, 0.2, 201)),
    "response(closed_form)": lambda s, p: s.response(
        p, np.linspace(0.0, 0.2, 201), method="closed_form"
    ),
}


@pytest.mark.parametrize("entry", list(PAPER_CALLS))
def test_paper_default_example_issues_no_warning(impl, entry):
    s, p = paper.system(impl=impl), paper.load(impl=impl)
    assert _no_accuracy_warnings(lambda: PAPER_CALLS[entry](s, p)) == []


def test_exactly_tuned_item_issues_no_warning_of_any_kind(request, impl):
    s, p = paper.system(impl=impl), paper.load(impl=impl)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        s.modes(method="perturbation")
        s.peak_estimate(p)


def test_paper_default_sweep_issues_no_warning():
    assert _no_accuracy_warnings(lambda: _sweep(methods=("spectrum", "exact"), t_end=0.2)) == []


def test_sweep_warns_beyond_the_tables():
    with pytest.warns(AccuracyWarning, match="effective mass ratio"):
        _sweep(mass_ratio=[0.2], position=[L / 2])


# ========================================================================= 3. never NaN
def _extreme_cases(I) -> dict[str, tuple[Any, Any]]:
    b = _beam(I)
    W1 = float(b.frequencies(1)[0])
    mb = RHOA * L
    P = _rect(I)
    return {
        "item on a support x=0": (I.System(b, [I.Equipment(0.05, 0.05 * W1**2, 0.01, 0.0)], 6), P),
        "item on a support x=L, undamped": (
            I.System(b, [I.Equipment(0.05, 0.05 * W1**2, 0.0, L)], 6),
            P,
        ),
        "load at a support x=0": (_sys(I, n=6), _rect(I, 0.0)),
        "load at a support x=L (half-sine)": (_sys(I, n=6), I.ImpactLoad.half_sine(1.0, 0.01, L)),
        "load at a node of the tuned mode": (_sys(I, n=6, mode=2, x=L / 4), _rect(I, L / 2)),
        "tiny mass (1e-12 of the beam)": (
            I.System(b, [I.Equipment(1e-12 * mb, 1e-12 * mb * W1**2, 0.0, 30.0)], 6),
            P,
        ),
        "tuned gamma 1e-12": (_sys(I, n=6, mass_ratio=1e-12, xi=0.0), P),
        "huge mass (1e6 x the beam), tuned": (
            I.System(b, [I.Equipment(1e6 * mb, 1e6 * mb * W1**2, 0.0, 30.0)], 6),
            P,
        ),
        "huge mass on a soft spring": (I.System(b, [I.Equipment(1e6 * mb, 1.0, 0.0, 30.0)], 6), P),
        "zero damping everywhere": (_sys(I, n=6, xi=0.0), P),
        "detuning 1.999": (_sys(I, n=6, detuning=1.999), P),
        "detuning 1.999, n_modes 70": (_sys(I, n=70, detuning=1.999), P),
        "detuning -1.999": (_sys(I, n=6, detuning=-1.999), P),
        "critically damped item": (_sys(I, n=3, xi=1.0), P),
        "critically damped beam": (_sys(I, n=3, zb=1.0), P),
        "zero amplitude": (_sys(I, n=6), _rect(I, amplitude=0.0)),
        "load starting late": (
            _sys(I, n=6),
            I.ImpactLoad.sampled(_t(0.5, 0.6), _t(1.0, 1.0), 90.0),
        ),
        "no equipment": (I.System(b, [], 4), P),
        "two identical items": (I.System(b, [I.Equipment.tuned(b, 1, 0.01, 30.0)] * 2, 4), P),
    }


_T = np.linspace(0.0, 0.1, 21)
NEVER_NAN_CALLS = {
    "modes(exact)": lambda s, p: (s.modes().frequencies, s.modes().shapes),
    "modes(perturbation)": lambda s, p: (
        s.modes(method="perturbation").frequencies,
        s.modes(method="perturbation").shapes,
    ),
    "newmark": lambda s, p: (
        s.newmark(p, 1e-3, 0.1).displacement,
        s.newmark(p, 1e-3, 0.1).acceleration,
    ),
    "peak_response(newmark)": lambda s, p: s.peak_response(p, method="newmark", dt=1e-3, t_end=0.1),
    "peak_response(exact)": lambda s, p: s.peak_response(p, method="exact", dt=1e-3, t_end=0.1),
    "peak_response(spectrum)": lambda s, p: s.peak_response(p, method="spectrum"),
    "response(exact)": lambda s, p: (
        s.response(p, _T).displacement,
        s.response(p, _T).acceleration,
        s.response(p, _T).equipment_relative_displacement,
    ),
    "response(closed_form)": lambda s, p: s.response(p, _T, method="closed_form").displacement,
    "default_t_end": lambda s, p: s.default_t_end(p),
}


@pytest.mark.parametrize("case", list(_extreme_cases(_ref)))
def test_extreme_but_valid_inputs_never_give_nan(impl, case):
    s, p = _extreme_cases(impl)[case]
    for name, call in NEVER_NAN_CALLS.items():
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", AccuracyWarning)
            try:
                out = call(s, p)
            except ValueError:
                continue  # a clear refusal (n_modes too small, gamma too large, over-damped ...)
        for a in out if isinstance(out, tuple) else (out,):
            assert np.all(np.isfinite(np.asarray(a, dtype=float))), f"{name}: {a}"


def test_extreme_detuning_default_window_is_finite(impl):
    for alpha in (1.999, -1.999):
        t = _sys(impl, n=6, detuning=alpha).default_t_end(_rect(impl))
        assert math.isfinite(t) and t > 0.05


# ---- extreme values that do give NaN/inf today
def test_damping_ratio_of_a_tiny_item(request, impl):
    e = impl.Equipment(1e-200, 1e-200, 0.0, 30.0)
    assert e.damping_ratio == 0.0
    assert impl.Equipment(1e-200, 1e-200, 2e-200, 30.0).damping_ratio == pytest.approx(1.0)


@pytest.mark.parametrize(
    "EI_, rhoA_, L_", [(1e300, 1e-300, 1.0), (1e-300, 1e300, 1e10)], ids=["overflow", "underflow"]
)
def test_beam_frequencies_are_positive_and_finite(request, impl, EI_, rhoA_, L_):
    try:
        b = impl.Beam(EI_, rhoA_, L_)
    except ValueError:
        return
    w = b.frequencies(2)
    assert np.all(np.isfinite(w)) and np.all(w > 0)


def test_spectrum_estimate_of_a_huge_load_does_not_overflow(request, impl):
    s = _sys(impl, n=6)
    est = s.peak_response(_rect(impl, amplitude=1e200), method="spectrum")
    unit = s.peak_response(_rect(impl), method="spectrum")
    assert np.all(np.isfinite(est))
    np.testing.assert_allclose(est, 1e200 * unit, rtol=1e-12)


# ====================================================== 4. failures inside the core
def _stiff(I, k):
    """A 1 lb s^2/in item on the paper's beam at L/4 with spring k: omega = sqrt(k)."""
    return I.System(_beam(I), [I.Equipment(1.0, k, 0.0, L / 4)], 3)


def test_numerically_indefinite_stiffness_is_an_exception(request, impl):
    """k = 1e25 on the paper's beam: K = [[k, -k phi], [-k phi, Omega^2 + k phi^2]] is positive
    definite in exact arithmetic but its Schur complement Omega_1^2 ~ 2e4 is below the round-off
    of k phi^2 ~ 1e24: the eigen-solve finds a negative eigenvalue."""
    s = _stiff(impl, 1e25)
    with pytest.raises((RuntimeError, ValueError), match="positive definite"):
        s.modes()
    with pytest.raises((RuntimeError, ValueError), match="positive definite"):
        s.default_t_end(_rect(impl))


def test_indefinite_effective_stiffness_is_an_exception_or_the_rigid_limit(impl):
    """Newmark's Keff = K + g/(b dt) C + M/(b dt^2) at k = 1e25. The reference factors it
    densely and fails (numpy.linalg.LinAlgError('Matrix is not positive definite'), a
    ValueError). The core solves Keff = D + k w w^T by Woodbury, with D and k positive, so
    nothing is lost to round-off and it must give the rigidly mounted item: the k = 1e12
    history (omega = 1e6 rad/s, Omega_1^2/omega^2 ~ 2e-8 from rigid), to 1e-6."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AccuracyWarning)
        if impl is _ref:
            with pytest.raises((RuntimeError, ValueError), match="positive definite"):
                _stiff(impl, 1e25).newmark(_rect(impl), 1e-3, 0.01)
            return
        stiff = _stiff(impl, 1e25).newmark(_rect(impl), 1e-3, 0.3).displacement
        rigid = _stiff(impl, 1e12).newmark(_rect(impl), 1e-3, 0.3).displacement
    np.testing.assert_allclose(stiff, rigid, rtol=0, atol=1e-6 * np.abs(rigid).max())


def test_ill_conditioned_stiffness_does_not_give_a_plausible_wrong_frequency(request, impl):
    """k = 1e20 (a 'rigid' mount, omega = 1e10 rad/s): the fundamental must be that of the
    rigidly attached mass, which k = 1e12 gives to 1e-8 (both implementations agree there), or
    the call must refuse or warn."""
    rigid = float(_stiff(impl, 1e12).modes().frequencies[0])
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        try:
            w = float(_stiff(impl, 1e20).modes().frequencies[0])
        except (ValueError, RuntimeError):
            return
    if any(issubclass(r.category, AccuracyWarning) for r in rec):
        return
    assert w == pytest.approx(rigid, rel=1e-3, abs=0.0)


@pytest.mark.parametrize("n", [1001, 2000])
def test_too_many_modes_are_refused_before_the_eigen_solve(impl, n):
    """The diagonal of M^-1/2 K M^-1/2 bounds the spread from below (lambda_max >= its largest
    entry, lambda_min <= its smallest): from about 1000 pinned beam modes (Omega_n/Omega_1 =
    n^2) it proves the spread beyond 1e12, and the call is refused before the O(N^3) solve,
    'got at least ...' (the solve came first, the refusal after it).
    The limit value shown has the digits that set it apart from 1e+12."""
    s = _sys(impl, n=n)
    # the top entry is Omega_n^2 + k phi_n(x)^2, the smallest the tuned item's k/m = Omega_1^2:
    # the bound is (Omega_n / Omega_1)^2 = n^4 on the pinned beam, raised by k phi_n^2 / Omega_1^2
    # (a few 1e-6 of it here)
    lower = (n**2 + 0.0) ** 2
    with pytest.raises(ValueError, match=_names("K") + r".*the \d+ beam modes retained") as info:
        s.modes()
    msg = str(info.value)
    assert "got at least " in msg, msg
    assert info.value.shown.startswith("at least ")
    bound = float(info.value.shown.removeprefix("at least "))
    assert 1e12 < lower <= bound <= lower * (1.0 + 1e-4), bound


def test_envelope_window_beyond_its_samples_is_refused() -> None:
    """The envelope's search samples the free vibration 8 times a period of its fastest pole;
    at t_end = 1e17 s their count overflowed, and the core returned the peak during the pulse
    alone (3.33e-6 for 1.014e-5) without a word. Beyond MAX_STEPS samples it refuses, naming
    t_end. (The twin's scan holds its samples in memory: it runs out of it first.)"""
    s = _sys(beamequip, n=20)
    with pytest.raises(ValueError, match=_names("t_end") + r".*samples of the envelope's search"):
        s.peak_response(_rect(beamequip), method="envelope", t_end=1e17)


def test_linear_acceleration_within_its_stability_limit(impl) -> None:
    """beta = 1/6, gamma = 1/2 is stable for omega_max dt <= 2 sqrt(3): at half that dt the
    history is finite and its peak the average-acceleration one's to 1e-3 (both second order;
    the item's mode takes ~1e4 steps a period here, an error ~(omega dt)^2 / 12 ~ 1e-9, and the
    highest modes, near the limit, carry a share of the peak far below 1e-3)."""
    s = _sys(impl)
    w_max = float(np.max(s.modes().frequencies))
    dt = 0.5 * 2.0 * math.sqrt(3.0) / w_max
    lin = s.newmark(_rect(impl), dt, 0.1, beta=1.0 / 6.0, gamma=0.5).equipment_displacement
    avg = s.newmark(_rect(impl), dt, 0.1).equipment_displacement
    assert np.all(np.isfinite(lin))
    np.testing.assert_allclose(np.max(np.abs(lin)), np.max(np.abs(avg)), rtol=1e-3, atol=0.0)


def test_required_n_modes_checks_its_points(impl) -> None:
    """An item or a load off the beam: refused as System refuses them (it returned 2)."""
    beam = _beam(impl)
    item = impl.Equipment.tuned(beam, 1, 0.01, 30.0)
    far = impl.Equipment(1.0, 1e4, 0.0, 300.0)
    with pytest.raises(ValueError, match=_names("load.x") + r".*got 300"):
        impl.required_n_modes(beam, [item], impl.ImpactLoad.rectangular(1.0, 0.05, 300.0))
    with pytest.raises(ValueError, match=r"equipment\[1\]\.x.*got 300"):
        impl.required_n_modes(beam, [item, far], impl.ImpactLoad.rectangular(1.0, 0.05, 90.0))
    assert impl.required_n_modes(beam, [item], impl.ImpactLoad.rectangular(1.0, 0.05, 90.0)) >= 1
