#!/usr/bin/env python
"""Monte Carlo throughput: samples per second of ``beamequip.monte_carlo`` on 1 thread, on 2
threads, and on a Dask LocalCluster of 2 worker processes (1 thread each), for the methods
"envelope" and "exact"; and the cluster's overhead per chunk.

    python bench/montecarlo.py                    # ~1 min on 2 cores
    python bench/montecarlo.py --quick            # ~20 s
    python bench/montecarlo.py --markdown out.md --json out.json

The samples are those of ``examples/paper_montecarlo.toml`` (the paper's system: the item's
frequency ± 15 %, its damping and position, the pulse's amplitude, duration and position),
drawn by ``beamequip montecarlo``'s own reading of the file. Every run checks that its peaks
equal those of the 1-thread run, bit for bit. Needs the extra ``beamequip[cluster]``.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time
import warnings
from pathlib import Path
from typing import Any

import numpy as np

import beamequip
from beamequip import io, summary

ROOT = Path(__file__).resolve().parents[1]
TOML = ROOT / "examples" / "paper_montecarlo.toml"


def _cpu(client: Any) -> float:
    """CPU seconds used so far by this process and, with a client, by its workers."""
    used = time.process_time()
    if client is not None:
        used += sum(client.run(time.process_time).values())
    return used


def _timed(fn: Any, repeats: int, client: Any = None) -> tuple[float, float, Any]:
    """The shortest wall time of `repeats` runs (the machine is shared: the least disturbed
    run), the CPU seconds of that run (this process and the cluster's workers) and the last
    result."""
    best, cpu, out = float("inf"), float("nan"), None
    for _ in range(repeats):
        c0 = _cpu(client)
        t0 = time.perf_counter()
        out = fn()
        wall = time.perf_counter() - t0
        if wall < best:
            best, cpu = wall, _cpu(client) - c0
    return best, cpu, out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="fewer samples, one run of each")
    ap.add_argument("--repeats", type=int, default=3, help="runs of each case, the best kept")
    ap.add_argument("--markdown", metavar="FILE", help="write the section as Markdown too")
    ap.add_argument("--json", metavar="FILE", help="write the numbers as JSON")
    args = ap.parse_args(argv)
    warnings.simplefilter("ignore")  # the samples' accuracy advice is not what is measured

    from distributed import Client, LocalCluster

    inp = io.read_input(TOML)
    vary = summary.vary_distributions(inp)
    s, ld = inp.system, inp.load
    scale = 0.25 if args.quick else 1.0
    counts = {"envelope": int(40_000 * scale), "exact": int(2_000 * scale)}
    repeats = 1 if args.quick else max(1, args.repeats)
    load_before = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")

    def run(method: str, n: int, **kw: Any) -> tuple[float, float, Any]:
        return _timed(
            lambda: beamequip.monte_carlo(s, ld, n, vary=vary, methods=(method,), seed=1, **kw),
            repeats,
            kw.get("client"),
        )

    rows: list[dict[str, Any]] = []
    reference: dict[str, np.ndarray] = {}
    with (
        LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
        ) as cluster,
        Client(cluster) as client,
    ):
        client.run(lambda: __import__("beamequip")._core)  # workers import the core first
        for method, n in counts.items():
            for where, kw in (
                ("1 thread", dict(threads=1)),
                ("2 threads", dict(threads=2)),
                ("LocalCluster, 2 workers", dict(client=client)),
            ):
                t, cpu, r = run(method, n, **kw)
                if where == "1 thread":
                    reference[method] = r.peaks[method]
                same = bool(np.array_equal(r.peaks[method], reference[method]))
                rows.append(
                    dict(
                        method=method,
                        where=where,
                        samples=n,
                        seconds=t,
                        rate=n / t,
                        cpu_seconds=cpu,
                        cpu_rate=n / cpu,
                        same=same,
                    )
                )
                print(
                    f"{method:9s} {where:24s} {n:7d} samples {t:7.2f} s {n / t:10.4g}/s "
                    f"{n / cpu:10.4g}/CPU-s {'identical' if same else 'DIFFERENT'}",
                    flush=True,
                )
        # overhead per chunk: the same envelope samples in chunks of 10 and in chunks of 5000
        n = int(20_000 * scale)
        t_small, _, _ = run("envelope", n, client=client, chunk_size=10)
        t_big, _, _ = run("envelope", n, client=client, chunk_size=5_000)
        extra_chunks = n // 10 - -(-n // 5_000)
        overhead = (t_small - t_big) / extra_chunks
        print(
            f"cluster overhead per chunk: {1e3 * overhead:.3g} ms "
            f"({n} samples: {t_small:.2f} s in chunks of 10, {t_big:.2f} s in chunks of 5000)"
        )

    load_after = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    cpu = "unknown"
    try:
        for line in open("/proc/cpuinfo", encoding="utf-8"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    info = {
        "cpus": os.cpu_count(),
        "cpu": cpu,
        "python": platform.python_version(),
        "numpy": np.__version__,
        "beamequip": beamequip.__version__,
        "dask": __import__("dask").__version__,
        "load_average": [load_before, load_after],
        "repeats": repeats,
    }
    one = {r["method"]: r["rate"] for r in rows if r["where"] == "1 thread"}
    one_cpu = {r["method"]: r["cpu_rate"] for r in rows if r["where"] == "1 thread"}
    lines = [
        "## Monte Carlo (`python bench/montecarlo.py`)",
        "",
        f"{info['cpus']} CPUs ({cpu}), Python {info['python']}, NumPy {info['numpy']}, "
        f"Dask {info['dask']}; the samples of `examples/paper_montecarlo.toml` (seed 1); "
        f"the best of {repeats} runs; load average {load_before:.2f} before, "
        f"{load_after:.2f} after. Every run's peaks equal the 1-thread run's, bit for bit.",
        "",
        "| method | where | samples | time | samples/s | vs 1 thread | samples per CPU-s |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['method']} | {r['where']} | {r['samples']} | {r['seconds']:.2f} s | "
            f"{r['rate']:.4g} | {r['rate'] / one[r['method']]:.2f}× | {r['cpu_rate']:.4g} |"
        )
    lines += [
        "",
        "Samples per CPU-second: the samples over the CPU time of this process and, on the "
        "cluster, of its workers (their scheduler and nanny not counted): the cost of a sample "
        "whatever else shares the machine.",
        "",
        f"Cluster overhead per chunk: {1e3 * overhead:.3g} ms of wall time on the 2 workers "
        f"({n} envelope samples: {t_small:.2f} s in chunks of 10, {t_big:.2f} s in chunks of "
        f"5000): {100 * overhead / (10_000 / one_cpu['envelope']):.2g} % of a chunk of 10 000 "
        "envelope samples (the largest default chunk), "
        f"{100 * overhead / (1_000 / one_cpu['exact']):.2g} % of a chunk of 1000 exact peaks.",
    ]
    text = "\n".join(lines) + "\n"
    print("\n" + text)
    if args.markdown:
        Path(args.markdown).write_text(text, encoding="utf-8")
    if args.json:
        Path(args.json).write_text(
            json.dumps(dict(info=info, runs=rows, overhead_per_chunk_s=overhead), indent=2),
            encoding="utf-8",
        )
    return 0 if all(r["same"] for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
