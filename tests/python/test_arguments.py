"""The arguments of System.peak_response and System.peak_estimate.

The core binds these two hot methods as (self, *args, **kwargs) and matches the arguments to
the parameters itself (python/bindings/arguments.hpp), because pybind11's matching of a call
with a keyword costs about 1k instructions for each declared parameter. These tests hold the
core to the signature of the NumPy twin: the same parameters, kinds and defaults, the same
results however the arguments are given, and a TypeError naming the fault where Python would
raise one for a function of that signature.
"""

from __future__ import annotations

import ast
import inspect
from types import ModuleType
from typing import Any

import numpy as np
import pytest

METHODS = ("peak_response", "peak_estimate")


def _system(impl: ModuleType) -> Any:
    b = impl.Beam(1.728e10, 0.3729, 120.0)
    return impl.System(b, [impl.Equipment.tuned(b, 1, 0.01, 30.0, 0.0, 0.02)], 20)


def _load(impl: ModuleType) -> Any:
    return impl.ImpactLoad.rectangular(1.0, 0.05, 90.0)


def _docstring_parameters(doc: str) -> list[tuple[str, bool, Any]]:
    """(name, keyword-only, default) of each parameter after self, from the signature on the
    first line of a core docstring (parsed as the header of a Python function)."""
    header = doc.splitlines()[0]
    fn = ast.parse(f"def {header}: pass").body[0]
    assert isinstance(fn, ast.FunctionDef)
    a = fn.args
    positional = [x.arg for x in a.args][1:]  # after self
    defaults = [None] * (len(a.args) - len(a.defaults)) + list(a.defaults)
    out = [
        (name, False, inspect.Parameter.empty if d is None else ast.literal_eval(d))
        for name, d in zip(positional, defaults[1:], strict=True)
    ]
    out += [
        (x.arg, True, ast.literal_eval(d))
        for x, d in zip(a.kwonlyargs, a.kw_defaults, strict=True)
        if d is not None
    ]
    return out


@pytest.mark.parametrize("method", METHODS)
def test_the_core_has_the_signature_of_the_twin(core, reference, method) -> None:
    """Parameter names, kinds (positional or keyword-only) and defaults, one by one."""
    got = _docstring_parameters(getattr(core.System, method).__doc__)
    want = [
        (p.name, p.kind == inspect.Parameter.KEYWORD_ONLY, p.default)
        for p in inspect.signature(getattr(reference.System, method)).parameters.values()
        if p.name != "self"
    ]
    assert got == want


@pytest.mark.parametrize("impl_name", ["reference", "core"])
def test_the_same_peaks_however_the_arguments_are_given(request, impl_name) -> None:
    impl = request.getfixturevalue(impl_name)
    s, p = _system(impl), _load(impl)
    by_keyword = s.peak_response(p, method="envelope", tolerance=0.01)
    calls = [
        s.peak_response(p, "envelope"),
        s.peak_response(p, "envelope", 1e-4, None, 3.0),
        s.peak_response(load=p, method="envelope"),
        s.peak_response(p, tuning_threshold=3.0, method="envelope", modes="perturbation"),
        s.peak_response(p, method="envelope", t_end=None, dt=np.float64(1e-4)),
    ]
    for c in calls:
        np.testing.assert_array_equal(c, by_keyword)  # one computation: bit for bit
    est = s.peak_estimate(p, method="envelope")
    assert est[0].estimate == s.peak_estimate(p, 3.0, "residual_psv", "envelope")[0].estimate
    assert est[0].estimate == by_keyword[0]


@pytest.mark.parametrize("impl_name", ["reference", "core"])
@pytest.mark.parametrize(
    "call, words",
    [
        # a keyword-only parameter given by position
        (lambda s, p: s.peak_response(p, "envelope", 1e-4, None, 3.0, "exact"), ["positional"]),
        (lambda s, p: s.peak_estimate(p, 3.0, "psv", "envelope", "exact"), ["positional"]),
        (lambda s, p: s.peak_response(p, method="envelope", mode="exact"), ["mode"]),
        (lambda s, p: s.peak_response(p, "envelope", method="exact"), ["multiple", "method"]),
        (
            lambda s, p: s.peak_estimate(p, 3.0, tuning_threshold=2.0),
            ["multiple", "tuning_threshold"],
        ),
        (lambda s, p: s.peak_response(), ["load"]),
        (lambda s, p: s.peak_estimate(method="envelope"), ["load"]),
    ],
    ids=[
        "kw-only-by-position",
        "kw-only-by-position-2",
        "unknown",
        "twice",
        "twice-2",
        "missing",
        "missing-2",
    ],
)
def test_a_call_python_would_refuse_is_a_type_error(request, impl_name, call, words) -> None:
    """The faults of the call itself (not of a value): TypeError, the parameter named."""
    impl = request.getfixturevalue(impl_name)
    with pytest.raises(TypeError) as info:
        call(_system(impl), _load(impl))
    for w in words:
        assert w in str(info.value), str(info.value)


@pytest.mark.parametrize(
    "call, name",
    [
        (lambda s, p: s.peak_response(p, method="envelope", dt="a"), "dt"),
        (lambda s, p: s.peak_response(p, method=3), "method"),
        (lambda s, p: s.peak_response(None), "load"),
        (lambda s, p: s.peak_response(3.0, "envelope"), "load"),
        (lambda s, p: s.peak_response(p, method="envelope", t_end="x"), "t_end"),
        (lambda s, p: s.peak_response(p, method="envelope", tolerance=None), "tolerance"),
        (lambda s, p: s.peak_estimate(p, modes=1.0, method="envelope"), "modes"),
        (lambda s, p: s.peak_estimate(p, tuning_threshold=[3.0]), "tuning_threshold"),
    ],
    ids=["dt", "method", "load-none", "load-float", "t_end", "tolerance", "modes", "tau"],
)
def test_a_value_of_the_wrong_type_is_a_type_error_naming_it(core, call, name) -> None:
    """The core's message: "peak_response(): dt must be float, got str"."""
    with pytest.raises(TypeError) as info:
        call(_system(core), _load(core))
    assert f"(): {name} must be " in str(info.value), str(info.value)


def test_values_are_still_checked_by_the_core(core) -> None:
    """A value of the right type but out of range is the core's ValueError, as before."""
    s, p = _system(core), _load(core)
    with pytest.raises(ValueError, match="tuning_threshold"):
        s.peak_response(p, method="envelope", tuning_threshold=-1.0)
    with pytest.raises(ValueError, match="method"):
        s.peak_estimate(p, method="nope")
    with pytest.raises(ValueError, match="tolerance"):
        s.peak_estimate(p, method="envelope", tolerance=1.5)
