r"""Closed-form equipment response (§2.2, §3.2) and peak estimates (§4).

Every Green's function of the first-order modal model is written as a sum of
complex exponentials,

.. math::  Y(t) = \sum_j 2\,\mathrm{Re}\Big[c_j\int_0^t e^{s_j(t-\tau)}p(\tau)\,d\tau\Big],

with poles :math:`s_j` in the upper half plane and one coefficient vector
:math:`c_j` per pole over all N unknowns (the m equipment rows and the n
beam-modal rows of the first-order mode vectors):

* a detuned equipment mode r (Eqs. 2.2.1–2.2.2) and a detuned beam mode i
  (Eq. 2.2.3) are single-degree-of-freedom oscillators,
  :math:`h_{\omega,\xi}(t) = e^{-\xi\omega t}\sin(\omega_d t)/\omega_d
  = 2\,\mathrm{Re}[e^{st}/(2i\omega_d)]`, :math:`s = -\xi\omega + i\omega_d`;
* a tuned pair (item k, beam mode l) is the 2×2 system of Eqs. 3.2.3–3.2.5,
  inverted by the Laplace transform and residues (Eqs. 3.2.6–3.2.8) to first
  order: two poles near :math:`i\Omega`.

The convolution of :math:`e^{s(t-\tau)}` with a linear load segment is exact
(:math:`\varphi_1, \varphi_2` functions), so the histories carry no
quadrature error: what separates them from :func:`~.exact.exact_response` is
the first-order perturbation model alone.

Peak estimates: SRSS (Eq. 4.1.1, re-derived from Eq. 2.2.4: the
contributions of all beam modes to the item's own modal coordinate add before
squaring) for detuned items, and the tuned estimate (Eqs. 4.1.5/4.1.7) for an
item of a tuned pair, with the *residual* (free-vibration) pseudo-velocity
spectrum at :math:`(\Omega, \xi/2)`. Derivations: ``docs/derivation.md (Part III)``.
"""

from __future__ import annotations

import cmath
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from . import _validate as _v
from ._constants import DEFAULT_TUNING_THRESHOLD
from .perturbation import perturbation_modes
from .poles import first_order_pole_model
from .results import TimeHistory
from .spectrum import response_spectrum

__all__ = [
    "ClosedFormHistory",
    "PeakEstimate",
    "pair_parameters",
    "closed_form_response",
    "peak_estimate",
    "peak_estimate_array",
]

_SPECTRA = ("residual_psv", "residual_sv", "psv", "sv")


# ---------------------------------------------------------------------- pairs
def pair_parameters(gamma: float, alpha: float, xi: float) -> tuple[float, float]:
    r"""θ and ρ of Eqs. 3.2.12–3.2.13 (corrected).

    With :math:`a = \gamma - \xi^2 + \alpha^2` and :math:`b = 2\xi\alpha`,
    :math:`\theta + i\rho = \sqrt{a + ib}`:

    .. math::  \theta = \tfrac{1}{\sqrt2}\{[a^2 + 4\xi^2\alpha^2]^{1/2} + a\}^{1/2},\qquad
               \rho = \tfrac{\mathrm{sgn}(\alpha\xi)}{\sqrt2}\{[a^2 + 4\xi^2\alpha^2]^{1/2} - a\}^{1/2}.

    The pair's poles are :math:`s = \Omega[-\xi/2 \pm \rho/2 + i(1 \mp \theta/2)]`.
    """
    z = cmath.sqrt(complex(gamma - xi * xi + alpha * alpha, 2.0 * xi * alpha))
    return z.real, z.imag


# ---------------------------------------------------------------------- model
@dataclass
class _Model:
    poles: np.ndarray  # (nP,) complex
    coefs: np.ndarray  # (N, nP) complex: Y = sum_j 2 Re[coefs[:, j] (e^{s_j .} * p)]
    pairs: list
    # per item the SRSS ingredients: list of (coefficient, omega, xi)
    srss: list
    # per pair: dict of the tuned-estimate ingredients
    tuned: dict
    # the paper's model (every cluster one item tuned to one mode), or the general one
    paper: bool = True


def _sdof_pole(w: float, xi: float) -> tuple[complex, complex]:
    """Pole and residue factor of h_{w,xi} = 2 Re[e^{st}/(2 i w_d)]."""
    wd = w * math.sqrt(1.0 - xi * xi)
    return complex(-xi * w, wd), 1.0 / (2j * wd)


def _ratio(num: float, den: float, item: int, mode: int) -> float:
    """A first-order coefficient num/den: 0 without coupling (num == 0); a coupled
    exact resonance (den == 0) only a tuned pair can represent."""
    if num == 0.0:
        return 0.0
    if den == 0.0:
        _v.fail(
            "pairs",
            f"to contain every resonant (item, mode) pair (equipment[{item}] and "
            f"beam mode {mode} have equal frequencies)",
            "no such pair",
            item=item,
        )
    return num / den


def _build(system: Any, xp: float, tau: float) -> _Model:
    r"""First-order modal model of §2.1/§3.1 and its Green's functions.

    Transformed space :math:`\psi' = (\sqrt{m_r}u_r, U_i)`;
    :math:`W_{r,m+i} = -\omega_r^2 g_{ri}` (Eq. 1.12). Zeroth-order basis:
    unit vectors for detuned items/modes, :math:`v_+ = e_k - \zeta e_{m+l}`,
    :math:`v_- = \zeta e_k + e_{m+l}` for a tuned pair; first-order
    corrections :math:`\sum_j (e_j^T W v)/(\lambda^{(0)} - \lambda^{(0)}_j) e_j`
    over the unit vectors outside the vector's own block, where a unit vector
    of a pair has :math:`\lambda^{(0)} = \Omega^2` (the degenerate value).
    """
    st = system.structure
    n = int(system.n_modes)
    eq = list(system.equipment)
    m = len(eq)
    zeta = np.asarray(system.damping_ratios, dtype=np.float64)  # per mode
    Om = np.asarray(st.frequencies(n), dtype=np.float64)
    n_dof = m + n
    phi_p = np.array(st.mode_shapes(n, xp), dtype=np.float64)
    phi_r = np.array([st.mode_shapes(n, e.x) for e in eq], dtype=np.float64).reshape(m, n)
    # couplings at a node are exactly 0 (no 0/0 at an exact resonance with a node)
    for i in range(n):
        if st.is_node_value(i + 1, phi_p[i]):
            phi_p[i] = 0.0
        for r in range(m):
            if st.is_node_value(i + 1, phi_r[r, i]):
                phi_r[r, i] = 0.0
    mass = np.array([e.mass for e in eq], dtype=np.float64)
    w = np.array([e.frequency for e in eq], dtype=np.float64)
    xi = np.array([e.damping_ratio for e in eq], dtype=np.float64)
    for i in np.flatnonzero(zeta >= 1.0)[:1]:
        _v.fail(
            system._damping_parameter(int(i)),
            "< 1 for the closed form (under-damped)",
            float(zeta[i]),
        )
    for r in np.flatnonzero(xi >= 1.0)[:1]:
        _v.fail(
            f"equipment[{r}].damping_ratio",
            "< 1 for the closed form (under-damped)",
            xi[r],
            item=int(r),
        )
    sq = np.sqrt(mass)
    g = sq[:, None] * phi_r  # signed sqrt of the effective mass ratios
    structure = perturbation_modes(system, tuning_threshold=tau)
    if not all(len(c.items) == 1 and len(c.modes) == 1 for c in structure.clusters):
        return _general(system, xp, tau)
    pairs = list(structure.tuned_pairs)
    item_pair = {}
    mode_pair = {}
    for p in pairs:
        item_pair[p.item] = p
        mode_pair[p.mode - 1] = p
    lam_item = np.where([r in item_pair for r in range(m)], 0.0, w * w)
    for r, p in item_pair.items():
        lam_item[r] = p.Omega**2
    lam_mode = Om * Om
    for i, p in mode_pair.items():
        lam_mode[i] = p.Omega**2
    Wrm = -(w * w)[:, None] * g  # W_{r, m+i}, (m, n)

    poles: list[complex] = []
    coefs: list[np.ndarray] = []
    srss: list[list] = [[] for _ in range(m)]

    # --- detuned equipment modes (Eqs. 2.1.3-2.1.5, 2.2.1-2.2.2)
    for r in range(m):
        if r in item_pair:
            continue
        # D_r = sum_i W_{m+i,r}/(omega_r^2 - lambda0_i) phi_i(x_p): all beam
        # modes add into ONE modal load (the SRSS of Eq. 4.1.1 must square the sum)
        comp = np.array([_ratio(Wrm[r, i], w[r] ** 2 - lam_mode[i], r, i + 1) for i in range(n)])
        D = float(np.sum(comp * phi_p))
        cr = np.zeros(n_dof, dtype=complex)
        s, fac = _sdof_pole(w[r], xi[r])
        cr[r] = D / sq[r] * fac
        cr[m:] = comp * D * fac  # beam rows of psi_r: W_{m+i,r}/(omega_r^2 - lambda0_i)
        poles.append(s)
        coefs.append(cr)
        srss[r].append((D / sq[r], w[r], xi[r]))

    # --- detuned beam modes (Eq. 2.2.3); equipment rows m_r^{-1/2} W_{r,m+i}/(Omega_i^2 - lambda0_r)
    for i in range(n):
        if i in mode_pair:
            continue
        if phi_p[i] == 0.0:
            continue
        rows = np.array([_ratio(Wrm[r, i], Om[i] ** 2 - lam_item[r], r, i + 1) for r in range(m)])
        rows = rows / sq  # (m,)
        s, fac = _sdof_pole(Om[i], zeta[i])
        c = np.zeros(n_dof, dtype=complex)
        c[:m] = rows * phi_p[i] * fac
        c[m + i] = phi_p[i] * fac
        poles.append(s)
        coefs.append(c)
        for r in range(m):
            srss[r].append((rows[r] * phi_p[i], Om[i], zeta[i]))

    # --- tuned pairs (Eqs. 3.2.3-3.2.9 by residues)
    tuned = {}
    for p in pairs:
        k, l = p.item, p.mode - 1
        z, R, Omg = p.zeta, math.sqrt(p.alpha**2 + p.gamma), p.Omega
        N = 1.0 + z * z
        # modal loads a_+ = v_+^T P' + corrections, a_- likewise (Eq. 3.2.5's p)
        # first-order components of v_+, v_- toward the beam modes i != l (via W_{m+i,k})
        beam_comp = np.array(
            [0.0 if i == l else _ratio(Wrm[k, i], Omg**2 - lam_mode[i], k, i + 1) for i in range(n)]
        )
        corr = float(np.sum(beam_comp * phi_p))
        a = np.array([-z * phi_p[l] + corr, phi_p[l] + z * corr])
        # rows of (psi_+, psi_-) in real space, all N unknowns
        rows = np.zeros((n_dof, 2))
        rows[k] = np.array([1.0, z]) / sq[k]
        for r in range(m):
            if r == k:
                continue
            # e_r^T W v_+ = W_{r,m+l}(-zeta), e_r^T W v_- = W_{r,m+l}
            rows[r] = (
                np.array([-z, 1.0]) * _ratio(Wrm[r, l], Omg**2 - lam_item[r], r, l + 1) / sq[r]
            )
        rows[m + l] = np.array([-z, 1.0])
        # e_{m+i}^T W v_+ = W_{m+i,k}, e_{m+i}^T W v_- = W_{m+i,k} zeta
        rows[m:, 0] += beam_comp
        rows[m:, 1] += z * beam_comp
        # 2x2 damping (Eq. 3.2.4, plus beam damping of mode l) and stiffness
        ce = 2.0 * xi[k] * Omg * np.array([[1.0, z], [z, z * z]])
        cb = 2.0 * zeta[l] * Omg * np.array([[z * z, -z], [-z, 1.0]])
        cc = ce + cb
        G = np.diag([R, -R]).astype(complex) + 1j * cc / (N * Omg)
        tr = G[0, 0] + G[1, 1]
        det = G[0, 0] * G[1, 1] - G[0, 1] * G[1, 0]
        disc = cmath.sqrt(tr * tr / 4.0 - det)
        if abs(disc) < 1e-6 * max(R, 1e-300):
            disc = 1e-6 * max(R, 1e-300)  # double root: split symmetrically (O(1e-12) error)
        wr = [-tr / 2.0 + disc, -tr / 2.0 - disc]
        for j in range(2):
            wj, wo = wr[j], wr[1 - j]
            Q = np.eye(2) * wj + G
            adj = np.array([[Q[1, 1], -Q[0, 1]], [-Q[1, 0], Q[0, 0]]])
            res = adj / (2j * N * Omg * (wj - wo))
            sj = 1j * Omg - 1j * Omg * wj / 2.0
            poles.append(sj)
            coefs.append(rows @ (res @ a))
        # ingredients of the tuned estimate (Eq. 4.1.5): beat rate theta and
        # mean decay xi_m of the envelope, from the pole pair
        theta = abs(disc.real)
        rho = abs(disc.imag)
        xi_m = (tr / 2.0).imag  # = xi (+ zeta_b) : envelope e^{-xi_m Omega t / 2}
        tuned[k] = dict(
            pair=p, theta=theta, rho=rho, xi=xi_m, Omega=Omg, amp=abs(phi_p[l] * phi_r[k, l])
        )
        # non-dominant part of u_k from the pair: the load S (1, zeta) drives
        # m_k^{-1/2}(h_+ + zeta^2 h_-)/N S ~ m_k^{-1/2} S h_Omega
        srss[k].append((corr / sq[k], Omg, 0.5 * xi_m))
        # the pair's two modes as uncoupled SDOFs for the SRSS of other items
        for j in range(2):
            sj = poles[-2 + j]
            wj = abs(sj)
            xj = -sj.real / wj
            # modal load of mode j: a_j / N ; equipment row r: rows[r, j]
            for r in range(m):
                if r != k:
                    srss[r].append((rows[r, j] * a[j] / N, wj, xj))
    return _Model(
        np.array(poles, dtype=complex),
        np.array(coefs, dtype=complex).T.reshape(n_dof, -1)
        if coefs
        else np.zeros((n_dof, 0), complex),
        pairs,
        srss,
        tuned,
    )


def _general(system: Any, xp: float, tau: float) -> _Model:
    """The general first-order model (every cluster; the core's ``closed_form_model``): the
    poles of the first-order pole model, one SRSS term per pole with the coefficient
    2 ω_d |R_rj| (``docs/derivation.md (Part IV)`` §6)."""
    pm = first_order_pole_model(system, xp, tau, all_rows=True)
    m = int(system.n_equipment)
    srss: list[list[tuple[float, float, float]]] = [[] for _ in range(m)]
    for j in range(len(pm)):
        wd = float(pm.poles[j].imag)
        if not wd > 0.0:
            continue  # a real pole has no oscillator of the spectrum
        for r in range(m):
            srss[r].append(
                (2.0 * wd * float(abs(pm.residues[r, j])), pm.frequency(j), pm.damping_ratio(j))
            )
    assert pm.all_residues is not None
    coefs = pm.all_residues * (0.5 * pm.weights)[None, :]  # Y = sum 2 Re[(w/2) R q]
    return _Model(pm.poles.copy(), coefs, [], srss, {}, paper=False)


# ---------------------------------------------------------------------- convolution
def _phi12(z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    r""":math:`\varphi_1(z) = (e^z - 1)/z`, :math:`\varphi_2(z) = (e^z - 1 - z)/z^2`.

    Taylor series for |z| < 1 (20 terms: remainder < 1/22! ≈ 1e-21), the closed
    forms otherwise (no cancellation there)."""
    z = np.asarray(z, dtype=complex)
    small = np.abs(z) < 1.0
    p1 = np.empty_like(z)
    p2 = np.empty_like(z)
    zs = z[small]
    t1 = np.zeros_like(zs)
    t2 = np.zeros_like(zs)
    for k in range(20, -1, -1):  # Horner: sum z^k/(k+1)!, sum z^k/(k+2)!
        t1 = t1 * zs / (k + 2) + 1.0
        t2 = t2 * zs / (k + 3) + 1.0
    p1[small] = t1
    p2[small] = t2 / 2.0
    zl = z[~small]
    ez = np.exp(zl)
    p1[~small] = (ez - 1.0) / zl
    p2[~small] = (ez - 1.0 - zl) / (zl * zl)
    return p1, p2


def _convolve(
    poles: np.ndarray, times: np.ndarray, values: np.ndarray, t: np.ndarray
) -> np.ndarray:
    r""":math:`q_j(t) = \int_0^t e^{s_j(t-\tau)}p(\tau)d\tau` at the times t, exactly.

    On a load segment starting at a with :math:`p = q_0 + \sigma(\tau - a)`:
    :math:`q(a + h) = e^{sh}q(a) + q_0 h\varphi_1(sh) + \sigma h^2\varphi_2(sh)`.
    Returns (nt, nP) complex.
    """
    t = np.asarray(t, dtype=float)
    out = np.zeros((t.size, poles.size), dtype=complex)
    a, b = times[:-1], times[1:]
    q0 = values[:-1]
    sl = (values[1:] - q0) / (b - a)
    # q at every knot: the recurrence above, its φ's for all segments in one evaluation
    h = (b - a)[:, None]
    z = poles[None, :] * h
    p1, p2 = _phi12(z)
    ez = np.exp(z)
    qk = np.zeros((times.size, poles.size), dtype=complex)
    for j in range(times.size - 1):
        qk[j + 1] = ez[j] * qk[j] + q0[j] * h[j] * p1[j] + sl[j] * h[j] * h[j] * p2[j]
    # each time from the knot that starts its segment: before the first knot q = 0, after the
    # last the free decay of q at that knot
    seg = np.searchsorted(times, t, side="left") - 1  # times[seg] < t <= times[seg + 1]
    inside = (seg >= 0) & (seg < times.size - 1)
    k = seg[inside]
    tau = (t[inside] - a[k])[:, None]
    zt = poles[None, :] * tau
    p1, p2 = _phi12(zt)
    out[inside] = np.exp(zt) * qk[k] + q0[k, None] * tau * p1 + sl[k, None] * tau * tau * p2
    after = t > times[-1]
    if after.any():
        out[after] = np.exp(poles[None, :] * (t[after] - times[-1])[:, None]) * qk[-1][None, :]
    return out


# ---------------------------------------------------------------------- API
class ClosedFormHistory(TimeHistory):
    """A closed-form history (§2.2/§3.2) of all N unknowns: a :class:`TimeHistory`
    with ``method`` = "closed_form".

    Extra attributes: ``equipment_velocity`` (nt, m) = ``velocity[:, :m]`` and
    ``tuned_pairs`` (list of :class:`~beamequip.reference.perturbation.TunedPair`: the pairs the model used).
    """

    __slots__ = ("_pairs", "_env")

    def __init__(
        self, t: Any, d: Any, v: Any, a: Any, system: Any, pairs: Any, envelope: Any
    ) -> None:
        super().__init__(t, d, v, a, system, "closed_form")
        self._pairs = list(pairs)
        self._env = np.array(envelope, dtype=np.float64)
        self._env.flags.writeable = False

    @property
    def envelope(self) -> np.ndarray:
        """(nt, N) 2|Σ_j c_j q_j(t)|: the modulus of the analytic signal whose real part is
        the displacement (never below it; the exact envelope after the load)."""
        return self._env

    @property
    def equipment_envelope(self) -> np.ndarray:
        """envelope[:, :m] (the items)."""
        return self._env[:, : self._m]

    @property
    def equipment_velocity(self) -> np.ndarray:
        """u_r'(t_k), shape (nt, m)."""
        return self.velocity[:, : self._m]

    @property
    def tuned_pairs(self) -> list:
        """The tuned pairs of the model (a copy of the list)."""
        return list(self._pairs)

    def __repr__(self) -> str:
        return (
            f"ClosedFormHistory(nt={self.t.size}, m={self._m}, n_dof={self.displacement.shape[1]})"
        )


def _check(system: Any, load: Any) -> float:
    if not (hasattr(load, "times") and hasattr(load, "values") and hasattr(load, "x")):
        raise TypeError(f"load must be an ImpactLoad, got {type(load).__name__}")
    if not hasattr(system, "equipment"):
        raise TypeError(f"system must be a System, got {type(system).__name__}")
    return system.structure.check_point("load.x", load.x)


def closed_form_response(
    system: Any, load: Any, t: Any, tuning_threshold: float = DEFAULT_TUNING_THRESHOLD
) -> ClosedFormHistory:
    r"""History of all N unknowns from the closed form of §2.2/§3.2.

    Detuned items: Eq. 2.2.4,
    :math:`u_r = \sum_i c_{ri}\,[h_{\omega_r,\xi_r} - h_{\Omega_i}] * p` with
    :math:`c_{ri} = \omega_r^2\varphi_i(x_r)\varphi_i(x_p)/(\Omega_i^2 - \omega_r^2)`.
    Tuned pair (k, l): Eqs. 3.2.9/3.2.13–3.2.14, the 2×2 Green's functions by
    residues (see the module docstring). The beam-modal rows come from the same
    first-order mode vectors. The convolution with the piecewise-linear load is
    exact. With :math:`q_j' = s_j q_j + p`: velocity
    :math:`\sum_j 2\mathrm{Re}[c_j s_j q_j]` (every Green's function starts at
    0) and acceleration :math:`\sum_j 2\mathrm{Re}[c_j s_j^2 q_j] + p(t^+)\sum_j
    2\mathrm{Re}[c_j s_j]`, with the right limit :math:`p(t^+)` (0 at and after
    the last knot, as in :func:`~.exact.exact_response`).

    Parameters
    ----------
    system : System
    load : ImpactLoad
    t : array_like
        Times [time], 1-D, finite, >= 0 (any order).
    tuning_threshold : float
        τ of the tuned-pair rule (|α| <~ τ γ^{1/2}).

    Returns
    -------
    ClosedFormHistory
        A :class:`TimeHistory` (nt, N) with ``method`` = "closed_form".
    """
    xp = _check(system, load)
    ta = _v.finite_array("t", t)
    if ta.ndim != 1:
        _v.fail("t", "one-dimensional", f"{ta.ndim} dimensions")
    if ta.size and ta.min() < 0.0:
        _v.fail("t", ">= 0", ta.min())
    model = _build(system, xp, tuning_threshold)
    N = int(system.n_dof)
    if model.poles.size == 0 or ta.size == 0:
        z = np.zeros((ta.size, N))
        return ClosedFormHistory(ta, z, z, z, system, model.pairs, z)
    Q = _convolve(model.poles, np.asarray(load.times, float), np.asarray(load.values, float), ta)
    C = model.coefs.T  # (nP, N)
    Z = Q @ C  # Y = 2 Re Z: its envelope is 2 |Z|
    d = 2.0 * Z.real
    env = 2.0 * np.abs(Z)
    Q = Q * model.poles[None, :]
    # d/dt q = s q + p(t); sum_j 2 Re c_j = 0 (G(0) = 0), so Y' = sum 2 Re[c s q]
    v = 2.0 * (Q @ C).real
    Q = Q * model.poles[None, :]
    p = np.asarray(load.evaluate(ta), dtype=np.float64)
    p = np.where(ta >= float(np.asarray(load.times)[-1]), 0.0, p)  # p(t+)
    jump = 2.0 * (model.coefs @ model.poles).real  # sum_j 2 Re[c_j s_j], (N,)
    a = 2.0 * (Q @ C).real + np.outer(p, jump)
    return ClosedFormHistory(ta, d, v, a, system, model.pairs, env)


@dataclass(frozen=True, eq=False)
class PeakEstimate:
    r"""Estimated peak :math:`|u_r|` of one item (§4).

    Attributes
    ----------
    item : int
        Equipment index r (0-based).
    estimate : float
        Estimated max |u_r(t)| [length].
    formula : str
        "srss" (Eq. 4.1.1, re-derived) or "tuned" (Eqs. 4.1.5/4.1.7).
    mode : int
        Tuned beam mode l (1-based); 0 for "srss".
    Omega, alpha, gamma : float
        The pair's mean frequency [rad/s], detuning, effective mass ratio (0 for "srss").
    theta, rho : float
        θ, ρ of Eqs. 3.2.12–3.2.13 (corrected), from the pair's poles.
    xi : float
        Mean envelope decay ratio of the pair's poles (ξ_k + ζ_b).
    Gamma : float
        Γ = arctan(θ/ξ)/(θ/ξ) of Eq. 4.1.5.
    spectrum : str
        Which spectrum value S the tuned formula used ("" for "srss").
    spectrum_value : float
        S at (Ω, ξ/2) [force·time].
    dominant, non_dominant : float
        The Eq. 4.1.5 term and the SRSS of the non-dominant terms [length] (0 for "srss").
    coefficients, omegas, damping_ratios, SD : ndarray
        The SRSS terms :math:`c_j (h_{\omega_j,\xi_j} * p)`: coefficient [1/mass],
        frequency, damping ratio, whole-history :math:`S_D(\omega_j, \xi_j)`; all
        terms for "srss", the non-dominant ones for "tuned".
    details : dict
        Everything above but item, estimate and formula, by name.
    """

    item: int
    estimate: float
    formula: str
    mode: int = 0
    Omega: float = 0.0
    alpha: float = 0.0
    gamma: float = 0.0
    theta: float = 0.0
    rho: float = 0.0
    xi: float = 0.0
    Gamma: float = 0.0
    spectrum: str = ""
    spectrum_value: float = 0.0
    dominant: float = 0.0
    non_dominant: float = 0.0
    coefficients: np.ndarray = field(default_factory=lambda: np.zeros(0))
    omegas: np.ndarray = field(default_factory=lambda: np.zeros(0))
    damping_ratios: np.ndarray = field(default_factory=lambda: np.zeros(0))
    SD: np.ndarray = field(default_factory=lambda: np.zeros(0))

    @property
    def details(self) -> dict:
        """The fields other than item, estimate and formula, by name."""
        return {k: getattr(self, k) for k in _DETAIL_KEYS}

    def __repr__(self) -> str:
        s = f"PeakEstimate(item={self.item}, estimate={self.estimate:.6g}, formula='{self.formula}'"
        if self.formula == "tuned":
            s += f", mode={self.mode}"
        return s + ")"


_DETAIL_KEYS = (
    "mode",
    "Omega",
    "alpha",
    "gamma",
    "theta",
    "rho",
    "xi",
    "Gamma",
    "spectrum",
    "spectrum_value",
    "dominant",
    "non_dominant",
    "coefficients",
    "omegas",
    "damping_ratios",
    "SD",
)


def _gamma_factor(x: float) -> float:
    """arctan(x)/x with its limit 1 at x = 0 (series below 1e-4: next term x^6/7 < 1e-24)."""
    if x < 1e-4:
        return 1.0 - x * x / 3.0 + x**4 / 5.0
    return math.atan(x) / x


def _terms(load: Any, terms: list) -> tuple[dict, float]:
    """The SRSS term arrays (coefficients, omegas, damping_ratios, whole-history SD) and
    their SRSS."""
    coef = np.array([c for c, _, _ in terms], dtype=np.float64)
    om = np.array([wj for _, wj, _ in terms], dtype=np.float64)
    xs = np.array([xj for _, _, xj in terms], dtype=np.float64)
    SD = np.array(
        [float(response_spectrum(load, wj, xj).SD[0]) for _, wj, xj in terms], dtype=np.float64
    )
    x = np.abs(coef * SD)
    big = float(x.max()) if terms else 0.0
    # sqrt(sum x^2), scaled by the largest term: no overflow for huge loads
    srss = big * float(math.sqrt(np.sum((x / big) ** 2))) if big > 0.0 else 0.0
    return dict(coefficients=coef, omegas=om, damping_ratios=xs, SD=SD), srss


def peak_estimate(
    system: Any,
    load: Any,
    tuning_threshold: float = DEFAULT_TUNING_THRESHOLD,
    spectrum: str = "residual_psv",
) -> list[PeakEstimate]:
    r"""Peak equipment displacement from the response spectrum of the load (§4).

    * Detuned item r (Eq. 4.1.1 derived from Eq. 2.2.4): with the modal
      coefficients of :func:`closed_form_response`,

      .. math::  |u_r|_{max} \approx \Big\{\Big[\sum_i c_{ri}\Big]^2 S_D(\omega_r, \xi_r)^2
                 + \sum_i c_{ri}^2 S_D(\Omega_i, \zeta_b)^2\Big\}^{1/2}

      (whole-history :math:`S_D`; the pair modes of other items enter as two
      more terms).
    * Item k of a tuned pair (Eq. 4.1.5, combined in quadrature with the SRSS
      of its non-dominant terms -- the other beam modes and the pair's response
      to the non-dominant part of its load -- which the paper drops; they are
      O(gamma^1/2) of the dominant term, so they change the estimate at O(gamma),
      and they are all there is when the load sits at a node of mode l):

      .. math::  |u_k|_{max} \approx \frac{|\varphi_l(x_p)\varphi_l(x_k)|\,e^{-\Gamma}}
                 {\Omega(\theta^2 + \xi^2)^{1/2}}\,S(\Omega, \xi/2),\qquad
                 \Gamma = \frac{\arctan(\theta/\xi)}{\theta/\xi},

      with θ of Eq. 3.2.12 (corrected) and, by default,
      :math:`S = \Omega\,S_D^{res}(\Omega, \xi/2)`, the pseudo-velocity of the
      free vibration after the load (``spectrum="residual_psv"``). The
      alternatives "residual_sv" (relative velocity of the free vibration),
      "psv" and "sv" (whole-history values) exist to show the choice
      (``docs/derivation.md (Part III)`` §5).

    Returns
    -------
    list of PeakEstimate, one per item (in item order).
    """
    xp = _check(system, load)
    _v.choice("spectrum", spectrum, _SPECTRA)
    model = _build(system, xp, tuning_threshold)
    out = []
    for r in range(int(system.n_equipment)):
        arrays, srss = _terms(load, model.srss[r])
        if r in model.tuned:
            d = model.tuned[r]
            th, xm, Om = d["theta"], d["xi"], d["Omega"]
            Gam = _gamma_factor(th / xm) if xm > 0.0 else 0.0  # xi = 0: Gamma -> 0
            res = spectrum.startswith("residual")
            sp = response_spectrum(load, Om, 0.5 * xm, residual=res)
            S = float(sp.PSV[0]) if spectrum.endswith("psv") else float(sp.SV[0])
            # theta^2 + xi^2 > 0: theta = 0 needs alpha xi = 0 and xi^2 >= gamma > 0
            dom = d["amp"] * math.exp(-Gam) * S / (Om * math.sqrt(th * th + xm * xm))
            # the non-dominant terms (other beam modes, the pair's response to
            # the load's non-dominant part) in quadrature: O(gamma) relative when
            # the pair is excited, and the whole answer when phi_l(x_p) = 0
            est = math.hypot(dom, srss)
            p = d["pair"]
            out.append(
                PeakEstimate(
                    r,
                    est,
                    "tuned",
                    mode=int(p.mode),
                    Omega=Om,
                    alpha=p.alpha,
                    gamma=p.gamma,
                    theta=th,
                    rho=d["rho"],
                    xi=xm,
                    Gamma=Gam,
                    spectrum=spectrum,
                    spectrum_value=S,
                    dominant=dom,
                    non_dominant=srss,
                    **arrays,
                )
            )
        else:
            out.append(PeakEstimate(r, srss, "srss" if model.paper else "modal_srss", **arrays))
    return out


def peak_estimate_array(system: Any, load: Any, **kw: Any) -> np.ndarray:
    """The estimates of :func:`peak_estimate` as an array (m,), the form of
    ``System.peak_response(load, method="spectrum")``."""
    return np.array([p.estimate for p in peak_estimate(system, load, **kw)], dtype=np.float64)
