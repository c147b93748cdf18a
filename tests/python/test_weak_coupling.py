"""The exact solution keeps its digits for an item the beam barely moves.

An item a few 1e-6 L from a clamped end, where every mode shape grows as (β_i x)², moves 1e-12
as much as the other items. Three things lost its digits there, each now fixed
(docs/derivation.md, Part I §4, "Weakly coupled items", and Part V §3):

- the mode shapes themselves: the exponential form holds φ_i near a clamped end only to
  eps / (β x)² relative (4.3e-6 at 1.8e-6 L), so that the core and the twin described two
  systems that differed by that much in the item's coupling;
- the dense eigen-solves fix every entry of a mode to about eps of its largest, far above the
  item's entries in the modes it does not dominate (the core's modal exact peak of such an item
  came out 3.6 times the true one): the modes are polished from the rows of Eq. 1.6
  (``cpp/src/mode_polish.hpp``), the solved items' rows at once, with the mode's largest entry
  kept (an item tiny in its mode but nearest its resonance was once kept instead, and the
  polish was refused: 5.5e-5 off);
- the poles keep eps λ_max of the undamped modes from the dense solve, and the residues of a
  pair 0.25 % apart then 1e-9 off: one Newton step on yᵀQ(s)y = 0 takes each pole to round-off.

The references are independent of the code under test: the twin's exact solution, a Padé
exponential of the physical state matrix (no eigenvectors at all), and mpmath's roots and null
vectors of Q(s) = s²M̄ + sC̄ + K̄ at 40 digits.
"""

from __future__ import annotations

import functools
import warnings
from types import ModuleType
from typing import Any

import mpmath as mp
import numpy as np
import pytest

import beamequip as core
import beamequip.reference as ref
from beamequip import random_systems as rs

# Both solutions are exact; what separates them is round-off. The twin's march multiplies the
# state by its exponential up to ~1e4 times (each product good to eps of the item's own
# entries, which its balancing keeps apart from the beam's), ~1e-12 relative; the modal sum's
# poles and residues are good to ~1e-14 (against mpmath below), with a cancellation of ~10
# between the item's own mode and the beam's. Measured by `python bench/envelope_checks.py exact
# --seeds 0-12` (these 64 systems among 2091 items of such draws): at most 3.6e-12. Before the
# three fixes the same command gave up to 1.7e-3 (and the cantilever without any polish was off
# by a factor 3.6); 1e-10 keeps a margin of about 30 over the measured round-off.
REL = 1e-10

CLAMPED = ("clamped-free", "clamped-pinned", "clamped-clamped")
N_CLAMPED, N_PINNED = 30, 30


def _cases(impl: ModuleType) -> list[tuple[Any, Any, str]]:
    # the four systems a search found, 30 drawn with an item 1e-6 to 5e-6 L from a clamped end
    # (seed 0: its 23rd is the case of the kept tiny carrier) and 30 from a pinned end (seed 5:
    # its 6th had a pole off by 1e-11 and its item's peak by 2.9e-7)
    cases = rs.found_near_support_systems(impl)
    cases += rs.near_support_systems(N_CLAMPED, seed=0, impl=impl, supports=CLAMPED)
    cases += rs.near_support_systems(N_PINNED, seed=5, impl=impl)
    return [(c.system, c.load, c.description) for c in cases]


@pytest.mark.parametrize("k", range(4 + N_CLAMPED + N_PINNED))
def test_exact_keeps_the_digits_of_an_item_the_beam_barely_moves(k: int) -> None:
    s_c, load_c, desc = _cases(core)[k]
    s_r, load_r, _ = _cases(ref)[k]
    dt = rs.reference_dt(s_c)
    t_end = min(float(s_c.default_t_end(load_c)), 1.0)  # the twin's exponential is the slow one
    got = np.asarray(s_c.peak_response(load_c, method="exact", dt=dt, t_end=t_end))
    want = np.asarray(s_r.peak_response(load_r, method="exact", dt=dt, t_end=t_end))
    # every item against its own peak, however small
    np.testing.assert_array_less(np.abs(got - want), REL * want, err_msg=desc)


@functools.cache
def _mp_poles(k: int) -> tuple[np.ndarray, np.ndarray]:
    """The four lowest roots of det Q(s) of case k (the twin's matrices: the two
    implementations' differ by round-off) and the items' residues y_r yᵀP / yᵀQ'(s)y, at 40
    digits: Newton on the Rayleigh functional from the twin's dense poles, with y the null
    vector of Q(s) with its largest entry (in the mass metric, from a first solve) fixed to 1."""
    system, load, _ = _cases(ref)[k]
    dense = np.linalg.eigvals(
        np.block(
            [
                [np.zeros((system.n_dof, system.n_dof)), np.eye(system.n_dof)],
                [-np.linalg.solve(system.M, system.K), -np.linalg.solve(system.M, system.C)],
            ]
        )
    )
    dense = dense[dense.imag >= 0.0]
    near = dense[np.argsort(np.abs(dense))[:4]]
    M, C, K = (np.asarray(a, dtype=float) for a in (system.M, system.C, system.K))
    P = np.asarray(system.load_vector(load.x), dtype=float)
    N, m = M.shape[0], system.n_equipment
    poles, residues = [], []
    with mp.workdps(40):
        Mm, Cm, Km = (mp.matrix(a.tolist()) for a in (M, C, K))
        Pm = mp.matrix(P.tolist())

        def solve(A: list[list[Any]], b: list[Any]) -> list[Any]:
            # Gaussian elimination with partial pivoting, the pivot chosen by its magnitude in
            # doubles (mpmath's lu_solve takes its magnitudes at full precision: 10x slower)
            n = len(b)
            for col in range(n):
                p = max(range(col, n), key=lambda i: abs(complex(A[i][col])))
                A[col], A[p] = A[p], A[col]
                b[col], b[p] = b[p], b[col]
                inv = 1 / A[col][col]
                for i in range(col + 1, n):
                    f = A[i][col] * inv
                    if f:
                        row, top = A[i], A[col]
                        for j in range(col + 1, n):
                            row[j] -= f * top[j]
                        b[i] -= f * b[col]
            x = [mp.mpc(0)] * n
            for i in range(n - 1, -1, -1):
                acc = b[i]
                for j in range(i + 1, n):
                    acc -= A[i][j] * x[j]
                x[i] = acc / A[i][i]
            return x

        def null_vector(s: Any, c: int) -> Any:
            Q = s * s * Mm + s * Cm + Km
            rest = [k for k in range(N) if k != c]
            x = solve([[Q[i, j] for j in rest] for i in rest], [-Q[i, c] for i in rest])
            y = mp.matrix(N, 1)
            y[c] = 1
            for t, k in enumerate(rest):
                y[k] = x[t]
            return Q, y

        def derivative(s: Any, y: Any) -> Any:  # yᵀQ'(s)y = yᵀ(2sM̄ + C̄)y
            return sum(
                y[i] * sum((2 * s * Mm[i, k] + Cm[i, k]) * y[k] for k in range(N)) for i in range(N)
            )

        for s0 in near:
            s = mp.mpc(complex(s0))
            # the carrier: the largest entry of the null vector found with the first one fixed
            _, y = null_vector(s, 0)
            c = int(np.argmax([float(abs(y[k]) * mp.sqrt(Mm[k, k])) for k in range(N)]))
            for _ in range(30):
                Q, y = null_vector(s, c)
                f = sum(y[i] * sum(Q[i, k] * y[k] for k in range(N)) for i in range(N))
                a = derivative(s, y)
                step = f / a
                s -= step
                if abs(step) <= mp.mpf(10) ** -32 * abs(s):
                    break
            Q, y = null_vector(s, c)
            a = derivative(s, y)
            yP = sum(y[k] * Pm[k] for k in range(N))
            poles.append(complex(s))
            residues.append([complex(y[r] * yP / a) for r in range(m)])
    return np.array(poles), np.array(residues).T


# the found systems and the two drawn cases named in _cases
ORACLE_CASES = (0, 1, 2, 3, 4 + 22, 4 + N_CLAMPED + 5)


@pytest.mark.parametrize("k", ORACLE_CASES)
def test_exact_poles_and_residues_against_40_digits(impl: ModuleType, k: int) -> None:
    """The exact pole model's four lowest poles and their residues at every item (the modes an
    item the beam barely moves takes part in) against mpmath. The pole to 1e-13 relative and
    each residue to 1e-11 of itself: the Newton step leaves the pole at the round-off of the
    terms of Q(s) (a few eps), and the polished entries carry it with the 1/rel of their rows
    (at most 1e3, POLISH_SEPARATION) on a few eps: ~1e-13, and 1e-11 keeps a margin of 100. The
    dense solution alone was off by up to 1.5e-2 (an item's entry in the other item's mode) and
    its poles by 9.5e-11."""
    system, load, desc = _cases(impl)[k]
    model = impl.pole_model(system, load.x, modes="exact")
    want_s, want_R = _mp_poles(k)
    order = [int(np.argmin(np.abs(model.poles - s))) for s in want_s]
    got_s, got_R = model.poles[order], np.asarray(model.residues)[:, order]
    assert np.abs(got_s - want_s).max() <= 1e-13 * np.abs(want_s).max(), desc
    rel = np.abs(got_R - want_R) / np.abs(want_R)
    assert rel.max() <= 1e-11, (desc, rel)


def _near_clamped_end_systems(seed: int, count: int) -> list[tuple[Any, float]]:
    """Seeded systems of the core with one item 1e-6 to 3e-3 L from a clamped end (mass
    0.1 to 2000 kg on a 12 m, 800 kg/m beam, 0.3 to 3 Ω₁) beside an ordinary item near one
    of the three lowest modes; the load anywhere in [0.1, 0.9] L."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(count):
        beam = core.Beam(5.12e8, 800.0, 12.0, supports=str(rng.choice(CLAMPED_SUPPORTS)))
        W = beam.frequencies(3)
        near = core.Equipment.from_frequency(
            mass=float(10 ** rng.uniform(-1, 3.3)),
            omega=float(W[0] * rng.uniform(0.3, 3.0)),
            damping_ratio=0.02,
            x=12.0 * float(10 ** rng.uniform(-6, -2.5)),
        )
        other = core.Equipment.from_frequency(
            mass=float(10 ** rng.uniform(0, 2.5)),
            omega=float(W[int(rng.integers(0, 3))] * rng.uniform(0.9, 1.1)),
            damping_ratio=0.01,
            x=12.0 * float(rng.uniform(0.2, 0.8)),
        )
        items = [near, other] if rng.random() < 0.5 else [other, near]
        system = core.System(beam, items, 20, float(rng.uniform(0.0, 0.03)))
        out.append((system, 12.0 * float(rng.uniform(0.1, 0.9))))
    return out


CLAMPED_SUPPORTS = ("clamped-clamped", "clamped-pinned", "clamped-free")


def test_refined_residues_of_an_item_the_mode_barely_moves() -> None:
    """The refinement's residues (Newton on the characteristic matrix, the residue from its
    null vector) against the exact model's (polished modes), each relative to itself. The
    null vector's solve leaves every entry off by eps of its largest, and the force of an item
    next to a clamped end at a beam mode's pole is far below that: on these systems its
    residues came out up to 0.26 off (median 2e-11), and the bound and the share left out with
    them (on the system of the next test a false W5 that peak_response did not give). Each such
    entry is now solved from its own row. What is left: the poles' round-off, which a residue
    passes on amplified by |s| / (the distance to the next pole), ~1e-12 · 1e4 ~ 1e-8 at most
    here; measured 2.7e-10 (median 1e-15)."""
    worst = 0.0
    for system, x_p in _near_clamped_end_systems(3, 30):
        ex = core.pole_model(system, x_p, modes="exact")
        rf = core.pole_model(system, x_p, refine=True)
        R_ex = np.asarray(ex.residues) * np.asarray(ex.weights)
        R_rf = np.asarray(rf.residues) * np.asarray(rf.weights)
        for j, s in enumerate(np.asarray(rf.poles)):
            i = int(np.argmin(np.abs(np.asarray(ex.poles) - s)))
            scale = np.abs(R_ex[:, i])
            assert np.all(scale > 0.0)
            worst = max(worst, float(np.max(np.abs(R_rf[:, j] - R_ex[:, i]) / scale)))
    assert worst <= 1e-7, worst


def test_estimate_and_response_give_one_advice_for_an_item_next_to_a_clamped_end() -> None:
    """A 1920 kg item 1.3 mm from a clamped end (an independent check's system): with its
    residues as they were, peak_estimate (every pole refined, for the bound) counted the poles
    left out at 108 % of its estimate and warned (W5), while peak_response, on first-order
    residues, did not; the estimate itself was right (+0.04 %). Now the share left out is the
    same both ways, 0.47 %, no warning from either, and the bound the twin's (whose refined
    poles are its exact model's) to 1e-10."""
    records = {}
    for mod in (core, ref):
        beam = mod.Beam(5.12e8, 800.0, 12.0, supports="clamped-clamped")
        items = [
            mod.Equipment(
                0.5260484567731878, 9616.442868592087, 3.3242260552898824, 7.106138716744708
            ),
            mod.Equipment(1920.0, 26781518.78874778, 14583.365231350159, 0.001302624442138947),
        ]
        load = mod.ImpactLoad.rectangular(1.0, 0.006654805705401457, 7.96766111415957)
        system = mod.System(beam, items, 30, 0.028637772026404922)
        with warnings.catch_warnings():
            warnings.simplefilter("error", core.AccuracyWarning)
            records[mod] = system.peak_estimate(load, method="envelope")
            system.peak_response(load, method="envelope")
    for e in records[core]:
        assert e.neglected <= 0.01 * e.estimate, e
    np.testing.assert_allclose(
        [e.bound for e in records[core]], [e.bound for e in records[ref]], rtol=1e-10, atol=0.0
    )
