"""Equipment on a two-span continuous floor beam modelled in OpenSees, analysed by beamequip
from the FE model's own modes — and checked against a full OpenSees time history.

The floor beam: two equal spans of 6 m (a W310x39 with its share of the slab: EI = 1.698e7
N·m², ρA = 159 kg/m), pinned at the three supports, 48 elastic beam-column elements per span
with lumped masses. OpenSees's eigen-solution gives its frequencies and vertical mode shapes,
mass-normalized here with the lumped masses (ΦᵀMΦ = I), and ``beamequip.ModalStructure`` takes
them at the three points that matter: two items (A on span 1 tuned to mode 1, B on span 2
tuned to mode 2) and the impact point P. beamequip's exact peak and its estimates stand
beside OpenSees's own answer: the same beam with the items as zeroLength springs and
dashpots to their masses, integrated by Newmark (average acceleration) at the same step.

Run: ``python examples/opensees_floor.py`` (``pip install openseespy``; on Debian it needs
``libblas3 liblapack3``). ``--write-csv FILE`` writes the modal data as the CSV that
``[structure] kind = "modal"`` reads (examples/opensees_floor.toml uses it).
"""

from __future__ import annotations

import argparse
import math
import sys
import warnings
from dataclasses import dataclass
from typing import Any

import numpy as np

import beamequip as be

EI = 1.698e7  # bending stiffness [N·m²]
RHOA = 159.0  # mass per unit length [kg/m]
SPAN = 6.0  # each of the two spans [m]
N_EL = 48  # elements per span (h = 0.125 m)
N_MODES = 16  # modes handed to beamequip (up to ~6 kHz·2π; the items sit near 90 and 140 rad/s)
POINTS = {"A": 2.5, "B": 8.5, "P": 4.5}  # item A, item B, the impact [m]
H = SPAN / N_EL
X_NODES = np.arange(2 * N_EL + 1) * H
ENDS = (0, N_EL, 2 * N_EL)  # the supported nodes (0-based)


def _node(x: float) -> int:
    """The OpenSees tag of the beam node at x (tags from 1)."""
    k = int(round(x / H))
    assert abs(k * H - x) < 1e-9, "the points sit on nodes"
    return k + 1


def _masses() -> np.ndarray:
    """The lumped vertical masses of the beam nodes [kg] (half an element at the ends)."""
    m = np.full(X_NODES.size, RHOA * H)
    m[[0, -1]] *= 0.5
    return m


def build_beam() -> Any:
    """The floor beam in a fresh OpenSees domain (2-D, 3 DOF per node; horizontal motion
    fixed: no axial load, no axial dynamics)."""
    import openseespy.opensees as ops

    ops.wipe()
    ops.model("basic", "-ndm", 2, "-ndf", 3)
    for k, (x, m) in enumerate(zip(X_NODES, _masses(), strict=True)):
        ops.node(k + 1, float(x), 0.0)
        ops.mass(k + 1, 0.0, float(m), 0.0)
        ops.fix(k + 1, 1, 1 if k in ENDS else 0, 0)
    ops.geomTransf("Linear", 1)
    for e in range(2 * N_EL):
        # area 1 and modulus EI with I = 1: only EI matters (the axial DOFs are fixed)
        ops.element("elasticBeamColumn", e + 1, e + 1, e + 2, 1.0, EI, 1.0, 1)
    return ops


N_INERTIAL = X_NODES.size - len(ENDS)  # the vertical DOFs that carry mass: every mode there is


def modal_structure(n: int = N_MODES) -> Any:
    """The first n modes of the OpenSees beam, mass-normalized, at POINTS (n up to
    N_INERTIAL; all of them need the dense solver, Arpack finds at most N_INERTIAL - 1)."""
    ops = build_beam()
    args = ("-fullGenLapack", n) if n >= N_INERTIAL else (n,)
    w = np.sqrt(np.asarray(ops.eigen(*args), dtype=float))
    phi = np.array(
        [[ops.nodeEigenvector(k + 1, i + 1, 2) for k in range(X_NODES.size)] for i in range(n)]
    )
    phi /= np.sqrt((phi**2 * _masses()).sum(axis=1))[:, None]  # Phi^T M Phi = I
    return be.ModalStructure(w, {p: phi[:, _node(x) - 1] for p, x in POINTS.items()})


@dataclass(frozen=True)
class Case:
    """The items and the load of the example."""

    dt: float = 1e-4  # step of both time histories [s]
    amplitude: float = 2000.0  # [N]
    duration: float = 0.01  # a 10 ms half-sine impact [s]


def items(structure: Any) -> list[Any]:
    """Item A (span 1) tuned to mode 1, item B (span 2) near mode 2, in the paper's terms."""
    return [
        be.Equipment.tuned(structure, 1, 0.01, "A", 0.0, 0.02),
        be.Equipment.tuned(structure, 2, 0.005, "B", 0.05, 0.01),
    ]


def opensees_run(eq: list[Any], load: Any, dt: float, t_end: float) -> tuple[Any, np.ndarray]:
    """The beam with the items as FE springs and masses: its first frequencies and the peak
    |u| of each item from a Newmark time history (average acceleration, step dt)."""
    ops = build_beam()
    names = list(POINTS)
    for r, e in enumerate(eq):
        tag = 1001 + r
        ops.node(tag, float(POINTS[e.x]), 0.0)
        ops.mass(tag, 0.0, e.mass, 0.0)
        ops.fix(tag, 1, 0, 1)
        ops.uniaxialMaterial("Elastic", 11 + r, e.stiffness, e.damping)  # k and dashpot c
        ops.element("zeroLength", 501 + r, _node(POINTS[e.x]), tag, "-mat", 11 + r, "-dir", 2)
    assert names  # the points are the structure's
    freqs = np.sqrt(np.asarray(ops.eigen(N_MODES), dtype=float))
    times = [float(v) for v in load.times]
    values = [float(v) for v in load.values]
    ops.timeSeries("Path", 1, "-time", *times, "-values", *values)
    ops.pattern("Plain", 1, 1)
    ops.load(_node(POINTS[load.x]), 0.0, 1.0, 0.0)
    ops.constraints("Plain")
    ops.numberer("RCM")
    ops.system("BandGeneral")
    ops.algorithm("Linear")
    ops.integrator("Newmark", 0.5, 0.25)
    ops.analysis("Transient")
    peak = np.zeros(len(eq))
    for _ in range(int(round(t_end / dt))):
        ops.analyze(1, dt)
        u = np.array([ops.nodeDisp(1001 + r, 2) for r in range(len(eq))])
        peak = np.maximum(peak, np.abs(u))
    return freqs, peak


def compare(case: Case = Case()) -> dict[str, Any]:
    """Everything the tables show: beamequip's and OpenSees's frequencies and peaks."""
    st = modal_structure()
    eq = items(st)
    system = be.System(st, eq)
    load = be.ImpactLoad.half_sine(case.amplitude, case.duration, "P", n_segments=20)
    t_end = system.default_t_end(load)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", be.AccuracyWarning)
        exact = system.peak_response(load, "exact", dt=case.dt, t_end=t_end)
        estimates = {m: system.peak_response(load, m) for m in be.ESTIMATE_METHODS}
    freqs, peak = opensees_run(eq, load, case.dt, t_end)
    return {
        "structure": st,
        "system": system,
        "load": load,
        "t_end": t_end,
        "frequencies": system.modes().frequencies,
        "opensees_frequencies": freqs,
        "exact": exact,
        "estimates": estimates,
        "opensees": peak,
    }


def tables(res: dict[str, Any]) -> str:
    """The agreement as Markdown tables."""
    w, wo = res["frequencies"], res["opensees_frequencies"]
    lines = [
        "Combined system (floor beam + 2 items): frequencies",
        "",
        "| mode | beamequip [rad/s] | OpenSees [rad/s] | difference |",
        "|---:|---:|---:|---:|",
    ]
    for j in range(6):
        lines.append(f"| {j + 1} | {w[j]:.5f} | {wo[j]:.5f} | {w[j] / wo[j] - 1:+.1e} |")
    est = res["estimates"]
    lines += [
        "",
        f"Peak |u| of each item [m] (window {res['t_end']:.3f} s)",
        "",
        "| item | OpenSees (Newmark) | beamequip exact | difference | "
        + " | ".join(f"{m} (error)" for m in est)
        + " |",
        "|---|---:|---:|---:|" + "---:|" * len(est),
    ]
    for r, name in enumerate(("A", "B")):
        o, x = res["opensees"][r], res["exact"][r]
        cells = [f"{est[m][r]:.4e} ({est[m][r] / o - 1:+.1%})" for m in est]
        lines.append(
            f"| {name} | {o:.5e} | {x:.5e} | {x / o - 1:+.1e} | " + " | ".join(cells) + " |"
        )
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--write-csv", metavar="FILE", help="write the modal data as CSV and stop")
    args = ap.parse_args(argv)
    if args.write_csv:
        from beamequip.modal_data import write_modal_csv

        write_modal_csv(args.write_csv, modal_structure())
        return 0
    res = compare()
    print(
        f"floor beam: 2 x {SPAN:g} m, EI = {EI:g} N·m², ρA = {RHOA:g} kg/m; "
        f"{N_MODES} OpenSees modes, Ω1 = {res['structure'].frequencies(1)[0]:.4f} rad/s "
        f"({res['structure'].frequencies(1)[0] / (2 * math.pi):.3f} Hz)\n"
    )
    print(tables(res))
    return 0


if __name__ == "__main__":
    sys.exit(main())
