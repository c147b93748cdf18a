"""Parameter sweeps of one equipment item, evaluated in the C++ core on a pool of threads."""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from typing import Any, Iterable, Sequence

import numpy as np

from . import _core

__all__ = ["SweepResult", "sweep"]


@dataclass(frozen=True)
class SweepResult:
    """Peaks of the swept item over a grid.

    Attributes
    ----------
    mass_ratio, detuning, position, damping_ratio : ndarray
        The grid axes (γ [-], α [-], x [length], ξ [-]).
    peaks : dict[str, ndarray]
        Per method ("spectrum", "exact", "newmark") the peak |u| of the item [length], shaped
        (n_mass_ratio, n_detuning, n_position, n_damping_ratio).
    formula : ndarray of str
        Per configuration the formula of the spectrum estimate ("srss", Eq. 4.1.1, or "tuned",
        Eq. 4.1.5); empty strings when "spectrum" was not computed.
    """

    mass_ratio: np.ndarray
    detuning: np.ndarray
    position: np.ndarray
    damping_ratio: np.ndarray
    peaks: dict[str, np.ndarray]
    formula: np.ndarray

    def records(self) -> list[dict[str, Any]]:
        """One dict per configuration: the four parameters, each method's peak, the formula."""
        out = []
        for idx in np.ndindex(*self.formula.shape):
            ig, ia, ix, iz = idx
            rec: dict[str, Any] = {
                "mass_ratio": float(self.mass_ratio[ig]),
                "detuning": float(self.detuning[ia]),
                "position": float(self.position[ix]),
                "damping_ratio": float(self.damping_ratio[iz]),
            }
            for name, arr in self.peaks.items():
                rec[name] = float(arr[idx])
            rec["formula"] = str(self.formula[idx])
            out.append(rec)
        return out


def _axis(name: str, values: float | Iterable[float] | None, default: float) -> list[float]:
    if values is None:
        return [float(default)]
    arr = np.atleast_1d(np.asarray(values, dtype=float))
    if arr.ndim != 1 or arr.size == 0:
        raise ValueError(f"{name} must be a number or a non-empty 1-D sequence, got shape {arr.shape}")
    return [float(v) for v in arr]


def _nearest_mode(system: Any, item: Any) -> int:
    """The beam mode nearest in frequency to the item (Ω_i = i² Ω_1)."""
    w1 = float(system.beam.frequencies(1)[0])
    c = max(1, round(math.sqrt(item.frequency / w1)))
    cands = [i for i in (c - 1, c, c + 1) if i >= 1]
    return min(cands, key=lambda i: abs(item.frequency - i * i * w1))


def sweep(
    base_system: Any,
    load: Any,
    mass_ratio: float | Iterable[float] | None = None,
    detuning: float | Iterable[float] | None = None,
    position: float | Iterable[float] | None = None,
    damping_ratio: float | Iterable[float] | None = None,
    methods: Sequence[str] = ("spectrum", "exact"),
    item: int = 0,
    mode: int | None = None,
    threads: int | None = None,
    dt: float = 1e-4,
    t_end: float | None = None,
    tuning_threshold: float = 3.0,
    spectrum: str = "residual_psv",
    progress: bool = False,
) -> SweepResult:
    """Peak response of one item over a grid of its parameters (e.g. the paper's Fig. 3).

    Every combination of the four axes is a separate System: ``base_system`` with item
    ``item`` replaced by ``Equipment.tuned(beam, mode, mass_ratio, position, detuning,
    damping_ratio)``. The grid runs in the C++ core on ``threads`` threads with the GIL
    released.

    Parameters
    ----------
    base_system : System
    load : ImpactLoad
    mass_ratio, detuning, position, damping_ratio : float or sequence, optional
        The axes (γ against ``mode``, α, x [length], ξ). An axis left out keeps the base
        item's own value.
    methods : sequence of {"spectrum", "exact", "newmark"}
        "spectrum": the estimate of §4 (SRSS, Eq. 4.1.1, or the tuned Eq. 4.1.5);
        "exact": exact state-space peak sampled every ``dt``; "newmark": Newmark at ``dt``.
    item : int
        Index of the swept item in ``base_system.equipment``.
    mode : int, optional
        Beam mode the item is tuned to; default: the mode nearest to its frequency.
    threads : int, optional
        Pool size; default: every core (``os.cpu_count()``).
    dt : float
        Step and sampling interval of "exact"/"newmark" [s].
    t_end : float, optional
        Window [s]; default: ``System.default_t_end(load)`` of each configuration.
    tuning_threshold : float
        τ of the tuned-pair rule of ``System.modes(method="perturbation")``.
    spectrum : str
        Spectrum value of the tuned estimate (see ``System.peak_estimate``).
    progress : bool
        Show a progress bar (tqdm, if installed; otherwise a line on stderr).

    Returns
    -------
    SweepResult
    """
    items = list(base_system.equipment)
    if not isinstance(item, (int, np.integer)) or not 0 <= item < len(items):
        raise ValueError(f"item must be an index in [0, {len(items)}), got {item!r}")
    e = items[item]
    beam = base_system.beam
    if mode is None:
        mode = _nearest_mode(base_system, e)
    elif isinstance(mode, bool) or not isinstance(mode, (int, np.integer)) or mode < 1:
        raise ValueError(f"mode must be an integer >= 1, got {mode!r}")
    s = math.sin(mode * math.pi * e.x / beam.L)
    gamma0 = 2.0 * e.mass / (beam.rhoA * beam.L) * s * s
    Om_l = float(beam.frequencies(mode)[mode - 1])
    alpha0 = (e.frequency - Om_l) / (0.5 * (e.frequency + Om_l))
    g = _axis("mass_ratio", mass_ratio, gamma0)
    a = _axis("detuning", detuning, alpha0)
    x = _axis("position", position, e.x)
    z = _axis("damping_ratio", damping_ratio, e.damping_ratio)
    n_threads = (os.cpu_count() or 1) if threads is None else int(threads)
    if n_threads < 1:
        raise ValueError(f"threads must be >= 1, got {threads}")
    callback = _progress_bar(len(g) * len(a) * len(x) * len(z)) if progress else None
    try:
        raw = _core.sweep(base_system, load, g, a, x, z, item=item, mode=mode,
                          methods=list(methods), threads=n_threads, dt=dt,
                          t_end=0.0 if t_end is None else float(t_end),
                          tuning_threshold=tuning_threshold, spectrum=spectrum,
                          progress=callback)
    finally:
        if callback is not None:
            callback.close()
    shape = tuple(int(v) for v in raw["shape"])
    peaks = {name: np.asarray(raw["peaks"])[:, j].reshape(shape)
             for j, name in enumerate(raw["methods"])}
    formula = np.asarray(raw["formula"], dtype=object).reshape(shape)
    return SweepResult(np.asarray(g), np.asarray(a), np.asarray(x), np.asarray(z), peaks, formula)


class _progress_bar:
    """Progress callback fed by the core's counter: tqdm if available, else stderr."""

    def __init__(self, total: int) -> None:
        self.total = total
        self.last = 0
        try:
            from tqdm import tqdm
        except ImportError:
            self.bar = None
        else:
            self.bar = tqdm(total=total, unit="config", leave=False)

    def __call__(self, done: int, total: int) -> None:
        if self.bar is not None:
            self.bar.update(done - self.last)
        else:
            import sys

            sys.stderr.write(f"\r{done}/{total} configurations")
            sys.stderr.flush()
        self.last = done

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
        elif self.last:
            import sys

            sys.stderr.write("\n")
