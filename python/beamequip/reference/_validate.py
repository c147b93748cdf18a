"""Input validation shared by every class of :mod:`beamequip.reference`.

Every failed check raises :class:`beamequip.InvalidArgumentError` (a ``ValueError``, the class
the C++ core raises too) with the message form fixed by ``docs/api.md``::

    "<name> must be <requirement>, got <value>"

and the parts as attributes (``parameter``, ``requirement``, ``value``, ``item``); numbers are
printed with ``f"{v:.6g}"`` (the C++ core's ``snprintf("%.6g")`` prints the same text). NaN and
infinity are rejected everywhere.
"""

from __future__ import annotations

import math
import operator
from collections.abc import Sequence
from typing import Any, NoReturn

import numpy as np

from .._errors import InvalidArgumentError, format_value
from ._constants import MAX_COUNT, MAX_STEPS

__all__ = [
    "fail",
    "fmt",
    "as_float",
    "finite",
    "positive",
    "nonnegative",
    "integer_at_least",
    "in_beam",
    "point",
    "finite_array",
    "in_beam_array",
    "choice",
    "step_count",
]


fmt = format_value
"""Format a value for a message (``%.6g`` for numbers, strings quoted)."""


def fail(
    name: str, requirement: str, value: Any, *, shown: str | None = None, item: int | None = None
) -> NoReturn:
    """Raise ``InvalidArgumentError("<name> must be <requirement>, got <value>")``.

    ``value`` is the bad value: a number, or a string as the message shows it (``"'foo'"``,
    ``"an empty list"``); ``item`` the equipment index the parameter belongs to.
    """
    if isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, bool):
        value = float(value)
    raise InvalidArgumentError(name, requirement, value, shown=shown, item=item)


def as_float(name: str, value: Any) -> float:
    """Convert ``value`` to ``float``; a non-number is a ``TypeError`` naming ``name``."""
    if isinstance(value, bool):
        raise TypeError(f"{name} must be a real number, got {value!r}")
    try:
        return float(value)
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be a real number, got {value!r}") from None


def finite(name: str, value: Any) -> float:
    """Return ``value`` as ``float`` after checking that it is finite."""
    v = as_float(name, value)
    if not math.isfinite(v):
        fail(name, "finite", v)
    return v


def positive(name: str, value: Any) -> float:
    """Return ``value`` as ``float`` after checking ``0 < value < inf``."""
    v = as_float(name, value)
    if not (math.isfinite(v) and v > 0.0):
        fail(name, "positive and finite", v)
    return v


def nonnegative(name: str, value: Any) -> float:
    """Return ``value`` as ``float`` after checking ``0 <= value < inf``."""
    v = as_float(name, value)
    if not (math.isfinite(v) and v >= 0.0):
        fail(name, "non-negative and finite", v)
    return v


def integer_at_least(name: str, value: Any, minimum: int) -> int:
    """Return ``value`` as ``int`` after checking it is an integer ``>= minimum``.

    Integral floats (``3.0``) are accepted; ``3.5``, NaN and booleans are not.
    """
    if isinstance(value, bool):
        raise TypeError(f"{name} must be an integer, got {value!r}")
    try:
        n = operator.index(value)
        shown = str(n)
    except TypeError:
        v = as_float(name, value)
        if not (math.isfinite(v) and v == math.floor(v)):
            fail(name, f"an integer >= {minimum}", v)
        n, shown = int(v), fmt(v)  # as the core shows a float
    if n > MAX_COUNT:
        fail(name, f"<= {MAX_COUNT} (the largest count the core takes, MAX_COUNT)", n, shown=shown)
    if n < minimum:
        fail(name, f">= {minimum}", n, shown=shown)
    return int(n)


def in_beam(name: str, value: Any, length: float) -> float:
    """Return a position as ``float`` after checking it is finite and in ``[0, L]``."""
    v = finite(name, value)
    if not (0.0 <= v <= length):
        fail(name, f"in [0, L] = [0, {fmt(length)}]", v)
    return v


def point(name: str, value: Any) -> float | str:
    """A point some structure may have: a non-empty name (a str, a point of a ModalStructure)
    or a finite coordinate (a float, along a beam). Whether the structure has it is the
    structure's ``check_point``."""
    if isinstance(value, str):
        if not value:
            fail(name, "a non-empty point name", "''")
        return value
    return finite(name, value)


def finite_array(name: str, value: Any) -> np.ndarray:
    """Return ``value`` as a float64 array (a copy) whose entries are all finite."""
    try:
        arr = np.array(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be an array of real numbers") from None
    bad = ~np.isfinite(arr)
    if bad.any():
        first = arr.reshape(-1)[np.flatnonzero(bad.reshape(-1))[0]]
        fail(name, "finite", first)
    return arr


def in_beam_array(name: str, value: Any, length: float) -> np.ndarray:
    """Array version of :func:`in_beam`: the first bad entry is reported."""
    arr = finite_array(name, value)
    bad = (arr < 0.0) | (arr > length)
    if bad.any():
        first = arr.reshape(-1)[np.flatnonzero(bad.reshape(-1))[0]]
        fail(name, f"in [0, L] = [0, {fmt(length)}]", first)
    return arr


def choice(name: str, value: Any, valid: Sequence[str]) -> str:
    """Check that a ``method=`` style string is one of ``valid``."""
    if not isinstance(value, str) or value not in valid:
        listed = ", ".join(repr(v) for v in valid)
        fail(name, f"one of {listed}", fmt(value))
    return value


def step_count(dt: Any, t_end: Any) -> int:
    """The steps of a time grid t_k = k dt, k = 0 .. floor(t_end/dt + 1e-9): dt positive and
    finite, t_end finite and >= dt, at most MAX_STEPS steps (the core's rule, docs/api.md)."""
    dtv = positive("dt", dt)
    te = finite("t_end", t_end)
    if not te >= dtv:
        fail("t_end", f">= dt ({fmt(dtv)})", te)
    steps = math.floor(te / dtv + 1e-9)
    if not steps <= MAX_STEPS:
        fail("t_end", f"<= {fmt(MAX_STEPS * dtv)} ({MAX_STEPS} steps of dt = {fmt(dtv)})", te)
    return int(steps)
