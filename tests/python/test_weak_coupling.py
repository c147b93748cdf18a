"""The exact solution keeps its digits for an item the beam barely moves.

An item a few 1e-6 L from a clamped end, where every mode shape grows as (β_i x)², moves 1e-12
as much as the other items. The dense eigen-solves fix every entry of a mode to about
eps ω_max / gap of its largest, far above the item's entries in the modes it does not
dominate: the core's modal exact peak of such an item came out 3.6 times the true one (the
cantilever of ``random_systems.found_near_support_systems``). The core now solves those
entries from the rows of Eq. 1.6 (``cpp/src/mode_polish.hpp``). The reference is the twin's
exact solution, a Padé exponential of the physical state matrix (no eigenvectors at all): an
independent check, not a port.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import beamequip as core
import beamequip.reference as ref
from beamequip import random_systems as rs

# Both are exact; what separates them is the round-off of the weakly coupled item's own rows:
# at most 2.2e-6 of an item's peak on these cases (20 of them with 16 random ones, seed 2026),
# and 5e-9 where the items are a few 1e-6 L from a pinned end. 2e-5 keeps a margin of about 9;
# the dense modes gave factors (3.6 on the cantilever) and 5e-5 on the clamped–pinned beam.
REL = 2e-5

CLAMPED = ("clamped-free", "clamped-pinned", "clamped-clamped")


def _random_clamped_cases(count: int, seed: int, impl) -> list[tuple]:
    """``count`` random systems with item 0 1e-6 to 5e-6 L from the clamped end at x = 0 and
    item 1 uniform in [0.3, 1] L, on the paper's beam with a clamped end (the support case
    uniform over CLAMPED), 20 modes, beam damping uniform in [0, 1 %]; masses log-uniform in
    [1e-3, 2e-2] of the beam's, frequencies uniform in [0.5, 3] Ω₁, damping ratios in
    [0.5 %, 5 %]; a triangular or half-sine pulse of t_d in [0.05, 1] T₁ at [0.2, 0.8] L."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(count):
        sup = CLAMPED[int(rng.integers(len(CLAMPED)))]
        EI, rhoA, L = 1.728e10, 0.3729, 120.0
        beam = impl.Beam(EI, rhoA, L, supports=sup)
        w1 = float(beam.frequencies(1)[0])
        items = []
        for x in (
            L * math.exp(rng.uniform(math.log(1e-6), math.log(5e-6))),
            L * rng.uniform(0.3, 1.0),
        ):
            mass = rhoA * L * math.exp(rng.uniform(math.log(1e-3), math.log(2e-2)))
            w = w1 * rng.uniform(0.5, 3.0)
            items.append(
                impl.Equipment(mass, mass * w * w, 2.0 * rng.uniform(0.005, 0.05) * mass * w, x)
            )
        zb = rng.uniform(0.0, 0.01)
        kind = ("triangular", "half_sine")[int(rng.integers(2))]
        td = rng.uniform(0.05, 1.0) * 2.0 * math.pi / w1
        load = getattr(impl.ImpactLoad, kind)(1.0, td, L * rng.uniform(0.2, 0.8))
        out.append(
            (impl.System(beam, items, 20, zb), load, f"{sup}, item 0 at {items[0].x / L:.2e} L")
        )
    return out


def _cases(impl):
    found = [(c.system, c.load, c.description) for c in rs.found_near_support_systems(impl)]
    return found + _random_clamped_cases(12, 2026, impl)


@pytest.mark.parametrize("k", range(4 + 12))
def test_exact_keeps_the_digits_of_an_item_the_beam_barely_moves(k):
    s_c, load_c, desc = _cases(core)[k]
    s_r, load_r, _ = _cases(ref)[k]
    dt = rs.reference_dt(s_c)
    t_end = min(float(s_c.default_t_end(load_c)), 1.0)  # the twin's exponential is the slow one
    got = np.asarray(s_c.peak_response(load_c, method="exact", dt=dt, t_end=t_end))
    want = np.asarray(s_r.peak_response(load_r, method="exact", dt=dt, t_end=t_end))
    # every item against its own peak, however small
    np.testing.assert_array_less(np.abs(got - want), REL * want, err_msg=desc)
