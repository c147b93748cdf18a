"""The C++ core's ``modes(method="perturbation")`` against the NumPy reference, to round-off.

The core (cpp/src/perturbation.cpp) is a line-by-line port of
``beamequip.reference.perturbation``: the same clusters, the same decisions, the same
arithmetic up to the order of floating-point sums and the symmetric eigen-solver of the
cluster blocks (Eigen's SelfAdjointEigenSolver against LAPACK's). The tolerances:

* frequencies: a symmetric eigenvalue is perturbed by O(eps ||B||), and within a cluster
  ||B|| <= 2 lambda (all its states lie within |alpha| <= 0.343 of each other), so
  1e-11 relative leaves a margin of ~5000 over the worst seen (1.6e-15);
* shapes, compared in M^{1/2} space where every column has norm 1 + O(gamma): an eigenvector
  of a block is fixed to O(eps lambda / gap), where gap is the distance of lambda_j to the
  nearest other eigenvalue (a near-degenerate block, e.g. items tuned to each other, split
  only at second order); the first-order components outside the cluster inherit the same
  error. The bound used is 1e-12 + 50 eps lambda_j / gap_j; the worst seen over 1500 random
  systems was 0.13 of it (7e-13 absolute at gap/lambda = 8e-5);
* tuned pairs: Omega, gamma, zeta come from the same inputs by the same formulas
  (1e-12 relative); alpha = (omega - Omega_l)/Omega is a difference, so 1e-14 absolute;
* clusters, (item, mode) of the pairs and every error message: equal.
"""

from __future__ import annotations

import math
from collections import Counter

import numpy as np
import pytest

import beamequip.reference as ref

EI, RHOA, L = 1.728e10, 0.3729, 120.0  # the paper's beam (§5.2)
EPS = np.finfo(float).eps


# ----------------------------------------------------------------- helpers
def core_items(core, items):
    """The reference items as core items (identical inputs)."""
    return [core.Equipment(e.mass, e.stiffness, e.damping, e.x) for e in items]


def systems(core, items, n):
    """(reference System, core System) with the same items and n_modes."""
    rs = ref.System(ref.Beam(EI, RHOA, L), items, n)
    cs = core.System(core.Beam(EI, RHOA, L), core_items(core, items), n)
    return rs, cs


def assert_same(rs, rp, cp):
    """Reference and core perturbation results agree (module docstring's bounds)."""
    assert cp.method == rp.method == "perturbation"
    fr, fc = np.asarray(rp.frequencies), np.asarray(cp.frequencies)
    assert fc.shape == fr.shape
    np.testing.assert_allclose(fc, fr, rtol=1e-11, atol=0)
    np.testing.assert_allclose(np.asarray(cp.periods), rp.periods, rtol=1e-11, atol=0)
    Sc = np.asarray(cp.shapes)
    assert Sc.shape == rp.shapes.shape and np.all(np.isfinite(Sc))
    sq = np.sqrt(np.diag(rs.M))[:, None]
    Pr, Pc = sq * rp.shapes, sq * Sc  # M^{1/2} phi, columns of norm 1 + O(gamma)
    lam = fr**2
    for j in range(lam.size):
        others = np.delete(lam, j)
        gap = np.min(np.abs(others - lam[j])) if others.size else np.inf
        tol = 1e-12 + 50 * EPS * lam[j] / gap if gap > 0 else np.inf
        err = float(np.max(np.abs(Pc[:, j] - Pr[:, j])))
        assert err <= tol, (j, err, tol)  # same values, so also the same sign convention
    assert len(cp.tuned_pairs) == len(rp.tuned_pairs)
    for c, r in zip(cp.tuned_pairs, rp.tuned_pairs, strict=True):
        assert (c.item, c.mode) == (r.item, r.mode)
        assert c.Omega == pytest.approx(r.Omega, rel=1e-12, abs=0.0)
        assert c.alpha == pytest.approx(r.alpha, rel=1e-12, abs=1e-14)
        assert c.gamma == pytest.approx(r.gamma, rel=1e-12, abs=0.0)
        assert c.zeta == pytest.approx(r.zeta, rel=1e-12, abs=0.0)
    assert [(tuple(c.items), tuple(c.modes)) for c in cp.clusters] == [
        (c.items, c.modes) for c in rp.clusters
    ]


def compare(core, items, n, **kw):
    """Run both; equal results, or the same ValueError. Returns the reference result (or None)."""
    rs, cs = systems(core, items, n)
    try:
        rp = rs.modes(method="perturbation", **kw)
    except ValueError as exc:
        with pytest.raises(ValueError) as info:
            cs.modes(method="perturbation", **kw)
        assert str(info.value) == str(exc)
        return None
    cp = cs.modes(method="perturbation", **kw)
    assert_same(rs, rp, cp)
    return rp


def random_items(rng, n):
    """1..5 reference items of mixed kinds (returns items and kinds):

    * "tuned": Equipment.tuned to a mode <= 6, gamma in 1e-4..3e-2, alpha = 0 or within
      2.5 gamma^{1/2} (inside the default threshold 3);
    * "same_mode": tuned to the mode of an earlier tuned item (several items on one mode);
    * "each_other": plain Equipment at the frequency of an earlier item (items tuned to each
      other; with a tuned one it joins that cluster);
    * "detuned": plain Equipment with |alpha| >= 0.37 > ALPHA_MAX from every beam mode;
    * "plain": any frequency in 0.5 Omega_1 .. 0.9 Omega_n, any position (tuned or not, by
      the rules; sometimes tuned to a mode above n: the truncation error).
    """
    b = ref.Beam(EI, RHOA, L)
    W = b.frequencies(n)
    out, kinds, tuned_modes = [], [], []
    for _ in range(int(rng.integers(1, 6))):
        kind = str(rng.choice(["tuned", "tuned", "same_mode", "each_other", "detuned", "plain"]))
        if kind == "same_mode" and not tuned_modes:
            kind = "tuned"
        if kind == "each_other" and not out:
            kind = "detuned"
        xi = float(rng.uniform(0, 0.05))  # damping is not used by the modes
        if kind in ("tuned", "same_mode"):
            if kind == "tuned":
                mode = int(rng.integers(1, min(n, 6) + 1))
            else:
                mode = int(rng.choice(tuned_modes))
            while True:
                x = float(rng.uniform(0.03, 0.97)) * L
                if abs(math.sin(mode * math.pi * x / L)) > 0.2:
                    break
            gamma = 10 ** rng.uniform(-4, -1.5)
            alpha = 0.0 if rng.random() < 0.3 else float(rng.uniform(-2.5, 2.5)) * math.sqrt(gamma)
            e = ref.Equipment.tuned(b, mode, gamma, x, detuning=alpha, damping_ratio=xi)
            tuned_modes.append(mode)
        elif kind == "each_other":
            w = out[int(rng.integers(0, len(out)))].frequency
            mass = 10 ** rng.uniform(-4, -2) * RHOA * L / 2
            e = ref.Equipment(mass, mass * w * w, 2 * xi * mass * w, float(rng.uniform(0, 1)) * L)
        elif kind == "detuned":
            i = int(rng.integers(0, min(n, 3)))  # below mode 1, between 1-2, between 2-3
            lo = 0.3 * W[0] if i == 0 else 1.45 * W[i - 1]
            w = float(rng.uniform(lo, W[i] / 1.45))
            mass = 10 ** rng.uniform(-4, -2) * RHOA * L / 2
            e = ref.Equipment(mass, mass * w * w, 2 * xi * mass * w, float(rng.uniform(0, 1)) * L)
        else:
            w = float(rng.uniform(0.5 * W[0], 0.9 * W[-1]))
            mass = 10 ** rng.uniform(-4, -1.5) * RHOA * L / 2
            e = ref.Equipment(mass, mass * w * w, 0.0, float(rng.uniform(0, 1)) * L)
        out.append(e)
        kinds.append(kind)
    return out, kinds


# ----------------------------------------------------------------- random systems
def test_random_systems_agree(core):
    """240 random valid systems, m <= 5, n <= 30: frequencies, shapes, pairs, clusters."""
    rng = np.random.default_rng(20240611)
    seen: Counter = Counter()
    for _ in range(240):
        n = int(rng.integers(3, 31))
        items, kinds = random_items(rng, n)
        seen.update(kinds)
        rp = compare(core, items, n)
        if rp is None:
            seen["error"] += 1
            continue
        for c in rp.clusters:
            ni, nm = len(c.items), len(c.modes)
            seen[
                "pair"
                if (ni, nm) == (1, 1)
                else "items_on_one_mode"
                if nm == 1 and ni > 1
                else "items_only"
                if nm == 0
                else "item_with_modes"
                if ni == 1
                else "mixed"
            ] += 1
    # the generator reaches every case the port must reproduce
    for key in (
        "tuned",
        "same_mode",
        "each_other",
        "detuned",
        "plain",
        "pair",
        "items_on_one_mode",
        "items_only",
        "item_with_modes",
        "mixed",
    ):
        assert seen[key] > 0, (key, seen)


@pytest.mark.parametrize("tau", [1.0, 2.0, 5.0])
def test_random_systems_agree_other_thresholds(core, tau):
    rng = np.random.default_rng(int(tau * 1000))
    for _ in range(40):
        n = int(rng.integers(3, 31))
        items, _ = random_items(rng, n)
        compare(core, items, n, tuning_threshold=tau)


# ----------------------------------------------------------------- the cases of the reference tests
def test_paper_tuned_pairs(core):
    """Tables 1-2: one item exactly tuned to mode 1 or 3, at L/4 and L/2, gamma 1e-3..0.1."""
    b = ref.Beam(EI, RHOA, L)
    for mode in (1, 3):
        for x in (L / 4, L / 2):
            for g in (1e-3, 1e-2, 0.1):
                rp = compare(core, [ref.Equipment.tuned(b, mode, g, x)], 10)
                assert [(p.item, p.mode) for p in rp.tuned_pairs] == [(0, mode)]


def test_own_equipment_tuned_gives_the_same_system(core):
    """Equipment.tuned of the core and of the reference build the same item."""
    rb, cb = ref.Beam(EI, RHOA, L), core.Beam(EI, RHOA, L)
    for mode, g, x, a in (
        (1, 0.01, L / 4, 0.0),
        (3, 1e-3, 0.4 * L, 0.05),
        (2, 0.05, 0.3 * L, -0.1),
    ):
        r = ref.Equipment.tuned(rb, mode, g, x, detuning=a)
        c = core.Equipment.tuned(cb, mode, g, x, detuning=a)
        assert c.mass == pytest.approx(r.mass, rel=1e-15, abs=0.0)
        assert c.stiffness == pytest.approx(r.stiffness, rel=1e-15, abs=0.0)
        rs = ref.System(rb, [r], 8)
        cs = core.System(cb, [c], 8)
        assert_same(rs, rs.modes(method="perturbation"), cs.modes(method="perturbation"))


def test_clusters(core):
    """Two items on mode 1 (3x3 block), three items on one mode (second-order split),
    an item with two modes, items tuned to each other (same spot: exactly symmetric)."""
    b = ref.Beam(EI, RHOA, L)
    W1 = b.frequencies(1)[0]
    T = ref.Equipment.tuned
    cases = [
        (
            [T(b, 1, 1e-3, L / 4), T(b, 1, 2e-3, 0.4 * L), T(b, 3, 1e-3, L / 4)],
            10,
            [((0, 1), (1,)), ((2,), (3,))],
        ),
        (
            [T(b, 1, 1e-2, L / 4), T(b, 1, 2e-2, 0.4 * L), T(b, 1, 1.5e-2, 0.6 * L)],
            10,
            [((0, 1, 2), (1,))],
        ),
    ]
    for items, n, expect in cases:
        rp = compare(core, items, n)
        assert [(c.items, c.modes) for c in rp.clusters] == expect
    for g in (1e-3, 1e-2):
        m1 = g * RHOA * L / 2
        w = 2.2 * W1
        for x2, mm in ((0.55 * L, 1.3), (0.3 * L, 1.0)):
            items = [
                ref.Equipment(m1, m1 * w * w, 0, 0.3 * L),
                ref.Equipment(mm * m1, mm * m1 * w * w, 0, x2),
            ]
            rp = compare(core, items, 10)
            assert rp.tuned_pairs == [] and [(c.items, c.modes) for c in rp.clusters] == [
                ((0, 1), ())
            ]


def test_near_resonant_outside_state_is_merged(core):
    """The guard (rule (c)) merges an item sitting on the pair's upper mode."""
    b = ref.Beam(EI, RHOA, L)
    W1 = b.frequencies(1)[0]
    mB = 1e-5 * RHOA * L / 2
    wB = W1 * math.sqrt(1 + 0.1)
    items = [ref.Equipment.tuned(b, 1, 0.01, L / 4), ref.Equipment(mB, mB * wB**2, 0.0, L / 2)]
    rp = compare(core, items, 10)
    assert [(c.items, c.modes) for c in rp.clusters] == [((0, 1), (1,))]


def test_special_items(core):
    """No items; an item on a support (no coupling); an item at a node of the mode it
    matches (omega = Omega_2 at L/2: not coupled, first-order frequencies tie)."""
    b = ref.Beam(EI, RHOA, L)
    W1, W2 = b.frequencies(2)
    rp = compare(core, [], 6)
    assert rp.tuned_pairs == [] and rp.clusters == []
    rp = compare(
        core, [ref.Equipment(2.0, 2.0 * W1**2, 0.0, 0.0), ref.Equipment.tuned(b, 1, 0.01, L / 4)], 6
    )
    assert [(p.item, p.mode) for p in rp.tuned_pairs] == [(1, 1)]
    m = 0.01 * RHOA * L / 2
    rs, cs = systems(core, [ref.Equipment(m, m * W2**2, 0.0, L / 2)], 10)
    rp, cp = rs.modes(method="perturbation"), cs.modes(method="perturbation")
    assert rp.tuned_pairs == [] and cp.tuned_pairs == []
    # Omega_2 (beam) and omega (item) tie at first order; both order them by state index
    # only if the two values are equal to the last bit, so compare as sets of columns
    np.testing.assert_allclose(np.asarray(cp.frequencies), rp.frequencies, rtol=1e-14)
    Pr, Pc = rp.shapes, np.asarray(cp.shapes)
    for j in range(rs.n_dof):
        d = np.min(
            [
                np.max(np.abs(Pc[:, j] - Pr[:, k])) / np.max(np.abs(Pr[:, k]))
                for k in range(rs.n_dof)
            ]
        )
        assert d < 1e-12


def test_threshold_switch(core):
    """Just inside / outside |alpha| = tau gamma^{1/2}: the same label in both."""
    b = ref.Beam(EI, RHOA, L)
    g, tau = 1e-3, 3.0
    for f, npairs in ((0.99, 1), (1.01, 0)):
        item = ref.Equipment.tuned(b, 1, g, L / 4, detuning=f * tau * math.sqrt(g))
        rp = compare(core, [item], 10, tuning_threshold=tau)
        assert len(rp.tuned_pairs) == npairs


def test_exact_results_have_no_clusters(core):
    b = ref.Beam(EI, RHOA, L)
    rs, cs = systems(core, [ref.Equipment.tuned(b, 1, 0.01, L / 4)], 5)
    for r in (rs.modes(), cs.modes(), cs.modes(method="exact")):
        assert r.method == "exact" and r.clusters == [] and r.tuned_pairs == []


def test_result_types(core):
    b = core.Beam(EI, RHOA, L)
    items = [core.Equipment.tuned(b, 1, 1e-3, L / 4), core.Equipment.tuned(b, 1, 2e-3, 0.4 * L)]
    pt = core.System(b, items, 6).modes(method="perturbation")
    (c,) = pt.clusters
    assert isinstance(c, core.Cluster)
    assert c.items == (0, 1) and c.modes == (1,)
    assert repr(c) == "Cluster(items=(0, 1), modes=(1,))"
    assert repr(ref.Cluster((0, 1), (1,))).startswith("Cluster(items=(0, 1), modes=(1,)")
    assert all(isinstance(p, core.TunedPair) for p in pt.tuned_pairs)
    assert ref.TunedPair is not None and "Cluster" in ref.__all__ and "TunedPair" in ref.__all__
    assert "Cluster" in core.__all__


# ----------------------------------------------------------------- error paths
def _same_error(core, items, n, **kw):
    rs, cs = systems(core, items, n)
    with pytest.raises(ValueError) as r:
        rs.modes(method="perturbation", **kw)
    with pytest.raises(ValueError) as c:
        cs.modes(method="perturbation", **kw)
    assert str(c.value) == str(r.value)
    return str(c.value)


def test_error_tuned_above_n_modes(core):
    b = ref.Beam(EI, RHOA, L)
    msg = _same_error(core, [ref.Equipment.tuned(b, 12, 0.01, 0.3 * L)], 10)
    assert msg.startswith("n_modes must be >= 12") and msg.endswith("got 10")
    # two modes in reach, the second item is the one refused
    msg = _same_error(
        core,
        [ref.Equipment.tuned(b, 2, 0.01, 0.3 * L), ref.Equipment.tuned(b, 7, 0.05, 0.3 * L)],
        6,
    )
    assert "equipment[1]" in msg and msg.endswith("got 6")


def test_error_gamma_too_large(core):
    b = ref.Beam(EI, RHOA, L)
    for g, mode in ((1.5, 1), (1.2, 3)):
        msg = _same_error(core, [ref.Equipment.tuned(b, mode, g, L / 4)], 5)
        assert msg.startswith("gamma must be small for method='perturbation'")
    msg = _same_error(
        core, [ref.Equipment.tuned(b, 1, 0.8, L / 4), ref.Equipment.tuned(b, 1, 0.9, 0.4 * L)], 5
    )
    assert "equipment [0, 1] and beam modes [1]" in msg


def test_error_gamma_too_large_outside_the_block(core):
    """A light item tuned to mode 2 whose block turns negative through a heavy item (mass 1.2
    of the modal mass, at 1.6 Ω₂, so outside the block) on the same mode: the error names the
    heavy item and its gamma, not the light item's 0.0015."""
    b = ref.Beam(EI, RHOA, L)
    W2 = b.frequencies(2)[1]
    heavy = 1.2 * RHOA * L / 2
    items = [
        ref.Equipment.tuned(b, 2, 0.0015, L / 4, 0.0, 0.01),
        ref.Equipment(heavy, heavy * (1.6 * W2) ** 2, 0.0, 0.2 * L),
    ]
    msg = _same_error(core, items, 5)
    assert "block of equipment [0] and beam modes [2]" in msg
    assert "through equipment [1] on the same modes" in msg
    # gamma of the heavy item on mode 2: its mass ratio times phi_2(0.2 L)^2 (Eq. 1.8 scaling)
    gamma = heavy / (RHOA * L / 2) * math.sin(2 * math.pi * 0.2) ** 2
    assert msg.endswith("got " + f"{gamma:.6g}")
    rs, cs = systems(core, items, 5)
    for s in (rs, cs):
        with pytest.raises(ValueError) as err:
            s.modes(method="perturbation")
        assert err.value.item == 1


@pytest.mark.parametrize("bad", [0.0, -1.0, float("nan"), float("inf"), -float("inf")])
def test_error_bad_tuning_threshold(core, bad):
    b = ref.Beam(EI, RHOA, L)
    msg = _same_error(core, [ref.Equipment.tuned(b, 1, 0.01, L / 4)], 5, tuning_threshold=bad)
    assert msg.startswith("tuning_threshold must be positive and finite, got ")


def test_error_bad_method(core):
    b = ref.Beam(EI, RHOA, L)
    rs, cs = systems(core, [ref.Equipment.tuned(b, 1, 0.01, L / 4)], 5)
    with pytest.raises(ValueError) as r:
        rs.modes(method="foo")
    with pytest.raises(ValueError) as c:
        cs.modes(method="foo")
    assert (
        str(c.value) == str(r.value) == "method must be one of 'exact', 'perturbation', got 'foo'"
    )


@pytest.mark.parametrize("impl", ["core", "reference"])
def test_degenerate_block_does_not_depend_on_the_item_order(impl):
    """Three items tuned to mode 4, two of them identical: the first-order block has an exactly
    degenerate pair whose eigen-solver basis depends on the item order. The second-order
    grouping must not (it once did: 743.68 or 727.43 rad/s by the order, a 2 % difference)."""
    import beamequip as be

    mod = be if impl == "core" else ref
    L, rhoA, w1 = 50.0, 1.0, 50.0
    beam = mod.Beam((w1 * (L / math.pi) ** 2) ** 2 * rhoA, rhoA, L)
    items = [
        mod.Equipment.tuned(beam, 4, 0.01, x, 0.0, 0.0) for x in (L / 8, 0.5625 * L, 0.5625 * L)
    ]
    freqs = [
        mod.System(beam, [items[i] for i in perm], 4).modes(method="perturbation").frequencies
        for perm in ([0, 1, 2], [1, 0, 2], [2, 1, 0], [1, 2, 0])
    ]
    for f in freqs[1:]:
        np.testing.assert_allclose(f, freqs[0], rtol=1e-12)
    # the two identical items' antisymmetric motion leaves the beam at rest: exactly their
    # fixed-base frequency, in the exact solution and in every order of the perturbation's
    exact = mod.System(beam, items, 4).modes().frequencies
    w = items[1].frequency
    assert np.min(np.abs(exact - w)) <= 1e-9 * w and np.min(np.abs(freqs[0] - w)) <= 1e-9 * w
