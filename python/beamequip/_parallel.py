"""Chunks of independent configurations, each one call of the C++ core: run here one after the
other (each call on the core's pool of threads), or on a Dask cluster one task per chunk,
gathered as they finish. One progress bar for both; Ctrl-C keeps what finished.

Used by :func:`beamequip.sweep` and :func:`beamequip.monte_carlo`. Dask is imported only when a
client is given (the optional extra ``beamequip[cluster]``).
"""

from __future__ import annotations

import math
import sys
import uuid
import warnings
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from . import _core
from ._errors import InvalidArgumentError
from ._warnings import AccuracyWarning

__all__ = [
    "Gathered",
    "ProgressBar",
    "check_chunk_size",
    "check_count",
    "check_system_and_load",
    "chunk_bounds",
    "cluster_chunk_size",
    "merge_records",
    "run_cluster",
    "run_local",
    "warn_records",
]

MAX_CLUSTER_CHUNK = 10_000
"""The largest default chunk on a cluster: one task then takes ~0.2 s of envelope estimates
or ~10 s of exact peaks (bench/montecarlo.py), against ~5 ms of the cluster's overhead per
task, and progress and Ctrl-C stay responsive."""
CHUNKS_PER_WORKER_THREAD = 4
"""Default chunks per worker thread on a cluster: enough to balance uneven chunks."""


def chunk_bounds(n: int, chunk_size: int) -> list[tuple[int, int]]:
    """[begin, end) of each chunk of ``chunk_size`` configurations (the last may be shorter)."""
    return [(b, min(b + chunk_size, n)) for b in range(0, n, chunk_size)]


def check_count(name: str, v: Any, minimum: int) -> int:
    """``v`` as an int >= ``minimum`` (a bool or a float is not one), else
    InvalidArgumentError naming it: the counts of sweeps and Monte Carlo runs."""
    if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < minimum:
        raise InvalidArgumentError(name, f"an integer >= {minimum}", repr(v))
    return int(v)


def check_system_and_load(name: str, system: Any, load: Any) -> None:
    """TypeError unless ``system`` is a System and ``load`` an ImpactLoad: the grid of a sweep
    or a Monte Carlo run (None failed on its first attribute, or in pybind11's signature)."""
    if not isinstance(system, _core.System):
        raise TypeError(f"{name} must be a System, got {type(system).__name__}")
    if not isinstance(load, _core.ImpactLoad):
        raise TypeError(f"load must be an ImpactLoad, got {type(load).__name__}")


def check_chunk_size(chunk_size: Any) -> int:
    """``chunk_size`` as an int >= 1, else InvalidArgumentError naming it."""
    return check_count("chunk_size", chunk_size, 1)


def cluster_chunk_size(client: Any, n: int) -> int:
    """The default chunk on a cluster: ``CHUNKS_PER_WORKER_THREAD`` chunks per worker thread,
    at most ``MAX_CLUSTER_CHUNK`` configurations."""
    threads = sum(client.nthreads().values()) or 1
    return max(1, min(MAX_CLUSTER_CHUNK, math.ceil(n / (CHUNKS_PER_WORKER_THREAD * threads))))


@dataclass
class Gathered:
    """What a run of chunks returned: per chunk index its result (only the chunks that
    finished when ``interrupted``), and how many pending cluster tasks were cancelled."""

    results: dict[int, Any] = field(default_factory=dict)
    interrupted: bool = False
    cancelled: int = 0


class ProgressBar:
    """A progress bar over ``total`` configurations: tqdm if installed, else a line on stderr;
    nothing when ``enabled`` is false."""

    def __init__(self, total: int, unit: str, enabled: bool = True) -> None:
        self.total = total
        self.unit = unit
        self.done = 0
        self.enabled = enabled
        self.bar: Any = None
        if not enabled:
            return
        try:
            from tqdm import tqdm
        except ImportError:
            self.bar = None
        else:
            self.bar = tqdm(total=total, unit=unit, leave=False)

    def set(self, done: int) -> None:
        """Show ``done`` configurations finished."""
        if not self.enabled or done == self.done:
            return
        if self.bar is not None:
            self.bar.update(done - self.done)
        else:
            sys.stderr.write(f"\r{done}/{self.total} {self.unit}")
            sys.stderr.flush()
        self.done = done

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
        elif self.enabled and self.done:
            sys.stderr.write("\n")


def run_local(
    bounds: Sequence[tuple[int, int]],
    call: Callable[[int, int, Callable[[int, int], None]], Any],
    bar: ProgressBar,
    interrupted: Callable[[Any], bool] = lambda r: False,
) -> Gathered:
    """Run ``call(begin, end, progress)`` for each chunk in order on this machine.

    ``progress(done, total)`` is what the core calls while a chunk runs (``done`` within the
    chunk). A chunk whose result says it was ``interrupted`` (the core saw Ctrl-C and returned
    the configurations that ran) is kept and ends the run; Ctrl-C between two chunks ends it
    too.
    """
    out = Gathered()
    try:
        for k, (begin, end) in enumerate(bounds):

            def progress(done: int, _total: int, first: int = begin) -> None:
                bar.set(first + done)

            result = call(begin, end, progress)
            out.results[k] = result
            if interrupted(result):
                out.interrupted = True
                break
    except KeyboardInterrupt:
        out.interrupted = True
    return out


def run_cluster(
    client: Any,
    bounds: Sequence[tuple[int, int]],
    fn: Callable[..., Any],
    shared: Sequence[Any],
    chunk_args: Callable[[int, int], Sequence[Any]],
    bar: ProgressBar,
    name: str,
) -> Gathered:
    """Submit ``fn(*shared, *chunk_args(begin, end))`` for each chunk to a
    ``dask.distributed.Client`` and gather the results as they finish.

    ``shared`` (the system and the load) is scattered to every worker once. ``fn`` must be a
    module-level function of beamequip (the workers import it). Ctrl-C cancels the pending
    tasks and keeps the chunks that finished; an error of a chunk cancels the rest and is
    raised.
    """
    from distributed import as_completed

    out = Gathered()
    token = uuid.uuid4().hex[:8]
    scattered = client.scatter(list(shared), broadcast=True, hash=False)
    futures = [
        client.submit(
            fn, *scattered, *chunk_args(b, e), key=f"beamequip-{name}-{token}-{k}", pure=False
        )
        for k, (b, e) in enumerate(bounds)
    ]
    index = {f.key: k for k, f in enumerate(futures)}
    done = 0
    try:
        for future in as_completed(futures):
            k = index[future.key]
            out.results[k] = future.result()  # raises a chunk's error
            b, e = bounds[k]
            done += e - b
            bar.set(done)
    except KeyboardInterrupt:
        pending = [f for f in futures if not f.done()]
        client.cancel(pending)
        out.interrupted = True
        out.cancelled = len(pending)
    except BaseException:
        client.cancel(futures)
        raise
    finally:
        client.cancel(scattered)
    return out


def merge_records(
    chunks: Iterable[Sequence[tuple[str, int | None, str]]], limit: int | None = None
) -> list[tuple[str, int | None, str]]:
    """The advisories of several chunks, in chunk order, each message once (the first
    ``limit`` distinct ones)."""
    seen: set[str] = set()
    out: list[tuple[str, int | None, str]] = []
    for records in chunks:
        for rule, item, message in records:
            if message in seen:
                continue
            if limit is not None and len(out) >= limit:
                return out
            seen.add(message)
            out.append((rule, item, message))
    return out


def warn_records(records: Sequence[tuple[str, int | None, str]], stacklevel: int) -> None:
    """Issue advisories (the core's (rule, item, message) records) as AccuracyWarning."""
    for rule, item, message in records:
        warnings.warn(AccuracyWarning(message, rule=rule, item=item), stacklevel=stacklevel + 1)
