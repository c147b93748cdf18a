#!/usr/bin/env python
"""The envelope estimate on a stress set wider than ``beamequip.random_systems``, against the
exact peak (docs/derivation.md Part IV §5 quotes it):

    python bench/envelope_stress.py --count 20000        # ~35 min on one core
    python bench/envelope_stress.py --count 300 --csv rows.csv
    python bench/envelope_stress.py --count 300 --items 12 40   # the block shift's range

Each random system: the paper's or the floor beam, n = 5, 10, 20 or 40 modes, beam damping 0
(one in five) or uniform in [0, 5 %]; a rectangular, half-sine or triangular pulse of duration
log-uniform in [0.02, 5] T₁ at x_p uniform in [0.02, 0.98] L; 1 to 6 items (``--items``) of
damping ratio log-uniform in [0.05 %, 10 %]. In one system of three (a cluster) each later item is, three
times in four, a copy of an earlier item's frequency (exactly, three times in ten, else within
±1 %): half the time, where that item is tuned to a beam mode, on the same mode at another
position with its own γ, else of a mass within a factor e of its mass, anywhere. The other
items are tuned to mode 1 to 5 (γ log-uniform in [1e-4, 0.5], detuning uniform in ±0.1; near a
node, 0.05 ≤ |sin| ≤ 0.3, one in four; at the load point one in seven) or detuned (frequency
log-uniform in [0.05, 50] Ω₁, mass log-uniform in [1e-4, 0.05] of the beam's). Then 60 odd
systems: an undamped item, no damping at all, two identical items at one point, an item at
50 Ω₁, one at 0.05 Ω₁.

The exact peak is ``peak_response(method="exact", dt=reference_dt(system))``, as in
``random_systems.exact_peaks``. Printed: the error distribution of ``peak_estimate(method=
"envelope")``, bound/exact, neglected/estimate, the W5 warnings and the worst items.
"""

from __future__ import annotations

import argparse
import csv
import math
import time
import warnings
from typing import Any

import numpy as np

import beamequip as be
from beamequip import AccuracyWarning
from beamequip.random_systems import FLOOR_BEAM, PAPER_BEAM, reference_dt

BEAMS = {"paper": PAPER_BEAM, "floor": FLOOR_BEAM}
KINDS = ("rectangular", "half_sine", "triangular")
N_MODES = (5, 10, 20, 40)
SEED = 20240601


def _log_uniform(rng: np.random.Generator, lo: float, hi: float) -> float:
    return math.exp(rng.uniform(math.log(lo), math.log(hi)))


def _item(mass: float, w: float, xi: float, x: float) -> dict[str, float]:
    return {"mass": mass, "stiffness": mass * w * w, "damping": 2.0 * xi * mass * w, "x": x}


def _tuned(
    beam: Any, mode: int, gamma: float, x: float, alpha: float, xi: float
) -> dict[str, float]:
    """Equipment.tuned's item, as explicit numbers."""
    e = be.Equipment.tuned(beam, mode, gamma, x, alpha, xi)
    return {"mass": e.mass, "stiffness": e.stiffness, "damping": e.damping, "x": x}


def _position(rng: np.random.Generator, L: float, mode: int, near_node: bool) -> float:
    """x with 0.05 <= |sin(mode pi x/L)| <= 0.3 (near a node) or > 0.3."""
    while True:
        x = rng.uniform(0.02, 0.98) * L
        s = abs(math.sin(mode * math.pi * x / L))
        if (near_node and 0.05 <= s <= 0.3) or (not near_node and s > 0.3):
            return x


def _described(
    beam: str,
    n_modes: int,
    zeta_b: float,
    kind: str,
    td: float,
    xp: float,
    items: list[dict[str, float]],
    desc: str,
) -> dict[str, Any]:
    """A system as explicit numbers (build() makes it)."""
    return {
        "beam": beam,
        "n_modes": n_modes,
        "zeta_b": zeta_b,
        "kind": kind,
        "td": td,
        "xp": xp,
        "items": items,
        "desc": desc,
    }


def random_system(
    rng: np.random.Generator, items_range: tuple[int, int] = (1, 6)
) -> dict[str, Any]:
    """One random system of the module's text, as explicit numbers, of items_range[0] to
    items_range[1] items."""
    name = "paper" if rng.random() < 0.5 else "floor"
    spec = BEAMS[name]
    L = spec["L"]
    beam = be.Beam(spec["EI"], spec["rhoA"], L)
    Om = [float(w) for w in beam.frequencies(5)]
    T1 = 2.0 * math.pi / Om[0]
    zb = 0.0 if rng.random() < 0.2 else rng.uniform(0.0, 0.05)
    n_modes = N_MODES[int(rng.integers(0, 4))]
    kind = KINDS[int(rng.integers(0, 3))]
    td = T1 * _log_uniform(rng, 0.02, 5.0)
    xp = rng.uniform(0.02, 0.98) * L
    m = int(rng.integers(items_range[0], items_range[1] + 1))
    cluster = rng.random() < 0.35
    items: list[dict[str, float]] = []
    modes: list[int | None] = []  # the beam mode an item is tuned to, if any
    for r in range(m):
        xi = _log_uniform(rng, 5e-4, 0.1)
        u = rng.random()  # drawn for every item: the seed fixes each system's draws
        if cluster and r > 0 and u < 0.75:
            j = int(rng.integers(0, r))
            w0 = math.sqrt(items[j]["stiffness"] / items[j]["mass"])
            w = w0 if rng.random() < 0.3 else w0 * (1.0 + rng.uniform(-0.01, 0.01))
            mode = modes[j]
            if mode and rng.random() < 0.5:  # on the same beam mode, its own gamma
                x = _position(rng, L, mode, rng.random() < 0.2)
                gamma = _log_uniform(rng, 1e-4, 0.5)
                s = math.sin(mode * math.pi * x / L)
                items.append(_item(gamma * spec["rhoA"] * L / (2.0 * s * s), w, xi, x))
            else:  # tuned to item j
                mass = items[j]["mass"] * math.exp(rng.uniform(-1.0, 1.0))
                items.append(_item(mass, w, xi, rng.uniform(0.02, 0.98) * L))
            modes.append(mode)
        elif rng.random() < 0.6:
            mode = int(rng.integers(1, 6))
            gamma = _log_uniform(rng, 1e-4, 0.5)
            alpha = rng.uniform(-0.1, 0.1)
            if rng.random() < 0.15 and abs(math.sin(mode * math.pi * xp / L)) >= 0.05:
                x = xp
            else:
                x = _position(rng, L, mode, rng.random() < 0.25)
            items.append(_tuned(beam, mode, gamma, x, alpha, xi))
            modes.append(mode)
        else:
            w = Om[0] * _log_uniform(rng, 0.05, 50.0)
            mass = spec["rhoA"] * L * _log_uniform(rng, 1e-4, 0.05)
            x = xp if rng.random() < 0.1 else rng.uniform(0.02, 0.98) * L
            items.append(_item(mass, w, xi, x))
            modes.append(None)
    desc = f"{name} n={n_modes} zb={zb:.4f} {kind} td/T1={td / T1:.4g} xp/L={xp / L:.3f}"
    return _described(name, n_modes, zb, kind, td, xp, items, desc)


def odd_systems(rng: np.random.Generator) -> list[dict[str, Any]]:
    """The 60 odd systems of the module's text."""
    out = []
    for v in range(60):
        name = ("paper", "floor")[v % 2]
        spec = BEAMS[name]
        L = spec["L"]
        beam = be.Beam(spec["EI"], spec["rhoA"], L)
        Om = [float(w) for w in beam.frequencies(5)]
        T1 = 2.0 * math.pi / Om[0]
        kind = KINDS[(v // 2) % 3]
        td = T1 * _log_uniform(rng, 0.02, 5.0)
        xp = rng.uniform(0.02, 0.98) * L
        n_modes = N_MODES[int(rng.integers(0, 4))]
        case = (v // 6) % 5
        gamma = _log_uniform(rng, 1e-3, 0.1)
        mode = int(rng.integers(1, 4))
        x = _position(rng, L, mode, False)
        M = spec["rhoA"] * L
        if case == 0:  # an undamped item on a damped beam
            zb = rng.uniform(0.005, 0.05)
            items = [_tuned(beam, mode, gamma, x, rng.uniform(-0.05, 0.05), 0.0)]
            if v % 4 == 0:
                items.append(_tuned(beam, 1, 0.01, 0.5 * L, 0.0, 0.02))
            label = "undamped item"
        elif case == 1:  # no damping at all
            zb = 0.0
            items = [_tuned(beam, mode, gamma, x, rng.uniform(-0.05, 0.05), 0.0)]
            if v % 4 == 1:
                w = Om[0] * _log_uniform(rng, 0.3, 10.0)
                items.append(_item(0.01 * M, w, 0.0, rng.uniform(0.05, 0.95) * L))
            label = "undamped"
        elif case == 2:  # two identical items at one point
            zb = rng.uniform(0.0, 0.03)
            it = _tuned(
                beam, mode, gamma, x, rng.uniform(-0.05, 0.05), _log_uniform(rng, 1e-3, 0.05)
            )
            items = [dict(it), dict(it)]
            label = "identical pair"
        else:  # an item at 50 or at 0.05 Omega_1
            zb = rng.uniform(0.0, 0.03)
            mass = M * _log_uniform(rng, 1e-3, 0.05)
            w = (50.0 if case == 3 else 0.05) * Om[0]
            items = [_item(mass, w, _log_uniform(rng, 1e-3, 0.05), rng.uniform(0.05, 0.95) * L)]
            if v % 4 == (3 if case == 3 else 0):
                items.append(_tuned(beam, mode, gamma, x, 0.0, 0.02))
            label = "stiff item" if case == 3 else "soft item"
        desc = f"{label}: {name} n={n_modes} zb={zb:.4f} {kind} td/T1={td / T1:.4g}"
        out.append(_described(name, n_modes, zb, kind, td, xp, items, desc))
    return out


def build(sp: dict[str, Any]) -> tuple[Any, Any]:
    """The system and load of a description."""
    spec = BEAMS[sp["beam"]]
    beam = be.Beam(spec["EI"], spec["rhoA"], spec["L"])
    items = [be.Equipment(i["mass"], i["stiffness"], i["damping"], i["x"]) for i in sp["items"]]
    system = be.System(beam, items, sp["n_modes"], sp["zeta_b"])
    return system, getattr(be.ImpactLoad, sp["kind"])(1.0, sp["td"], sp["xp"])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--count", type=int, default=20000, help="random systems (then 60 odd ones)")
    ap.add_argument("--seed", type=int, default=SEED)
    ap.add_argument("--csv", help="write one row per item to this file")
    ap.add_argument(
        "--items",
        type=int,
        nargs=2,
        default=(1, 6),
        metavar=("LO", "HI"),
        help="items per random system, LO to HI (default 1 6)",
    )
    a = ap.parse_args()
    if not 1 <= a.items[0] <= a.items[1]:
        ap.error(f"--items must be 1 <= LO <= HI, got {a.items[0]} {a.items[1]}")
    rng = np.random.default_rng(a.seed)
    systems = [random_system(rng, (a.items[0], a.items[1])) for _ in range(a.count)]
    systems += odd_systems(np.random.default_rng(a.seed + 1))
    rows = []
    t0 = time.perf_counter()
    for k, sp in enumerate(systems):
        system, load = build(sp)
        with warnings.catch_warnings():  # the reference's truncation advice (W4) is not news
            warnings.simplefilter("ignore", AccuracyWarning)
            exact = np.asarray(system.peak_response(load, method="exact", dt=reference_dt(system)))
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", AccuracyWarning)
            records = system.peak_estimate(load, method="envelope")
        w5 = {
            w.message.item
            for w in caught
            if isinstance(w.message, AccuracyWarning) and w.message.rule == "envelope"
        }
        for r, (x, e) in enumerate(zip(exact, records, strict=True)):
            rows.append(
                {
                    "system": k,
                    "item": r,
                    "description": sp["desc"],
                    "exact": float(x),
                    "estimate": e.estimate,
                    "bound": e.bound,
                    "error": e.estimate / x - 1.0,
                    "bound_ratio": e.bound / x,
                    "neglected_share": e.neglected / e.estimate if e.estimate > 0 else 0.0,
                    "w5": r in w5,
                }
            )
    seconds = time.perf_counter() - t0
    err = np.array([r["error"] for r in rows])
    ratio = np.array([r["bound_ratio"] for r in rows])
    share = np.array([r["neglected_share"] for r in rows])
    print(f"{len(rows)} items of {len(systems)} systems (seed {a.seed}), {seconds:.0f} s")
    print(
        f"envelope error: min {err.min():+.3%}, median {np.median(err):+.2e}, max {err.max():+.3%}"
    )
    print(
        "|error| above "
        + ", ".join(f"{t:.0%}: {(abs(err) > t).sum()}" for t in (0.01, 0.02, 0.05, 0.10))
    )
    print(f"bound/exact: min {ratio.min():.5f}; below 1: {(ratio < 1.0).sum()}")
    print(
        f"neglected/estimate: max {share.max():.4f}; W5 warnings: {sum(row['w5'] for row in rows)}"
    )
    print("worst items (system, item, error, W5):")
    for row in sorted(rows, key=lambda row: -abs(row["error"]))[:5]:
        print(
            f"  {row['system']:6d} {row['item']} {row['error']:+.3%} {row['w5']}  "
            f"{row['description']}"
        )
    if a.csv:
        with open(a.csv, "w", newline="") as f:
            out = csv.DictWriter(f, fieldnames=list(rows[0]))
            out.writeheader()
            out.writerows(rows)


if __name__ == "__main__":
    main()
