"""The primary structures (issue 11): the beam on its four supports and the structure given by
its modes, in both implementations. The oracles are independent of the code under test: the
characteristic equations solved by mpmath at 30 digits, the textbook cosh/cos form of the
shapes evaluated by mpmath, Gauss–Legendre quadrature, finite differences at the ends."""

from __future__ import annotations

import math
import warnings
from types import ModuleType
from typing import Any

import mpmath as mp
import numpy as np
import pytest

from beamequip import AccuracyWarning, InvalidArgumentError

SUPPORTS = ("pinned-pinned", "clamped-clamped", "clamped-pinned", "clamped-free")
CLAMPED = SUPPORTS[1:]
EI, RHOA, L = 1.728e10, 0.3729, 120.0  # the paper's beam (lb, in, s)

# The published roots (8 significant digits, e.g. Blevins' tables): beta_i L.
TABULATED = {
    "clamped-clamped": (4.7300408, 7.8532046, 10.9956078, 14.1371655, 17.2787597),
    "clamped-pinned": (3.9266023, 7.0685827, 10.2101761, 13.3517688, 16.4933614),
    "clamped-free": (1.8751041, 4.6940911, 7.8547574, 10.9955407, 14.1371684),
}


def _mp_equation(supports: str) -> Any:
    return {
        "clamped-clamped": lambda z: mp.cos(z) * mp.cosh(z) - 1,
        "clamped-pinned": lambda z: mp.tan(z) - mp.tanh(z),
        "clamped-free": lambda z: mp.cos(z) * mp.cosh(z) + 1,
    }[supports]


def _mp_root(supports: str, i: int) -> Any:
    """beta_i L to 30 digits: mpmath's secant iteration on the textbook equation from the
    asymptotic root, at 150 digits so that cosh z (1e165 at mode 120) leaves 30 of them."""
    offset = {"clamped-clamped": 0.5, "clamped-pinned": 0.25, "clamped-free": -0.5}[supports]
    with mp.workdps(150):
        z = mp.findroot(
            _mp_equation(supports), (i + offset) * mp.pi, tol=mp.mpf(10) ** -60, verify=False
        )
    return z


def _mp_shape_at(supports: str, i: int, x: float, length: float) -> float:
    """The textbook shape (rhoA L)^{1/2} phi_i at the double x on a span of the double L, at
    200 digits (x/L formed there, so that L - x keeps its digits next to x = L); on a
    pinned-pinned beam sqrt(2) sin(i pi x / L)."""
    with mp.workdps(200):
        if supports == "pinned-pinned":  # sqrt(2) sin(i pi x / L)
            return float(mp.sqrt(2) * mp.sin(i * mp.pi * mp.mpf(x) / mp.mpf(length)))
        z = _mp_root(supports, i)
        if supports == "clamped-free":
            sigma = (mp.sinh(z) - mp.sin(z)) / (mp.cosh(z) + mp.cos(z))
        else:
            sigma = (mp.cosh(z) - mp.cos(z)) / (mp.sinh(z) - mp.sin(z))
        bx = z * mp.mpf(x) / mp.mpf(length)
        return float(mp.cosh(bx) - mp.cos(bx) - sigma * (mp.sinh(bx) - mp.sin(bx)))


def _mp_shape(supports: str, i: int, xi: float) -> float:
    """The textbook shape (rhoA L)^{1/2} phi_i at x/L = xi: cosh - cos - sigma (sinh - sin),
    at 200 digits (where the cancellation of cosh and sinh, 1e165 at mode 120, costs nothing)."""
    return _mp_shape_at(supports, i, xi, 1.0)


def _roots(impl: ModuleType, supports: str, n: int) -> np.ndarray:
    """beta_i L from the frequencies of a unit beam (Omega_i = (beta_i L)^2)."""
    return np.sqrt(impl.Beam(1.0, 1.0, 1.0, supports).frequencies(n))


# ------------------------------------------------------------------ frequencies
@pytest.mark.parametrize("supports", CLAMPED)
def test_roots_match_the_tables(impl: ModuleType, supports: str) -> None:
    # the tables round to 8 digits: half a unit of the last digit
    np.testing.assert_allclose(_roots(impl, supports, 5), TABULATED[supports], rtol=0, atol=5e-7)


@pytest.mark.parametrize("supports", CLAMPED)
def test_roots_to_machine_precision(impl: ModuleType, supports: str) -> None:
    """Modes 1..40 against the 30-digit roots. Newton's method on the bounded form of the
    equation ends within a few ulp of the root (|f'| ~ 1 there); the frequencies' square root
    adds half an ulp: 1e-12 relative (1e-10 absolute at mode 40, beta L ~ 127) is far above
    both and far below any error of the method."""
    got = _roots(impl, supports, 40)
    want = np.array([float(_mp_root(supports, i)) for i in range(1, 41)])
    np.testing.assert_allclose(got, want, rtol=1e-12, atol=0)
    assert np.max(np.abs(got - want)) < 1e-10


def test_pinned_pinned_is_the_papers_beam(impl: ModuleType) -> None:
    """The default support case gives the simply supported beam of the paper, bit for bit."""
    b = impl.Beam(EI, RHOA, L)
    assert b.supports == "pinned-pinned"
    i = np.arange(1, 11)
    np.testing.assert_array_equal(b.frequencies(10), (i * math.pi / L) ** 2 * math.sqrt(EI / RHOA))
    x = 37.0
    np.testing.assert_allclose(
        b.mode_shapes(10, x), math.sqrt(2 / (RHOA * L)) * np.sin(i * math.pi * x / L), rtol=1e-15
    )


def test_frequencies_scale_with_the_beam(impl: ModuleType) -> None:
    """Omega_i = (beta_i L)^2 / L^2 sqrt(EI/rhoA): a cantilever of the paper's section."""
    b = impl.Beam(EI, RHOA, L, "clamped-free")
    want = (float(_mp_root("clamped-free", 1)) / L) ** 2 * math.sqrt(EI / RHOA)
    assert b.frequencies(1)[0] == pytest.approx(want, rel=1e-13, abs=0.0)


def test_core_and_twin_agree(core: ModuleType, reference: ModuleType) -> None:
    x = np.linspace(0.0, L, 41)
    for s in SUPPORTS:
        bc, br = core.Beam(EI, RHOA, L, s), reference.Beam(EI, RHOA, L, s)
        np.testing.assert_allclose(bc.frequencies(30), br.frequencies(30), rtol=1e-14)
        for i in (1, 2, 7, 30):
            np.testing.assert_allclose(
                bc.mode_shape(i, x), br.mode_shape(i, x), rtol=0, atol=1e-12 * br.mode_amplitude(i)
            )
            np.testing.assert_allclose(bc.nodes(i), br.nodes(i), rtol=0, atol=1e-12 * L)


# ------------------------------------------------------------------ shapes
def _gauss(panels: int, order: int = 8) -> tuple[np.ndarray, np.ndarray]:
    """Composite Gauss–Legendre nodes and weights on [0, L]."""
    t, w = np.polynomial.legendre.leggauss(order)
    edges = np.linspace(0.0, L, panels + 1)
    h = np.diff(edges)
    x = (edges[:-1, None] + 0.5 * h[:, None] * (t[None, :] + 1.0)).ravel()
    wx = (0.5 * h[:, None] * w[None, :]).ravel()
    return x, wx


@pytest.mark.parametrize("supports", SUPPORTS)
def test_orthonormal_up_to_mode_40(impl: ModuleType, supports: str) -> None:
    """int rhoA phi_i phi_j dx = delta_ij by quadrature. 400 panels of 8 Gauss points
    integrate products of modes up to 40 (80 half-waves) to ~1e-15; the shapes themselves are
    good to ~1e-14 of their amplitude (the argument beta x ~ 127 carries 1e-14 of rounding),
    so 1e-10 is a strict test of the normalization and the forms."""
    b = impl.Beam(EI, RHOA, L, supports)
    x, w = _gauss(400)
    phi = np.array([b.mode_shape(i, x) for i in range(1, 41)])  # (40, nx)
    gram = RHOA * (phi * w[None, :]) @ phi.T
    np.testing.assert_allclose(gram, np.eye(40), rtol=0, atol=1e-10)


@pytest.mark.parametrize("supports", CLAMPED)
@pytest.mark.parametrize("i", [1, 3, 12, 40, 120])
def test_high_modes_stay_accurate(impl: ModuleType, supports: str, i: int) -> None:
    """The decaying-exponential form against the textbook form at 40 digits: the textbook form
    in doubles loses everything by mode ~12 (cosh beta L ~ 1e16); ours keeps 1e-12 of the
    amplitude up to mode 120 (beta L ~ 380, so the argument's own rounding is ~1e-13)."""
    b = impl.Beam(1.0, RHOA, L, supports)
    scale = 1.0 / math.sqrt(RHOA * L)
    for xi in (0.0, 0.013, 0.25, 0.5, 0.77, 0.999, 1.0):
        got = b.mode_shape(i, xi * L) / scale
        assert got == pytest.approx(_mp_shape(supports, i, xi), abs=1e-12 * math.sqrt(2))


def _worst_error_next_to(impl: ModuleType, supports: str, seed: int, ends: str) -> float:
    """The largest relative error of modes 1, 2, 5 and 20 of the floor beam (SI) against
    mpmath, at 12 distances log-uniform in 1e-8 to 1e-2 L (seeded) from the start x = 0 and/or
    the end x = L (``ends`` holds "start", "end" or both); mode_shape is checked against
    mode_shapes at each point too."""
    rng = np.random.default_rng(seed)
    b = impl.Beam(1.698e7, 159.0, 6.0, supports)
    length = b.L
    scale = 1.0 / math.sqrt(b.rhoA * length)
    distances = length * 10.0 ** rng.uniform(-8.0, -2.0, 12)
    points = (list(distances) if "start" in ends else []) + (
        [length - d for d in distances] if "end" in ends else []
    )
    worst = 0.0
    for x in points:
        got = b.mode_shapes(20, float(x)) / scale
        for i in (1, 2, 5, 20):
            want = _mp_shape_at(supports, i, float(x), length)
            worst = max(worst, abs(got[i - 1] / want - 1.0))
            # the one-mode entry point too
            assert b.mode_shape(i, float(x)) / scale == pytest.approx(
                got[i - 1], rel=1e-15, abs=0.0
            )
    return worst


@pytest.mark.parametrize("supports", CLAMPED)
def test_shapes_keep_their_digits_next_to_a_clamped_end(impl: ModuleType, supports: str) -> None:
    """Within 1e-8 to 1e-2 L of a clamped end (both ends of a clamped-clamped beam), where phi
    grows as (beta x)^2, every shape to 1e-13 of itself. The exponential form alone holds it only
    to eps/(beta x)^2 (4.3e-6 on mode 1 of a clamped-pinned beam at 1.8e-6 L); the series near
    the end is exact to round-off, and what is left is the rounding of its inputs (x/L, the root
    to a few ulp, sigma): some 20 eps, 4e-15. 1e-13 keeps a margin of 20 over that."""
    ends = "start end" if supports == "clamped-clamped" else "start"
    worst = _worst_error_next_to(impl, supports, 20261225, ends)
    assert worst < 1e-13, worst


@pytest.mark.parametrize("supports", ["pinned-pinned", "clamped-pinned"])
def test_shapes_keep_their_digits_next_to_a_pinned_end(impl: ModuleType, supports: str) -> None:
    """Within 1e-8 to 1e-2 L of the pinned end x = L (and of x = 0 on a pinned-pinned beam),
    where phi vanishes linearly, every shape to 1e-13 of itself. The direct forms hold it only to
    eps L / (L - x) there (sin(i pi x / L) at x next to L, and the clamped-pinned exponential form,
    a difference of terms of order 1): 2.7e-9 and 1.1e-8 on these points in both implementations
    before (pinned-pinned, clamped-pinned; 28bcab3's package).
    sin(i pi (L - x) / L), with L - x exact, and A sin t + B sinh t about the pin leave the
    rounding of their inputs (the root to a few ulp, x/L, pi): some 20 eps, 4e-15. 1e-13 keeps
    a margin of 20."""
    ends = "start end" if supports == "pinned-pinned" else "end"
    worst = _worst_error_next_to(impl, supports, 20261226, ends)
    assert worst < 1e-13, worst


def _derivatives(b: Any, i: int, x0: float, side: int) -> tuple[float, float, float, float]:
    """phi, phi', phi'', phi''' at an end by one-sided differences (7 points, h = L/(400 i)),
    each divided by beta^k times the amplitude so that O(1) means 'not zero'."""
    beta = math.sqrt(b.frequencies(i)[-1] / math.sqrt(b.EI / b.rhoA))
    h = L / (400 * i)
    xs = x0 + side * h * np.arange(7)
    f = np.array([b.mode_shape(i, float(v)) for v in xs]) / b.mode_amplitude(i)
    # one-sided stencils on the offsets 0..6: the weights w_d with sum_k w_d[k] k^j / j! =
    # delta_jd (exact for polynomials of degree 6)
    k = np.arange(7.0)
    V = np.array([k**j / math.factorial(j) for j in range(7)])
    d1, d2, d3 = (np.linalg.solve(V, np.eye(7)[d]) @ f / h**d for d in (1, 2, 3))
    return f[0], side * d1 / beta, d2 / beta**2, side * d3 / beta**3


@pytest.mark.parametrize("supports", SUPPORTS)
@pytest.mark.parametrize("i", [1, 2, 5])
def test_end_conditions(impl: ModuleType, supports: str, i: int) -> None:
    """Clamped: phi = phi' = 0; pinned: phi = phi'' = 0; free: phi'' = phi''' = 0, each well
    below the O(1) scale of the derivatives (the stencils' truncation, (beta h)^4 ~ 1e-9, and
    round-off, 1e-16/(beta h)^3 ~ 1e-9, set the 1e-6 level)."""
    b = impl.Beam(EI, RHOA, L, supports)
    first, second = supports.split("-")
    for end, x0, side in ((first, 0.0, 1), (second, L, -1)):
        f, d1, d2, d3 = _derivatives(b, i, x0, side)
        tol = 1e-6
        if end == "clamped":
            assert abs(f) < 1e-13 and abs(d1) < tol, (end, f, d1)
        elif end == "pinned":
            assert abs(f) < 1e-13 and abs(d2) < tol, (end, f, d2)
        else:
            assert abs(d2) < tol and abs(d3) < 1e-5, (end, d2, d3)
            assert abs(f) > 1.0  # the free end moves: phi(L) = +-2/sqrt(rhoA L) = +-sqrt(2) amp
        # the other derivatives are O(1): the test can tell zero from non-zero
        assert max(abs(d1), abs(d2), abs(d3)) > 0.1


@pytest.mark.parametrize("supports", SUPPORTS)
def test_nodes(impl: ModuleType, supports: str) -> None:
    b = impl.Beam(EI, RHOA, L, supports)
    for i in (1, 2, 3, 8):
        nodes = b.nodes(i)
        supported_ends = 1 if supports.endswith("free") else 2
        assert len(nodes) == i - 1 + supported_ends
        assert nodes == sorted(nodes) and nodes[0] == 0.0
        for x in nodes:
            assert abs(b.mode_shape(i, x)) < 1e-13 * b.mode_amplitude(i)
            assert b.is_node(i, x)
        # between nodes the mode is far from zero
        mids = [0.5 * (a + c) for a, c in zip(nodes[:-1], nodes[1:], strict=True)]
        assert all(not b.is_node(i, x) for x in mids)
    if supports == "pinned-pinned":
        assert b.nodes(4) == [0.0, 30.0, 60.0, 90.0, 120.0]
    if supports == "clamped-clamped":
        assert b.nodes(2)[1] == pytest.approx(L / 2, abs=1e-12 * L)  # the antisymmetric mode


# ------------------------------------------------------------------ items on a beam
@pytest.mark.parametrize("supports", SUPPORTS)
def test_tuned_item_has_the_mass_ratio(impl: ModuleType, supports: str) -> None:
    """gamma = m phi_l(x)^2, the paper's 2 m/(rhoA L) sin^2 on the simply supported beam."""
    b = impl.Beam(EI, RHOA, L, supports)
    for mode, x in ((1, 30.0), (2, 100.0), (3, 55.0)):
        e = impl.Equipment.tuned(b, mode, 0.02, x, 0.1)
        assert e.mass * b.mode_shape(mode, x) ** 2 == pytest.approx(0.02, rel=1e-14, abs=0.0)
        Om = b.frequencies(mode)[-1]
        assert e.frequency == pytest.approx(Om * 2.1 / 1.9, rel=1e-14, abs=0.0)
        if supports == "pinned-pinned":
            s = math.sin(mode * math.pi * x / L)
            assert e.mass == pytest.approx(0.02 * RHOA * L / (2 * s * s), rel=1e-14, abs=0.0)


def test_tuned_at_a_node_is_refused(impl: ModuleType) -> None:
    b = impl.Beam(EI, RHOA, L, "clamped-clamped")
    node = b.nodes(2)[1]
    with pytest.raises(InvalidArgumentError) as info:
        impl.Equipment.tuned(b, 2, 0.01, node)
    assert info.value.parameter == "x" and "nodes of mode 2" in str(info.value)


def test_a_name_on_a_beam_is_refused(impl: ModuleType) -> None:
    b = impl.Beam(EI, RHOA, L)
    with pytest.raises(InvalidArgumentError) as info:
        impl.System(b, [impl.Equipment(1.0, 1.0, 0.0, "A")], 3)
    assert info.value.parameter == "equipment[0].x" and info.value.item == 0
    assert "named point needs a ModalStructure" in str(info.value)


def test_bad_supports(impl: ModuleType) -> None:
    with pytest.raises(InvalidArgumentError) as info:
        impl.Beam(EI, RHOA, L, "fixed-fixed")
    assert info.value.parameter == "supports" and info.value.shown == "'fixed-fixed'"


# ------------------------------------------------------------------ the structure given by its modes
def _modal_from_beam(impl: ModuleType, beam: Any, n: int, points: dict[str, float]) -> Any:
    """A ModalStructure carrying the beam's own first n modes at the given points."""
    return impl.ModalStructure(
        beam.frequencies(n), {name: beam.mode_shapes(n, x) for name, x in points.items()}
    )


def test_modal_structure_basics(impl: ModuleType) -> None:
    s = impl.ModalStructure([10.0, 20.0, 20.0, 35.0], {"A": [1, 2, 3, 4], "B": [0.5, 0, -1, 2]})
    assert s.mode_count == 4
    np.testing.assert_array_equal(s.frequencies(), [10.0, 20.0, 20.0, 35.0])
    np.testing.assert_array_equal(s.frequencies(2), [10.0, 20.0])
    assert list(s.points) == ["A", "B"] and s.damping_ratios is None
    assert s.mode_shape(3, "B") == -1.0
    np.testing.assert_array_equal(s.mode_shapes(2, "A"), [1.0, 2.0])
    assert s.is_node(2, "B") and not s.is_node(2, "A")
    assert [s.nearest_mode(w) for w in (12.0, 22.0, 28.0, 99.0)] == [1, 3, 4, 4]
    sys = impl.System(s, [impl.Equipment(1.0, 1.0, 0.0, "A")])
    assert sys.n_modes == 4  # every mode by default
    np.testing.assert_array_equal(sys.damping_ratios, np.zeros(4))


def test_modal_damping_ratios(impl: ModuleType) -> None:
    s = impl.ModalStructure([10.0, 30.0], {"A": [1.0, 1.0]}, damping_ratios=[0.02, 0.05])
    sys = impl.System(s, [])
    np.testing.assert_allclose(np.diag(sys.C), [2 * 0.02 * 10.0, 2 * 0.05 * 30.0], rtol=1e-15)
    np.testing.assert_array_equal(sys.damping_ratios, [0.02, 0.05])
    with pytest.raises(InvalidArgumentError) as info:
        impl.System(s, [], None, 0.01)
    assert info.value.parameter == "beam_damping_ratio"
    # a structure without damping of its own takes the uniform ratio
    u = impl.System(impl.ModalStructure([10.0, 30.0], {"A": [1.0, 1.0]}), [], None, 0.03)
    np.testing.assert_array_equal(u.damping_ratios, [0.03, 0.03])


MODAL_ERRORS = [
    ("empty", lambda I: I.ModalStructure([], {"A": []}), "frequencies"),
    ("non-positive", lambda I: I.ModalStructure([0.0, 1.0], {"A": [1, 1]}), "frequencies[0]"),
    ("not finite", lambda I: I.ModalStructure([1.0, math.inf], {"A": [1, 1]}), "frequencies[1]"),
    ("descending", lambda I: I.ModalStructure([2.0, 1.0], {"A": [1, 1]}), "frequencies[1]"),
    ("short shapes", lambda I: I.ModalStructure([1.0, 2.0], {"A": [1.0]}), "points['A']"),
    ("nan shape", lambda I: I.ModalStructure([1.0, 2.0], {"A": [1.0, math.nan]}), "points['A'][1]"),
    ("no points", lambda I: I.ModalStructure([1.0], {}), "points"),
    (
        "damping length",
        lambda I: I.ModalStructure([1.0, 2.0], {"A": [1, 1]}, damping_ratios=[0.1]),
        "damping_ratios",
    ),
    (
        "negative damping",
        lambda I: I.ModalStructure([1.0, 2.0], {"A": [1, 1]}, damping_ratios=[0.1, -1]),
        "damping_ratios[1]",
    ),
    (
        "unknown item point",
        lambda I: I.System(
            I.ModalStructure([1.0], {"A": [1.0]}), [I.Equipment(1.0, 1.0, 0.0, "B")]
        ),
        "equipment[0].x",
    ),
    (
        "coordinate on a modal structure",
        lambda I: I.System(
            I.ModalStructure([1.0], {"A": [1.0]}), [I.Equipment(1.0, 1.0, 0.0, 0.5)]
        ),
        "equipment[0].x",
    ),
    (
        "too many modes",
        lambda I: I.System(I.ModalStructure([1.0], {"A": [1.0]}), [], 2),
        "n_modes",
    ),
    (
        "tuned beyond the modes",
        lambda I: I.Equipment.tuned(I.ModalStructure([1.0], {"A": [1.0]}), 2, 0.01, "A"),
        "mode",
    ),
    (
        "tuned at a node",
        lambda I: I.Equipment.tuned(I.ModalStructure([1.0, 2.0], {"A": [1.0, 0.0]}), 2, 0.01, "A"),
        "x",
    ),
    (
        "unknown load point",
        lambda I: I.System(I.ModalStructure([1.0], {"A": [1.0]}), []).load_vector("P"),
        "x_p",
    ),
    ("empty name", lambda I: I.Equipment(1.0, 1.0, 0.0, ""), "x"),
]


@pytest.mark.parametrize("case", MODAL_ERRORS, ids=[c[0] for c in MODAL_ERRORS])
def test_modal_structure_errors(core: ModuleType, reference: ModuleType, case: Any) -> None:
    """Each bad input an InvalidArgumentError naming the parameter, the same in both."""
    _, make, parameter = case
    got = []
    for impl in (core, reference):
        with pytest.raises(InvalidArgumentError) as info:
            make(impl)
        assert info.value.parameter == parameter, str(info.value)
        got.append(str(info.value))
    assert got[0] == got[1]


def test_unknown_point_lists_the_points(impl: ModuleType) -> None:
    s = impl.ModalStructure([1.0], {f"N{k}": [1.0] for k in range(12)})
    with pytest.raises(InvalidArgumentError) as info:
        s.mode_shape(1, "Q")
    msg = str(info.value)
    assert "'N0', 'N1'" in msg and "(12 in all)" in msg and "'Q'" in msg


# ------------------------------------------------------------------ a beam's own modes as data
CASES = [
    # (supports, items (mode, gamma, x, alpha, xi), load x, n modes, beam damping)
    ("pinned-pinned", [(1, 0.01, 30.0, 0.0, 0.02)], 90.0, 8, 0.0),
    ("clamped-clamped", [(1, 0.02, 45.0, 0.05, 0.01), (2, 0.005, 80.0, 0.5, 0.03)], 20.0, 8, 0.01),
    ("clamped-free", [(1, 0.01, 120.0, 0.0, 0.02), (2, 0.003, 70.0, -0.02, 0.01)], 100.0, 8, 0.0),
    ("clamped-pinned", [(3, 0.01, 60.0, 0.02, 0.02)], 15.0, 8, 0.02),
]


def _pair(impl: ModuleType, case: Any) -> tuple[Any, Any, Any, Any]:
    """The same system on the Beam and on a ModalStructure of its own modes."""
    supports, specs, xp, n, zb = case
    beam = impl.Beam(EI, RHOA, L, supports)
    items = [impl.Equipment.tuned(beam, *s) for s in specs]
    pts = {f"I{r}": s[2] for r, s in enumerate(specs)} | {"P": xp}
    modal = _modal_from_beam(impl, beam, n, pts)
    named = [impl.Equipment(e.mass, e.stiffness, e.damping, f"I{r}") for r, e in enumerate(items)]
    s_beam = impl.System(beam, items, n, zb)
    s_modal = impl.System(impl.ModalStructure(modal.frequencies(), modal.points, [zb] * n), named)
    load_beam = impl.ImpactLoad.rectangular(1000.0, 0.005, xp)
    load_modal = impl.ImpactLoad.rectangular(1000.0, 0.005, "P")
    return s_beam, s_modal, load_beam, load_modal


def _close(a: Any, b: Any) -> None:
    """1e-12 of the largest entry: the two systems hold the same numbers (shapes copied from
    the beam), so only the order of floating-point operations may differ."""
    a, b = np.asarray(a), np.asarray(b)
    scale = max(float(np.max(np.abs(a))), 1e-300)
    np.testing.assert_allclose(a, b, rtol=0, atol=1e-12 * scale)


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_modal_structure_reproduces_the_beam(impl: ModuleType, case: Any) -> None:
    """Every method, on a ModalStructure built from a Beam's own modes, gives the Beam's
    results to 1e-12."""
    sb, sm, lb, lm = _pair(impl, case)
    for name in ("M", "C", "K"):
        _close(getattr(sb, name), getattr(sm, name))
    _close(sb.load_vector(case[2]), sm.load_vector("P"))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AccuracyWarning)
        for method in ("exact", "perturbation"):
            mb, mm = sb.modes(method), sm.modes(method)
            _close(mb.frequencies, mm.frequencies)
            _close(mb.shapes, mm.shapes)
            assert [(p.item, p.mode) for p in mb.tuned_pairs] == [
                (p.item, p.mode) for p in mm.tuned_pairs
            ]
        assert sb.default_t_end(lb) == pytest.approx(sm.default_t_end(lm), rel=1e-12, abs=0.0)
        t_end = 0.3
        for method in impl.PEAK_METHODS:
            _close(
                sb.peak_response(lb, method, dt=2e-4, t_end=t_end),
                sm.peak_response(lm, method, dt=2e-4, t_end=t_end),
            )
        for method in impl.ESTIMATE_METHODS:
            eb, em = sb.peak_estimate(lb, method=method), sm.peak_estimate(lm, method=method)
            _close([e.estimate for e in eb], [e.estimate for e in em])
        t = np.linspace(0.0, 0.2, 101)
        for method in impl.RESPONSE_METHODS:
            hb, hm = sb.response(lb, t, method), sm.response(lm, t, method)
            _close(hb.displacement, hm.displacement)
            _close(hb.equipment_relative_displacement, hm.equipment_relative_displacement)
            _close(hb.beam_displacement(case[2]), hm.beam_displacement("P"))
        hb, hm = sb.newmark(lb, 2e-4, 0.1), sm.newmark(lm, 2e-4, 0.1)
        _close(hb.displacement, hm.displacement)


def test_the_sweep_over_named_points(core: ModuleType) -> None:
    """A sweep of the item over named points equals the sweep along the beam over the same
    coordinates (the core's threaded sweep; each grid point through peak_response)."""
    beam = core.Beam(EI, RHOA, L, "clamped-clamped")
    xs = {"A": 25.0, "B": 40.0, "C": 60.0}
    modal = _modal_from_beam(core, beam, 8, xs | {"P": 95.0})
    e = core.Equipment.tuned(beam, 1, 0.01, 25.0, 0.0, 0.02)
    base_b = core.System(beam, [e], 8)
    base_m = core.System(modal, [core.Equipment(e.mass, e.stiffness, e.damping, "A")])
    kw: dict[str, Any] = {"mass_ratio": [0.005, 0.02], "methods": ("spectrum", "exact")}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AccuracyWarning)
        rb = core.sweep(
            base_b, core.ImpactLoad.rectangular(1.0, 0.005, 95.0), position=list(xs.values()), **kw
        )
        rm = core.sweep(
            base_m, core.ImpactLoad.rectangular(1.0, 0.005, "P"), position=list(xs), **kw
        )
    for method in ("spectrum", "exact"):
        _close(rb.peaks[method], rm.peaks[method])
    assert list(rm.position) == ["A", "B", "C"]
    assert [r["position"] for r in rm.records()][:3] == ["A", "B", "C"]


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_envelope_records_on_a_modal_structure(impl: ModuleType, case: Any) -> None:
    """The envelope estimate (issue 10), written in Omega_i, zeta_i and the shapes at the item
    and load points, gives the Beam's records on the ModalStructure of its modes: estimate,
    bound and time (its peaks are in test_modal_structure_reproduces_the_beam)."""
    sb, sm, lb, lm = _pair(impl, case)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AccuracyWarning)
        eb = sb.peak_estimate(lb, method="envelope")
        em = sm.peak_estimate(lm, method="envelope")
    for key in ("estimate", "bound", "time"):
        _close([getattr(e, key) for e in eb], [getattr(e, key) for e in em])
