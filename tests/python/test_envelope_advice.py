"""The envelope estimate's advisories (docs/errors.md, W5-W7), in both implementations.

W5 "envelope": the poles left out may carry more than ENVELOPE_WARNING of the estimate (or a
summed pole could not be refined); W6 "spectrum_vs_envelope": the §4 estimate is more than
SPECTRUM_GUARD from the envelope estimate; W7 "window": the estimated peak lies at the end of
the window. Each is checked where it must fire and where it must not, and the two
implementations give the same rules for the same systems.
"""

from __future__ import annotations

import math
import warnings
from types import ModuleType
from typing import Any

import pytest

from beamequip import AccuracyWarning, paper


def _rules(call: Any) -> list[tuple[str, int | None]]:
    with warnings.catch_warnings(record=True) as got:
        warnings.simplefilter("always", AccuracyWarning)
        call()
    return [(w.message.rule, w.message.item) for w in got if w.category is AccuracyWarning]


def test_w6_flags_the_paper_formula_where_it_is_off(impl: ModuleType) -> None:
    # Fig. 3a's worst point: the SRSS of §4 is +195 % at gamma = 0.001, alpha = -0.15
    s = paper.system(1, 0.001, -0.15, 0.001, impl=impl)
    load = paper.load(impl=impl)
    est = s.peak_estimate(load)
    env = s.peak_estimate(load, method="envelope")
    off = est[0].estimate / env[0].estimate - 1.0
    assert abs(off) > impl.SPECTRUM_GUARD
    assert ("spectrum_vs_envelope", 0) in _rules(lambda: s.peak_estimate(load))
    assert ("spectrum_vs_envelope", 0) in _rules(lambda: s.peak_response(load, "spectrum"))


def test_w6_is_silent_where_the_paper_formula_holds(impl: ModuleType) -> None:
    # the paper's tuned example (Table 2, gamma = 0.01, alpha = 0): §4 within a few % of exact
    s = paper.system(1, 0.01, 0.0, impl=impl)
    load = paper.load(impl=impl)
    est = s.peak_estimate(load)
    env = s.peak_estimate(load, method="envelope")
    assert abs(est[0].estimate / env[0].estimate - 1.0) <= impl.SPECTRUM_GUARD
    assert "spectrum_vs_envelope" not in [r for r, _ in _rules(lambda: s.peak_estimate(load))]


def test_w5_fires_exactly_when_the_left_out_poles_may_carry_too_much(impl: ModuleType) -> None:
    s = paper.system(1, 0.001, -0.15, 0.001, impl=impl)
    load = paper.load(impl=impl)
    for tolerance in (0.5, impl.ENVELOPE_TOLERANCE):
        rec = s.peak_estimate(load, method="envelope", tolerance=tolerance)[0]
        fired = ("envelope", 0) in _rules(
            lambda: s.peak_estimate(load, method="envelope", tolerance=tolerance)
        )
        assert fired == (rec.neglected > impl.ENVELOPE_WARNING * rec.estimate or not rec.refined)
    # the default tolerance (1 %) keeps the neglected bound below the warning level (10 %)
    assert not fired


def test_w7_fires_when_the_window_cuts_the_rise(impl: ModuleType) -> None:
    s = paper.system(1, 0.01, 0.0, impl=impl)
    load = paper.load(impl=impl)
    full = s.peak_estimate(load, method="envelope")[0]
    assert "window" not in [r for r, _ in _rules(lambda: s.peak_estimate(load, method="envelope"))]
    # a tuned pair's beat rises for half a beat period: a window ending at half the peak's
    # time ends while the response still rises, so its peak is a crest within half a period
    # of the end, below the full window's
    short = 0.5 * full.time
    assert short > load.duration
    rec = s.peak_estimate(load, method="envelope", t_end=short)[0]
    assert short - rec.time <= math.pi / s.beam.frequencies(1)[0]
    assert rec.estimate < 0.9 * full.estimate
    assert ("window", 0) in _rules(lambda: s.peak_estimate(load, method="envelope", t_end=short))


@pytest.mark.parametrize(
    "args",
    [(1, 0.001, -0.15, 0.001), (1, 0.01, 0.0, 0.02), (2, 0.05, 0.3, 0.02), (1, 0.1, -0.3, 0.02)],
)
def test_core_and_twin_give_the_same_advice(core: ModuleType, reference: ModuleType, args) -> None:
    for method in ("spectrum", "envelope"):
        got = []
        for impl in (core, reference):
            s, load = paper.system(*args, impl=impl), paper.load(impl=impl)
            got.append(sorted(_rules(lambda: s.peak_estimate(load, method=method))))
        assert got[0] == got[1], method
