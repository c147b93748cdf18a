"""Issue 4 (reference twin): response spectrum, exact solution, closed form, peak estimates.

Every expected value is computed independently of the code under test
(textbook closed forms, SciPy's solve_ivp / expm, the exact eigenproblem), and
every tolerance is set from the physics or numerics named beside it.
SciPy is used here only, never in the package.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

scipy = pytest.importorskip("scipy")
from scipy.integrate import solve_ivp  # noqa: E402
from scipy.linalg import expm as scipy_expm  # noqa: E402

import beamequip.reference as ref  # noqa: E402
from beamequip.reference import exact as ex  # noqa: E402
from beamequip.reference import response as rs  # noqa: E402
from beamequip.reference import spectrum as sp  # noqa: E402
from beamequip.reference.perturbation import perturbation_tuned_pairs  # noqa: E402

# --- the paper's example (§5.2), imperial units
EI, RHOA, LEN = 1.728e10, 0.3729, 120.0
BEAM = ref.Beam(EI, RHOA, LEN)
OMEGA1 = float(BEAM.frequencies(1)[0])
X_E, X_P = LEN / 4, 3 * LEN / 4
PULSE = ref.ImpactLoad.rectangular(1.0, 0.05, X_P)
N_MODES = 10


def paper_system(gamma, alpha, xi=0.001, n_modes=N_MODES, x=X_E):
    e = ref.Equipment.tuned(BEAM, 1, gamma, x, detuning=alpha, damping_ratio=xi)
    return ref.System(BEAM, [e], n_modes)


# ============================================================== response spectrum
def test_rectangular_undamped_textbook():
    # Textbook: peak 2F/k for td/T >= 1/2, else 2F/k sin(pi td/T) (k = w^2, unit mass);
    # the residual amplitude is 2F/k |sin(pi td/T)|. During the pulse the velocity is
    # (F/w) sin(wt): peak F/w once td >= T/4; after it, 2F/w |sin(pi td/T)|.
    F, td = 3.0, 0.05
    load = ref.ImpactLoad.rectangular(F, td, 0.0)
    ratio = np.concatenate([np.linspace(0.05, 3.0, 301), [0.25, 0.5, 1.0, 1.5]])
    w = 2 * np.pi * ratio / td
    s = sp.response_spectrum(load, w, 0.0)
    k = w**2
    res = 2 * F / k * np.abs(np.sin(np.pi * ratio))
    sd = np.where(ratio >= 0.5, 2 * F / k, res)
    sv = np.maximum(np.where(ratio >= 0.25, F / w, F / w * np.sin(w * td)), w * res)
    # exact closed forms on both sides: only round-off separates them
    np.testing.assert_allclose(s.SD, sd, rtol=1e-12)
    np.testing.assert_allclose(s.SV, sv, rtol=1e-12)
    np.testing.assert_allclose(s.PSV, w * s.SD, rtol=1e-15)
    np.testing.assert_allclose(s.PSA, w * w * s.SD, rtol=1e-15)
    r = sp.response_spectrum(load, w, 0.0, residual=True)
    np.testing.assert_allclose(r.SD, res, rtol=1e-10, atol=1e-13 * sd.max())
    assert r.residual and not s.residual and s.damping_ratio == 0.0


def _half_sine_sd(F, td, w):
    """Closed-form SD of the exact (not interpolated) undamped half-sine pulse.

    Forced phase: x = F/(k(1-b^2)) [sin(Wt) - b sin(wt)], W = pi/td, b = W/w; its
    extrema at t_l = 2 pi l/(w + W) (the larger family) give
    F/(k(1-b)) sin(2 pi l b/(1+b)); residual amplitude sqrt(x^2 + (v/w)^2) at td.
    """
    k = w * w
    W = math.pi / td
    b = W / w
    amp = F / (k * (1 - b * b))
    best = 0.0
    lmax = int(math.floor(td * (w + W) / (2 * math.pi)))
    for l in range(1, lmax + 1):
        best = max(best, abs(F / (k * (1 - b)) * math.sin(2 * math.pi * l * b / (1 + b))))
    x = amp * (math.sin(W * td) - b * math.sin(w * td))
    v = amp * (W * math.cos(W * td) - b * w * math.cos(w * td))
    return max(best, math.hypot(x, v / w))


def test_half_sine_undamped_closed_form():
    F, td, n = 2.0, 0.04, 256
    load = ref.ImpactLoad.half_sine(F, td, 0.0, n_segments=n)
    ratio = np.array([0.1, 0.3, 0.45, 0.55, 0.8, 1.3, 2.2, 3.7, 5.0])  # td/T, avoiding b = 1
    w = 2 * np.pi * ratio / td
    s = sp.response_spectrum(load, w, 0.0)
    exact = np.array([_half_sine_sd(F, td, wi) for wi in w])
    # api.md's half-sine is the n-segment linear interpolant. Its error e(t) has
    # int|e| <= n h^3 max|p''|/12 = F pi^2 td/(12 n^2) (h = td/n); the unit-mass
    # impulse response is bounded by 1/w, so |dSD| <= F pi^2 td/(12 n^2 w).
    bound = F * math.pi**2 * td / (12 * n * n * w)
    err = np.abs(s.SD - exact)
    assert (err <= bound * 1.001 + 1e-12 * exact).all(), err / bound
    # and the bound is not vacuous: it is a small fraction of the peak
    assert (bound / exact < 1e-3).all()


def _ivp_peaks(load, w, xi, residual=False):
    """Peaks by solve_ivp (DOP853, rtol 1e-12) with event location of x' = 0 and x'' = 0,
    integrated segment by segment (the load has kinks at the knots)."""
    tk, pk = np.asarray(load.times), np.asarray(load.values)
    y = np.zeros(2)
    sd = sv = 0.0

    def run(t0, t1, a, b, y0):
        def f(t, z):
            return [z[1], a + b * (t - t0) - 2 * xi * w * z[1] - w * w * z[0]]

        def ev_v(t, z):
            return z[1]

        def ev_a(t, z):
            return a + b * (t - t0) - 2 * xi * w * z[1] - w * w * z[0]

        sol = solve_ivp(
            f,
            (t0, t1),
            y0,
            method="DOP853",
            rtol=1e-12,
            atol=1e-16,
            events=(ev_v, ev_a),
            max_step=(t1 - t0) / 4,
        )
        pts_x = (
            np.concatenate([sol.y_events[0][:, 0], sol.y[0]]) if sol.y_events[0].size else sol.y[0]
        )
        pts_v = (
            np.concatenate([sol.y_events[1][:, 1], sol.y[1]]) if sol.y_events[1].size else sol.y[1]
        )
        return sol.y[:, -1], np.abs(pts_x).max(), np.abs(pts_v).max()

    for k in range(tk.size - 1):
        h = tk[k + 1] - tk[k]
        y, a1, a2 = run(tk[k], tk[k + 1], pk[k], (pk[k + 1] - pk[k]) / h, y)
        sd, sv = max(sd, a1), max(sv, a2)
    T = 2 * math.pi / w
    _, r1, r2 = run(tk[-1], tk[-1] + 2 * T, 0.0, 0.0, y)
    return (r1, r2) if residual else (max(sd, r1), max(sv, r2))


@pytest.mark.parametrize("xi", [0.0, 0.02, 0.3])
@pytest.mark.parametrize("kind", ["triangular", "sampled", "rectangular"])
def test_spectrum_vs_solve_ivp(kind, xi):
    if kind == "triangular":
        load = ref.ImpactLoad.triangular(5.0, 0.03, 0.0)
    elif kind == "sampled":
        load = ref.ImpactLoad.sampled(
            [0.002, 0.006, 0.011, 0.019, 0.024], [1.0, -3.0, 2.5, 4.0, -1.0], 0.0
        )
    else:
        load = ref.ImpactLoad.rectangular(-2.0, 0.013, 0.0)
    w = np.array([20.0, 150.0, 700.0, 2500.0])
    for residual in (False, True):
        s = sp.response_spectrum(load, w, xi, residual=residual)
        ref_pk = np.array([_ivp_peaks(load, wi, xi, residual) for wi in w])
        # DOP853 at rtol 1e-12 over a few hundred periods: ~1e-9 relative; event
        # location to the same order; the peak is flat there (error quadratic).
        np.testing.assert_allclose(s.SD, ref_pk[:, 0], rtol=1e-7)
        np.testing.assert_allclose(s.SV, ref_pk[:, 1], rtol=1e-7)


def test_spectrum_shape_and_errors():
    load = ref.ImpactLoad.triangular(1.0, 0.02, 0.0)
    s = sp.response_spectrum(load, [10.0, 20.0, 30.0, 40.0], 0.05)
    assert s.SD.shape == (4,) and s.SV.shape == (4,)
    s1 = sp.response_spectrum(load, 30.0, 0.05)
    assert s1.SD.shape == (1,) and s1.SD[0] == pytest.approx(s.SD[2], rel=1e-14, abs=0.0)
    with pytest.raises(ValueError, match=r"omega must be a one-dimensional array"):
        sp.response_spectrum(load, [[10.0, 20.0], [30.0, 40.0]], 0.05)
    with pytest.raises(ValueError, match=r"omega.*-1"):
        sp.response_spectrum(load, [1.0, -1.0], 0.0)
    with pytest.raises(ValueError, match=r"damping_ratio.*1"):
        sp.response_spectrum(load, [1.0], 1.0)
    with pytest.raises(ValueError, match=r"omega.*finite"):
        sp.response_spectrum(load, [np.nan], 0.0)


def test_spectrum_peak_inside_long_linear_segment():
    # One long falling ramp p = 1 - t/T1 (a jump to 1 at t = 0, B != 0): the
    # peak is an interior extremum among ~40 oscillations of one segment, so it
    # must come from the bracketed root search. Reference: the maximum of the
    # closed-form ramp response on a dense grid, which is below the true peak by
    # at most max|x''| dt^2/8 <= (w dt)^2/8 * peak (relative).
    w, xi, T1 = 300.0, 0.01, 0.8
    load = ref.ImpactLoad.sampled([0.0, T1], [1.0, 0.0], 0.0)
    s = sp.response_spectrum(load, w, xi)
    b = -1.0 / T1
    wd = w * math.sqrt(1 - xi * xi)
    t = np.linspace(0, T1, 4_000_001)
    A, B = 1.0 / w**2 - 2 * xi * b / w**3, b / w**2
    y0, yv0 = -A, -B
    x = (
        A
        + B * t
        + np.exp(-xi * w * t) * (y0 * np.cos(wd * t) + (yv0 + xi * w * y0) / wd * np.sin(wd * t))
    )
    dt = t[1] - t[0]
    k = int(np.argmax(np.abs(x)))
    assert 0 < k < t.size - 1  # the peak is interior to the segment
    grid_max = np.abs(x[k])
    assert grid_max * (1 - 1e-13) <= s.SD[0] <= grid_max * (1 + (w * dt) ** 2 / 8 + 1e-13)


# ============================================================== exact state space
@pytest.mark.parametrize("scale", [1e-6, 1e-2, 0.3, 2.0, 8.0, 60.0])
def test_expm_vs_scipy(scale):
    rng = np.random.default_rng(7)
    for n in (1, 2, 5, 24):
        A = rng.standard_normal((n, n)) * scale / math.sqrt(n)
        R = scipy_expm(A)
        # both are backward stable: forward error <= cond * eps; e^A's relative
        # conditioning grows like ||A||, so allow 1e-14 * (1 + ||A||)
        tol = 1e-14 * (1 + np.abs(A).sum(axis=0).max())
        assert np.abs(ex.expm(A) - R).max() <= tol * np.abs(R).max()


def test_expm_system_matrix():
    s = paper_system(0.01, 0.05, xi=0.02)
    prop = ex._Propagator(s.M, s.C, s.K, s.load_vector(X_P))
    for h in (1e-5, 1e-4, 3e-3):
        E = ex.expm(prop.Aa * h)
        R = scipy_expm(prop.Aa * h)
        # The state matrix is badly scaled (||A h||_1 ~ Omega_n^2 h, up to ~1e6);
        # after balancing its norm is ~ Omega_n h <= 50, so both backward-stable
        # expm's agree column by column to ~1e-14 (checked against 60-digit
        # mpmath while writing this: ours 3e-14, SciPy's 1.2e-13 at h = 3e-3).
        colerr = np.abs(E - R).max(axis=0) / np.abs(R).max(axis=0)
        assert colerr.max() <= 1e-12


def test_exact_response_vs_solve_ivp():
    # independent route: solve_ivp on z' = Az + Bp, integrated between knots
    e1 = ref.Equipment(0.02, 0.02 * 160.0**2, 2 * 0.03 * 0.02 * 160.0, 30.0)
    e2 = ref.Equipment(0.01, 0.01 * 900.0**2, 0.0, 70.0)
    s = ref.System(BEAM, [e1, e2], 4, beam_damping_ratio=0.01)
    load = ref.ImpactLoad.sampled([0.001, 0.004, 0.0102, 0.016], [2.0, -1.0, 3.0, 0.5], 50.0)
    t = np.arange(0, 1201) * 1e-4
    h = ex.exact_response(s, load, t)
    N = s.n_dof
    Minv = np.linalg.inv(s.M)
    A = np.block([[np.zeros((N, N)), np.eye(N)], [-Minv @ s.K, -Minv @ s.C]])
    Bv = np.concatenate([np.zeros(N), Minv @ s.load_vector(50.0)])
    edges = [0.0, *load.times, t[-1]]
    z = np.zeros(2 * N)
    Z = np.zeros((t.size, 2 * N))
    tl = load.times[-1]
    for a, b in zip(edges[:-1], edges[1:], strict=True):
        live = load.times[0] <= a < tl  # the load is linear on (a, b), zero outside

        def f(tt, zz, live=live):
            return A @ zz + Bv * (np.interp(tt, load.times, load.values) if live else 0.0)

        sel = np.flatnonzero((t > a) & (t <= b))
        te = np.unique(np.concatenate([t[sel], [b]]))
        sol = solve_ivp(f, (a, b), z, method="DOP853", rtol=1e-12, atol=1e-18, t_eval=te)
        Z[sel] = sol.y.T[np.searchsorted(te, t[sel])]
        z = sol.y[:, -1]
    scale = np.abs(Z[:, :N]).max(axis=0)
    # DOP853 at rtol 1e-12 on a mildly stiff 12-state system: ~1e-9 of the scale
    assert (np.abs(h.displacement - Z[:, :N]).max(axis=0) <= 1e-8 * scale).all()
    assert np.abs(h.velocity - Z[:, N:]).max() <= 1e-8 * np.abs(Z[:, N:]).max()
    assert h.method == "exact"
    # the acceleration closes the equation of motion with p(t+)
    p = np.where(t >= load.times[-1], 0.0, load.evaluate(t))
    resid = (
        h.acceleration @ s.M.T
        + h.velocity @ s.C.T
        + h.displacement @ s.K.T
        - np.outer(p, s.load_vector(50.0))
    )
    assert np.abs(resid).max() <= 1e-9 * np.abs(h.displacement @ s.K.T).max()


def test_exact_grid_independent_and_peak():
    s = paper_system(0.01, 0.0, xi=0.01)
    t_f = np.arange(0, 4001) * 2.5e-5
    t_c = t_f[::8]
    hf = ex.exact_response(s, PULSE, t_f).displacement
    hc = ex.exact_response(s, PULSE, t_c).displacement
    # the propagation is exact, so the step only changes round-off
    assert np.abs(hf[::8] - hc).max() <= 1e-10 * np.abs(hf).max()
    pk = ex.exact_peak(s, PULSE, 2.5e-5, 0.1)
    assert pk[0] == pytest.approx(np.abs(hf[:, 0]).max(), rel=1e-10, abs=0.0)
    # Newmark (second order) converges to it: error ratio ~4 when dt halves
    # (equipment coordinate: its content is low-frequency, Omega dt << 1)
    e1 = np.abs(s.newmark(PULSE, 1e-4, 0.1).displacement[:, 0] - hf[::4, 0]).max()
    e2 = np.abs(s.newmark(PULSE, 5e-5, 0.1).displacement[::2, 0] - hf[::4, 0]).max()
    assert 3.0 < e1 / e2 < 5.0
    with pytest.raises(ValueError, match=r"dt.*0"):
        ex.exact_peak(s, PULSE, 0.0, 1.0)
    with pytest.raises(ValueError, match=r"t_end.*5e-05"):
        ex.exact_peak(s, PULSE, 1e-4, 5e-5)


# ============================================================== closed form vs exact
def _cf_error(s, t):
    ue = ex.exact_response(s, PULSE, t).equipment_displacement
    uc = rs.closed_form_response(s, PULSE, t).equipment_displacement
    return np.abs(ue - uc).max() / np.abs(ue).max()


def test_closed_form_detuned_order_gamma():
    # Detuned (alpha = 0.4, omega_r = 1.5 Omega_1, undamped so that the O(xi)
    # cross-damping the modal model drops does not set a floor): the terms the
    # first-order model drops are O(gamma) relative (second-order eigenvector
    # terms and O(gamma) frequency shifts over a fixed window) -> error ~ gamma.
    t = np.arange(0, 2501) * 2e-4
    errs = [_cf_error(paper_system(g, 0.4, xi=0.0), t) for g in (1e-3, 1e-4)]
    print("closed form, detuned: rel. error at gamma=1e-3, 1e-4:", errs)
    assert errs[0] < 0.1
    assert 7.0 < errs[0] / errs[1] < 14.0  # predicted 10


def test_closed_form_tuned_order_sqrt_gamma():
    # Tuned (alpha = 0): the residues are evaluated to first order at s = i Omega
    # (relative O(gamma^1/2) on the dominant term) and the O(gamma) frequency
    # errors act over a beat period ~ gamma^-1/2 / Omega: error ~ gamma^1/2.
    errs = []
    for g in (1e-3, 1e-4):
        s = paper_system(g, 0.0, xi=0.001)
        lam = math.sqrt(g) * OMEGA1 / 2
        t = np.linspace(0.0, math.pi / lam, 12001)  # one envelope period
        errs.append(_cf_error(s, t))
    print("closed form, tuned: rel. error at gamma=1e-3, 1e-4:", errs)
    assert errs[1] < 0.02
    assert 2.2 < errs[0] / errs[1] < 4.5  # predicted sqrt(10) = 3.16


def test_closed_form_two_items_and_velocity():
    # one item tuned to mode 1, one detuned elsewhere; checks the cross terms
    e1 = ref.Equipment.tuned(BEAM, 1, 1e-4, X_E, detuning=0.002, damping_ratio=0.002)
    e2 = ref.Equipment.tuned(BEAM, 2, 1e-4, 40.0, detuning=0.5, damping_ratio=0.01)
    s = ref.System(BEAM, [e1, e2], 8)
    t = np.linspace(0, 1.0, 6001)
    he = ex.exact_response(s, PULSE, t)
    hc = rs.closed_form_response(s, PULSE, t)
    assert [p.item for p in hc.tuned_pairs] == [0]
    ue, uc = he.equipment_displacement, hc.equipment_displacement
    err = np.abs(ue - uc).max(axis=0) / np.abs(ue).max(axis=0)
    # gamma = 1e-4: first-order errors ~ gamma^1/2 (tuned) and gamma/alpha + xi (detuned)
    assert err[0] < 0.02 and err[1] < 0.03, err
    ve = he.velocity[:, :2]
    assert np.abs(ve - hc.equipment_velocity).max(axis=0).max() < 0.03 * np.abs(ve).max()


def test_pair_parameters_against_exact_eigenvalues():
    # Eqs. 3.2.12-3.2.13: the tuned poles are Omega[-xi/2 +- rho/2 + i(1 -+ theta/2)].
    # Compare theta (split of the damped frequencies) and rho (split of the decay
    # rates) with the exact eigenvalues of the state matrix: first-order accurate,
    # i.e. the error falls ~ linearly with the small parameters.
    def exact_split(g, a, xi):
        s = paper_system(g, a, xi=xi, n_modes=6)
        N = s.n_dof
        Mi = np.linalg.inv(s.M)
        A = np.block([[np.zeros((N, N)), np.eye(N)], [-Mi @ s.K, -Mi @ s.C]])
        ev = np.linalg.eigvals(A)
        ev = ev[ev.imag > 0]
        ev = ev[np.argsort(ev.imag)][:2]
        Om = perturbation_tuned_pairs(s)[0].Omega
        return (ev[1].imag - ev[0].imag) / Om, abs(ev[1].real - ev[0].real) / Om

    errs = []
    for scale in (1.0, 0.1):
        g, a, xi = 0.001 * scale**2, 0.02 * scale, 0.03 * scale
        th, rho = rs.pair_parameters(g, a, xi)
        th_x, rho_x = exact_split(g, a, xi)
        errs.append((abs(th - th_x) / th_x, abs(rho - rho_x) / rho_x))
        # the printed forms: xi^2 alpha^2 inside the root, 1/2 in front of rho
        A_ = g - xi**2 + a**2
        th_p = math.sqrt(math.sqrt(A_**2 + xi**2 * a**2) + A_) / math.sqrt(2)
        rho_p = 0.5 * math.sqrt(math.sqrt(A_**2 + xi**2 * a**2) - A_)
        assert abs(th_p - th_x) / th_x > 5 * abs(th - th_x) / th_x
        assert abs(rho_p - rho_x) / rho_x > 0.5
    print("theta, rho relative errors (scale 1, 0.1):", errs)
    assert errs[0][0] < 0.03 and errs[0][1] < 0.1
    assert errs[1][0] < errs[0][0] / 5 and errs[1][1] < errs[0][1] / 5


# ============================================================== peak estimates
def _estimate_error(gamma, alpha, spectrum="residual_psv", xi=0.001, load=PULSE):
    s = paper_system(gamma, alpha, xi=xi)
    exact = ex.exact_peak(s, load, 1e-4, s.default_t_end(load))[0]
    est = rs.peak_estimate(s, load, spectrum=spectrum)[0]
    return est.estimate / exact - 1.0, est


@pytest.mark.parametrize("alpha", [-0.03, -0.015, 0.0, 0.015, 0.03])
def test_tuned_estimate_within_5_percent_gamma_0001(alpha):
    # near tuning (|alpha| <= gamma^1/2 = 0.032) at gamma = 0.001 the paper reports
    # good agreement; the first-order model is good to ~gamma^1/2 = 3%, plus the
    # short-pulse step (lambda td = 0.12): 5% is the budget.
    err, est = _estimate_error(0.001, alpha)
    assert est.formula == "tuned"
    assert abs(err) < 0.05, err


def test_spectrum_choice_for_tuned_estimate():
    # Eq. 4.1.4 -> 4.1.5: for t after the pulse the dominant part is
    # -(phi phi/(Omega theta)) e^{-xi Omega t/2} sin(lambda t) Re[e^{i Omega t} P(i Omega - xi Omega/2)],
    # P the Laplace transform of p: |P| is the free-vibration (residual)
    # pseudo-velocity of the (Omega, xi/2) oscillator. Pick td = 1.1 T so that
    # the residual amplitude 2F/w |sin(1.1 pi)| = 0.62 F/w is below the
    # in-pulse peaks (SV = F/w, PSV = 2F/w): the choices then differ widely.
    s = paper_system(0.001, 0.0)
    Om = perturbation_tuned_pairs(s)[0].Omega
    load = ref.ImpactLoad.rectangular(1.0, 1.1 * 2 * math.pi / Om, X_P)
    exact = ex.exact_peak(s, load, 1e-4, s.default_t_end(load))[0]
    errs = {}
    for choice in ("residual_psv", "residual_sv", "psv", "sv"):
        errs[choice] = rs.peak_estimate(s, load, spectrum=choice)[0].estimate / exact - 1
    print("tuned estimate error by spectrum choice (td = 1.1 T):", errs)
    assert abs(errs["residual_psv"]) < 0.05
    assert abs(errs["residual_sv"]) < 0.05
    assert errs["sv"] > 0.4 and errs["psv"] > 1.5


def test_srss_contributions_add_before_squaring():
    # omega_r << Omega_1: the beam follows quasi-statically and u_r is almost
    # entirely the equipment mode, whose modal load sums over the beam modes
    # (Eq. 2.2.1's D_r). Its peak is |sum_i c_ri| S_D, not sqrt(sum_i c_ri^2) S_D
    # (Eq. 4.1.1 as printed). x_r = L/4, x_p = 3L/4: mode 2 has the opposite sign.
    wr = 0.1 * OMEGA1
    m = 1e-3 * RHOA * LEN / 2
    e = ref.Equipment(m, m * wr**2, 2 * 0.001 * m * wr, X_E)
    s = ref.System(BEAM, [e], N_MODES)
    load = ref.ImpactLoad.rectangular(1.0, 0.6, X_P)  # td/T = 1.4: S_D = 2F/w^2
    exact = ex.exact_peak(s, load, 2e-4, 6.0)[0]
    r = rs.peak_estimate(s, load)[0]
    c, SD = r.details["coefficients"], r.details["SD"]
    printed = math.sqrt(np.sum((c[1:] * SD[0]) ** 2) + np.sum((c[1:] * SD[1:]) ** 2))
    print("SRSS derived vs printed, relative error:", r.estimate / exact - 1, printed / exact - 1)
    assert r.formula == "srss"
    # the quasi-static beam terms are O((w/Omega_1)^2) = 1%: 2% budget
    assert abs(r.estimate / exact - 1) < 0.02
    assert printed / exact - 1 > 0.08


def test_sweep_report_and_upper_bounds():
    """Fig. 3 sweep: report the errors; test the paper's upper-bound claim."""
    alphas = np.linspace(-0.3, 0.3, 13)
    worst = {}
    below = []
    psv_bounds = True
    for g in (0.001, 0.01, 0.1):
        rows = []
        for a in alphas:
            err, est = _estimate_error(g, a)
            err_psv, _ = (
                _estimate_error(g, a, spectrum="psv") if est.formula == "tuned" else (err, est)
            )
            rows.append((a, est.formula, err, err_psv))
            if err < 0:
                below.append((g, a, err))
            psv_bounds &= err_psv >= 0
        worst[g] = max(rows, key=lambda r: abs(r[2]))
        print(f"gamma={g}: " + ", ".join(f"{a:+.2f}:{f[0]}{e:+.3f}" for a, f, e, _ in rows))
    print("largest |error| per gamma (alpha, formula, err):", {g: w[:3] for g, w in worst.items()})
    print("estimates below the exact peak (gamma, alpha, err):", below)
    # Finding: with the residual spectrum (the one the derivation gives) the
    # estimates are NOT upper bounds -- they undershoot on the stiff side
    # (alpha > 0) near tuning and far off tuning at large |alpha|. With the
    # whole-history pseudo-velocity (which the paper's bound claim fits), every
    # tuned estimate exceeds the exact peak, by up to ~2-4x.
    assert below, "expected some estimates below the exact peak"
    assert psv_bounds
    assert abs(worst[0.001][2]) < 3.0  # a sanity ceiling, not an accuracy claim


def test_tuned_item_with_load_at_node_of_its_mode():
    # load at L/2, a node of mode 2: the pair (item at L/4, mode 2) is not
    # excited, Eq. 4.1.5's dominant term is zero and the response is the
    # non-dominant one (other beam modes, quasi-static following) that the
    # estimate adds in quadrature. Those terms are mutually detuned, so SRSS
    # accuracy (~10%) is the budget.
    load = ref.ImpactLoad.rectangular(1.0, 0.05, LEN / 2)
    for a in (-0.02, 0.0, 0.02):
        e = ref.Equipment.tuned(BEAM, 2, 1e-3, X_E, detuning=a, damping_ratio=0.001)
        s = ref.System(BEAM, [e], N_MODES)
        exact = ex.exact_peak(s, load, 1e-4, s.default_t_end(load))[0]
        r = rs.peak_estimate(s, load)[0]
        assert r.formula == "tuned"
        assert r.details["dominant"] <= 1e-12 * exact
        assert abs(r.estimate / exact - 1) < 0.1
