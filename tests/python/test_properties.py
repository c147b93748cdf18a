"""Property-based tests of issue 7 (hypothesis), over random valid systems.

Seven properties, each a test; the per-implementation ones run once on the NumPy
reference and once on the C++ core (the session-scoped ``impl`` fixture of
``conftest.py``, which hypothesis accepts; the core is skipped when not built):

1. exact modes: Φᵀ M̄ Φ = I and Φᵀ K̄ Φ = diag(ω²), ascending, sign convention;
2. the core and the reference agree (matrices, modes, Newmark and exact peaks);
3. undamped Newmark conserves ½vᵀM̄v + ½uᵀK̄u in free vibration;
4. the exact propagator and Newmark converge to each other at second order in dt;
5. the perturbation frequency error shrinks with the mass ratio (O(γ));
6. the response is linear in the load amplitude and invariant under mirroring the beam;
7. results do not depend on the order in which the items are listed (exact modes, peaks,
   and the perturbation modes).

Two more tests pin down bugs these properties found (both fixed):

* ``test_exact_propagators_agree_at_an_exceptional_point`` (core): the exact propagator
  lost accuracy (1e-7..2e-6) where a damped tuned pair's two poles coalesce; it now falls
  back to the dense exponential when rcond(V) < 1e-4;
* ``test_perturbation_does_not_depend_on_the_order_of_identical_items`` (core and
  reference): with an item listed twice, whether ``modes(method="perturbation")`` split
  the degenerate pair at second order depended on the order of the items; an exactly
  degenerate pair is now always grouped.

The reference's ``System`` has neither ``response`` nor ``peak_response(method="exact")``
(the core has both); for the reference the exact propagator is taken from
``beamequip.reference.exact`` instead (:func:`exact_history`, :func:`exact_peak`).

Random systems: a beam (L, ρA and its fundamental Ω_1 drawn, EI derived, so that
time windows can be sized in periods T_1 = 2π/Ω_1); 0–4 items, each plain
``Equipment(mass, stiffness, damping, x)`` (x anywhere in [0, L], supports
included) or ``Equipment.tuned(beam, mode, mass_ratio, x, detuning, damping_ratio)``
(x inside a half-wave of the mode, |sin| >= sin(0.1π)); 1–12 beam modes; a
rectangular, half-sine, triangular or sampled load anywhere in [0, L].

Reproducibility: the profile ``beamequip-ci`` (registered below, used explicitly by
every test, not loaded globally) is derandomized and has no example database, so a
CI run replays the same examples every time. ``BEAMEQUIP_HYPOTHESIS_PROFILE=beamequip-deep``
draws fresh random examples, and ``BEAMEQUIP_HYPOTHESIS_SCALE=k`` multiplies every
test's example count by k, for a longer local hunt.

Tolerances are normwise (relative to the largest entry of the compared quantity)
unless stated, and each one says where it comes from.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, replace
from types import ModuleType
from typing import Any

import numpy as np
from hypothesis import HealthCheck, Phase, assume, event, example, given, note, settings
from hypothesis import strategies as st

import beamequip.reference as ref
from beamequip.reference import exact as _ref_exact

EPS = float(np.finfo(np.float64).eps)

# ------------------------------------------------------------------ settings
# no "explain" phase: it reruns a failing example hundreds of times (a minute for the
# reference Newmark) to report covered lines; the shrunk example is enough
_PHASES = (Phase.explicit, Phase.reuse, Phase.generate, Phase.target, Phase.shrink)
settings.register_profile(
    "beamequip-ci",
    derandomize=True,  # the same examples on every run: reproducible CI
    database=None,  # nothing read from or written to .hypothesis/
    deadline=None,  # the reference Newmark is slow (~30 us/step); no per-example deadline
    print_blob=True,
    phases=_PHASES,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.register_profile(
    "beamequip-deep",
    derandomize=False,
    database=None,
    deadline=None,
    print_blob=True,
    phases=_PHASES,
    suppress_health_check=[HealthCheck.too_slow],
)
_PROFILE = os.environ.get("BEAMEQUIP_HYPOTHESIS_PROFILE", "beamequip-ci")
_SCALE = max(1, int(os.environ.get("BEAMEQUIP_HYPOTHESIS_SCALE", "1")))


def props(max_examples: int) -> settings:
    """The file's profile with a per-test example count (sized for ~60 s in all)."""
    return settings(settings.get_profile(_PROFILE), max_examples=max_examples * _SCALE)


# ------------------------------------------------------------------ specs
@dataclass(frozen=True)
class BeamSpec:
    L: float
    rhoA: float
    omega1: float
    ei: float = 0.0  # EI exactly, for explicit examples (then omega1 must match it)

    @property
    def EI(self) -> float:
        # Omega_1 = (pi/L)^2 sqrt(EI/rhoA)  =>  EI = rhoA (Omega_1 L^2/pi^2)^2
        return self.ei or self.rhoA * (self.omega1 * self.L**2 / math.pi**2) ** 2

    @staticmethod
    def exact(EI: float, rhoA: float, L: float) -> BeamSpec:
        return BeamSpec(L, rhoA, (math.pi / L) ** 2 * math.sqrt(EI / rhoA), EI)

    @property
    def T1(self) -> float:
        return 2.0 * math.pi / self.omega1


@dataclass(frozen=True)
class ItemSpec:
    kind: str  # "plain" or "tuned"
    # plain: mass = mass_frac rhoA L, omega = freq_ratio Omega_1, damping ratio xi, x = s L
    mass_frac: float = 0.0
    freq_ratio: float = 0.0
    s: float = 0.0
    # tuned: Equipment.tuned(beam, mode, gamma, x, alpha, xi), x = L (half + u)/mode
    mode: int = 0
    gamma: float = 0.0
    half: int = 0
    u: float = 0.0
    alpha: float = 0.0
    xi: float = 0.0


@dataclass(frozen=True)
class LoadSpec:
    kind: str  # rectangular, half_sine, triangular, sampled
    amplitude: float
    duration_T1: float  # duration (= t_last) in periods T_1
    s: float  # x_p = s L
    n_segments: int = 256
    t_frac: tuple[float, ...] = ()  # sampled: knot times / duration
    p_frac: tuple[float, ...] = ()  # sampled: knot values / amplitude


@dataclass(frozen=True)
class Case:
    beam: BeamSpec
    items: tuple[ItemSpec, ...]
    n_modes: int
    zeta_b: float
    load: LoadSpec
    window_T1: float  # free vibration after the load, in periods T_1


# ------------------------------------------------------------------ strategies
def _log_uniform(lo_exp: float, hi_exp: float) -> st.SearchStrategy[float]:
    return st.floats(lo_exp, hi_exp).map(lambda e: 10.0**e)


def positions(interior: bool = False) -> st.SearchStrategy[float]:
    """x/L: the supports exactly, or a point at least 1e-6 L inside the beam.

    (Not 1e-167 L: a load there gives φ(x_p) ~ 1e-167 and energies that underflow.)
    """
    if interior:
        return st.floats(0.05, 0.95)
    return st.one_of(st.sampled_from((0.0, 1.0)), st.floats(1e-6, 1.0 - 1e-6))


def beams() -> st.SearchStrategy[BeamSpec]:
    return st.builds(
        BeamSpec,
        L=st.floats(50.0, 300.0),
        rhoA=_log_uniform(-1.0, 0.5),
        omega1=st.floats(50.0, 500.0),
    )


@st.composite
def items(
    draw: Any, n_modes: int, damped: bool, max_tuned_mode: int, max_freq_ratio: float
) -> ItemSpec:
    xi = draw(st.one_of(st.just(0.0), st.floats(0.0, 0.05))) if damped else 0.0
    if draw(st.booleans()):
        return ItemSpec(
            "plain",
            mass_frac=draw(_log_uniform(-3.0, -0.7)),
            freq_ratio=draw(_log_uniform(-0.5, math.log10(max_freq_ratio))),
            s=draw(positions()),  # supports included: a decoupled item
            xi=xi,
        )
    mode = draw(st.integers(1, min(n_modes, max_tuned_mode)))
    return ItemSpec(
        "tuned",
        mode=mode,
        gamma=draw(_log_uniform(-3.0, -1.0)),
        half=draw(st.integers(0, mode - 1)),
        u=draw(st.floats(0.1, 0.9)),  # |sin(l pi x/L)| >= sin(0.1 pi): mass <= 5.3 gamma rhoA L
        alpha=draw(st.floats(-0.3, 0.3)),
        xi=xi,
    )


LOAD_KINDS = ("rectangular", "half_sine", "triangular", "sampled")


@st.composite
def loads(
    draw: Any,
    interior: bool = False,
    min_duration_T1: float = 0.01,
    t0_zero: bool = False,
    min_gap: float = 0.1,
) -> LoadSpec:
    kind = draw(st.sampled_from(LOAD_KINDS))
    amplitude = draw(st.sampled_from((-1.0, 1.0))) * draw(_log_uniform(-1.0, 4.0))
    duration = draw(_log_uniform(math.log10(min_duration_T1), 0.0))
    s = draw(positions(interior))
    n_segments = draw(st.integers(4, 64)) if kind == "half_sine" else 256
    t_frac: tuple[float, ...] = ()
    p_frac: tuple[float, ...] = ()
    if kind == "sampled":
        k = draw(st.integers(2, 6))
        t0 = 0.0 if t0_zero else draw(st.one_of(st.just(0.0), st.floats(0.0, 0.3)))
        gaps = draw(st.lists(st.floats(min_gap, 1.0), min_size=k - 1, max_size=k - 1))
        cum = np.concatenate(([0.0], np.cumsum(gaps)))
        t = t0 + (1.0 - t0) * cum / cum[-1]
        t[-1] = 1.0
        t_frac = tuple(float(v) for v in t)
        # values below 1e-6 snapped to 0 (a load of 1e-300 only exercises underflow)
        value = st.floats(-1.0, 1.0).map(lambda v: v if abs(v) >= 1e-6 else 0.0)
        p_frac = tuple(draw(st.lists(value, min_size=k, max_size=k)))
    return LoadSpec(kind, amplitude, duration, s, n_segments, t_frac, p_frac)


@st.composite
def cases(
    draw: Any,
    max_items: int = 4,
    min_items: int = 0,
    max_modes: int = 12,
    damped: bool = True,
    max_tuned_mode: int = 6,
    max_freq_ratio: float = 16.0,
    interior_load: bool = False,
    min_duration_T1: float = 0.01,
    sampled_t0_zero: bool = False,
    sampled_min_gap: float = 0.1,
) -> Case:
    beam = draw(beams())
    n_modes = draw(st.integers(1, max_modes))
    its = draw(
        st.lists(
            items(n_modes, damped, max_tuned_mode, max_freq_ratio),
            min_size=min_items,
            max_size=max_items,
        )
    )
    zeta_b = draw(st.one_of(st.just(0.0), st.floats(0.0, 0.02))) if damped else 0.0
    load = draw(loads(interior_load, min_duration_T1, sampled_t0_zero, sampled_min_gap))
    window = draw(st.floats(0.5, 2.0))
    return Case(beam, tuple(its), n_modes, zeta_b, load, window)


# ------------------------------------------------------------------ builders
def build_beam(mod: ModuleType, b: BeamSpec) -> Any:
    return mod.Beam(b.EI, b.rhoA, b.L)


def build_item(mod: ModuleType, beam: Any, b: BeamSpec, it: ItemSpec) -> Any:
    if it.kind == "plain":
        mass = it.mass_frac * b.rhoA * b.L
        omega = it.freq_ratio * b.omega1
        return mod.Equipment(
            mass, mass * omega**2, 2.0 * it.xi * mass * omega, min(it.s * b.L, b.L)
        )
    x = b.L * (it.half + it.u) / it.mode
    return mod.Equipment.tuned(beam, it.mode, it.gamma, x, it.alpha, it.xi)


def build_load(mod: ModuleType, case: Case, scale: float = 1.0, mirror: bool = False) -> Any:
    ld, b = case.load, case.beam
    x = min(ld.s * b.L, b.L)
    if mirror:
        x = b.L - x
    A = scale * ld.amplitude
    td = ld.duration_T1 * b.T1
    if ld.kind == "rectangular":
        return mod.ImpactLoad.rectangular(A, td, x)
    if ld.kind == "half_sine":
        return mod.ImpactLoad.half_sine(A, td, x, ld.n_segments)
    if ld.kind == "triangular":
        return mod.ImpactLoad.triangular(A, td, x)
    t = np.asarray(ld.t_frac) * td
    p = (np.asarray(ld.p_frac) * ld.amplitude) * scale
    return mod.ImpactLoad.sampled(t, p, x)


def build(mod: ModuleType, case: Case) -> tuple[Any, list[Any], Any, Any]:
    """(beam, items, system, load) in implementation ``mod``."""
    beam = build_beam(mod, case.beam)
    eq = [build_item(mod, beam, case.beam, it) for it in case.items]
    system = mod.System(beam, eq, case.n_modes, case.zeta_b)
    return beam, eq, system, build_load(mod, case)


def grid(case: Case, load: Any, n_steps: int) -> tuple[float, float]:
    """(dt, t_end): the load plus ``window_T1`` periods of free vibration, n_steps steps."""
    t_end = float(load.duration) + case.window_T1 * case.beam.T1
    return t_end / n_steps, t_end


def disp_scale(case: Case) -> float:
    """A size of the response: U = |p|_max φ_max min(t_d, 1/Ω_1)/Ω_1, times max(1, φ_max).

    U is the modal displacement of a pulse of height |p|_max and duration t_d in the
    lowest beam mode (impulse-like for t_d < 1/Ω_1, quasi-static beyond); φ_max U is the
    physical deflection; the larger of the two covers Y = (u, U). Used for absolute
    floors: a load or item at a support gives a response of ~eps φ_max (sin(iπ) != 0 in
    floating point), which relative comparisons would otherwise chase.
    """
    ld, b = case.load, case.beam
    p_max = abs(ld.amplitude) * (max(abs(v) for v in ld.p_frac) if ld.p_frac else 1.0)
    phi_max = math.sqrt(2.0 / (b.rhoA * b.L))
    td = ld.duration_T1 * b.T1
    return p_max * phi_max * min(td, 1.0 / b.omega1) / b.omega1 * max(1.0, phi_max)


# 1e-10 of the physical scale: an eps-level coupling (φ_i(L) = sin(iπ) ~ 1e-16 φ_max) driven
# at resonance for ω t ~ 1e2 rad responds at ~1e-14 of the scale, and two correct codes may
# give it or 0; 1e-10 is 1e4 above that and 10x below the 1e-9 relative tolerances
FLOOR = 1e-10


# ------------------------------------------------------------------ helpers
def assert_close(actual: Any, desired: Any, rtol: float, what: str, atol: float = 0.0) -> None:
    """max |a - d| <= rtol max |d| + atol (normwise)."""
    a = np.asarray(actual, dtype=np.float64)
    d = np.asarray(desired, dtype=np.float64)
    assert a.shape == d.shape, f"{what}: shape {a.shape} != {d.shape}"
    if a.size == 0:
        return
    err = float(np.max(np.abs(a - d)))
    scale = float(np.max(np.abs(d)))
    assert err <= rtol * scale + atol, (
        f"{what}: max |diff| = {err:.3e} > {rtol:.1e} * {scale:.3e} + {atol:.1e}"
        f" (relative {err / scale if scale else math.inf:.3e})"
    )


def backward_tol(system: Any, lam_max: float) -> float:
    """Backward error of a symmetric eigen-solver, ~ c N eps ||A||_2 with c ~ 10: 10 N eps λ_max."""
    return 10.0 * system.n_dof * EPS * lam_max


def compare_shapes(
    Phi_a: np.ndarray, Phi_b: np.ndarray, M: np.ndarray, lam: np.ndarray, dA: float, what: str
) -> None:
    """Columns of two shape matrices agree to the Davis–Kahan bound dA/gap_j.

    The columns are compared in the orthonormal coordinates v = M̄^{1/2} φ. A perturbation
    of size dA (in norm) of the symmetric matrix M̄^{-1/2} K̄ M̄^{-1/2} moves eigenvector j by
    at most ~ dA/gap_j (gap_j: distance from λ_j to the rest of the spectrum); modes with
    dA/gap_j > 1e-4 are (nearly) degenerate and their individual vectors are not
    well-defined, so they are not compared. The sign convention (largest |v| entry
    positive) is order-dependent on ties, so a column may flip sign when its two
    largest |v| entries are equal within that bound.
    """
    sq = np.sqrt(np.diag(M))
    Va = sq[:, None] * Phi_a
    Vb = sq[:, None] * Phi_b
    N = lam.size
    for j in range(N):
        others = np.delete(lam, j)
        gap = float(np.min(np.abs(others - lam[j]))) if N > 1 else math.inf
        tol = dA / gap if gap > 0 else math.inf
        if tol > 1e-4:
            continue
        a, b = Va[:, j], Vb[:, j]
        top = np.sort(np.abs(b))[::-1]
        tie = N > 1 and top[0] - top[1] <= 4.0 * tol + 1e-12
        err = float(np.max(np.abs(a - b)))
        if tie:
            err = min(err, float(np.max(np.abs(a + b))))
        assert err <= 4.0 * tol + 1e-13, (
            f"{what}: mode {j}: |dv| = {err:.3e} > 4 dA/gap = {4 * tol:.3e}"
        )


def exact_history(mod: ModuleType, system: Any, load: Any, t: np.ndarray) -> Any:
    """``system.response(load, t, method="exact")``.

    The reference's ``System`` has no ``response`` method (yet: docs/api.md lists it for
    issue 4, the core has it); its exact propagator is
    :func:`beamequip.reference.exact.exact_response`, used instead for the reference only.
    """
    if hasattr(system, "response"):
        return system.response(load, t, method="exact")
    assert mod is ref, "the core must have System.response"
    return _ref_exact.exact_response(system, load, t)


def exact_peak(mod: ModuleType, system: Any, load: Any, dt: float, t_end: float) -> np.ndarray:
    """``system.peak_response(load, method="exact", dt, t_end)`` (reference: exact.exact_peak)."""
    try:
        return np.asarray(system.peak_response(load, method="exact", dt=dt, t_end=t_end))
    except ValueError as exc:
        # the reference System does not list "exact" among its peak methods (yet)
        if mod is not ref or "method" not in str(exc):
            raise
        return np.asarray(_ref_exact.exact_peak(system, load, dt, t_end))


def describe(case: Case) -> None:
    note(f"case = {case!r}")


# ================================================================== 1. exact modes
@props(200)
@given(case=cases())
def test_exact_modes_are_M_orthonormal_and_diagonalize_K(impl, case):
    """Φᵀ M̄ Φ = I and Φᵀ K̄ Φ = diag(ω²); ω ascending, > 0; periods; sign convention."""
    describe(case)
    _, _, s, _ = build(impl, case)
    mr = s.modes()
    w = np.asarray(mr.frequencies)
    Phi = np.asarray(mr.shapes)
    M, K = np.asarray(s.M), np.asarray(s.K)
    N = s.n_dof
    assert w.shape == (N,) and Phi.shape == (N, N)
    assert mr.method == "exact" and list(mr.tuned_pairs) == []
    assert np.all(w > 0.0) and np.all(np.diff(w) >= 0.0)
    # periods = 2 pi/frequencies: one division, an ulp or two
    np.testing.assert_allclose(mr.periods, 2.0 * math.pi / w, rtol=4 * EPS)
    lam = w * w
    # Φ = M̄^{-1/2} V with V orthonormal to the eigen-solver's ~N eps, one scaling each side
    assert_close(Phi.T @ M @ Phi, np.eye(N), 10.0 * N * EPS, "Phi^T M Phi - I", atol=0.0)
    # backward error of the symmetric eigen-solver, normwise: ~ c N eps λ_max (c ~ 10)
    R = Phi.T @ K @ Phi - np.diag(lam)
    err = float(np.max(np.abs(R)))
    assert err <= backward_tol(s, lam[-1]), (
        f"Phi^T K Phi - diag(w^2): {err:.3e} vs λ_max {lam[-1]:.3e}"
    )
    # sign convention: the entry of largest |M̄^{1/2} φ| is positive (ties within 1e-12 rel.
    # resolved by index; a column whose two largest entries are this close is not checked)
    V = np.sqrt(np.diag(M))[:, None] * Phi
    for j in range(N):
        a = np.abs(V[:, j])
        top = np.sort(a)[::-1]
        if N > 1 and top[0] - top[1] <= 1e-8 * top[0]:
            continue
        assert V[int(np.argmax(a)), j] > 0.0, f"mode {j}: largest entry negative"


# ================================================================== 2. core vs reference
@props(100)
@given(case=cases())
def test_core_and_reference_agree(core, case):
    """Same matrices, frequencies, shapes, Newmark peaks and exact peaks from both."""
    describe(case)
    _, _, sc, lc = build(core, case)
    _, _, sr, lr = build(ref, case)
    fl = FLOOR * disp_scale(case)
    # same formulas in double precision: a few ulps of the largest entry
    for name in ("M", "C", "K"):
        assert_close(getattr(sc, name), getattr(sr, name), 64 * EPS, name, atol=1e-300)
    mc, mr = sc.modes(), sr.modes()
    # the brief's normwise 1e-10: both solvers are backward stable (10 N eps λ_max each),
    # which moves ω by < 1e-10 ω_max for the spread ω_max/ω_min < 1e4 of these systems
    assert_close(mc.frequencies, mr.frequencies, 1e-10, "frequencies")
    lam = np.asarray(mr.frequencies) ** 2
    compare_shapes(
        mc.shapes, mr.shapes, np.asarray(sr.M), lam, 2 * backward_tol(sr, lam[-1]), "shapes"
    )
    dt, t_end = grid(case, lr, 1500)
    pc = sc.peak_response(lc, dt=dt, t_end=t_end)
    pr = sr.peak_response(lr, dt=dt, t_end=t_end)
    # step-by-step identical algorithm: round-off of ~n_steps eps κ(Keff) < 1e-11; 1e-9 leaves
    # room for Eigen's vs NumPy's summation order in 1500 steps
    assert_close(pc, pr, 1e-9, "Newmark peak", atol=fl)
    # two different exact propagators (core: complex modes of the state matrix, dense expm
    # when their basis is ill-conditioned; reference: Padé expm of the augmented matrix,
    # 1e-13 from SciPy's): round-off times the conditioning κ(V) of the core's modal basis,
    # < 1e4 for these lightly damped, non-defective systems: 1e-8 (but see the
    # exceptional-point test below)
    ec = exact_peak(core, sc, lc, dt, t_end)
    er = exact_peak(ref, sr, lr, dt, t_end)
    assert_close(ec, er, 1e-8, "exact peak", atol=fl)
    if len(set(case.items)) < len(case.items):
        # exact duplicates: see test_perturbation_does_not_depend_on_the_order_of_identical_items
        note("duplicate items: perturbation comparison skipped")
        return
    compare_perturbation(sc, sr)


def compare_perturbation(sc: Any, sr: Any) -> None:
    """modes(method="perturbation") of the core and the reference: same result or same error.

    The core's solver is a line-by-line port of the reference's (perturbation.py): the
    frequencies agree to round-off, 1e-10 normwise as for the exact modes, and the tuned
    pairs and clusters are the same; a system the method refuses gets the same ValueError
    (same parameter, same value: docs/api.md's identical wording).
    """
    out = []
    for s in (sc, sr):
        try:
            out.append(s.modes(method="perturbation"))
        except ValueError as exc:
            out.append(exc)
    pc, pr = out
    if isinstance(pc, ValueError) or isinstance(pr, ValueError):
        assert isinstance(pc, ValueError) and isinstance(pr, ValueError), (
            f"core: {pc!r}; reference: {pr!r}"
        )
        assert str(pc) == str(pr), f"messages differ: core {pc}; reference {pr}"
        return
    assert pc.method == pr.method == "perturbation"
    assert_close(pc.frequencies, pr.frequencies, 1e-10, "perturbation frequencies")
    assert [(p.item, p.mode) for p in pc.tuned_pairs] == [(p.item, p.mode) for p in pr.tuned_pairs]
    assert [(tuple(c.items), tuple(c.modes)) for c in pc.clusters] == [
        (tuple(c.items), tuple(c.modes)) for c in pr.clusters
    ]


# ================================================================== 2b. exceptional point
@dataclass(frozen=True)
class EPCase:
    beam: BeamSpec
    gamma: float
    u: float  # x = u L
    d_alpha: float  # relative offsets from the exceptional point
    d_xi: float
    load: LoadSpec


def ep_item(impl: ModuleType, beam: Any, c: EPCase) -> Any:
    """An item on mode 1 at its exceptional point, for one beam mode (n_modes = 1).

    Primary Ω_1 with modal mass 1, absorber of mass ratio γ = m φ_1(x)²: the two damped
    poles coalesce (the state matrix is defective) at ω/Ω_1 = 1/(1 + γ), i.e.
    α = -γ/(1 + γ/2), and ξ = (γ/(1 + γ))^{1/2} (checked numerically: the pole gap is
    minimal there). That is Den Hartog's optimal tuning with about 1.6 times his optimal
    damping: a realistic absorber design, not a contrived one.
    """
    alpha = -c.gamma / (1.0 + 0.5 * c.gamma) * (1.0 + c.d_alpha)
    xi = math.sqrt(c.gamma / (1.0 + c.gamma)) * (1.0 + c.d_xi)
    return impl.Equipment.tuned(beam, 1, c.gamma, c.u * c.beam.L, alpha, xi)


_OFFSETS = st.one_of(
    st.just(0.0),
    st.sampled_from((-1.0, 1.0)).flatmap(
        lambda sg: _log_uniform(-12.0, -9.0).map(lambda v: sg * v)
    ),
)


@st.composite
def ep_cases(draw: Any) -> EPCase:
    return EPCase(
        draw(beams()),
        draw(_log_uniform(-3.0, -1.0)),
        draw(st.floats(0.1, 0.9)),
        draw(_OFFSETS),
        draw(_OFFSETS),
        draw(loads(interior=True)),
    )


# the paper's beam, γ = 0.001 at L/4, a half-sine of 1000 lb for 0.023 T_1 at L/3
_EP_EXAMPLE = EPCase(
    BeamSpec(L=120.0, rhoA=0.3729, omega1=147.54107066),
    0.001,
    0.25,
    0.0,
    0.0,
    LoadSpec("half_sine", 1000.0, 0.0235, 1.0 / 3.0, 256),
)


@props(20)
@example(c=_EP_EXAMPLE)
@given(c=ep_cases())
def test_exact_propagators_agree_at_an_exceptional_point(core, c):
    """A damped tuned pair at (or 1e-12..1e-9 from) its exceptional point, n_modes = 1.

    The response e^{At} is a smooth function of the system even where A is defective, and
    the reference's Padé expm (backward stable whatever the eigenvectors) agrees with
    SciPy's to 1e-13 there; an exact propagator must match it to round-off: 1e-9 normwise
    (histories and peaks).
    """
    note(f"{c!r}")
    res = []
    for mod in (core, ref):
        beam = build_beam(mod, c.beam)
        s = mod.System(beam, [ep_item(mod, beam, c)], 1)
        case = Case(c.beam, (), 1, 0.0, c.load, 2.0)
        load = build_load(mod, case)
        dt, t_end = grid(case, load, 1000)
        t = np.arange(1001) * dt
        res.append(
            (
                np.asarray(exact_history(mod, s, load, t).displacement),
                exact_peak(mod, s, load, dt, t_end),
            )
        )
    fl = FLOOR * disp_scale(Case(c.beam, (), 1, 0.0, c.load, 2.0))
    assert_close(res[0][0], res[1][0], 1e-9, "exact history at the exceptional point", atol=fl)
    assert_close(res[0][1], res[1][1], 1e-9, "exact peak at the exceptional point", atol=fl)


# ================================================================== 3. energy
@props(60)
@given(case=cases(damped=False))
def test_undamped_newmark_conserves_energy_in_free_vibration(impl, case):
    """E_k = ½vᵀM̄v + ½uᵀK̄u is constant for t_k >= t_last + dt (average acceleration).

    With β = 1/4, γ = 1/2 and C̄ = 0, u' - u = dt (v + v')/2 and M̄(v' - v) = -dt K̄(u + u')/2
    once the load is zero, so E' - E = ½(v'+v)ᵀM̄(v'-v) + ½(u'+u)ᵀK̄(u'-u) = 0 exactly; the
    step after the last knot starts from an acceleration consistent with p = 0 (the jump).
    """
    describe(case)
    _, _, s, load = build(impl, case)
    dt, t_end = grid(case, load, 1500)
    h = s.newmark(load, dt, t_end)
    t = np.asarray(h.t)
    free = t >= float(load.duration) + dt
    assert free.sum() >= 2
    u = np.asarray(h.displacement)[free]
    v = np.asarray(h.velocity)[free]
    M, K = np.asarray(s.M), np.asarray(s.K)
    E = 0.5 * np.einsum("ki,ij,kj->k", v, M, v) + 0.5 * np.einsum("ki,ij,kj->k", u, K, u)
    E_max = float(E.max())
    if E_max == 0.0:  # load at a support: nothing moves
        assert not np.any(u) and not np.any(v)
        return
    drift = float(E.max() - E.min()) / E_max
    # each step's solve with Keff (κ <= 1 + λ_max dt²/4) errs by ~κ eps; <= 1500 steps
    # accumulate < 1e-11 relative; 1e-9 is the brief's bound
    assert drift <= 1e-9, f"energy drift {drift:.3e}"


# ================================================================== 4. exact vs Newmark
@props(40)
@given(
    case=cases(
        max_modes=4,
        max_tuned_mode=4,
        max_freq_ratio=5.0,
        interior_load=True,
        min_duration_T1=0.05,
        sampled_t0_zero=True,
        sampled_min_gap=0.5,
    )
)
def test_newmark_converges_to_the_exact_propagator_at_second_order(impl, case):
    """e(dt) = max_k |Y_newmark(t_k) - Y_exact(t_k)|: e(dt/2)/e(dt) in [0.2, 0.35].

    The step is sized so that every mode and the load are in the asymptotic regime:
    ω_max dt <= 0.3, the accumulated Newmark phase error ω_max t_end (ω_max dt)²/12 <= 0.5
    rad (the average-acceleration period error is (ω dt)²/12), and dt <= τ/4 for the
    load's time scale τ (t_d for a rectangle, t_d/2 for a triangle or half-sine, the
    shortest knot gap of a sampled load). Then e(dt) = c dt² (1 + O((ω dt)²));
    the fine grid contains the coarse one, so its max is >= the coarse max, to
    O((ω dt)²): the ratio lies in [0.25 (1 - 0.2), 0.25 (1 + 0.4)] = [0.2, 0.35].

    The load's jumps (t_0 = 0 and t_last) are put on both grids (dt = t_last/k). A jump
    strictly inside a step leaves a local error O(dt²) whose constant depends on where
    in the step it falls, which changes when dt is halved: measured ratios 1/3..1/16
    for a rectangular pulse, still second order but not "a quarter". Interior knots
    (kinks: continuous p) are anywhere; moment matching makes them O(dt³) locally.
    Unresolved loads are pre-asymptotic: a triangle of t_d = 0.01 T_1 stepped with dt = t_d
    and t_d/2 gives e(dt/2)/e(dt) = 1.25 (the error inside the pulse, O(p dt²), is only
    sampled by the finer grid), then exactly 1/4 from dt = t_d/2 on.

    Also: ``peak_response(method="exact")`` equals the peak of ``response(method="exact")``
    on the same grid, and differs from the Newmark peak by at most e(dt).
    """
    describe(case)
    _, _, s, load = build(impl, case)
    T1 = case.beam.T1
    td = float(load.duration)
    w_max = float(s.modes().frequencies[-1])
    theta = w_max * (td + T1)
    wdt = min(0.3, math.sqrt(12.0 * 0.5 / theta))
    if case.load.kind == "rectangular":
        tau = td
    elif case.load.kind == "sampled":
        tau = td * float(np.min(np.diff(case.load.t_frac)))
    else:
        tau = td / 2.0
    # steps in the load: t_last = k dt on the grid
    k = max(int(math.ceil(td * w_max / wdt)), int(math.ceil(4.0 * td / tau)))
    dt = td / k
    n = k + int(math.ceil(T1 / dt))  # then about one period T_1 of free vibration
    t_end = n * dt
    note(f"omega_max = {w_max:.4g}, k = {k}, n_steps = {n}, omega_max dt = {w_max * dt:.3g}")
    m = s.n_equipment
    fl = FLOOR * disp_scale(case)
    errs, scale = [], 0.0
    for level, nk in enumerate((n, 2 * n)):
        h = t_end / nk
        hn = s.newmark(load, h, t_end)
        t = np.asarray(hn.t)
        assert t.size == nk + 1
        he = exact_history(impl, s, load, t)
        Yn, Ye = np.asarray(hn.displacement), np.asarray(he.displacement)
        errs.append(float(np.max(np.abs(Yn - Ye))))
        scale = max(scale, float(np.max(np.abs(Ye))))
        if level == 0 and m:
            pe = exact_peak(impl, s, load, h, t_end)
            ue = np.asarray(he.equipment_displacement)
            # the same exact propagator sampled on the same grid, two code paths: round-off
            # (~n_steps eps growth of the propagated state)
            assert_close(
                pe, np.max(np.abs(ue), axis=0), 1e-9, "exact peak vs exact history", atol=fl
            )
            pn = np.asarray(s.peak_response(load, dt=h, t_end=t_end))
            # |max|a| - max|b|| <= max|a - b| (plus the round-off above)
            e_eq = float(np.max(np.abs(Yn[:, :m] - Ye[:, :m])))
            bound = e_eq + 1e-9 * float(np.max(pe)) + fl
            assert np.all(np.abs(pn - pe) <= bound), f"|peak_nm - peak_ex| > {bound:.3e}"
    assume(scale > fl)
    # "well above round-off": Newmark's own round-off is ~n eps κ ~ 1e-12 of the response
    assume(errs[0] > 1e-7 * scale)
    ratio = errs[1] / errs[0]
    note(
        f"e(dt) = {errs[0]:.3e}, e(dt/2) = {errs[1]:.3e}, ratio = {ratio:.4f}, scale = {scale:.3e}"
    )
    lo = math.floor(ratio * 50) / 50
    event(f"e(dt/2)/e(dt) in [{lo:.2f}, {lo + 0.02:.2f})")
    assert 0.2 <= ratio <= 0.35, f"e(dt/2)/e(dt) = {ratio:.4f}, not second order"


# ================================================================== 5. perturbation
@dataclass(frozen=True)
class PertCase:
    beam: BeamSpec
    n_modes: int
    regime: str  # "tuned": α = κ γ^{1/2} to mode l; "detuned": ω/Ω_1 = r, away from every mode
    mode: int
    half: int
    u: float
    gamma: float
    kappa: float = 0.0
    r: float = 0.0

    def item(self, impl: ModuleType, beam: Any, gamma: float) -> Any:
        x = self.beam.L * (self.half + self.u) / self.mode
        if self.regime == "tuned":
            alpha = self.kappa * math.sqrt(gamma)
        else:  # ω = r Ω_1: α = (ω - Ω_1)/((ω + Ω_1)/2)
            alpha = 2.0 * (self.r - 1.0) / (self.r + 1.0)
        return impl.Equipment.tuned(beam, self.mode, gamma, x, alpha)


@st.composite
def perturbation_cases(draw: Any) -> PertCase:
    beam = draw(beams())
    n_modes = draw(st.integers(1, 8))
    # γ_i = 2m/(ρA L) sin²(iπx/L) <= γ_l/sin²(lπx/L) <= 2 γ_l for u in [0.25, 0.75]:
    # every item-mode mass ratio stays <= 0.1, the range of the paper's tables
    gamma = draw(_log_uniform(-2.0, math.log10(0.05)))
    u = draw(st.floats(0.25, 0.75))
    if draw(st.sampled_from(("tuned", "detuned"))) == "tuned":
        mode = draw(st.integers(1, min(n_modes, 2)))
        # α = κ γ^{1/2}, |κ| <= 1 < τ = 3: tuned at γ and at γ/10 (κ kept); |α| <= 0.22,
        # ω/Ω_l within [0.8, 1.25]: for l <= 2 every other mode is beyond ALPHA_MAX
        # (|α| >= 0.57 to Ω_3 = 2.25 Ω_2; for l = 4, Ω_5 = 1.56 Ω_4 would be tuned too)
        kappa = draw(st.floats(-1.0, 1.0))
        return PertCase(
            beam, n_modes, "tuned", mode, draw(st.integers(0, mode - 1)), u, gamma, kappa=kappa
        )
    # ω/Ω_1 in [0.3, 0.6] or [1.6, 2.5]: |α| > 6 - 4√2 = 0.343 (ALPHA_MAX, i.e. ω/Ω_i
    # outside (1/√2, √2)) to every beam mode Ω_i = i² Ω_1: detuned whatever γ
    r = draw(st.one_of(st.floats(0.3, 0.6), st.floats(1.6, 2.5)))
    return PertCase(beam, n_modes, "detuned", 1, 0, u, gamma, r=r)


@props(100)
@given(pc=perturbation_cases())
def test_perturbation_error_shrinks_with_the_mass_ratio(impl, pc):
    """max_j |ω_j^pert - ω_j|/ω_j at γ/10 is below a fifth of its value at γ.

    First-order perturbation leaves a frequency error of second order in the coupling
    g ~ γ^{1/2}, i.e. O(γ), both for a detuned item (the neglected level shift
    ~ γ ω²/(ω² - Ω²)) and in a tuned pair (whose first-order splitting is exact to O(γ)):
    γ → γ/10 divides it by ~10; 1/5 allows O(γ^{3/2}) corrections at γ <= 0.1.
    """
    note(f"{pc!r}")
    beam = build_beam(impl, pc.beam)
    errs = []
    for g in (pc.gamma, pc.gamma / 10.0):
        s = impl.System(beam, [pc.item(impl, beam, g)], pc.n_modes)
        fe = np.asarray(s.modes().frequencies)
        fp = np.asarray(s.modes(method="perturbation").frequencies)
        errs.append(float(np.max(np.abs(fp - fe) / fe)))
    note(f"errors {errs[0]:.3e} -> {errs[1]:.3e}, ratio {errs[1] / errs[0]:.3f}")
    lo = math.floor(errs[1] / errs[0] * 50) / 50
    event(f"{pc.regime}: err(γ/10)/err(γ) in [{lo:.2f}, {lo + 0.02:.2f})")
    assert errs[1] <= 0.2 * errs[0], f"error {errs[0]:.3e} at γ, {errs[1]:.3e} at γ/10"


# ================================================================== 6. linearity, mirror
_POW2 = st.integers(-6, 6).map(lambda k: 2.0**k)
_SCALES = st.one_of(
    st.tuples(st.just("pow2"), st.sampled_from((-1.0, 1.0)), _POW2),
    st.tuples(st.just("any"), st.sampled_from((-1.0, 1.0)), _log_uniform(-1.0, 1.0)),
)


@props(40)
@given(case=cases(), c=_SCALES)
def test_response_is_linear_in_the_load_amplitude(impl, case, c):
    """Y(c p) = c Y(p) for Newmark and exact histories; peaks(c p) = |c| peaks(p).

    For c = ±2^k every floating-point operation commutes with the scaling (no overflow or
    underflow here), so the results must be *bitwise* c times the others; for other c,
    to the round-off of the march.
    """
    describe(case)
    kind, sign, mag = c
    factor = sign * mag
    note(f"factor = {factor!r} ({kind})")
    _, _, s, load = build(impl, case)
    load_c = build_load(impl, case, scale=factor)
    dt, t_end = grid(case, load, 1000)
    h, hc = s.newmark(load, dt, t_end), s.newmark(load_c, dt, t_end)
    t = np.asarray(h.t)
    e, ec = exact_history(impl, s, load, t), exact_history(impl, s, load_c, t)
    p, pc = s.peak_response(load, dt=dt, t_end=t_end), s.peak_response(load_c, dt=dt, t_end=t_end)
    # the march rounds at ~N eps per step (matrix-vector sums), and the undamped recurrence
    # is neutrally stable, so it accumulates linearly: n N eps (4e-12 for n = 1000, N = 16);
    # a factor 50 of headroom (measured: up to 1.1e-11 at N = 10)
    rtol = 50.0 * 1000 * s.n_dof * EPS
    # a' = (u' - u)/(β dt²) - ...: the cancellation amplifies the round-off of u by
    # ~ 4/(ω_min dt)² relative to the acceleration of the slowest mode, and v' = v +
    # dt (a + a')/2 carries dt/2 of it: ~ 2/(ω_min dt) relative to the velocity
    w_min = float(s.modes().frequencies[0])
    rtol_a = rtol * max(1.0, 4.0 / (w_min * dt) ** 2)
    rtol_v = rtol * max(1.0, 2.0 / (w_min * dt))
    pairs = [
        (
            "Newmark displacement",
            np.asarray(hc.displacement),
            factor * np.asarray(h.displacement),
            rtol,
        ),
        ("Newmark velocity", np.asarray(hc.velocity), factor * np.asarray(h.velocity), rtol_v),
        (
            "Newmark acceleration",
            np.asarray(hc.acceleration),
            factor * np.asarray(h.acceleration),
            rtol_a,
        ),
        (
            "exact displacement",
            np.asarray(ec.displacement),
            factor * np.asarray(e.displacement),
            rtol,
        ),
        ("exact velocity", np.asarray(ec.velocity), factor * np.asarray(e.velocity), rtol),
        ("Newmark peak", np.asarray(pc), abs(factor) * np.asarray(p), rtol),
    ]
    for what, a, b, tol in pairs:
        if kind == "pow2":
            # scaling by a power of two is exact in binary floating point
            np.testing.assert_array_equal(a, b, err_msg=what)
        else:
            assert_close(a, b, tol, what, atol=1e-300)


@props(40)
@given(case=cases())
def test_response_is_unchanged_by_mirroring_the_beam(impl, case):
    """x → L - x for every item and for the load.

    φ_i(L - x) = (-1)^{i+1} φ_i(x), so with D = diag(1 (items), (-1)^{i+1} (mode i)) the
    mirrored system is K̄' = D K̄ D, C̄' = D C̄ D, M̄' = M̄, P' = D P, hence Y' = D Y:
    tested: K̄, C̄ and the frequencies; equipment displacements, Newmark histories
    (beam modal coordinates U_i change sign for even i) and peaks (Newmark and exact);
    the beam deflection y'(L - x, t) = y(x, t).
    """
    describe(case)
    beam, eq, s, load = build(impl, case)
    L = beam.L
    eq_m = [impl.Equipment(e.mass, e.stiffness, e.damping, L - e.x) for e in eq]
    eq_o = [impl.Equipment(e.mass, e.stiffness, e.damping, e.x) for e in eq]
    s = impl.System(beam, eq_o, case.n_modes, case.zeta_b)
    sm = impl.System(beam, eq_m, case.n_modes, case.zeta_b)
    load_m = build_load(impl, case, mirror=True)
    m, n = s.n_equipment, s.n_modes
    fl = FLOOR * disp_scale(case)
    fl_v = fl * float(s.modes().frequencies[-1])  # velocities: up to ω_max times Y
    d = np.concatenate([np.ones(m), [(-1.0) ** (i + 1) for i in range(1, n + 1)]])
    # L - x is rounded (<= eps L/2) and sin(iπx/L) for iπx/L <= 12π errs by ~ 40 eps
    # relative to max|φ|: matrix entries agree to ~1e-14 normwise
    assert_close(sm.K, d[:, None] * np.asarray(s.K) * d[None, :], 1e-13, "mirrored K")
    assert_close(sm.C, d[:, None] * np.asarray(s.C) * d[None, :], 1e-13, "mirrored C", atol=1e-300)
    # a 1e-13 matrix perturbation moves the eigenvalues by <= 1e-13 λ_max (Weyl) plus the
    # two solves' backward errors; frequencies normwise 1e-10 as in the core-vs-reference test
    assert_close(sm.modes().frequencies, s.modes().frequencies, 1e-10, "mirrored frequencies")
    dt, t_end = grid(case, load, 1000)
    h, hm = s.newmark(load, dt, t_end), sm.newmark(load_m, dt, t_end)
    # 1e-13 relative perturbations grow like ω_max t (phase) over the window: < 1e-9
    assert_close(
        hm.displacement, np.asarray(h.displacement) * d[None, :], 1e-9, "mirrored Y", atol=fl
    )
    assert_close(hm.velocity, np.asarray(h.velocity) * d[None, :], 1e-9, "mirrored Y'", atol=fl_v)
    xs = np.array([0.0, 0.21, 0.5, 0.77]) * L
    assert_close(
        hm.beam_displacement(L - xs), h.beam_displacement(xs), 1e-9, "mirrored y(x)", atol=fl
    )
    if m:
        assert_close(
            hm.equipment_relative_displacement,
            h.equipment_relative_displacement,
            1e-9,
            "mirrored u - y(x_r)",
            atol=fl,
        )
        pk, pkm = (
            s.peak_response(load, dt=dt, t_end=t_end),
            sm.peak_response(load_m, dt=dt, t_end=t_end),
        )
        assert_close(pkm, pk, 1e-9, "mirrored Newmark peaks", atol=fl)
        pe, pem = exact_peak(impl, s, load, dt, t_end), exact_peak(impl, sm, load_m, dt, t_end)
        assert_close(pem, pe, 1e-9, "mirrored exact peaks", atol=fl)


# ================================================================== 7. item order
@st.composite
def permuted_cases(draw: Any) -> tuple[Case, list[int]]:
    case = draw(cases(min_items=2))
    perm = draw(st.permutations(range(len(case.items))))
    return case, list(perm)


@props(60)
@given(cp=permuted_cases())
def test_results_do_not_depend_on_the_item_order(impl, cp):
    """Listing the items as items[perm] permutes the item rows and the peaks, nothing else.

    Frequencies equal; shape rows r' = perm[r] (item block), beam rows equal; peaks
    p'[r] = p[perm[r]] (Newmark and exact); M̄, K̄ permuted.
    """
    case, perm = cp
    describe(case)
    note(f"perm = {perm}")
    beam, eq, s, load = build(impl, case)
    sp = impl.System(beam, [eq[r] for r in perm], case.n_modes, case.zeta_b)
    m, N = s.n_equipment, s.n_dof
    P = np.concatenate([perm, np.arange(m, N)])  # row r of the permuted system = row P[r]
    K, Kp = np.asarray(s.K), np.asarray(sp.K)
    # the beam block sums k_r φ_i φ_j over the items in the order given: a few ulps
    assert_close(Kp, K[np.ix_(P, P)], 16 * EPS, "permuted K")
    assert_close(sp.M, np.asarray(s.M)[np.ix_(P, P)], 0.0, "permuted M")
    mo, mp = s.modes(), sp.modes()
    lam = np.asarray(mo.frequencies) ** 2
    # Weyl: the two solves' backward errors (10 N eps λ_max each) plus the K̄ difference
    lam_tol = 2 * backward_tol(s, lam[-1]) + 16 * EPS * float(np.max(np.abs(K))) * N
    lam_err = float(np.max(np.abs(np.asarray(mp.frequencies) ** 2 - lam)))
    assert lam_err <= lam_tol, f"eigenvalues differ by {lam_err:.3e} > {lam_tol:.3e}"
    # frequencies normwise 1e-10 (as in the core-vs-reference test)
    assert_close(mp.frequencies, mo.frequencies, 1e-10, "permuted frequencies")
    compare_shapes(
        np.asarray(mp.shapes), np.asarray(mo.shapes)[P, :], np.asarray(sp.M), lam, lam_tol, "shapes"
    )
    dt, t_end = grid(case, load, 1000)
    pk = np.asarray(s.peak_response(load, dt=dt, t_end=t_end))
    pkp = np.asarray(sp.peak_response(load, dt=dt, t_end=t_end))
    # the same march on a permuted system: round-off only, ~n_steps eps κ; 1e-9
    fl = FLOOR * disp_scale(case)
    assert_close(pkp, pk[perm], 1e-9, "permuted Newmark peaks", atol=fl)
    pe, pep = exact_peak(impl, s, load, dt, t_end), exact_peak(impl, sp, load, dt, t_end)
    assert_close(pep, pe[perm], 1e-9, "permuted exact peaks", atol=fl)
    if len(set(case.items)) < len(case.items):
        # exact duplicates: see test_perturbation_does_not_depend_on_the_order_of_identical_items
        note("duplicate items: perturbation comparison skipped")
        return
    compare_permuted_perturbation(s, sp, perm)


def perturbation_or_none(s: Any) -> Any:
    """``s.modes(method="perturbation")``; None when the method is unknown (not implemented)."""
    try:
        return s.modes(method="perturbation")
    except ValueError as exc:
        msg = str(exc)
        if "method" in msg and "perturbation" in msg:
            return None
        return exc


def compare_permuted_perturbation(s: Any, sp: Any, perm: list[int]) -> None:
    """modes(method="perturbation") of s and of s with items[perm]: same frequencies,
    the same tuned pairs (item r of sp is item perm[r] of s), or the same refusal."""
    a, b = perturbation_or_none(s), perturbation_or_none(sp)
    if a is None or b is None:
        return
    if isinstance(a, ValueError) or isinstance(b, ValueError):
        # the message names the items, so only the refusal itself is compared
        assert isinstance(a, ValueError) and isinstance(b, ValueError), f"{a!r} vs {b!r}"
        return
    # the same first-order formulas on permuted data: round-off, 1e-10 normwise as for the
    # exact frequencies
    assert_close(b.frequencies, a.frequencies, 1e-10, "permuted perturbation frequencies")
    pairs_a = sorted((perm.index(p.item), p.mode) for p in a.tuned_pairs)
    pairs_b = sorted((p.item, p.mode) for p in b.tuned_pairs)
    assert pairs_a == pairs_b, f"tuned pairs {pairs_b} != permuted {pairs_a}"


@st.composite
def cases_with_a_duplicate(draw: Any) -> tuple[Case, list[int]]:
    """A case with items A, B, B exactly tuned (α = 0) to one mode, B listed twice, permuted.

    Equal frequencies make the first-order cluster block exactly degenerate (beyond the
    tuned pair: the item combinations orthogonal to the coupling), and the duplicate B
    makes the degenerate subspace symmetric; 0-1 further random items.
    """
    case = draw(cases(max_items=1, max_modes=6))
    mode = draw(st.integers(1, min(case.n_modes, 4)))

    def tuned_item() -> ItemSpec:
        return ItemSpec(
            "tuned",
            mode=mode,
            gamma=draw(_log_uniform(-3.0, -1.5)),
            half=draw(st.integers(0, mode - 1)),
            u=draw(st.floats(0.25, 0.75)),
            xi=draw(st.one_of(st.just(0.0), st.floats(0.0, 0.05))),
        )

    a, b = tuned_item(), tuned_item()
    its = tuple(case.items) + (a, b, b)
    perm = draw(st.permutations(range(len(its))))
    return replace(case, items=its), list(perm)


def _duplicate_example(EI: float) -> tuple[Case, list[int]]:
    """The paper's ρA and L, 2 modes: tuned(1, γ=0.01, L/4) and twice tuned(1, γ=0.005, L/2)."""
    case = Case(
        beam=BeamSpec.exact(EI, 0.3729, 120.0),
        items=(
            ItemSpec("tuned", mode=1, gamma=0.01, half=0, u=0.25),
            ItemSpec("tuned", mode=1, gamma=0.005, half=0, u=0.5),
            ItemSpec("tuned", mode=1, gamma=0.005, half=0, u=0.5),
        ),
        n_modes=2,
        zeta_b=0.0,
        load=LoadSpec("half_sine", 1000.0, 0.1, 1.0 / 3.0, 16),
        window_T1=1.0,
    )
    return case, [1, 0, 2]


@props(30)
@example(cp=_duplicate_example(1.0e10))
@example(cp=_duplicate_example(1.1e10))
@given(cp=cases_with_a_duplicate())
def test_perturbation_does_not_depend_on_the_order_of_identical_items(impl, cp):
    """Two identical items (same mass, stiffness, damping, x): the order of listing is immaterial.

    They make the first-order cluster block exactly degenerate; degenerate perturbation
    theory splits that eigenvalue at second order (diag(μ) + S on the degenerate group),
    and must do so whatever basis of the degenerate subspace the eigen-solver returns.
    Checked: the item order, and its permutation, give the same perturbation frequencies.
    """
    case, perm = cp
    describe(case)
    note(f"perm = {perm}")
    beam, eq, s, _ = build(impl, case)
    sp = impl.System(beam, [eq[r] for r in perm], case.n_modes, case.zeta_b)
    compare_permuted_perturbation(s, sp, perm)
