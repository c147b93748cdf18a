"""examples/opensees_floor.py: beamequip on modes from OpenSees against OpenSees's own time
history (issue 11). CI installs openseespy (and Debian's libblas3 liblapack3 it needs) and sets
BEAMEQUIP_REQUIRE_OPENSEES=1, so that a missing install fails instead of skipping.

The differences this test allows are derived, not fitted:

* beamequip keeps N_MODES of the model's N_INERTIAL modes; the rest act quasi-statically with
  the flexibility F_rs = sum_{i > n} phi_i(x_r) phi_i(x_s) / Omega_i^2 (the complete modal sum
  of the lumped-mass model is its static flexibility), which moves combined mode j's
  eigenvalue by -sum_rs k_r k_s F_rs d_jr d_js (d the springs' stretch in mode j), and a peak
  by the softening k_r F_rr / (4 gamma^{1/2}) and the load's direct feed omega_r |F_rp| I_0;
* OpenSees integrates with Newmark's average acceleration: a period error (omega dt)^2/12, a
  phase of omega t_end (omega dt)^2 / 12 at the end of the window;
* both histories are sampled every dt: (omega dt)^2 / 8 of a peak each.
"""

from __future__ import annotations

import importlib.util
import os
import sys
from pathlib import Path
from types import ModuleType

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]

if os.environ.get("BEAMEQUIP_REQUIRE_OPENSEES") != "1":
    pytest.importorskip("openseespy.opensees")


@pytest.fixture(scope="module")
def floor() -> ModuleType:
    spec = importlib.util.spec_from_file_location(
        "opensees_floor", ROOT / "examples" / "opensees_floor.py"
    )
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    sys.modules["opensees_floor"] = mod  # dataclasses look the module up while defining
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def result(floor: ModuleType) -> dict:
    return floor.compare()


@pytest.fixture(scope="module")
def tail(floor: ModuleType, result: dict) -> dict:
    """The modes beamequip leaves out, and what they do (see the module docstring)."""
    full = floor.modal_structure(floor.N_INERTIAL)
    n = floor.N_MODES
    W = full.frequencies()
    pts = full.points
    names = ["A", "B", "P"]
    phi = np.array([pts[p][n:] for p in names])  # (3, omitted)
    F = (phi / W[n:] ** 2) @ phi.T
    system = result["system"]
    m = system.n_equipment
    modes = system.modes()
    shapes_at = np.array([system.structure.mode_shapes(n, p) for p in names[:m]])
    d = modes.shapes[:m] - shapes_at @ modes.shapes[m:]
    k = np.array([e.stiffness for e in system.equipment])
    kd = k[:, None] * d
    dlam = -np.einsum("rj,rs,sj->j", kd, F[:m, :m], kd)
    # the retained modes are the full model's first n (Arpack against the dense solver: its
    # convergence tolerance leaves ~1e-10)
    np.testing.assert_allclose(W[:n], system.structure.frequencies(), rtol=1e-8)
    return {"high_by": -dlam / (2 * modes.frequencies), "F": F, "k": k}


def test_the_modes_are_openseess(floor: ModuleType, result: dict) -> None:
    """The bare beam's first mode is each span's simply supported one, the second the propped
    cantilever's (the middle support a node): OpenSees's lumped model within its O(h^2)."""
    W = result["structure"].frequencies()
    wave = np.sqrt(floor.EI / floor.RHOA)
    assert W[0] == pytest.approx((np.pi / floor.SPAN) ** 2 * wave, rel=1e-3, abs=0.0)
    assert W[1] == pytest.approx((3.9266023 / floor.SPAN) ** 2 * wave, rel=1e-3, abs=0.0)
    assert result["structure"].is_node(2, "P") is False


def test_frequencies_against_opensees(result: dict, tail: dict) -> None:
    """The combined system's frequencies: beamequip's minus the derived truncation shift equal
    OpenSees's eigen-solution of the model with the items to 10% of that shift (its first-order
    remainder) plus 1e-9 (the eigen-solvers)."""
    w, wo = result["frequencies"][:6], result["opensees_frequencies"][:6]
    shift = tail["high_by"][:6]
    assert np.all(np.abs(w - shift - wo) <= 0.1 * np.abs(shift) + 1e-9 * wo), (w - wo, shift)
    assert np.all(shift >= 0)  # the retained-mode model is a Ritz model of the FE model


def test_peaks_against_opensees(floor: ModuleType, result: dict, tail: dict) -> None:
    system, load, t_end = result["system"], result["load"], result["t_end"]
    dt = floor.Case().dt
    pk, po = result["exact"], result["opensees"]
    w = np.array([e.frequency for e in system.equipment])
    gamma = np.array([0.01, 0.005])  # the items' mass ratios (floor.items)
    F, k = tail["F"], tail["k"]
    impulse = float(np.trapezoid(load.values, load.times))
    bound = (
        po
        * (
            2 * (w * dt) ** 2 / 8  # sampling, both grids
            + w * t_end * (w * dt) ** 2 / 12  # Newmark's phase at the end of the window
            + k * np.diag(F)[:2] / (4 * np.sqrt(gamma))  # truncation: softening
        )
        + w * np.abs(F[:2, 2]) * impulse
    )  # truncation: the load's direct feed
    assert np.all(np.abs(pk - po) <= bound), (pk - po, bound)
    assert np.all(np.abs(pk / po - 1) < 1e-3)


def test_estimates_near_opensees(result: dict) -> None:
    """The §4 estimate within its first-order accuracy of the real answer: item A tuned
    (γ = 0.01, the model is good to ~γ^{1/2} = 10%), item B detuned by α = 0.05."""
    est = result["estimates"]["spectrum"]
    assert np.all(np.abs(est / result["opensees"] - 1) < 0.15)


def test_the_tables_print(floor: ModuleType, result: dict) -> None:
    text = floor.tables(result)
    assert "| A |" in text and "| B |" in text and "OpenSees" in text


def test_the_csv_round_trip(floor: ModuleType, tmp_path: Path) -> None:
    """The modal data written as CSV reads back as the ModalStructure it was written from
    (exactly: repr keeps every digit)."""
    from beamequip.modal_data import read_modal_data, write_modal_csv

    st = floor.modal_structure()
    path = tmp_path / "modes.csv"
    write_modal_csv(path, st)
    w, points, zeta = read_modal_data(path)
    np.testing.assert_array_equal(w, st.frequencies())
    for name, shape in st.points.items():
        np.testing.assert_array_equal(points[name], shape)
    assert zeta is None
    assert floor.main(["--write-csv", str(tmp_path / "again.csv")]) == 0
