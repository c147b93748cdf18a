"""What each command of ``beamequip`` reports, as data: one function per command
(:func:`modes`, :func:`respond`, :func:`peak`, :func:`sweep`, :func:`montecarlo`) that takes an input file's
:class:`~beamequip.io.Input`, calls the library, and returns a :class:`Summary` (its sections,
the CSV table, the result for a plot). The command line renders it (``beamequip.cli``).

Items are named as everywhere on the command line: counted from 1 in file order, with their
name (:func:`beamequip.io.item_label`).
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ._format import Section, Table, fmt_err, fmt_signed
from .io import Input, item_label

__all__ = ["Summary", "describe", "modes", "montecarlo", "peak", "respond", "sweep"]

_FORMULAS = {
    "srss": "srss (Eq. 4.1.1)",
    "tuned": "tuned (Eq. 4.1.5)",
    "modal_srss": "modal_srss",
}
SWEEP_ROWS_SHOWN = 40


@dataclass
class Summary:
    """A command's report: sections to print, one CSV table, the result (for a plot)."""

    sections: list[Section]
    csv_header: list[str] = field(default_factory=list)
    csv_rows: list[list[Any]] = field(default_factory=list)
    result: Any = None


def _cell(inp: Input, r: int) -> str:
    """Item r in a table's "item" column: "2 (pump)"."""
    return item_label(r, inp.item_names[r]).removeprefix("item ")


def point(x: float | str, unit: str = "") -> str:
    """A position as the reports print it: a coordinate (%.4g, with its unit if given), or a
    point's name."""
    if isinstance(x, str):
        return x
    return f"{x:.4g} {unit}" if unit else f"{x:.4g}"


def _structure_line(inp: Input) -> str:
    """The structure in one line: a beam's EI, ρA, L (and supports), or a modal structure's
    modes and points; Ω1 and the modal damping."""
    s, b, u = inp.system, inp.system.structure, inp.units
    W1 = float(b.frequencies(1)[0])
    if hasattr(b, "L"):
        supports = "" if b.supports == "pinned-pinned" else f" ({b.supports})"
        head = (
            f"  beam{supports}: EI = {b.EI:.6g} {u['EI']}, ρA = {b.rhoA:.6g} {u['rhoA']}, "
            f"L = {b.L:.6g} {u['length']}"
        )
    else:
        file = inp.raw.get("structure", {}).get("file", "")
        head = f"  structure: {b.mode_count} modes at the points {', '.join(b.points)}" + (
            f" (from {file})" if file else ""
        )
    zeta = np.asarray(s.damping_ratios)
    damping = ""
    if hasattr(b, "L"):
        damping = f", beam damping ζ = {s.beam_damping_ratio:g}" if s.beam_damping_ratio else ""
    elif zeta.size and zeta.max() > 0:
        damping = (
            f", modal damping ζ = {zeta[0]:g}"
            if zeta.min() == zeta.max()
            else f", modal damping ζ = {zeta.min():g} .. {zeta.max():g}"
        )
    return f"{head}; Ω1 = {W1:.5g} rad/s ({W1 / (2 * math.pi):.4g} Hz){damping}"


def describe(inp: Input) -> str:
    """The input in a few lines: the structure, each item, the load and the modes retained."""
    import beamequip as be

    s, b, u = inp.system, inp.system.structure, inp.units
    lines = [inp.title, _structure_line(inp)]
    for r, e in enumerate(s.equipment):
        lines.append(
            f"  {item_label(r, inp.item_names[r])}: m = {e.mass:.4g} {u['mass']}, "
            f"f = {e.frequency / (2 * math.pi):.4g} Hz, ξ = {e.damping_ratio:.3g}, "
            f"x = {point(e.x, u['length'])}"
        )
    ld = inp.load
    kind = str(inp.raw.get("load", {}).get("kind", "load")).replace("_", "-")
    lines.append(
        f"  load: {kind} at x = {point(ld.x, u['length'])}, duration {ld.duration:.4g} s, "
        f"peak {np.max(np.abs(ld.values)):.4g} {u['force']}"
    )
    n = s.n_modes
    if inp.analysis.n_modes is None and b.mode_count is not None:
        lines.append(f"  {n} modes (every mode of the structure)")
    elif inp.analysis.n_modes is None:
        top = float(b.frequencies(n)[-1])
        lines.append(
            f"  {n} beam modes (automatic: Ω{n} = {top:.5g} rad/s reaches 3 × the "
            "highest item frequency and 3 × 2π/(the load's rise time); the omitted modes "
            f"carry at most {100 * be.truncation_tail(n):.2g}% of a static deflection)"
        )
    else:
        lines.append(f"  {n} beam modes")
    return "\n".join(lines)


# ------------------------------------------------------------------------------ modes
def _character(inp: Input, shape: np.ndarray) -> str:
    """Where the mode's kinetic energy sits: the entries of M^{1/2}ψ with >= 10% share."""
    s = inp.system
    m = s.n_equipment
    w = np.diag(s.M) * shape**2
    w = w / w.sum()
    parts: list[str] = []
    for k in np.argsort(-w)[:3]:
        if w[k] < 0.1 and parts:
            break
        name = item_label(int(k), inp.item_names[int(k)]) if k < m else f"beam {int(k) - m + 1}"
        parts.append(f"{name} {100 * w[k]:.0f}%")
    return ", ".join(parts)


def modes(inp: Input, method: str = "exact", first: int | None = None) -> Summary:
    """Natural frequencies [rad/s, Hz], periods and where each mode's energy sits, then the
    tuned pairs and clusters of the perturbation analysis (§3.1).

    ``method``: "exact", "perturbation" or "both" (side by side with the relative error). The
    tuned pairs always come from the perturbation analysis; its accuracy warnings are issued
    only when its frequencies are shown without the exact ones beside them.
    """
    import warnings

    from ._warnings import AccuracyWarning

    s = inp.system
    tau = inp.analysis.tuning_threshold
    ex = s.modes() if method in ("exact", "both") else None
    with warnings.catch_warnings():
        if method != "perturbation":  # the exact values are printed: no "compare with exact"
            warnings.simplefilter("ignore", AccuracyWarning)
        pt = s.modes(method="perturbation", tuning_threshold=tau)
    main = ex if ex is not None else pt
    n = s.n_dof if first is None else min(first, s.n_dof)
    two_pi = 2 * math.pi
    rows: list[list[Any]] = []
    csv_rows: list[list[Any]] = []
    if method == "both":
        header = [
            "mode",
            "exact ω [rad/s]",
            "perturbation ω [rad/s]",
            "error",
            "f [Hz]",
            "T [s]",
            "kinetic energy (exact)",
        ]
        csv_header = [
            "mode",
            "omega_exact",
            "f_exact_hz",
            "period_exact",
            "omega_perturbation",
            "f_perturbation_hz",
            "period_perturbation",
            "relative_error",
            "character",
        ]
    else:
        header = ["mode", "ω [rad/s]", "f [Hz]", "T [s]", "kinetic energy"]
        csv_header = ["mode", "omega", "f_hz", "period", "character"]
    for j in range(n):
        w = float(main.frequencies[j])
        ch = _character(inp, main.shapes[:, j])
        if method == "both":
            wp = float(pt.frequencies[j])
            rows.append(
                [
                    j + 1,
                    f"{w:.6g}",
                    f"{wp:.6g}",
                    fmt_err(wp / w - 1),
                    f"{w / two_pi:.5g}",
                    f"{two_pi / w:.5g}",
                    ch,
                ]
            )
            csv_rows.append(
                [j + 1, w, w / two_pi, two_pi / w, wp, wp / two_pi, two_pi / wp, wp / w - 1, ch]
            )
        else:
            rows.append([j + 1, f"{w:.6g}", f"{w / two_pi:.5g}", f"{two_pi / w:.5g}", ch])
            csv_rows.append([j + 1, w, w / two_pi, two_pi / w, ch])
    label = {
        "exact": "exact (generalized eigenproblem)",
        "perturbation": "first-order perturbation (§2.1, §3.1)",
        "both": "exact and first-order perturbation",
    }[method]
    secs = [
        Section(
            f"modes: {label}" + (f"; first {n} of {s.n_dof}" if n < s.n_dof else ""),
            [Table(header, rows, "r" * (len(header) - 1) + "l")],
        )
    ]
    pairs: list[Any] = []
    if pt.tuned_pairs:
        pairs.append(
            Table(
                ["item", "beam mode", "Ω [rad/s]", "α", "γ", "ζ (Eq. 3.1.9)"],
                [
                    [
                        _cell(inp, p.item),
                        p.mode,
                        f"{p.Omega:.6g}",
                        fmt_signed(p.alpha, ".4g"),
                        f"{p.gamma:.4g}",
                        f"{p.zeta:.4g}",
                    ]
                    for p in pt.tuned_pairs
                ],
                "lrrrrr",
            )
        )
        pairs.append(
            "Ω = (ω + Ω_l)/2, α = (ω − Ω_l)/Ω, γ the effective mass ratio; ζ is the "
            "pair's eigenvector factor, not a damping ratio: its two modes are (1, −ζ) "
            "and (ζ, 1) in (√m·u, U_l), |ζ| = 1 when exactly tuned, signed as φ_l(x)."
        )
    else:
        pairs.append("none: every item is detuned from every beam mode (Eq. 2.1.5 holds)")
    multi = [c for c in pt.clusters if len(c.items) + len(c.modes) > 2]
    if multi:
        pairs.append(
            "clusters solved as one block (more than one tuned pair share an item or a "
            "mode):\n"
            + "\n".join(
                "  "
                + ", ".join(item_label(i, inp.item_names[i]) for i in c.items)
                + " with beam modes "
                + ", ".join(str(m) for m in c.modes)
                for c in multi
            )
        )
    secs.append(Section(f"tuned pairs (|α| <= τ γ^1/2, τ = {tau:g}):", pairs))
    return Summary(secs, csv_header, csv_rows, result=main)


# ---------------------------------------------------------------------------- respond
MAX_POINTS = 5_000_000


def respond(inp: Input, method: str = "exact") -> Summary:
    """Time histories of every item over [0, t_end] at the step dt (the default window
    ``System.default_t_end``), with each item's peak |u| and |u − y(x)|.

    Raises
    ------
    ValueError
        More than 5 000 000 time points (``.parameter`` is "dt").
    """
    from ._errors import InvalidArgumentError

    s, ld, an = inp.system, inp.load, inp.analysis
    t_end = an.window(s, ld)
    nt = int(math.floor(t_end / an.dt + 1e-9)) + 1
    if nt > MAX_POINTS:
        raise InvalidArgumentError(
            "dt",
            f"such that t_end/dt gives at most {MAX_POINTS} time "
            f"points (t_end = {t_end:.6g} s; raise dt or lower t_end)",
            an.dt,
        )
    t0 = time.perf_counter()
    if method == "newmark":
        h = s.newmark(ld, an.dt, t_end)
    else:
        h = s.response(
            ld, np.arange(nt) * an.dt, method=method, tuning_threshold=an.tuning_threshold
        )
    elapsed = time.perf_counter() - t0
    u = np.asarray(h.equipment_displacement)
    rel = np.asarray(h.equipment_relative_displacement)
    t = np.asarray(h.t)
    L = inp.units["length"]
    blocks: list[Any] = []
    rows = []
    for r, e in enumerate(s.equipment):
        k = int(np.argmax(np.abs(u[:, r])))
        kr = int(np.argmax(np.abs(rel[:, r])))
        rows.append(
            [
                _cell(inp, r),
                point(e.x),
                f"{abs(u[k, r]):.5e}",
                f"{t[k]:.4f}",
                f"{abs(rel[kr, r]):.5e}",
                f"{t[kr]:.4f}",
            ]
        )
    if rows:
        blocks.append(
            Table(
                [
                    "item",
                    f"x [{L}]",
                    f"peak |u| [{L}]",
                    "at t [s]",
                    f"peak |u − y(x)| [{L}]",
                    "at t [s]",
                ],
                rows,
                "lrrrrr",
            )
        )
        blocks.append(
            "(u: item displacement from the supports; u − y(x): relative to the beam under it)"
        )
    else:
        blocks.append("no equipment in the file: nothing to report")
    title = (
        f"response: {method}, dt = {an.dt:g} s, t = 0 … {t[-1]:.4g} s ({t.size} points, "
        f"computed in {elapsed:.2f} s)"
        + ("" if an.t_end is not None else " — the default window, System.default_t_end")
    )
    m = s.n_equipment
    header = ["t"] + [f"u_{r + 1}" for r in range(m)] + [f"u_{r + 1}_relative" for r in range(m)]
    return Summary([Section(title, blocks)], header, np.column_stack([t, u, rel]).tolist(), h)


# ------------------------------------------------------------------------------- peak
def peak(inp: Input) -> Summary:
    """Each item's peak by the two estimates — the paper's (§4: SRSS, Eq. 4.1.1, or the tuned
    Eq. 4.1.5; 'modal_srss' for clusters the paper has no formula for) and the envelope
    estimate (the phased modal sum, with its upper bound) — beside the exact state-space peak,
    with their errors; Newmark too when ``[analysis] methods`` lists it."""
    s, ld, an = inp.system, inp.load, inp.analysis
    t_end = an.window(s, ld)
    t0 = time.perf_counter()
    est = s.peak_estimate(ld, tuning_threshold=an.tuning_threshold)
    env = s.peak_estimate(ld, tuning_threshold=an.tuning_threshold, method="envelope")
    t_est = time.perf_counter() - t0
    t0 = time.perf_counter()
    exact = s.peak_response(ld, method="exact", dt=an.dt, t_end=t_end)
    nm = (
        s.peak_response(ld, method="newmark", dt=an.dt, t_end=t_end)
        if "newmark" in an.methods
        else None
    )
    elapsed = time.perf_counter() - t0
    L = inp.units["length"]
    header = ["item", "§4 formula", "mode", "α", "γ", "§4 estimate", "envelope", "bound"]
    header += ["exact", "§4 error", "envelope error"]
    if nm is not None:
        header += ["Newmark", "error"]
    rows, csv_rows = [], []
    for r in range(s.n_equipment):
        ex = float(exact[r])
        e, v = est[r], env[r]

        def rel(x: float, ex: float = ex) -> float:
            return x / ex - 1.0 if ex > 0 else math.nan

        tuned = e.formula == "tuned"
        row = [
            _cell(inp, r),
            _FORMULAS.get(e.formula, e.formula),
            str(e.mode) if tuned else "-",
            fmt_signed(e.alpha, ".4g") if tuned else "-",
            f"{e.gamma:.4g}" if tuned else "-",
            f"{e.estimate:.5e}",
            f"{v.estimate:.5e}",
            f"{v.bound:.5e}",
            f"{ex:.5e}",
            fmt_err(rel(e.estimate)),
            fmt_err(rel(v.estimate)),
        ]
        crow: list[Any] = [
            r + 1,
            inp.item_names[r],
            e.formula,
            e.mode,
            e.alpha if tuned else "",
            e.gamma if tuned else "",
            e.estimate,
            v.estimate,
            v.bound,
            v.time,
            ex,
            rel(e.estimate),
            rel(v.estimate),
        ]
        if nm is not None:
            row += [f"{float(nm[r]):.5e}", fmt_err(rel(float(nm[r])))]
            crow += [float(nm[r])]
        rows.append(row)
        csv_rows.append(crow)
    blocks: list[Any] = (
        [Table(header, rows, "ll" + "r" * (len(header) - 2))]
        if rows
        else ["no equipment in the file: nothing to report"]
    )
    blocks.append(
        "srss: Eq. 4.1.1, the SRSS of the item's modal peaks (item detuned from every "
        "mode)\ntuned: Eq. 4.1.5, the beat of the tuned pair (item, beam mode) with α, γ "
        f"of §3.1; τ = {an.tuning_threshold:g}\nmodal_srss: the SRSS over the first-order "
        "modes, for a cluster the paper has no formula for\nenvelope: the maximum of the "
        "phased modal sum (docs/derivation.md Part IV); bound: an upper bound of the exact "
        f"peak\n(both estimates computed in {1e6 * t_est:.0f} µs)"
    )
    title = (
        f"peak |u| of each item [{L}]: the estimates (§4 and envelope) vs the exact "
        f"state-space solution (dt = {an.dt:g} s, 0 … {t_end:.4g} s; computed in "
        f"{elapsed:.2f} s)"
    )
    csv_header = [
        "item",
        "name",
        "formula",
        "mode",
        "alpha",
        "gamma",
        "estimate",
        "envelope",
        "bound",
        "envelope_time",
        "exact",
        "relative_error",
        "envelope_error",
    ] + (["newmark"] if nm is not None else [])
    return Summary([Section(title, blocks)], csv_header, csv_rows, est)


# ------------------------------------------------------------------------------ sweep
def sweep(
    inp: Input,
    item: int,
    methods: Sequence[str],
    mass_ratio: Any = None,
    detuning: Any = None,
    position: Any = None,
    damping_ratio: Any = None,
    mode: int | None = None,
    threads: int | None = None,
    progress: bool = False,
) -> Summary:
    """Peaks of item ``item`` (0-based) over a grid of its parameters (``beamequip.sweep``),
    with the estimate's error against the exact peak when both are computed."""
    import os

    from ._sweep import sweep as run_sweep

    s, ld, an = inp.system, inp.load, inp.analysis
    t0 = time.perf_counter()
    res = run_sweep(
        s,
        ld,
        mass_ratio=mass_ratio,
        detuning=detuning,
        position=position,
        damping_ratio=damping_ratio,
        methods=methods,
        item=item,
        mode=mode,
        threads=threads,
        dt=an.dt,
        t_end=an.t_end,
        tuning_threshold=an.tuning_threshold,
        progress=progress,
    )
    elapsed = time.perf_counter() - t0
    recs = res.records()
    both = "spectrum" in methods and "exact" in methods
    L = inp.units["length"]
    head = (
        ["γ", "α", f"x [{L}]", "ξ"]
        + [f"{m} [{L}]" for m in methods]
        + (["formula"] if "spectrum" in methods else [])
        + (["error"] if both else [])
    )
    rows, csv_rows = [], []
    for r in recs:
        row = [
            f"{r['mass_ratio']:.4g}",
            fmt_signed(r["detuning"], ".4g"),
            point(r["position"]),
            f"{r['damping_ratio']:.4g}",
        ] + [f"{r[m]:.4e}" for m in methods]
        crow = [r["mass_ratio"], r["detuning"], r["position"], r["damping_ratio"]] + [
            r[m] for m in methods
        ]
        if "spectrum" in methods:
            row.append(r["formula"])
            crow.append(r["formula"])
        if both:
            e = r["spectrum"] / r["exact"] - 1.0 if r["exact"] > 0 else math.nan
            row.append(fmt_err(e))
            crow.append(e)
        rows.append(row)
        csv_rows.append(crow)
    blocks: list[Any] = [Table(head, rows[:SWEEP_ROWS_SHOWN], "r" * len(head))]
    if len(rows) > SWEEP_ROWS_SHOWN:
        blocks.append(f"… {len(rows) - SWEEP_ROWS_SHOWN} more rows (the CSV file has all)")
    if both:
        errs = np.array([c[-1] for c in csv_rows], dtype=float)
        k = int(np.nanargmax(np.abs(errs)))
        blocks.append(
            f"largest |estimate/exact − 1|: {fmt_err(errs[k])} at γ = "
            f"{recs[k]['mass_ratio']:.4g}, α = {fmt_signed(recs[k]['detuning'], '.4g')}, "
            f"x = {point(recs[k]['position'])}, ξ = {recs[k]['damping_ratio']:.4g} "
            f"({recs[k]['formula']})"
        )
    n_threads = threads or os.cpu_count() or 1
    title = (
        f"sweep of {item_label(item, inp.item_names[item])}: {len(recs)} configurations "
        f"({' × '.join(str(n) for n in res.formula.shape)} of γ, α, x, ξ); methods "
        f"{', '.join(methods)}; computed in {elapsed:.2f} s on {n_threads} threads"
    )
    csv_header = (
        ["mass_ratio", "detuning", "position", "damping_ratio"]
        + list(methods)
        + (["formula"] if "spectrum" in methods else [])
        + (["relative_error"] if both else [])
    )
    return Summary([Section(title, blocks)], csv_header, csv_rows, res)


# ------------------------------------------------------------------------- montecarlo
MC_QUANTILES: tuple[float, ...] = (0.5, 0.9, 0.95, 0.99, 0.999)
"""Quantiles of the peak that ``beamequip montecarlo`` prints (those the samples resolve:
at least 10 samples above the quantile)."""
HZ_PARAMETERS = ("frequency",)
"""[vary] parameters given in Hz in the file (as ``[[equipment]] frequency``), rad/s in the
library."""


def vary_distributions(inp: Input) -> dict[str, Any]:
    """The ``[vary]`` table as ``beamequip.monte_carlo``'s ``vary``: the scipy.stats
    distributions, frequencies converted from Hz to rad/s."""
    return {
        name: (d.scaled(2 * math.pi) if name in HZ_PARAMETERS else d).frozen()
        for name, d in inp.vary.items()
    }


def montecarlo(
    inp: Input,
    samples: int,
    item: int = 0,
    methods: Sequence[str] = ("envelope",),
    seed: int = 0,
    client: Any = None,
    chunk_size: int | None = None,
    threads: int | None = None,
    levels: Sequence[float] = (),
    progress: bool = False,
) -> Summary:
    """The distribution of item ``item``'s peak (0-based) over the ``[vary]`` table
    (``beamequip.monte_carlo``): quantiles, exceedance probabilities of ``levels`` with their
    95 % Wilson intervals, the samples as the CSV table. Ctrl-C gives the summary of the
    completed samples (``Summary.result.complete`` is False)."""
    import os

    import beamequip as be

    s, ld, an = inp.system, inp.load, inp.analysis
    vary = vary_distributions(inp)
    t0 = time.perf_counter()
    try:
        res = be.monte_carlo(
            s,
            ld,
            samples,
            vary=vary,
            item=item,
            methods=tuple(methods),
            seed=seed,
            client=client,
            chunk_size=chunk_size,
            dt=an.dt,
            t_end=an.t_end,
            progress=progress,
            threads=threads,
            tuning_threshold=an.tuning_threshold,
        )
    except be.MonteCarloInterrupted as exc:
        res = exc.result
    elapsed = time.perf_counter() - t0
    return montecarlo_summary(inp, res, elapsed, client, threads or os.cpu_count() or 1, levels)


def montecarlo_summary(
    inp: Input, res: Any, elapsed: float, client: Any, threads: int, levels: Sequence[float]
) -> Summary:
    """The sections and the CSV table of a :class:`~beamequip.MonteCarloResult`."""
    L = inp.units["length"]
    where = (
        f"on the cluster {client.scheduler.address}"
        if client is not None
        else f"on {threads} threads"
    )
    rate = res.n / elapsed if elapsed > 0 else math.inf
    label = item_label(res.item, inp.item_names[res.item])
    title = (
        f"Monte Carlo of {label}: {res.n} samples (seed {res.seed}), methods "
        f"{', '.join(res.methods)}; computed in {elapsed:.2f} s ({rate:.4g} samples/s) {where}"
    )
    blocks: list[Any] = []
    if not res.complete:
        blocks.append(
            f"interrupted: {res.n} of {res.requested} samples completed; the numbers below are "
            "those of the completed samples"
        )
    units = {
        "frequency": "Hz",
        "damping_ratio": "-",
        "mass": inp.units["mass"],
        "position": L,
        "load_amplitude": inp.units["force"],
        "load_duration": "s",
        "load_position": L,
    }
    shown = {
        name: (v / (2 * math.pi) if name in HZ_PARAMETERS else v) for name, v in res.samples.items()
    }
    rows = []
    for name, v in shown.items():
        rows.append(
            [
                name,
                units[name],
                str(inp.vary[name]) if name in inp.vary else "given",
                f"{np.mean(v):.5g}" if v.size else "-",
                f"{np.min(v):.5g}" if v.size else "-",
                f"{np.max(v):.5g}" if v.size else "-",
            ]
        )
    if rows:
        blocks.append(
            Table(["parameter", "unit", "distribution", "mean", "min", "max"], rows, "lllrrr")
        )
    if res.n:
        qs = [q for q in MC_QUANTILES if res.n * (1 - q) >= 10]
        head = ["method", "mean"] + [f"{100 * q:g}%" for q in qs] + ["max"]
        qrows = []
        for m in res.methods:
            v = res.peaks[m]
            qrows.append(
                [m, f"{np.mean(v):.5e}"]
                + [f"{res.quantile(q, method=m):.5e}" for q in qs]
                + [f"{np.max(v):.5e}"]
            )
        blocks.append(f"peak |u| of {label} [{L}]: mean, quantiles, max")
        blocks.append(Table(head, qrows, "l" + "r" * (len(head) - 1)))
        for m in res.methods:
            erows = []
            for u in levels:
                p, (lo, hi) = res.exceedance(u, method=m)
                erows.append([f"{u:.5g}", f"{p:.4g}", f"[{lo:.4g}, {hi:.4g}]"])
            if erows:
                blocks.append(f"P(peak > u), {m}, with the 95% Wilson interval:")
                blocks.append(Table([f"u [{L}]", "P", "95% interval"], erows, "rrr"))
    if res.advised:
        blocks.append(f"{res.advised} samples drew accuracy advice (the warnings above)")
    header = (
        ["sample"]
        + [n + ("_hz" if n in HZ_PARAMETERS else "") for n in res.samples]
        + [f"peak_{m}" for m in res.methods]
    )
    cols = [res.index] + list(shown.values()) + [res.peaks[m] for m in res.methods]
    csv_rows = [list(r) for r in zip(*[c.tolist() for c in cols], strict=True)] if res.n else []
    return Summary([Section(title, blocks)], header, csv_rows, res)
