"""Perturbation modal properties (§2.1, §3.1, clusters) against the exact eigen-solution.

The orders asserted come from ``docs/derivation.md (Part II)``:

* eigenvalues are first order: the neglected terms (the second-order beam block V
  of Eq. 1.9 and the couplings W to states outside a cluster, at second order)
  are O(γ), so every relative frequency error is O(γ) — slope 1 on log-log (a
  method that missed the tuned splitting, O(γ^1/2), would show slope 1/2);
* for an exactly tuned item the leading error is (γ + a)/4 relative, with
  a = Σ_{i≠l} γ_i Ω_l²/(Ω_l² − Ω_i²) (the item's level shift through the other modes);
* detuned modes: the first-order shape is right up to O(γ), so e^T M e = O(γ²)
  (slope 2) and Φ^T M Φ = I + O(γ) (slope 1);
* tuned pairs: the in-pair composition is off by O(γ^1/2), e^T M e = O(γ).

``impl`` (tests/python/conftest.py) runs a test on the NumPy reference and on the
C++ core.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

EI, RHOA, L = 1.728e10, 0.3729, 120.0  # the paper's beam (§5.2)


# ----------------------------------------------------------------- helpers
def beam(impl):
    return impl.Beam(EI, RHOA, L)


def both(system):
    """(exact, perturbation) ModalResults."""
    return system.modes(), system.modes(method="perturbation")


def rel_freq_errors(ex, pt):
    return np.abs(np.asarray(pt.frequencies) - ex.frequencies) / ex.frequencies


def shape_err(e, a, M):
    """e^T M e of §5.1 with both shapes mass-normalized and signs aligned."""
    e = e / math.sqrt(e @ M @ e)
    a = a / math.sqrt(a @ M @ a)
    if a @ M @ e < 0:
        a = -a
    d = e - a
    return float(d @ M @ d)


def shape_errors(system, ex, pt):
    M = np.asarray(system.M)
    S, P = np.asarray(ex.shapes), np.asarray(pt.shapes)
    return np.array([shape_err(S[:, j], P[:, j], M) for j in range(system.n_dof)])


def slope(x, y):
    return float(np.polyfit(np.log(x), np.log(y), 1)[0])


def level_shift(b, mode, x, n):
    """a/γ of the module docstring: Σ_{i≠l} (γ_i/γ_l) Ω_l²/(Ω_l² − Ω_i²)."""
    W = b.frequencies(n)
    s_l = math.sin(mode * math.pi * x / L) ** 2
    return sum(
        math.sin(i * math.pi * x / L) ** 2
        / s_l
        * W[mode - 1] ** 2
        / (W[mode - 1] ** 2 - W[i - 1] ** 2)
        for i in range(1, n + 1)
        if i != mode
    )


def detuned_items(impl, b, scale):
    """Three items far from every beam mode: below mode 1 and between modes 1-2, 2-3
    (|α| >= 0.4 > ALPHA_MAX = 0.343 from every mode: never tuned, whatever γ)."""
    W1 = b.frequencies(1)[0]
    m0 = scale * RHOA * L / 2  # gamma_ri = scale * 2 sin^2(...) <= 2 scale
    out = []
    for f, x, mm in ((2.0, 0.31 * L, 1.0), (6.0, 0.58 * L, 0.7), (0.5, 0.83 * L, 1.3)):
        m = mm * m0
        out.append(impl.Equipment(m, m * (f * W1) ** 2, 0.0, x))
    return out


# ----------------------------------------------------------------- result form
def test_result_form_and_sign_convention(impl):
    b = beam(impl)
    items = [impl.Equipment.tuned(b, 1, 0.01, L / 4), impl.Equipment.tuned(b, 3, 0.01, 0.4 * L)]
    s = impl.System(b, items, 8)
    pt = s.modes(method="perturbation")
    f = np.asarray(pt.frequencies)
    S = np.asarray(pt.shapes)
    assert pt.method == "perturbation"
    assert f.shape == (10,) and S.shape == (10, 10)
    assert np.all(np.isfinite(f)) and np.all(np.isfinite(S))
    assert np.all(np.diff(f) >= 0)
    np.testing.assert_allclose(pt.periods, 2 * np.pi / f)
    V = np.sqrt(np.diag(s.M))[:, None] * S  # M^{1/2} phi
    for j in range(10):
        # api.md: the first entry within 1e-12 of the largest |M^{1/2} phi| (an exactly tuned
        # pair has two entries 2^{-1/2} that tie to round-off)
        a = np.abs(V[:, j])
        k = int(np.argmax(a >= a.max() * (1.0 - 1e-12)))
        assert V[k, j] > 0
    assert [(p.item, p.mode) for p in pt.tuned_pairs] == [(0, 1), (1, 3)]


def test_tuned_pair_parameters_signed_zeta(impl):
    """Ω, α, γ and ζ of Eq. 3.1.9; ζ carries the sign of φ_l(x_k)."""
    b = beam(impl)
    for x, sign in ((L / 4, 1.0), (L / 2, -1.0)):  # sin(3π/4) > 0, sin(3π/2) < 0
        for alpha in (0.0, 0.05):
            item = impl.Equipment.tuned(b, 3, 0.01, x, detuning=alpha)
            s = impl.System(b, [item], 10)
            pt = s.modes(method="perturbation")
            (p,) = pt.tuned_pairs
            W3 = b.frequencies(3)[2]
            assert (p.item, p.mode) == (0, 3)
            assert p.Omega == pytest.approx((item.frequency + W3) / 2, rel=1e-12, abs=0.0)
            assert p.alpha == pytest.approx(alpha, abs=1e-12)
            assert p.gamma == pytest.approx(0.01, rel=1e-12, abs=0.0)
            zeta = sign * (math.sqrt(alpha**2 + 0.01) - alpha) / 0.1
            assert p.zeta == pytest.approx(zeta, rel=1e-9, abs=0.0)
            # the pair's modes: (1, -zeta) upper, (zeta, 1) lower in (sqrt(m) u, U_3).
            # The block is solved exactly; its ratio is zeta at alpha/(1 + alpha/2)
            # instead of alpha: equal at alpha = 0, 1.1% apart at alpha = 0.05.
            f = np.asarray(pt.frequencies)
            S = np.asarray(pt.shapes)
            j_lo, j_hi = np.argsort(np.abs(f - p.Omega))[:2]
            if f[j_lo] > f[j_hi]:
                j_lo, j_hi = j_hi, j_lo
            sm = math.sqrt(item.mass)
            up = S[1 + 2, j_hi] / (sm * S[0, j_hi])
            lo = S[1 + 2, j_lo] / (sm * S[0, j_lo])
            tol = 1e-12 if alpha == 0 else 0.015
            assert up == pytest.approx(-p.zeta, rel=tol, abs=0.0)
            assert lo == pytest.approx(1 / p.zeta, rel=tol, abs=0.0)


def test_block_eigenvalues_are_the_exact_2x2_block(impl):
    """The pair's frequencies are the exact eigenvalues of its first-order block
    [[ω², -ωΩg], [-ωΩg, Ω_l²]] (Ω = (ω + Ω_l)/2; Eqs. 3.1.3-3.1.4 to first order)."""
    b = beam(impl)
    item = impl.Equipment.tuned(b, 1, 0.01, L / 4, detuning=-0.08)
    s = impl.System(b, [item], 10)
    pt = s.modes(method="perturbation")
    w, W1, g2 = item.frequency, b.frequencies(1)[0], 0.01
    d = (w**2 - W1**2) / 2
    Om = (w + W1) / 2
    rad = math.sqrt(d * d + (w * Om) ** 2 * g2)
    mean = (w**2 + W1**2) / 2
    np.testing.assert_allclose(
        np.asarray(pt.frequencies)[:2], np.sqrt([mean - rad, mean + rad]), rtol=1e-12
    )


# ----------------------------------------------------------------- orders
def test_tuned_frequency_error_is_first_order(impl):
    """Exactly tuned item: error ~ (1 + a/γ) γ/4, slope 1 over γ = 1e-4 .. 1e-2."""
    b = beam(impl)
    n = 10
    gammas = np.logspace(-4, -2, 7)
    for mode, x in ((1, L / 4), (1, L / 2), (3, L / 2)):
        err, pair = [], []
        for g in gammas:
            s = impl.System(b, [impl.Equipment.tuned(b, mode, g, x)], n)
            ex, pt = both(s)
            fe = rel_freq_errors(ex, pt)
            err.append(fe.max())
            near = np.argsort(np.abs(ex.frequencies - b.frequencies(mode)[mode - 1]))[:2]
            pair.append(fe[near].max())
        k = slope(gammas, err)
        # first order: slope 1 (the O(γ^3/2) next term bends it by < 0.05 here)
        assert 0.93 < k < 1.07, (mode, x, k)
        c = (1.0 + level_shift(b, mode, x, n)) / 4.0
        # the tuned pair's leading coefficient, within the O(γ^1/2) = 1% next term
        assert pair[0] / gammas[0] == pytest.approx(c, rel=0.05, abs=0.0), (mode, x)


def test_detuned_orders(impl):
    """Several detuned items: frequencies O(γ), Φ^T M Φ = I + O(γ), e^T M e = O(γ²)."""
    b = beam(impl)
    scales = np.logspace(-4, -2, 5)
    fe, orth, se = [], [], []
    for sc in scales:
        s = impl.System(b, detuned_items(impl, b, sc), 8)
        ex, pt = both(s)
        assert pt.tuned_pairs == []
        S = np.asarray(pt.shapes)
        G = S.T @ np.asarray(s.M) @ S
        orth.append(np.abs(G - np.eye(s.n_dof)).max())
        fe.append(rel_freq_errors(ex, pt).max())
        se.append(shape_errors(s, ex, pt).max())
    assert 0.95 < slope(scales, fe) < 1.05
    assert 0.95 < slope(scales, orth) < 1.05
    # the first-order shapes are right to first order: only O(γ) is left, squared
    assert 1.9 < slope(scales, se) < 2.1
    assert max(orth) < 0.1  # and small in absolute terms at γ ~ 1e-2


def test_first_order_components_match_exact(impl):
    """Every first-order component (Eqs. 2.1.3-2.1.5, 3.1.7 corrected) matches exact.

    One item tuned to mode 1, one detuned item: in M^{1/2}-space the components of
    size >~ γ^1/2 agree to O(γ^1/2) relative. A sign error in any of them (the OCR
    prints several) would make that relative error 2.
    """
    b = beam(impl)
    W1 = b.frequencies(1)[0]
    for g in (1e-4, 1e-3):
        it0 = impl.Equipment.tuned(b, 1, g, L / 4)
        m1 = it0.mass
        it1 = impl.Equipment(m1, m1 * (2.5 * W1) ** 2, 0.0, 0.4 * L)
        s = impl.System(b, [it0, it1], 10)
        ex, pt = both(s)
        sq = np.sqrt(np.diag(s.M))
        worst = 0.0
        for j in range(s.n_dof):
            e = sq * np.asarray(ex.shapes)[:, j]
            a = sq * np.asarray(pt.shapes)[:, j]
            a = a / np.linalg.norm(a)
            if a @ e < 0:
                a = -a
            big = np.abs(e) > 0.3 * math.sqrt(g)
            worst = max(worst, float(np.max(np.abs(a[big] - e[big]) / np.abs(e[big]))))
        assert worst < 12 * math.sqrt(g), (g, worst)  # 1.1% measured at γ = 1e-3


# ----------------------------------------------------------------- the paper's claim
@pytest.mark.parametrize("x", [L / 4, L / 2])
def test_paper_claim_tuned_to_mode_1(impl, x):
    """§5.1: tuned to mode 1, γ <= 0.1: frequency errors <= about 3%, shape error
    concentrated in the tuned pair."""
    b = beam(impl)
    for g in (0.001, 0.01, 0.1):
        s = impl.System(b, [impl.Equipment.tuned(b, 1, g, x)], 10)
        ex, pt = both(s)
        fe = rel_freq_errors(ex, pt)
        # (1 + a/γ)γ/4 = 2.1% (L/4), 2.5% (L/2) at γ = 0.1, plus O(γ^3/2): 2.9%, 3.2%
        assert fe.max() <= 0.035
        se = shape_errors(s, ex, pt)
        tuned, rest = se[:2], se[2:]
        assert tuned.min() > 10 * rest.max()
        # and the tuned pair's shape error itself is O(γ): ~0.08 γ measured
        assert tuned.max() < 0.2 * g


# ----------------------------------------------------------------- clusters
def test_two_items_on_one_mode(impl):
    """Degenerate cluster {item 0, item 1, mode 1}: 3x3 block, first order."""
    b = beam(impl)
    gammas = np.array([1e-4, 1e-3, 1e-2])
    fe, se = [], []
    for g in gammas:
        items = [impl.Equipment.tuned(b, 1, g, L / 4), impl.Equipment.tuned(b, 1, 2 * g, 0.4 * L)]
        s = impl.System(b, items, 10)
        ex, pt = both(s)
        assert sorted((p.item, p.mode) for p in pt.tuned_pairs) == [(0, 1), (1, 1)]
        W1 = b.frequencies(1)[0]
        # block eigenvalues at exact tuning: Ω², Ω²(1 ± (γ_0 + γ_1)^1/2)
        lam = W1**2 * np.array([1 - math.sqrt(3 * g), 1.0, 1 + math.sqrt(3 * g)])
        np.testing.assert_allclose(np.asarray(pt.frequencies)[:3], np.sqrt(lam), rtol=1e-12)
        fe.append(rel_freq_errors(ex, pt).max())
        se.append(shape_errors(s, ex, pt).max())
    assert 0.93 < slope(gammas, fe) < 1.07
    assert 0.93 < slope(gammas, se) < 1.07
    assert max(se) < 0.5 * 3 * gammas.max()


def test_three_items_on_one_mode_second_order_split(impl):
    """First order leaves a 2-dim degenerate subspace (two antiresonant combinations);
    the second-order operator fixes the basis. Without it the shape error is O(1)
    (0.66 measured), with it O(γ)."""
    b = beam(impl)
    gammas = np.array([1e-4, 1e-3, 1e-2])
    se = []
    for g in gammas:
        items = [
            impl.Equipment.tuned(b, 1, g, L / 4),
            impl.Equipment.tuned(b, 1, 2 * g, 0.4 * L),
            impl.Equipment.tuned(b, 1, 1.5 * g, 0.6 * L),
        ]
        s = impl.System(b, items, 10)
        ex, pt = both(s)
        assert rel_freq_errors(ex, pt).max() < 2 * 4.5 * g
        se.append(shape_errors(s, ex, pt).max())
    assert max(se) < 0.1 * 4.5 * gammas.max()
    assert 0.9 < slope(gammas, se) < 1.1


def test_items_tuned_to_each_other(impl):
    """Two items at the same frequency, far from every beam mode: their coupling is
    second order, and so is what decides their modes (0.35 shape error without)."""
    b = beam(impl)
    W1 = b.frequencies(1)[0]
    for g in (1e-3, 1e-2):
        m1 = g * RHOA * L / 2
        w = 2.2 * W1
        for x2, mm in ((0.55 * L, 1.3), (0.3 * L, 1.0)):  # different spots; same spot
            items = [
                impl.Equipment(m1, m1 * w * w, 0, 0.3 * L),
                impl.Equipment(mm * m1, mm * m1 * w * w, 0, x2),
            ]
            s = impl.System(b, items, 10)
            ex, pt = both(s)
            assert pt.tuned_pairs == []
            assert rel_freq_errors(ex, pt).max() < 2 * g
            assert shape_errors(s, ex, pt).max() < 0.01 * g


def test_clusters_are_reported(reference):
    b = reference.Beam(EI, RHOA, L)
    items = [
        reference.Equipment.tuned(b, 1, 1e-3, L / 4),
        reference.Equipment.tuned(b, 1, 2e-3, 0.4 * L),
        reference.Equipment.tuned(b, 3, 1e-3, L / 4),
    ]
    pt = reference.System(b, items, 10).modes(method="perturbation")
    assert [(c.items, c.modes) for c in pt.clusters] == [((0, 1), (1,)), ((2,), (3,))]


def test_near_resonant_outside_state_is_merged(reference):
    """Item B is not tuned to mode 1 (|α| > 3 γ_B^1/2), but sits on the upper mode of
    the tuned pair (A, mode 1): the guard merges it, and the result stays first order."""
    b = reference.Beam(EI, RHOA, L)
    W1 = b.frequencies(1)[0]
    A = reference.Equipment.tuned(b, 1, 0.01, L / 4)
    mB = 1e-5 * RHOA * L / 2
    wB = W1 * math.sqrt(1 + 0.1)  # the pair's upper eigenvalue Ω²(1 + γ^1/2)
    B = reference.Equipment(mB, mB * wB**2, 0.0, L / 2)
    s = reference.System(b, [A, B], 10)
    ex, pt = both(s)
    assert [(p.item, p.mode) for p in pt.tuned_pairs] == [(0, 1)]
    assert [(c.items, c.modes) for c in pt.clusters] == [((0, 1), (1,))]
    assert np.all(np.isfinite(pt.shapes))
    assert rel_freq_errors(ex, pt).max() < 0.01
    assert shape_errors(s, ex, pt).max() < 0.05


# ----------------------------------------------------------------- threshold
def test_tuning_threshold_switch(impl):
    """Just inside / outside |α| = τ γ^1/2 the item is / is not a tuned pair, and both
    sides stay within the switch's predicted error γ^1/2/(4τ) (+ the O(γ) floor)."""
    b = beam(impl)
    g, tau = 1e-3, 3.0
    a0 = tau * math.sqrt(g)
    for alpha, npairs in ((0.99 * a0, 1), (1.01 * a0, 0)):
        s = impl.System(b, [impl.Equipment.tuned(b, 1, g, L / 4, detuning=alpha)], 10)
        ex = s.modes()
        pt = s.modes(method="perturbation", tuning_threshold=tau)
        assert len(pt.tuned_pairs) == npairs
        assert rel_freq_errors(ex, pt).max() < math.sqrt(g) / (4 * tau) + 0.5 * g
    s = impl.System(b, [impl.Equipment.tuned(b, 1, g, L / 4, detuning=0.99 * a0)], 10)
    assert s.modes(method="perturbation", tuning_threshold=0.9 * tau).tuned_pairs == []


@pytest.mark.parametrize("bad", [0.0, -1.0, float("nan"), float("inf")])
def test_bad_tuning_threshold(impl, bad):
    b = beam(impl)
    s = impl.System(b, [impl.Equipment.tuned(b, 1, 0.01, L / 4)], 5)
    with pytest.raises(ValueError, match="tuning_threshold"):
        s.modes(method="perturbation", tuning_threshold=bad)


# ----------------------------------------------------------------- bad input
def test_tuned_mode_beyond_n_modes(impl):
    b = beam(impl)
    item = impl.Equipment.tuned(b, 12, 0.01, 0.3 * L)
    s = impl.System(b, [item], 10)
    s.modes()  # the exact solution of the truncated model exists...
    with pytest.raises(ValueError, match=r"n_modes must be >= 12.*got 10"):
        s.modes(method="perturbation")  # ...but misses the tuning: refused
    pt = impl.System(b, [item], 12).modes(method="perturbation")
    assert [(p.item, p.mode) for p in pt.tuned_pairs][-1] == (0, 12)


def test_tuned_at_a_node_is_refused(impl):
    b = beam(impl)
    with pytest.raises(ValueError, match="node"):
        impl.Equipment.tuned(b, 2, 0.01, L / 2)


def test_item_at_node_of_the_mode_it_matches(impl):
    """An item with ω = Ω_2 at L/2 (a node of mode 2) is not coupled to mode 2 at any
    order: no tuned pair, no NaN, and the modes agree with exact (matched by overlap,
    since both have the first-order frequency Ω_2)."""
    b = beam(impl)
    W2 = b.frequencies(2)[1]
    m = 0.01 * RHOA * L / 2
    s = impl.System(b, [impl.Equipment(m, m * W2**2, 0.0, L / 2)], 10)
    ex, pt = both(s)
    assert pt.tuned_pairs == []
    S, P, M = np.asarray(ex.shapes), np.asarray(pt.shapes), np.asarray(s.M)
    assert np.all(np.isfinite(P))
    for j in range(s.n_dof):
        errs = [shape_err(S[:, j], P[:, k], M) for k in range(s.n_dof)]
        k = int(np.argmin(errs))
        assert errs[k] < 1e-3
        assert abs(pt.frequencies[k] / ex.frequencies[j] - 1) < 0.01  # O(γ)


def test_item_without_coupling(impl):
    """An item on a support (x = 0) couples to nothing: its mode is exactly e_r/sqrt(m)."""
    b = beam(impl)
    W1 = b.frequencies(1)[0]
    m = 2.0
    items = [impl.Equipment(m, m * W1**2, 0.0, 0.0), impl.Equipment.tuned(b, 1, 0.01, L / 4)]
    s = impl.System(b, items, 6)
    pt = s.modes(method="perturbation")
    assert [(p.item, p.mode) for p in pt.tuned_pairs] == [(1, 1)]
    P = np.asarray(pt.shapes)
    assert np.all(np.isfinite(P))
    j = int(np.argmax(np.abs(P[0])))
    expect = np.zeros(s.n_dof)
    expect[0] = 1 / math.sqrt(m)
    np.testing.assert_allclose(P[:, j], expect, atol=1e-15)
    assert pt.frequencies[j] == pytest.approx(W1, rel=1e-14, abs=0.0)


def test_zero_coupling_pair_parameters_refused(reference):
    from beamequip.reference.perturbation import tuned_pair

    with pytest.raises(ValueError, match=r"g must be nonzero.*got 0"):
        tuned_pair(0, 2, 100.0, 100.0, 0.0)


def test_coupling_too_large(impl):
    """γ > 1: the first-order block is not positive definite: a clear error, no NaN."""
    b = beam(impl)
    s = impl.System(b, [impl.Equipment.tuned(b, 1, 1.5, L / 4)], 5)
    with pytest.raises(ValueError, match=r"gamma must be small.*got 1\.5"):
        s.modes(method="perturbation")


# ----------------------------------------------------------------- tables, Fig. 2
def test_tables(reference):
    from beamequip import _tables as T

    t1, t2 = T.table1(impl=reference), T.table2(impl=reference)
    assert len(t1) == len(t2) == 2 * 3 * 5
    for rows, mode in ((t1, 1), (t2, 3)):
        for r in rows:
            assert r["exact_frequency"] > 0 and math.isfinite(r["shape_error"])
        tuned = [r["mode"] for r in rows if r["tuned"]]
        assert set(tuned) == ({1, 2} if mode == 1 else {3, 4})
    assert max(abs(r["relative_error"]) for r in t1) < 0.035
    # at α = 0 our block equals Eqs. 3.1.3-3.1.4 (away from the second-order split)
    for r in t1:
        assert r["perturbation_frequency"] == pytest.approx(
            r["paper_frequency"], rel=1e-12, abs=0.0
        )
    # the shape error is O(γ) in the tuned pair (not γ-independent as §5.1 says
    # of the paper's unnormalized vectors, whose error is ~2(1 - 2^-1/2)^2 = 0.17)
    for x in (L / 4, L / 2):
        e = [r["shape_error"] for r in t1 if r["tuned"] and r["position"] == x and r["mode"] == 1]
        assert e[1] / e[0] == pytest.approx(10, rel=0.1, abs=0.0) and e[2] / e[1] == pytest.approx(
            10, rel=0.1, abs=0.0
        )
        p = [r["paper_shape_error"] for r in t1 if r["tuned"] and r["position"] == x]
        assert all(0.16 < v < 0.25 for v in p)


def test_table_truncation(reference):
    """n_modes = 10 for Table 1: the exact frequencies move < 1e-5 going to n = 40."""
    b = reference.Beam(EI, RHOA, L)
    for x in (L / 4, L / 2):
        it = reference.Equipment.tuned(b, 1, 0.1, x)
        f10 = reference.System(b, [it], 10).modes().frequencies[:5]
        f40 = reference.System(b, [it], 40).modes().frequencies[:5]
        assert np.abs(f10 / f40 - 1).max() < 1e-5


def _damped_pair_roots(alpha, xi, gamma):
    """Exact roots (Im > 0) of the damped 2-DOF tuned system, Ω = 1."""
    wk, wl, g = 1 + alpha / 2, 1 - alpha / 2, math.sqrt(gamma)
    K = np.array([[wk**2, -(wk**2) * g], [-(wk**2) * g, wl**2 + wk**2 * gamma]])
    C = 2 * xi * wk * np.array([[1, -g], [-g, gamma]])
    A = np.block([[np.zeros((2, 2)), np.eye(2)], [-K, -C]])
    s = np.linalg.eigvals(A)
    s = s[s.imag > 0]
    return s[np.argsort(s.imag)]


def test_rho_theta_are_the_roots_of_the_damped_pair(reference):
    """s = Ω[-(ξ ± ρ)/2 + i(1 ± θ/2)] (Eqs. 3.2.12-3.2.13 corrected: 4ξ²α², 1/√2 both)."""
    from beamequip._tables import rho_theta

    for alpha, xi, gamma in (
        (1e-3, 1e-3, 1e-6),
        (-2e-3, 1e-3, 1e-6),
        (0.0, 2e-3, 1e-6),
        (1e-3, 2e-3, 1e-6),
    ):
        s = _damped_pair_roots(alpha, xi, gamma)
        theta, rho = rho_theta(alpha, xi, gamma)
        # first order: relative error O(ε) with ε ~ 1e-3
        assert s[1].imag - s[0].imag == pytest.approx(theta, rel=5e-3, abs=2e-6)
        assert abs(s[1].real - s[0].real) == pytest.approx(rho, rel=5e-3, abs=2e-6)
        assert -(s[0].real + s[1].real) == pytest.approx(xi, rel=5e-3, abs=0.0)
    # the printed ξ²α² (no factor 4) would give ρ = 4.6e-4 here, not 7.9e-4
    s = _damped_pair_roots(1e-3, 1e-3, 1e-6)
    assert abs(s[1].real - s[0].real) > 7.5e-4


def test_fig2_claim(reference):
    """§4: "ρ/θ < .04 when γ = 0.01, ξ = 0.01" holds only for |α| < 0.05: the maximum
    over α is 0.0501, near α² = γ - ξ² (≈ ξ/(2(γ - ξ²)^1/2) = 0.0503 to O(ξ²/γ))."""
    from beamequip._tables import fig2_data, rho_over_theta

    d = fig2_data(alphas=np.linspace(-0.5, 0.5, 20001), xis=[0.01], gammas=[0.01])
    peak = d["max_over_alpha"][0, 0]
    assert peak == pytest.approx(0.01 / (2 * math.sqrt(0.01 - 1e-4)), rel=0.02, abs=0.0)
    assert 0.04 < 0.0500 < peak < 0.0503
    assert abs(d["argmax_alpha"][0, 0]) == pytest.approx(math.sqrt(0.0099), rel=0.05, abs=0.0)
    assert rho_over_theta(0.049, 0.01, 0.01) < 0.04 < rho_over_theta(0.051, 0.01, 0.01)
    assert rho_over_theta(0.0, 0.01, 0.01) == 0.0
    assert d["rho_over_theta"].shape == (1, 1, 20001)
