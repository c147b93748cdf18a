"""The error distribution of the two peak estimates on random realistic systems.

For each seed, ``beamequip.random_systems.compare_estimates`` draws systems (one to three items
on one of two beams, tuned, detuned and clustered, three pulse shapes; the module's docstring
says how) and sets the §4 estimate and the envelope estimate of every item beside its exact
peak. Printed: min / median / max of estimate/exact − 1, the count outside ±5 % and ±10 %,
below −10 %, and whether the envelope's bound is at or above the exact peak.

Run: ``python examples/envelope_accuracy.py [--systems 60] [--seeds 1 2 3]``. With
``--fig3 DIR`` (the output of ``beamequip paper --out DIR``) it prints the same distribution of
both estimates over each Fig. 3 sweep (fig3a.csv, fig3b.csv, fig3c.csv) as well.
"""

from __future__ import annotations

import argparse
import csv
from pathlib import Path

import numpy as np

from beamequip.random_systems import compare_estimates
from beamequip.report import error_distribution


def summary(label: str, errors: np.ndarray) -> str:
    d = error_distribution(errors)
    refused = f"  no estimate: {d['refused']}" if d["refused"] else ""
    return (
        f"  {label:9s} min {100 * d['min']:+8.3f} %  median {100 * d['median']:+8.3f} %  "
        f"max {100 * d['max']:+8.3f} %  outside ±5 %: {d['outside_5']:3d}  "
        f"outside ±10 %: {d['outside_10']:3d}  below −10 %: {d['below_10']:3d}{refused}"
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--systems", type=int, default=60, help="systems per seed")
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument(
        "--fig3", metavar="DIR", help="also the Fig. 3 sweeps of beamequip paper --out DIR"
    )
    args = ap.parse_args()
    if args.fig3:
        for letter in "abc":
            with open(Path(args.fig3) / f"fig3{letter}.csv", encoding="utf-8") as fh:
                sweep = list(csv.DictReader(fh))
            print(f"Fig. 3{letter}: gamma = {sweep[0]['gamma']}, {len(sweep)} detunings")
            print(summary("§4", np.array([float(r["relative_error"]) for r in sweep])))
            print(summary("envelope", np.array([float(r["envelope_error"]) for r in sweep])))
    rows = []
    for seed in args.seeds:
        rows += [dict(r, seed=seed) for r in compare_estimates(args.systems, seed)]
    spec = np.array([r["spectrum_error"] for r in rows])
    env = np.array([r["envelope_error"] for r in rows])
    ratio = np.array([r["bound_ratio"] for r in rows])
    kinds = sorted({r["kind"] for r in rows})
    print(
        f"{len(rows)} items of {args.systems * len(args.seeds)} systems (seeds {args.seeds}): "
        + ", ".join(f"{sum(r['kind'] == k for r in rows)} {k}" for k in kinds)
    )
    print(summary("§4", spec))
    print(summary("envelope", env))
    print(
        f"  bound ≥ exact: {int(np.sum(ratio >= 1.0))}/{len(rows)}  (bound/exact: min "
        f"{ratio.min():.3f}, median {np.median(ratio):.3f}, max {ratio.max():.3f})"
    )
    worst = max(rows, key=lambda r: abs(r["envelope_error"]))
    print(
        f"  the envelope's worst item: seed {worst['seed']}, system {worst['system']}, item "
        f"{worst['item']} ({worst['kind']}; {worst['description']}): "
        f"{100 * worst['envelope_error']:+.3f} %"
    )


if __name__ == "__main__":
    main()
