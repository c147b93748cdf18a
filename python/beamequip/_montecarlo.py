"""Monte Carlo over uncertain items and loads: samples drawn here, their peaks computed by the
C++ core in chunks, on the core's pool of threads or on a Dask cluster
(:func:`monte_carlo`); the distribution of the peak (:class:`MonteCarloResult`)."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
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
    run_local,
    warn_records,
)

__all__ = [
    "MonteCarloInterrupted",
    "MonteCarloResult",
    "PARAMETERS",
    "monte_carlo",
    "wilson_interval",
]

PARAMETERS: tuple[str, ...] = tuple(_core.VARIATION_PARAMETERS)
"""What ``vary`` may name (the core's list): "frequency" [rad/s], "damping_ratio" and "mass"
of the item, "position" of the item, "load_amplitude", "load_duration" [s], "load_position"."""

SAMPLING_BLOCK = 1024
"""Samples drawn from one generator. Parameter j's block b comes from
``SeedSequence(seed).spawn(...)[j].spawn(...)[b]``, so that the samples do not depend on how
the run is cut into chunks, and a parameter's samples not on which others vary."""

LOCAL_CHUNK = 4096
"""Default samples per call of the core on this machine: a chunk is the unit that Ctrl-C keeps
whole, and the work between two looks at the progress bar from Python."""

WILSON_Z = 1.959963984540054
"""The standard normal quantile of 0.975: the 95 % two-sided Wilson interval."""


def wilson_interval(k: Any, n: int, z: float = WILSON_Z) -> tuple[Any, Any]:
    """The Wilson score interval of a binomial proportion k/n (95 % for the default z).

    (p + z²/2n ± z √(p(1−p)/n + z²/4n²)) / (1 + z²/n), p = k/n; k a count or an array."""
    if n < 1:
        raise InvalidArgumentError("n", ">= 1", float(n))
    p = np.asarray(k, dtype=float) / n
    d = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / d
    half = z / d * np.sqrt(p * (1 - p) / n + z * z / (4.0 * n * n))
    lo, hi = np.clip(centre - half, 0.0, 1.0), np.clip(centre + half, 0.0, 1.0)
    if np.ndim(k) == 0:
        return float(lo), float(hi)
    return lo, hi


class MonteCarloInterrupted(KeyboardInterrupt):
    """Ctrl-C during :func:`monte_carlo`: ``result`` holds the samples that completed (a
    :class:`MonteCarloResult` with ``complete`` False), ``cancelled`` the number of pending
    cluster tasks cancelled."""

    def __init__(self, result: MonteCarloResult, cancelled: int = 0) -> None:
        super().__init__(
            f"interrupted: {result.n} of {result.requested} samples completed"
            + (f", {cancelled} pending cluster tasks cancelled" if cancelled else "")
        )
        self.result = result
        self.cancelled = cancelled


@dataclass(frozen=True, repr=False)
class MonteCarloResult:
    """The peaks of a Monte Carlo run.

    Attributes
    ----------
    samples : dict[str, ndarray]
        Per varied parameter its values, (n,), in sample order.
    peaks : dict[str, ndarray]
        Per method the peak |u| of the item [length], (n,).
    index : ndarray of int
        The sample numbers (0 … requested − 1) of the n samples held: all of them, unless the
        run was interrupted (then the samples that completed).
    requested : int
        The number of samples asked for.
    seed : int
    item : int
        The item whose peak is recorded.
    complete : bool
        False after an interruption.
    advised : int
        Samples whose analysis gave accuracy advice (AccuracyWarning).
    """

    samples: dict[str, np.ndarray]
    peaks: dict[str, np.ndarray]
    index: np.ndarray
    requested: int
    seed: int
    item: int
    complete: bool = True
    advised: int = 0
    system: Any = field(default=None, repr=False)
    load: Any = field(default=None, repr=False)

    @property
    def n(self) -> int:
        """Samples held."""
        return int(self.index.size)

    def __repr__(self) -> str:
        state = "" if self.complete else f" of {self.requested} (interrupted)"
        return (
            f"MonteCarloResult(n={self.n}{state}, item={self.item}, methods={self.methods}, "
            f"varied={list(self.samples)}, seed={self.seed})"
        )

    @property
    def methods(self) -> list[str]:
        return list(self.peaks)

    def _peaks(self, method: str | None) -> np.ndarray:
        if method is None:
            method = self.methods[0]
        if method not in self.peaks:
            raise InvalidArgumentError(
                "method", "one of " + ", ".join(repr(m) for m in self.peaks), repr(method)
            )
        if self.n == 0:
            raise InvalidArgumentError("samples", "at least 1 completed sample", "0")
        return self.peaks[method]

    def quantile(self, q: Any, method: str | None = None) -> Any:
        """The q-quantile(s) of the peak [length] (``numpy.quantile``, linear interpolation);
        ``method`` default: the first computed."""
        qa = np.asarray(q, dtype=float)
        if not np.all((qa >= 0) & (qa <= 1)):
            raise InvalidArgumentError("q", "in [0, 1]", repr(q))
        v = np.quantile(self._peaks(method), qa)
        return float(v) if np.ndim(v) == 0 else v

    def exceedance(self, level: Any, method: str | None = None) -> tuple[Any, tuple[Any, Any]]:
        """P(peak > level) estimated as the share of samples above ``level`` [length], with its
        95 % Wilson score interval: ``(p, (lo, hi))``; arrays for an array of levels."""
        peaks = self._peaks(method)
        lv = np.asarray(level, dtype=float)
        if not np.all(np.isfinite(lv)):
            raise InvalidArgumentError("level", "finite", repr(level))
        k = (peaks[:, None] > lv.reshape(-1)[None, :]).sum(axis=0).reshape(lv.shape)
        p = k / self.n
        lo, hi = wilson_interval(k, self.n)
        if np.ndim(p) == 0:
            return float(p), (lo, hi)
        return p, (lo, hi)

    def configuration(self, k: int) -> tuple[Any, Any]:
        """(System, ImpactLoad) of sample number k (of ``index``): the system whose
        ``peak_response`` gave the sample's peaks."""
        pos = np.flatnonzero(self.index == k)
        if pos.size == 0:
            raise InvalidArgumentError("k", "a sample number of index", float(k))
        columns = {name: v[pos] for name, v in self.samples.items()}
        s, ld = _core.configuration(self.system, self.load, columns, self.item, 0)
        return s, ld

    def to_dataframe(self) -> Any:
        """A pandas DataFrame: one row per sample (indexed by its number), the varied
        parameters, then one column per method's peak (``peak_<method>``). Needs pandas (the
        extra ``beamequip[cluster]``)."""
        try:
            import pandas as pd
        except ImportError:
            raise ImportError(
                "MonteCarloResult.to_dataframe needs pandas: pip install 'beamequip[cluster]'"
            ) from None
        cols: dict[str, np.ndarray] = dict(self.samples)
        cols.update({f"peak_{m}": v for m, v in self.peaks.items()})
        return pd.DataFrame(cols, index=pd.Index(self.index, name="sample"))

    def to_parquet(self, path: str | Path) -> Path:
        """Write :meth:`to_dataframe` as a Parquet file (needs pandas and pyarrow)."""
        p = Path(path)
        self.to_dataframe().to_parquet(p)
        return p


# ----------------------------------------------------------------------------- sampling
def _draw_samples(vary: Mapping[str, Any], samples: int, seed: int = 0) -> dict[str, np.ndarray]:
    """The samples of each varied parameter, (samples,) each, in the order of ``PARAMETERS``.

    A distribution (anything with SciPy's ``rvs(size=, random_state=)``) is sampled in blocks
    of ``SAMPLING_BLOCK``, each from its own ``numpy.random.Generator`` seeded by
    ``SeedSequence(seed)``, the parameter's index and the block's (``SAMPLING_BLOCK``); an
    array is taken as the samples themselves (correlated samples come in this way). Names
    not in ``PARAMETERS`` are the caller's to reject (the core's ``check_variations``).
    """
    samples = check_count("samples", samples, 1)
    seed = check_count("seed", seed, 0)
    out: dict[str, np.ndarray] = {}
    for j, name in enumerate(PARAMETERS):
        if name not in vary:
            continue
        spec = vary[name]
        where = f"vary[{name!r}]"
        if hasattr(spec, "rvs"):
            col = np.empty(samples)
            for b, (lo, hi) in enumerate(chunk_bounds(samples, SAMPLING_BLOCK)):
                rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(j, b)))
                v = np.asarray(spec.rvs(size=hi - lo, random_state=rng), dtype=float)
                if v.shape != (hi - lo,):
                    raise InvalidArgumentError(
                        where,
                        f"a distribution whose rvs(size={hi - lo}) gives that many numbers",
                        f"shape {v.shape}",
                    )
                col[lo:hi] = v
        elif isinstance(spec, (str, bytes, Mapping)) or np.ndim(spec) == 0:
            raise InvalidArgumentError(
                where,
                "a distribution with rvs(size=, random_state=) (e.g. scipy.stats.uniform(...)) "
                f"or an array of {samples} samples",
                type(spec).__name__,
            )
        else:
            col = np.asarray(spec, dtype=float)
            if col.shape != (samples,):
                raise InvalidArgumentError(
                    where, f"an array of {samples} samples (one per sample)", f"shape {col.shape}"
                )
            col = col.copy()
        out[name] = col
    return out


# ------------------------------------------------------------------------------ running
def _evaluate_chunk(
    system: Any,
    load: Any,
    columns: dict[str, np.ndarray],
    options: dict[str, Any],
    first_index: int,
) -> dict[str, Any]:
    """One chunk on a cluster's worker: one call of the core, on one thread."""
    return dict(
        _core.evaluate_batch(system, load, columns, threads=1, first_index=first_index, **options)
    )


def monte_carlo(
    system: Any,
    load: Any,
    samples: int,
    *,
    vary: Mapping[str, Any],
    item: int = 0,
    methods: Sequence[str] = ("envelope",),
    seed: int = 0,
    client: Any = None,
    chunk_size: int | None = None,
    dt: float = 1e-4,
    t_end: float | None = None,
    progress: bool = False,
    threads: int | None = None,
    tuning_threshold: float = _core.DEFAULT_TUNING_THRESHOLD,
) -> MonteCarloResult:
    """The distribution of an item's peak response over uncertain item and load parameters.

    Each sample is a System and an ImpactLoad built from ``system`` and ``load`` with the
    sampled values (``MonteCarloResult.configuration``): item ``item``'s frequency, damping
    ratio and mass (``Equipment.from_frequency(mass, omega, damping_ratio, x)``; the ones
    not varied keep the item's values) and position, the load's amplitude (its knot values
    scaled so that the one of largest magnitude is the sample), duration (its knot times
    scaled) and position. Everything else is the base's. Each sample's peak is
    ``peak_response`` of its own system, with ``dt`` and ``t_end``, bit for bit.

    Parameters
    ----------
    system : System
    load : ImpactLoad
    samples : int
        Number of samples, >= 1.
    vary : mapping
        Parameter → a distribution (anything with SciPy's ``rvs(size=, random_state=)``,
        e.g. ``scipy.stats.uniform(loc, scale)``, ``lognorm``, ``truncnorm``) or an array of
        ``samples`` values (correlated samples). Parameters (``PARAMETERS``): "frequency"
        [rad/s], "damping_ratio" [-], "mass", "position" [length] of item ``item``;
        "load_amplitude" [force], "load_duration" [s], "load_position" [length].
    item : int
        The item whose parameters vary and whose peak is recorded (0-based).
    methods : sequence of str
        Peak methods (``PEAK_METHODS``): "envelope" (default; the phased modal sum), "exact",
        "spectrum", "newmark".
    seed : int
        Seed of the samples (>= 0). The same seed gives the same samples and peaks, bit for
        bit, whatever the chunk size, the number of threads, and with or without a cluster.
    client : dask.distributed.Client, optional
        Run the chunks on this cluster (each one call of the core on a worker thread),
        gathered as they finish. Needs the extra ``beamequip[cluster]``.
    chunk_size : int, optional
        Samples per call of the core: default 4096 here; on a cluster about four tasks per
        worker thread, at most 10 000.
    dt, t_end : float
        As in ``System.peak_response``: the sampling interval of "exact"/"newmark" [s] and
        the window; ``t_end=None`` is each sample's own default window.
    progress : bool
        A progress bar (tqdm if installed, else a line on stderr).
    threads : int, optional
        Threads of the core's pool here (default: every core); unused on a cluster.
    tuning_threshold : float
        τ of the tuned-pair rule (the "spectrum" method).

    Returns
    -------
    MonteCarloResult

    Raises
    ------
    TypeError
        ``system`` not a System, or ``load`` not an ImpactLoad.
    InvalidArgumentError
        An unknown parameter, a distribution without ``rvs``, a bad sampled value (named with
        its sample number, e.g. ``mass[17]``), samples < 1, ... — before any work starts.
    MonteCarloInterrupted
        Ctrl-C (a KeyboardInterrupt): the local pool stops within one configuration, a
        cluster's pending tasks are cancelled; ``.result`` holds the completed samples.
    """
    check_system_and_load("system", system, load)
    samples = check_count("samples", samples, 1)
    item = check_count("item", item, 0)
    if isinstance(vary, (str, bytes)) or not isinstance(vary, Mapping):
        raise InvalidArgumentError("vary", "a mapping of parameter to distribution", repr(vary))
    if not vary:  # nothing varied: every sample the same system (it failed in NumPy after the run)
        raise InvalidArgumentError("vary", "a mapping of at least one parameter", repr(vary))
    # the names (the core's list) and the item first, then every sample, before any work
    _core.check_variations(system, load, {name: np.empty(0) for name in vary}, item)
    columns = _draw_samples(vary, samples, seed)
    _core.check_variations(system, load, columns, item)
    n_threads = 0 if threads is None else check_count("threads", threads, 1)
    options: dict[str, Any] = dict(
        item=item,
        methods=list(methods),
        dt=dt,
        t_end=t_end,
        tuning_threshold=tuning_threshold,
    )
    if client is None:
        size = LOCAL_CHUNK if chunk_size is None else check_chunk_size(chunk_size)
    else:
        size = (
            cluster_chunk_size(client, samples)
            if chunk_size is None
            else check_chunk_size(chunk_size)
        )
    bounds = chunk_bounds(samples, size)
    bar = ProgressBar(samples, "sample", progress)
    try:
        if client is None:
            got = run_local(
                bounds,
                lambda b, e, cb: _core.evaluate_batch(
                    system,
                    load,
                    {k: v[b:e] for k, v in columns.items()},
                    threads=n_threads,
                    first_index=b,
                    progress=cb,
                    **options,
                ),
                bar,
                interrupted=lambda r: bool(r["interrupted"]),
            )
        else:
            got = run_cluster(
                client,
                bounds,
                _evaluate_chunk,
                (system, load),
                lambda b, e: ({k: v[b:e] for k, v in columns.items()}, options, b),
                bar,
                "montecarlo",
            )
    finally:
        bar.close()
    result = _assemble(
        system,
        load,
        columns,
        bounds,
        got.results,
        samples,
        seed,
        item,
        list(methods),
        complete=not got.interrupted,
    )
    advice = merge_records(
        (got.results[k]["advice"] for k in sorted(got.results)), limit=_core.BATCH_ADVICE_KEPT
    )
    if result.advised > 1:
        advice.append(
            (
                "monte_carlo",
                None,
                f"{result.advised} of {result.n} samples drew accuracy advice; the first "
                "distinct advisories are shown (MonteCarloResult.configuration(k) gives a "
                "sample's system, for its own)",
            )
        )
    warn_records(advice, stacklevel=2)
    if got.interrupted:
        raise MonteCarloInterrupted(result, got.cancelled)
    return result


def _assemble(
    system: Any,
    load: Any,
    columns: dict[str, np.ndarray],
    bounds: Sequence[tuple[int, int]],
    results: Mapping[int, Mapping[str, Any]],
    samples: int,
    seed: int,
    item: int,
    methods: list[str],
    complete: bool,
) -> MonteCarloResult:
    """The chunks' peaks in sample order; after an interruption, only the samples that ran."""
    peaks = np.full((samples, len(methods)), math.nan)
    ran = np.zeros(samples, dtype=bool)
    advised = 0
    for k, r in results.items():
        b, e = bounds[k]
        peaks[b:e] = np.asarray(r["peaks"])
        ran[b:e] = np.asarray(r["evaluated"], dtype=bool)
        advised += int(r["advised"])
    index = np.flatnonzero(ran)
    return MonteCarloResult(
        samples={name: v[index] for name, v in columns.items()},
        peaks={m: peaks[index, j] for j, m in enumerate(methods)},
        index=index,
        requested=samples,
        seed=seed,
        item=item,
        complete=complete and index.size == samples,
        advised=advised,
        system=system,
        load=load,
    )
