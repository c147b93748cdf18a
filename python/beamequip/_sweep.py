"""Parameter sweeps of one equipment item, evaluated in the C++ core on a pool of threads, or
in chunks on a Dask cluster."""

from __future__ import annotations

import os
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from . import _core
from ._errors import InvalidArgumentError
from ._parallel import (
    ProgressBar,
    check_chunk_size,
    check_count,
    check_system_and_load,
    chunk_bounds,
    cluster_chunk_size,
    merge_records,
    run_cluster,
    warn_records,
)

__all__ = ["SweepResult", "sweep"]


@dataclass(frozen=True)
class SweepResult:
    """Peaks of the swept item over a grid.

    Attributes
    ----------
    mass_ratio, detuning, position, damping_ratio : ndarray
        The grid axes (γ [-], α [-], x, ξ [-]); ``position`` holds coordinates [length]
        (floats) on a beam, point names (an object array of str) on a ModalStructure.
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
                "position": _point(self.position[ix]),
                "damping_ratio": float(self.damping_ratio[iz]),
            }
            for name, arr in self.peaks.items():
                rec[name] = float(arr[idx])
            rec["formula"] = str(self.formula[idx])
            out.append(rec)
        return out


def _axis(name: str, values: float | Iterable[float] | None) -> list[float]:
    """An axis as a list; None is the empty list, which the core fills with the base item's own
    value."""
    if values is None:
        return []
    arr = np.atleast_1d(np.asarray(values, dtype=float))
    if arr.ndim != 1 or arr.size == 0:
        raise InvalidArgumentError(
            name, "a number or a non-empty 1-D sequence", f"shape {arr.shape}"
        )
    return [float(v) for v in arr]


def _point(v: Any) -> float | str:
    """A position as a float (a coordinate) or a str (a point name)."""
    return v if isinstance(v, str) else float(v)


def _positions(values: float | str | Iterable[float | str] | None) -> list[float | str]:
    """The position axis: coordinates along a beam or point names of a ModalStructure."""
    if values is None:
        return []
    items = [values] if isinstance(values, str) or np.ndim(values) == 0 else list(values)  # type: ignore[arg-type]
    if not items:
        raise InvalidArgumentError("position", "a point or a non-empty sequence", "an empty list")
    return [_point(v) for v in items]


def sweep(
    base_system: Any,
    load: Any,
    mass_ratio: float | Iterable[float] | None = None,
    detuning: float | Iterable[float] | None = None,
    position: float | str | Iterable[float | str] | None = None,
    damping_ratio: float | Iterable[float] | None = None,
    methods: Sequence[str] = ("spectrum", "exact"),
    item: int = 0,
    mode: int | None = None,
    threads: int | None = None,
    dt: float = 1e-4,
    t_end: float | None = None,
    tuning_threshold: float = _core.DEFAULT_TUNING_THRESHOLD,
    spectrum: str = "residual_psv",
    progress: bool = False,
    client: Any = None,
    chunk_size: int | None = None,
) -> SweepResult:
    """Peak response of one item over a grid of its parameters (e.g. the paper's Fig. 3).

    Every combination of the four axes is a separate System: ``base_system`` with item
    ``item`` replaced by ``Equipment.tuned(structure, mode, mass_ratio, position, detuning,
    damping_ratio)``. The grid runs in the C++ core on ``threads`` threads with the GIL
    released.

    Parameters
    ----------
    base_system : System
    load : ImpactLoad
    mass_ratio, detuning, position, damping_ratio : float or sequence, optional
        The axes (γ against ``mode``, α, x, ξ). ``position``: coordinates along a beam
        [length] or point names of a ModalStructure. An axis left out keeps the base item's
        own value.
    methods : sequence of {"spectrum", "exact", "newmark"}
        "spectrum": the estimate of §4 (SRSS, Eq. 4.1.1, or the tuned Eq. 4.1.5);
        "exact": exact state-space peak sampled every ``dt``; "newmark": Newmark at ``dt``.
    item : int
        Index of the swept item in ``base_system.equipment``.
    mode : int, optional
        Mode of the structure the item is tuned to; default: the mode nearest to its
        frequency.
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
    client : dask.distributed.Client, optional
        Run the grid on this cluster: chunks of ``chunk_size`` configurations, each one call
        of the core on a worker (on one of its threads; ``threads`` is then unused), gathered
        as they finish. The numbers are those of a local run, bit for bit. Needs the extra
        ``beamequip[cluster]``.
    chunk_size : int, optional
        Configurations per cluster task; default about four tasks per worker thread, at most
        10 000.

    Returns
    -------
    SweepResult

    Raises
    ------
    TypeError
        ``base_system`` not a System, or ``load`` not an ImpactLoad.
    KeyboardInterrupt
        Ctrl-C: the pool stops within one configuration (on a cluster, the pending tasks are
        cancelled).
    """
    check_system_and_load("base_system", base_system, load)
    n_items = base_system.n_equipment
    if isinstance(item, bool) or not isinstance(item, (int, np.integer)) or not 0 <= item < n_items:
        raise InvalidArgumentError("item", f"an index in [0, {n_items})", repr(item))
    if mode is not None and (
        isinstance(mode, bool) or not isinstance(mode, (int, np.integer)) or mode < 1
    ):
        raise InvalidArgumentError("mode", "an integer >= 1", repr(mode))
    g = _axis("mass_ratio", mass_ratio)
    a = _axis("detuning", detuning)
    x = _positions(position)
    z = _axis("damping_ratio", damping_ratio)
    # (threads = 1.5 ran on one thread, chunk_size = 0 of a local run was not looked at)
    n_threads = (os.cpu_count() or 1) if threads is None else check_count("threads", threads, 1)
    if chunk_size is not None:
        chunk_size = check_chunk_size(chunk_size)
    total = max(len(g), 1) * max(len(a), 1) * max(len(x), 1) * max(len(z), 1)
    options: dict[str, Any] = dict(
        item=item,
        mode=mode or 0,
        methods=list(methods),
        dt=dt,
        t_end=0.0 if t_end is None else float(t_end),
        tuning_threshold=tuning_threshold,
        spectrum=spectrum,
    )
    bar = ProgressBar(total, "config", progress)
    try:
        if client is None:
            raw = _core.sweep(
                base_system,
                load,
                g,
                a,
                x,
                z,
                threads=n_threads,
                progress=lambda d, _t: bar.set(d),
                **options,
            )
            chunks = [raw]
        else:
            chunks = _on_cluster(
                client, base_system, load, (g, a, x, z), options, total, chunk_size, bar
            )
    finally:
        bar.close()
    raw = chunks[0]
    shape = tuple(int(v) for v in raw["shape"])
    all_peaks = np.concatenate([np.asarray(c["peaks"]) for c in chunks])
    peaks = {name: all_peaks[:, j].reshape(shape) for j, name in enumerate(raw["methods"])}
    formula = np.asarray(sum((list(c["formula"]) for c in chunks), []), dtype=object).reshape(shape)
    g_ax, a_ax, x_ax, z_ax = raw["axes"]  # empty axes filled by the core
    named = any(isinstance(v, str) for v in x_ax)
    pos = np.asarray(list(x_ax), dtype=object if named else float)
    _warn_grid_advice(merge_records(c["advice"] for c in chunks))
    return SweepResult(
        np.asarray(g_ax, dtype=float),
        np.asarray(a_ax, dtype=float),
        pos,
        np.asarray(z_ax, dtype=float),
        peaks,
        formula,
    )


GRID_ADVICE_SHOWN = 5
"""Distinct advisories of a sweep shown one by one; the rest are counted in one more."""


def _warn_grid_advice(records: list[tuple[str, int | None, str]]) -> None:
    """The advisories of a grid: the first few distinct ones, then a count."""
    shown = records[:GRID_ADVICE_SHOWN]
    if len(records) > GRID_ADVICE_SHOWN:
        shown.append(
            (
                "sweep",
                None,
                f"{len(records) - GRID_ADVICE_SHOWN} more accuracy advisories in this sweep "
                "(see the single-system entry points for each configuration)",
            )
        )
    warn_records(shown, stacklevel=3)


def _sweep_chunk(
    base_system: Any,
    load: Any,
    axes: tuple[list[float], list[float], list[float | str], list[float]],
    options: dict[str, Any],
    begin: int,
    end: int,
) -> dict[str, Any]:
    """One chunk of a grid on a cluster's worker: configurations [begin, end), one thread."""
    g, a, x, z = axes
    return dict(
        _core.sweep(base_system, load, g, a, x, z, threads=1, begin=begin, end=end, **options)
    )


def _on_cluster(
    client: Any,
    base_system: Any,
    load: Any,
    axes: tuple[list[float], list[float], list[float | str], list[float]],
    options: dict[str, Any],
    total: int,
    chunk_size: int | None,
    bar: ProgressBar,
) -> list[dict[str, Any]]:
    """The grid in chunks on a Dask cluster, in grid order; Ctrl-C cancels it and is raised."""
    size = cluster_chunk_size(client, total) if chunk_size is None else chunk_size  # checked
    bounds = chunk_bounds(total, size)
    got = run_cluster(
        client,
        bounds,
        _sweep_chunk,
        (base_system, load),
        lambda b, e: (axes, options, b, e),
        bar,
        "sweep",
    )
    if got.interrupted:
        raise KeyboardInterrupt
    return [got.results[k] for k in range(len(bounds))]
