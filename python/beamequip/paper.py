"""The numerical example of the paper (§5), in its consistent imperial units.

The beam of §5.2 has EI = 1.728e10 lb·in², ρA = 0.3729 lb·s²/in², L = 120 in, which give
Ω_1 = 147.54 rad/s and T_1 = 0.04259 s as the paper states. The SI values printed beside them
are not consistent with these: ρA = 2.571e4 kg/m should read 2571 kg/m and L = 3.658 m should
read 3.048 m (EI = 49.59 MN·m² is right). This module uses the imperial values throughout:
lengths in inches, forces in pounds, times in seconds.

Equipment sits at L/4 (Table 1, Figs. 3–4) or L/2 (Tables 1–2); the load is a rectangular
pulse of 0.05 s at 3L/4. The paper does not give the load's amplitude; every response is
linear in it, so the default is 1 lb.
"""

from __future__ import annotations

import math
from types import ModuleType
from typing import Any

import numpy as np

EI: float = 1.728e10
"""Bending stiffness [lb·in²] (§5.2)."""
RHOA: float = 0.3729
"""Mass per unit length [lb·s²/in²] (§5.2)."""
L: float = 120.0
"""Span [in] (§5.2)."""
X_QUARTER: float = L / 4
X_MID: float = L / 2
X_LOAD: float = 3 * L / 4
"""Load position x_p = 3L/4 [in] (§5.2)."""
PULSE_DURATION: float = 0.05
"""Duration of the rectangular impact pulse [s] (§5.2)."""
MASS_RATIOS: tuple[float, ...] = (0.001, 0.01, 0.1)
"""Effective mass ratios γ of Tables 1–2 and Figs. 3a–c."""
DAMPING_RATIO: float = 0.001
"""Equipment damping ratio ξ of Figs. 3a–c."""
N_MODES: int = 20
"""Beam modes retained by default (Ω_20 = 400 Ω_1: far above the pulse's content)."""


def _impl(impl: ModuleType | None) -> ModuleType:
    if impl is None:
        import beamequip

        return beamequip
    return impl


def beam(impl: ModuleType | None = None) -> Any:
    """The paper's beam (§5.2) as a ``Beam`` of ``impl`` (default: the C++ core)."""
    return _impl(impl).Beam(EI, RHOA, L)


def load(amplitude: float = 1.0, impl: ModuleType | None = None) -> Any:
    """The 0.05 s rectangular pulse of §5.2 at x_p = 3L/4; amplitude [lb]."""
    return _impl(impl).ImpactLoad.rectangular(amplitude, PULSE_DURATION, X_LOAD)


def system(
    mode: int = 1,
    mass_ratio: float = 0.01,
    detuning: float = 0.0,
    damping_ratio: float = DAMPING_RATIO,
    position: float = X_QUARTER,
    n_modes: int = N_MODES,
    impl: ModuleType | None = None,
) -> Any:
    """One item on the paper's beam, tuned to beam mode ``mode``.

    Parameters
    ----------
    mode : int
        Beam mode l the item is tuned to.
    mass_ratio : float
        γ_kl = 2m/(ρA L)·sin²(lπx/L).
    detuning : float
        α = (ω − Ω_l)/Ω, Ω = (ω + Ω_l)/2.
    damping_ratio : float
        Equipment damping ratio ξ.
    position : float
        Item position x [in] (L/4 or L/2 in the paper).
    n_modes : int
        Beam modes retained.
    impl : module, optional
        ``beamequip`` (default) or ``beamequip.reference``.
    """
    m = _impl(impl)
    b = m.Beam(EI, RHOA, L)
    item = m.Equipment.tuned(b, mode, mass_ratio, position, detuning, damping_ratio)
    return m.System(b, [item], n_modes)


def example_rows(dt: float = 1e-4, n_frequencies: int = 3) -> list[dict[str, Any]]:
    """The main job's summary: for each γ of the paper, item at L/4 tuned to mode 1.

    Returns one row per γ with the exact frequencies of the first modes [rad/s] and the
    Newmark peak of the equipment displacement [in] under a 1 lb pulse (``dt`` [s], window
    ``System.default_t_end``).
    """
    rows = []
    for gamma in MASS_RATIOS:
        s = system(mass_ratio=gamma)
        p = load()
        rows.append(
            {
                "gamma": gamma,
                "frequencies": list(s.modes().frequencies[:n_frequencies]),
                "t_end": s.default_t_end(p),
                "newmark_peak": float(s.peak_response(p, method="newmark", dt=dt)[0]),
            }
        )
    return rows


# --------------------------------------------------------------------------- §5.1 tables
def table1(impl: ModuleType | None = None, **kw: Any) -> list[dict[str, Any]]:
    """Table 1 regenerated: one item tuned to beam mode 1, at L/4 and at L/2, γ = 0.001, 0.01, 0.1.

    Each row: ``position`` [in], ``x_over_L``, ``gamma``, ``mode`` (combined mode j),
    ``tuned``, ``exact_frequency`` and ``perturbation_frequency`` [rad/s],
    ``relative_error``, ``shape_error`` (e_jᵀ M̄ e_j, e_j = exact − perturbation shape, both
    mass-normalized, signs aligned), and the paper's own formulas for comparison
    (``paper_frequency``, ``paper_relative_error``, ``paper_shape_error``).
    Keywords go to :func:`beamequip._tables.table` (``n_modes``, ``n_show``,
    ``tuning_threshold``, ``positions``, ``mass_ratios``).
    """
    from . import _tables

    return _tables.table(1, impl=_impl(impl), **kw)


def table2(impl: ModuleType | None = None, **kw: Any) -> list[dict[str, Any]]:
    """Table 2 regenerated: as :func:`table1` with the item tuned to beam mode 3."""
    from . import _tables

    return _tables.table(3, impl=_impl(impl), **kw)


def fig2_data(**kw: Any) -> dict[str, Any]:
    """Figs. 2a–2b: ρ/θ (Eqs. 3.2.12–3.2.13, corrected) over α for several ξ and γ.

    Returns ``alpha``, ``xi``, ``gamma``, ``rho_over_theta`` (nγ, nξ, nα), ``max_over_alpha``
    and ``argmax_alpha`` (nγ, nξ). The paper's claim ρ/θ < 0.04 at γ = ξ = 0.01 holds only for
    |α| < 0.05 or |α| > 0.2: the maximum is 0.050 at |α| = 0.0995
    (``docs/derivation.md (Part II)``).
    """
    from . import _tables

    return _tables.fig2_data(**kw)


# --------------------------------------------------------------------------- §5.2 figures
def fig3_data(
    gamma: float,
    detuning: Any = None,
    damping_ratio: float = DAMPING_RATIO,
    dt: float = 1e-4,
    threads: int | None = None,
    progress: bool = False,
) -> dict[str, Any]:
    """Fig. 3a–c: peak |u| of the item at L/4 against the detuning α, estimates and exact.

    The item is tuned to mode 1 with mass ratio ``gamma``; the 0.05 s pulse of 1 lb acts at
    3L/4. The paper's estimate is ``peak_response(method="spectrum")`` (Eq. 4.1.1 when
    detuned, Eq. 4.1.5 when tuned), beside it the envelope estimate
    (``method="envelope"``); the exact peak is the exact state-space solution sampled every
    ``dt`` over ``System.default_t_end``.

    Returns
    -------
    dict
        ``alpha`` (n,), ``estimate`` (§4), ``envelope`` and ``exact`` [in/lb] (n,),
        ``formula`` (n,), ``relative_error`` = estimate/exact − 1, ``envelope_error`` =
        envelope/exact − 1, ``gamma``, ``damping_ratio``.
    """
    from ._sweep import sweep

    if detuning is None:
        detuning = np.linspace(-0.3, 0.3, 61)
    alphas = np.asarray(detuning, dtype=float)
    res = sweep(
        system(mass_ratio=gamma, damping_ratio=damping_ratio),
        load(),
        mass_ratio=gamma,
        detuning=alphas,
        damping_ratio=damping_ratio,
        methods=("spectrum", "envelope", "exact"),
        mode=1,
        dt=dt,
        threads=threads,
        progress=progress,
    )
    est = res.peaks["spectrum"][0, :, 0, 0]
    env = res.peaks["envelope"][0, :, 0, 0]
    ex = res.peaks["exact"][0, :, 0, 0]
    return {
        "gamma": gamma,
        "damping_ratio": damping_ratio,
        "alpha": alphas,
        "estimate": est,
        "envelope": env,
        "exact": ex,
        "formula": res.formula[0, :, 0, 0],
        "relative_error": est / ex - 1.0,
        "envelope_error": env / ex - 1.0,
    }


def fig4_data(
    gamma: float = 0.01,
    damping_ratio: float = 0.05,
    detuning: float = 0.0,
    t_end: float = 2.0,
    dt: float = 1e-4,
) -> dict[str, Any]:
    """Fig. 4: the damped beat u(t) of the tuned item (α = 0, ξ = 0.05, γ = 0.01).

    Returns the closed-form history (§3.2, ``response(method="closed_form")``) and its
    envelope 2|Σ_j c_j q_j(t)| beside the exact one, the beat period measured from the
    exact history (the mean spacing of the minima of its envelope) next to the prediction
    2π/(θΩ) with θ of Eq. 3.2.12 (the paper: about 0.5 s), and the item's two peak
    estimates: §4's (``spectrum_estimate``) and the envelope estimate's record
    (``envelope_estimate``, ``envelope_bound`` [in/lb] and ``envelope_time`` [s], when it
    peaks).
    """
    s = system(mass_ratio=gamma, detuning=detuning, damping_ratio=damping_ratio)
    p = load()
    t = np.arange(int(round(t_end / dt)) + 1) * dt
    exact = s.response(p, t, method="exact").equipment_displacement[:, 0]
    cf = s.response(p, t, method="closed_form")
    closed = cf.equipment_displacement[:, 0]
    pair = s.modes(method="perturbation").tuned_pairs[0]
    envelope = s.peak_estimate(p, method="envelope")[0]
    A = pair.gamma - damping_ratio**2 + pair.alpha**2
    theta = math.sqrt(0.5 * (math.hypot(A, 2 * damping_ratio * pair.alpha) + A))
    return {
        "t": t,
        "exact": exact,
        "closed_form": closed,
        "closed_form_envelope": cf.equipment_envelope[:, 0],
        "beat_period_measured": _beat_period(t, exact, pair.Omega),
        "beat_period_predicted": 2 * math.pi / (theta * pair.Omega),
        "theta": theta,
        "Omega": pair.Omega,
        "spectrum_estimate": s.peak_estimate(p, method="spectrum")[0].estimate,
        "envelope_estimate": envelope.estimate,
        "envelope_bound": envelope.bound,
        "envelope_time": envelope.time,
    }


def _beat_period(t: np.ndarray, u: np.ndarray, carrier: float) -> float | None:
    """Mean spacing of the nodes of a beat u(t) whose carrier is ``carrier`` [rad/s].

    The envelope is sampled at every extremum of u (|u| at the crests and troughs, two per
    carrier period); a node is the smallest envelope value within five carrier periods on either
    side and below half of the largest there (the beat's nodes, not the ripple of the other
    modes), located between samples by the vertex of the parabola through the three envelope
    points around it.
    """
    k = (
        np.flatnonzero(
            (np.abs(u[1:-1]) >= np.abs(u[:-2]))
            & (np.abs(u[1:-1]) > np.abs(u[2:]))
            & (np.sign(u[1:-1]) != 0)
        )
        + 1
    )
    # keep one extremum per half carrier period (the largest), so ripple does not split them
    half = math.pi / carrier
    crest_t: list[float] = []
    crest_u: list[float] = []
    for i in k:
        if crest_t and t[i] - crest_t[-1] < 0.5 * half:
            if abs(u[i]) > crest_u[-1]:
                crest_t[-1], crest_u[-1] = t[i], abs(u[i])
            continue
        crest_t.append(t[i])
        crest_u.append(abs(u[i]))
    te, ee = np.asarray(crest_t), np.asarray(crest_u)
    nodes = []
    window = 5 * 2 * math.pi / carrier
    for j in range(1, ee.size - 1):
        near = np.abs(te - te[j]) <= window
        if te[j] - window < te[0] or te[j] + window > te[-1]:
            continue  # the window must lie inside the record
        if ee[j] == ee[near].min() and ee[j] < 0.5 * ee[near].max():
            x0, x1, x2 = te[j - 1], te[j], te[j + 1]
            y0, y1, y2 = ee[j - 1], ee[j], ee[j + 1]
            den = (x0 - x1) * (x0 - x2) * (x1 - x2)
            a = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / den
            b = (x2 * x2 * (y0 - y1) + x1 * x1 * (y2 - y0) + x0 * x0 * (y1 - y2)) / den
            nodes.append(-b / (2 * a) if a > 0 else x1)
    if len(nodes) < 2:
        return None  # fewer than two nodes in the window: no period to measure
    return float(np.mean(np.diff(nodes)))


def peak_table(
    detunings: tuple[float, ...] = (-0.1, 0.0, 0.1),
    mass_ratios: tuple[float, ...] = MASS_RATIOS,
    dt: float = 1e-4,
) -> list[dict[str, Any]]:
    """The estimates against the exact peak for a few (γ, α): the main job's summary of §5.2.

    Each row: ``gamma``, ``alpha``, the paper's estimate (§4) ``estimate`` with its
    ``formula``, the envelope estimate ``envelope`` and its ``bound``, the ``exact`` peak
    [in/lb], ``relative_error`` (§4) and ``envelope_error``.
    """
    rows = []
    for gamma in mass_ratios:
        for alpha in detunings:
            s = system(mass_ratio=gamma, detuning=alpha)
            p = load()
            est = s.peak_estimate(p)[0]
            env = s.peak_estimate(p, method="envelope")[0]
            exact = float(s.peak_response(p, method="exact", dt=dt)[0])
            rows.append(
                {
                    "gamma": gamma,
                    "alpha": alpha,
                    "estimate": est.estimate,
                    "formula": est.formula,
                    "envelope": env.estimate,
                    "bound": env.bound,
                    "exact": exact,
                    "relative_error": est.estimate / exact - 1.0,
                    "envelope_error": env.estimate / exact - 1.0,
                }
            )
    return rows
