"""The envelope estimate (docs/derivation.md (Part IV)) against exact peaks.

The estimate is the maximum of the phased sum of the summed poles. What separates it from the
exact peak of the same truncated system is:
  * the poles left out: their bound is at most `tolerance` (1 %) of the estimate when computed
    with their first-order residues, and the bound counts first-order residues twice, so the
    neglected part is within 2 x tolerance = 2 % of the estimate;
  * the reference's sampling: exact peaks sampled at dt <= T/200 are at most
    1 - cos(pi/200) = 1.2e-4 below the continuous maximum that the estimate finds.
Hence ERR = 2 % below. Everything else (poles, residues, the search) is exact to round-off or
to Newton's convergence.
"""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest

import beamequip as be
import beamequip.reference as ref
from beamequip import random_systems as rsys

TOLERANCE = 0.01
ERR = 2 * TOLERANCE + 1.2e-4  # see the module docstring

BEAM = be.Beam(1.728e10, 0.3729, 120.0)  # the paper's beam (§5.2)
PULSE = be.ImpactLoad.rectangular(1.0, 0.05, 90.0)


def estimate(system, load, **kw):
    return system.peak_estimate(load, method="envelope", **kw)


def exact(system, load, **kw):
    return np.asarray(
        system.peak_response(load, method="exact", dt=rsys.reference_dt(system), **kw)
    )


def to_reference(system, load):
    b = system.beam
    items = [ref.Equipment(e.mass, e.stiffness, e.damping, e.x) for e in system.equipment]
    beam = ref.Beam(b.EI, b.rhoA, b.L, supports=b.supports)
    rs = ref.System(beam, items, system.n_modes, system.beam_damping_ratio)
    rl = ref.ImpactLoad.sampled(np.asarray(load.times), np.asarray(load.values), load.x)
    return rs, rl


# ---------------------------------------------------------------- random realistic systems
CASES = rsys.realistic_systems(60, seed=20261215)


@pytest.fixture(scope="module")
def random_results():
    rows = []
    for case in CASES:
        ex = rsys.exact_peaks(case)
        for r, e in enumerate(estimate(case.system, case.load)):
            rows.append((case, r, e, ex[r]))
    return rows


def test_random_systems_within_error_of_exact(random_results):
    errs = np.array([e.estimate / ex - 1.0 for _, _, e, ex in random_results])
    bad = [
        (c.description, r, e.estimate / ex - 1.0)
        for c, r, e, ex in random_results
        if abs(e.estimate / ex - 1.0) > ERR
    ]
    assert not bad, bad
    assert len(errs) > 100  # 1-3 items per system
    assert abs(np.median(errs)) < 1e-3  # no bias: the estimate is the exact sum's maximum


def test_random_systems_bound_is_above_exact(random_results):
    low = [(c.description, r, e.bound / ex) for c, r, e, ex in random_results if e.bound < ex]
    assert not low, low


def test_random_systems_neglected_poles_within_twice_the_tolerance(random_results):
    """The selection leaves out poles whose first-order bound is below tolerance x estimate;
    with exact residues (the record's `neglected`) they stay within twice that: the premise of
    ERR."""
    over = [
        (c.description, r, e.neglected / e.estimate)
        for c, r, e, _ in random_results
        if e.neglected > 2 * TOLERANCE * e.estimate
    ]
    assert not over, over


def test_random_systems_cover_what_they_claim():
    kinds = {k for c in CASES for k in c.items}
    assert {"detuned", "cluster", "tuned1", "tuned2", "tuned3"} <= kinds
    loads = {c.load.kind for c in CASES}
    assert loads == {"rectangular", "half_sine", "triangular"}


def test_random_systems_are_reproducible():
    a = rsys.realistic_systems(3, seed=7)
    b = rsys.realistic_systems(3, seed=7)
    assert [c.description for c in a] == [c.description for c in b]
    assert a[0].system.equipment[0].mass == b[0].system.equipment[0].mass


def test_peak_time_is_where_the_exact_response_peaks():
    """|u(time)| of the exact history equals the estimate (the time is not a guess)."""
    for case in CASES[:12]:
        for r, e in enumerate(estimate(case.system, case.load)):
            h = case.system.response(case.load, np.array([e.time]), method="exact")
            u = abs(h.equipment_displacement[0, r])
            assert u == pytest.approx(e.estimate, rel=ERR, abs=0.0), case.description


# ---------------------------------------------------------------- Fig. 3 sweeps
@pytest.mark.parametrize("gamma", [0.001, 0.01, 0.1])
def test_fig3_sweep_within_error(gamma):
    for alpha in np.linspace(-0.3, 0.3, 61):
        s = be.System(BEAM, [be.Equipment.tuned(BEAM, 1, gamma, 30.0, alpha, 0.001)], 20)
        ex = exact(s, PULSE)[0]
        e = estimate(s, PULSE)[0]
        assert e.estimate == pytest.approx(ex, rel=ERR, abs=0.0), alpha
        assert e.bound >= ex


def test_fig4_estimates_beside_the_exact_history():
    """The envelope record of paper.fig4_data() (the report's Fig. 4 and its table): within ERR
    of the peak of the exact history beside it (sampled every 1e-4 s, below T/200), its bound
    above that peak, and the history at its time as large as the estimate (interpolated
    linearly between samples: (Ω dt)²/8 = 3e-5 of the amplitude at most, within ERR)."""
    from beamequip import paper

    f4 = paper.fig4_data()
    t, u = np.asarray(f4["t"]), np.asarray(f4["exact"])
    peak = float(np.max(np.abs(u)))
    assert f4["envelope_estimate"] == pytest.approx(peak, rel=ERR, abs=0.0)
    assert f4["envelope_bound"] >= peak
    at_time = abs(float(np.interp(f4["envelope_time"], t, u)))
    assert at_time == pytest.approx(f4["envelope_estimate"], rel=ERR, abs=0.0)


# ---------------------------------------------------------------- clusters
def _items_on_one_mode(n_items, same_frequency=True):
    items = []
    for k, x in enumerate((20.0, 30.0, 45.0)[:n_items]):
        det = 0.0 if same_frequency else 0.01 * k
        items.append(be.Equipment.tuned(BEAM, 1, 0.005 * (k + 1), x, det, 0.002))
    return items


@pytest.mark.parametrize("n_items", [2, 3])
def test_several_items_on_one_mode(n_items):
    s = be.System(BEAM, _items_on_one_mode(n_items), 20)
    ex = exact(s, PULSE)
    for r, e in enumerate(estimate(s, PULSE)):
        assert e.estimate == pytest.approx(ex[r], rel=ERR, abs=0.0)
        assert e.bound >= ex[r]
        assert e.refined


@pytest.mark.parametrize("n_items", [2, 5, 12])
def test_identical_items_at_one_point(n_items):
    """Identical items at one point: their relative motions leave the beam at rest, so the
    item's own pole is a root of multiplicity n - 1 that the load does not excite. The estimate
    is within ERR of the exact peak, bounded by `bound`, and equal to the twin's (which refines
    from its dense eigen-solution) to 1e-9: both sum exact poles, whose round-off differs."""
    items = [be.Equipment.tuned(BEAM, 1, 0.01, 30.0, 0.0, 0.001)] * n_items
    s = be.System(BEAM, items, 20)
    ex = exact(s, PULSE)
    got = estimate(s, PULSE)
    rs, rl = to_reference(s, PULSE)
    want = rs.peak_estimate(rl, method="envelope")
    for r, e in enumerate(got):
        assert e.estimate == pytest.approx(ex[r], rel=ERR, abs=0.0)
        assert e.bound >= ex[r]
        assert e.estimate == pytest.approx(want[r].estimate, rel=1e-9, abs=0.0)


def test_items_tuned_to_each_other():
    """Two items of equal frequency between beam modes 1 and 2: coupled through the beam only."""
    w = 2.0 * BEAM.frequencies(1)[0]
    items = [be.Equipment(0.05, 0.05 * w * w, 2 * 0.001 * 0.05 * w, x) for x in (30.0, 100.0)]
    s = be.System(BEAM, items, 20)
    ex = exact(s, PULSE)
    for r, e in enumerate(estimate(s, PULSE)):
        assert e.estimate == pytest.approx(ex[r], rel=ERR, abs=0.0)


def _many_items(seed):
    """12 to 16 items, detuned over 0.5 to 6 Omega_1 or tuned to modes 1 to 4 (detuning up to
    +-5 %), 1 to 5 % of the beam's mass in all, at random places; a rectangular or half-sine
    pulse of t_d/T_1 from 0.1 to 2 at a random point."""
    rng = np.random.default_rng(seed)
    m = int(rng.integers(12, 17))
    w1 = BEAM.frequencies(1)[0]
    beam_mass = BEAM.rhoA * BEAM.L
    share = rng.uniform(0.01, 0.05) * beam_mass / m
    items = []
    for _ in range(m):
        x = BEAM.L * rng.uniform(0.05, 0.95)
        mass = share * rng.uniform(0.5, 1.5)
        zeta = rng.uniform(0.005, 0.03)
        if rng.uniform() < 0.5:
            w = w1 * math.exp(rng.uniform(math.log(0.5), math.log(6.0)))
        else:
            w = BEAM.frequencies(4)[int(rng.integers(0, 4))] * (1.0 + rng.uniform(-0.05, 0.05))
        items.append(be.Equipment(mass, mass * w * w, 2.0 * zeta * mass * w, x))
    t_d = rng.uniform(0.1, 2.0) * 2.0 * math.pi / w1
    x_p = BEAM.L * rng.uniform(0.1, 0.9)
    load = (be.ImpactLoad.rectangular if rng.uniform() < 0.5 else be.ImpactLoad.half_sine)(
        1.0, t_d, x_p
    )
    return be.System(BEAM, items, 20, rng.uniform(0.0, 0.02)), load


@pytest.mark.parametrize("seed", range(6))
def test_many_items_within_error_of_exact(seed):
    """From twelve items on, the refinement's shift is the block preconditioner (Part IV §2):
    its roots are exact all the same, so the estimate keeps the suite's error."""
    s, load = _many_items(seed)
    assert s.n_equipment >= 12
    ex = exact(s, load)
    for r, e in enumerate(estimate(s, load)):
        assert e.estimate == pytest.approx(ex[r], rel=ERR, abs=0.0), (seed, r)
        assert e.bound >= ex[r], (seed, r)


# Three systems of a wider random stress set (1 to 6 items, gamma up to 0.5, clusters of equal
# frequencies, items near nodes; 20 060 systems) on the floor beam (random_systems.FLOOR_BEAM):
# (n_modes, zeta_b, pulse, t_d [s], x_p [m], the item, items as (mass, stiffness, damping, x)).
# Each has a pole of an item's mode whose first-order residue at that item is far too small for
# the margin; with the margin alone it was left out, and the estimates were -8.0 %, -6.7 % and
# -5.6 % (Part IV §3: every pole of an item's mode is now refined before it is judged).
ITEM_MODE_CASES = [
    (
        20,
        0.04207503341524227,
        "half_sine",
        0.002191238212125779,
        4.530331169138717,
        1,
        [
            (0.58194177685634, 72663.92012664999, 4.789215679889528, 4.5247714839905235),
            (0.22971313895821735, 28683.036422426434, 5.922629556793132, 0.17275579274681513),
            (0.11125951044950362, 13918.40327628757, 1.8172595250443502, 0.9654136127123669),
            (1.3298083895076893, 168109.7284293463, 43.51121222093299, 1.5767292303876945),
            (22.96143180779173, 2882391.1526602693, 21.20126184943261, 1.4472895179197247),
            (0.18148701974031126, 23004.748554875787, 0.23007812390188576, 1.9621897415272906),
        ],
    ),
    (
        40,
        0.0,
        "rectangular",
        0.09996104908236027,
        5.763404183003985,
        0,
        [
            (8.272824470935483, 938809.0696193472, 20.271002610847074, 0.2207806951359545),
            (1.8303791667402138, 1704.046601903203, 0.14971347163091253, 1.416032703531784),
            (12.007803621998626, 1386502.1732797252, 128.51835328988733, 0.8023393636448655),
            (199.0190374291388, 22980083.336307205, 2219.969900907072, 2.4500285399939488),
            (2813.6203806063318, 319292684.2651082, 23276.068772698156, 0.22636613173047482),
            (1.2561203495395261, 1169.42306387062, 6.606263011430264, 1.9432803338484839),
        ],
    ),
    (
        40,
        0.04853351663722315,
        "half_sine",
        0.00997163424982919,
        1.944918198952423,
        1,
        [
            (15.175306425881741, 109777.7913051341, 9.251350875541705, 3.8815305120047436),
            (0.12149726207057515, 878.908188435728, 0.01161619926632997, 3.9351859850096407),
            (47.189594880531246, 36187541.52406158, 2983.1641433307313, 1.4773986884029877),
        ],
    ),
]


def _floor_case(case):
    n_modes, zeta_b, kind, td, xp, r, items = case
    fb = rsys.FLOOR_BEAM
    beam = be.Beam(fb["EI"], fb["rhoA"], fb["L"])
    s = be.System(beam, [be.Equipment(*i) for i in items], n_modes, zeta_b)
    return s, getattr(be.ImpactLoad, kind)(1.0, td, xp), r


@pytest.mark.parametrize("case", ITEM_MODE_CASES, ids=["six-equal", "near-node", "same-mode"])
def test_item_mode_poles_are_refined_before_they_are_judged(case):
    s, load, r = _floor_case(case)
    e = estimate(s, load)[r]
    ex = exact(s, load)[r]
    assert e.estimate == pytest.approx(ex, rel=ERR, abs=0.0)
    assert e.neglected <= 2 * TOLERANCE * e.estimate  # the premise of ERR
    assert e.bound >= ex


def test_twin_refines_item_mode_poles_too():
    """The twin applies the same rule: the near-node case (its dense scan takes 20 s on the
    six-item one)."""
    s, load, r = _floor_case(ITEM_MODE_CASES[1])
    e = estimate(s, load)[r]
    rs, rl = to_reference(s, load)
    er = rs.peak_estimate(rl, method="envelope")[r]
    assert er.n_poles == e.n_poles
    assert er.estimate == pytest.approx(
        e.estimate, rel=1e-6, abs=0.0
    )  # as test_core_and_twin_agree


# ------------------------------------------ structures by modal data, nearly repeated modes
MODAL_CASES = rsys.modal_systems(16, seed=20261224)


def _first_pass_misses(case) -> int:
    """The first-order poles whose nearest exact root is no nearer than half the distance to
    the next pole: the ones refine_poles' first pass cannot take."""
    fo = be.pole_model(case.system, case.load.x)
    pf = np.asarray(fo.poles)
    pe = np.asarray(be.pole_model(case.system, case.load.x, modes="exact").poles)
    misses = 0
    for j, p in enumerate(pf):
        others = np.abs(pf - p)
        others[j] = np.inf
        misses += np.min(np.abs(pe - p)) >= 0.5 * others.min()
    return misses


def test_modal_data_with_nearly_repeated_modes_is_refined_not_solved_densely():
    """Structures by modal data with modes in nearly repeated pairs, several items on the low
    ones (rsys.modal_systems): a pair's first-order poles can be off by more than their
    spacing. The refinement still finds their roots among the poles near them (Part IV §2,
    "Roots near a group"), and a cluster first order refuses is solved on its block ("Clusters
    first order refuses"): the default call never takes the exact model. Every item within ERR
    of exact, bound above."""
    premise = 0
    for case in MODAL_CASES:
        ex = rsys.exact_peaks(case)
        est = estimate(case.system, case.load)  # with the bound: every pole refined
        premise += _first_pass_misses(case) > 0
        for e, x in zip(est, ex, strict=True):
            assert e.modes == "perturbation" and e.fallback == "", case.description
            assert e.estimate == pytest.approx(x, rel=ERR, abs=0.0), case.description
            assert e.bound >= x, case.description
    assert premise >= 5  # the cases where the first pass alone would fall back


def test_modal_systems_are_seeded_and_checked():
    """The generator: the same systems for the same seed, in the core's classes and the twin's;
    a ValueError naming the parameter for a bad count or range."""
    a = rsys.modal_systems(2, seed=7)
    b = rsys.modal_systems(2, seed=7, impl=ref)
    for x, y in zip(a, b, strict=True):
        np.testing.assert_array_equal(
            x.system.structure.frequencies(), y.system.structure.frequencies()
        )
        assert [e.stiffness for e in x.system.equipment] == [
            e.stiffness for e in y.system.equipment
        ]
        assert x.description == y.description
        assert x.system.n_modes % 2 == 0 and 60 <= x.system.n_modes <= 120
    for kw, name in [
        ({"count": 0}, "count"),
        ({"n_modes": (10, 40)}, "n_modes"),
        ({"items": (3, 2)}, "items"),
    ]:
        with pytest.raises(ValueError, match=name):
            rsys.modal_systems(**{"count": 1, **kw})


def test_twin_refines_nearly_repeated_modes_too():
    """The twin's refinement follows the same two passes: on the smallest case whose first
    pass misses a pole it takes no exact fallback either, and agrees with the core (one case:
    the twin's dense scan takes about 9 s on it)."""
    done = 0
    for k, case in enumerate(MODAL_CASES):
        if case.system.n_modes > 74 or _first_pass_misses(case) == 0:
            continue
        rcase = rsys.modal_systems(k + 1, seed=20261224, impl=ref)[k]  # the same system
        ec = estimate(case.system, case.load)
        er = rcase.system.peak_estimate(rcase.load, method="envelope")
        for a, b in zip(ec, er, strict=True):
            assert b.fallback == "" and a.fallback == ""
            assert a.n_poles == b.n_poles
            assert a.estimate == pytest.approx(
                b.estimate, rel=1e-6, abs=0.0
            )  # as test_core_and_twin_agree
        done += 1
        break
    assert done == 1


def test_long_pulse_peak_during_the_pulse():
    """A slow load: the peak is the quasi-static response during the pulse."""
    T1 = 2 * math.pi / BEAM.frequencies(1)[0]
    load = be.ImpactLoad.half_sine(1.0, 3 * T1, 90.0)
    w = 8.0 * BEAM.frequencies(1)[0]
    s = be.System(BEAM, [be.Equipment(0.02, 0.02 * w * w, 2 * 0.02 * 0.02 * w, 60.0)], 20)
    e = estimate(s, load)[0]
    assert e.during_pulse
    assert e.estimate == pytest.approx(exact(s, load)[0], rel=ERR, abs=0.0)


def test_strong_coupling_refined_or_falls_back_to_exact_modes():
    # gamma = 0.8: the pair splits by ~90 %; the refinement makes its poles exact
    s = be.System(BEAM, [be.Equipment.tuned(BEAM, 1, 0.8, 60.0, 0.0, 0.01)], 10)
    e = estimate(s, PULSE)[0]
    assert e.modes == "perturbation" and e.refined and e.first_order_error > 0.0
    assert e.estimate == pytest.approx(exact(s, PULSE)[0], rel=ERR, abs=0.0)
    # gamma = 1.5: first order refuses the pair (modes(method="perturbation") raises); the
    # pole model solves it on its block of the exact operator and refines it (Part IV §2,
    # "Clusters first order refuses"), in the core and in the twin
    s = be.System(BEAM, [be.Equipment.tuned(BEAM, 1, 1.5, 60.0, 0.0, 0.01)], 10)
    with pytest.raises(ValueError, match="gamma"):
        s.modes(method="perturbation")
    e = estimate(s, PULSE)[0]
    assert e.modes == "perturbation" and e.fallback == "" and e.refined
    assert e.t_end == pytest.approx(s.default_t_end(PULSE), rel=1e-9, abs=0.0)  # every root counted
    assert e.estimate == pytest.approx(exact(s, PULSE)[0], rel=ERR, abs=0.0)
    rb = ref.Beam(1.728e10, 0.3729, 120.0)
    rs = ref.System(rb, [ref.Equipment.tuned(rb, 1, 1.5, 60.0, 0.0, 0.01)], 10)
    t = rs.peak_estimate(ref.ImpactLoad.rectangular(1.0, 0.05, 90.0), method="envelope")[0]
    assert t.modes == "perturbation" and t.fallback == ""
    assert t.estimate == pytest.approx(e.estimate, rel=1e-6, abs=0.0)
    # an item tuned above the modes kept: refused for a reason no block mends, the exact model
    s = be.System(BEAM, [be.Equipment.tuned(BEAM, 12, 0.01, 45.0, 0.0, 0.01)], 10)
    e = estimate(s, PULSE)[0]
    assert e.modes == "exact" and "n_modes" in e.fallback
    assert e.estimate == pytest.approx(exact(s, PULSE)[0], rel=ERR, abs=0.0)


OTHER_SUPPORTS = ("clamped-clamped", "clamped-pinned", "clamped-free")
SUPPORTED = rsys.realistic_systems(24, seed=20261225, supports=OTHER_SUPPORTS)


def test_other_supports_within_error_of_exact():
    # The estimate is written in Omega_i and phi_i(point) only (Part IV): on the other support
    # cases it keeps the error budget of ERR, and its bound is still a bound. The twin beside
    # the core on every fourth system (the same poles and maximum, as in test_core_and_twin_agree).
    assert {c.system.structure.supports for c in SUPPORTED} == set(OTHER_SUPPORTS)
    for k, case in enumerate(SUPPORTED):
        ex = rsys.exact_peaks(case)
        core = estimate(case.system, case.load)
        for e, x in zip(core, ex, strict=True):
            assert e.estimate == pytest.approx(x, rel=ERR, abs=0.0), (k, e.item, case.description)
            assert e.bound >= x, (k, e.item, case.description)
        if k % 4 == 0:
            rs, rl = to_reference(case.system, case.load)
            twin = rs.peak_estimate(rl, method="envelope")
            for e, t in zip(core, twin, strict=True):
                assert t.estimate == pytest.approx(e.estimate, rel=1e-6, abs=0.0), (k, e.item)


def test_other_supports_are_drawn_as_asked():
    one = rsys.realistic_systems(3, seed=5, supports="clamped-free")
    assert {c.system.structure.supports for c in one} == {"clamped-free"}
    assert "clamped-free" in one[0].description
    # the default draws what it always drew: the same systems as an explicit pinned-pinned
    a = rsys.realistic_systems(4, seed=5)
    b = rsys.realistic_systems(4, seed=5, supports="pinned-pinned")
    assert [c.description for c in a] == [c.description for c in b]
    with pytest.raises(ValueError, match="supports must be among"):
        rsys.realistic_systems(2, seed=5, supports="free-free")
    with pytest.raises(ValueError, match="supports must be among"):
        rsys.realistic_systems(2, seed=5, supports=())


@pytest.mark.parametrize("impl", [be, ref], ids=["core", "reference"])
@pytest.mark.parametrize("n_modes", [3, 4, 20])
def test_beam_damped_exactly_critically(impl, n_modes):
    # A mode damped exactly critically is a double pole, which has no residue: first order
    # refuses it, naming the parameter, and the estimate takes the exact model (the core's call
    # never returned before: the residue's NaN kept the selection's loop going).
    beam = impl.Beam(1.728e10, 0.3729, 120.0)
    item = impl.Equipment.tuned(beam, 1, 0.01, 30.0, 0.0, 0.02)
    s = impl.System(beam, [item], n_modes, 1.0)
    load = impl.ImpactLoad.rectangular(1.0, 0.05, 90.0)
    e = s.peak_estimate(load, method="envelope")[0]
    x = s.peak_response(load, method="exact", dt=rsys.reference_dt(s))[0]
    assert e.estimate == pytest.approx(x, rel=ERR, abs=0.0) and e.bound >= x
    if n_modes >= 4:  # mode 4 and above: no item mode near enough to split them
        assert e.modes == "exact" and "critical" in e.fallback
        with pytest.raises(ValueError, match="beam_damping_ratio must be other than exactly"):
            impl.pole_model(s, load.x, "perturbation", 3.0, False)


@pytest.mark.parametrize("impl", [be, ref], ids=["core", "reference"])
def test_load_amplitude_far_from_one(impl):
    # The problem is linear in the load; the core computes it for p / 2^k (exact) so that no
    # product of the search (u'², u u'') overflows or underflows: peaks of 1e-290 to 1e290.
    beam = impl.Beam(1.728e10, 0.3729, 120.0)
    s = impl.System(beam, [impl.Equipment.tuned(beam, 1, 0.01, 30.0, 0.0, 0.02)], 20)
    unit = s.peak_estimate(impl.ImpactLoad.rectangular(1.0, 0.05, 90.0), method="envelope")[0]
    for a in (1e-285, 1e-157, 3.7, 1e165, 1e295):
        e = s.peak_estimate(impl.ImpactLoad.rectangular(a, 0.05, 90.0), method="envelope")[0]
        # a few ulps: the amplitude's own rounding in p and in the division below
        assert e.estimate / a == pytest.approx(unit.estimate, rel=1e-13, abs=0.0), a
        assert e.bound / a == pytest.approx(unit.bound, rel=1e-13, abs=0.0), a
        # where |u| is flat at its maximum, its time is fixed only to ~sqrt(eps) relative
        assert e.time == pytest.approx(unit.time, rel=1e-7, abs=0.0), a


def _pair_gap2(beam, gamma, x, alpha, zeta, zb):
    """(s_a − s_b)² / Ω₁² of the two exact poles nearest Ω₁: smooth through the exceptional
    point, where the pair's square-root branch makes s_a − s_b itself singular."""
    s = be.System(beam, [be.Equipment.tuned(beam, 1, gamma, x, alpha, zeta)], 20, zb)
    p = np.asarray(be.pole_model(s, 90.0, modes="exact").poles)
    w1 = float(beam.frequencies(1)[0])
    a, b = p[np.argsort(np.abs(np.abs(p) - w1))[:2]]
    return (a - b) ** 2 / w1**2


def _exceptional_point(gamma, x, zb):
    """(detuning, damping ratio) at which an item tuned to mode 1 of the paper's beam and the
    mode form a double pole: Newton on (s_a − s_b)² = 0 (two real equations), from the
    2-DOF scaling of the point found for γ = 0.01 at L/4 (α ∝ γ φ², ζ ∝ (γ φ²)^½)."""
    f = gamma / 0.01 * math.sin(math.pi * x / 120.0) ** 2 / 0.5
    v = np.array([-0.00925 * f, 0.0997 * math.sqrt(f)])
    for _ in range(12):  # quadratic from this start; 12 steps reach the round-off floor
        g = _pair_gap2(BEAM, gamma, x, *v, zb)
        J = np.empty((2, 2))
        for k in range(2):
            h = np.zeros(2)
            h[k] = 1e-7 * abs(v[k])
            d = (_pair_gap2(BEAM, gamma, x, *(v + h), zb) - g) / h[k]
            J[:, k] = [d.real, d.imag]
        v = v + np.linalg.solve(J, [-g.real, -g.imag])
    assert abs(_pair_gap2(BEAM, gamma, x, *v, zb)) < 1e-11  # the pair within 3e-6 |s|
    return float(v[0]), float(v[1])


@functools.cache
def _exceptional_points():
    """Five (γ, x, ζ_b, detuning, damping ratio), γ and x drawn at random (seeded), found when
    first asked for (not at collection)."""
    rng = np.random.default_rng(20261225)
    return [
        (g, x, zb, *_exceptional_point(g, x, zb))
        for g, x, zb in zip(
            rng.uniform(0.003, 0.03, 5),
            rng.uniform(20.0, 55.0, 5),
            [0.0, 0.01, 0.0, 0.005, 0.0],
            strict=True,
        )
    ]


@pytest.mark.parametrize("impl", [be, ref], ids=["core", "reference"])
@pytest.mark.parametrize("case", range(5))
def test_nearly_double_pair_takes_the_exact_model(impl, case):
    # A damped tuned pair at its exceptional point (to the round-off of the search above) and
    # at a relative 1e-10 and 1e-9 of damping from it: the pair's residues grow as 1/|s_a − s_b|
    # and cancel, and the refined model's residues were off by up to ×36 600 there (the paper's
    # pair, `python bench/envelope_checks.py limits`). A summed pole within NEAR_DOUBLE of
    # another carrying more than CANCELLATION times the estimate takes the exact model, whose
    # eigen-solution keeps the digits; 1 % off the point the refined model stays.
    gamma, x, zb, alpha, zeta = _exceptional_points()[case]
    beam = impl.Beam(1.728e10, 0.3729, 120.0)
    load = impl.ImpactLoad.rectangular(1.0, 0.05, 90.0)
    for d in (0.0, 1e-10, 1e-9, 1e-2):
        item = impl.Equipment.tuned(beam, 1, gamma, x, alpha, zeta * (1.0 + d))
        s = impl.System(beam, [item], 20, zb)
        e = s.peak_estimate(load, method="envelope")[0]
        xr = s.peak_response(load, method="exact", dt=rsys.reference_dt(s))[0]
        assert e.estimate == pytest.approx(xr, rel=ERR, abs=0.0), d
        assert e.bound >= xr
        if d < 1e-2:
            assert e.modes == "exact" and "nearly double pair" in e.fallback, d
        else:
            assert e.modes == "perturbation" and e.fallback == ""


@pytest.mark.parametrize("impl", [be, ref], ids=["core", "reference"])
@pytest.mark.parametrize("case", range(4 + 6))
def test_items_all_but_uncoupled_take_the_exact_model(impl, case):
    # An item a few 1e-6 L from a support couples to the beam's modes through shapes ~1e-5 of
    # their peaks: a summed beam pole then lies within a few 1e-9 of its uncoupled pole, below
    # what the refinement resolves, and the refined residue at the item was off by its own size
    # (Part IV §5). Such a pole (within UNCOUPLED of it, carrying at least the tolerance) takes
    # the exact model. The four systems the search found (on the first three the refined model
    # was −28.2 %, +146.7 % and −4.4 % off; on the fourth, a cantilever, the rule need not
    # fire, and its exact reference keeps its digits since the polish of the modes, Part I §4),
    # and six drawn at random (on these the rule need not fire, and the refined model is within
    # the tolerance).
    found = 4
    c = (
        rsys.found_near_support_systems(impl)[case]
        if case < found
        else rsys.near_support_systems(6, seed=20261226, impl=impl)[case - found]
    )
    s, load = c.system, c.load
    est = s.peak_estimate(load, method="envelope")
    xr = s.peak_response(load, method="exact", dt=rsys.reference_dt(s))
    for e, x in zip(est, xr, strict=True):
        # abs=0: these peaks are 1e-18 to 1e-6, and pytest.approx's default 1e-12 absolute
        # tolerance would pass any estimate of the smaller ones
        assert e.estimate == pytest.approx(x, rel=ERR, abs=0.0) and e.bound >= x
    if case < 3:
        assert est[0].modes == "exact" and "all but uncoupled" in est[0].fallback


NEAR_CRITICAL = rsys.near_critical_systems(16, seed=20261224)
NEAR_CRITICAL_TWIN = rsys.near_critical_systems(16, seed=20261224, impl=ref)


def test_items_damped_near_critically():
    # A complex pole stands for a conjugate pair: it takes no real root and no pair another
    # pole took (docs/derivation.md Part IV §2, "A root of the pole's kind"), else the exact
    # model. Before the rule, systems 0, 1, 4 and 13 were 8 to 75 times their exact peaks,
    # and the twin disagreed with the core on 0, 1, 4 and 8. The twin beside the core on every
    # system: to 1e-6, as where one takes the exact model and the other refines, both have the
    # exact poles (to the refinement's 1e-10).
    for k, case in enumerate(NEAR_CRITICAL):
        ex = rsys.exact_peaks(case)
        core = estimate(case.system, case.load)
        for e, x in zip(core, ex, strict=True):
            assert e.estimate == pytest.approx(x, rel=ERR, abs=0.0), (k, e.item, e.fallback, case)
            assert e.bound >= x, (k, e.item)
        twin = NEAR_CRITICAL_TWIN[k]
        for e, t in zip(core, estimate(twin.system, twin.load), strict=True):
            assert t.estimate == pytest.approx(e.estimate, rel=1e-6, abs=0.0), (k, e.item)


def test_modes_exact_and_perturbation_agree():
    """The summed poles of the default are refined to the exact roots: the same estimate."""
    for case in CASES[:15]:
        a = estimate(case.system, case.load)
        b = estimate(case.system, case.load, modes="exact")
        for x, y in zip(a, b, strict=True):
            assert x.estimate == pytest.approx(y.estimate, rel=1e-7, abs=0.0), case.description
            assert y.first_order_error == 0.0 and y.modes == "exact"


def test_dominant_modes_of_a_tuned_pair():
    """A tuned pair beats: its two modes carry the peak, each about half of it."""
    s = be.System(BEAM, [be.Equipment.tuned(BEAM, 1, 0.01, 30.0, 0.0, 0.001)], 20)
    e = estimate(s, PULSE)[0]
    assert len(e.frequencies) >= 2
    w1 = BEAM.frequencies(1)[0]
    assert np.all(np.abs(e.frequencies[:2] / w1 - 1) < 0.1)  # both near Ω_1
    assert np.all(e.shares[:2] > 0.3)
    assert not e.during_pulse and e.time > PULSE.duration


# ---------------------------------------------------------------- the twin
@pytest.mark.parametrize("modes", ["perturbation", "exact"])
def test_core_and_twin_agree(modes):
    for case in CASES[:8]:
        rs, rl = to_reference(case.system, case.load)
        ec = estimate(case.system, case.load, modes=modes)
        er = rs.peak_estimate(rl, method="envelope", modes=modes)
        for a, b in zip(ec, er, strict=True):
            # the same poles (refined by Newton in the core, by the dense eigen-solution in the
            # twin: both exact to ~1e-12) and the same maximum (sparse scan + Newton against a
            # dense scan + golden section, both converged to ~1e-9)
            assert a.estimate == pytest.approx(b.estimate, rel=1e-6, abs=0.0), case.description
            assert a.n_poles == b.n_poles
            assert a.time == pytest.approx(b.time, rel=1e-5, abs=1e-9)
            # the bound sums every pole: exact ones (both ~1e-12) and first-order ones (the same
            # formulas in both, ~1e-15)
            assert a.bound == pytest.approx(b.bound, rel=1e-8, abs=0.0)


# ---------------------------------------------------------------- errors and edge cases
@pytest.mark.parametrize(
    "kw, name",
    [
        (dict(modes="foo"), "modes"),
        (dict(tolerance=0.0), "tolerance"),
        (dict(tolerance=1.0), "tolerance"),
        (dict(t_end=-1.0), "t_end"),
        (dict(tuning_threshold=0.0), "tuning_threshold"),
    ],
)
def test_bad_options_name_the_parameter(kw, name):
    s = be.System(BEAM, [be.Equipment.tuned(BEAM, 1, 0.01, 30.0)], 10)
    with pytest.raises(ValueError, match=name):
        estimate(s, PULSE, **kw)
    rs, rl = to_reference(s, PULSE)
    with pytest.raises(ValueError, match=name):
        rs.peak_estimate(rl, method="envelope", **kw)


def test_load_outside_the_beam():
    s = be.System(BEAM, [be.Equipment.tuned(BEAM, 1, 0.01, 30.0)], 10)
    with pytest.raises(ValueError, match="x_p"):
        estimate(s, be.ImpactLoad.rectangular(1.0, 0.05, 130.0))


def test_zero_load_gives_zero_not_nan():
    s = be.System(BEAM, [be.Equipment.tuned(BEAM, 1, 0.01, 30.0)], 10)
    e = estimate(s, be.ImpactLoad.rectangular(0.0, 0.05, 90.0))[0]
    assert e.estimate == 0.0 and e.bound == 0.0


def test_load_at_a_node_of_every_coupled_mode():
    """Item and load at midspan: only odd modes respond; the even ones are skipped."""
    s = be.System(BEAM, [be.Equipment.tuned(BEAM, 1, 0.01, 60.0, 0.0, 0.01)], 10)
    load = be.ImpactLoad.rectangular(1.0, 0.05, 60.0)
    assert estimate(s, load)[0].estimate == pytest.approx(exact(s, load)[0], rel=ERR, abs=0.0)


def test_explicit_window():
    s = be.System(BEAM, [be.Equipment.tuned(BEAM, 1, 0.01, 30.0, 0.0, 0.001)], 20)
    e = estimate(s, PULSE, t_end=0.1)[0]
    assert e.t_end == 0.1 and e.time <= 0.1
    assert e.estimate == pytest.approx(exact(s, PULSE, t_end=0.1)[0], rel=ERR, abs=0.0)


def test_where_the_paper_formula_is_refused_the_envelope_still_estimates():
    """A strongly coupled cluster (seed 3 has one) makes the perturbation analysis, and so §4,
    refuse the system; the envelope estimate takes the exact modes there and stays within ERR.
    The report counts such items outside both bands and leaves them out of min/median/max."""
    from beamequip.report import error_distribution

    rows = rsys.compare_estimates(60, seed=3)
    refused = [r for r in rows if r["formula"] == "refused"]
    assert refused
    for r in refused:
        assert math.isnan(r["spectrum"]) and math.isnan(r["spectrum_error"])
        assert abs(r["envelope_error"]) <= ERR and r["bound_ratio"] >= 1.0
    d = error_distribution([r["spectrum_error"] for r in rows])
    assert d["refused"] == len(refused) and math.isfinite(d["min"]) and math.isfinite(d["max"])
    assert d["outside_10"] >= len(refused)


def test_a_later_beat_can_exceed_the_default_window() -> None:
    """The limit docs/derivation.md Part I §5 states, on the system where an independent check
    found it: three items on an undamped 12 m beam, the slowest of them 1.4 mm from a support.
    Over the default window the envelope estimate is the exact peak's (to 1 %: the estimate's
    own accuracy); their phases line up again after it, and over six windows the third item
    peaks 4.8 % higher (the first 1.8 %). If the window rule ever takes this in, this test and
    that paragraph change together."""
    beam = be.Beam(512000000.0000002, 800.0, 12.0, supports="pinned-pinned")
    items = [
        be.Equipment(1920.0, 1426449846.4935653, 3309.854199367486, 3.0093989418032905),
        be.Equipment(318.3443014176228, 843052.1031916221, 32.7646658978354, 6.194716758332287),
        be.Equipment(1920.0, 104654458.77326235, 11200.139513349539, 11.998580583620912),
    ]
    load = be.ImpactLoad.triangular(1.0, 0.01137407511997915, 11.999966569055058)
    system = be.System(beam, items, 30, 0.0)
    window = system.default_t_end(load)
    est = system.peak_response(load, method="envelope")
    exact = system.peak_response(load, method="exact", dt=1.8223938371802277e-05)
    np.testing.assert_allclose(est, exact, rtol=0.01, atol=0.0)
    later = system.peak_response(load, method="envelope", t_end=6.0 * window)
    gain = later / est - 1.0
    assert gain[2] == pytest.approx(0.048, abs=0.002), gain
    assert gain[0] == pytest.approx(0.018, abs=0.002), gain
