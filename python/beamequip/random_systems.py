"""Seeded random *realistic* systems, for validating estimates against exact peaks.

Each system is one to three items on one of two beams, hit by a rectangular, half-sine or
triangular pulse:

* beams: the paper's beam (§5.2, lb–in–s, 20 modes) and a W310×39 steel floor beam of 6 m
  (SI, 30 modes, the one of ``examples/steel_floor_si.toml``); beam modal damping 0 (three
  systems in ten) or uniform in [0, 3 %];
* items: tuned to beam mode 1, 2 or 3 (mass ratio γ log-uniform in [0.001, 0.3], detuning
  uniform in ±0.05), detuned (frequency log-uniform in [0.3, 12] Ω₁, mass log-uniform in
  [0.001, 0.05] of the beam's), or — for the second and third item of a system, one system in
  four — a copy of the previous item's frequency within ±2 % at another position (two items on
  one beam mode, or items tuned to each other); damping ratio log-uniform in [0.1 %, 5 %];
  each item at least 0.3 of its mode's peak amplitude away from a node;
* loads: duration log-uniform in [0.05, 3] T₁, position uniform in [0.05, 0.95] L.

The beams are simply supported unless ``supports`` says otherwise: then the same draws on a
clamped, clamped–pinned or cantilever beam (one support case, or one drawn for each system),
the node rule taken on that beam's own mode shapes.

``modal_systems`` gives structures by their modal data instead, as an FE model's eigen-solution
would (see its text): many modes, in nearly repeated pairs, with several items on the low ones.
``near_critical_systems`` gives items damped near critically, where first order can put an
item's pair on the wrong side of the real axis (see its text). ``near_support_systems`` gives
items a few 1e-6 L from a pinned end, and ``found_near_support_systems`` the four such systems a
search outside these sets found (docs/derivation.md Part IV §5, "An item all but uncoupled").

``exact_peaks`` gives the reference: the exact state-space solution sampled at
dt = min(1e-4 s, T/200) for the shortest period T among the items and the fundamental, which
puts the sampling error of a peak below 1 − cos(π/200) = 1.2e-4.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = [
    "Case",
    "realistic_systems",
    "modal_systems",
    "near_critical_systems",
    "near_support_systems",
    "found_near_support_systems",
    "exact_peaks",
    "reference_dt",
    "compare_estimates",
]

PAPER_BEAM = {"EI": 1.728e10, "rhoA": 0.3729, "L": 120.0, "n_modes": 20}
FLOOR_BEAM = {"EI": 1.698e7, "rhoA": 159.0, "L": 6.0, "n_modes": 30}
KINDS = ("rectangular", "half_sine", "triangular")


@dataclass(frozen=True)
class Case:
    """One random system: the system, the load, and what each item is."""

    system: Any
    load: Any
    items: tuple[str, ...]  # "tuned<l>", "detuned" or "cluster" per item
    description: str


def _log_uniform(rng: np.random.Generator, lo: float, hi: float) -> float:
    return math.exp(rng.uniform(math.log(lo), math.log(hi)))


def _peak_amplitudes(beam: Any, n: int) -> list[float]:
    """max |φ_i| over the span of the beam's modes 1..n [1/sqrt(mass)], on a grid of 12 000
    intervals (the antinodes of a pinned beam's first three modes lie on it; elsewhere the
    grid's miss, below 1e-7 relative, only moves the node rule's 0.3 by as much)."""
    x = np.linspace(0.0, beam.L, 12001)
    return [float(np.max(np.abs(beam.mode_shape(i, x)))) for i in range(1, n + 1)]


def _implementation(count: int, impl: Any) -> Any:
    """The module whose classes a generator builds (``beamequip`` unless given), once ``count``
    is checked (an integer >= 1)."""
    if int(count) != count or count < 1:
        raise ValueError(f"count must be an integer >= 1, got {count!r}")
    if impl is None:
        import beamequip as impl
    return impl


def _support_choices(supports: str | Sequence[str], impl: Any) -> list[str]:
    """``supports`` as a list of support cases, each one of ``impl.SUPPORTS`` (else ValueError)."""
    choices = [supports] if isinstance(supports, str) else list(supports)
    bad = [c for c in choices if c not in impl.SUPPORTS]
    if bad or not choices:
        raise ValueError(f"supports must be among {tuple(impl.SUPPORTS)}, got {supports!r}")
    return choices


def _draw_support(rng: np.random.Generator, choices: list[str]) -> str:
    """One of ``choices``; a draw only where there is a choice, so that a single support case
    keeps the systems earlier versions drew for the same seed."""
    return choices[int(rng.integers(0, len(choices)))] if len(choices) > 1 else choices[0]


def realistic_systems(
    count: int, seed: int = 0, impl: Any = None, supports: str | Sequence[str] = "pinned-pinned"
) -> list[Case]:
    """``count`` random realistic systems (see the module's text), the same for the same seed.

    Parameters
    ----------
    count : int
        Number of systems, >= 1.
    seed : int
        Seed of ``numpy.random.default_rng``.
    impl : module, optional
        ``beamequip`` (default) or ``beamequip.reference``: whose classes to build.
    supports : str or sequence of str, default "pinned-pinned"
        The beams' support case (one of ``SUPPORTS``), or several: one of them drawn for each
        system. The default draws exactly what earlier versions drew for the same seed.
    """
    impl = _implementation(count, impl)
    choices = _support_choices(supports, impl)
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(int(count)):
        spec = PAPER_BEAM if rng.random() < 0.5 else FLOOR_BEAM
        sup = _draw_support(rng, choices)
        beam = impl.Beam(spec["EI"], spec["rhoA"], spec["L"], supports=sup)
        L = spec["L"]
        peak = _peak_amplitudes(beam, 3)
        Om = beam.frequencies(3)
        zb = 0.0 if rng.random() < 0.3 else rng.uniform(0.0, 0.03)
        m = int(rng.integers(1, 4))
        cluster = rng.random() < 0.25
        items: list[Any] = []
        kinds: list[str] = []
        for r in range(m):
            xi = _log_uniform(rng, 0.001, 0.05)
            while True:
                x = rng.uniform(0.05, 0.95) * L
                mode = int(rng.integers(1, 4))
                if abs(beam.mode_shape(mode, x)) > 0.3 * peak[mode - 1]:
                    break
            if cluster and r > 0 and rng.random() < 0.7:
                prev = items[-1]
                w = prev.frequency * (1.0 + rng.uniform(-0.02, 0.02))
                mass = prev.mass * math.exp(rng.uniform(-1.0, 1.0))
                items.append(impl.Equipment(mass, mass * w * w, 2.0 * xi * mass * w, x))
                kinds.append("cluster")
            elif rng.random() < 0.5:
                gamma = _log_uniform(rng, 1e-3, 0.3)
                alpha = rng.uniform(-0.05, 0.05)
                items.append(impl.Equipment.tuned(beam, mode, gamma, x, alpha, xi))
                kinds.append(f"tuned{mode}")
            else:
                w = Om[0] * _log_uniform(rng, 0.3, 12.0)
                mass = spec["rhoA"] * L * _log_uniform(rng, 1e-3, 0.05)
                items.append(impl.Equipment(mass, mass * w * w, 2.0 * xi * mass * w, x))
                kinds.append("detuned")
        system = impl.System(beam, items, spec["n_modes"], zb)
        T1 = 2.0 * math.pi / Om[0]
        td = T1 * _log_uniform(rng, 0.05, 3.0)
        kind = KINDS[int(rng.integers(0, 3))]
        load = getattr(impl.ImpactLoad, kind)(1.0, td, rng.uniform(0.05, 0.95) * L)
        beam_name = "paper beam" if spec is PAPER_BEAM else "floor beam"
        if sup != "pinned-pinned":
            beam_name += f" ({sup})"
        desc = f"{beam_name}, zeta_b={zb:.3f}, items {'/'.join(kinds)}, {kind} t_d/T1={td / T1:.2f}"
        out.append(Case(system, load, tuple(kinds), desc))
    return out


def modal_systems(
    count: int,
    seed: int = 0,
    n_modes: tuple[int, int] = (60, 120),
    items: tuple[int, int] = (2, 8),
    impl: Any = None,
) -> list[Case]:
    """``count`` random structures given by modal data, with items, the same for the same seed.

    Each structure has n modes (n uniform in ``n_modes``), in nearly repeated pairs as a
    symmetric floor or plate has them: n/2 frequencies uniform in [1, 60] Ω₁ (Ω₁ = 2π·5
    rad/s), each with a partner 1e-4 to 2e-2 (log-uniform) above it; modal damping uniform
    in [0, 2 %]. The mass-normalized shapes at the m + 1 points are independent standard
    normal values. The m items (m uniform in ``items``), one at each of the first m points,
    are each within ±5 % of one of the ten lowest modes, mass log-uniform in [0.002, 0.02]
    (mass ratios about as large) and damping ratio log-uniform in [0.1 %, 5 %]. The load, at
    the last point, is a rectangular, half-sine or triangular pulse with t_d log-uniform in
    [0.05, 2] T₁. Each item couples several modes at once, across pairs: the first-order
    poles of such a pair can be off by more than their spacing.

    Parameters
    ----------
    count : int
        Number of systems, >= 1.
    seed : int
        Seed of ``numpy.random.default_rng``.
    n_modes, items : (int, int)
        The ranges (inclusive) of n (its even values; from 20) and m (from 1).
    impl : module, optional
        ``beamequip`` (default) or ``beamequip.reference``: whose classes to build.
    """
    impl = _implementation(count, impl)
    if n_modes[0] < 20 or n_modes[0] > n_modes[1]:
        raise ValueError(f"n_modes must be a range (lo, hi) with 20 <= lo <= hi, got {n_modes!r}")
    if items[0] < 1 or items[0] > items[1]:
        raise ValueError(f"items must be a range (lo, hi) with 1 <= lo <= hi, got {items!r}")
    rng = np.random.default_rng(seed)
    w1 = 2.0 * math.pi * 5.0
    out = []
    for _ in range(int(count)):
        half = int(rng.integers(n_modes[0] // 2, n_modes[1] // 2 + 1))
        base = np.sort(rng.uniform(1.0, 60.0, half)) * w1
        split = np.exp(rng.uniform(math.log(1e-4), math.log(2e-2), half))
        w = np.sort(np.concatenate([base, base * (1.0 + split)]))
        zeta = np.full(w.size, rng.uniform(0.0, 0.02))
        m = int(rng.integers(items[0], items[1] + 1))
        shapes = rng.normal(size=(m + 1, w.size))
        points = {f"p{k}": shapes[k] for k in range(m + 1)}
        structure = impl.ModalStructure(w, points, damping_ratios=zeta)
        equipment = []
        for r in range(m):
            wr = w[int(rng.integers(0, 10))] * (1.0 + rng.uniform(-0.05, 0.05))
            mass = _log_uniform(rng, 0.002, 0.02)
            xi = _log_uniform(rng, 0.001, 0.05)
            equipment.append(impl.Equipment(mass, mass * wr * wr, 2.0 * xi * mass * wr, f"p{r}"))
        system = impl.System(structure, equipment, w.size)
        T1 = 2.0 * math.pi / w[0]
        td = T1 * _log_uniform(rng, 0.05, 2.0)
        kind = KINDS[int(rng.integers(0, 3))]
        load = getattr(impl.ImpactLoad, kind)(1.0, td, f"p{m}")
        desc = f"modal data, n={w.size}, zeta={zeta[0]:.3f}, {m} items, {kind} t_d/T1={td / T1:.2f}"
        out.append(Case(system, load, ("modal",) * m, desc))
    return out


def near_critical_systems(count: int, seed: int = 0, impl: Any = None) -> list[Case]:
    """``count`` random systems with items damped near critically, the same for the same seed.

    Each system: the paper's or the floor beam (half each), n = 3, 10 or 20 modes, beam damping
    0 (half) or uniform in [0, 5 %]; one to three items, each of frequency log-uniform in
    [0.2, 20] Ω₁, mass log-uniform in [1e-4, 0.05] of the beam's, anywhere in [0.02, 0.98] L,
    with damping ratio ζ = 1 + N(0, 1)·10^U(−5, −1) (near critical, over or under), or one in
    three an ordinary item (ζ uniform in [0.1 %, 5 %]); a rectangular, half-sine or triangular
    pulse of t_d log-uniform in [0.01, 3] T₁ anywhere in [0.02, 0.98] L. There an item's own
    pair of poles lies within a few per cent of the real axis, and first order can give it as
    complex where the exact roots are real, or the reverse (docs/derivation.md Part IV §2,
    "A root of the pole's kind").

    Parameters
    ----------
    count : int
        Number of systems, >= 1.
    seed : int
        Seed of ``numpy.random.default_rng``.
    impl : module, optional
        ``beamequip`` (default) or ``beamequip.reference``: whose classes to build.
    """
    impl = _implementation(count, impl)
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(int(count)):
        spec = PAPER_BEAM if rng.random() < 0.5 else FLOOR_BEAM
        beam = impl.Beam(spec["EI"], spec["rhoA"], spec["L"])
        L = spec["L"]
        w1 = float(beam.frequencies(1)[0])
        items: list[Any] = []
        kinds: list[str] = []
        for _r in range(int(rng.integers(1, 4))):
            zeta = 1.0 + rng.normal() * 10.0 ** rng.uniform(-5.0, -1.0)
            kinds.append("near-critical")
            if rng.random() < 0.3:
                zeta = rng.uniform(0.001, 0.05)
                kinds[-1] = "detuned"
            w = w1 * _log_uniform(rng, 0.2, 20.0)
            mass = spec["rhoA"] * L * _log_uniform(rng, 1e-4, 0.05)
            x = rng.uniform(0.02, 0.98) * L
            items.append(impl.Equipment(mass, mass * w * w, 2.0 * zeta * mass * w, x))
        n = int(rng.choice([3, 10, 20]))
        zb = 0.0 if rng.random() < 0.5 else rng.uniform(0.0, 0.05)
        system = impl.System(beam, items, n, zb)
        T1 = 2.0 * math.pi / w1
        td = T1 * _log_uniform(rng, 0.01, 3.0)
        kind = KINDS[int(rng.integers(0, 3))]
        load = getattr(impl.ImpactLoad, kind)(1.0, td, rng.uniform(0.02, 0.98) * L)
        beam_name = "paper beam" if spec is PAPER_BEAM else "floor beam"
        desc = (
            f"{beam_name}, n={n}, zeta_b={zb:.3f}, items {'/'.join(kinds)}, {kind} "
            f"t_d/T1={td / T1:.3f}"
        )
        out.append(Case(system, load, tuple(kinds), desc))
    return out


def near_support_systems(
    count: int, seed: int = 0, impl: Any = None, supports: str | Sequence[str] = "pinned-pinned"
) -> list[Case]:
    """``count`` random systems of two items, one 1e-6 to 5e-6 L from an end, the other uniform
    in [0.1, 0.9] L; the same for the same seed.

    The paper's or the floor beam (half each), 20 modes, beam damping uniform in [0, 2 %]; item
    masses log-uniform in [1e-3, 5e-2] of the beam's, frequencies uniform in [0.5, 3] Ω₁, damping
    ratios uniform in [0.5 %, 5 %]; a rectangular, half-sine or triangular pulse of t_d uniform in
    [0.1, 2] T₁ at a point uniform in [0.1, 0.9] L. Parameters as ``near_critical_systems``, and
    ``supports`` as ``realistic_systems``. On a pinned–pinned beam the item near an end is at
    either end (half each); on the others at x = 0, the end clamped in every one of them.
    """
    impl = _implementation(count, impl)
    choices = _support_choices(supports, impl)
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(int(count)):
        spec = (PAPER_BEAM, FLOOR_BEAM)[int(rng.integers(2))]
        sup = _draw_support(rng, choices)
        L = spec["L"]
        beam = impl.Beam(spec["EI"], spec["rhoA"], L, supports=sup)
        w1 = float(beam.frequencies(1)[0])
        items = []
        for x in (L * _log_uniform(rng, 1e-6, 5e-6), L * rng.uniform(0.1, 0.9)):
            mass = spec["rhoA"] * L * _log_uniform(rng, 1e-3, 5e-2)
            w = w1 * rng.uniform(0.5, 3.0)
            items.append([mass, mass * w * w, 2.0 * rng.uniform(0.005, 0.05) * mass * w, x])
        if sup == "pinned-pinned" and rng.random() < 0.5:  # the other end
            items[0][3] = L - items[0][3]
        kind = KINDS[int(rng.integers(3))]
        td = rng.uniform(0.1, 2.0) * 2.0 * math.pi / w1
        zb = rng.uniform(0.0, 0.02)
        system = impl.System(beam, [impl.Equipment(*i) for i in items], 20, zb)
        load = getattr(impl.ImpactLoad, kind)(1.0, td, L * rng.uniform(0.1, 0.9))
        desc = f"item 0 at {items[0][3] / L:.7f} L, zeta_b={zb:.3f}, {kind}"
        if sup != "pinned-pinned":
            desc = f"{sup}, {desc}"
        out.append(Case(system, load, ("near-support", "detuned"), desc))
    return out


# The systems with items a few 1e-6 L from a support that a search outside the random sets found
# (docs/derivation.md Part IV §5): (description, (EI, rhoA, L, supports), items (mass, k, c, x),
# n_modes, beam damping ratio, (pulse, duration, x_p)). On the first three the refined model was
# −28.2 %, +146.7 % and −4.4 % off; on the cantilever the core's modal exact solution lost its
# digits until its modes were polished (Part I §4).
_FOUND_NEAR_SUPPORT = [
    (
        "floor beam, two items 2e-6 L from a pinned end",
        (1.698e7, 159.0, 6.0, "pinned-pinned"),
        [
            (9.164454523552264, 698025.9279229266, 225.63647823896818, 6.0 - 1.2e-5),
            (6.141663646763668, 49542.718161080746, 2.8102684464123113, 6.0 - 1.2e-5),
        ],
        20,
        0.0,
        ("half_sine", 0.04974723743437203, 4.2),
    ),
    (
        "paper beam, items 2.7e-6 L and 3.4e-4 L from a pinned end",
        (1.728e10, 0.3729, 120.0, "pinned-pinned"),
        [
            (0.5471732209254673, 931655.7615255332, 46.86603540744587, 119.99967619921777),
            (1.3293310102238716, 28530.061167268734, 7.385840776792781, 119.95868675991295),
        ],
        20,
        0.01568064721400414,
        ("triangular", 0.008385037277887177, 7.868217236943881),
    ),
    (
        "clamped–pinned beam, items 1e-6 L and 1e-3 L from the clamped end",
        (1.728e10, 0.3729, 120.0, "clamped-pinned"),
        [
            (0.06704950849934521, 379019.20806579967, 0.5777120959978612, 1.2e-4),
            (0.13284138772141657, 27971.55164407637, 1.2514704704714208, 0.12),
        ],
        30,
        0.0025674999325722703,
        ("half_sine", 0.0006755570638604472, 59.012000059499286),
    ),
    (
        "cantilever, item 1 at 1e-6 L from the clamped end",
        (1.728e10, 0.3729, 120.0, "clamped-free"),
        [
            (0.011320642650536441, 32.71095197740702, 0.04269400572899962, 119.99988),
            (0.28289808890395257, 2713.1530608068283, 0.13824023667083488, 1.2e-4),
            (0.14308037110708796, 214.69689997147645, 0.24281169220994464, 120.0),
        ],
        30,
        0.0032063411902829497,
        ("triangular", 0.002459066960418486, 26.83704785485658),
    ),
]


def found_near_support_systems(impl: Any = None) -> list[Case]:
    """The four systems of ``_FOUND_NEAR_SUPPORT``, in its order (the cantilever last), in the
    classes of ``impl`` (``beamequip`` unless given)."""
    impl = _implementation(1, impl)
    out = []
    for desc, (EI, rhoA, L, sup), items, n, zb, (kind, td, xp) in _FOUND_NEAR_SUPPORT:
        beam = impl.Beam(EI, rhoA, L, supports=sup)
        system = impl.System(beam, [impl.Equipment(*i) for i in items], n, zb)
        load = getattr(impl.ImpactLoad, kind)(1.0, td, xp)
        out.append(Case(system, load, ("near-support",) * len(items), desc))
    return out


def reference_dt(system: Any) -> float:
    """min(1e-4 s, T/200), T the shortest period among the items and the fundamental [s]."""
    w = max([e.frequency for e in system.equipment] + [float(system.structure.frequencies(1)[0])])
    return min(1e-4, 2.0 * math.pi / w / 200.0)


def exact_peaks(case: Case) -> np.ndarray:
    """Exact peak |u_r| of every item over the default window (exact state space) [length]."""
    return np.asarray(
        case.system.peak_response(case.load, method="exact", dt=reference_dt(case.system))
    )


def compare_estimates(
    count: int, seed: int = 0, supports: str | Sequence[str] = "pinned-pinned"
) -> list[dict[str, Any]]:
    """The §4 estimate and the envelope estimate of every item of ``count`` random systems
    (``realistic_systems(count, seed, supports=supports)``) against the exact peak
    (:func:`exact_peaks`): one row per item, with ``system`` (its index), ``item``, ``kind``
    (tuned<l>/detuned/cluster), ``supports``, ``description``, ``exact``,
    ``spectrum`` (§4) with its ``formula``, ``envelope`` and ``bound`` [length], and the errors
    ``spectrum_error``, ``envelope_error`` (estimate/exact − 1) and ``bound_ratio``. Where the
    perturbation analysis refuses a system (an item coupled too strongly for first order), §4
    has no estimate: ``spectrum`` and ``spectrum_error`` are NaN and ``formula`` "refused"
    (the envelope estimate solves such a cluster on its block of the exact operator and refines
    it, docs/derivation.md Part IV §2)."""
    import warnings

    from ._errors import InvalidArgumentError
    from ._warnings import AccuracyWarning

    rows = []
    for k, case in enumerate(realistic_systems(count, seed, supports=supports)):
        ex = exact_peaks(case)
        with warnings.catch_warnings():  # the errors are the point here, not the advice
            warnings.simplefilter("ignore", AccuracyWarning)
            try:
                spec: list[Any] = list(case.system.peak_estimate(case.load))
            except InvalidArgumentError:  # the perturbation analysis refuses the system
                spec = [None] * len(ex)
            env = case.system.peak_estimate(case.load, method="envelope")
        for r, (x, s, e) in enumerate(zip(ex, spec, env, strict=True)):
            s_est = math.nan if s is None else s.estimate
            rows.append(
                {
                    "system": k,
                    "item": r,
                    "kind": case.items[r],
                    "supports": case.system.structure.supports,
                    "description": case.description,
                    "exact": float(x),
                    "spectrum": s_est,
                    "formula": "refused" if s is None else s.formula,
                    "envelope": e.estimate,
                    "bound": e.bound,
                    "spectrum_error": s_est / x - 1.0,
                    "envelope_error": e.estimate / x - 1.0,
                    "bound_ratio": e.bound / x,
                }
            )
    return rows
