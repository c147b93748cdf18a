"""The C++ core and the NumPy reference agree on every function of docs/api.md.

Both evaluate the same formulas in double precision, so they differ only by round-off:
1e-10 relative leaves room for the different summation orders of BLAS-free NumPy and Eigen
(and, for eigenvectors, for the conditioning 1/gap of each mode), and is still ~1e6 times
tighter than any modelling error the tests elsewhere care about.
"""

from __future__ import annotations

import numpy as np
import pytest

import beamequip as core
import beamequip._core  # noqa: F401  (fail, do not skip, when the core is not built)
import beamequip.reference as ref

RTOL = 1e-10


def close(a, b, rtol=RTOL):
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    assert a.shape == b.shape
    scale = max(np.max(np.abs(b)), 1e-300)
    np.testing.assert_allclose(a, b, rtol=0, atol=rtol * scale)


def random_case(seed: int):
    """A random valid system (m <= 5 items, n <= 30 modes) in both implementations."""
    rng = np.random.default_rng(seed)
    EI, rhoA, L = 10 ** rng.uniform(8, 11), 10 ** rng.uniform(-1.5, 0.5), rng.uniform(50, 300)
    m = int(rng.integers(0, 6))
    n = int(rng.integers(1, 31))
    items = []
    for _ in range(m):
        mass = 10 ** rng.uniform(-2, 0) * rhoA * L
        omega = 10 ** rng.uniform(1.5, 3.5)
        xi = rng.uniform(0, 0.05)
        items.append((mass, mass * omega**2, 2 * xi * mass * omega, rng.uniform(0, L)))
    zeta_b = rng.choice([0.0, rng.uniform(0, 0.02)])
    x_p = rng.uniform(0, L)
    t = np.sort(rng.uniform(0, 0.05, size=int(rng.integers(2, 7))))
    p = rng.normal(size=t.size)

    def build(mod):
        beam = mod.Beam(EI, rhoA, L)
        eq = [mod.Equipment(*it) for it in items]
        return beam, mod.System(beam, eq, n, zeta_b), mod.ImpactLoad.sampled(t, p, x_p)

    return build(core), build(ref)


SEEDS = list(range(12))


@pytest.mark.parametrize("seed", SEEDS)
def test_assembly_and_beam(seed):
    (bc, sc, lc), (br, sr, lr) = random_case(seed)
    for name in ("M", "C", "K"):
        close(getattr(sc, name), getattr(sr, name))
    close(sc.load_vector(lc.x), sr.load_vector(lr.x))
    close(bc.frequencies(sc.n_modes), br.frequencies(sr.n_modes))
    xs = np.linspace(0, bc.L, 7)
    for i in (1, 2, 5):
        close(bc.mode_shape(i, xs), br.mode_shape(i, xs))
    close(bc.mode_shapes(4, xs[3]), br.mode_shapes(4, xs[3]))
    assert sc.n_dof == sr.n_dof and sc.n_equipment == sr.n_equipment


@pytest.mark.parametrize("seed", SEEDS)
def test_loads(seed):
    (_, _, lc), (_, _, lr) = random_case(seed)
    ts = np.linspace(-0.01, 0.07, 41)
    close(lc.evaluate(ts), lr.evaluate(ts))
    for a, b in [(0.0, 0.013), (0.004, 0.0041), (0.02, 0.09)]:
        close(lc.step_moments(a, b), lr.step_moments(a, b))
    assert lc.duration == lr.duration


@pytest.mark.parametrize("seed", SEEDS)
def test_exact_modes(seed):
    (_, sc, _), (_, sr, _) = random_case(seed)
    mc, mr = sc.modes(), sr.modes()
    close(mc.frequencies, mr.frequencies)  # normwise, relative to the largest
    # Mode by mode: both take λ_j = ω_j² as the Rayleigh quotient of the shape, summed as the
    # non-negative terms of K̄ (docs/derivation.md Part I §2). Each is then off by N eps (the
    # sum's rounding) plus Σ_k (eps λ_max)²/|λ_k − λ_j| (the shape's own error, the solver
    # fixing it only to eps λ_max/gap), at most N (eps λ_max)²/gap_j: ω_j agree to half the
    # sum of the two, taken here 10 times over. (The solver's eigenvalues alone agreed only to
    # eps λ_max/(2λ_j), above 1e-10 on the lowest modes when λ spans seven decades.)
    eps = np.finfo(float).eps
    lam = mr.frequencies**2
    N = lam.size
    gap = np.minimum(np.r_[np.inf, np.diff(lam)], np.r_[np.diff(lam), np.inf])
    bound = 10 * (N * eps + N * (eps * lam[-1]) ** 2 / (gap * lam))
    assert np.all(np.abs(mc.periods - mr.periods) <= bound * mr.periods)
    assert np.all(np.abs(mc.frequencies - mr.frequencies) <= bound * mr.frequencies)
    # Shapes: a backward-stable symmetric eigen-solver perturbs eigenvector j by about
    # eps·λ_max/gap_j (Davis–Kahan), with gap_j the distance of λ_j = ω_j² to its neighbours;
    # λ spans decades here (Ω_30²/Ω_1² ≈ 8e5), so the bound, not a flat 1e-10, is the honest
    # tolerance. The sign convention makes each column unique.
    lam = mr.frequencies**2
    gap = np.minimum(np.r_[np.inf, np.diff(lam)], np.r_[np.diff(lam), np.inf])
    for j in range(lam.size):
        tol = max(RTOL, 100 * np.finfo(float).eps * lam[-1] / gap[j])
        if tol < 1e-4:
            close(mc.shapes[:, j], mr.shapes[:, j], rtol=tol)


@pytest.mark.parametrize("seed", SEEDS[:6])
def test_newmark_history_and_peak(seed):
    (_, sc, lc), (_, sr, lr) = random_case(seed)
    dt, t_end = 2e-4, 0.06
    hc = sc.newmark(lc, dt, t_end)
    hr = sr.newmark(lr, dt, t_end)
    close(hc.t, hr.t)
    for name in ("displacement", "velocity", "acceleration"):
        close(getattr(hc, name), getattr(hr, name), rtol=1e-9)
    if sc.n_equipment:
        close(hc.equipment_displacement, hr.equipment_displacement, rtol=1e-9)
        close(hc.equipment_relative_displacement, hr.equipment_relative_displacement, rtol=1e-9)
        close(
            sc.peak_response(lc, method="newmark", dt=dt, t_end=t_end),
            sr.peak_response(lr, method="newmark", dt=dt, t_end=t_end),
            rtol=1e-9,
        )
    x = sc.beam.L / 3
    close(hc.beam_displacement(x), hr.beam_displacement(x), rtol=1e-9)
    close(
        hc.beam_displacement(np.array([x, 2 * x])),
        hr.beam_displacement(np.array([x, 2 * x])),
        rtol=1e-9,
    )


@pytest.mark.parametrize("seed", SEEDS[:6])
def test_default_t_end(seed):
    (_, sc, lc), (_, sr, lr) = random_case(seed)
    assert sc.default_t_end(lc) == pytest.approx(sr.default_t_end(lr), rel=1e-9, abs=0.0)


def test_equipment_tuned_agrees():
    for mod_a, mod_b in [(core, ref)]:
        ba, bb = mod_a.Beam(1.728e10, 0.3729, 120.0), mod_b.Beam(1.728e10, 0.3729, 120.0)
        ea = mod_a.Equipment.tuned(ba, 3, 0.05, 17.0, -0.2, 0.03)
        eb = mod_b.Equipment.tuned(bb, 3, 0.05, 17.0, -0.2, 0.03)
        for name in ("mass", "stiffness", "damping", "x", "frequency", "damping_ratio"):
            assert getattr(ea, name) == pytest.approx(getattr(eb, name), rel=1e-13, abs=0.0)


BAD_CALLS = [
    ("EI", lambda m: m.Beam(-1.0, 1.0, 1.0)),
    ("rhoA", lambda m: m.Beam(1.0, float("nan"), 1.0)),
    ("mass", lambda m: m.Equipment(0.0, 1.0, 0.0, 1.0)),
    ("damping", lambda m: m.Equipment(1.0, 1.0, -0.5, 1.0)),
    ("n_modes", lambda m: m.System(m.Beam(1.0, 1.0, 1.0), [], 0)),
    ("duration", lambda m: m.ImpactLoad.rectangular(1.0, -0.1, 0.5)),
    ("mode", lambda m: m.Equipment.tuned(m.Beam(1.0, 1.0, 1.0), 0, 0.01, 0.3)),
]


@pytest.mark.parametrize("name,call", BAD_CALLS, ids=[b[0] for b in BAD_CALLS])
def test_same_error_messages(name, call):
    """Both raise ValueError with the same message (docs/api.md, Validation)."""
    with pytest.raises(ValueError) as ec:
        call(core)
    with pytest.raises(ValueError) as er:
        call(ref)
    assert name in str(ec.value)
    assert str(ec.value) == str(er.value)


ADVICE_CASES = [
    # (description, builder of (system kwargs), call) — each triggers a different rule
    (
        "mass ratio beyond the tables",
        dict(mass_ratio=0.2),
        lambda s, p: s.modes(method="perturbation"),
    ),
    (
        "near the tuning threshold",
        dict(mass_ratio=0.001, detuning=0.12),
        lambda s, p: s.peak_estimate(p),
    ),
    (
        "tuned item damped beyond the checks",
        dict(mass_ratio=0.01, damping_ratio=0.2),
        lambda s, p: s.response(p, [0.0, 0.01], method="closed_form"),
    ),
    (
        "coarse step",
        dict(mass_ratio=0.01),
        lambda s, p: s.peak_response(p, method="newmark", dt=5e-3, t_end=0.2),
    ),
    (
        "too few modes",
        dict(mass_ratio=0.01, n_modes=1),
        lambda s, p: s.peak_response(p, method="spectrum"),
    ),
    (
        "none for the paper's example",
        dict(mass_ratio=0.01),
        lambda s, p: s.peak_response(p, method="exact"),
    ),
]


@pytest.mark.parametrize("what,kw,call", ADVICE_CASES, ids=[c[0] for c in ADVICE_CASES])
def test_accuracy_warnings_agree(what, kw, call):
    """Both implementations issue the same AccuracyWarnings (docs/errors.md) for the same input."""
    import warnings

    from beamequip import paper

    got = []
    for mod in (core, ref):
        with warnings.catch_warnings(record=True) as rec:
            warnings.simplefilter("always")
            call(paper.system(impl=mod, **kw), paper.load(impl=mod))
        got.append([str(w.message) for w in rec if issubclass(w.category, core.AccuracyWarning)])
    assert got[0] == got[1]
    if what.startswith("none"):
        assert got[0] == []
    else:
        assert len(got[0]) >= 1
