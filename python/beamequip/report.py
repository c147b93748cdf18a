"""The validation report of the paper's example: what ``beamequip paper`` prints and writes.

:func:`run` is the one call: it computes everything (:mod:`beamequip.paper`), builds the
report's sections once (:func:`sections`), and with ``out`` also runs the Fig. 3 sweeps and
writes the CSV files, the PNG figures and ``report.md`` (the same sections as Markdown, every
estimate beside the exact value and its error). ``docs/validation.md`` is a committed copy of
that report.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from . import paper
from ._format import (
    Figure,
    Section,
    Table,
    fmt_err,
    fmt_signed,
    render_markdown,
    render_text,
    write_csv,
)
from .random_systems import compare_estimates

__all__ = [
    "FIG3_PANELS",
    "error_distribution",
    "PaperReport",
    "PaperResults",
    "collect",
    "collect_fig3",
    "run",
    "sections",
    "summary_rows",
    "write_csvs",
    "write_figures",
]

FIG3_PANELS: dict[str, float] = {"a": 0.001, "b": 0.01, "c": 0.1}
"""Fig. 3 panel letter → mass ratio γ."""

N_ALPHA_FULL = 61
N_ALPHA_QUICK = 13
N_RANDOM_FULL = 60
N_RANDOM_QUICK = 20
RANDOM_SEED = 1
"""The random realistic systems of the report (``beamequip.random_systems``): 60 systems
(20 when quick), seed 1."""
FIG2_CLAIM = 0.04
"""The paper's claim ρ/θ < 0.04 at γ = ξ = 0.01 (§3.2)."""


@dataclass
class PaperResults:
    """Everything ``beamequip paper`` reports (see :func:`collect`)."""

    dt: float
    quick: bool
    table1: list[dict[str, Any]]
    table2: list[dict[str, Any]]
    example: list[dict[str, Any]]
    peaks: list[dict[str, Any]]
    fig2: dict[str, Any]
    fig2_check: dict[str, float]
    fig4: dict[str, Any]
    random: list[dict[str, Any]] = field(default_factory=list)
    fig3: dict[str, dict[str, Any]] = field(default_factory=dict)


def collect(dt: float = 1e-4, quick: bool = False) -> PaperResults:
    """Tables 1–2, the example rows (with the exact peak beside Newmark's), the peak table,
    the Fig. 2 check and Fig. 4 (the Fig. 3 sweeps: :func:`collect_fig3`)."""
    ex_rows = paper.example_rows(dt=dt)
    for r in ex_rows:
        s = paper.system(mass_ratio=r["gamma"])
        ex = float(s.peak_response(paper.load(), method="exact", dt=dt)[0])
        r["exact_peak"] = ex
        r["newmark_error"] = r["newmark_peak"] / ex - 1.0
    f2 = paper.fig2_data()
    ig = int(np.argmin(np.abs(np.asarray(f2["gamma"]) - 0.01)))
    ix = int(np.argmin(np.abs(np.asarray(f2["xi"]) - 0.01)))
    r = np.asarray(f2["rho_over_theta"])[ig, ix]
    a = np.asarray(f2["alpha"])
    above = np.abs(a)[r >= FIG2_CLAIM]
    check = {
        "gamma": float(f2["gamma"][ig]),
        "xi": float(f2["xi"][ix]),
        "max": float(f2["max_over_alpha"][ig, ix]),
        "argmax": float(abs(f2["argmax_alpha"][ig, ix])),
        "claim": FIG2_CLAIM,
        "above_from": float(above.min()) if above.size else math.nan,
        "above_to": float(above.max()) if above.size else math.nan,
    }
    check["excess"] = check["max"] / FIG2_CLAIM - 1.0
    f4 = paper.fig4_data(dt=dt)
    ex4 = np.asarray(f4["exact"])
    cf4 = np.asarray(f4["closed_form"])
    f4["exact_peak"] = float(np.max(np.abs(ex4)))
    f4["closed_form_peak"] = float(np.max(np.abs(cf4)))
    f4["closed_form_peak_error"] = f4["closed_form_peak"] / f4["exact_peak"] - 1.0
    f4["closed_form_max_difference"] = float(np.max(np.abs(cf4 - ex4))) / f4["exact_peak"]
    m = f4["beat_period_measured"]
    f4["beat_period_error"] = (f4["beat_period_predicted"] / m - 1.0) if m else math.nan
    f4["spectrum_error"] = f4["spectrum_estimate"] / f4["exact_peak"] - 1.0
    f4["envelope_error"] = f4["envelope_estimate"] / f4["exact_peak"] - 1.0
    random = compare_estimates(N_RANDOM_QUICK if quick else N_RANDOM_FULL, RANDOM_SEED)
    return PaperResults(
        dt,
        quick,
        paper.table1(),
        paper.table2(),
        ex_rows,
        paper.peak_table(dt=dt),
        f2,
        check,
        f4,
        random,
    )


def collect_fig3(
    res: PaperResults,
    n_alpha: int | None = None,
    progress: bool = False,
    threads: int | None = None,
    log: Callable[[str], None] | None = None,
) -> dict[str, dict[str, Any]]:
    """Figs. 3a–c: estimate and exact peak over α ∈ [−0.3, 0.3] (61 points, 13 when quick)."""
    import time

    n = n_alpha or (N_ALPHA_QUICK if res.quick else N_ALPHA_FULL)
    alphas = np.linspace(-0.3, 0.3, n)
    for letter, gamma in FIG3_PANELS.items():
        t0 = time.perf_counter()
        res.fig3[letter] = paper.fig3_data(
            gamma, detuning=alphas, dt=res.dt, threads=threads, progress=progress
        )
        if log is not None:
            log(
                f"Fig. 3{letter} (γ = {gamma:g}): {n} detunings in {time.perf_counter() - t0:.2f} s"
            )
    return res.fig3


# ----------------------------------------------------------------------- summaries
def _fig3_stats(d: dict[str, Any]) -> dict[str, Any]:
    a = np.asarray(d["alpha"])
    err = np.asarray(d["relative_error"])
    env = np.asarray(d["envelope_error"])
    k = int(np.argmax(np.abs(err)))
    ke = int(np.argmax(np.abs(env)))
    k0 = int(np.argmin(np.abs(a)))
    near = np.abs(a) <= 0.05 + 1e-12
    return {
        "max_error": float(err[k]),
        "alpha_at_max": float(a[k]),
        "formula_at_max": str(d["formula"][k]),
        "error_at_zero": float(err[k0]),
        "near_min": float(err[near].min()),
        "near_max": float(err[near].max()),
        "n_below": int(np.count_nonzero(err < 0)),
        "n": int(a.size),
        "envelope_max_error": float(env[ke]),
        "envelope_alpha_at_max": float(a[ke]),
    }


def error_distribution(errors: Any) -> dict[str, Any]:
    """min / median / max of relative errors and how many lie outside ±5 %, ±10 %, below −10 %.
    A NaN is an estimate that could not be formed (``refused``): outside both bands, left out of
    min / median / max."""
    e = np.asarray(errors, dtype=float)
    ok = e[np.isfinite(e)]
    refused = int(e.size - ok.size)
    return {
        "n": int(e.size),
        "refused": refused,
        "min": float(ok.min()) if ok.size else math.nan,
        "median": float(np.median(ok)) if ok.size else math.nan,
        "max": float(ok.max()) if ok.size else math.nan,
        "outside_5": int(np.count_nonzero(np.abs(ok) > 0.05)) + refused,
        "outside_10": int(np.count_nonzero(np.abs(ok) > 0.10)) + refused,
        "below_10": int(np.count_nonzero(ok < -0.10)),
    }


def summary_rows(res: PaperResults) -> list[tuple[str, str, str]]:
    """(quantity, largest error, where) for the summary."""
    out: list[tuple[str, str, str]] = []
    for name, rows in (("Table 1", res.table1), ("Table 2", res.table2)):
        f = max(rows, key=lambda r: abs(r["relative_error"]))
        s = max(rows, key=lambda r: r["shape_error"])
        out.append(
            (
                f"{name}: perturbation frequency vs exact",
                fmt_err(f["relative_error"]),
                f"x/L = {f['x_over_L']:.2f}, γ = {f['gamma']:g}, mode {f['mode']}",
            )
        )
        out.append(
            (
                f"{name}: mode shape error eᵀM̄e",
                f"{s['shape_error']:.3g}",
                f"x/L = {s['x_over_L']:.2f}, γ = {s['gamma']:g}, mode {s['mode']}",
            )
        )
    n = max(res.example, key=lambda r: abs(r["newmark_error"]))
    out.append(
        (
            f"Newmark peak vs exact (dt = {res.dt:g} s)",
            fmt_err(n["newmark_error"]),
            f"γ = {n['gamma']:g}, α = 0",
        )
    )
    p = max(res.peaks, key=lambda r: abs(r["relative_error"]))
    out.append(
        (
            f"§4 estimate vs exact ({len(res.peaks)} points)",
            fmt_err(p["relative_error"]),
            f"γ = {p['gamma']:g}, α = {fmt_signed(p['alpha'])} ({p['formula']})",
        )
    )
    p = max(res.peaks, key=lambda r: abs(r["envelope_error"]))
    out.append(
        (
            f"envelope estimate vs exact ({len(res.peaks)} points)",
            fmt_err(p["envelope_error"]),
            f"γ = {p['gamma']:g}, α = {fmt_signed(p['alpha'])}",
        )
    )
    for letter, d in res.fig3.items():
        st = _fig3_stats(d)
        out.append(
            (
                f"Fig. 3{letter}: §4 estimate vs exact over α ({st['n']} points)",
                fmt_err(st["max_error"]),
                f"γ = {d['gamma']:g}, α = {fmt_signed(st['alpha_at_max'], '.3g')} "
                f"({st['formula_at_max']})",
            )
        )
        out.append(
            (
                f"Fig. 3{letter}: envelope vs exact over α ({st['n']} points)",
                fmt_err(st["envelope_max_error"]),
                f"γ = {d['gamma']:g}, α = {fmt_signed(st['envelope_alpha_at_max'], '.3g')}",
            )
        )
    if res.random:
        n_sys = len({r["system"] for r in res.random})
        for key, name in (("spectrum_error", "§4 estimate"), ("envelope_error", "envelope")):
            worst = max(res.random, key=lambda r: abs(r[key]) if math.isfinite(r[key]) else -1.0)
            out.append(
                (
                    f"random systems: {name} vs exact ({len(res.random)} items, {n_sys} systems)",
                    fmt_err(worst[key]),
                    f"system {worst['system']}, item {worst['item'] + 1} ({worst['kind']})",
                )
            )
    c = res.fig2_check
    out.append(
        (
            "Fig. 2: max ρ/θ vs the paper's 0.04",
            f"{c['max']:.4f} ({fmt_err(c['excess'])})",
            f"γ = ξ = 0.01, |α| = {c['argmax']:.4g}",
        )
    )
    f4 = res.fig4
    out.append(
        (
            "Fig. 4: beat period 2π/(θΩ) vs measured",
            fmt_err(f4["beat_period_error"]),
            f"{f4['beat_period_predicted']:.4g} s vs {f4['beat_period_measured']:.4g} s",
        )
    )
    out.append(
        (
            "Fig. 4: closed-form peak vs exact",
            fmt_err(f4["closed_form_peak_error"]),
            "α = 0, γ = 0.01, ξ = 0.05",
        )
    )
    return out


# ------------------------------------------------------------------------- sections
def _table_rows(rows: list[dict[str, Any]]) -> Table:
    return Table(
        ["x/L", "γ", "mode", "tuned", "exact ω [rad/s]", "perturbation ω [rad/s]", "error", "eᵀM̄e"],
        [
            [
                f"{r['x_over_L']:.2f}",
                f"{r['gamma']:g}",
                r["mode"],
                "yes" if r["tuned"] else "",
                f"{r['exact_frequency']:.4f}",
                f"{r['perturbation_frequency']:.4f}",
                fmt_err(r["relative_error"]),
                f"{r['shape_error']:.2e}",
            ]
            for r in rows
        ],
    )


def sections(res: PaperResults) -> list[Section]:
    """The report's sections, in the order of ``report.md`` (the summary first)."""
    secs: list[Section] = [
        Section(
            "Summary: largest errors",
            [Table(["quantity", "largest error", "where"], summary_rows(res), "lrl")],
        )
    ]
    secs.append(
        Section(
            "Table 1: item tuned to beam mode 1",
            [_table_rows(res.table1)],
            intro="One item exactly tuned (α = 0) to mode 1 at L/4 and L/2; 10 beam modes. "
            "Perturbation frequencies (§2.1, §3.1) against the exact ones; eᵀM̄e is the "
            "mode-shape error (e = exact − perturbation shape, both mass-normalized). "
            "The paper's own Eqs. 3.1.3–3.1.4 give the same frequencies as the perturbation "
            "solution for the tuned pair; `table1.csv` also has the paper's unnormalized "
            "shape error.",
            text_title="Table 1: one item tuned to beam mode 1 (α = 0, 10 modes); perturbation "
            "(§3.1) vs exact",
        )
    )
    secs.append(Section("Table 2: item tuned to beam mode 3", [_table_rows(res.table2)]))
    secs.append(
        Section(
            "The example: frequencies and Newmark peak",
            [
                Table(
                    [
                        "γ",
                        "ω₁ [rad/s]",
                        "ω₂ [rad/s]",
                        "ω₃ [rad/s]",
                        "window [s]",
                        "Newmark peak [in]",
                        "exact peak [in]",
                        "error",
                    ],
                    [
                        [
                            f"{r['gamma']:g}",
                            f"{r['frequencies'][0]:.3f}",
                            f"{r['frequencies'][1]:.3f}",
                            f"{r['frequencies'][2]:.3f}",
                            f"{r['t_end']:.3f}",
                            f"{r['newmark_peak']:.6e}",
                            f"{r['exact_peak']:.6e}",
                            fmt_err(r["newmark_error"]),
                        ]
                        for r in res.example
                    ],
                )
            ],
            intro=f"Item at L/4 tuned to mode 1, ξ = {paper.DAMPING_RATIO:g}, {paper.N_MODES} modes. "
            "Exact frequencies of the first three modes; the peak of the average-acceleration "
            f"Newmark solution (dt = {res.dt:g} s) against the exact state-space peak on the "
            "same grid over `System.default_t_end`.",
            text_title=f"The example: item at L/4 tuned to mode 1, ξ = {paper.DAMPING_RATIO:g}, "
            f"1 lb × {paper.PULSE_DURATION:g} s pulse at 3L/4, {paper.N_MODES} modes",
        )
    )
    secs.append(
        Section(
            "Peak estimates against the exact peak",
            [
                Table(
                    [
                        "γ",
                        "α",
                        "§4 formula",
                        "§4 estimate [in]",
                        "envelope [in]",
                        "bound [in]",
                        "exact [in]",
                        "§4 error",
                        "envelope error",
                    ],
                    [
                        [
                            f"{r['gamma']:g}",
                            fmt_signed(r["alpha"]),
                            r["formula"],
                            f"{r['estimate']:.4e}",
                            f"{r['envelope']:.4e}",
                            f"{r['bound']:.4e}",
                            f"{r['exact']:.4e}",
                            fmt_err(r["relative_error"]),
                            fmt_err(r["envelope_error"]),
                        ]
                        for r in res.peaks
                    ],
                    "rrlrrrrrr",
                ),
                f"(srss = Eq. 4.1.1, tuned = Eq. 4.1.5; exact: state space, dt = {res.dt:g} s)",
            ],
            intro="`System.peak_estimate`: the paper's estimate (§4) — SRSS (Eq. 4.1.1) for a "
            "detuned item, the tuned formula (Eq. 4.1.5) when the item and mode 1 form a tuned "
            "pair (|α| ≤ 3γ^½) — beside the envelope estimate (`method='envelope'`, the phased "
            "modal sum of `docs/derivation.md` Part IV) and its upper bound of the exact peak.",
            text_title="Peak estimates (§4 and envelope) vs exact peak [in per lb]",
        )
    )
    c, f2 = res.fig2_check, res.fig2
    secs.append(
        Section(
            "Fig. 2: ρ/θ of the damped tuned pair",
            [
                Table(
                    ["γ \\ ξ"] + [f"{x:g}" for x in f2["xi"]],
                    [
                        [f"{g:g}"]
                        + [
                            ("∞" if not math.isfinite(v) else f"{v:.4f}")
                            for v in f2["max_over_alpha"][ig]
                        ]
                        for ig, g in enumerate(f2["gamma"])
                    ],
                ),
                "(∞: θ = 0 at some α, an overdamped pair.)",
                f"At γ = ξ = 0.01: max over α = {c['max']:.4f} at |α| = {c['argmax']:.4g}; the paper "
                f"says < {c['claim']:g} ({fmt_err(c['excess'])} above it); ρ/θ ≥ {c['claim']:g} for "
                f"{c['above_from']:.4g} ≤ |α| ≤ {c['above_to']:.4g}.",
                Figure("fig2", "Fig. 2: rho/theta against alpha"),
            ],
            intro="ρ/θ from Eqs. 3.2.12–3.2.13 (corrected, `docs/derivation.md` Part II §6). "
            "Maximum over α ∈ [−0.5, 0.5] for each (γ, ξ):",
            text_title="Fig. 2: ρ/θ of the damped tuned pair (Eqs. 3.2.12–3.2.13)",
        )
    )
    if res.fig3:
        rows = []
        for letter, d in res.fig3.items():
            st = _fig3_stats(d)
            rows.append(
                [
                    f"3{letter}",
                    f"{d['gamma']:g}",
                    st["n"],
                    f"{fmt_err(st['max_error'])} (α = "
                    f"{fmt_signed(st['alpha_at_max'], '.3g')}, {st['formula_at_max']})",
                    fmt_err(st["error_at_zero"]),
                    f"{fmt_err(st['near_min'])} … {fmt_err(st['near_max'])}",
                    f"{st['n_below']}/{st['n']}",
                    f"{fmt_err(st['envelope_max_error'])} (α = "
                    f"{fmt_signed(st['envelope_alpha_at_max'], '.3g')})",
                ]
            )
        secs.append(
            Section(
                "Fig. 3: peak against detuning",
                [
                    Table(
                        [
                            "fig.",
                            "γ",
                            "points",
                            "§4: largest error",
                            "§4: error at α = 0",
                            "§4: range for |α| ≤ 0.05",
                            "§4 below exact",
                            "envelope: largest error",
                        ],
                        rows,
                        "rrrlrlrl",
                    )
                ],
                intro="Item at L/4 tuned to mode 1 (ξ = 0.001), α ∈ [−0.3, 0.3]. The estimate of §4 "
                "and the envelope estimate against the exact peak; the CSV files have every "
                "point, the tables below the points at multiples of 0.05.",
                text_title="Fig. 3: peak estimates vs exact over α ∈ [−0.3, 0.3] (ξ = 0.001)",
            )
        )
        for letter, d in res.fig3.items():
            a = np.asarray(d["alpha"])
            pick = [k for k in range(a.size) if abs(a[k] / 0.05 - round(a[k] / 0.05)) < 1e-6]
            secs.append(
                Section(
                    f"Fig. 3{letter}: γ = {d['gamma']:g}",
                    [
                        Figure(f"fig3{letter}", f"Fig. 3{letter}"),
                        Table(
                            [
                                "α",
                                "§4 formula",
                                "§4 estimate [in]",
                                "envelope [in]",
                                "exact [in]",
                                "§4 error",
                                "envelope error",
                            ],
                            [
                                [
                                    fmt_signed(a[k], ".2f"),
                                    d["formula"][k],
                                    f"{d['estimate'][k]:.4e}",
                                    f"{d['envelope'][k]:.4e}",
                                    f"{d['exact'][k]:.4e}",
                                    fmt_err(d["relative_error"][k]),
                                    fmt_err(d["envelope_error"][k]),
                                ]
                                for k in pick
                            ],
                            "rlrrrrr",
                        ),
                    ],
                    level=3,
                )
            )
    f4 = res.fig4
    secs.append(
        Section(
            "Fig. 4: the damped beat of a tuned item",
            [
                Table(
                    [
                        "quantity",
                        "closed form / predicted / estimated",
                        "exact / measured",
                        "error",
                    ],
                    [
                        [
                            "beat period [s]",
                            f"{f4['beat_period_predicted']:.4f}",
                            f"{f4['beat_period_measured']:.4f}",
                            fmt_err(f4["beat_period_error"]),
                        ],
                        [
                            "peak |u| [in]",
                            f"{f4['closed_form_peak']:.4e}",
                            f"{f4['exact_peak']:.4e}",
                            fmt_err(f4["closed_form_peak_error"]),
                        ],
                        [
                            "peak |u| [in], §4",
                            f"{f4['spectrum_estimate']:.4e}",
                            f"{f4['exact_peak']:.4e}",
                            fmt_err(f4["spectrum_error"]),
                        ],
                        [
                            f"peak |u| [in], envelope (t = {f4['envelope_time']:.4f} s)",
                            f"{f4['envelope_estimate']:.4e}",
                            f"{f4['exact_peak']:.4e}",
                            fmt_err(f4["envelope_error"]),
                        ],
                    ],
                    "lrrr",
                ),
                f"(predicted: 2π/(θΩ), θ = {f4['theta']:.4g}; the paper: about 0.5 s.)",
                f"(largest |closed form − exact| over the 2 s history: "
                f"{100 * f4['closed_form_max_difference']:.3g}% of the exact peak, a phase drift over "
                "the long beat; `docs/derivation.md` Part III §4)",
                Figure("fig4", "Fig. 4: beat"),
            ],
            intro="α = 0, γ = 0.01, ξ = 0.05: the closed-form history of §3.2 against the exact one. "
            "The beat period is measured as the mean spacing of the envelope's nodes in the "
            "exact history and predicted as 2π/(θΩ) (θ of Eq. 3.2.12); the paper says "
            "about 0.5 s. The item's two peak estimates stand beside its exact peak: §4's "
            "(the paper's formula) and the envelope estimate's, marked in the figure at the "
            "time it gives.",
            text_title="Fig. 4: damped beat of the tuned item (α = 0, γ = 0.01, ξ = 0.05)",
        )
    )
    if res.random:
        secs.append(_random_section(res))
    return secs


def _random_section(res: PaperResults) -> Section:
    """The error distributions of the two estimates over the random realistic systems."""
    rows = res.random
    n_sys = len({r["system"] for r in rows})
    table = []
    dist = {
        key: error_distribution([r[key] for r in rows])
        for key in ("spectrum_error", "envelope_error")
    }
    for key, name in (("spectrum_error", "§4 estimate"), ("envelope_error", "envelope")):
        d = dist[key]
        table.append(
            [
                name,
                fmt_err(d["min"]),
                fmt_err(d["median"]),
                fmt_err(d["max"]),
                f"{d['n'] - d['outside_5']}/{d['n']}",
                f"{d['n'] - d['outside_10']}/{d['n']}",
                f"{d['below_10']}",
            ]
        )
    ratios = np.array([r["bound_ratio"] for r in rows])
    kinds: dict[str, int] = {}
    for r in rows:
        kinds[r["kind"]] = kinds.get(r["kind"], 0) + 1
    return Section(
        "Random realistic systems: the two estimates against the exact peak",
        [
            Table(
                [
                    "estimate",
                    "min error",
                    "median",
                    "max error",
                    "within ±5 %",
                    "within ±10 %",
                    "below −10 %",
                ],
                table,
                "lrrrrrr",
            ),
            f"The envelope's bound is at or above the exact peak for "
            f"{int(np.count_nonzero(ratios >= 1.0))}/{ratios.size} items (bound/exact: min "
            f"{ratios.min():.3f}, median {np.median(ratios):.3f}, max {ratios.max():.3f}). "
            "Items: "
            + ", ".join(f"{v} {k}" for k, v in sorted(kinds.items()))
            + "."
            + (
                f" §4 has no estimate for {dist['spectrum_error']['refused']} items (the "
                "perturbation analysis refuses their systems: counted outside both bands)."
                if dist["spectrum_error"]["refused"]
                else ""
            ),
            Figure("random_errors", "error histograms of the two estimates"),
        ],
        intro=f"{n_sys} systems of `beamequip.random_systems.realistic_systems({n_sys}, seed="
        f"{RANDOM_SEED})` ({len(rows)} items): one to three items on the paper's beam or a 6 m "
        "steel floor beam, tuned (γ up to 0.3), detuned, or two items on one mode and items "
        "tuned to each other; rectangular, half-sine and triangular pulses with t_d/T₁ from "
        "0.05 to 3; item damping 0.1–5 %, beam damping 0–3 %. Exact peaks: the state-space "
        "solution sampled at dt ≤ T/200 over `default_t_end`. `random.csv` has every item.",
        text_title=f"Random realistic systems ({len(rows)} items): estimate/exact − 1",
    )


@dataclass
class PaperReport:
    """What :func:`run` computed and wrote."""

    results: PaperResults
    sections: list[Section]
    written: list[Path] = field(default_factory=list)
    figures_skipped: str = ""  # why no figure was written ("" when they were, or not asked for)

    def text(self) -> str:
        """The report for a terminal: the sections, then the summary (the tail CI shows)."""
        body = [s for s in self.sections if s.level == 2]
        return render_text(body[1:] + body[:1])


def _preamble(res: PaperResults, command: str) -> str:
    import beamequip as be

    W1 = float(paper.beam().frequencies(1)[0])
    return (
        "# Validation: the paper's numerical example (§5)\n\n"
        f"Generated by `{command}` (beamequip {be.__version__}). Every estimate stands "
        "beside the exact value it approximates and its relative error "
        "(estimate/exact − 1). The data of every table and figure are in the CSV files "
        "that command writes beside report.md.\n\n"
        f"**System.** Simply supported beam, EI = {paper.EI:g} lb·in², "
        f"ρA = {paper.RHOA:g} lb·s²/in², L = {paper.L:g} in (Ω₁ = {W1:.5g} rad/s, "
        f"T₁ = {2 * math.pi / W1:.4g} s; consistent imperial units, see "
        "`beamequip.paper`). One item, tuned to a beam mode with effective mass ratio "
        "γ = 2m/(ρAL)·sin²(lπx/L) and detuning α = (ω − Ω_l)/Ω. Load: a rectangular pulse "
        f"of 1 lb and {paper.PULSE_DURATION:g} s at 3L/4 (responses are per lb). Exact "
        "values: the generalized eigenproblem (modes) and exact state-space propagation "
        f"sampled every {res.dt:g} s (peaks).\n"
    )


def _closing(res: PaperResults, figures: bool) -> list[Section]:
    out = []
    if figures:
        out.append(
            Section(
                "Mode shapes and the pulse's spectrum",
                [
                    Figure("modes", "mode shapes"),
                    "The displacement spectrum of the pulse: the whole-history S_D at the item's ξ, "
                    "and the residual spectrum (the free vibration after the pulse) at ξ/2, the value "
                    "the tuned estimate (Eq. 4.1.5) reads at Ω: the pair's beat envelope decays at the "
                    "mean rate ξΩ/2 of its two poles. Its notches at Ωt_d = 2πk (ω ≈ 126 k rad/s) are "
                    "where the tuned estimate of Fig. 3 undershoots (α = −0.3 puts Ω near the first).",
                    Figure("spectrum", "response spectrum"),
                ],
                intro="The first four exact modes of the example at γ = 0.01, α = 0: the beam "
                "deflection and the item's displacement u in one scale, the largest entry "
                "of each mode at 1 (u/y is the item's ratio to the beam's deflection under "
                "it). Modes 1 and 2 are the tuned pair: the item moves about ten times as "
                "much as the beam, in phase in one mode and against it in the other.",
            )
        )
    out.append(
        Section(
            "Files",
            [
                "`table1.csv`, `table2.csv`, `example.csv`, `peak_table.csv`, `fig2.csv`, "
                + ("`fig3a.csv`, `fig3b.csv`, `fig3c.csv`, " if res.fig3 else "")
                + "`fig4.csv`, `random.csv`, `summary.csv`"
                + (", and the figures in `figures/`." if figures else ".")
            ],
        )
    )
    return out


def write_report(
    res: PaperResults,
    secs: Sequence[Section],
    out: Path,
    figures: Sequence[Path] = (),
    command: str = "beamequip paper --out DIR",
) -> Path:
    """``report.md`` in ``out``: the preamble, the sections and the figures as Markdown."""
    figs = {}
    for p in figures:
        rel = p.relative_to(out) if p.is_relative_to(out) else p
        figs[p.stem] = rel.as_posix()
    body = render_markdown(list(secs) + _closing(res, bool(figures)), figs)
    path = out / "report.md"
    path.write_text(_preamble(res, command) + "\n" + body, encoding="utf-8")
    return path


_TABLE_COLS = (
    "position",
    "x_over_L",
    "gamma",
    "mode",
    "tuned",
    "exact_frequency",
    "perturbation_frequency",
    "relative_error",
    "shape_error",
    "paper_frequency",
    "paper_relative_error",
    "paper_shape_error",
)


def write_csvs(res: PaperResults, out: Path) -> list[Path]:
    """Every table and every figure's data as CSV files in ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    files = []
    for name, rows in (("table1", res.table1), ("table2", res.table2)):
        files.append(
            write_csv(out / f"{name}.csv", _TABLE_COLS, ([r[c] for c in _TABLE_COLS] for r in rows))
        )
    files.append(
        write_csv(
            out / "example.csv",
            [
                "gamma",
                "omega_1",
                "omega_2",
                "omega_3",
                "t_end",
                "newmark_peak",
                "exact_peak",
                "newmark_relative_error",
            ],
            (
                [
                    r["gamma"],
                    *r["frequencies"][:3],
                    r["t_end"],
                    r["newmark_peak"],
                    r["exact_peak"],
                    r["newmark_error"],
                ]
                for r in res.example
            ),
        )
    )
    files.append(
        write_csv(
            out / "peak_table.csv",
            [
                "gamma",
                "alpha",
                "formula",
                "estimate",
                "envelope",
                "bound",
                "exact",
                "relative_error",
                "envelope_error",
            ],
            (
                [
                    r["gamma"],
                    r["alpha"],
                    r["formula"],
                    r["estimate"],
                    r["envelope"],
                    r["bound"],
                    r["exact"],
                    r["relative_error"],
                    r["envelope_error"],
                ]
                for r in res.peaks
            ),
        )
    )
    f2 = res.fig2
    cols = [(ig, ix) for ig in range(len(f2["gamma"])) for ix in range(len(f2["xi"]))]
    files.append(
        write_csv(
            out / "fig2.csv",
            ["alpha"]
            + [f"rho_over_theta_gamma{f2['gamma'][ig]:g}_xi{f2['xi'][ix]:g}" for ig, ix in cols],
            (
                [a] + [f2["rho_over_theta"][ig, ix, k] for ig, ix in cols]
                for k, a in enumerate(f2["alpha"])
            ),
        )
    )
    for letter, d in res.fig3.items():
        files.append(
            write_csv(
                out / f"fig3{letter}.csv",
                [
                    "gamma",
                    "damping_ratio",
                    "alpha",
                    "formula",
                    "estimate",
                    "envelope",
                    "exact",
                    "relative_error",
                    "envelope_error",
                ],
                (
                    [d["gamma"], d["damping_ratio"], a, f, e, v, x, r, ve]
                    for a, f, e, v, x, r, ve in zip(
                        d["alpha"],
                        d["formula"],
                        d["estimate"],
                        d["envelope"],
                        d["exact"],
                        d["relative_error"],
                        d["envelope_error"],
                        strict=True,
                    )
                ),
            )
        )
    f4 = res.fig4
    files.append(
        write_csv(
            out / "fig4.csv",
            ["t", "exact", "closed_form"],
            zip(f4["t"], f4["exact"], f4["closed_form"], strict=True),
        )
    )
    random_cols = [
        "system",
        "item",
        "kind",
        "description",
        "exact",
        "spectrum",
        "formula",
        "envelope",
        "bound",
        "spectrum_error",
        "envelope_error",
        "bound_ratio",
    ]
    files.append(
        write_csv(
            out / "random.csv", random_cols, ([r[c] for c in random_cols] for r in res.random)
        )
    )
    files.append(
        write_csv(out / "summary.csv", ["quantity", "largest_error", "where"], summary_rows(res))
    )
    return files


def write_figures(res: PaperResults, figdir: Path) -> list[Path]:
    """PNG figures (Figs. 2, 3a–c, 4, mode shapes, the pulse's spectrum) in ``figdir``.

    Raises ImportError when matplotlib is missing.
    """
    from . import plot

    plot.pyplot()  # ImportError first, before anything is written
    figdir.mkdir(parents=True, exist_ok=True)
    files = [plot.save(plot.fig2(res.fig2, claim=FIG2_CLAIM), figdir / "fig2.png")]
    for letter, d in res.fig3.items():
        fig = plot.peak_vs_detuning(
            d,
            units="in/lb",
            title=(
                f"Fig. 3{letter}: peak |u| of the item at L/4 vs detuning "
                f"(γ = {d['gamma']:g}, ξ = {d['damping_ratio']:g})"
            ),
        )
        files.append(plot.save(fig, figdir / f"fig3{letter}.png"))
    files.append(plot.save(plot.fig4(res.fig4, units="in/lb"), figdir / "fig4.png"))
    if res.random:
        files.append(
            plot.save(
                plot.estimate_errors(
                    [r["spectrum_error"] for r in res.random],
                    [r["envelope_error"] for r in res.random],
                    title=f"estimate/exact − 1 over {len(res.random)} items of random realistic "
                    "systems",
                ),
                figdir / "random_errors.png",
            )
        )
    s = paper.system(mass_ratio=0.01)
    files.append(
        plot.save(
            plot.mode_shapes(
                s,
                which=[1, 2, 3, 4],
                item_names=["item (L/4, tuned to mode 1, γ = 0.01)"],
                units="in",
                title="exact modes of the paper's system (γ = 0.01, α = 0)",
            ),
            figdir / "modes.png",
        )
    )
    files.append(
        plot.save(
            plot.paper_spectrum(
                paper.load(), paper.DAMPING_RATIO, float(paper.beam().frequencies(1)[0])
            ),
            figdir / "spectrum.png",
        )
    )
    return files


def run(
    dt: float = 1e-4,
    quick: bool = False,
    out: str | Path | None = None,
    threads: int | None = None,
    progress: bool = False,
    log: Callable[[str], None] | None = None,
) -> PaperReport:
    """The paper's example: compute every table and check; with ``out``, also the Fig. 3
    sweeps (61 detunings per panel, 13 when ``quick``), the CSV files, the figures (when
    matplotlib is installed) and ``report.md`` in that directory.

    Raises
    ------
    OSError
        ``out`` cannot be created or written.
    """
    res = collect(dt=dt, quick=quick)
    if out is None:
        return PaperReport(res, sections(res))
    outdir = Path(out)
    outdir.mkdir(parents=True, exist_ok=True)
    collect_fig3(res, progress=progress, threads=threads, log=log)
    secs = sections(res)
    report = PaperReport(res, secs)
    report.written += write_csvs(res, outdir)
    figures: list[Path] = []
    try:
        figures = write_figures(res, outdir / "figures")
    except ImportError as exc:
        report.figures_skipped = f"figures skipped: {exc}"
    report.written += figures
    report.written.append(
        write_report(
            res,
            secs,
            outdir,
            figures,
            command="beamequip paper --out DIR" + (" --quick" if quick else ""),
        )
    )
    return report
