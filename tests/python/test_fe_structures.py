"""A beam with items on other supports against an independent finite-element model, and the
perturbation analysis and the estimates against the exact solution as for the simply
supported beam (issue 11).

The FE model is written here: Hermite (cubic) Euler–Bernoulli elements with consistent mass,
each item a mass on a spring and a dashpot to its beam node, solved by scipy (eigh for the
frequencies, its complex modes stepped exactly for piecewise-linear loads for the time
history). beamequip keeps
n modes of the continuous beam; the FE model all its own. What separates them is derived below:

* Modal truncation. The modes above n respond quasi-statically, with the flexibility
  F(x, s) = G(x, s) - sum_{i<=n} phi_i(x) phi_i(s) / Omega_i^2 (G the static Green's function:
  the FE model's, which cubic elements give exactly at their nodes). Spring r then acts in
  series with F_rr: to first order the eigenvalue of combined mode j moves by
  d lambda_j = -sum_rs k_r k_s F_rs d_jr d_js (d_jr the stretch u_r - y(x_r) of the
  mass-normalized mode j), so the retained-mode model is high by -d lambda_j / (2 omega_j).
* The peak of item r: the softening k_r F_rr shifts its detuning by k_r F_rr / 2, which moves
  a tuned pair's beat amplitude by at most that over 2 gamma^{1/2} (max over alpha of
  alpha / (alpha^2 + gamma)); and the load reaches x_r through F(x_r, x_p) quasi-statically,
  which the item answers with at most omega_r |F_rp| int |p| dt. Both grids sample every dt:
  at most (omega_r dt)^2 / 8 of a peak between them.
* The FE model's own error, O(h^4): the frequencies of the bare FE beam against the exact
  ones, and for the peaks Richardson's estimate |P_h - P_2h| / 15 from a second, coarser mesh.
"""

from __future__ import annotations

import math
import warnings
from types import ModuleType
from typing import Any

import numpy as np
import pytest
import scipy.linalg as sl

from beamequip import AccuracyWarning

EI, RHOA, L = 1.728e10, 0.3729, 120.0  # the paper's beam (lb, in, s)


# ------------------------------------------------------------------ the FE model
def fe_beam(supports: str, n_el: int) -> tuple[np.ndarray, np.ndarray, list[int], float]:
    """Stiffness and mass of the supported FE beam, the free DOFs (w_0, theta_0, w_1, ...) and
    the element length."""
    h = L / n_el
    ke = (EI / h**3) * np.array(
        [
            [12, 6 * h, -12, 6 * h],
            [6 * h, 4 * h * h, -6 * h, 2 * h * h],
            [-12, -6 * h, 12, -6 * h],
            [6 * h, 2 * h * h, -6 * h, 4 * h * h],
        ]
    )
    me = (RHOA * h / 420) * np.array(
        [
            [156, 22 * h, 54, -13 * h],
            [22 * h, 4 * h * h, 13 * h, -3 * h * h],
            [54, 13 * h, 156, -22 * h],
            [-13 * h, -3 * h * h, -22 * h, 4 * h * h],
        ]
    )
    nd = 2 * (n_el + 1)
    K, M = np.zeros((nd, nd)), np.zeros((nd, nd))
    for e in range(n_el):
        K[2 * e : 2 * e + 4, 2 * e : 2 * e + 4] += ke
        M[2 * e : 2 * e + 4, 2 * e : 2 * e + 4] += me
    fixed: list[int] = []
    for end, node in zip(supports.split("-"), (0, n_el), strict=True):
        fixed += {"clamped": [2 * node, 2 * node + 1], "pinned": [2 * node], "free": []}[end]
    free = [d for d in range(nd) if d not in fixed]
    return K[np.ix_(free, free)], M[np.ix_(free, free)], free, h


class FEModel:
    """The beam and its items as one FE model (the items' DOFs after the beam's)."""

    def __init__(self, supports: str, n_el: int, items: list[Any], xp: float) -> None:
        Kb, Mb, free, h = fe_beam(supports, n_el)
        nb, m = len(free), len(items)
        N = nb + m

        def w_dof(x: float) -> int:
            node = round(x / h)
            assert abs(node * h - x) < 1e-9 * L, "items and the load sit on FE nodes"
            return free.index(2 * node)

        K, M, C = np.zeros((N, N)), np.zeros((N, N)), np.zeros((N, N))
        K[:nb, :nb], M[:nb, :nb] = Kb, Mb
        for r, e in enumerate(items):
            j, q = w_dof(e.x), nb + r
            M[q, q] = e.mass
            for A, c in ((K, e.stiffness), (C, e.damping)):
                A[q, q] += c
                A[j, j] += c
                A[q, j] -= c
                A[j, q] -= c
        self.K, self.M, self.C, self.Kb, self.Mb = K, M, C, Kb, Mb
        self.nb, self.m = nb, m
        self.item_dofs = [w_dof(e.x) for e in items]
        self.load_dof = w_dof(xp)

    def frequencies(self, count: int) -> np.ndarray:
        return np.sqrt(sl.eigh(self.K, self.M, eigvals_only=True)[:count])

    def beam_frequencies(self, count: int) -> np.ndarray:
        return np.sqrt(sl.eigh(self.Kb, self.Mb, eigvals_only=True)[:count])

    def flexibility(self, dofs: list[int]) -> np.ndarray:
        """The static Green's function of the bare beam between nodes (exact at FE nodes)."""
        return np.linalg.inv(self.Kb)[np.ix_(dofs, dofs)]

    def peaks(self, load: Any, dt: float, t_end: float) -> np.ndarray:
        """max |u_r| over t_k = k dt: the state equation x' = A x + b p(t) in its complex modes
        (numpy's eig), each stepped exactly for a load linear on every step,
        q_{k+1} = e^{s dt} q_k + dt b_s (p_k (phi1 - phi2) + p_{k+1} phi2), phi1 = (e^z - 1)/z,
        phi2 = (e^z - 1 - z)/z^2, z = s dt (exact for a piecewise-linear load whose knots lie
        on the grid). scipy's lsim, with its one matrix exponential of the stiff state matrix,
        loses digits on the finer meshes; the modes do not."""
        N, m = self.K.shape[0], self.m
        Mi = np.linalg.inv(self.M)
        A = np.block([[np.zeros((N, N)), np.eye(N)], [-Mi @ self.K, -Mi @ self.C]])
        P = np.zeros(N)
        P[self.load_dof] = 1.0
        lam, V = np.linalg.eig(A)
        bq = np.linalg.solve(V, np.concatenate([np.zeros(N), Mi @ P]))
        rows = V[self.nb : self.nb + m, :]  # the items' displacements
        z = lam * dt
        E = np.exp(z)
        small = np.abs(z) < 1e-5  # Taylor below: the series' next terms are < 1e-10
        zs = np.where(small, 1.0, z)
        phi1 = np.where(small, 1.0 + z / 2.0, (E - 1.0) / zs)
        phi2 = np.where(small, 0.5 + z / 6.0, (E - 1.0 - z) / zs**2)
        g0, g1 = dt * bq * (phi1 - phi2), dt * bq * phi2
        t = np.arange(int(round(t_end / dt)) + 1) * dt
        p = load.evaluate(t)
        q = np.zeros(2 * N, dtype=complex)
        peak = np.zeros(m)
        for k in range(1, t.size):
            q = E * q + g0 * p[k - 1] + g1 * p[k]
            peak = np.maximum(peak, np.abs((rows @ q).real))
        return peak


# ------------------------------------------------------------------ the truncation estimate
def truncation(core: ModuleType, system: Any, fe: FEModel, xp: float) -> dict[str, np.ndarray]:
    """The first-order effects of the modes above n (see the module docstring)."""
    beam, n, items = system.structure, system.n_modes, system.equipment
    m = len(items)
    xs = [e.x for e in items] + [xp]
    phi = np.array([beam.mode_shapes(n, x) for x in xs])  # (m + 1, n)
    F = fe.flexibility(fe.item_dofs + [fe.load_dof]) - (phi / beam.frequencies(n) ** 2) @ phi.T
    modes = system.modes()
    k = np.array([e.stiffness for e in items])
    d = modes.shapes[:m] - phi[:m] @ modes.shapes[m:]  # stretch of each spring, (m, N)
    kd = k[:, None] * d
    dlam = -np.einsum("rj,rs,sj->j", kd, F[:m, :m], kd)
    return {
        "high_by": -dlam / (2.0 * modes.frequencies),  # omega_model - omega_true [rad/s]
        "softening": k * np.diag(F[:m, :m]),  # k_r F_rr
        "feed": np.abs(F[:m, m]),  # |F(x_r, x_p)|
    }


CASES = [
    # (supports, items: (mode, gamma, x, alpha, xi), load x, n modes)
    ("clamped-clamped", [(1, 0.01, 30.0, 0.0, 0.02)], 90.0, 6),
    ("clamped-clamped", [(2, 0.02, 80.0, 0.05, 0.01), (1, 0.003, 50.0, -0.1, 0.02)], 20.0, 6),
    ("clamped-free", [(1, 0.01, 120.0, 0.0, 0.02), (2, 0.005, 60.0, 0.1, 0.01)], 100.0, 6),
]
N_EL = 120  # h = 1 in: the FE frequencies of the modes that matter are good to ~1e-7


def _setup(core: ModuleType, case: Any, n_el: int = N_EL) -> tuple[Any, FEModel, Any]:
    supports, specs, xp, n = case
    beam = core.Beam(EI, RHOA, L, supports)
    items = [core.Equipment.tuned(beam, *s) for s in specs]
    return core.System(beam, items, n), FEModel(supports, n_el, items, xp), beam


@pytest.mark.parametrize("case", CASES, ids=[f"{c[0]}-{len(c[1])}" for c in CASES])
def test_frequencies_against_fe(core: ModuleType, case: Any) -> None:
    """beamequip's exact frequencies minus the derived truncation shift agree with the FE
    model's to the FE model's own error; the shift itself is what separates them."""
    system, fe, beam = _setup(core, case)
    count = system.n_dof
    w_be = system.modes().frequencies
    w_fe = fe.frequencies(count)
    # the FE model's own error, from its bare beam against the exact roots (monotone in i)
    n = system.n_modes
    e_fe = np.maximum.accumulate(np.abs(fe.beam_frequencies(n) / beam.frequencies(n) - 1.0))
    fe_err = e_fe[np.minimum(np.arange(count), n - 1)]
    tr = truncation(core, system, fe, case[2])
    rel_shift = tr["high_by"] / w_fe
    residual = (w_be - tr["high_by"]) / w_fe - 1.0
    # first order leaves (d lambda)^2 over the gaps: 5% of the shift is ample
    tol = 0.05 * np.abs(rel_shift) + 1.5 * fe_err + 1e-12
    assert np.all(np.abs(residual) <= tol), (residual, tol)
    # the test has teeth: for the tuned pairs the shift is well above the FE model's error,
    # and the retained-mode model is above the truth (a Ritz model of the continuum)
    assert np.max(np.abs(rel_shift)) > 20 * fe_err[0]
    assert np.all(rel_shift > -1e-15)


@pytest.mark.parametrize("case", CASES, ids=[f"{c[0]}-{len(c[1])}" for c in CASES])
def test_peaks_against_fe(core: ModuleType, case: Any) -> None:
    """The exact peak of every item against the FE time history, within the derived
    truncation, sampling and FE errors."""
    system, fe, _ = _setup(core, case)
    xp = case[2]
    load = core.ImpactLoad.triangular(1000.0, 0.004, xp)  # knots on the grid of dt
    dt = 5e-5
    t_end = system.default_t_end(load)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AccuracyWarning)
        pk = system.peak_response(load, "exact", dt=dt, t_end=t_end)
    pk_fe = fe.peaks(load, dt, t_end)
    pk_coarse = FEModel(case[0], N_EL // 2, system.equipment, xp).peaks(load, dt, t_end)
    tr = truncation(core, system, fe, xp)
    gamma = np.array([s[1] for s in case[1]])
    w_r = np.array([e.frequency for e in system.equipment])
    impulse = 1000.0 * 0.004 / 2.0
    bound = (
        pk * tr["softening"] / (4.0 * np.sqrt(gamma))
        + w_r * tr["feed"] * impulse
        + pk * (w_r * dt) ** 2 / 8.0
        + np.abs(pk_fe - pk_coarse) / 15.0
    )
    print("peaks", pk, pk_fe, "rel", pk / pk_fe - 1.0, "bound", bound / pk_fe)
    assert np.all(np.abs(pk - pk_fe) <= 1.5 * bound), (pk - pk_fe, bound)
    assert np.all(np.abs(pk / pk_fe - 1.0) < 1e-3)  # and the agreement is close in absolute terms


# ------------------------------------------------------------------ perturbation, estimates
def _slope(x: Any, y: Any) -> float:
    return float(np.polyfit(np.log(x), np.log(y), 1)[0])


def _level_shift(b: Any, mode: int, x: float, n: int) -> float:
    """a/gamma of test_perturbation.py on any beam: the other modes' static pull on the tuned
    pair, sum_{i != l} (phi_i(x)/phi_l(x))^2 Omega_l^2 / (Omega_l^2 - Omega_i^2)."""
    W, phi = b.frequencies(n), b.mode_shapes(n, x)
    return sum(
        (phi[i] / phi[mode - 1]) ** 2 * W[mode - 1] ** 2 / (W[mode - 1] ** 2 - W[i] ** 2)
        for i in range(n)
        if i != mode - 1
    )


@pytest.mark.parametrize("supports", ["clamped-clamped", "clamped-free"])
def test_tuned_frequency_error_is_first_order(impl: ModuleType, supports: str) -> None:
    """As on the simply supported beam (test_perturbation.py): the perturbation frequencies of
    an exactly tuned item miss the exact ones by O(gamma), slope 1 over gamma = 1e-4 .. 1e-2,
    with the tuned pair's leading coefficient (1 + a/gamma)/4 within its O(gamma^{1/2}) next
    term (5% at gamma = 1e-4). The coefficient depends on the supports through a/gamma: an
    item near a cantilever's root, where mode 1 is small beside the others, has a large one."""
    b = impl.Beam(EI, RHOA, L, supports)
    n = 10
    gammas = np.logspace(-4, -2, 5)
    for mode, x in ((1, 40.0), (2, 100.0)):
        err, pair = [], []
        for g in gammas:
            s = impl.System(b, [impl.Equipment.tuned(b, mode, g, x)], n)
            ex, pt = s.modes("exact"), s.modes("perturbation")
            assert [(p.item, p.mode) for p in pt.tuned_pairs] == [(0, mode)]
            fe = np.abs(pt.frequencies / ex.frequencies - 1.0)
            err.append(fe.max())
            near = np.argsort(np.abs(ex.frequencies - b.frequencies(mode)[mode - 1]))[:2]
            pair.append(fe[near].max())
        assert 0.9 < _slope(gammas, err) < 1.1, (mode, x, err)
        a = _level_shift(b, mode, x, n)
        # the next term is O(gamma^{1/2}) of the terms of (1 + a/gamma)/4, not of their sum
        # (which nearly cancels for mode 2 of the clamped beam at x = 100: a/gamma = -0.8)
        assert abs(pair[0] / gammas[0] - (1.0 + a) / 4.0) < 0.05 * (1.0 + abs(a)) / 4.0, (mode, x)


@pytest.mark.parametrize("supports", ["clamped-clamped", "clamped-free"])
def test_closed_form_tuned_order_sqrt_gamma(core: ModuleType, supports: str) -> None:
    """The closed form of a tuned pair against the exact history over one envelope period:
    error ~ gamma^{1/2} (ratio sqrt(10) between gamma = 1e-3 and 1e-4)."""
    b = core.Beam(EI, RHOA, L, supports)
    xp = 90.0
    errs = []
    for g in (1e-3, 1e-4):
        s = core.System(b, [core.Equipment.tuned(b, 1, g, 40.0, 0.0, 0.001)], 10)
        lam = math.sqrt(g) * b.frequencies(1)[0] / 2
        t = np.linspace(0.0, math.pi / lam, 8001)
        load = core.ImpactLoad.rectangular(1000.0, 0.002, xp)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", AccuracyWarning)
            ue = s.response(load, t, "exact").equipment_displacement
            uc = s.response(load, t, "closed_form").equipment_displacement
        errs.append(np.abs(ue - uc).max() / np.abs(ue).max())
    assert errs[1] < 0.02
    assert 2.2 < errs[0] / errs[1] < 4.5, errs  # predicted sqrt(10) = 3.16


@pytest.mark.parametrize("supports", ["clamped-clamped", "clamped-free", "clamped-pinned"])
@pytest.mark.parametrize("alpha", [-0.03, -0.015, 0.0, 0.015, 0.03])
def test_tuned_estimate_within_5_percent(core: ModuleType, supports: str, alpha: float) -> None:
    """The §4 estimate of an item tuned to mode 1 at gamma = 0.001 against the exact peak, the
    test of the simply supported beam (test_response.py: item at L/4, a 0.05 s pulse at 3L/4,
    xi = 0.001) on the other supports: near tuning (|alpha| <= gamma^{1/2} = 0.032) the
    first-order model is good to ~gamma^{1/2} = 3%, plus the pulse's own length: 5%."""
    b = core.Beam(EI, RHOA, L, supports)
    s = core.System(b, [core.Equipment.tuned(b, 1, 0.001, L / 4, alpha, 0.001)], 10)
    load = core.ImpactLoad.rectangular(1.0, 0.05, 3 * L / 4)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AccuracyWarning)
        est = s.peak_estimate(load)[0]
        exact = s.peak_response(load, "exact", dt=1e-4)[0]
    assert est.formula == "tuned" and est.mode == 1
    assert abs(est.estimate / exact - 1.0) < 0.05


@pytest.mark.parametrize("supports", ["pinned-pinned", "clamped-clamped", "clamped-free"])
def test_detuned_estimate_against_exact(core: ModuleType, supports: str) -> None:
    """Detuned items (SRSS, Eq. 4.1.1) on every support: the estimate within a factor 1.5 of
    the exact peak either way. SRSS drops the terms' phases, so it is no accuracy claim but
    the spread the estimate has: the same items on the simply supported beam give 0.75 and
    0.68 of the exact peak, on the clamped beam 0.75 and 0.73, on the cantilever 0.75, 0.92."""
    b = core.Beam(EI, RHOA, L, supports)
    W = b.frequencies(3)
    items = [
        core.Equipment.from_frequency(mass=0.002, omega=0.6 * W[0], damping_ratio=0.02, x=40.0),
        core.Equipment.from_frequency(mass=0.001, omega=1.5 * W[1], damping_ratio=0.02, x=75.0),
    ]
    s = core.System(b, items, 10)
    load = core.ImpactLoad.half_sine(1000.0, 0.004, 100.0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AccuracyWarning)
        est = s.peak_estimate(load)
        exact = s.peak_response(load, "exact", dt=2e-5)
    assert [e.formula for e in est] == ["srss", "srss"]
    ratio = np.array([e.estimate for e in est]) / exact
    assert np.all((1 / 1.5 < ratio) & (ratio < 1.5)), ratio


# ------------------------------------------------------------------ the agreement tables
def agreement_tables() -> str:
    """The frequencies and peaks of CASES beside the FE model's, as Markdown tables (the
    numbers of the tests above): python tests/python/test_fe_structures.py"""
    import beamequip as core

    lines = []
    for case in CASES:
        system, fe, beam = _setup(core, case)
        name = f"{case[0]}, {len(case[1])} item(s), n = {case[3]} modes, FE {N_EL} elements"
        w_be = system.modes().frequencies
        w_fe = fe.frequencies(system.n_dof)
        tr = truncation(core, system, fe, case[2])
        lines += [
            f"\n{name}\n",
            "| mode | beamequip [rad/s] | FE [rad/s] | difference | derived truncation |",
            "|---:|---:|---:|---:|---:|",
        ]
        for j in range(system.n_dof):
            lines.append(
                f"| {j + 1} | {w_be[j]:.6f} | {w_fe[j]:.6f} | {w_be[j] / w_fe[j] - 1:+.2e} | "
                f"{tr['high_by'][j] / w_fe[j]:+.2e} |"
            )
        load = core.ImpactLoad.triangular(1000.0, 0.004, case[2])
        t_end = system.default_t_end(load)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", AccuracyWarning)
            pk = system.peak_response(load, "exact", dt=5e-5, t_end=t_end)
        pk_fe = fe.peaks(load, 5e-5, t_end)
        lines += ["", "| item | beamequip peak | FE peak | difference |", "|---:|---:|---:|---:|"]
        for r in range(system.n_equipment):
            lines.append(
                f"| {r + 1} | {pk[r]:.6e} | {pk_fe[r]:.6e} | {pk[r] / pk_fe[r] - 1:+.2e} |"
            )
    return "\n".join(lines)


if __name__ == "__main__":
    print(agreement_tables())
