r"""The pole–residue form of the item displacements (the twin of ``poles.hpp``).

For zero initial conditions every item displacement is a finite sum over the poles
:math:`s_j` of Eq. 1.6,

.. math::  u_r(t) = \sum_j w_j \,\mathrm{Re}[R_{rj}\, q_j(t)], \qquad
           q_j' = s_j q_j + p(t),\ q_j(0) = 0,

one pole of each conjugate pair kept (:math:`w_j = 2`), real poles once (:math:`w_j = 1`);
:math:`R_{rj}` is the residue of :math:`u_r(s)/p(s)` at :math:`s_j`
(``docs/derivation.md (Part IV)`` §1).

* :func:`exact_pole_model` — the complex eigen-solution of the state matrix in the undamped
  modal basis (``numpy.linalg.eig``): the same construction as the core's, written
  independently.
* :func:`first_order_pole_model` — a port of the core's first-order model: the perturbation
  modes, grouped where damping or stiffness couples them, each group a damped Rayleigh–Ritz
  block; item rows away from resonance by the item's own equation.
* :func:`refine` — the twin's counterpart of the core's Newton refinement, by an independent
  route: each first-order pole is replaced by the nearest exact eigenvalue of the state matrix
  (and its exact residues), so the tests check the core's Newton iteration against a dense
  eigen-solution.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, NoReturn

import numpy as np

from . import _validate as _v
from ._constants import (
    GROUP_COUPLING,
    MODAL_CONDITION_FLOOR,
    PARTICIPATION,
    POLISH_ACCEPTANCE,
    POLISH_SEPARATION,
    REFINE_REGIONS,
    RESONANT,
)
from .perturbation import _find, _pole_model_modes, _union

__all__ = [
    "PoleModel",
    "exact_pole_model",
    "first_order_pole_model",
    "pole_model",
    "refine",
    "with_groups",
]


class PoleModel:
    """Poles, weights and item residues of a system for a unit load at ``x_p``.

    Attributes match the core's ``PoleModel``: ``poles`` (nP,) complex, ``weights`` (nP,),
    ``residues`` (m, nP) complex, ``states`` (list of int), ``first_order_error`` (nP,),
    ``exact`` (list of bool), ``method``, ``x_p``.
    """

    def __init__(
        self,
        poles: Any,
        weights: Any,
        residues: Any,
        states: Sequence[int],
        method: str,
        x_p: float | str,
        shapes: Any = None,
        all_residues: Any = None,
        groups: Sequence[int] | None = None,
    ) -> None:
        order = np.lexsort((np.imag(poles), np.abs(poles)))
        self.poles = np.asarray(poles, dtype=complex)[order]
        self.weights = np.asarray(weights, dtype=float)[order]
        self.residues = np.asarray(residues, dtype=complex).reshape(-1, len(order))[:, order]
        self.states = [int(states[k]) for k in order]
        self.method = method
        self.x_p: float | str = x_p if isinstance(x_p, str) else float(x_p)  # a point
        exact = method == "exact"
        self.first_order_error = np.zeros(order.size) if exact else np.full(order.size, -1.0)
        self.exact = [exact] * order.size
        # the Ritz group of each pole (-1: a pole of its own)
        self.groups = [-1 if groups is None else int(groups[k]) for k in order]
        self._shapes = None if shapes is None else np.asarray(shapes)[:, order]
        self.undamped_frequencies = np.zeros(0)  # set by the model functions
        # first-order model: a cluster too strongly coupled for first order was solved on its
        # block of E (every pole is refined before any is judged)
        self.strong_coupling = False
        # (N, nP) residues of every unknown, items first (first_order_pole_model(all_rows=True))
        self.all_residues = (
            None if all_residues is None else np.asarray(all_residues, dtype=complex)[:, order]
        )

    def __len__(self) -> int:
        return int(self.poles.size)

    def frequency(self, j: int) -> float:
        """|s_j| [rad/s]."""
        return float(abs(self.poles[j]))

    def damping_ratio(self, j: int) -> float:
        """−Re s_j/|s_j|."""
        return float(-self.poles[j].real / abs(self.poles[j]))

    def __repr__(self) -> str:
        x_p = f"'{self.x_p}'" if isinstance(self.x_p, str) else _v.fmt(self.x_p)
        return f"PoleModel(method={self.method!r}, n_poles={len(self)}, x_p={x_p})"


def _critical_mode(system: Any, state: int) -> NoReturn:
    """Refuse a single mode damped exactly critically: its two real roots coincide, and a
    double pole has no residue (as the core; the envelope then takes the exact model)."""
    req = (
        "other than exactly critical for the first-order pole model (a double pole has no "
        "residue; the exact model splits it)"
    )
    m = len(system.equipment)
    if state < m:
        _v.fail(f"equipment[{state}].damping", req, system.equipment[state].damping, item=state)
    i = state - m
    _v.fail(system._damping_parameter(i), req, float(system.damping_ratios[i]))


def _dominant(system: Any, psi: np.ndarray) -> int:
    sq = np.sqrt(np.diag(system.M))
    return int(np.argmax(sq * np.abs(psi)))


def _polished(system: Any, s: complex, y: np.ndarray) -> np.ndarray | None:
    """The mode ``y`` (Eq. 1.6 unknowns) of the pole ``s`` with every entry off its own
    resonance solved from its row of Eq. 1.6 (docs/derivation.md, Part I §4, "Weakly coupled
    items"): a beam mode's U_i = −s² Σ_r φ_i(x_r) m_r u_r / (s² + 2ζ_iΩ_i s + Ω_i²) put into the
    items' rows u_r = g_r w_r / (m_r s² + g_r), which are then solved at once for the solved
    items, and the beam modes from them. Kept: the largest entry in the mass metric (the
    carrier), and every entry within POLISH_SEPARATION × min(1, its share of the carrier) of its
    own resonance. None where the result is not finite or would move an entry by more than
    POLISH_ACCEPTANCE of the largest."""
    eq = system.equipment
    m, n = len(eq), system.n_modes
    if m == 0:
        return y
    mass = np.array([e.mass for e in eq])
    g = np.array([e.damping for e in eq]) * s + np.array([e.stiffness for e in eq])
    W = np.asarray(system.structure.frequencies(n), dtype=float)
    cb = 2.0 * np.asarray(system.damping_ratios) * W
    phi = system._phi_r  # (m, n) φ_i(x_r)
    d = np.concatenate([mass * s * s + g, s * s + cb * s + W * W])
    scale = np.concatenate([mass * abs(s) ** 2 + np.abs(g), abs(s) ** 2 + cb * abs(s) + W * W])
    rel = np.abs(d) / scale
    # the carrier, the largest entry in the mass metric, kept; each other entry solved where
    # its row's amplification 1/rel of round-off beats the dense entry's eps · top / |y_k|
    weighted = np.sqrt(np.diag(system.M)) * np.abs(y)
    share = weighted / np.max(weighted)
    solve = (rel > 0.0) & (rel >= POLISH_SEPARATION * np.minimum(1.0, share))
    solve[int(np.argmax(weighted))] = False
    items, modes = solve[:m], solve[m:]
    out = y.copy()
    D = d[m:]
    # w_r = (the kept modes under item r) − s² Σ_q H_rq m_q u_q over the solved modes
    H = (phi[:, modes] / D[modes]) @ phi[:, modes].T
    kept = phi[:, ~modes] @ out[m:][~modes]
    S, fixed = np.flatnonzero(items), np.flatnonzero(~items)
    if S.size:
        s2 = s * s
        A = np.diag(d[:m][S] / g[S]) + s2 * H[np.ix_(S, S)] * mass[S][None, :]
        rhs = kept[S] - s2 * H[np.ix_(S, fixed)] @ (mass[fixed] * out[:m][fixed])
        with np.errstate(all="ignore"):
            try:
                out[S] = np.linalg.solve(A, rhs)
            except np.linalg.LinAlgError:  # exactly singular: another pole at s
                return None
    out[m:][modes] = -(phi.T[modes] @ (s * s * mass * out[:m])) / D[modes]
    if not np.all(np.isfinite(out)):
        return None
    if not np.max(np.abs(out - y)) <= POLISH_ACCEPTANCE * np.max(np.abs(y)):
        return None
    return out


def exact_pole_model(system: Any, x_p: float | str) -> PoleModel:
    """Exact poles and residues from the complex eigen-solution of the modal state matrix, each
    mode polished (``_polished``), its pole refined by a Newton step on y_jᵀQ(s)y_j = 0, and
    its load factor y_jᵀP / (y_jᵀ(2 s_j M̄ + C̄) y_j) taken from it, except a nearly defective
    mode (below MODAL_CONDITION_FLOOR), which keeps the eigen-solution's own."""
    P = system.load_vector(x_p)
    modes = system.modes()
    Phi, W = modes.shapes, modes.frequencies
    N, m = system.n_dof, system.n_equipment
    A = np.zeros((2 * N, 2 * N))
    A[:N, N:] = np.diag(W)
    A[N:, :N] = -np.diag(W)
    A[N:, N:] = -(Phi.T @ system.C @ Phi)
    B = np.concatenate([np.zeros(N), Phi.T @ P])
    lam, V = np.linalg.eig(A)
    b = np.linalg.solve(V, B)
    shape = (Phi / W[None, :]) @ V[:N, :]  # u = Φ W⁻¹ (W η)
    keep = (lam.imag > 0.0) | (lam.imag == 0.0)
    lam, shape, b = lam[keep], shape[:, keep], b[keep]
    mass = np.diag(system.M)
    M, C, K = system.M, system.C, system.K

    def condition_of(s: complex, y: np.ndarray, a: complex) -> float:
        return abs(a) / (2.0 * abs(s) * float(np.sum(mass * np.abs(y) ** 2)))

    for j in range(lam.size):
        s = dense_pole = complex(lam[j])
        y = _polished(system, s, shape[:, j])
        if y is not None:
            # one Newton step on yᵀQ(s)y = 0 (Q = s²M̄ + sC̄ + K̄, here with the dense matrices;
            # its derivative is a): the pole to its own round-off where the dense solve had
            # eps λ_max of the undamped modes; at most POLISH_ACCEPTANCE of |s|, as the core
            a0 = y @ ((2.0 * s) * M + C) @ y
            if condition_of(s, y, a0) >= MODAL_CONDITION_FLOOR:
                step = (y @ ((s * s) * M + s * C + K) @ y) / a0
                if np.isfinite(step) and 0.0 < abs(step) <= POLISH_ACCEPTANCE * abs(s):
                    s1 = s - step
                    if lam[j].imag == 0.0:
                        s1 = complex(s1.real, 0.0)
                    y1 = _polished(system, s1, shape[:, j])
                    if y1 is not None:
                        s, y = s1, y1
                        lam[j] = s1
        if y is None:
            y = shape[:, j]
        a = y @ ((2.0 * lam[j]) * M + C) @ y
        if condition_of(complex(lam[j]), y, a) >= MODAL_CONDITION_FLOOR:
            shape[:, j] = y
            b[j] = (y @ P) / a
        else:  # nearly defective: the eigen-solution's own mode, pole and load factor
            lam[j] = dense_pole
    weights = np.where(lam.imag > 0.0, 2.0, 1.0)
    real = lam.imag == 0.0
    residues = shape[:m, :] * b[None, :]
    residues[:, real] = residues[:, real].real
    states = [_dominant(system, shape[:, j]) for j in range(lam.size)]
    pm = PoleModel(lam, weights, residues, states, "exact", x_p, shapes=shape)
    pm.undamped_frequencies = np.asarray(W, dtype=float).copy()
    return pm


def first_order_pole_model(
    system: Any, x_p: float | str, tuning_threshold: float, all_rows: bool = False
) -> PoleModel:
    """The first-order model (a port of the core's ``first_order_pole_model``); with
    ``all_rows`` also the residues of the beam-modal unknowns (``all_residues``)."""
    m, n = system.n_equipment, system.n_modes
    N = m + n
    phip = system.load_vector(x_p)[m:]
    # a cluster first order cannot hold on its block of E, for the refinement to make exact
    modes, strong_coupling = _pole_model_modes(system, tuning_threshold)
    F = modes.shapes
    Fi, Fb = F[:m], F[m:]
    items = system.equipment
    mass = np.array([e.mass for e in items], dtype=float)
    k = np.array([e.stiffness for e in items], dtype=float)
    c = np.array([e.damping for e in items], dtype=float)
    phi = np.array([system.structure.mode_shapes(n, e.x) for e in items]).reshape(m, n)
    Om = system.structure.frequencies(n)
    beamK, beamC = Om**2, 2.0 * np.asarray(system.damping_ratios) * Om
    Y = phi @ Fb
    Wt = Fi - Y

    def products(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        ff = Fb[:, a] * Fb[:, b]
        ww = Wt[:, a] * Wt[:, b]
        Mab = (mass[:, None] * Fi[:, a] * Fi[:, b]).sum(0) + ff.sum(0)
        Kab = (beamK[:, None] * ff).sum(0) + (k[:, None] * ww).sum(0)
        Cab = (beamC[:, None] * ff).sum(0) + (c[:, None] * ww).sum(0)
        return Mab, Cab, Kab

    idx = np.arange(N)
    Md, Cd, Kd = products(idx, idx)
    lam = Kd / Md
    # Ritz groups: consecutive modes coupled beyond GROUP_COUPLING of their gap, and modes that
    # share a participating state (the modes of one perturbation cluster)
    parent = list(range(N))
    if N > 1:
        Mo, Co, Ko = products(idx[:-1], idx[1:])
        lbar = 0.5 * (lam[:-1] + lam[1:])
        coupling = np.abs(Ko - lbar * Mo) + np.sqrt(lbar) * np.abs(Co)
        for q in range(1, N):
            # a coupling at round-off level (an item at a node) leaves equal frequencies apart
            if (
                coupling[q - 1] > GROUP_COUPLING * abs(lam[q] - lam[q - 1])
                and coupling[q - 1] > 1e-12 * lbar[q - 1]
            ):
                _union(parent, q - 1, q)
    sqm = np.sqrt(np.diag(system.M))
    owner: dict[int, int] = {}
    for j in range(N):
        part = sqm * np.abs(F[:, j])
        for p_ in np.flatnonzero(part >= PARTICIPATION * part.max()):
            if int(p_) in owner:
                _union(parent, owner[int(p_)], j)
            else:
                owner[int(p_)] = j
    members: dict[int, list[int]] = {}
    for j in range(N):
        members.setdefault(_find(parent, j), []).append(j)

    def item_rows(s: complex, psi: np.ndarray) -> np.ndarray:
        """Item rows by the items' own equation, u_r = κ_r y_r/(m_r s² + κ_r), but for an item
        that takes part in the mode near resonance (or resonant to round-off): its cluster row."""
        kap = k + c * s
        den = mass * s * s + kap
        y = phi @ psi[m:]
        rows = psi[:m].astype(complex)
        near = np.abs(den) / np.abs(kap)
        peak = float(np.max(np.sqrt(np.diag(system.M)) * np.abs(psi)))
        participant = np.sqrt(mass) * np.abs(psi[:m]) >= PARTICIPATION * peak
        follow = ~((participant & (near < RESONANT)) | (near <= 1e-12))
        rows[follow] = kap[follow] * y[follow] / den[follow]
        return rows

    poles: list[complex] = []
    weights: list[float] = []
    residues: list[np.ndarray] = []
    beam_rows: list[np.ndarray] = []
    states: list[int] = []
    groups: list[int] = []
    for gi, mem in enumerate(members.values()):
        g = np.array(mem)
        group = -1 if g.size == 1 else gi
        Mg = np.empty((g.size, g.size))
        Cg = np.empty_like(Mg)
        Kg = np.empty_like(Mg)
        for a in range(g.size):
            Mg[a], Cg[a], Kg[a] = products(np.full(g.size, g[a]), g)
        bg = Fb[:, g].T @ phip
        kk = g.size
        if kk == 1:
            # a single mode: the roots of M s² + C s + K = 0 in closed form (as the core)
            Mj, Cj, Kj = float(Mg[0, 0]), float(Cg[0, 0]), float(Kg[0, 0])
            disc = Cj * Cj - 4.0 * Mj * Kj
            psi = F[:, g[0]].astype(complex)
            roots: list[tuple[complex, float, complex]] = []
            if disc < 0.0:
                s1 = complex(-Cj / (2.0 * Mj), math.sqrt(-disc) / (2.0 * Mj))
                roots.append((s1, 2.0, bg[0] / (Mj * 2j * s1.imag)))
            else:
                sq_disc = math.sqrt(disc)
                r1, r2 = (-Cj + sq_disc) / (2.0 * Mj), (-Cj - sq_disc) / (2.0 * Mj)
                if r1 == r2:
                    _critical_mode(system, _dominant(system, psi))
                roots += [
                    (complex(r1), 1.0, complex(bg[0] / (Mj * (r1 - r2)))),
                    (complex(r2), 1.0, complex(bg[0] / (Mj * (r2 - r1)))),
                ]
            for s1, wgt, beta1 in roots:
                poles.append(s1)
                weights.append(wgt)
                residues.append(item_rows(s1, psi) * beta1)
                beam_rows.append(psi[m:] * beta1)
                states.append(_dominant(system, psi))
                groups.append(group)
            continue
        # the state (w̄ y, ẏ), w̄² the mean eigenvalue of the block: a balanced state matrix
        wbar = math.sqrt(max(float(np.mean(np.diag(Kg) / np.diag(Mg))), 1e-300))
        A = np.zeros((2 * kk, 2 * kk))
        A[:kk, kk:] = wbar * np.eye(kk)
        A[kk:, :kk] = -np.linalg.solve(Mg, Kg) / wbar
        A[kk:, kk:] = -np.linalg.solve(Mg, Cg)
        B = np.concatenate([np.zeros(kk), np.linalg.solve(Mg, bg)])
        ev, V = np.linalg.eig(A)
        beta = np.linalg.solve(V, B)
        for j in range(ev.size):
            if ev[j].imag < 0.0:
                continue
            # Cg ⪰ 0: no pole right of the imaginary axis; an undamped block's real parts are
            # round-off of either sign, and a positive one a negative damping ratio
            re = min(float(ev[j].real), 0.0)
            s = complex(re, 0.0) if ev[j].imag == 0.0 else complex(re, ev[j].imag)
            psi = F[:, g] @ V[:kk, j] / wbar
            poles.append(s)
            weights.append(2.0 if s.imag > 0.0 else 1.0)
            residues.append(item_rows(s, psi) * beta[j])
            beam_rows.append(psi[m:] * beta[j])
            states.append(_dominant(system, psi))
            groups.append(group)
    R = np.array(residues, dtype=complex).T.reshape(m, len(poles))
    full = None
    if all_rows:
        full = np.vstack([R, np.array(beam_rows, dtype=complex).T.reshape(n, len(poles))])
    pm = PoleModel(
        np.array(poles),
        np.array(weights),
        R,
        states,
        "perturbation",
        x_p,
        all_residues=full,
        groups=groups,
    )
    pm.undamped_frequencies = np.sort(np.sqrt(lam))
    pm.strong_coupling = strong_coupling
    return pm


def refine(model: PoleModel, which: Sequence[int], exact: PoleModel) -> bool:
    """Replace the first-order poles ``which`` by the exact ones they approximate.

    A pole takes the nearest exact eigenvalue of its kind (real for a real pole, not real for
    a complex one) not taken by a pole refined before, when that is nearer to it than half
    the distance to any other pole of the model (the rule of the core's refinement). Where a
    pole finds none, a set S of poles (its Ritz group, or it
    alone) grows by the group of the nearest pole outside it, up to REFINE_REGIONS times: S's
    poles not yet tried take their own discs first; then every pole of S not yet exact (the
    missed one first, then the others in order) takes the nearest eigenvalue not taken that
    is nearer than half the distance to the nearest pole outside S. Returns False if some
    pole found none.
    """
    taken = [j for j in range(len(model)) if model.exact[j] and model.method != "exact"]
    used = {int(np.argmin(np.abs(exact.poles - model.poles[j]))) for j in taken}

    def take(j: int, others: np.ndarray) -> bool:
        seed = model.poles[j]
        gap = float(np.min(np.abs(others - seed))) if others.size else math.inf
        radius = min(0.5 * gap, 0.5 * abs(seed))
        d = np.abs(exact.poles - seed)
        d[list(used)] = np.inf
        # an eigenvalue of the pole's kind only: a complex pole (weight 2) stands for a
        # conjugate pair, which a real eigenvalue is not (an item damped near critically whose
        # first-order pair is two real roots), and a real pole for a real eigenvalue
        d[exact.weights != model.weights[j]] = np.inf
        q = int(np.argmin(d))
        if not d[q] < radius:
            return False
        used.add(q)
        s = exact.poles[q]
        model.first_order_error[j] = abs(s - seed) / abs(s)
        model.poles[j] = s
        model.residues[:, j] = exact.residues[:, q]
        model.exact[j] = True
        return True

    missed: list[int] = []

    def own_disc(j: int) -> None:
        if not take(j, np.delete(model.poles, j)):
            missed.append(j)

    for j in which:
        if not model.exact[j]:
            own_disc(j)
    ok = True
    k = 0
    while k < len(missed):  # own_disc below may add to missed
        j = missed[k]
        k += 1
        if model.exact[j]:
            continue  # taken in an earlier set
        S = np.zeros(len(model), dtype=bool)
        S[with_groups(model, [j])] = True
        found = False
        for region in range(REFINE_REGIONS):
            if region > 0 or model.groups[j] < 0:
                if S.all():
                    break
                d = np.abs(model.poles - model.poles[j])
                d[S] = np.inf
                S[with_groups(model, [int(np.argmin(d))])] = True
            # S's other poles first by their own discs, as a refinement of them all would
            for q in np.flatnonzero(S):
                if not model.exact[q] and int(q) not in missed:
                    own_disc(int(q))
            outside = model.poles[~S]
            found = all(
                model.exact[p] or take(p, outside)
                for p in [j] + [int(q) for q in np.flatnonzero(S) if q != j]
            )
            if found:
                break
        ok = ok and found
    return ok


_refine = refine  # the function, under a name the parameter below does not hide


def pole_model(
    system: Any,
    x_p: float,
    modes: str = "perturbation",
    tuning_threshold: float = 3.0,
    refine: bool = False,
) -> PoleModel:
    """The pole–residue model of a system for a load at x_p (the core's ``pole_model``):
    ``modes`` "exact" or "perturbation"; with ``refine`` every first-order pole is made exact."""
    _v.choice("modes", modes, ("perturbation", "exact"))
    if modes == "exact":
        return exact_pole_model(system, x_p)
    model = first_order_pole_model(system, x_p, _v.positive("tuning_threshold", tuning_threshold))
    if refine:
        _refine(model, range(len(model)), exact_pole_model(system, x_p))
    return model


def with_groups(model: PoleModel, which: Sequence[int]) -> list[int]:
    """The poles ``which`` and every other pole of their Ritz groups."""
    out = list(which)
    for j in which:
        g = model.groups[j]
        if g < 0:
            continue
        out += [q for q in range(len(model)) if model.groups[q] == g and q not in out]
    return out
