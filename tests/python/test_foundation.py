"""Physics tests of the foundation (issue 2): assembly, exact modes, Newmark.

Every test goes through the public API of ``docs/api.md`` (``impl.Beam``,
``impl.System``, ...), so it runs once on the NumPy reference and once on the
C++ core (skipped until the core is built). Each tolerance is justified next
to it from the physics or the numerics. SciPy is used here only, for the
matrix-exponential reference solution.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
import scipy.linalg

# The paper's example beam (§5, consistent imperial units, docs/derivation.md Part I §7).
EI, RHOA, L = 1.728e10, 0.3729, 120.0


def paper_beam(impl: Any) -> Any:
    return impl.Beam(EI, RHOA, L)


def phi_hand(i: int, x: float) -> float:
    """phi_i(x) = sqrt(2/(rhoA L)) sin(i pi x / L), written out for the paper beam."""
    return math.sqrt(2.0 / (RHOA * L)) * math.sin(i * math.pi * x / L)


def omega_hand(i: int) -> float:
    """Omega_i = (i pi / L)^2 sqrt(EI/rhoA), written out for the paper beam."""
    return (i * math.pi / L) ** 2 * math.sqrt(EI / RHOA)


# --------------------------------------------------------------------------
# The exact solution of M y'' + C y' + K y = P p(t) for a piecewise-linear p.
# --------------------------------------------------------------------------
def exact_response(
    M: np.ndarray,
    C: np.ndarray,
    K: np.ndarray,
    P: np.ndarray,
    knots_t: np.ndarray,
    knots_p: np.ndarray,
    t_out: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """Displacement and velocity at ``t_out`` (t_out[0] = 0, zero initial state).

    State z = (y, y'), z' = A z + b p(t). On each piece between consecutive
    points of (t_out ∪ knots) the load is linear, p = q + s (t - t_a), so the
    augmented state w = (z, q, s) with q' = s, s' = 0 is propagated exactly by
    expm of the augmented (2N+2)x(2N+2) matrix times the piece length.
    """
    N = M.shape[0]
    minv = 1.0 / np.diag(M)
    A = np.zeros((2 * N + 2, 2 * N + 2))
    A[:N, N : 2 * N] = np.eye(N)
    A[N : 2 * N, :N] = -minv[:, None] * K
    A[N : 2 * N, N : 2 * N] = -minv[:, None] * C
    A[N : 2 * N, 2 * N] = minv * P
    A[2 * N, 2 * N + 1] = 1.0
    inner = knots_t[(knots_t > t_out[0]) & (knots_t < t_out[-1])]
    points = np.union1d(t_out, inner)
    cache: dict[float, np.ndarray] = {}
    z = np.zeros(2 * N)
    disp = np.zeros((t_out.size, N))
    vel = np.zeros((t_out.size, N))
    j = 1
    for s0, s1 in zip(points[:-1], points[1:], strict=True):
        mid = 0.5 * (s0 + s1)
        g = np.searchsorted(knots_t, mid, side="right") - 1
        if 0 <= g < knots_t.size - 1:
            slope = (knots_p[g + 1] - knots_p[g]) / (knots_t[g + 1] - knots_t[g])
            q = knots_p[g] + slope * (s0 - knots_t[g])
        else:
            slope, q = 0.0, 0.0
        h = float(s1 - s0)
        E = cache.get(h)
        if E is None:
            E = scipy.linalg.expm(A * h)
            cache[h] = E
        z = (E @ np.concatenate([z, [q, slope]]))[: 2 * N]
        if j < t_out.size and s1 == t_out[j]:
            disp[j], vel[j] = z[:N], z[N:]
            j += 1
    assert j == t_out.size
    return disp, vel


# ==========================================================================
# Beam
# ==========================================================================
def test_paper_beam_fundamental(impl):
    # The paper (docs/derivation.md Part I §7) prints Omega_1 = 147.54 rad/s and T_1 = 0.04259 s:
    # the tolerances are half a unit of the last printed digit.
    beam = paper_beam(impl)
    w1 = beam.frequencies(1)[0]
    assert abs(w1 - 147.54) <= 0.005
    assert abs(2 * math.pi / w1 - 0.04259) <= 0.000005
    modes = impl.System(beam, [], 1).modes()
    assert abs(modes.periods[0] - 0.04259) <= 0.000005


def test_beam_frequencies_formula_and_attributes(impl):
    beam = paper_beam(impl)
    assert (beam.EI, beam.rhoA, beam.L) == (EI, RHOA, L)
    w = beam.frequencies(12)
    assert w.shape == (12,)
    # Omega_i = i^2 Omega_1 exactly in exact arithmetic; a few ulps here.
    np.testing.assert_allclose(w, [omega_hand(i) for i in range(1, 13)], rtol=1e-13)
    np.testing.assert_allclose(w / w[0], np.arange(1, 13) ** 2, rtol=1e-13)


def test_mode_shapes_are_mass_normalized_and_satisfy_the_beam_equation(impl):
    """phi_i from the implementation, checked against the physics, not the formula.

    * supports: phi_i(0) = phi_i(L) = 0 (simply supported);
    * mass normalization: int rhoA phi_i phi_j dx = delta_ij (composite Simpson
      on 2000 intervals: relative error ~ (i pi h/L)^4/180 < 1e-10 for i <= 5);
    * stiffness: int EI phi_i'' phi_j'' dx = Omega_i^2 delta_ij with phi'' from
      central differences of the implementation's phi (error ~ (i pi h/L)^2/12
      = 5e-6 for i = 5, so 3e-5 relative); phi'' = 0 at the supports (no
      bending moment at a simple support).
    """
    beam = paper_beam(impl)
    n = 5
    x = np.linspace(0.0, L, 2001)
    h = x[1] - x[0]
    phi = np.array([beam.mode_shape(i, x) for i in range(1, n + 1)])
    assert phi.shape == (n, x.size)
    amp = math.sqrt(2.0 / (RHOA * L))
    assert np.abs(phi[:, [0, -1]]).max() <= 1e-12 * amp
    wts = np.full(x.size, 2.0)
    wts[1::2] = 4.0
    wts[[0, -1]] = 1.0
    wts *= h / 3.0
    mass = RHOA * (phi * wts) @ phi.T
    np.testing.assert_allclose(mass, np.eye(n), atol=1e-9)
    d2 = np.zeros_like(phi)
    d2[:, 1:-1] = (phi[:, 2:] - 2.0 * phi[:, 1:-1] + phi[:, :-2]) / h**2
    stiff = EI * (d2 * wts) @ d2.T
    w2 = beam.frequencies(n) ** 2
    np.testing.assert_allclose(np.diag(stiff) / w2, 1.0, rtol=3e-5)
    off = stiff - np.diag(np.diag(stiff))
    assert np.abs(off).max() <= 3e-5 * w2.max()


def test_mode_shape_scalar_array_and_mode_shapes_agree(impl):
    beam = paper_beam(impl)
    xs = [0.0, 17.3, 30.0, 60.0, 97.5, L]
    for x in xs:
        scalar = beam.mode_shape(3, x)
        assert isinstance(scalar, float)
        assert scalar == pytest.approx(phi_hand(3, x), rel=1e-13, abs=1e-15)
        np.testing.assert_allclose(
            beam.mode_shapes(7, x),
            [beam.mode_shape(i, x) for i in range(1, 8)],
            rtol=1e-13,
            atol=1e-15,
        )
    arr = beam.mode_shape(3, np.array(xs))
    np.testing.assert_allclose(arr, [phi_hand(3, x) for x in xs], rtol=1e-13, atol=1e-15)


# ==========================================================================
# Equipment
# ==========================================================================
def test_equipment_attributes(impl):
    e = impl.Equipment(2.0, 800.0, 4.0, 30.0)
    assert (e.mass, e.stiffness, e.damping, e.x) == (2.0, 800.0, 4.0, 30.0)
    assert e.frequency == pytest.approx(20.0, rel=1e-15, abs=0.0)
    assert e.damping_ratio == pytest.approx(4.0 / (2.0 * 40.0), rel=1e-15, abs=0.0)


@pytest.mark.parametrize(
    "mode, gamma, x, alpha, xi",
    [
        (1, 0.01, L / 4, 0.0, 0.001),
        (3, 0.001, L / 2, 0.05, 0.02),
        (2, 0.1, 0.1 * L, -0.3, 0.0),
        (5, 0.003, 0.77 * L, 1.2, 0.05),
    ],
)
def test_equipment_tuned_reproduces_definitions(impl, mode, gamma, x, alpha, xi):
    # Definitions (§1, §3.1): gamma = 2 m/(rhoA L) sin^2(l pi x/L);
    # alpha = (omega - Omega_l)/Omega with Omega = (omega + Omega_l)/2;
    # xi = c/(2 sqrt(k m)). Round-trip through a few flops: 1e-12.
    beam = paper_beam(impl)
    e = impl.Equipment.tuned(beam, mode, gamma, x, detuning=alpha, damping_ratio=xi)
    assert e.x == x
    s = math.sin(mode * math.pi * x / L)
    assert 2.0 * e.mass / (RHOA * L) * s * s == pytest.approx(gamma, rel=1e-12, abs=0.0)
    om = math.sqrt(e.stiffness / e.mass)
    assert e.frequency == pytest.approx(om, rel=1e-14, abs=0.0)
    om_l = omega_hand(mode)
    assert (om - om_l) / (0.5 * (om + om_l)) == pytest.approx(alpha, rel=1e-12, abs=1e-12)
    assert e.damping / (2.0 * math.sqrt(e.stiffness * e.mass)) == pytest.approx(
        xi, rel=1e-12, abs=1e-15
    )
    assert e.damping_ratio == pytest.approx(xi, rel=1e-12, abs=1e-15)


# ==========================================================================
# Assembly (Eq. 1.6)
# ==========================================================================
def test_assembly_one_item_by_hand(impl):
    """M, C, K and P of Eq. 1.6 written out entry by entry for one item, n = 3."""
    beam = paper_beam(impl)
    m, k, c, x, zeta = 0.05, 1.2e3, 0.7, 0.3 * L, 0.02
    xp = 0.8 * L
    sys_ = impl.System(beam, [impl.Equipment(m, k, c, x)], 3, beam_damping_ratio=zeta)
    p1, p2, p3 = (phi_hand(i, x) for i in (1, 2, 3))
    W1, W2, W3 = (omega_hand(i) for i in (1, 2, 3))
    M = np.diag([m, 1.0, 1.0, 1.0])
    K = np.array(
        [
            [k, -k * p1, -k * p2, -k * p3],
            [-k * p1, W1**2 + k * p1 * p1, k * p1 * p2, k * p1 * p3],
            [-k * p2, k * p2 * p1, W2**2 + k * p2 * p2, k * p2 * p3],
            [-k * p3, k * p3 * p1, k * p3 * p2, W3**2 + k * p3 * p3],
        ]
    )
    C = np.array(
        [
            [c, -c * p1, -c * p2, -c * p3],
            [-c * p1, 2 * zeta * W1 + c * p1 * p1, c * p1 * p2, c * p1 * p3],
            [-c * p2, c * p2 * p1, 2 * zeta * W2 + c * p2 * p2, c * p2 * p3],
            [-c * p3, c * p3 * p1, c * p3 * p2, 2 * zeta * W3 + c * p3 * p3],
        ]
    )
    P = np.array([0.0, phi_hand(1, xp), phi_hand(2, xp), phi_hand(3, xp)])
    # Entries are sums of at most two rounded products: 1e-12 of the scale.
    for got, want in ((sys_.M, M), (sys_.K, K), (sys_.C, C)):
        assert got.shape == (4, 4)
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12 * np.abs(want).max())
    np.testing.assert_allclose(sys_.load_vector(xp), P, rtol=1e-12, atol=1e-15)
    assert (sys_.n_equipment, sys_.n_modes, sys_.n_dof) == (1, 3, 4)
    assert sys_.beam_damping_ratio == zeta


def test_assembly_is_the_energy_of_the_lagrangian(impl):
    """K and C of two items against Eq. 1.2 / 1.3 as quadratic forms.

    1/2 Y^T K Y must be the strain energy 1/2 sum Omega_i^2 U_i^2
    + 1/2 sum_r k_r (u_r - y(x_r))^2, and 1/2 Y'^T C Y' the dissipation function
    1/2 sum 2 zeta Omega_i U_i'^2 + 1/2 sum_r c_r (u_r' - y'(x_r))^2, for random Y:
    both sides are a few dozen rounded terms, 1e-12 relative.
    """
    rng = np.random.default_rng(7)
    beam = paper_beam(impl)
    items = [impl.Equipment(0.04, 900.0, 0.3, 0.21 * L), impl.Equipment(0.02, 3.1e4, 0.9, 0.64 * L)]
    n, zeta = 6, 0.03
    sys_ = impl.System(beam, items, n, beam_damping_ratio=zeta)
    W = np.array([omega_hand(i) for i in range(1, n + 1)])
    for _ in range(5):
        Y = rng.normal(size=2 + n)
        u, U = Y[:2], Y[2:]
        y_at = [sum(phi_hand(i + 1, e.x) * U[i] for i in range(n)) for e in items]
        strain = 0.5 * np.sum(W**2 * U**2) + 0.5 * sum(
            e.stiffness * (u[r] - y_at[r]) ** 2 for r, e in enumerate(items)
        )
        diss = 0.5 * np.sum(2 * zeta * W * U**2) + 0.5 * sum(
            e.damping * (u[r] - y_at[r]) ** 2 for r, e in enumerate(items)
        )
        kin = 0.5 * sum(e.mass * u[r] ** 2 for r, e in enumerate(items)) + 0.5 * np.sum(U**2)
        assert 0.5 * Y @ sys_.K @ Y == pytest.approx(strain, rel=1e-12, abs=0.0)
        assert 0.5 * Y @ sys_.C @ Y == pytest.approx(diss, rel=1e-12, abs=0.0)
        assert 0.5 * Y @ sys_.M @ Y == pytest.approx(kin, rel=1e-12, abs=0.0)
    # symmetric (Eq. 1.6), up to the rounding of k_r phi_i phi_j in either order
    for A in (sys_.M, sys_.C, sys_.K):
        np.testing.assert_allclose(A, A.T, rtol=0, atol=1e-15 * np.abs(A).max())


def test_system_equipment_is_a_copy_and_attributes_read_only(impl):
    beam = paper_beam(impl)
    items = [impl.Equipment(0.04, 900.0, 0.3, 30.0)]
    sys_ = impl.System(beam, items, 2)
    got = sys_.equipment
    got.append(impl.Equipment(1.0, 1.0, 0.0, 1.0))
    assert len(sys_.equipment) == 1 and sys_.n_equipment == 1
    items.clear()
    assert sys_.n_equipment == 1
    for obj, attr in ((beam, "EI"), (beam, "L"), (sys_, "n_modes"), (sys_.equipment[0], "mass")):
        with pytest.raises(AttributeError):
            setattr(obj, attr, 1.0)


# ==========================================================================
# Exact modes
# ==========================================================================
def _check_orthonormal(sys_, modes, tol):
    """Phi^T M Phi = I and D^-1/2 Phi^T K Phi D^-1/2 = I with D = diag(omega^2)."""
    Phi = modes.shapes
    w = modes.frequencies
    N = sys_.n_dof
    assert Phi.shape == (N, N) and w.shape == (N,)
    np.testing.assert_allclose(Phi.T @ sys_.M @ Phi, np.eye(N), rtol=0, atol=tol)
    scaled = (Phi.T @ sys_.K @ Phi) / np.outer(w, w)
    np.testing.assert_allclose(scaled, np.eye(N), rtol=0, atol=tol)


def test_bare_beam_exact_modes(impl):
    # Without equipment K = diag(Omega^2), M = I: the eigenproblem is diagonal,
    # so frequencies are Omega_i to rounding and the shapes are +I (the sign
    # convention makes the single nonzero entry positive).
    beam = paper_beam(impl)
    n = 30
    sys_ = impl.System(beam, [], n)
    modes = sys_.modes()
    assert modes.method == "exact"
    assert list(modes.tuned_pairs) == []
    np.testing.assert_allclose(modes.frequencies, beam.frequencies(n), rtol=1e-12)
    np.testing.assert_allclose(modes.periods, 2 * math.pi / beam.frequencies(n), rtol=1e-12)
    np.testing.assert_allclose(modes.shapes, np.eye(n), rtol=0, atol=1e-12)
    _check_orthonormal(sys_, modes, 1e-10)


def test_exact_modes_with_equipment(impl):
    """Three items, 20 modes: eigen-residual, orthonormality, ordering, sign."""
    beam = paper_beam(impl)
    items = [
        impl.Equipment.tuned(beam, 1, 0.01, L / 4, damping_ratio=0.01),
        impl.Equipment.tuned(beam, 3, 0.05, 0.45 * L, detuning=0.1),
        impl.Equipment(0.2, 5.0e5, 1.0, 0.9 * L),
    ]
    sys_ = impl.System(beam, items, 20)
    modes = sys_.modes(method="exact")
    w, Phi = modes.frequencies, modes.shapes
    assert np.all(np.diff(w) > 0)
    # eigh is backward stable: residual ~ eps * ||K|| ~ 1e-16 * Omega_20^2 per unit
    # mass-normalized vector; relative to omega_j^2 ||M phi_j|| we allow 1e-10.
    R = sys_.K @ Phi - sys_.M @ Phi * w**2
    scale = np.abs(sys_.K).max() * np.abs(Phi).max(axis=0)
    assert np.all(np.abs(R).max(axis=0) <= 1e-10 * scale)
    _check_orthonormal(sys_, modes, 1e-10)
    # sign convention: the largest |M^1/2 phi| entry of every column is positive
    S = np.sqrt(np.diag(sys_.M))[:, None] * Phi
    j = np.argmax(np.abs(S), axis=0)
    assert np.all(S[j, np.arange(S.shape[1])] > 0)
    # physics: the item tuned to mode 1 splits Omega_1 into a pair around it,
    # gap ~ sqrt(gamma) Omega_1 to first order in gamma (docs/derivation.md Part I §7, Part II §3): 10%
    W1 = omega_hand(1)
    assert w[0] < W1 < w[1]
    assert (w[1] - w[0]) / W1 == pytest.approx(math.sqrt(0.01), rel=0.1, abs=0.0)


def _frequencies_at_40_digits(sys_: Any) -> np.ndarray:
    """sqrt of the eigenvalues of M̄^{-1/2} K̄ M̄^{-1/2}, with K̄ = diag(0, Ω²) + Σ_r k_r w_r w_rᵀ
    formed at 40 digits from the double inputs (Ω_i, φ_i(x_r), k_r, m_r): the exact frequencies
    of the system the implementation was given, not of its assembled (rounded) K̄."""
    mp = pytest.importorskip("mpmath")
    mp.mp.dps = 40
    st, n, items = sys_.structure, sys_.n_modes, sys_.equipment
    m = len(items)
    N = m + n
    omega = [mp.mpf(float(v)) for v in st.frequencies(n)]
    K = mp.zeros(N, N)
    for i in range(n):
        K[m + i, m + i] = omega[i] ** 2
    mass = [mp.mpf(1)] * N
    for r, e in enumerate(items):
        w = [mp.mpf(0)] * N
        w[r] = mp.mpf(1)
        for i, v in enumerate(st.mode_shapes(n, e.x)):
            w[m + i] = -mp.mpf(float(v))
        for a in range(N):
            for b in range(N):
                K[a, b] += mp.mpf(float(e.stiffness)) * w[a] * w[b]
        mass[r] = mp.mpf(float(e.mass))
    A = mp.matrix(N, N)
    for a in range(N):
        for b in range(N):
            A[a, b] = K[a, b] / mp.sqrt(mass[a] * mass[b])
    return np.array(sorted(float(mp.sqrt(v)) for v in mp.eigsy(A, eigvals_only=True)))


@pytest.mark.parametrize("supports", ["pinned-pinned", "clamped-clamped", "clamped-free"])
def test_exact_frequencies_to_round_off_against_40_digits(impl, supports):
    """Every exact frequency to 1e-13 of mpmath's. The eigen-solver alone fixes λ_j only to
    about eps λ_max (λ spans 3e8 here, with the soft item): the eigenvalues taken as it gives
    them were off by 5.6e-10 to 1.4e-8 on these systems, in both implementations. The Rayleigh
    quotient of each shape, summed as the non-negative terms of K̄ (docs/derivation.md Part I
    §2), is off by at most N eps (N = 23 terms: 5e-15) plus (eps λ_max)² / gap from the
    shape's own error (below 1e-17 for these gaps): 1e-13 keeps a margin of 20."""
    beam = impl.Beam(EI, RHOA, L, supports=supports)
    W1 = float(beam.frequencies(1)[0])
    items = [
        impl.Equipment.tuned(beam, 1, 0.01, 37.0, detuning=0.02, damping_ratio=0.01),
        impl.Equipment.tuned(beam, 3, 0.003, 70.0, detuning=-0.05, damping_ratio=0.01),
        # a soft item, 0.05 Ω₁ (λ_max/λ_min = 3e8 with 20 modes)
        impl.Equipment.from_frequency(mass=0.01, omega=0.05 * W1, damping_ratio=0.02, x=0.61 * L),
    ]
    sys_ = impl.System(beam, items, 20)
    got = np.asarray(sys_.modes().frequencies)
    want = _frequencies_at_40_digits(sys_)
    assert np.max(np.abs(got / want - 1.0)) < 1e-13


def test_modes_unknown_method(impl):
    sys_ = impl.System(paper_beam(impl), [], 2)
    with pytest.raises(ValueError, match="method") as info:
        sys_.modes(method="foo")
    assert "'foo'" in str(info.value) and "'exact'" in str(info.value)


# ==========================================================================
# Loads
# ==========================================================================
def test_load_factories_and_evaluate(impl):
    A, td, x = 250.0, 0.05, 90.0
    rect = impl.ImpactLoad.rectangular(A, td, x)
    np.testing.assert_array_equal(rect.times, [0.0, td])
    np.testing.assert_array_equal(rect.values, [A, A])
    assert rect.x == x and rect.duration == td
    # right-continuous at t_0, p_last at t_last, zero outside
    assert rect.evaluate(0.0) == A and rect.evaluate(td) == A
    assert rect.evaluate(td * (1 + 1e-12)) == 0.0 and rect.evaluate(-1e-9) == 0.0
    np.testing.assert_array_equal(rect.evaluate(np.array([0.01, 0.06])), [A, 0.0])

    tri = impl.ImpactLoad.triangular(A, td, x)
    np.testing.assert_allclose(tri.times, [0.0, td / 2, td])
    np.testing.assert_array_equal(tri.values, [0.0, A, 0.0])
    assert tri.evaluate(td / 4) == pytest.approx(A / 2, rel=1e-14, abs=0.0)

    hs = impl.ImpactLoad.half_sine(A, td, x, n_segments=8)
    tk = np.arange(9) * td / 8
    np.testing.assert_allclose(hs.times, tk, rtol=1e-15)
    np.testing.assert_allclose(hs.values, A * np.sin(np.pi * tk / td), rtol=1e-14, atol=1e-12)
    # evaluate is the piecewise-linear interpolant, not the sine
    t = np.linspace(0.0, td, 101)
    np.testing.assert_allclose(
        hs.evaluate(t), np.interp(t, hs.times, hs.values), rtol=1e-13, atol=1e-12
    )
    assert impl.ImpactLoad.half_sine(A, td, x).times.size == 257

    smp = impl.ImpactLoad.sampled([0.01, 0.02, 0.05], [1.0, -3.0, 2.0], 10.0)
    assert smp.duration == 0.05
    assert smp.evaluate(0.005) == 0.0 and smp.evaluate(0.01) == 1.0
    assert smp.evaluate(0.015) == pytest.approx(-1.0, rel=1e-14, abs=0.0)
    assert smp.evaluate(0.05) == 2.0 and smp.evaluate(0.0500001) == 0.0


def _moments_by_quadrature(load, a, b):
    """I0 = int_a^b p, I1 = int_a^b p (t-a), independently of step_moments.

    Cut [a, b] at the knots; on each open piece p is linear, so its one-sided
    end values follow from evaluate() at the quarter points (exact linear
    extrapolation) and Simpson's rule is exact for p and p (t - a).
    """
    tk = np.asarray(load.times)
    pts = np.concatenate(([a], tk[(tk > a) & (tk < b)], [b]))
    I0 = I1 = 0.0
    for s0, s1 in zip(pts[:-1], pts[1:], strict=True):
        w = s1 - s0
        q1, q3 = load.evaluate(s0 + 0.25 * w), load.evaluate(s0 + 0.75 * w)
        p0, p1 = 1.5 * q1 - 0.5 * q3, 1.5 * q3 - 0.5 * q1
        pm = 0.5 * (q1 + q3)
        I0 += w / 6 * (p0 + 4 * pm + p1)
        I1 += w / 6 * (p0 * (s0 - a) + 4 * pm * (0.5 * (s0 + s1) - a) + p1 * (s1 - a))
    return I0, I1


@pytest.mark.parametrize(
    "kind, a, b",
    [
        ("rect", -0.01, 0.02),  # straddles the jump at t_0
        ("rect", 0.0, 1e-4),  # first step
        ("rect", 0.049, 0.0503),  # straddles the jump at t_last
        ("rect", 0.05, 0.06),  # starts at t_last: zero
        ("rect", -0.02, 0.1),  # contains the whole pulse
        ("rect", 0.1, 0.2),  # after the pulse
        ("tri", 0.02, 0.031),  # contains the apex
        ("tri", 0.0, 0.05),
        ("sampled", 0.003, 0.0371),  # several knots inside, starts before t_0
        ("sampled", 0.0123, 0.0124),  # between two knots
    ],
)
def test_step_moments_exact(impl, kind, a, b):
    loads = {
        "rect": impl.ImpactLoad.rectangular(3.0, 0.05, 10.0),
        "tri": impl.ImpactLoad.triangular(-2.0, 0.05, 10.0),
        "sampled": impl.ImpactLoad.sampled(
            [0.005, 0.011, 0.0125, 0.02, 0.033, 0.04], [0.3, -1.0, 2.5, 2.0, 0.0, 1.7], 10.0
        ),
    }
    load = loads[kind]
    f0, f1 = load.step_moments(a, b)
    h = b - a
    I0, I1 = _moments_by_quadrature(load, a, b)
    # The line (f0, f1) has int f = h (f0+f1)/2 and int f (t-a) = h^2 (f0/6 + f1/3);
    # both must equal the load's. Rounding of O(10) terms: 1e-12 of |p| h, |p| h^2.
    scale = np.abs(load.values).max()
    assert h * (f0 + f1) / 2 == pytest.approx(I0, abs=1e-12 * scale * h)
    assert h * h * (f0 / 6 + f1 / 3) == pytest.approx(I1, abs=1e-12 * scale * h * h)
    tk = np.asarray(load.times)
    if not np.any((tk > a) & (tk < b)):
        # no knot strictly inside: the one-sided limits p(a+), p(b-)
        pa = load.evaluate(a + 0.25 * h) * 1.5 - 0.5 * load.evaluate(a + 0.75 * h)
        pb = load.evaluate(a + 0.75 * h) * 1.5 - 0.5 * load.evaluate(a + 0.25 * h)
        assert f0 == pytest.approx(pa, abs=1e-10 * scale)
        assert f1 == pytest.approx(pb, abs=1e-10 * scale)


# ==========================================================================
# Newmark
# ==========================================================================
def test_newmark_one_dof_step_peak(impl):
    """Bare beam, one mode, rectangular pulse longer than T_1/2.

    The modal equation U'' + Omega^2 U = F phi_1(x_p) gives
    U = u_s (1 - cos Omega t), u_s = F phi_1(x_p)/Omega^2, so the peak 2 u_s is
    reached at T_1/2, inside the pulse; the beam peak at x is phi_1(x) 2 u_s.
    Average acceleration conserves the energy of the oscillation about u_s
    exactly, so the amplitude is exact; only the sampling misses the crest by
    at most 1 - cos(Omega dt/2) ~ (Omega dt)^2/8 = 3e-5 of u_s at dt = T_1/400:
    rtol 1e-4.
    """
    beam = paper_beam(impl)
    sys_ = impl.System(beam, [], 1)
    W1 = omega_hand(1)
    T1 = 2 * math.pi / W1
    F, xp, x = 1.0e3, 0.75 * L, L / 3
    load = impl.ImpactLoad.rectangular(F, 0.8 * T1, xp)
    dt = T1 / 400
    hist = sys_.newmark(load, dt, 1.5 * T1)
    assert hist.method == "newmark"
    assert hist.t.shape == (hist.displacement.shape[0],)
    expected = phi_hand(1, xp) * phi_hand(1, x) * 2 * F / W1**2
    y = hist.beam_displacement(x)
    assert y.shape == hist.t.shape
    assert np.abs(y).max() == pytest.approx(abs(expected), rel=1e-4, abs=0.0)
    assert np.abs(hist.displacement[:, 0]).max() == pytest.approx(
        abs(phi_hand(1, xp) * 2 * F / W1**2), rel=1e-4, abs=0.0
    )
    # the crest is at T_1/2 (period elongation (Omega dt)^2/12 is negligible)
    assert abs(hist.t[np.argmax(np.abs(y))] - T1 / 2) <= 2 * dt
    # an empty system has no equipment peaks
    assert sys_.peak_response(load, dt=dt, t_end=T1).shape == (0,)


def _sdof_exact(t, u_s, W, td):
    """Undamped SDOF from rest under a rectangular pulse of length td."""
    return np.where(
        t <= td,
        u_s * (1 - np.cos(W * t)),
        u_s * (np.cos(W * (t - td)) - np.cos(W * t)),
    )


def _orders(errors):
    e = np.asarray(errors)
    return np.log2(e[:-1] / e[1:])


def test_newmark_second_order_sdof(impl):
    """Error vs the closed-form SDOF response shrinks 4x per halving of dt.

    The dominant error is the phase error of the trapezoidal rule, (Omega dt)^2
    Omega t/12, so the observed order log2(e(dt)/e(dt/2)) must lie in [1.8, 2.2]
    (Omega dt <= 0.06 here: well in the asymptotic range).
    """
    beam = paper_beam(impl)
    sys_ = impl.System(beam, [], 1)
    W, F, xp, td = omega_hand(1), 1.0, 0.75 * L, 0.05
    load = impl.ImpactLoad.rectangular(F, td, xp)
    u_s = F * phi_hand(1, xp) / W**2
    errors = []
    for j in range(4):
        dt = 4e-4 / 2**j
        hist = sys_.newmark(load, dt, 0.2)
        U = hist.displacement[:, 0]
        errors.append(np.abs(U - _sdof_exact(hist.t, u_s, W, td)).max() / u_s)
    orders = _orders(errors)
    assert np.all((orders >= 1.8) & (orders <= 2.2)), (errors, orders)


def test_newmark_second_order_damped_against_expm(impl):
    """Damped two-item system, triangular load with knots inside steps.

    Compared with the matrix-exponential solution at the coarse-grid times.
    Moment-matched step loads keep each step's impulse exact, so a knot inside a
    step costs only O(dt^2) locally and the scheme stays second order: the
    observed order of the equipment displacement error must be in [1.8, 2.2].
    (n = 3 modes keeps Omega_3 dt <= 0.27, i.e. every mode in the asymptotic range.)
    """
    beam = paper_beam(impl)
    items = [
        impl.Equipment.tuned(beam, 1, 0.01, L / 4, damping_ratio=0.05),
        impl.Equipment.tuned(beam, 2, 0.02, 0.6 * L, detuning=0.3, damping_ratio=0.02),
    ]
    sys_ = impl.System(beam, items, 3, beam_damping_ratio=0.01)
    load = impl.ImpactLoad.triangular(500.0, 0.0437, 0.7 * L)
    dts = [2e-4 / 2**j for j in range(4)]
    t_end = 0.2
    n_fine = int(math.floor(t_end / dts[-1] + 1e-9))
    t_fine = np.arange(n_fine + 1) * dts[-1]
    exact, _ = exact_response(
        sys_.M,
        sys_.C,
        sys_.K,
        sys_.load_vector(load.x),
        np.asarray(load.times),
        np.asarray(load.values),
        t_fine,
    )
    ue = exact[:, :2]
    scale = np.abs(ue).max()
    errors = []
    for j, dt in enumerate(dts):
        hist = sys_.newmark(load, dt, t_end)
        stride = 2 ** (len(dts) - 1 - j)
        np.testing.assert_array_equal(hist.t, t_fine[::stride])
        errors.append(np.abs(hist.equipment_displacement - ue[::stride]).max() / scale)
    orders = _orders(errors)
    assert np.all((orders >= 1.8) & (orders <= 2.2)), (errors, orders)


def _energy(sys_, hist):
    u, v = hist.displacement, hist.velocity
    return 0.5 * np.einsum("ti,ij,tj->t", v, sys_.M, v) + 0.5 * np.einsum(
        "ti,ij,tj->t", u, sys_.K, u
    )


def _free_vibration_case(impl, damping):
    beam = paper_beam(impl)
    items = [
        impl.Equipment(0.05, 1.5e3, damping, 0.3 * L),
        impl.Equipment(0.02, 2.0e4, damping, 0.55 * L),
    ]
    sys_ = impl.System(beam, items, 6)
    load = impl.ImpactLoad.rectangular(100.0, 0.01, 0.8 * L)
    return sys_, load


def test_newmark_undamped_free_vibration_conserves_energy(impl):
    """After the load ends, 1/2 v^T M v + 1/2 u^T K u is an exact invariant of
    average acceleration (it is the implicit midpoint rule for a linear system),
    so it may only drift by rounding: ~1e-16 per step over 3000 steps, far
    below the 1e-10 relative asked for."""
    sys_, load = _free_vibration_case(impl, 0.0)
    dt = 1e-4
    hist = sys_.newmark(load, dt, 0.3)
    E = _energy(sys_, hist)[hist.t >= load.duration + 2 * dt]
    assert E.min() > 0
    assert (E.max() - E.min()) / E.mean() <= 1e-10


def test_newmark_energy_test_detects_numerical_damping(impl):
    """The same invariant fails for gamma = 0.6, beta = 0.3025 (numerically
    dissipative Newmark): the energy check above can fail."""
    sys_, load = _free_vibration_case(impl, 0.0)
    dt = 1e-4
    hist = sys_.newmark(load, dt, 0.3, beta=0.3025, gamma=0.6)
    E = _energy(sys_, hist)[hist.t >= load.duration + 2 * dt]
    assert E[-1] < E[0] * (1 - 1e-6)


def test_newmark_damped_energy_never_increases(impl):
    """With equipment dashpots, E_{k+1} - E_k = -dt v_mid^T C v_mid <= 0 for the
    trapezoidal rule; rounding allows 1e-12 of E."""
    sys_, load = _free_vibration_case(impl, 0.5)
    dt = 1e-4
    hist = sys_.newmark(load, dt, 0.3)
    E = _energy(sys_, hist)[hist.t >= load.duration + 2 * dt]
    assert np.all(np.diff(E) <= 1e-12 * E[0])
    assert E[-1] < 0.99 * E[0]


def test_history_views_and_peak_response_consistency(impl):
    beam = paper_beam(impl)
    items = [
        impl.Equipment.tuned(beam, 1, 0.01, L / 4, damping_ratio=0.001),
        impl.Equipment.tuned(beam, 2, 0.005, 0.4 * L, damping_ratio=0.01),
    ]
    sys_ = impl.System(beam, items, 8)
    load = impl.ImpactLoad.half_sine(1.0, 0.03, 0.75 * L, n_segments=64)
    dt, t_end = 1e-4, 0.12
    hist = sys_.newmark(load, dt, t_end)
    nt = int(math.floor(t_end / dt + 1e-9)) + 1
    np.testing.assert_allclose(hist.t, np.arange(nt) * dt, rtol=0, atol=0)
    for arr in (hist.displacement, hist.velocity, hist.acceleration):
        assert arr.shape == (nt, 10)
    np.testing.assert_array_equal(hist.displacement[0], 0.0)
    np.testing.assert_array_equal(hist.velocity[0], 0.0)
    # a_0 = M^-1 P p(0+) and p(0+) = 0 for a half-sine: the start is smooth
    # (f0 of the first step is 0 up to the rounding of 4 I0/h - 6 I1/h^2)
    assert np.abs(hist.acceleration[0]).max() <= 1e-12 * np.abs(hist.acceleration).max()
    np.testing.assert_array_equal(hist.equipment_displacement, hist.displacement[:, :2])
    xs = np.array([e.x for e in items])
    yb = hist.beam_displacement(xs)
    assert yb.shape == (nt, 2)
    np.testing.assert_allclose(yb[:, 1], hist.beam_displacement(xs[1]), rtol=1e-13, atol=1e-30)
    scale = np.abs(hist.displacement[:, :2]).max()
    np.testing.assert_allclose(
        hist.equipment_relative_displacement,
        hist.displacement[:, :2] - yb,
        rtol=0,
        atol=1e-12 * scale,
    )
    # equation of motion at every sample: M a + C v + K u = P p(t_k) for the
    # step loads; between pulses (after the load) the residual must vanish.
    after = hist.t > load.duration + dt
    res = (hist.acceleration @ sys_.M + hist.velocity @ sys_.C + hist.displacement @ sys_.K)[after]
    assert np.abs(res).max() <= 1e-9 * np.abs(hist.displacement @ sys_.K).max()
    # peak_response tracks exactly what the history holds
    peak = sys_.peak_response(load, method="newmark", dt=dt, t_end=t_end)
    assert peak.shape == (2,)
    np.testing.assert_allclose(peak, np.abs(hist.equipment_displacement).max(axis=0), rtol=1e-12)


def test_default_t_end(impl):
    beam = paper_beam(impl)
    load = impl.ImpactLoad.rectangular(1.0, 0.05, 0.75 * L)
    for gamma in (0.001, 0.01):
        sys_ = impl.System(beam, [impl.Equipment.tuned(beam, 1, gamma, L / 4)], 10)
        w = sys_.modes().frequencies
        T1, dw = 2 * math.pi / w[0], np.diff(w).min()
        want = 0.05 + min(max(10 * T1, 2 * math.pi / dw), 1000 * T1)
        assert sys_.default_t_end(load) == pytest.approx(want, rel=1e-12, abs=0.0)
        # the window holds the beat maximum, pi/dw after the impulse
        assert sys_.default_t_end(load) > 0.05 + math.pi / dw
    # two almost identical free oscillators at a support: a gap of ~5e-8 rad/s,
    # the window 2 pi/gap ~ 1e8 s is capped at 1000 T_1
    twins = [impl.Equipment(0.1, 1e3, 0.0, 0.0), impl.Equipment(0.1, 1e3 * (1 + 1e-9), 0.0, 0.0)]
    sys_ = impl.System(beam, twins, 3)
    T1 = sys_.modes().periods.max()
    assert sys_.default_t_end(load) == pytest.approx(0.05 + 1000 * T1, rel=1e-12, abs=0.0)
    # bare beam: 10 T_1
    sys_ = impl.System(beam, [], 4)
    assert sys_.default_t_end(load) == pytest.approx(
        0.05 + 10 * 2 * math.pi / omega_hand(1), rel=1e-12, abs=0.0
    )


_EXACT_CACHE: dict[tuple[str, float], tuple[np.ndarray, np.ndarray]] = {}


@pytest.mark.parametrize("gamma", [0.001, 0.01])
def test_paper_example_newmark_peak_against_expm(impl, gamma):
    """The paper's example: item at L/4 tuned to mode 1 (xi = 0.001), 0.05 s
    rectangular pulse at 3L/4, n = 20 modes, dt = 1e-4, the default window.

    Newmark's frequency error (Omega dt)^2/12 ~ 2e-5 barely moves the flat crest
    of the beat, so its peak should be within ~1e-4 of exact; the issue's
    target is 0.3%. (A scheme that gains or loses half a step of the pulse's
    impulse is off by ~0.6%, because the beat amplifies it, and fails.)
    Both implementations run the full window: the reference needs ~14000 steps
    at ~30 us each for gamma = 0.001, well inside the time budget.
    """
    beam = paper_beam(impl)
    item = impl.Equipment.tuned(beam, 1, gamma, L / 4, damping_ratio=0.001)
    sys_ = impl.System(beam, [item], 20)
    load = impl.ImpactLoad.rectangular(1.0, 0.05, 0.75 * L)
    dt = 1e-4
    t_end = sys_.default_t_end(load)
    peak = sys_.peak_response(load, dt=dt)  # default window
    assert peak.shape == (1,)
    key = (impl.__name__, gamma)
    if key not in _EXACT_CACHE:
        # twice the window, to see that the default one holds the maximum
        n2 = int(math.floor(2 * t_end / dt + 1e-9))
        t = np.arange(n2 + 1) * dt
        disp, _ = exact_response(
            sys_.M,
            sys_.C,
            sys_.K,
            sys_.load_vector(load.x),
            np.asarray(load.times),
            np.asarray(load.values),
            t,
        )
        _EXACT_CACHE[key] = (t, np.abs(disp[:, 0]))
    t, ue = _EXACT_CACHE[key]
    inside = t <= t_end
    exact_peak = ue[inside].max()
    assert peak[0] == pytest.approx(exact_peak, rel=3e-3, abs=0.0)
    # the beat decays (xi > 0): the next beat's crest is lower
    assert ue[~inside].max() < exact_peak
    # the crest lies well inside the window, after the pulse
    t_crest = t[np.argmax(np.where(inside, ue, 0))]
    assert load.duration < t_crest < t_end


# ==========================================================================
# Bad input: ValueError naming the parameter and showing the value
# ==========================================================================
NAN, INF = float("nan"), float("inf")


def _beam(I):
    return I.Beam(EI, RHOA, L)


def _sys(I, items=(), n=3):
    return I.System(_beam(I), list(items), n)


def _one_item_sys(I):
    return I.System(_beam(I), [I.Equipment(0.05, 1e3, 0.1, 30.0)], 3)


def _rect(I, x=90.0):
    return I.ImpactLoad.rectangular(1.0, 0.05, x)


BAD: list[tuple[str, Callable[[Any], Any], str, Any]] = [
    # Beam
    ("EI zero", lambda I: I.Beam(0.0, RHOA, L), "EI", 0.0),
    ("EI negative", lambda I: I.Beam(-1.0, RHOA, L), "EI", -1.0),
    ("EI nan", lambda I: I.Beam(NAN, RHOA, L), "EI", NAN),
    ("EI inf", lambda I: I.Beam(INF, RHOA, L), "EI", INF),
    ("rhoA zero", lambda I: I.Beam(EI, 0.0, L), "rhoA", 0.0),
    ("rhoA negative", lambda I: I.Beam(EI, -0.5, L), "rhoA", -0.5),
    ("rhoA nan", lambda I: I.Beam(EI, NAN, L), "rhoA", NAN),
    ("L zero", lambda I: I.Beam(EI, RHOA, 0.0), "L", 0.0),
    ("L negative", lambda I: I.Beam(EI, RHOA, -120.0), "L", -120.0),
    ("L inf", lambda I: I.Beam(EI, RHOA, INF), "L", INF),
    ("frequencies n<1", lambda I: _beam(I).frequencies(0), "n", 0),
    ("mode_shape i<1", lambda I: _beam(I).mode_shape(0, 10.0), "i", 0),
    ("mode_shape x>L", lambda I: _beam(I).mode_shape(1, 130.0), "x", 130.0),
    ("mode_shape x<0", lambda I: _beam(I).mode_shape(1, -1.5), "x", -1.5),
    ("mode_shape x nan", lambda I: _beam(I).mode_shape(1, NAN), "x", NAN),
    ("mode_shape array x", lambda I: _beam(I).mode_shape(2, np.array([10.0, 125.0])), "x", 125.0),
    ("mode_shapes x", lambda I: _beam(I).mode_shapes(3, -5.0), "x", -5.0),
    # Equipment
    ("mass zero", lambda I: I.Equipment(0.0, 1e3, 0.0, 30.0), "mass", 0.0),
    ("mass negative", lambda I: I.Equipment(-1.0, 1e3, 0.0, 30.0), "mass", -1.0),
    ("mass nan", lambda I: I.Equipment(NAN, 1e3, 0.0, 30.0), "mass", NAN),
    ("stiffness zero", lambda I: I.Equipment(1.0, 0.0, 0.0, 30.0), "stiffness", 0.0),
    ("stiffness negative", lambda I: I.Equipment(1.0, -5.0, 0.0, 30.0), "stiffness", -5.0),
    ("stiffness inf", lambda I: I.Equipment(1.0, INF, 0.0, 30.0), "stiffness", INF),
    ("damping negative", lambda I: I.Equipment(1.0, 1e3, -0.1, 30.0), "damping", -0.1),
    ("damping nan", lambda I: I.Equipment(1.0, 1e3, NAN, 30.0), "damping", NAN),
    ("equipment x nan", lambda I: I.Equipment(1.0, 1e3, 0.0, NAN), "x", NAN),
    ("equipment x inf", lambda I: I.Equipment(1.0, 1e3, 0.0, -INF), "x", -INF),
    ("equipment x>L", lambda I: _sys(I, [I.Equipment(1.0, 1e3, 0.0, 130.0)]), "x", 130.0),
    ("equipment x<0", lambda I: _sys(I, [I.Equipment(1.0, 1e3, 0.0, -1.0)]), "x", -1.0),
    # Equipment.tuned
    ("tuned mode<1", lambda I: I.Equipment.tuned(_beam(I), 0, 0.01, 30.0), "mode", 0),
    (
        "tuned mass_ratio negative",
        lambda I: I.Equipment.tuned(_beam(I), 1, -0.01, 30.0),
        "mass_ratio",
        -0.01,
    ),
    (
        "tuned mass_ratio zero",
        lambda I: I.Equipment.tuned(_beam(I), 1, 0.0, 30.0),
        "mass_ratio",
        0.0,
    ),
    (
        "tuned mass_ratio nan",
        lambda I: I.Equipment.tuned(_beam(I), 1, NAN, 30.0),
        "mass_ratio",
        NAN,
    ),
    ("tuned at node", lambda I: I.Equipment.tuned(_beam(I), 2, 0.01, 60.0), "x", 60.0),
    ("tuned at support", lambda I: I.Equipment.tuned(_beam(I), 1, 0.01, 0.0), "x", 0.0),
    ("tuned x>L", lambda I: I.Equipment.tuned(_beam(I), 1, 0.01, 130.0), "x", 130.0),
    (
        "tuned detuning>=2",
        lambda I: I.Equipment.tuned(_beam(I), 1, 0.01, 30.0, detuning=2.5),
        "detuning",
        2.5,
    ),
    (
        "tuned detuning nan",
        lambda I: I.Equipment.tuned(_beam(I), 1, 0.01, 30.0, detuning=NAN),
        "detuning",
        NAN,
    ),
    (
        "tuned damping_ratio<0",
        lambda I: I.Equipment.tuned(_beam(I), 1, 0.01, 30.0, damping_ratio=-0.1),
        "damping_ratio",
        -0.1,
    ),
    (
        "tuned damping_ratio inf",
        lambda I: I.Equipment.tuned(_beam(I), 1, 0.01, 30.0, damping_ratio=INF),
        "damping_ratio",
        INF,
    ),
    # ImpactLoad
    ("rect duration zero", lambda I: I.ImpactLoad.rectangular(1.0, 0.0, 90.0), "duration", 0.0),
    (
        "rect duration negative",
        lambda I: I.ImpactLoad.rectangular(1.0, -0.05, 90.0),
        "duration",
        -0.05,
    ),
    ("rect duration inf", lambda I: I.ImpactLoad.rectangular(1.0, INF, 90.0), "duration", INF),
    ("rect amplitude nan", lambda I: I.ImpactLoad.rectangular(NAN, 0.05, 90.0), "amplitude", NAN),
    ("rect x nan", lambda I: I.ImpactLoad.rectangular(1.0, 0.05, NAN), "x", NAN),
    ("half_sine duration zero", lambda I: I.ImpactLoad.half_sine(1.0, 0.0, 90.0), "duration", 0.0),
    (
        "half_sine amplitude inf",
        lambda I: I.ImpactLoad.half_sine(INF, 0.05, 90.0),
        "amplitude",
        INF,
    ),
    (
        "half_sine n_segments",
        lambda I: I.ImpactLoad.half_sine(1.0, 0.05, 90.0, n_segments=0),
        "n_segments",
        0,
    ),
    (  # one segment joins sin 0 = 0 to sin pi = 0: it was the zero load, accepted
        "half_sine one segment",
        lambda I: I.ImpactLoad.half_sine(1.0, 0.05, 90.0, n_segments=1),
        "n_segments",
        1,
    ),
    (
        "triangular duration negative",
        lambda I: I.ImpactLoad.triangular(1.0, -1.0, 90.0),
        "duration",
        -1.0,
    ),
    (
        "sampled t nan",
        lambda I: I.ImpactLoad.sampled([0.0, NAN, 0.2], [1.0, 2.0, 3.0], 90.0),
        "t|times",
        NAN,
    ),
    (
        "sampled t inf",
        lambda I: I.ImpactLoad.sampled([0.0, 0.1, INF], [1.0, 2.0, 3.0], 90.0),
        "t|times",
        INF,
    ),
    (
        "sampled p inf",
        lambda I: I.ImpactLoad.sampled([0.0, 0.1, 0.2], [1.0, INF, 3.0], 90.0),
        "p|values",
        INF,
    ),
    (
        "sampled p nan",
        lambda I: I.ImpactLoad.sampled([0.0, 0.1, 0.2], [1.0, 2.0, NAN], 90.0),
        "p|values",
        NAN,
    ),
    (
        "sampled t decreasing",
        lambda I: I.ImpactLoad.sampled([0.0, 0.2, 0.1], [1.0, 2.0, 3.0], 90.0),
        "t|times",
        0.1,
    ),
    (
        "sampled t repeated",
        lambda I: I.ImpactLoad.sampled([0.0, 0.1, 0.1], [1.0, 2.0, 3.0], 90.0),
        "t|times",
        0.1,
    ),
    (
        "sampled t0 negative",
        lambda I: I.ImpactLoad.sampled([-0.1, 0.0, 0.1], [1.0, 2.0, 3.0], 90.0),
        "t|times",
        -0.1,
    ),
    (
        "sampled length mismatch",
        lambda I: I.ImpactLoad.sampled([0.0, 0.1, 0.2], [1.0, 2.0], 90.0),
        "p|values",
        2,
    ),
    ("sampled too short", lambda I: I.ImpactLoad.sampled([0.0], [1.0], 90.0), "t|times", 1),
    ("sampled x inf", lambda I: I.ImpactLoad.sampled([0.0, 0.1], [1.0, 2.0], INF), "x", INF),
    ("evaluate t nan", lambda I: _rect(I).evaluate(NAN), "t", NAN),
    ("step_moments b<a", lambda I: _rect(I).step_moments(0.1, 0.05), "b", 0.05),
    ("step_moments a nan", lambda I: _rect(I).step_moments(NAN, 0.05), "a", NAN),
    # System
    ("n_modes zero", lambda I: _sys(I, n=0), "n_modes", 0),
    ("n_modes negative", lambda I: _sys(I, n=-3), "n_modes", -3),
    (
        "beam_damping_ratio negative",
        lambda I: I.System(_beam(I), [], 3, beam_damping_ratio=-0.01),
        "beam_damping_ratio",
        -0.01,
    ),
    (
        "beam_damping_ratio nan",
        lambda I: I.System(_beam(I), [], 3, beam_damping_ratio=NAN),
        "beam_damping_ratio",
        NAN,
    ),
    ("load_vector x_p>L", lambda I: _sys(I).load_vector(130.0), "x_p", 130.0),
    ("load_vector x_p nan", lambda I: _sys(I).load_vector(NAN), "x_p", NAN),
    ("modes method", lambda I: _sys(I).modes(method="foo"), "method", "'foo'"),
    # newmark / peak_response
    ("newmark dt zero", lambda I: _one_item_sys(I).newmark(_rect(I), 0.0, 0.1), "dt", 0.0),
    ("newmark dt negative", lambda I: _one_item_sys(I).newmark(_rect(I), -1e-4, 0.1), "dt", -1e-4),
    ("newmark dt nan", lambda I: _one_item_sys(I).newmark(_rect(I), NAN, 0.1), "dt", NAN),
    ("newmark t_end<dt", lambda I: _one_item_sys(I).newmark(_rect(I), 1e-4, 5e-5), "t_end", 5e-5),
    ("newmark t_end nan", lambda I: _one_item_sys(I).newmark(_rect(I), 1e-4, NAN), "t_end", NAN),
    ("newmark t_end inf", lambda I: _one_item_sys(I).newmark(_rect(I), 1e-4, INF), "t_end", INF),
    (
        "newmark load x>L",
        lambda I: _one_item_sys(I).newmark(_rect(I, 130.0), 1e-4, 0.01),
        "x",
        130.0,
    ),
    (
        "newmark load x<0",
        lambda I: _one_item_sys(I).newmark(_rect(I, -10.0), 1e-4, 0.01),
        "x",
        -10.0,
    ),
    (
        "newmark beta zero",
        lambda I: _one_item_sys(I).newmark(_rect(I), 1e-4, 0.01, beta=0.0),
        "beta",
        0.0,
    ),
    (
        "peak dt zero",
        lambda I: _one_item_sys(I).peak_response(_rect(I), dt=0.0, t_end=0.1),
        "dt",
        0.0,
    ),
    ("peak dt nan", lambda I: _one_item_sys(I).peak_response(_rect(I), dt=NAN), "dt", NAN),
    (
        "peak t_end<dt",
        lambda I: _one_item_sys(I).peak_response(_rect(I), dt=1e-4, t_end=5e-5),
        "t_end",
        5e-5,
    ),
    (
        "peak load x>L",
        lambda I: _one_item_sys(I).peak_response(_rect(I, 121.0), t_end=0.01),
        "x",
        121.0,
    ),
    (
        "peak method",
        lambda I: _one_item_sys(I).peak_response(_rect(I), method="foo"),
        "method",
        "'foo'",
    ),
    (
        "beam_displacement x>L",
        lambda I: _one_item_sys(I).newmark(_rect(I), 1e-3, 0.01).beam_displacement(130.0),
        "x",
        130.0,
    ),
]


def _shown(value: Any) -> str:
    """How the value must appear in the message (%.6g for numbers)."""
    return value if isinstance(value, str) else f"{value:.6g}"


@pytest.mark.parametrize("call, name, value", [c[1:] for c in BAD], ids=[c[0] for c in BAD])
def test_bad_input_raises_value_error(impl, call, name, value):
    # The name as a whole word ("x" must not match inside "x_p" or "max").
    # "a|b": either spelling is accepted (sampled(t, p, x) may name its arrays
    # by the parameter, t/p, or by the attribute they become, times/values).
    names = "|".join(re.escape(n) for n in name.split("|"))
    with pytest.raises(ValueError, match=rf"(?<![A-Za-z0-9_])(?:{names})(?![A-Za-z0-9_])") as info:
        call(impl)
    assert _shown(value) in str(info.value), str(info.value)


def test_bad_input_messages_say_why(impl):
    with pytest.raises(ValueError, match="node") as info:
        impl.Equipment.tuned(_beam(impl), 2, 0.01, 60.0)
    assert "mode 2" in str(info.value)
    with pytest.raises(ValueError, match="'newmark'"):
        _one_item_sys(impl).peak_response(_rect(impl), method="exact-ish")
    with pytest.raises(ValueError, match="finite"):
        impl.Beam(NAN, RHOA, L)


# ==========================================================================
# C++ core against the NumPy reference (skipped until the core is built)
# ==========================================================================
def _random_case(I, rng, m, n):
    beam = I.Beam(EI * rng.uniform(0.5, 2), RHOA * rng.uniform(0.5, 2), L * rng.uniform(0.5, 2))
    items = []
    for _ in range(m):
        x = beam.L * rng.uniform(0.05, 0.95)
        mode = int(rng.integers(1, min(n, 5) + 1))
        if abs(math.sin(mode * math.pi * x / beam.L)) < 0.05:
            mode = 1
        items.append(
            I.Equipment.tuned(
                beam,
                mode,
                rng.uniform(1e-3, 0.05),
                x,
                detuning=rng.uniform(-0.5, 0.5),
                damping_ratio=rng.uniform(0, 0.05),
            )
        )
    sys_ = I.System(beam, items, n, beam_damping_ratio=rng.uniform(0, 0.02))
    tk = np.sort(rng.uniform(0, 0.03, size=7))
    load = I.ImpactLoad.sampled(tk, rng.normal(size=7), beam.L * rng.uniform(0, 1))
    return beam, sys_, load


def _close(a, b, rtol=1e-10):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    assert a.shape == b.shape
    scale = max(np.abs(b).max(initial=0.0), 1e-300)
    np.testing.assert_allclose(a, b, rtol=0, atol=rtol * scale)


@pytest.mark.parametrize("seed", range(6))
def test_core_agrees_with_reference(core, reference, seed):
    """Both implementations run the same algorithm; rounding differences of a
    few ulps per operation stay far below 1e-10 (Newmark's amplification matrix
    has spectral radius <= 1, so they do not grow)."""
    rng = np.random.default_rng(seed)
    m = int(rng.integers(0, 6))
    n = int(rng.integers(1, 31))
    bc, sc, lc = _random_case(core, np.random.default_rng(seed + 100), m, n)
    br, sr, lr = _random_case(reference, np.random.default_rng(seed + 100), m, n)
    _close(bc.frequencies(n), br.frequencies(n))
    xs = np.linspace(0, br.L, 11)
    _close(bc.mode_shape(2, xs), br.mode_shape(2, xs))
    for A in ("M", "C", "K"):
        _close(getattr(sc, A), getattr(sr, A))
    _close(sc.load_vector(lr.x), sr.load_vector(lr.x))
    mc, mr = sc.modes(), sr.modes()
    _close(mc.frequencies, mr.frequencies)
    w = mr.frequencies
    gap = np.minimum(np.diff(w, prepend=-np.inf), np.diff(w, append=np.inf)) / w
    ok = gap > 1e-6  # eigenvectors of nearly repeated frequencies are not unique
    _close(mc.shapes[:, ok], mr.shapes[:, ok], rtol=1e-8)
    ts = np.linspace(-0.005, 0.035, 41)
    _close(lc.evaluate(ts), lr.evaluate(ts))
    for a, b in ((0.001, 0.0123), (-0.01, 0.04), (0.0101, 0.0102)):
        _close(lc.step_moments(a, b), lr.step_moments(a, b))
    assert sc.default_t_end(lc) == pytest.approx(sr.default_t_end(lr), rel=1e-10, abs=0.0)
    hc, hr = sc.newmark(lc, 1e-4, 0.03), sr.newmark(lr, 1e-4, 0.03)
    _close(hc.t, hr.t)
    for attr in ("displacement", "velocity", "acceleration", "equipment_relative_displacement"):
        _close(getattr(hc, attr), getattr(hr, attr))
    _close(hc.beam_displacement(xs), hr.beam_displacement(xs))
    _close(sc.peak_response(lc, dt=1e-4, t_end=0.05), sr.peak_response(lr, dt=1e-4, t_end=0.05))
