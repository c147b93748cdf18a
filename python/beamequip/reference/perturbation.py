r"""First-order matrix-perturbation modal properties (§2.1, §3.1), NumPy twin.

The combined system's modes are built from the subsystems' modes alone
(``docs/derivation.md (Part II)`` has the derivation and every correction to the
OCR text). In the transformed space :math:`\psi = \bar T\psi'`,
:math:`\bar T = \mathrm{diag}(m_r^{-1/2}, I)` (Eq. 1.8), the eigenproblem is
:math:`\lambda\psi' = \bar E\psi'` (Eq. 1.9) with

* :math:`H = \mathrm{diag}(\omega_r^2, \Omega_i^2)` (Eq. 1.11),
* :math:`W_{r,m+i} = W_{m+i,r} = -\omega_r^2 g_{ri}` (Eq. 1.12), first order,
  :math:`g_{ri} = \sqrt{m_r}\,\varphi_i(x_r)` (signed, :math:`g_{ri}^2 = \gamma_{ri}`),
* :math:`V_{m+i,m+j} = \sum_r \omega_r^2 g_{ri} g_{rj}`, second order (dropped
  by the paper's first-order theory; used here only to split what first order
  leaves degenerate).

The unperturbed states (items and beam modes) are grouped into *clusters*:

(a) item r and beam mode i are tuned when
    :math:`|\alpha_{ri}| \le \min(\tau|g_{ri}|, \alpha_{max})`
    (``tuning_threshold`` τ; :data:`ALPHA_MAX`);
(b) two items are tuned to each other when their gap is within 2τ times their
    second-order (van Vleck) coupling through the beam modes;
(c) a guard applies (a) between a solved cluster mode and every outside state
    and merges what it finds (a near-resonance no pairwise rule can see).

Each cluster's first-order block -- H with the item-mode couplings
:math:`-\omega_r\Omega_{ri}g_{ri}`, :math:`\Omega_{ri} = (\omega_r+\Omega_i)/2`, which equal
W's to first order and follow the exact reduction of Eq. 1.7 more closely --
is solved exactly (the subspace method; for one item and one mode it is the
2×2 block behind Eqs. 3.1.3–3.1.8); block
eigenvalues that first order leaves degenerate on the scale of the
second-order coupling (within 2τ of it) are split by the second-order
operator, as degenerate perturbation theory prescribes. A single state is the
non-degenerate case, Eqs. 2.1.1–2.1.5. Every mode then gets its first-order
components on the states outside its cluster.

The computation has the three steps of the C++ core (``cpp/src/perturbation.cpp``), one
function each, on plain arrays: :func:`_form_clusters` (rules (a) and (b)),
:func:`_solve_clusters` (every cluster's block, the guard (c)), :func:`_assemble_modes`; the
van Vleck second-order coupling is one function, :func:`_van_vleck`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._errors import InvalidArgumentError
from . import _validate as _v
from ._constants import ALPHA_MAX, DEFAULT_TUNING_THRESHOLD
from .results import ModalResult
from .structure import MAX_MODES

__all__ = [
    "DEFAULT_TUNING_THRESHOLD",
    "ALPHA_MAX",
    "detuning",
    "is_tuned",
    "tuning_edge",
    "TunedPair",
    "Cluster",
    "PerturbationResult",
    "tuned_pair",
    "perturbation_modes",
    "perturbation_tuned_pairs",
]


def detuning(omega: float, Omega_l: float) -> float:
    """α = (ω − Ω_l)/Ω, Ω = (ω + Ω_l)/2 (Eq. 3.1.4), the core's ``detuning``."""
    return (omega - Omega_l) / (0.5 * (omega + Omega_l))


def tuning_edge(tau: float, g: float) -> float:
    """min(τ|g|, ALPHA_MAX): the tuning threshold of rule (a) (the core's ``tuning_edge``)."""
    return min(tau * abs(g), ALPHA_MAX)


def is_tuned(alpha: float, g: float, tau: float) -> bool:
    """Rule (a), the one definition of a tuned pair: |α| <= tuning_edge(τ, g)."""
    return abs(alpha) <= tuning_edge(tau, g)


@dataclass(frozen=True)
class TunedPair:
    r"""An (equipment item, beam mode) pair treated as tuned (§3.1).

    Attributes
    ----------
    item : int
        Equipment index k (0-based).
    mode : int
        Beam mode number l (1-based).
    Omega : float
        Average frequency :math:`\Omega = (\omega_k + \Omega_l)/2` [rad/s].
    alpha : float
        Detuning :math:`\alpha = (\omega_k - \Omega_l)/\Omega`.
    gamma : float
        Effective mass ratio :math:`\gamma_{kl} = g_{kl}^2 = (2 m_k/\rho A L)\sin^2(l\pi x_k/L)`.
    zeta : float
        :math:`\zeta = [(\alpha^2 + \gamma)^{1/2} - \alpha]/g_{kl}` (Eq. 3.1.9 with the
        signed :math:`g_{kl}` in place of :math:`\gamma^{1/2}`; its sign is that of
        :math:`\varphi_l(x_k)`). To first order the pair's modes are
        :math:`(1, -\zeta)` (upper) and :math:`(\zeta, 1)` (lower) in
        (:math:`\sqrt{m_k}u_k`, :math:`U_l`).
    """

    item: int
    mode: int
    Omega: float
    alpha: float
    gamma: float
    zeta: float


@dataclass(frozen=True)
class Cluster:
    """A group of unperturbed states solved together (more than one state).

    Attributes
    ----------
    items : tuple of int
        Equipment indices (0-based), ascending.
    modes : tuple of int
        Beam mode numbers (1-based), ascending.
    """

    items: tuple[int, ...]
    modes: tuple[int, ...]


class PerturbationResult(ModalResult):
    """A :class:`ModalResult` of the perturbation method, with its clusters.

    ``clusters`` lists every group of more than one unperturbed state that was
    solved as one block (tuned pairs, an item with several modes, several
    items on one mode, items tuned to each other).
    """

    __slots__ = ("_clusters",)

    def __init__(
        self,
        frequencies: Any,
        shapes: Any,
        method: str,
        tuned_pairs: Sequence[TunedPair] = (),
        clusters: Sequence[Cluster] = (),
    ) -> None:
        super().__init__(frequencies, shapes, method, tuned_pairs)
        self._clusters = list(clusters)

    @property
    def clusters(self) -> list[Cluster]:
        """The clusters of more than one state (a copy of the list)."""
        return list(self._clusters)


def tuned_pair(item: int, mode: int, omega: float, Omega_l: float, g: float) -> TunedPair:
    r"""The §3.1 parameters of item ``item`` (ω, signed g) against beam mode ``mode`` (Ω_l).

    :math:`\Omega = (\omega + \Omega_l)/2`, :math:`\alpha = (\omega - \Omega_l)/\Omega`,
    :math:`\gamma = g^2`, ζ of Eq. 3.1.9 (signed, see :class:`TunedPair`).

    Raises
    ------
    ValueError
        If g = 0 (the item sits at a node of the mode: γ = 0 and ζ is undefined)
        or a value is not finite / not positive.
    """
    w = _v.positive("omega", omega)
    wl = _v.positive("Omega_l", Omega_l)
    gg = _v.finite("g", g)
    if gg == 0.0:
        _v.fail(
            "g",
            f"nonzero (equipment[{item}] at a node of beam mode {mode} has gamma = 0 "
            "and zeta undefined)",
            gg,
            item=int(item),
        )
    Om = 0.5 * (w + wl)
    alpha = (w - wl) / Om
    gamma = gg * gg
    zeta = (math.sqrt(alpha * alpha + gamma) - alpha) / gg  # Eq. 3.1.9
    return TunedPair(int(item), int(mode), Om, alpha, gamma, zeta)


# --------------------------------------------------------------------------- core
def _find(parent: list[int], a: int) -> int:
    while parent[a] != a:
        parent[a] = parent[parent[a]]
        a = parent[a]
    return a


def _union(parent: list[int], a: int, b: int) -> None:
    ra, rb = _find(parent, a), _find(parent, b)
    if ra != rb:
        parent[max(ra, rb)] = min(ra, rb)


def _van_vleck(w: np.ndarray, d: np.ndarray) -> np.ndarray:
    r"""The van Vleck second-order coupling of k states through nq outside states,

    :math:`S_{ab} = \sum_q w_{qa} w_{qb} (1/d_{qa} + 1/d_{qb})/2`

    with ``w`` (nq, k) the first-order couplings of the outside states to the states and ``d``
    (nq, k) their gaps. A term is 0 when a coupling is 0 (no coupling) or a gap is exactly 0
    (that outside state is resonant with the cluster: the merge guard of
    :func:`_solve_clusters` takes it in before the result is used). The one loop of rule (b)
    and of :func:`_solve_cluster`.
    """
    ok = (w != 0.0) & (d != 0.0)
    inv = np.divide(1.0, d, out=np.zeros_like(d), where=d != 0.0)
    wz = np.where(ok, w, 0.0)
    both = ok[:, :, None] & ok[:, None, :]
    terms = 0.5 * wz[:, :, None] * wz[:, None, :] * (inv[:, :, None] + inv[:, None, :])
    return np.where(both, terms, 0.0).sum(axis=0)


def _form_clusters(
    omegas: np.ndarray,
    Omegas: np.ndarray,
    g: np.ndarray,
    lam0: np.ndarray,
    W: np.ndarray,
    tau: float,
) -> tuple[list[int], list[TunedPair]]:
    """Step 1: rules (a) and (b) as unions of the states (items, then beam modes).

    Returns the union-find parents and the rule-(a) pairs in the order found.
    """
    m, n = omegas.size, Omegas.size
    parent = list(range(m + n))
    # (a) item r tuned to beam mode i (section 3.1)
    pairs: list[TunedPair] = []
    tuned = np.zeros((m, n), dtype=bool)
    for r in range(m):
        for i in range(n):
            if g[r, i] == 0.0:
                continue
            if is_tuned(detuning(omegas[r], Omegas[i]), g[r, i], tau):
                tuned[r, i] = True
                pairs.append(tuned_pair(r, i + 1, omegas[r], Omegas[i], g[r, i]))
                _union(parent, r, m + i)
    # (b) items tuned to each other: their coupling is second order, the van Vleck coupling
    # through the beam modes tuned to neither (gaps bounded away from 0 by (a))
    for r in range(m):
        for s in range(r + 1, m):
            skip = tuned[r] | tuned[s]
            w = np.where(skip[:, None], 0.0, W[m:, [r, s]])
            d = lam0[[r, s]][None, :] - lam0[m:][:, None]
            h = _van_vleck(w, d)[0, 1]
            if h != 0.0 and abs(lam0[r] - lam0[s]) <= 2.0 * tau * abs(h):
                _union(parent, r, s)
    return parent, pairs


def _solve_clusters(
    parent: list[int],
    lam0: np.ndarray,
    W: np.ndarray,
    V: np.ndarray,
    tau: float,
    m: int,
    g: np.ndarray,
    ritz_refused: bool = False,
) -> tuple[np.ndarray, np.ndarray, list[list[int]]]:
    """Step 2: solve every cluster; merge what a solved mode finds tuned to it, and repeat.

    An outside state that rule (a), applied to a cluster mode instead of an unperturbed
    state, finds tuned to it (a near-resonance the pairwise rules cannot see) is merged in,
    and all is solved again; clusters only grow, so this ends (at worst with one block of all
    states). Returns the eigenvalues and the modes in the transformed space (column per mode,
    in cluster order) and the clusters.
    """
    N = lam0.size
    while True:
        roots: dict[int, list[int]] = {}
        for p in range(N):
            roots.setdefault(_find(parent, p), []).append(p)
        clusters = sorted(roots.values())
        lam = np.zeros(N)
        Psi = np.zeros((N, N))  # transformed space psi', column per mode
        merged = False
        col = 0
        for P in clusters:
            Pa = np.array(P)
            inP = np.zeros(N, dtype=bool)
            inP[Pa] = True
            Q = np.flatnonzero(~inP)
            mu, C = _solve_cluster(Pa, Q, lam0, W, V, tau, m, g, ritz_refused)
            for a in range(Pa.size):
                num = W[np.ix_(Q, Pa)] @ C[:, a]  # first-order numerators
                den = mu[a] - lam0[Q]
                # guard (c): rule (a) between an outside state q and this cluster mode, with
                # the coupling g_qa = num / (the item's eigenvalue): lam_q if q is an item,
                # mu_a if q is a beam mode. For a single state it is rule (a) itself, so it
                # only ever adds states to real clusters.
                sq, sm = np.sqrt(lam0[Q]), math.sqrt(mu[a])
                lam_item = np.where(Q < m, lam0[Q], mu[a])
                aq = np.abs(sq - sm) / (0.5 * (sq + sm))
                for qi in np.flatnonzero(num != 0.0):
                    if is_tuned(aq[qi], num[qi] / lam_item[qi], tau):
                        _union(parent, int(Pa[0]), int(Q[qi]))
                        merged = True
                psi = np.zeros(N)
                psi[Pa] = C[:, a]
                # den = 0 with num != 0 is a resonance the guard has just merged
                ok = (num != 0.0) & (den != 0.0)
                psi[Q[ok]] = num[ok] / den[ok]
                lam[col] = mu[a]
                Psi[:, col] = psi
                col += 1
        if not merged:
            return lam, Psi, clusters


def _assemble_modes(
    lam: np.ndarray,
    Psi: np.ndarray,
    masses: np.ndarray,
    n: int,
    clusters: list[list[int]],
) -> tuple[np.ndarray, np.ndarray, list[Cluster]]:
    """Step 3: frequencies ascending, shapes in Y = (u, U) with the sign convention of
    ModalResult (largest |M^{1/2} phi| = |psi'| entry positive), clusters of > 1 state."""
    m = masses.size
    N = lam.size
    order = np.argsort(lam, kind="stable")
    lam = lam[order]
    Psi = Psi[:, order]
    absP = np.abs(Psi)
    big = absP.max(axis=0)
    pick = np.argmax(absP >= big * (1.0 - 1e-12), axis=0)
    signs = np.where(Psi[pick, np.arange(N)] < 0.0, -1.0, 1.0)
    Psi = Psi * signs[None, :]
    Tdiag = np.concatenate([1.0 / np.sqrt(masses), np.ones(n)])  # Eq. 1.8
    shapes = Tdiag[:, None] * Psi
    out_clusters = [
        Cluster(tuple(p for p in P if p < m), tuple(p - m + 1 for p in P if p >= m))
        for P in clusters
        if len(P) > 1
    ]
    return np.sqrt(lam), shapes, out_clusters


def _perturbation_core(
    masses: np.ndarray,
    omegas: np.ndarray,
    Omegas: np.ndarray,
    g: np.ndarray,
    tuning_threshold: float,
    ritz_refused: bool = False,
) -> tuple[np.ndarray, np.ndarray, list[TunedPair], list[Cluster]]:
    r"""First-order perturbation modes from plain arrays (§2.1, §3.1 + clusters).

    Parameters
    ----------
    masses : (m,) item masses :math:`m_r` (> 0).
    omegas : (m,) fixed-base item frequencies :math:`\omega_r` [rad/s] (> 0).
    Omegas : (n,) beam frequencies :math:`\Omega_i` [rad/s] (> 0, ascending).
    g : (m, n) signed :math:`g_{ri} = \sqrt{m_r}\varphi_i(x_r)`; exact zeros mean
        no coupling (nodes).
    tuning_threshold : τ > 0.
    ritz_refused : a cluster with an eigenvalue that is not positive is solved on its block of
        E (diag(lam0) + W + V) instead of refused: the pole model's modes (``_solve_cluster``).

    Returns
    -------
    frequencies (N,) ascending, shapes (N, N) in Y = (u, U) (column j is mode j,
    :math:`\Phi^T\bar M\Phi = I + O(\gamma)`, largest :math:`|\bar M^{1/2}\varphi|`
    entry positive), tuned pairs, clusters (> 1 state).
    """
    m, n = omegas.size, Omegas.size
    N = m + n
    tau = float(tuning_threshold)
    lam0 = np.concatenate([omegas * omegas, Omegas * Omegas])  # Eqs. 2.1.1-2.1.2
    # W of Eq. 1.12: W[r, m+i] = W[m+i, r] = -omega_r^2 g_ri
    W = np.zeros((N, N))
    W[:m, m:] = -(omegas * omegas)[:, None] * g
    W[m:, :m] = W[:m, m:].T
    # V: second order, beam block of E (Eq. 1.9): sum_r omega_r^2 g_ri g_rj
    V = np.zeros((N, N))
    V[m:, m:] = (g * (omegas * omegas)[:, None]).T @ g
    parent, pairs = _form_clusters(omegas, Omegas, g, lam0, W, tau)
    lam, Psi, clusters = _solve_clusters(parent, lam0, W, V, tau, m, g, ritz_refused)
    freqs, shapes, out_clusters = _assemble_modes(lam, Psi, masses, n, clusters)
    pairs.sort(key=lambda t: (t.item, t.mode))
    return freqs, shapes, pairs, out_clusters


def _solve_cluster(
    Pa: np.ndarray,
    Q: np.ndarray,
    lam0: np.ndarray,
    W: np.ndarray,
    V: np.ndarray,
    tau: float,
    m: int,
    g: np.ndarray,
    ritz_refused: bool = False,
) -> tuple[np.ndarray, np.ndarray]:
    r"""Eigenpairs of one cluster: its first-order block, split at second order where needed.

    Returns the eigenvalues mu (k,) and unit eigenvectors C (k, k) in the
    cluster's states. A single state gives (lam0_p, [1]) (Eqs. 2.1.1-2.1.2).
    Block eigenvalues that first order leaves degenerate on the scale of the
    second-order coupling S (|mu_a - mu_b| <= 2 tau |S_ab|) are grouped and
    the group is re-diagonalized with diag(mu) + S (textbook degenerate
    perturbation theory at the next order). With ``ritz_refused``, eigenvalues that are not
    all positive, at first or at second order (the coupling too strong for the method), give
    way to the cluster's block of E itself, diag(lam0) + W + V on its states: positive
    definite, a Rayleigh-Ritz approximation for the pole model to refine (docs/derivation.md
    Part IV §2).
    """
    k = Pa.size
    if k == 1:
        return np.array([lam0[Pa[0]]]), np.ones((1, 1))
    # First-order block: H_P plus the item-beam couplings -omega_r Omega_ri g_ri,
    # Omega_ri = (omega_r + Omega_i)/2 (the pair's Omega of section 3.1). The exact
    # reduction of Eq. 1.7 couples with omega_r lambda^{1/2} g_ri and has no
    # O(gamma) diagonal term; W's -omega_r^2 g_ri is the same to first order
    # (docs/derivation.md (Part II), section 3).
    sq = np.sqrt(lam0[Pa])
    B = np.diag(lam0[Pa])
    for a in range(k):
        for b in range(k):
            if Pa[a] < m <= Pa[b] or Pa[b] < m <= Pa[a]:
                w_item = sq[a] if Pa[a] < m else sq[b]
                B[a, b] = W[Pa[a], Pa[b]] * 0.5 * (sq[a] + sq[b]) / w_item
    mu, C = np.linalg.eigh(B)
    if ritz_refused and not np.all(mu > 0.0):
        return _ritz_block(Pa, lam0, W, V, m, g)
    _check_positive(mu, Pa, m, g)
    # second-order operator between block eigenvectors: C^T V_P C plus the van Vleck
    # coupling through the outside states, WQ = W[Q, Pa] C (outside state q to vector a)
    WQ = W[np.ix_(Q, Pa)] @ C  # (|Q|, k)
    S = C.T @ V[np.ix_(Pa, Pa)] @ C
    S = S + _van_vleck(WQ, mu[None, :] - lam0[Q][:, None])
    S = 0.5 * (S + S.T)
    # Exactly degenerate eigenvalues first form classes (their eigen-solver basis is
    # arbitrary, so nothing may depend on it); two classes join when their gap is within
    # 2 tau times the norm of S between them, ||S_{G1,G2}||_F, which no rotation inside a
    # class changes (for single states: |S_ab|). Without the classes the grouping, and the
    # frequencies, depended on the order in which identical items were listed.
    parent = list(range(k))
    for a in range(k):
        for b in range(a + 1, k):
            if abs(mu[a] - mu[b]) <= 1e-12 * max(abs(mu[a]), abs(mu[b])):
                _union(parent, a, b)
    classes: dict[int, list[int]] = {}
    for a in range(k):
        classes.setdefault(_find(parent, a), []).append(a)
    cls = list(classes.values())
    for i in range(len(cls)):
        for j in range(i + 1, len(cls)):
            gap = min(abs(mu[a] - mu[b]) for a in cls[i] for b in cls[j])
            coupling = math.sqrt(sum(S[a, b] ** 2 for a in cls[i] for b in cls[j]))
            if coupling != 0.0 and gap <= 2.0 * tau * coupling:
                _union(parent, cls[i][0], cls[j][0])
    groups: dict[int, list[int]] = {}
    for a in range(k):
        groups.setdefault(_find(parent, a), []).append(a)
    for G in groups.values():
        if len(G) < 2:
            continue
        Ga = np.array(G)
        nu, R = np.linalg.eigh(np.diag(mu[Ga]) + S[np.ix_(Ga, Ga)])
        C[:, Ga] = C[:, Ga] @ R
        mu[Ga] = nu
    if ritz_refused and not np.all(mu > 0.0):
        return _ritz_block(Pa, lam0, W, V, m, g)
    _check_positive(mu, Pa, m, g)
    return mu, C


def _ritz_block(
    Pa: np.ndarray, lam0: np.ndarray, W: np.ndarray, V: np.ndarray, m: int, g: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """A cluster's eigenpairs on its block of E, diag(lam0) + W + V (positive definite)."""
    P = np.ix_(Pa, Pa)
    mu, C = np.linalg.eigh(np.diag(lam0[Pa]) + W[P] + V[P])
    _check_positive(mu, Pa, m, g)
    return mu, C


def _check_positive(mu: np.ndarray, Pa: np.ndarray, m: int, g: np.ndarray) -> None:
    """A cluster eigenvalue <= 0: the coupling is too large for the method.

    The first-order block drops the O(gamma) terms that keep E (Eq. 1.9)
    positive definite; a pair's block [[w^2, -w Om g], [-w Om g, W_l^2]]
    stays positive definite only while Om^2 g^2 < W_l^2 (tuned: gamma < 1).
    """
    if np.all(mu > 0.0):
        return
    items = [int(p) for p in Pa if p < m]
    modes = [int(p) - m + 1 for p in Pa if p >= m]
    gam = max((float(g[r, i - 1]) ** 2 for r in items for i in modes), default=0.0)
    # the block's eigenvalues carry the second-order coupling through the states outside it:
    # a heavy item outside, on the block's beam modes, can make one negative while the
    # block's own gamma is small; the largest gamma on those modes is then the one reported
    culprit = items[0] if items else None
    through = ""
    for r in range(m):
        if r in items:
            continue
        for i in modes:
            if float(g[r, i - 1]) ** 2 > gam:
                gam = float(g[r, i - 1]) ** 2
                culprit = r
                through = f" from its coupling through equipment {[r]} on the same modes"
    _v.fail(
        "gamma",
        "small for method='perturbation' (the first-order block of "
        f"equipment {items} and beam modes {modes} has the eigenvalue "
        f"{_v.fmt(float(mu.min()))} <= 0{through}; use method='exact')",
        gam,
        item=culprit,
    )


# --------------------------------------------------------------------------- facade
def _coupling(system: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """masses, omegas, Omegas and the signed g (nodes set to exactly 0) of a System."""
    st = system.structure
    items = list(system.equipment)
    n = int(system.n_modes)
    m = len(items)
    masses = np.array([e.mass for e in items], dtype=np.float64)
    omegas = np.array([math.sqrt(e.stiffness / e.mass) for e in items], dtype=np.float64)
    Omegas = np.asarray(st.frequencies(n), dtype=np.float64)
    g = np.zeros((m, n))
    for r, e in enumerate(items):
        phis = st.mode_shapes(n, e.x)
        for i in range(1, n + 1):
            phi = float(phis[i - 1])
            if st.is_node_value(i, phi):  # no coupling at a node
                continue
            g[r, i - 1] = math.sqrt(e.mass) * phi
    return masses, omegas, Omegas, g


def _check_truncation(system: Any, omegas: np.ndarray, tau: float) -> None:
    """Raise if an item is tuned (rule (a)) to a mode of the structure above n_modes.

    Such an item is not coupled to that mode in the truncated model, so the
    tuned splitting is lost without a warning; the remedy is a larger n_modes.
    """
    st = system.structure
    n = int(system.n_modes)
    items = list(system.equipment)
    if not items:
        return
    count = st.mode_count
    top = MAX_MODES if count is None else min(count, MAX_MODES)
    for r, e in enumerate(items):
        # |alpha| <= ALPHA_MAX puts Omega_i in [omega/sqrt(2), omega sqrt(2)]: only the modes
        # in that band (widened by 1e-9 for rounding) can be tuned
        w = float(omegas[r])
        lo = max(n + 1, st.modes_below(w / math.sqrt(2.0) * (1.0 - 1e-9)) + 1)
        hi = min(top, st.modes_below(w * math.sqrt(2.0) * (1.0 + 1e-9)))
        found: list[tuple[int, float, float]] = []
        for i in range(lo, hi + 1):
            phi = float(st.mode_shape(i, e.x))
            if st.is_node_value(i, phi):
                continue
            alpha = detuning(omegas[r], st.frequency(i))
            gri = math.sqrt(e.mass) * phi
            if is_tuned(alpha, gri, tau):  # rule (a)
                found.append((i, alpha, gri * gri))
        if found:
            i, alpha, gam = min(found, key=lambda t: abs(t[1]))
            need = max(t[0] for t in found)
            _v.fail(
                "n_modes",
                f">= {need} to include beam mode(s) {[t[0] for t in found]}, to "
                f"which equipment[{r}] is tuned (mode {i}: alpha = {_v.fmt(alpha)}, "
                f"gamma = {_v.fmt(gam)})",
                n,
                shown=str(n),
                item=r,
            )


def _inputs(
    system: Any, tuning_threshold: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, float]:
    """The checked inputs of :func:`_perturbation_core` (masses, ω_r, Ω_i, g, τ): τ validated,
    the coupling formed and the truncation checked, as every analysis of the twin begins."""
    tau = _v.positive("tuning_threshold", tuning_threshold)
    masses, omegas, Omegas, g = _coupling(system)
    _check_truncation(system, omegas, tau)
    return masses, omegas, Omegas, g, tau


def perturbation_modes(
    system: Any, tuning_threshold: float = DEFAULT_TUNING_THRESHOLD
) -> PerturbationResult:
    r"""Modes of ``system`` by first-order matrix perturbation (§2.1, §3.1, clusters).

    Parameters
    ----------
    system : System
        Only ``structure`` (``frequencies``, ``mode_shapes``),
        ``equipment`` (``mass``, ``stiffness``, ``x``) and ``n_modes`` are read.
    tuning_threshold : float, optional
        :math:`\tau` > 0: item r and beam mode i are tuned when
        :math:`|\alpha_{ri}| \le \tau\gamma_{ri}^{1/2}`; default
        :data:`DEFAULT_TUNING_THRESHOLD` (= 3).

    Returns
    -------
    PerturbationResult
        ``frequencies`` ascending [rad/s]; ``shapes`` (N, N) in Y = (u, U),
        mass-normalized to first order (:math:`\Phi^T\bar M\Phi = I + O(\gamma)`);
        ``method`` = "perturbation"; ``tuned_pairs`` (:class:`TunedPair`, by
        item then mode); ``clusters`` (:class:`Cluster`, every block of more
        than one state).

    Raises
    ------
    ValueError
        ``tuning_threshold`` not positive and finite; an item tuned to a beam
        mode above ``n_modes`` ("n_modes must be >= l ..."); a coupling so
        large that a block eigenvalue is not positive.
    """
    freqs, shapes, pairs, clusters = _perturbation_core(*_inputs(system, tuning_threshold))
    return PerturbationResult(freqs, shapes, "perturbation", pairs, clusters)


def _pole_model_modes(system: Any, tuning_threshold: float) -> tuple[PerturbationResult, bool]:
    """The first-order pole model's modes, and whether a cluster was too strongly coupled for
    first order (the core's ``PoleModel::strong_coupling``): :func:`perturbation_modes` where it
    holds; where it refuses a cluster's block ("gamma must be small ..."), the same analysis
    with every such cluster solved on its block of E (``_solve_cluster``). The core counts the
    blocks it so solves; the twin tries the plain analysis first, an independent way to the
    same answer (the two agree until the first such cluster)."""
    inputs = _inputs(system, tuning_threshold)
    try:
        result = _perturbation_core(*inputs)
        strong = False
    except InvalidArgumentError as err:
        if err.parameter != "gamma":
            raise
        result = _perturbation_core(*inputs, ritz_refused=True)
        strong = True
    freqs, shapes, pairs, clusters = result
    return PerturbationResult(freqs, shapes, "perturbation", pairs, clusters), strong


def perturbation_tuned_pairs(
    system: Any, tuning_threshold: float = DEFAULT_TUNING_THRESHOLD
) -> list[TunedPair]:
    """``perturbation_modes(system, tuning_threshold).tuned_pairs``, the project's one
    definition of the tuned pairs (the core's ``perturbation_tuned_pairs``)."""
    return list(perturbation_modes(system, tuning_threshold).tuned_pairs)
