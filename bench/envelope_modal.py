#!/usr/bin/env python
"""The envelope estimate on structures given by modal data with nearly repeated modes
(``beamequip.random_systems.modal_systems``), against the exact peak, with the time of each:

    python bench/envelope_modal.py --count 20                        # n = 60 to 120, 2 to 8 items
    python bench/envelope_modal.py --count 10 --modes 400 400 --items 8 8

Printed: the median n, the envelope's error (min / median / max), bound/exact, how many
systems took the exact model and why (``fallback``), the median time of ``peak_response(method=
"envelope")`` and of ``peak_response(method="exact")`` (its default dt) with their ratio, each
the best of ``--repeat`` calls, and the slowest envelope call. The exact peak for the errors is
sampled at ``reference_dt(system)``, as in ``random_systems.exact_peaks``. docs/performance.md
quotes it.
"""

from __future__ import annotations

import argparse
import collections
import platform
import time
import warnings

import numpy as np

from beamequip import AccuracyWarning
from beamequip.random_systems import exact_peaks, modal_systems


def best_time(f, repeat: int) -> float:
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        best = min(best, time.perf_counter() - t0)
    return best


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--count", type=int, default=20)
    ap.add_argument("--seed", type=int, default=20261224)
    ap.add_argument("--modes", type=int, nargs=2, default=(60, 120), metavar=("LO", "HI"))
    ap.add_argument("--items", type=int, nargs=2, default=(2, 8), metavar=("LO", "HI"))
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args()
    cases = modal_systems(a.count, a.seed, tuple(a.modes), tuple(a.items))
    errors, ratios, t_env, t_exact = [], [], [], []
    reasons: collections.Counter[str] = collections.Counter()
    whys: list[str] = []  # per system
    for case in cases:
        s, load = case.system, case.load
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", AccuracyWarning)
            est = s.peak_estimate(load, method="envelope")
            te = best_time(lambda: s.peak_response(load, method="envelope"), a.repeat)
            tx = best_time(lambda: s.peak_response(load, method="exact"), a.repeat)
            # the exact peak of the same truncated model (a truncation warning applies to both)
            ex = exact_peaks(case)
        errors += [e.estimate / x - 1.0 for e, x in zip(est, ex, strict=True)]
        ratios += [e.bound / x for e, x in zip(est, ex, strict=True)]
        why = est[0].fallback.split(" (")[0] or "none (refined)"
        reasons[why] += 1
        whys.append(why)
        t_env.append(te)
        t_exact.append(tx)
    err = np.array(errors)
    n_median = np.median([case.system.n_modes for case in cases])
    print(
        f"{len(cases)} systems, {err.size} items (n = {a.modes[0]}..{a.modes[1]} modes, "
        f"median {n_median:.0f}; {a.items[0]}..{a.items[1]} items, seed {a.seed})"
    )
    print(
        f"envelope error: min {err.min():+.3e}  median {np.median(err):+.3e}  "
        f"max {err.max():+.3e}  beyond ±1 %: {int(np.sum(np.abs(err) > 0.01))}"
    )
    print(f"bound/exact: min {min(ratios):.5f}")
    print("exact model taken (fallback):")
    for why, k in reasons.most_common():
        print(f"  {k:4d}  {why}")
    te, tx = np.median(t_env), np.median(t_exact)
    print(
        f"median time: envelope {te * 1e3:.2f} ms, exact {tx * 1e3:.2f} ms, exact/envelope "
        f"{tx / te:.1f}x (median of the ratios {np.median(np.array(t_exact) / t_env):.1f}x)"
    )
    slow = int(np.argmax(t_env))
    print(
        f"slowest envelope: {t_env[slow] * 1e3:.2f} ms (exact {t_exact[slow] * 1e3:.2f} ms; "
        f"exact model taken: {whys[slow]}); "
        f"smallest exact/envelope {min(np.array(t_exact) / t_env):.1f}x"
    )
    print(f"machine: {platform.processor() or platform.machine()}, {platform.platform()}")


if __name__ == "__main__":
    main()
