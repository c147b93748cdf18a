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

import numpy as np
import pytest

import beamequip as core
import beamequip.reference as ref
from beamequip import random_systems as rs

# Both are exact. What separates them after the polish is measured, not derived: at most 7.8e-7
# of an item's peak on the four found systems, and 1.86e-5 on the drawn ones. That worst case is
# a cantilever's item 2.8e-6 L from the clamped end, at 3e-11 of the other item's peak, where
# Newmark at dt/4 agrees with the twin to 5.6e-7; what is left there is about 2 eps of the
# system's largest response. 2e-5 was set from the first draws (2.2e-6) and is not raised; its
# margin on this set is thin. Without the polish, 12 of the 16 fail (the worst, the cantilever,
# by a factor 3.6).
REL = 2e-5

CLAMPED = ("clamped-free", "clamped-pinned", "clamped-clamped")


def _cases(impl):
    # the four systems a search found, and 12 drawn with an item 1e-6 to 5e-6 L from a
    # clamped end
    cases = rs.found_near_support_systems(impl)
    cases += rs.near_support_systems(12, seed=2026, impl=impl, supports=CLAMPED)
    return [(c.system, c.load, c.description) for c in cases]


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
