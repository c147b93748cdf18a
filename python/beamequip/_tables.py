r"""The paper's Tables 1–2 and Fig. 2 regenerated (behind :mod:`beamequip.paper`).

* :func:`table1` / :func:`table2`: exact against perturbation frequencies and
  mode-shape errors (§5.1) for one item at L/4 and at L/2, γ = 0.001, 0.01,
  0.1, tuned to beam mode 1 (Table 1) or 3 (Table 2); beside them the paper's own printed
  formulas (:func:`paper_shapes`), evaluated for comparison.
* :func:`rho_over_theta` / :func:`fig2_data`: ρ/θ of Eqs. 3.2.12–3.2.13
  (re-derived: the roots of the damped tuned 2×2 block, see
  ``docs/derivation.md (Part II)``).
* :func:`threshold_sweep`: the α-sweep behind the default tuning threshold.

Every system is built and solved by ``impl``: the C++ core (``beamequip``, the default) or
the NumPy twin (``beamequip.reference``, which the tests pass). The paper's beam is that of
:mod:`beamequip.paper`.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from types import ModuleType
from typing import Any

import numpy as np

from .paper import EI, RHOA, L

__all__ = [
    "TABLE_N_MODES",
    "shape_error",
    "paper_shapes",
    "table",
    "table1",
    "table2",
    "rho_theta",
    "rho_over_theta",
    "fig2_data",
    "threshold_sweep",
]

TABLE_N_MODES: int = 10
"""Beam modes kept for Tables 1–2.

The exact and the perturbation results are compared within the same
truncated model; what truncation itself changes in the shown modes is the
second-order pull of the dropped modes, ~ γ_i Ω²/Ω_i² ∝ γ/i⁴ for i > n:
going from n = 10 to n = 40 moves the exact frequencies of the first five
modes by less than 1e-5 relative at γ = 0.1 (checked in the tests).
"""


def shape_error(exact: np.ndarray, approx: np.ndarray, M: np.ndarray) -> float:
    r""":math:`e^T\bar M e`, :math:`e = \varphi^{exact} - \varphi^{apx}` (§5.1).

    Both shapes are first mass-normalized (:math:`\varphi^T\bar M\varphi = 1`)
    and the approximate one's sign is aligned with the exact one's
    (:math:`\varphi^{apx\,T}\bar M\varphi^{exact} \ge 0`).
    """
    e = exact / math.sqrt(float(exact @ M @ exact))
    a = approx / math.sqrt(float(approx @ M @ approx))
    if float(a @ M @ e) < 0.0:
        a = -a
    d = e - a
    return float(d @ M @ d)


def _implementation(impl: ModuleType | None) -> ModuleType:
    """``impl``, or the C++ core by default."""
    if impl is None:
        import beamequip

        return beamequip
    return impl


def paper_shapes(system: Any, item: int, mode: int) -> tuple[np.ndarray, np.ndarray]:
    r"""The paper's modal matrix for one tuned pair, Eqs. 3.1.1–3.1.8 as corrected.

    Item ``item`` (k) is tuned to beam mode ``mode`` (l); every other item and
    mode is detuned. Returned *as the paper writes them*: first order, not
    normalized — the pair's vectors have :math:`\psi^T\bar M\psi \approx 1 + \zeta^2`
    (consistent with the modal mass :math:`(1+\zeta^2) I` of Eq. 3.2.4).

    * eigenvalues: :math:`\omega_r^2` (r ≠ k, Eq. 3.1.1), :math:`\Omega_i^2`
      (i ≠ l, Eq. 3.1.2), :math:`\Omega^2[1 \pm (\gamma_{kl}+\alpha^2)^{1/2}]`
      (Eqs. 3.1.3–3.1.4, exponent 1/2);
    * detuned columns (Eq. 3.1.5 = Eq. 2.1.5): item r: :math:`m_r^{-1/2}` at r and
      :math:`\mu_{ri}/(\omega_r^2-\Omega_i^2)` at beam mode i; beam mode i: 1 at i
      and :math:`m_r^{-1/2}\mu_{ri}/(\Omega_i^2-\omega_r^2)` at item r;
      :math:`\mu_{ri} = -\omega_r^2 g_{ri}`;
    * the pair (Eqs. 3.1.6–3.1.8 with corrected signs and indices), upper (k):
      :math:`m_k^{-1/2}` at k, :math:`-\zeta` at l,
      :math:`m_r^{-1/2}\omega_r^2 g_{rl}\zeta/(\Omega^2-\omega_r^2)` at item r,
      :math:`-\Omega^2 g_{ki}/(\Omega^2-\Omega_i^2)` at mode i; lower (l):
      :math:`\zeta m_k^{-1/2}` at k, 1 at l,
      :math:`-m_r^{-1/2}\omega_r^2 g_{rl}/(\Omega^2-\omega_r^2)` at item r,
      :math:`\Omega^2 g_{ki}\zeta/(\Omega_i^2-\Omega^2)` at mode i.

    Returns
    -------
    (eigenvalues (N,), shapes (N, N)), sorted by eigenvalue.
    """
    b = system.beam
    items = system.equipment
    n, m = system.n_modes, len(items)
    N = m + n
    ms = np.array([e.mass for e in items])
    w = np.array([e.frequency for e in items])
    W = b.frequencies(n)
    g = np.array(
        [[math.sqrt(e.mass) * b.mode_shape(i, e.x) for i in range(1, n + 1)] for e in items]
    ).reshape(m, n)
    k, l = item, mode - 1
    lam: list[float] = []
    cols: list[np.ndarray] = []
    for r in range(m):
        if r == k:
            continue
        v = np.zeros(N)
        v[r] = ms[r] ** -0.5
        v[m:] = -(w[r] ** 2) * g[r] / (w[r] ** 2 - W**2)
        lam.append(w[r] ** 2)
        cols.append(v)
    for i in range(n):
        if i == l:
            continue
        v = np.zeros(N)
        v[m + i] = 1.0
        v[:m] = ms**-0.5 * (-(w**2) * g[:, i]) / (W[i] ** 2 - w**2)
        lam.append(W[i] ** 2)
        cols.append(v)
    Om = 0.5 * (w[k] + W[l])
    alpha = (w[k] - W[l]) / Om
    gkl = g[k, l]
    rad = math.sqrt(gkl * gkl + alpha * alpha)
    zeta = (rad - alpha) / gkl  # Eq. 3.1.9, signed
    up = np.zeros(N)
    lo = np.zeros(N)
    up[k], up[m + l] = ms[k] ** -0.5, -zeta
    lo[k], lo[m + l] = zeta * ms[k] ** -0.5, 1.0
    for r in range(m):
        if r != k:
            up[r] = ms[r] ** -0.5 * w[r] ** 2 * g[r, l] * zeta / (Om**2 - w[r] ** 2)
            lo[r] = -(ms[r] ** -0.5) * w[r] ** 2 * g[r, l] / (Om**2 - w[r] ** 2)
    for i in range(n):
        if i != l:
            up[m + i] = -(Om**2) * g[k, i] / (Om**2 - W[i] ** 2)
            lo[m + i] = Om**2 * g[k, i] * zeta / (W[i] ** 2 - Om**2)
    lam += [Om**2 * (1.0 + rad), Om**2 * (1.0 - rad)]
    cols += [up, lo]
    order = np.argsort(lam, kind="stable")
    return np.asarray(lam)[order], np.column_stack(cols)[:, order]


def table(
    mode: int,
    positions: Iterable[float] = (L / 4, L / 2),
    mass_ratios: Iterable[float] = (0.001, 0.01, 0.1),
    n_modes: int = TABLE_N_MODES,
    n_show: int | None = 5,
    tuning_threshold: float | None = None,
    impl: ModuleType | None = None,
) -> list[dict[str, Any]]:
    r"""Rows of Table 1 (``mode=1``) or Table 2 (``mode=3``).

    One item, exactly tuned (α = 0) to beam mode ``mode`` at each position,
    for each effective mass ratio γ.

    Returns
    -------
    list of dict
        One row per (position, γ, combined mode j = 1..n_show) with keys:
        ``position`` [in], ``x_over_L``, ``gamma``, ``mode`` (j, 1-based),
        ``tuned`` (j is one of the two tuned modes),
        ``exact_frequency``, ``perturbation_frequency`` [rad/s],
        ``relative_error`` = (perturbation − exact)/exact,
        ``shape_error`` = :math:`e_j^T\bar M e_j` (both shapes mass-normalized,
        signs aligned), ``shape_error_first_order`` (the same with the
        perturbation shape as returned, normalized only to first order),
        ``paper_frequency`` (Eqs. 3.1.3–3.1.4 for the tuned modes; the
        unperturbed frequency, Eqs. 2.1.1–2.1.2/3.1.1–3.1.2, otherwise),
        ``paper_relative_error`` and ``paper_shape_error`` (the same error for the
        paper's vectors of :func:`paper_shapes`, *not* normalized, as the paper
        seems to have computed it: about 2(1 - 2^-1/2)^2 = 0.17 in the tuned pair
        at any γ, its "essentially independent of the mass ratio").

    ``impl`` is the implementation that builds and solves the systems: a module with
    ``Beam``, ``Equipment``, ``System`` (default: the C++ core; the tests also pass
    ``beamequip.reference``); ``tuning_threshold`` defaults to its
    ``DEFAULT_TUNING_THRESHOLD``.
    """
    I = _implementation(impl)
    if tuning_threshold is None:
        tuning_threshold = I.DEFAULT_TUNING_THRESHOLD
    b = I.Beam(EI, RHOA, L)
    make_item, make_system = I.Equipment.tuned, I.System
    rows: list[dict[str, Any]] = []
    for x in positions:
        for gamma in mass_ratios:
            item = make_item(b, mode, gamma, x)
            s = make_system(b, [item], n_modes)
            ex = s.modes()
            pt = s.modes(method="perturbation", tuning_threshold=tuning_threshold)
            M = s.M
            N = s.n_dof
            lam_p, Phi_p = paper_shapes(s, 0, mode)
            paper = np.sqrt(lam_p)
            # the tuned pair: the two combined modes nearest to Omega_l
            Om_l = float(b.frequencies(mode)[mode - 1])
            j_lo, j_hi = (int(j) for j in np.sort(np.argsort(np.abs(paper - Om_l))[:2]))
            shown = N if n_show is None else min(n_show, N)
            for j in range(shown):
                fe, fp = float(ex.frequencies[j]), float(pt.frequencies[j])
                first = pt.shapes[:, j]
                d = ex.shapes[:, j] - (first if first @ M @ ex.shapes[:, j] >= 0 else -first)
                rows.append(
                    {
                        "position": float(x),
                        "x_over_L": float(x) / L,
                        "gamma": float(gamma),
                        "mode": j + 1,
                        "tuned": j in (j_lo, j_hi),
                        "exact_frequency": fe,
                        "perturbation_frequency": fp,
                        "relative_error": (fp - fe) / fe,
                        "shape_error": shape_error(ex.shapes[:, j], first, M),
                        "shape_error_first_order": float(d @ M @ d),
                        "paper_frequency": float(paper[j]),
                        "paper_relative_error": (float(paper[j]) - fe) / fe,
                        "paper_shape_error": _raw_error(ex.shapes[:, j], Phi_p[:, j], M),
                    }
                )
    return rows


def _raw_error(exact: np.ndarray, approx: np.ndarray, M: np.ndarray) -> float:
    """e^T M e with the approximate shape as given (signs aligned, not normalized)."""
    a = approx if float(approx @ M @ exact) >= 0.0 else -approx
    d = exact - a
    return float(d @ M @ d)


def table1(**kw: Any) -> list[dict[str, Any]]:
    """Table 1: item tuned to beam mode 1 (see :func:`table`)."""
    return table(1, **kw)


def table2(**kw: Any) -> list[dict[str, Any]]:
    """Table 2: item tuned to beam mode 3 (see :func:`table`)."""
    return table(3, **kw)


# --------------------------------------------------------------------- Fig. 2
def rho_theta(alpha: Any, xi: Any, gamma: Any) -> tuple[np.ndarray, np.ndarray]:
    r"""θ and ρ of Eqs. 3.2.12–3.2.13 (corrected), broadcasting over the inputs.

    With :math:`A = \gamma - \xi^2 + \alpha^2` and
    :math:`R = (A^2 + 4\xi^2\alpha^2)^{1/2}`:
    :math:`\theta = [(R + A)/2]^{1/2}`, :math:`\rho = [(R - A)/2]^{1/2}`
    (so :math:`\theta^2 - \rho^2 = A`, :math:`\theta\rho = |\alpha|\xi`). The damped
    tuned pair's roots are
    :math:`s = \Omega[-(\xi \pm \rho)/2 + i(1 \pm \theta/2)]` to first order.
    """
    a = np.asarray(alpha, dtype=np.float64)
    x = np.asarray(xi, dtype=np.float64)
    g = np.asarray(gamma, dtype=np.float64)
    A = g - x * x + a * a
    B = 2.0 * np.abs(a) * x  # = 2 theta rho
    R = np.hypot(A, B)
    # R + A and R - A without cancellation: (R+A)(R-A) = B^2
    with np.errstate(divide="ignore", invalid="ignore"):
        RpA = np.where(A >= 0.0, R + A, np.where(R - A > 0, B * B / (R - A), 0.0))
        RmA = np.where(A >= 0.0, np.where(R + A > 0, B * B / (R + A), 0.0), R - A)
    return np.sqrt(0.5 * RpA), np.sqrt(0.5 * RmA)


def rho_over_theta(alpha: Any, xi: Any, gamma: Any) -> np.ndarray:
    r"""ρ/θ = 2|α|ξ/(R + A) (Fig. 2), broadcasting; inf where θ = 0."""
    theta, rho = rho_theta(alpha, xi, gamma)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(theta > 0.0, rho / np.where(theta > 0, theta, 1.0), np.inf)


def fig2_data(
    alphas: Any = None,
    xis: Iterable[float] = (0.001, 0.005, 0.01, 0.02, 0.05),
    gammas: Iterable[float] = (0.001, 0.01, 0.1),
) -> dict[str, Any]:
    r"""ρ/θ over α for each (ξ, γ) (Figs. 2a–2b).

    Returns
    -------
    dict
        ``alpha`` (nα,), ``xi`` (nξ,), ``gamma`` (nγ,), ``rho_over_theta``
        (nγ, nξ, nα), ``max_over_alpha`` (nγ, nξ) and ``argmax_alpha`` (nγ, nξ).
        The maximum over α of ρ/θ lies at :math:`\alpha^2 = \gamma - \xi^2`
        (for γ > ξ²) and is ≈ :math:`\xi/(2(\gamma - \xi^2)^{1/2})`.
    """
    if alphas is None:
        alphas = np.linspace(-0.5, 0.5, 2001)
    a = np.asarray(alphas, dtype=np.float64)
    x = np.asarray(list(xis), dtype=np.float64)
    g = np.asarray(list(gammas), dtype=np.float64)
    r = rho_over_theta(a[None, None, :], x[None, :, None], g[:, None, None])
    k = np.argmax(r, axis=2)
    return {
        "alpha": a,
        "xi": x,
        "gamma": g,
        "rho_over_theta": r,
        "max_over_alpha": np.take_along_axis(r, k[..., None], axis=2)[..., 0],
        "argmax_alpha": a[k],
    }


# ------------------------------------------------------------ threshold sweep
def threshold_sweep(
    thresholds: Iterable[float] = (1.0, 2.0, 3.0, 5.0, 8.0),
    mass_ratios: Iterable[float] = (0.001, 0.01, 0.1),
    cases: Iterable[tuple[int, float]] = ((1, L / 4), (1, L / 2), (3, L / 4), (3, L / 2)),
    alphas: Any = None,
    n_modes: int = TABLE_N_MODES,
    impl: ModuleType | None = None,
) -> list[dict[str, Any]]:
    r"""Largest errors over an α sweep for each tuning threshold τ.

    For each (τ, γ, tuned mode, position): the largest relative frequency
    error and the largest shape error :math:`e^T\bar M e` over all modes and
    all α of the sweep (default: 161 values in [−0.4, 0.4]), and the same at
    α = 0.
    """
    if alphas is None:
        alphas = np.linspace(-0.4, 0.4, 161)
    al = np.asarray(alphas, dtype=np.float64)
    I = _implementation(impl)
    b = I.Beam(EI, RHOA, L)
    out: list[dict[str, Any]] = []
    for mode, x in cases:
        for gamma in mass_ratios:
            systems = [I.System(b, [I.Equipment.tuned(b, mode, gamma, x, a)], n_modes) for a in al]
            exact = [s.modes() for s in systems]
            for tau in thresholds:
                fe = np.zeros(al.size)
                se = np.zeros(al.size)
                for k, (s, ex) in enumerate(zip(systems, exact, strict=True)):
                    pt = s.modes(method="perturbation", tuning_threshold=tau)
                    fe[k] = np.max(np.abs(pt.frequencies - ex.frequencies) / ex.frequencies)
                    se[k] = max(
                        shape_error(ex.shapes[:, j], pt.shapes[:, j], s.M) for j in range(s.n_dof)
                    )
                k0 = int(np.argmin(np.abs(al)))
                out.append(
                    {
                        "tau": float(tau),
                        "gamma": float(gamma),
                        "mode": mode,
                        "x_over_L": x / L,
                        "max_frequency_error": float(fe.max()),
                        "alpha_at_max_frequency_error": float(al[int(np.argmax(fe))]),
                        "max_shape_error": float(se.max()),
                        "frequency_error_tuned": float(fe[k0]),
                        "shape_error_tuned": float(se[k0]),
                    }
                )
    return out
