"""The validation report of the paper's example: what ``beamequip paper`` prints and writes.

:func:`collect` computes everything (:mod:`beamequip.paper`); :func:`text_sections` and
:func:`summary_rows` give the printed tables; :func:`write_csvs`, :func:`write_figures` and
:func:`write_report` write the CSV files, the PNG figures and ``report.md`` (every estimate
beside the exact value and its error). ``docs/validation.md`` is a committed copy of that
report.
"""

from __future__ import annotations

import csv
import math
import time
import unicodedata
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Iterable, Sequence

import numpy as np

from . import paper

__all__ = [
    "FIG3_PANELS",
    "PaperResults",
    "collect",
    "collect_fig3",
    "fmt_err",
    "fmt_signed",
    "summary_rows",
    "text_sections",
    "text_table",
    "write_csvs",
    "write_figures",
    "write_report",
]

FIG3_PANELS: dict[str, float] = {"a": 0.001, "b": 0.01, "c": 0.1}
"""Fig. 3 panel letter → mass ratio γ."""

N_ALPHA_FULL = 61
N_ALPHA_QUICK = 13
FIG2_CLAIM = 0.04


def fmt_err(e: float | None) -> str:
    """A relative error as a signed percentage with 3 significant digits."""
    if e is None or not math.isfinite(e):
        return "n/a"
    return f"{100.0 * e:+.3g}%"


def fmt_signed(v: float, spec: str = "g") -> str:
    """A signed number ("+0.1", "-0.1"), with zero written as "0"."""
    return "0" if v == 0 else format(v, "+" + spec)


def text_table(headers: Sequence[str], rows: Iterable[Sequence[Any]],
               align: str | None = None, indent: str = "") -> str:
    """A plain-text table; ``align`` one character per column ('l' or 'r', default right)."""
    rows = [[str(c) for c in r] for r in rows]
    widths = [max([_width(h)] + [_width(r[k]) for r in rows]) for k, h in enumerate(headers)]
    al = align or "r" * len(headers)

    def pad(c: str, w: int, a: str) -> str:
        fill = " " * (w - _width(c))
        return c + fill if a == "l" else fill + c

    def line(cells: Sequence[str]) -> str:
        return indent + "  ".join(pad(c, w, a) for c, w, a in zip(cells, widths, al)).rstrip()

    out = [line(headers), indent + "  ".join("-" * w for w in widths)]
    out += [line(r) for r in rows]
    return "\n".join(out)


def _width(s: str) -> int:
    """Display width: combining marks (the bar of M̄) take no column."""
    return sum(0 if unicodedata.combining(ch) else 1 for ch in s)


def _md_table(headers: Sequence[str], rows: Iterable[Sequence[Any]],
              align: str | None = None) -> str:
    al = align or "r" * len(headers)
    sep = ["---:" if a == "r" else ":---" for a in al]
    out = ["| " + " | ".join(h.replace("|", "\\|") for h in headers) + " |",
           "| " + " | ".join(sep) + " |"]
    out += ["| " + " | ".join(str(c).replace("|", "\\|") for c in r) + " |" for r in rows]
    return "\n".join(out)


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
    fig3: dict[str, dict[str, Any]] = field(default_factory=dict)
    timings: dict[str, float] = field(default_factory=dict)


def collect(dt: float = 1e-4, quick: bool = False) -> PaperResults:
    """Tables 1–2, the example rows (with the exact peak beside Newmark's), the peak table,
    the Fig. 2 check and Fig. 4 (the Fig. 3 sweeps: :func:`collect_fig3`)."""
    timings: dict[str, float] = {}

    def timed(name: str, fn: Callable[[], Any]) -> Any:
        t0 = time.perf_counter()
        out = fn()
        timings[name] = time.perf_counter() - t0
        return out

    t1 = timed("table1", paper.table1)
    t2 = timed("table2", paper.table2)

    def example() -> list[dict[str, Any]]:
        rows = paper.example_rows(dt=dt)
        for r in rows:
            s = paper.system(mass_ratio=r["gamma"])
            ex = float(s.peak_response(paper.load(), method="exact", dt=dt)[0])
            r["exact_peak"] = ex
            r["newmark_error"] = r["newmark_peak"] / ex - 1.0
        return rows

    ex_rows = timed("example", example)
    peaks = timed("peak_table", lambda: paper.peak_table(dt=dt))
    f2 = timed("fig2", paper.fig2_data)
    ig = int(np.argmin(np.abs(np.asarray(f2["gamma"]) - 0.01)))
    ix = int(np.argmin(np.abs(np.asarray(f2["xi"]) - 0.01)))
    r = np.asarray(f2["rho_over_theta"])[ig, ix]
    a = np.asarray(f2["alpha"])
    below = np.abs(a)[r >= FIG2_CLAIM]
    check = {
        "gamma": float(f2["gamma"][ig]),
        "xi": float(f2["xi"][ix]),
        "max": float(f2["max_over_alpha"][ig, ix]),
        "argmax": float(abs(f2["argmax_alpha"][ig, ix])),
        "claim": FIG2_CLAIM,
        "above_from": float(below.min()) if below.size else math.nan,
        "above_to": float(below.max()) if below.size else math.nan,
    }
    check["excess"] = check["max"] / FIG2_CLAIM - 1.0

    def fig4() -> dict[str, Any]:
        d = paper.fig4_data(dt=dt)
        ex = np.asarray(d["exact"])
        cf = np.asarray(d["closed_form"])
        d["exact_peak"] = float(np.max(np.abs(ex)))
        d["closed_form_peak"] = float(np.max(np.abs(cf)))
        d["closed_form_peak_error"] = d["closed_form_peak"] / d["exact_peak"] - 1.0
        d["closed_form_max_difference"] = float(np.max(np.abs(cf - ex))) / d["exact_peak"]
        m = d["beat_period_measured"]
        d["beat_period_error"] = (d["beat_period_predicted"] / m - 1.0) if m else math.nan
        return d

    f4 = timed("fig4", fig4)
    return PaperResults(dt, quick, t1, t2, ex_rows, peaks, f2, check, f4, {}, timings)


def collect_fig3(res: PaperResults, n_alpha: int | None = None, progress: bool = False,
                 threads: int | None = None,
                 log: Callable[[str], None] | None = None) -> dict[str, dict[str, Any]]:
    """Figs. 3a–c: estimate and exact peak over α ∈ [−0.3, 0.3] (61 points, 13 when quick)."""
    n = n_alpha or (N_ALPHA_QUICK if res.quick else N_ALPHA_FULL)
    alphas = np.linspace(-0.3, 0.3, n)
    for letter, gamma in FIG3_PANELS.items():
        t0 = time.perf_counter()
        d = paper.fig3_data(gamma, detuning=alphas, dt=res.dt, threads=threads,
                            progress=progress)
        res.timings[f"fig3{letter}"] = time.perf_counter() - t0
        res.fig3[letter] = d
        if log is not None:
            log(f"Fig. 3{letter} (γ = {gamma:g}): {n} detunings in "
                f"{res.timings[f'fig3{letter}']:.2f} s")
    return res.fig3


# ----------------------------------------------------------------------- summaries
def _fig3_stats(d: dict[str, Any]) -> dict[str, Any]:
    a = np.asarray(d["alpha"])
    err = np.asarray(d["relative_error"])
    k = int(np.argmax(np.abs(err)))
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
    }


def _table_extremes(rows: list[dict[str, Any]]) -> tuple[dict[str, Any], dict[str, Any]]:
    f = max(rows, key=lambda r: abs(r["relative_error"]))
    s = max(rows, key=lambda r: r["shape_error"])
    return f, s


def summary_rows(res: PaperResults) -> list[tuple[str, str, str]]:
    """(quantity, largest error, where) for the summary at the end."""
    out: list[tuple[str, str, str]] = []
    for name, rows in (("Table 1", res.table1), ("Table 2", res.table2)):
        f, s = _table_extremes(rows)
        out.append((f"{name}: perturbation frequency vs exact", fmt_err(f["relative_error"]),
                    f"x/L = {f['x_over_L']:.2f}, γ = {f['gamma']:g}, mode {f['mode']}"))
        out.append((f"{name}: mode shape error eᵀM̄e", f"{s['shape_error']:.3g}",
                    f"x/L = {s['x_over_L']:.2f}, γ = {s['gamma']:g}, mode {s['mode']}"))
    n = max(res.example, key=lambda r: abs(r["newmark_error"]))
    out.append(("Newmark peak vs exact (dt = %g s)" % res.dt, fmt_err(n["newmark_error"]),
                f"γ = {n['gamma']:g}, α = 0"))
    p = max(res.peaks, key=lambda r: abs(r["relative_error"]))
    out.append((f"peak estimate vs exact ({len(res.peaks)} points)", fmt_err(p["relative_error"]),
                f"γ = {p['gamma']:g}, α = {fmt_signed(p['alpha'])} ({p['formula']})"))
    for letter, d in res.fig3.items():
        st = _fig3_stats(d)
        out.append((f"Fig. 3{letter}: estimate vs exact over α ({st['n']} points)",
                    fmt_err(st["max_error"]),
                    f"γ = {d['gamma']:g}, α = {fmt_signed(st['alpha_at_max'], '.3g')} ({st['formula_at_max']})"))
    c = res.fig2_check
    out.append(("Fig. 2: max ρ/θ vs the paper's 0.04", f"{c['max']:.4f} ({fmt_err(c['excess'])})",
                f"γ = ξ = 0.01, |α| = {c['argmax']:.4g}"))
    f4 = res.fig4
    out.append(("Fig. 4: beat period 2π/(θΩ) vs measured", fmt_err(f4["beat_period_error"]),
                f"{f4['beat_period_predicted']:.4g} s vs {f4['beat_period_measured']:.4g} s"))
    out.append(("Fig. 4: closed-form peak vs exact", fmt_err(f4["closed_form_peak_error"]),
                "α = 0, γ = 0.01, ξ = 0.05"))
    return out


def text_sections(res: PaperResults) -> list[tuple[str, str]]:
    """The printed report: (heading, body) pairs in order."""
    secs: list[tuple[str, str]] = []
    secs.append(("Table 1: one item tuned to beam mode 1 (α = 0, 10 modes); "
                 "perturbation (§3.1) vs exact",
                 paper.format_table(res.table1, "").lstrip("\n")))
    secs.append(("Table 2: one item tuned to beam mode 3",
                 paper.format_table(res.table2, "").lstrip("\n")))
    rows = []
    for r in res.example:
        w = r["frequencies"]
        rows.append([f"{r['gamma']:g}", f"{w[0]:.3f}", f"{w[1]:.3f}", f"{w[2]:.3f}",
                     f"{r['t_end']:.3f}", f"{r['newmark_peak']:.6e}", f"{r['exact_peak']:.6e}",
                     fmt_err(r["newmark_error"])])
    secs.append((f"The example: item at L/4 tuned to mode 1, ξ = {paper.DAMPING_RATIO:g}, "
                 f"1 lb × {paper.PULSE_DURATION:g} s pulse at 3L/4, {paper.N_MODES} modes",
                 text_table(["gamma", "ω1 [rad/s]", "ω2 [rad/s]", "ω3 [rad/s]", "t_end [s]",
                             "Newmark peak [in]", "exact peak [in]", "error"], rows)))
    rows = [[f"{r['gamma']:g}", fmt_signed(r['alpha']), r["formula"], f"{r['estimate']:.4e}",
             f"{r['exact']:.4e}", fmt_err(r["relative_error"])] for r in res.peaks]
    secs.append(("Peak estimate (§4) vs exact peak [in per lb]",
                 text_table(["gamma", "alpha", "formula", "estimate", "exact", "error"], rows,
                            "rrlrrr")
                 + "\n(srss = Eq. 4.1.1, tuned = Eq. 4.1.5; exact: state space, dt = "
                 + f"{res.dt:g} s)"))
    c = res.fig2_check
    secs.append(("Fig. 2: ρ/θ of the damped tuned pair (Eqs. 3.2.12–3.2.13)",
                 f"at γ = ξ = 0.01: max over α = {c['max']:.4f} at |α| = {c['argmax']:.4g}; "
                 f"the paper says < {c['claim']:g} ({fmt_err(c['excess'])} above it)\n"
                 f"ρ/θ >= {c['claim']:g} for {c['above_from']:.4g} <= |α| <= {c['above_to']:.4g}"))
    f4 = res.fig4
    secs.append(("Fig. 4: damped beat of the tuned item (α = 0, γ = 0.01, ξ = 0.05)",
                 text_table(["quantity", "closed form / predicted", "exact / measured", "error"],
                            [["beat period [s]", f"{f4['beat_period_predicted']:.4f}",
                              f"{f4['beat_period_measured']:.4f}",
                              fmt_err(f4["beat_period_error"])],
                             ["peak |u| [in]", f"{f4['closed_form_peak']:.4e}",
                              f"{f4['exact_peak']:.4e}", fmt_err(f4["closed_form_peak_error"])]],
                            "lrrr")
                 + f"\n(predicted: 2π/(θΩ), θ = {f4['theta']:.4g}; the paper: about 0.5 s.)"
                   f"\n(largest |closed form − exact| over the 2 s history: "
                   f"{100 * f4['closed_form_max_difference']:.3g}% of the peak, a phase drift)"))
    if res.fig3:
        rows = []
        for letter, d in res.fig3.items():
            st = _fig3_stats(d)
            rows.append([f"3{letter}", f"{d['gamma']:g}", str(st["n"]),
                         f"{fmt_err(st['max_error'])} at α = {fmt_signed(st['alpha_at_max'], '.3g')} "
                         f"({st['formula_at_max']})",
                         fmt_err(st["error_at_zero"]),
                         f"{fmt_err(st['near_min'])} … {fmt_err(st['near_max'])}",
                         f"{st['n_below']}/{st['n']}"])
        secs.append(("Fig. 3: peak estimate vs exact over α ∈ [−0.3, 0.3] (ξ = 0.001)",
                     text_table(["fig", "gamma", "points", "largest error", "at α = 0",
                                 "|α| <= 0.05", "below exact"], rows, "rrrlrlr")))
    return secs


# --------------------------------------------------------------------------- files
def _g(v: Any) -> Any:
    if isinstance(v, (float, np.floating)):
        return f"{float(v):.10g}"
    if isinstance(v, (bool, np.bool_)):
        return int(bool(v))
    return v


def _write_csv(path: Path, header: Sequence[str], rows: Iterable[Sequence[Any]]) -> Path:
    with open(path, "w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        for r in rows:
            w.writerow([_g(v) for v in r])
    return path


_TABLE_COLS = ("position", "x_over_L", "gamma", "mode", "tuned", "exact_frequency",
               "perturbation_frequency", "relative_error", "shape_error", "paper_frequency",
               "paper_relative_error", "paper_shape_error")


def write_csvs(res: PaperResults, out: Path) -> list[Path]:
    """Every table and every figure's data as CSV files in ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    files = []
    for name, rows in (("table1", res.table1), ("table2", res.table2)):
        files.append(_write_csv(out / f"{name}.csv", _TABLE_COLS,
                                ([r[c] for c in _TABLE_COLS] for r in rows)))
    files.append(_write_csv(
        out / "example.csv",
        ["gamma", "omega_1", "omega_2", "omega_3", "t_end", "newmark_peak", "exact_peak",
         "newmark_relative_error"],
        ([r["gamma"], *r["frequencies"][:3], r["t_end"], r["newmark_peak"], r["exact_peak"],
          r["newmark_error"]] for r in res.example)))
    files.append(_write_csv(
        out / "peak_table.csv", ["gamma", "alpha", "formula", "estimate", "exact", "relative_error"],
        ([r["gamma"], r["alpha"], r["formula"], r["estimate"], r["exact"], r["relative_error"]]
         for r in res.peaks)))
    f2 = res.fig2
    cols = [(ig, ix) for ig in range(len(f2["gamma"])) for ix in range(len(f2["xi"]))]
    files.append(_write_csv(
        out / "fig2.csv",
        ["alpha"] + [f"rho_over_theta_gamma{f2['gamma'][ig]:g}_xi{f2['xi'][ix]:g}"
                     for ig, ix in cols],
        ([a] + [f2["rho_over_theta"][ig, ix, k] for ig, ix in cols]
         for k, a in enumerate(f2["alpha"]))))
    for letter, d in res.fig3.items():
        files.append(_write_csv(
            out / f"fig3{letter}.csv",
            ["gamma", "damping_ratio", "alpha", "formula", "estimate", "exact", "relative_error"],
            ([d["gamma"], d["damping_ratio"], a, f, e, x, r] for a, f, e, x, r in
             zip(d["alpha"], d["formula"], d["estimate"], d["exact"], d["relative_error"]))))
    f4 = res.fig4
    files.append(_write_csv(out / "fig4.csv", ["t", "exact", "closed_form"],
                            zip(f4["t"], f4["exact"], f4["closed_form"])))
    files.append(_write_csv(out / "summary.csv", ["quantity", "largest_error", "where"],
                            summary_rows(res)))
    return files


def write_figures(res: PaperResults, figdir: Path) -> list[Path]:
    """PNG figures (Figs. 2, 3a–c, 4, mode shapes, the pulse's spectrum) in ``figdir``.

    Raises ImportError when matplotlib is missing.
    """
    from . import plot
    import beamequip as be

    plot.pyplot()  # ImportError first, before anything is written
    figdir.mkdir(parents=True, exist_ok=True)
    files = [plot.save(plot.fig2(res.fig2, claim=FIG2_CLAIM), figdir / "fig2.png")]
    for letter, d in res.fig3.items():
        fig = plot.peak_vs_detuning(d, units="in/lb", title=(
            f"Fig. 3{letter}: peak |u| of the item at L/4 vs detuning "
            f"(γ = {d['gamma']:g}, ξ = {d['damping_ratio']:g})"))
        files.append(plot.save(fig, figdir / f"fig3{letter}.png"))
    files.append(plot.save(plot.fig4(res.fig4, units="in/lb"), figdir / "fig4.png"))
    s = paper.system(mass_ratio=0.01)
    files.append(plot.save(plot.mode_shapes(
        s, which=[1, 2, 3, 4], item_names=["item (L/4, tuned to mode 1, γ = 0.01)"],
        units="in", title="exact modes of the paper's system (γ = 0.01, α = 0)"),
        figdir / "modes.png"))
    w = np.linspace(20.0, 1500.0, 1000)
    ld = paper.load()
    specs = [be.response_spectrum(ld, w, 0.001), be.response_spectrum(ld, w, 0.0005, residual=True)]
    W1 = float(paper.beam().frequencies(1)[0])
    files.append(plot.save(plot.response_spectrum(
        specs, quantity="SD", units="in", marks={"Ω₁": W1, "Ω₂": 4 * W1}, logy=True,
        labels=["whole history, ξ = 0.001", "residual (free vibration after the pulse), ξ = 0.0005"],
        title=f"S_D of x'' + 2ξωx' + ω²x = p(t), p: the 1 lb × {paper.PULSE_DURATION:g} s pulse "
              "(unit mass)"),
        figdir / "spectrum.png"))
    return files


def _f(v: float, spec: str = ".6g") -> str:
    return format(v, spec)


def write_report(res: PaperResults, out: Path, figures: Sequence[Path] = (),
                 command: str = "beamequip paper --out DIR") -> Path:
    """``report.md`` in ``out``: every number beside the exact value and its error."""
    import beamequip as be

    figs = {p.stem: p for p in figures}

    def img(stem: str, alt: str) -> str:
        if stem not in figs:
            return ""
        rel = figs[stem].relative_to(out) if figs[stem].is_relative_to(out) else figs[stem]
        return f"\n![{alt}]({rel.as_posix()})\n"

    L: list[str] = []
    L.append("# Validation: the paper's numerical example (§5)\n")
    L.append(f"Generated by `{command}` (beamequip {be.__version__}). Every estimate stands "
             "beside the exact value it approximates and its relative error "
             "(estimate/exact − 1). The data of every table and figure are in the CSV files "
             "that command writes beside report.md.\n")
    W1 = float(paper.beam().frequencies(1)[0])
    L.append(f"**System.** Simply supported beam, EI = {paper.EI:g} lb·in², "
             f"ρA = {paper.RHOA:g} lb·s²/in², L = {paper.L:g} in (Ω₁ = {W1:.5g} rad/s, "
             f"T₁ = {2 * math.pi / W1:.4g} s; consistent imperial units, see "
             "`beamequip.paper`). One item, tuned to a beam mode with effective mass ratio "
             "γ = 2m/(ρAL)·sin²(lπx/L) and detuning α = (ω − Ω_l)/Ω. Load: a rectangular pulse "
             f"of 1 lb and {paper.PULSE_DURATION:g} s at 3L/4 (responses are per lb). Exact "
             f"values: the generalized eigenproblem (modes) and exact state-space propagation "
             f"sampled every {res.dt:g} s (peaks).\n")

    L.append("## Summary: largest errors\n")
    L.append(_md_table(["quantity", "largest error", "where"], summary_rows(res), "lrl") + "\n")

    def table_md(rows: list[dict[str, Any]]) -> str:
        return _md_table(
            ["x/L", "γ", "mode", "tuned", "exact ω [rad/s]", "perturbation ω [rad/s]", "error",
             "eᵀM̄e"],
            [[f"{r['x_over_L']:.2f}", f"{r['gamma']:g}", r["mode"], "yes" if r["tuned"] else "",
              f"{r['exact_frequency']:.4f}", f"{r['perturbation_frequency']:.4f}",
              fmt_err(r["relative_error"]), f"{r['shape_error']:.2e}"] for r in rows])

    L.append("## Table 1: item tuned to beam mode 1\n")
    L.append("One item exactly tuned (α = 0) to mode 1 at L/4 and L/2; 10 beam modes. "
             "Perturbation frequencies (§2.1, §3.1) against the exact ones; eᵀM̄e is the "
             "mode-shape error (e = exact − perturbation shape, both mass-normalized). "
             "The paper's own Eqs. 3.1.3–3.1.4 give the same frequencies as the perturbation "
             "solution for the tuned pair; `table1.csv` also has the paper's unnormalized "
             "shape error.\n")
    L.append(table_md(res.table1) + "\n")
    L.append("## Table 2: item tuned to beam mode 3\n")
    L.append(table_md(res.table2) + "\n")

    L.append("## The example: frequencies and Newmark peak\n")
    L.append(f"Item at L/4 tuned to mode 1, ξ = {paper.DAMPING_RATIO:g}, {paper.N_MODES} modes. "
             "Exact frequencies of the first three modes; the peak of the average-acceleration "
             f"Newmark solution (dt = {res.dt:g} s) against the exact state-space peak on the "
             "same grid over `System.default_t_end`.\n")
    L.append(_md_table(
        ["γ", "ω₁ [rad/s]", "ω₂ [rad/s]", "ω₃ [rad/s]", "window [s]", "Newmark peak [in]",
         "exact peak [in]", "error"],
        [[f"{r['gamma']:g}", f"{r['frequencies'][0]:.3f}", f"{r['frequencies'][1]:.3f}",
          f"{r['frequencies'][2]:.3f}", f"{r['t_end']:.3f}", f"{r['newmark_peak']:.6e}",
          f"{r['exact_peak']:.6e}", fmt_err(r["newmark_error"])] for r in res.example]) + "\n")

    L.append("## Peak estimates (§4) against the exact peak\n")
    L.append("`System.peak_estimate`: SRSS (Eq. 4.1.1) for a detuned item, the tuned formula "
             "(Eq. 4.1.5) when the item and mode 1 form a tuned pair (|α| ≤ 3γ^½).\n")
    L.append(_md_table(["γ", "α", "formula", "estimate [in]", "exact [in]", "error"],
                       [[f"{r['gamma']:g}", fmt_signed(r['alpha']), r["formula"],
                         f"{r['estimate']:.4e}", f"{r['exact']:.4e}",
                         fmt_err(r["relative_error"])] for r in res.peaks], "rrlrrr") + "\n")

    c = res.fig2_check
    f2 = res.fig2
    L.append("## Fig. 2: ρ/θ of the damped tuned pair\n")
    L.append(f"ρ/θ from Eqs. 3.2.12–3.2.13 (corrected, `docs/derivation.md` Part II §6). The paper "
             f"claims ρ/θ < {c['claim']:g} at γ = ξ = 0.01; the maximum over α is "
             f"**{c['max']:.4f}** at |α| = {c['argmax']:.4g} ({fmt_err(c['excess'])} above the "
             f"claim), and ρ/θ ≥ {c['claim']:g} for {c['above_from']:.4g} ≤ |α| ≤ "
             f"{c['above_to']:.4g}. Maximum over α ∈ [−0.5, 0.5] for each (γ, ξ):\n")
    L.append(_md_table(["γ \\ ξ"] + [f"{x:g}" for x in f2["xi"]],
                       [[f"{g:g}"] + [("∞" if not math.isfinite(v) else f"{v:.4f}")
                                      for v in f2["max_over_alpha"][ig]]
                        for ig, g in enumerate(f2["gamma"])]) + "\n")
    L.append("(∞: θ = 0 at some α, an overdamped pair.)\n")
    L.append(img("fig2", "Fig. 2: rho/theta against alpha"))

    if res.fig3:
        L.append("## Fig. 3: peak against detuning\n")
        L.append("Item at L/4 tuned to mode 1 (ξ = 0.001), α ∈ [−0.3, 0.3]. The estimate of §4 "
                 "against the exact peak; the CSV files have every point, the tables below the "
                 "points at multiples of 0.05.\n")
        rows = []
        for letter, d in res.fig3.items():
            st = _fig3_stats(d)
            rows.append([f"3{letter}", f"{d['gamma']:g}", st["n"],
                         f"{fmt_err(st['max_error'])} (α = {fmt_signed(st['alpha_at_max'], '.3g')}, "
                         f"{st['formula_at_max']})", fmt_err(st["error_at_zero"]),
                         f"{fmt_err(st['near_min'])} … {fmt_err(st['near_max'])}",
                         f"{st['n_below']}/{st['n']}"])
        L.append(_md_table(["fig.", "γ", "points", "largest error", "error at α = 0",
                            "range for |α| ≤ 0.05", "estimate below exact"], rows,
                           "rrrlrlr") + "\n")
        for letter, d in res.fig3.items():
            L.append(f"### Fig. 3{letter}: γ = {d['gamma']:g}\n")
            L.append(img(f"fig3{letter}", f"Fig. 3{letter}"))
            a = np.asarray(d["alpha"])
            pick = [k for k in range(a.size) if abs(a[k] / 0.05 - round(a[k] / 0.05)) < 1e-6]
            L.append(_md_table(["α", "formula", "estimate [in]", "exact [in]", "error"],
                               [[fmt_signed(a[k], '.2f'), d["formula"][k], f"{d['estimate'][k]:.4e}",
                                 f"{d['exact'][k]:.4e}", fmt_err(d["relative_error"][k])]
                                for k in pick], "rlrrr") + "\n")

    f4 = res.fig4
    L.append("## Fig. 4: the damped beat of a tuned item\n")
    L.append("α = 0, γ = 0.01, ξ = 0.05: the closed-form history of §3.2 against the exact one. "
             "The beat period is measured as the mean spacing of the envelope's nodes in the "
             "exact history and predicted as 2π/(θΩ) (θ of Eq. 3.2.12); the paper says "
             "about 0.5 s.\n")
    L.append(_md_table(["quantity", "closed form / predicted", "exact / measured", "error"],
                       [["beat period [s]", f"{f4['beat_period_predicted']:.4f}",
                         f"{f4['beat_period_measured']:.4f}", fmt_err(f4["beat_period_error"])],
                        ["peak |u| [in]", f"{f4['closed_form_peak']:.4e}",
                         f"{f4['exact_peak']:.4e}", fmt_err(f4["closed_form_peak_error"])]],
                       "lrrr") + "\n")
    L.append(f"Largest |closed form − exact| over the 2 s history: "
             f"{100 * f4['closed_form_max_difference']:.3g}% of the exact peak (a phase drift "
             "over the long beat; `docs/derivation.md` Part III §4).\n")
    L.append(img("fig4", "Fig. 4: beat"))
    if "modes" in figs or "spectrum" in figs:
        L.append("## Mode shapes and the pulse's spectrum\n")
        L.append("The first four exact modes of the example at γ = 0.01, α = 0: the beam "
                 "deflection scaled to 1 and the item's displacement u beside it (u/y is its "
                 "ratio to the beam's deflection under the item). Modes 1 and 2 are the tuned "
                 "pair: the item moves about ten times as much as the beam, in phase in one mode "
                 "and against it in the other.\n")
        L.append(img("modes", "mode shapes"))
        L.append("The displacement spectrum of the pulse: the whole-history S_D, and the residual "
                 "spectrum (the free vibration after the pulse) at ξ/2 that the tuned estimate "
                 "(Eq. 4.1.5) reads at Ω. Its notches at Ωt_d = 2πk (ω ≈ 126 k rad/s) are where "
                 "the tuned estimate of Fig. 3 undershoots (α = −0.3 puts Ω near the first).\n")
        L.append(img("spectrum", "response spectrum"))
    L.append("## Files\n")
    L.append("`table1.csv`, `table2.csv`, `example.csv`, `peak_table.csv`, `fig2.csv`, "
             + ("`fig3a.csv`, `fig3b.csv`, `fig3c.csv`, " if res.fig3 else "")
             + "`fig4.csv`, `summary.csv`"
             + (", and the figures in `figures/`." if figs else ".") + "\n")
    path = out / "report.md"
    path.write_text("\n".join(s for s in L if s) .replace("\n\n\n", "\n\n"), encoding="utf-8")
    return path
