"""Issue 4: the C++ core against the NumPy reference for the response spectrum, the
closed-form histories, the peak estimates and the exact peak; and the core's own estimate
against its exact peak near tuning.

Tolerances (each is set by what separates the two implementations):

* response spectrum: two independent implementations of the same exact recurrence; they differ
  by round-off, except that for omega h << 1 (h the shortest load segment) the particular part
  a/omega^2 nearly cancels the free part, a relative round-off of ~eps/(omega h)^2 in each
  (docs/derivation.md (Part III) §1): rtol = 1e-10 + 4 eps/(omega h)^2.
* closed form, peak estimates: the same formulas evaluated in the same order, so only the
  summation order of NumPy and Eigen differs: 1e-10 relative (per column for histories: every
  column is compared with its own scale, so the small beam-modal rows are held as tightly as the
  equipment rows).
* exact peak: the reference propagates with the matrix exponential of the augmented system, the
  core with complex modes; both are exact for piecewise-linear loads, and their states agree to
  ~1e-12 relative over the window, so 1e-9 leaves a factor of ~100 for the peak search.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

import beamequip as core
import beamequip._core  # noqa: F401  (fail, do not skip, when the core is not built)
import beamequip.reference as ref

EPS = np.finfo(float).eps
EI, RHOA, LEN = 1.728e10, 0.3729, 120.0
X_E, X_P = LEN / 4, 3 * LEN / 4


def paper_system(mod, gamma, alpha, xi=0.001, n_modes=10, zeta_b=0.0):
    """The paper's example (§5.2): an item at L/4 tuned to mode 1."""
    beam = mod.Beam(EI, RHOA, LEN)
    e = mod.Equipment.tuned(beam, 1, gamma, X_E, detuning=alpha, damping_ratio=xi)
    return mod.System(beam, [e], n_modes, zeta_b)


def pulse(mod, x=X_P):
    return mod.ImpactLoad.rectangular(1.0, 0.05, x)


def col_close(a, b, rtol):
    """Every column of a equals that of b to rtol times the column's largest |b|."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    assert a.shape == b.shape
    scale = np.abs(b).max(axis=0) if b.size else np.zeros(b.shape[1:])
    err = np.abs(a - b).max(axis=0) if b.size else scale
    bad = err > rtol * scale
    assert not bad.any(), (np.flatnonzero(bad), err[bad], scale[bad])


# ============================================================== response spectrum
def _loads(mod):
    return {
        "rectangular": mod.ImpactLoad.rectangular(-2.0, 0.013, 0.0),
        "half_sine": mod.ImpactLoad.half_sine(3.0, 0.04, 0.0),
        "half_sine_16": mod.ImpactLoad.half_sine(1.5, 0.2, 0.0, 16),
        "triangular": mod.ImpactLoad.triangular(5.0, 0.03, 0.0),
        "sampled": mod.ImpactLoad.sampled(
            [0.002, 0.006, 0.011, 0.019, 0.024], [1.0, -3.0, 2.5, 4.0, -1.0], 0.0
        ),
        "ramp": mod.ImpactLoad.sampled([0.0, 0.8], [1.0, 0.0], 0.0),
    }


@pytest.mark.parametrize("kind", list(_loads(ref)))
@pytest.mark.parametrize("xi", [0.0, 0.02, 0.3, 0.9])
@pytest.mark.parametrize("residual", [False, True])
def test_response_spectrum_core_vs_reference(kind, xi, residual):
    lc, lr = _loads(core)[kind], _loads(ref)[kind]
    w = np.geomspace(1.0, 2e4, 97)
    a = core.response_spectrum(lc, w, xi, residual)
    b = ref.response_spectrum(lr, w, xi, residual=residual)
    h = float(np.diff(np.asarray(lr.times)).min())
    rtol = 1e-10 + 4 * EPS / (w * h) ** 2
    for name in ("SD", "SV", "PSV", "PSA"):
        x, y = getattr(a, name), getattr(b, name)
        assert x.shape == y.shape == w.shape
        assert (np.abs(x - y) <= rtol * np.abs(y)).all(), name
    np.testing.assert_array_equal(a.omega, w)
    assert a.damping_ratio == b.damping_ratio == xi
    assert a.residual == b.residual == residual


def _impulse_peak_factor(xi: float) -> float:
    """max_t of omega h(t), h the unit impulse response e^(-xi w t) sin(w_d t) / w_d."""
    if xi == 0.0:
        return 1.0
    q = math.sqrt(1.0 - xi * xi)
    return math.exp(-xi / q * math.atan2(q, xi))


@pytest.mark.parametrize("mod", [core, ref], ids=["core", "reference"])
@pytest.mark.parametrize("kind", ["rectangular", "half_sine", "triangular"])
def test_response_spectrum_in_the_impulse_regime(mod, kind):
    """An oscillator whose period is far beyond the pulse sees an impulse: SD -> f(xi) |I| / omega
    with I the load's impulse, off by O((omega t_d)^2) (the impulse's first moment only shifts
    the peak in time). The piecewise solution's particular part a/omega^2 cancels against the
    free vibration there, a relative round-off of about eps / (omega t_d)^2 a piece, which
    grows as omega t_d falls: the spectrum keeps four digits down to omega t_d = 1e-5 (measured
    at most 9e-5 there, in the twin's half-sine; the core 6e-6), and loses them below about
    1e-7 (docs/api.md). Tolerance: 200 eps / (omega t_d)^2 + (omega t_d)^2."""
    t_d = 0.05
    load = getattr(mod.ImpactLoad, kind)(1.0, t_d, 90.0)
    t, p = np.asarray(load.times), np.asarray(load.values)
    impulse = float(np.sum(0.5 * (p[1:] + p[:-1]) * np.diff(t)))  # exact for its chords
    wt = np.logspace(-5, -3, 9)
    for xi in (0.0, 0.05, 0.3, 0.9):
        sd = np.asarray(mod.response_spectrum(load, wt / t_d, xi).SD)
        err = np.abs(sd * (wt / t_d) / (impulse * _impulse_peak_factor(xi)) - 1.0)
        tol = 200 * np.finfo(float).eps / wt**2 + wt**2
        assert np.all(err <= tol), (xi, err, tol)


def test_response_spectrum_exports_and_errors():
    for mod in (core, ref):
        assert mod.response_spectrum is not None and mod.ResponseSpectrum is not None
        load = mod.ImpactLoad.triangular(1.0, 0.02, 0.0)
        assert isinstance(mod.response_spectrum(load, np.array([10.0]), 0.0), mod.ResponseSpectrum)
        with pytest.raises(ValueError, match=r"omega.*-1"):
            mod.response_spectrum(load, np.array([1.0, -1.0]), 0.0)
        with pytest.raises(ValueError, match=r"damping_ratio.*1"):
            mod.response_spectrum(load, np.array([1.0]), 1.0)


# ============================================================== closed form
def _two_items(mod, zeta_b=0.0):
    beam = mod.Beam(EI, RHOA, LEN)
    e1 = mod.Equipment.tuned(beam, 1, 1e-4, X_E, detuning=0.002, damping_ratio=0.002)
    e2 = mod.Equipment.tuned(beam, 2, 1e-4, 40.0, detuning=0.5, damping_ratio=0.01)
    return mod.System(beam, [e1, e2], 8, zeta_b)


def _two_pairs(mod):
    # item 0 tuned to mode 2, item 1 to mode 1: two disjoint pairs (listed mode 2 first)
    beam = mod.Beam(EI, RHOA, LEN)
    e0 = mod.Equipment.tuned(beam, 2, 1e-3, X_E / 2, detuning=0.01, damping_ratio=0.002)
    e1 = mod.Equipment.tuned(beam, 1, 1e-3, 70.0, detuning=-0.02, damping_ratio=0.001)
    return mod.System(beam, [e0, e1], 8)


def _bare_beam(mod):
    return mod.System(mod.Beam(EI, RHOA, LEN), [], 6, 0.02)


CASES = {
    "tuned": lambda mod: (paper_system(mod, 0.001, 0.0), pulse(mod)),
    "detuned": lambda mod: (paper_system(mod, 0.001, 0.2, xi=0.0), pulse(mod)),
    "tuned_damped_gamma_0.01": lambda mod: (paper_system(mod, 0.01, 0.05, xi=0.05), pulse(mod)),
    "two_items_beam_damping": lambda mod: (
        _two_items(mod, 0.01),
        mod.ImpactLoad.sampled([0.001, 0.004, 0.0102, 0.016], [2.0, -1.0, 3.0, 0.5], 50.0),
    ),
    "half_sine_load_at_node": lambda mod: (
        paper_system(mod, 0.001, 0.01, n_modes=12),
        mod.ImpactLoad.half_sine(1.0, 0.03, LEN / 2, 32),
    ),
    "triangular": lambda mod: (_two_items(mod), mod.ImpactLoad.triangular(2.0, 0.02, 70.0)),
    "two_disjoint_pairs": lambda mod: (_two_pairs(mod), pulse(mod)),
    "bare_beam": lambda mod: (_bare_beam(mod), mod.ImpactLoad.triangular(1.0, 0.01, 33.0)),
}


def _times():
    # t = 0, points inside and at the end of the loads, far beyond them, and out of order
    t = np.concatenate(
        [np.linspace(0.0, 0.06, 241), [0.05, 0.016, 0.03], np.linspace(0.3, 1.2, 40)]
    )
    rng = np.random.default_rng(3)
    return rng.permutation(t)


@pytest.mark.parametrize("case", list(CASES))
def test_closed_form_core_vs_reference(case):
    sc, lc = CASES[case](core)
    sr, lr = CASES[case](ref)
    t = _times()
    hc = sc.response(lc, t, method="closed_form")
    hr = sr.response(lr, t, method="closed_form")
    assert hc.method == hr.method == "closed_form"
    np.testing.assert_array_equal(hc.t, t)
    for name in ("displacement", "velocity", "acceleration"):
        a, b = getattr(hc, name), getattr(hr, name)
        assert a.shape == (t.size, sr.n_dof)
        assert np.isfinite(a).all()
        col_close(a, b, 1e-10)
    col_close(hc.equipment_displacement, hr.equipment_displacement, 1e-10)
    col_close(hc.equipment_relative_displacement, hr.equipment_relative_displacement, 1e-10)


def test_closed_form_core_vs_reference_random_systems():
    """Random small-gamma systems (gamma <= 0.01, so that tau gamma^1/2 < ALPHA_MAX): several
    items, beam damping, sampled loads; clusters beyond one pair take the general model.
    Refusals (a ValueError) must be the same in both."""
    rng = np.random.default_rng(11)
    checked = 0
    for _ in range(12):
        EIr, rhoA, L = 10 ** rng.uniform(8, 11), 10 ** rng.uniform(-1.5, 0.5), rng.uniform(50, 300)
        n = int(rng.integers(2, 16))
        m = int(rng.integers(1, 4))
        W1 = (math.pi / L) ** 2 * math.sqrt(EIr / rhoA)
        items = []
        for _ in range(m):
            mass = 10 ** rng.uniform(-4, -2.3) * rhoA * L
            omega = W1 * rng.uniform(0.7, n - 0.3) ** 2  # Omega_i = i^2 W1: anywhere in range
            xi = rng.uniform(0, 0.05)
            items.append((mass, mass * omega**2, 2 * xi * mass * omega, rng.uniform(0, L)))
        zb = float(rng.choice([0.0, rng.uniform(0, 0.02)]))
        tk = np.sort(rng.uniform(0, 0.05, size=int(rng.integers(2, 7))))
        pk = rng.normal(size=tk.size)
        x_p = rng.uniform(0, L)

        def build(mod):
            beam = mod.Beam(EIr, rhoA, L)
            s = mod.System(beam, [mod.Equipment(*it) for it in items], n, zb)
            return s, mod.ImpactLoad.sampled(tk, pk, x_p)

        (sc, lc), (sr, lr) = build(core), build(ref)
        t = np.linspace(0.0, 0.3, 301)
        try:
            hr = sr.response(lr, t, method="closed_form")
        except ValueError as exc:
            with pytest.raises(type(exc)):
                sc.response(lc, t, method="closed_form")
            continue
        hc = sc.response(lc, t, method="closed_form")
        for name in ("displacement", "velocity", "acceleration"):
            col_close(getattr(hc, name), getattr(hr, name), 1e-10)
        ec, er = sc.peak_estimate(lc), sr.peak_estimate(lr)
        assert [e.formula for e in ec] == [e.formula for e in er]
        np.testing.assert_allclose([e.estimate for e in ec], [e.estimate for e in er], rtol=1e-10)
        checked += 1
    print("random systems checked:", checked)
    assert checked >= 6  # most random cases are covered by the closed form


def test_closed_form_validation_parity():
    for mod in (core, ref):
        s, load = paper_system(mod, 0.001, 0.0), pulse(mod)
        with pytest.raises(ValueError, match=r"t.*-0.1"):
            s.response(load, np.array([0.0, -0.1]), method="closed_form")
        with pytest.raises(ValueError, match=r"t.*nan"):
            s.response(load, np.array([np.nan]), method="closed_form")
        with pytest.raises(ValueError, match=r"tuning_threshold.*-1"):
            s.response(load, np.array([0.0]), method="closed_form", tuning_threshold=-1.0)
        with pytest.raises(ValueError, match=r"method.*'exact'.*'closed_form'.*'foo'"):
            s.response(load, np.array([0.0]), method="foo")
        # an over-damped item has no under-damped closed form
        beam = mod.Beam(EI, RHOA, LEN)
        od = mod.System(
            beam, [mod.Equipment(0.01, 225.0, 3.75, X_E)], 4
        )  # xi = c/(2 sqrt(k m)) = 1.25
        with pytest.raises(ValueError, match=r"equipment\[0\]\.damping_ratio.*1\.25"):
            od.response(load, np.array([0.0, 0.1]), method="closed_form")


def test_closed_form_covers_every_cluster():
    """Two items tuned to mode 1 (a mode in two tuned pairs): the general first-order model,
    no NotImplementedError. First order in gamma = 2e-3 (two items of 1e-3): its poles are off
    by O(gamma) and its residues by O(gamma^{1/2}) = 4.5 %; over 0.3 s (13 periods, a quarter
    of the beat) the history stays within 5 % of the exact one (measured 1.2 %). The core and
    the twin build the same model (1e-10)."""
    t = np.linspace(0.0, 0.3, 601)
    out = {}
    for mod in (core, ref):
        beam = mod.Beam(EI, RHOA, LEN)
        two = mod.System(
            beam,
            [
                mod.Equipment.tuned(beam, 1, 1e-3, X_E, 0.0, 0.002),
                mod.Equipment.tuned(beam, 1, 1e-3, 40.0, 0.01, 0.002),
            ],
            6,
        )
        load = pulse(mod)
        cf = two.response(load, t, method="closed_form")
        ex = two.response(load, t, method="exact")
        for r in range(2):
            err = np.max(np.abs(cf.equipment_displacement[:, r] - ex.equipment_displacement[:, r]))
            assert err <= 0.05 * np.max(np.abs(ex.equipment_displacement[:, r]))
        est = two.peak_estimate(load)
        assert [e.formula for e in est] == ["modal_srss", "modal_srss"]
        assert all(np.isfinite(e.estimate) and e.estimate > 0.0 for e in est)
        out[mod] = (cf.displacement, [e.estimate for e in est])
    col_close(out[core][0], out[ref][0], 1e-10)
    np.testing.assert_allclose(out[core][1], out[ref][1], rtol=1e-10)


def _undamped_clusters(seed: int, count: int) -> list[tuple[int, list[tuple[float, float, float]]]]:
    """Seeded clusters of an undamped system: 2 to 4 undamped items tuned to mode 1, 2 or 3,
    half of them identical (γ = 0.01, α = 0, a mode in several tuned pairs), the rest of
    γ log-uniform in [1e-4, 0.03] and α in ±0.05; positions away from the mode's nodes."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(count):
        mode, k, same = int(rng.integers(1, 4)), int(rng.integers(2, 5)), rng.random() < 0.5
        items = []
        for _ in range(k):
            x = LEN * float(rng.uniform(0.02, 0.98))
            while abs(math.sin(mode * math.pi * x / LEN)) < 0.2:
                x = LEN * float(rng.uniform(0.02, 0.98))
            g = 0.01 if same else float(10 ** rng.uniform(-4, -1.5))
            items.append((x, g, 0.0 if same else float(rng.uniform(-0.05, 0.05))))
        out.append((mode, items))
    return out


@pytest.mark.parametrize("mod", [core, ref], ids=["core", "reference"])
def test_undamped_clusters_have_no_pole_right_of_the_axis(mod):
    """No damper at all: every pole of the first-order model lies on the imaginary axis, and
    the §4 estimate takes a damping ratio of 0 for each. The block's non-symmetric eigen-solve
    (a cluster of three or more states) gives real parts of round-off of either sign; the
    core took a positive one as a damping ratio of -3e-19 and refused it (two identical items
    on mode 1). Round-off of the eigen-solve: |Re s| <= 1e-12 |s|. (The twin's estimate takes
    0.5 s a system: it checks the first 10.)"""
    for mode, items in _undamped_clusters(11, 40 if mod is core else 10):
        beam = mod.Beam(EI, RHOA, LEN)
        sys_ = mod.System(beam, [mod.Equipment.tuned(beam, mode, g, x, a) for x, g, a in items], 20)
        pm = mod.pole_model(sys_, X_P)
        assert np.all(pm.poles.real <= 0.0), (mode, items)
        assert np.all(np.abs(pm.poles.real) <= 1e-12 * np.abs(pm.poles)), (mode, items)
        load = pulse(mod)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", core.AccuracyWarning)
            est = sys_.peak_response(load, method="spectrum")
        assert np.all(np.isfinite(est)) and np.all(est > 0.0), (mode, items)


# ============================================================== peak estimates
EST_CASES = {
    **{
        f"paper_gamma{g}_alpha{a}": (lambda mod, g=g, a=a: (paper_system(mod, g, a), pulse(mod)))
        for g, a in [
            (0.001, 0.0),
            (0.001, -0.03),
            (0.001, 0.15),
            (0.01, 0.05),
            (0.1, -0.3),
            (0.1, 0.2),
        ]
    },
    "tuned_xi_above_sqrt_gamma": lambda mod: (paper_system(mod, 1e-4, 0.0, xi=0.05), pulse(mod)),
    "undamped_tuned": lambda mod: (paper_system(mod, 0.001, 0.01, xi=0.0), pulse(mod)),
    "two_items": CASES["two_items_beam_damping"],
    "two_disjoint_pairs": CASES["two_disjoint_pairs"],
    "load_at_node": lambda mod: (
        mod.System(
            mod.Beam(EI, RHOA, LEN),
            [mod.Equipment.tuned(mod.Beam(EI, RHOA, LEN), 2, 1e-3, X_E, 0.0, 0.001)],
            10,
        ),
        pulse(mod, LEN / 2),
    ),
}


@pytest.mark.parametrize("case", list(EST_CASES))
@pytest.mark.parametrize("spectrum", ["residual_psv", "residual_sv", "psv", "sv"])
def test_peak_estimate_core_vs_reference(case, spectrum):
    sc, lc = EST_CASES[case](core)
    sr, lr = EST_CASES[case](ref)
    ec = sc.peak_estimate(lc, spectrum=spectrum)
    er = sr.peak_estimate(lr, spectrum=spectrum)
    assert len(ec) == len(er) == sr.n_equipment
    if case == "two_disjoint_pairs":
        assert [(e.formula, e.mode) for e in ec] == [("tuned", 2), ("tuned", 1)]
    for a, b in zip(ec, er, strict=True):
        assert (a.item, a.formula, a.mode, a.spectrum) == (b.item, b.formula, b.mode, b.spectrum)
        # 1e-10 relative to the estimate for the terms that make it up (a term can be ~0)
        for name in ("estimate", "dominant", "non_dominant"):
            assert getattr(a, name) == pytest.approx(
                getattr(b, name), rel=1e-10, abs=1e-10 * b.estimate
            )
        for name in ("Omega", "alpha", "gamma", "theta", "rho", "xi", "Gamma", "spectrum_value"):
            assert getattr(a, name) == pytest.approx(getattr(b, name), rel=1e-10, abs=1e-14)
        for name in ("coefficients", "omegas", "damping_ratios", "SD"):
            x, y = getattr(a, name), getattr(b, name)
            assert x.shape == y.shape
            np.testing.assert_allclose(x, y, rtol=1e-10, atol=1e-10 * np.abs(y).max(initial=0.0))
        assert np.isfinite([a.estimate, a.theta, a.Gamma, a.dominant]).all()
    if spectrum == "residual_psv":  # the one peak_response(method="spectrum") uses
        pc = sc.peak_response(lc, method="spectrum")
        np.testing.assert_array_equal(pc, [e.estimate for e in ec])
        np.testing.assert_allclose(pc, sr.peak_response(lr, method="spectrum"), rtol=1e-10)


def test_tuned_estimate_with_theta_zero_is_finite():
    # alpha = 0, xi^2 > gamma: theta = 0, Gamma = arctan(theta/xi)/(theta/xi) -> 1 (the
    # reference divided 0/0 here before); both give the same finite estimate
    ec = paper_system(core, 1e-4, 0.0, xi=0.05).peak_estimate(pulse(core))[0]
    er = paper_system(ref, 1e-4, 0.0, xi=0.05).peak_estimate(pulse(ref))[0]
    assert ec.formula == er.formula == "tuned"
    assert ec.theta < 1e-6 and ec.Gamma == pytest.approx(1.0, abs=1e-9)
    assert ec.estimate == pytest.approx(er.estimate, rel=1e-10, abs=0.0)


def test_peak_estimate_record_parity():
    sc, sr = paper_system(core, 0.001, 0.0), paper_system(ref, 0.001, 0.0)
    a, b = sc.peak_estimate(pulse(core))[0], sr.peak_estimate(pulse(ref))[0]
    names = lambda o: {k for k in dir(o) if not k.startswith("_")}  # noqa: E731
    assert names(a) == names(b)
    assert isinstance(a, core.PeakEstimate) and isinstance(b, ref.PeakEstimate)
    assert set(a.details) == set(b.details)
    assert repr(a) == repr(b) and "formula='tuned'" in repr(a) and "mode=1" in repr(a)
    for mod, s in ((core, sc), (ref, sr)):
        with pytest.raises(ValueError, match=r"spectrum.*'residual_psv'.*'foo'"):
            s.peak_estimate(pulse(mod), spectrum="foo")
        with pytest.raises(ValueError, match=r"tuning_threshold.*0"):
            s.peak_estimate(pulse(mod), tuning_threshold=0.0)
        with pytest.raises(ValueError, match=r"method.*'newmark'.*'exact'.*'spectrum'.*'foo'"):
            s.peak_response(pulse(mod), method="foo")
        with pytest.raises(ValueError, match=r"load.x.*130"):
            s.peak_estimate(mod.ImpactLoad.rectangular(1.0, 0.05, 130.0))


# ============================================================== exact peak
@pytest.mark.parametrize(
    "gamma, alpha, xi", [(0.001, 0.0, 0.001), (0.01, 0.1, 0.02), (0.1, -0.2, 0.0)]
)
def test_exact_peak_core_vs_reference(gamma, alpha, xi):
    sc, sr = paper_system(core, gamma, alpha, xi), paper_system(ref, gamma, alpha, xi)
    t_end = sr.default_t_end(pulse(ref))
    assert sc.default_t_end(pulse(core)) == pytest.approx(t_end, rel=1e-12, abs=0.0)
    pc = sc.peak_response(pulse(core), method="exact", dt=2e-4)
    pr = sr.peak_response(pulse(ref), method="exact", dt=2e-4)
    np.testing.assert_allclose(pc, pr, rtol=1e-9)
    # the grid really is t_k = k dt up to t_end: a shorter window gives the shorter peak
    short = 0.03  # inside the pulse: the item has not yet reached its beat maximum
    np.testing.assert_allclose(
        sc.peak_response(pulse(core), method="exact", dt=1e-4, t_end=short),
        sr.peak_response(pulse(ref), method="exact", dt=1e-4, t_end=short),
        rtol=1e-9,
    )


def test_exact_peak_two_items_sampled_load():
    (sc, lc), (sr, lr) = CASES["two_items_beam_damping"](core), CASES["two_items_beam_damping"](ref)
    np.testing.assert_allclose(
        sc.peak_response(lc, method="exact", dt=1e-4, t_end=0.8),
        sr.peak_response(lr, method="exact", dt=1e-4, t_end=0.8),
        rtol=1e-9,
    )


# ============================================================== estimate vs exact (core)
@pytest.mark.parametrize("alpha", [-0.03, -0.015, 0.0, 0.015, 0.03])
def test_core_spectrum_estimate_within_5_percent_near_tuning(alpha):
    # The paper's example at gamma = 0.001, |alpha| <= gamma^1/2 = 0.032 (near tuning). The
    # first-order model is good to ~gamma^1/2 = 3%, and the short-pulse step of Eq. 4.1.4
    # costs ~(lambda t_d)^2/2 with lambda t_d = 0.12: 5% is the budget
    # (docs/derivation.md (Part III) §5.3 measured -3.6% .. +5.9% over |alpha| <= 0.05).
    s, load = paper_system(core, 0.001, alpha), pulse(core)
    est = s.peak_response(load, method="spectrum")
    exact = s.peak_response(load, method="exact", dt=1e-4, t_end=s.default_t_end(load))
    assert s.peak_estimate(load)[0].formula == "tuned"
    assert abs(est[0] / exact[0] - 1.0) < 0.05, (est, exact)


# ============================================================== spectrum of sampled records
def _record(kind, rng):
    """(t, p) of a sampled record: white noise on uniform grids (linspace and arange: a few
    distinct sample steps after rounding), on a random grid (every step distinct, more than
    the core tables), and a pulse with 1% noise."""
    n = int(rng.integers(200, 1500))
    if kind == "linspace":
        t = np.linspace(0.0, (n - 1) * 1e-3, n)
    elif kind == "arange":
        t = 0.004 + np.arange(n) * 7e-4
    else:
        t = np.cumsum(rng.uniform(1e-4, 3e-3, n))
    p = rng.standard_normal(n)
    if kind == "pulse":
        p = np.where(t - t[0] <= 0.05, 1.0, 0.0) + 0.01 * p
    return t, p


@pytest.mark.parametrize("kind", ["linspace", "arange", "random", "pulse"])
@pytest.mark.parametrize("xi", [0.0, 0.05, 0.3])
def test_spectrum_of_random_records_equals_the_full_search(kind, xi):
    """The core's cheap test skips the root search on pieces that cannot raise the running
    peak; the reference searches every piece. Same rule as above: round-off, and the old
    closed form's ~eps/(omega h)^2 for omega h << 1 (the core's piece maps are summed as a
    series there, see test_spectrum_piece_map_keeps_its_digits_for_short_pieces). The number
    of frequencies is not a multiple of the core's lockstep group."""
    rng = np.random.default_rng({"linspace": 1, "arange": 2, "random": 3, "pulse": 4}[kind])
    t, p = _record(kind, rng)
    w = np.geomspace(0.5, 5000.0, 59)
    h = float(np.diff(t).min())
    rtol = 1e-10 + 4 * EPS / (w * h) ** 2
    for residual in (False, True):
        b = ref.response_spectrum(ref.ImpactLoad.sampled(t, p, 0.0), w, xi, residual)
        for threads in (1, 2):
            a = core.response_spectrum(
                core.ImpactLoad.sampled(t, p, 0.0), w, xi, residual, threads=threads
            )
            for name in ("SD", "SV"):
                x, y = getattr(a, name), getattr(b, name)
                bad = np.abs(x - y) > rtol * np.abs(y)
                assert not bad.any(), (name, residual, threads, w[bad], x[bad], y[bad])


def test_spectrum_threads_and_single_oscillator_agree():
    """The oscillators are independent: any thread count gives the same numbers, and a
    spectrum entry equals the one-oscillator peaks of oscillator_peaks' path (one lane
    instead of a group: the same operations per lane)."""
    rng = np.random.default_rng(9)
    t, p = _record("linspace", rng)
    load = core.ImpactLoad.sampled(t, p, 0.0)
    w = np.geomspace(1.0, 3000.0, 23)
    one = core.response_spectrum(load, w, 0.05)
    for threads in (0, 2, 3):
        other = core.response_spectrum(load, w, 0.05, threads=threads)
        np.testing.assert_array_equal(other.SD, one.SD)
        np.testing.assert_array_equal(other.SV, one.SV)
    single = np.array([core.response_spectrum(load, [wj], 0.05).SD[0] for wj in w])
    np.testing.assert_allclose(single, one.SD, rtol=1e-14, atol=0)
    for mod in (core, ref):
        with pytest.raises(ValueError, match=r"threads.*-1"):
            mod.response_spectrum(mod.ImpactLoad.sampled(t, p, 0.0), w, 0.05, threads=-1)


def test_spectrum_piece_map_keeps_its_digits_for_short_pieces():
    """omega h = 7e-4: the closed form of a piece adds and removes the particular part p/w^2,
    ~(omega h)^-2 = 2e6 times the load gains, and loses 6 digits (the reference is off by
    ~1e-9 here). The core sums the map as a series. Oracle: the closed-form recurrence in
    long double (11 more bits, so its own loss leaves ~1e-12); undamped, the residual SD is
    the amplitude sqrt(x^2 + (v/w)^2) of the final state."""
    if np.finfo(np.longdouble).nmant < 63:
        pytest.skip("long double is no wider than double here: no oracle")
    rng = np.random.default_rng(5)
    n = 600
    t = np.linspace(0.0, (n - 1) * 1e-3, n)
    p = rng.standard_normal(n)
    w = 0.7
    L = np.longdouble
    lw, x, v = L(w), L(0), L(0)
    for k in range(n - 1):
        h = L(t[k + 1]) - L(t[k])
        p0, s = L(p[k]), (L(p[k + 1]) - L(p[k])) / h
        xp0, y0, u0 = p0 / lw**2, x - p0 / lw**2, v - s / lw**2
        c, sn = np.cos(lw * h), np.sin(lw * h)
        x = xp0 + s * h / lw**2 + y0 * c + u0 / lw * sn
        v = s / lw**2 + u0 * c - lw * y0 * sn
    exact = float(np.hypot(x, v / lw))
    got = core.response_spectrum(core.ImpactLoad.sampled(t, p, 0.0), [w], 0.0, True).SD[0]
    assert got == pytest.approx(exact, rel=1e-11, abs=0.0)
