"""Any primary structure given by its modes (e.g. an FE model's eigen-solution): the twin of
the core's ``modal_structure.cpp``."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from . import _validate as _v
from .structure import Structure, _listed

__all__ = ["ModalStructure"]


def _vector(name: str, value: Any) -> np.ndarray:
    """A one-dimensional float array (a copy) with finite entries, named entry by entry."""
    try:
        arr = np.array(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be an array of real numbers") from None
    if arr.ndim != 1:
        shape = "(" + ", ".join(str(d) for d in arr.shape) + ("," if arr.ndim == 1 else "") + ")"
        _v.fail(name, "a one-dimensional array", f"shape {shape}")
    return arr


class ModalStructure(Structure):
    r"""A structure by its modal data; items and loads attach to its points by name.

    Parameters
    ----------
    frequencies : array_like (n,)
        :math:`\Omega_1..\Omega_n` [rad/s], positive, finite, ascending (equal neighbours
        allowed: repeated modes of a symmetric model).
    points : mapping of str to array_like (n,)
        For each named point, the mass-normalized shapes :math:`(\varphi_1, ..,
        \varphi_n)` there [1/sqrt(mass)] (:math:`\Phi^T M \Phi = I` in the units of the
        items' masses), finite.
    damping_ratios : array_like (n,), optional
        Modal damping ratios :math:`\zeta_i >= 0`; None: the structure gives none (the
        System's uniform ``beam_damping_ratio`` applies).
    """

    __slots__ = ("_Omega", "_names", "_index", "_shapes", "_amp", "_zeta")

    def __init__(
        self, frequencies: Any, points: Mapping[str, Any], damping_ratios: Any = None
    ) -> None:
        w = _vector("frequencies", frequencies)
        n = w.size
        if n < 1:
            _v.fail("frequencies", "a non-empty array", "an empty array")
        for i in range(n):
            _v.positive(f"frequencies[{i}]", w[i])
            if i > 0 and w[i] < w[i - 1]:
                _v.fail(
                    f"frequencies[{i}]",
                    f"ascending (>= frequencies[{i - 1}] = {_v.fmt(float(w[i - 1]))})",
                    float(w[i]),
                )
        if not hasattr(points, "items") or isinstance(points, str):
            raise TypeError(
                "points must be a mapping of point names to shape arrays, got "
                f"{type(points).__name__}"
            )
        names: list[str] = []
        rows: list[np.ndarray] = []
        for name, shapes in points.items():
            if not isinstance(name, str):
                raise TypeError(f"points must be named by strings, got {name!r}")
            where = f"points['{name}']"
            phi = _vector(where, shapes)
            if not name:
                _v.fail("points", "named by non-empty strings", "''")
            if phi.size != n:
                _v.fail(where, f"of length {n} (one value per frequency)", f"length {phi.size}")
            for i in range(n):
                _v.finite(f"{where}[{i}]", phi[i])
            names.append(name)
            rows.append(phi)
        if not names:
            _v.fail("points", "a non-empty mapping of names to shapes", "no points")
        zeta = None
        if damping_ratios is not None:
            zeta = _vector("damping_ratios", damping_ratios)
            if zeta.size != n:
                _v.fail(
                    "damping_ratios",
                    f"of length {n} (one value per frequency)",
                    f"length {zeta.size}",
                )
            for i in range(n):
                _v.nonnegative(f"damping_ratios[{i}]", zeta[i])
            zeta.flags.writeable = False
        shapes_arr = np.array(rows, dtype=np.float64).reshape(len(rows), n)
        for arr in (w, shapes_arr):
            arr.flags.writeable = False
        self._Omega = w
        self._names = names
        self._index = {name: k for k, name in enumerate(names)}
        self._shapes = shapes_arr
        # one scale for every mode (the core's): mass-normalized modes of one structure share
        # an order of magnitude; a mode still at every point given has no scale of its own
        self._amp = float(np.abs(shapes_arr).max())
        self._zeta = zeta

    # ---------------------------------------------------------------- attributes
    @property
    def mode_count(self) -> int:
        """n: the modes given."""
        return int(self._Omega.size)

    @property
    def points(self) -> dict[str, np.ndarray]:
        """The points and their shapes, {name: (φ_1, ..., φ_n)} (a copy)."""
        return {name: self._shapes[k].copy() for k, name in enumerate(self._names)}

    @property
    def damping_ratios(self) -> np.ndarray | None:
        """ζ_1..ζ_n as given, or None."""
        return None if self._zeta is None else self._zeta.copy()

    # ---------------------------------------------------------------- the interface
    def frequency(self, i: int) -> float:
        return float(self._Omega[self._require_mode("i", i) - 1])

    def frequencies(self, n: int | None = None) -> np.ndarray:
        """Ω_1..Ω_n [rad/s] (n = None: every mode)."""
        if n is None:
            return self._Omega.copy()
        return self._Omega[: self._require_mode("n", n)].copy()

    def check_point(self, name: str, x: Any, item: int | None = None) -> str:
        """One of the point names; a coordinate is refused."""
        if isinstance(x, str) and x in self._index:
            return x
        shown = f"'{x}'" if isinstance(x, str) else _v.fmt(_v.as_float(name, x))
        _v.fail(name, f"one of the structure's points {_listed(self._names)}", shown, item=item)

    def mode_shape(self, i: int, x: Any) -> float:
        i = self._require_mode("i", i)
        return float(self._shapes[self._index[self.check_point("x", x)], i - 1])

    def mode_shapes(self, n: int, x: Any) -> np.ndarray:
        n = self._require_mode("n", n)
        return self._shapes[self._index[self.check_point("x", x)], :n].copy()

    def mode_amplitude(self, i: int) -> float:
        """The largest |φ| over every mode and point given (the same for every mode)."""
        self._require_mode("i", i)
        return self._amp

    def _damping_ratios(self, n: int) -> np.ndarray | None:
        return None if self._zeta is None else self._zeta[:n].copy()

    def __repr__(self) -> str:
        names = ", ".join(f"'{v}'" for v in self._names)
        damped = ", damped" if self._zeta is not None else ""
        return f"ModalStructure(n_modes={self.mode_count}, points=[{names}]{damped})"
