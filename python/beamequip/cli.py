"""Command line: ``beamequip paper`` regenerates the paper's example."""

from __future__ import annotations

import argparse
import sys
import time
from typing import Sequence


def _cmd_paper(args: argparse.Namespace) -> int:
    from . import paper

    print("beamequip — the numerical example of the paper (§5)")
    print(f"beam: EI = {paper.EI:g} lb·in², ρA = {paper.RHOA:g} lb·s²/in², L = {paper.L:g} in")
    print(f"item at L/4 tuned to mode 1, ξ = {paper.DAMPING_RATIO:g}; "
          f"{paper.PULSE_DURATION:g} s rectangular pulse of 1 lb at 3L/4; "
          f"{paper.N_MODES} beam modes\n")
    t0 = time.perf_counter()
    rows = paper.example_rows(dt=args.dt)
    print(f"{'gamma':>7} {'omega_1':>10} {'omega_2':>10} {'omega_3':>10} "
          f"{'t_end':>7} {'Newmark peak u':>15}")
    print(f"{'':>7} {'[rad/s]':>10} {'[rad/s]':>10} {'[rad/s]':>10} {'[s]':>7} {'[in/lb]':>15}")
    for r in rows:
        w = r["frequencies"]
        print(f"{r['gamma']:7.3g} {w[0]:10.3f} {w[1]:10.3f} {w[2]:10.3f} "
              f"{r['t_end']:7.3f} {r['newmark_peak']:15.6e}")
    print(f"\nNewmark dt = {args.dt:g} s; done in {time.perf_counter() - t0:.2f} s")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="beamequip",
        description="Equipment on a simply supported beam under impact: modes and peak response.",
    )
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("paper", help="regenerate the paper's numerical example (§5)",
                       description="Regenerate the paper's numerical example (§5) and print it.")
    p.add_argument("--dt", type=float, default=1e-4, help="Newmark step [s] (default 1e-4)")
    p.set_defaults(func=_cmd_paper)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args))
    except ValueError as exc:
        print(f"beamequip: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
