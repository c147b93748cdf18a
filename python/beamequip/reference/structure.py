"""The primary structure as every formula sees it (the core's ``structure.hpp``): natural
frequencies Ω_i, mass-normalized mode shapes φ_i at the attachment and load points, modal
damping ratios. :class:`~beamequip.reference.Beam` and
:class:`~beamequip.reference.ModalStructure` are the two kinds."""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import Any

import numpy as np

from . import _validate as _v
from ._constants import NODE_TOLERANCE

__all__ = ["MAX_MODES", "Structure"]

MAX_MODES: int = 100000
"""The largest mode number the searches by frequency consider on a beam (the core's
``Structure::kMaxModes``)."""


class Structure(ABC):
    """The interface of a primary structure (abstract: not constructed directly).

    Modes are numbered from 1, frequencies ascend in i and shapes are mass-normalized, so
    that the structure's generalized mass is the identity and its stiffness diag(Ω_i²)
    (Eq. 1.2).
    """

    __slots__ = ()

    # ---------------------------------------------------------------- what each kind gives
    @property
    @abstractmethod
    def mode_count(self) -> int | None:
        """The number of modes the structure has (None for a beam: every mode number)."""

    @abstractmethod
    def frequencies(self, n: int) -> np.ndarray:
        """Ω_1..Ω_n [rad/s]."""

    @abstractmethod
    def mode_shape(self, i: int, x: Any) -> float | np.ndarray:
        """φ_i at the point x [1/sqrt(mass)]."""

    @abstractmethod
    def mode_shapes(self, n: int, x: Any) -> np.ndarray:
        """(φ_1(x), ..., φ_n(x)) at one point."""

    @abstractmethod
    def mode_amplitude(self, i: int) -> float:
        """The scale of mode i that the node test measures a value against."""

    @abstractmethod
    def check_point(self, name: str, x: Any, item: int | None = None) -> float | str:
        """Return the point x after checking that the structure has it (InvalidArgumentError
        naming ``name`` otherwise)."""

    def _damping_ratios(self, n: int) -> np.ndarray | None:
        """ζ_1..ζ_n of the structure's own modal damping, or None (the core's
        ``damping_ratios``)."""
        return None

    def _units_hint(self) -> str:
        """What consistent units mean here, for the messages that suspect inconsistent ones."""
        return (
            "the frequencies must be in rad/s and the mode shapes mass-normalized in the items' "
            "mass unit"
        )

    # ---------------------------------------------------------------- the shared rules
    @property
    def bounded(self) -> bool:
        """True when the structure has a finite number of modes (a ModalStructure)."""
        return self.mode_count is not None

    def frequency(self, i: int) -> float:
        """Ω_i [rad/s]."""
        return float(self.frequencies(i)[i - 1])

    def _require_mode(self, name: str, i: Any) -> int:
        i = _v.integer_at_least(name, i, 1)
        count = self.mode_count
        if count is not None and i > count:
            _v.fail(name, f"<= {count} (the modes the structure has)", i, shown=str(i))
        return i

    def is_node_value(self, i: int, phi: float) -> bool:
        """The node test, the project's one rule: a value φ = φ_i(x) of mode i is a node (no
        coupling) when |φ| <= NODE_TOLERANCE · mode_amplitude(i)."""
        return abs(phi) <= NODE_TOLERANCE * self.mode_amplitude(i)

    def is_node(self, i: int, x: Any) -> bool:
        """True when x is a node of mode i (``is_node_value`` of φ_i(x))."""
        i = _v.integer_at_least("i", i, 1)
        return self.is_node_value(i, float(self.mode_shape(i, x)))

    def _tuned_mass(self, l: int, x: Any, mass_ratio: float) -> float:
        """The mass with the effective mass ratio γ = m φ_l(x)² against mode l at x (the
        core's ``tuned_mass``)."""
        phi = float(self.mode_shape(l, x))
        return mass_ratio / (phi * phi)

    def modes_below(self, omega: float) -> int:
        """The number of modes with Ω_i < omega (at most the mode count, at most MAX_MODES),
        by bisection: the one search of modes by frequency."""
        count = self.mode_count
        top = MAX_MODES if count is None else min(count, MAX_MODES)
        if not omega > self.frequency(1):
            return 0
        if self.frequency(top) < omega:
            return top
        lo, hi = 1, top  # Omega_lo < omega <= Omega_hi
        while hi - lo > 1:
            mid = lo + (hi - lo) // 2
            if self.frequency(mid) < omega:
                lo = mid
            else:
                hi = mid
        return lo

    def nearest_mode(self, omega: float) -> int:
        """The mode whose frequency is nearest to omega [rad/s] (the lower one on a tie)."""
        w = _v.positive("omega", omega)
        below = self.modes_below(w)
        if below == 0:
            return 1
        count = self.mode_count
        top = MAX_MODES if count is None else min(count, MAX_MODES)
        if below >= top:
            if count is None or count > MAX_MODES:
                _v.fail("omega", f"within the first {MAX_MODES} modes", w)
            return top
        lower, upper = self.frequency(below), self.frequency(below + 1)
        return below if w - lower <= upper - w else below + 1


def _listed(names: list[str]) -> str:
    """The first eight names, then how many there are (the core's listing)."""
    s = ", ".join(f"'{v}'" for v in names[:8])
    if len(names) > 8:
        s += f", ... ({len(names)} in all)"
    return s
