"""The error class of beamequip (pure Python: raised by the C++ core and the NumPy twin alike)."""

from __future__ import annotations

from typing import Any

__all__ = ["InvalidArgumentError", "format_value"]


def format_value(value: Any) -> str:
    """A bad value as every message shows it: numbers as ``%.6g``, strings quoted."""
    if isinstance(value, str):
        return repr(value)
    try:
        return f"{value:.6g}"
    except (TypeError, ValueError):
        return repr(value)


class InvalidArgumentError(ValueError):
    """A bad input: ``"<parameter> must be <requirement>, got <value>"``.

    Attributes
    ----------
    parameter : str
        The parameter as the API spells it (``"EI"``, ``"equipment[0].x"``, ``"t[3]"``).
    requirement : str
        What it must be (``"positive and finite"``).
    value : float or str
        The bad value: a float when it is a number, else as the message shows it
        (``"'foo'"``, ``"an empty list"``, ``"shape (2, 2)"``).
    shown : str
        The bad value as the message shows it (``%.6g`` for numbers).
    item : int or None
        The equipment index (0-based) the parameter belongs to, if any.
    """

    def __init__(
        self,
        parameter: str,
        requirement: str,
        value: Any,
        *,
        shown: str | None = None,
        item: int | None = None,
    ) -> None:
        self.parameter = parameter
        self.requirement = requirement
        self.value = value
        if shown is None:
            shown = value if isinstance(value, str) else format_value(value)
        self.shown = shown
        self.item = item
        super().__init__(f"{parameter} must be {requirement}, got {self.shown}")

    def __reduce__(self) -> tuple[Any, ...]:
        return (_rebuild, (self.parameter, self.requirement, self.value, self.shown, self.item))


def _rebuild(
    parameter: str, requirement: str, value: Any, shown: str, item: int | None
) -> InvalidArgumentError:
    return InvalidArgumentError(parameter, requirement, value, shown=shown, item=item)
