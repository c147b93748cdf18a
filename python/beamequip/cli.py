"""The ``beamequip`` command line (also ``python -m beamequip``).

Commands::

    beamequip paper [--out DIR] [--quick]       the paper's example: tables, figures, report.md
    beamequip modes SYSTEM.toml [--method exact|perturbation|both] [--csv FILE]
    beamequip respond SYSTEM.toml [--method newmark|exact|closed_form] [--csv FILE] [--plot PNG]
    beamequip peak SYSTEM.toml [--csv FILE]
    beamequip sweep SYSTEM.toml --mass-ratio ... --detuning ... [--csv FILE]

SYSTEM.toml is the input format of ``docs/toml.md``. Every error is one line
``beamequip: error: <file>: <key>: <what>`` on stderr with exit status 2.
"""

from __future__ import annotations

import argparse
import csv
import math
import os
import sys
import time
import warnings
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np

from .io import PEAK_METHODS, Input, InputError

EXIT_ERROR = 2


class CommandError(Exception):
    """An error to print as ``beamequip: error: <message>`` (exit status 2)."""


# --------------------------------------------------------------------------- helpers
def _read(path: str) -> Input:
    from .io import read_input

    return read_input(path)


def _guard(inp: Input, key: str, fn: Callable[..., Any], *args: Any, **kw: Any) -> Any:
    """Run a computation; a ValueError/NotImplementedError of the core names the file."""
    try:
        return fn(*args, **kw)
    except (ValueError, NotImplementedError) as exc:
        if isinstance(exc, InputError):
            raise
        raise InputError(inp.path, key, str(exc)) from None


def _open_csv(path: str) -> Any:
    try:
        return open(path, "w", newline="", encoding="utf-8")
    except OSError as exc:
        raise CommandError(f"{path}: cannot write: {exc.strerror or exc}") from None


def _g(v: Any) -> Any:
    if isinstance(v, (float, np.floating)):
        return f"{float(v):.10g}"
    return v


def _write_csv(path: str, header: Sequence[str], rows: Sequence[Sequence[Any]]) -> None:
    with _open_csv(path) as fh:
        w = csv.writer(fh)
        w.writerow(header)
        for r in rows:
            w.writerow([_g(v) for v in r])
    print(f"wrote {path} ({len(rows)} rows)")


def _table(headers: Sequence[str], rows: Sequence[Sequence[Any]], align: str | None = None) -> str:
    from .report import text_table

    return text_table(headers, rows, align, indent="  ")


def _err(e: float) -> str:
    from .report import fmt_err

    return fmt_err(e)


def _signed(v: float, spec: str = "g") -> str:
    from .report import fmt_signed

    return fmt_signed(v, spec)


def _item_label(inp: Input, r: int) -> str:
    name = inp.item_names[r]
    return f"{r + 1} ({name})" if name else str(r + 1)


def _describe(inp: Input) -> str:
    s = inp.system
    b = s.beam
    u = inp.units
    W1 = float(b.frequencies(1)[0])
    lines = [inp.title,
             f"  beam: EI = {b.EI:.6g} {u['EI']}, ρA = {b.rhoA:.6g} {u['rhoA']}, "
             f"L = {b.L:.6g} {u['length']}; Ω1 = {W1:.5g} rad/s ({W1 / (2 * math.pi):.4g} Hz)"
             + (f", beam damping ζ = {s.beam_damping_ratio:g}" if s.beam_damping_ratio else "")]
    for r, e in enumerate(s.equipment):
        lines.append(f"  item {_item_label(inp, r)}: m = {e.mass:.4g} {u['mass']}, "
                     f"f = {e.frequency / (2 * math.pi):.4g} Hz, ξ = {e.damping_ratio:.3g}, "
                     f"x = {e.x:.4g} {u['length']}")
    ld = inp.load
    lines.append(f"  load: {_load_kind(inp)} at x = {ld.x:.4g} {u['length']}, "
                 f"duration {ld.duration:.4g} s, peak {np.max(np.abs(ld.values)):.4g} {u['force']}")
    lines.append(f"  {s.n_modes} beam modes")
    return "\n".join(lines)


def _load_kind(inp: Input) -> str:
    return str(inp.raw.get("load", {}).get("kind", "load")).replace("_", "-")


def _indent(text: str, pad: str = "  ") -> str:
    return "\n".join(pad + line if line else line for line in text.splitlines())


def _progress_wanted(args: argparse.Namespace) -> bool:
    return not getattr(args, "no_progress", False)


# ------------------------------------------------------------------------------ paper
def _cmd_paper(args: argparse.Namespace) -> int:
    from . import paper, report
    import beamequip as be

    t0 = time.perf_counter()
    W1 = float(paper.beam().frequencies(1)[0])
    print(f"beamequip {be.__version__}: the numerical example of the paper (§5)")
    print(f"beam: EI = {paper.EI:g} lb·in², ρA = {paper.RHOA:g} lb·s²/in², L = {paper.L:g} in; "
          f"Ω1 = {W1:.5g} rad/s, T1 = {2 * math.pi / W1:.4g} s")
    print("units: in, lb, s; every response is per lb of load")
    res = report.collect(dt=args.dt, quick=args.quick)
    for head, body in report.text_sections(res):
        print(f"\n== {head}\n{_indent(body)}")
    written: list[Path] = []
    fig_note = ""
    if args.out is not None:
        out = Path(args.out)
        try:
            out.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise CommandError(f"{out}: cannot create the output directory: "
                               f"{exc.strerror or exc}") from None
        n = report.N_ALPHA_QUICK if args.quick else report.N_ALPHA_FULL
        print(f"\n== Fig. 3: estimate vs exact peak over α ∈ [−0.3, 0.3], {n} points per panel")
        report.collect_fig3(res, n_alpha=n, progress=_progress_wanted(args), threads=args.threads,
                            log=lambda s: print("  " + s, flush=True))
        head, body = report.text_sections(res)[-1]
        print(_indent(body))
        try:
            written += report.write_csvs(res, out)
            figures: list[Path] = []
            try:
                figures = report.write_figures(res, out / "figures")
            except ImportError as exc:
                fig_note = f"figures skipped: {exc}"
            written += figures
            written.append(report.write_report(
                res, out, figures, command="beamequip paper --out DIR" +
                (" --quick" if args.quick else "")))
        except OSError as exc:
            raise CommandError(f"{exc.filename or out}: cannot write: "
                               f"{exc.strerror or exc}") from None
    print("\n== Summary: largest errors (estimate/exact − 1)")
    print(_table(["quantity", "largest error", "where"], report.summary_rows(res), "lrl"))
    if written:
        n_csv = sum(p.suffix == ".csv" for p in written)
        n_png = sum(p.suffix == ".png" for p in written)
        if n_png:
            print(f"wrote {n_csv} CSV files, {n_png} figures and report.md to {args.out}")
        else:
            print(f"wrote {n_csv} CSV files and report.md to {args.out}; {fig_note}")
    print(f"done in {time.perf_counter() - t0:.2f} s"
          + ("" if args.out else "; `beamequip paper --out DIR` also writes CSV files, "
                                  "figures and report.md"))
    return 0


# ------------------------------------------------------------------------------ modes
def _character(system: Any, shape: np.ndarray, inp: Input) -> str:
    """Where the mode's kinetic energy sits: the entries of M^{1/2}ψ with >= 10% share."""
    m = system.n_equipment
    w = np.diag(system.M) * shape**2
    w = w / w.sum()
    order = np.argsort(-w)
    parts = []
    for k in order[:3]:
        if w[k] < 0.1 and parts:
            break
        name = (f"item {_item_label(inp, int(k))}" if k < m else f"beam {int(k) - m + 1}")
        parts.append(f"{name} {100 * w[k]:.0f}%")
    return ", ".join(parts)


def _cmd_modes(args: argparse.Namespace) -> int:
    inp = _read(args.system)
    s = inp.system
    tau = inp.analysis.tuning_threshold
    ex = _guard(inp, "analysis", s.modes) if args.method in ("exact", "both") else None
    pt = _guard(inp, "analysis.tuning_threshold", s.modes, method="perturbation",
                tuning_threshold=tau)
    print(_describe(inp))
    n = s.n_dof if args.first is None else min(args.first, s.n_dof)
    main_res = ex if ex is not None else pt
    two_pi = 2 * math.pi
    header = ["mode"]
    rows: list[list[Any]] = []
    csv_rows: list[list[Any]] = []
    if args.method == "both":
        header += ["exact ω [rad/s]", "perturbation ω [rad/s]", "error", "f [Hz]", "T [s]",
                   "kinetic energy (exact)"]
        csv_head = ["mode", "omega_exact", "f_exact_hz", "period_exact", "omega_perturbation",
                    "f_perturbation_hz", "period_perturbation", "relative_error", "character"]
    else:
        header += ["ω [rad/s]", "f [Hz]", "T [s]", "kinetic energy"]
        csv_head = ["mode", "omega", "f_hz", "period", "character"]
    for j in range(n):
        w = float(main_res.frequencies[j])
        ch = _character(s, main_res.shapes[:, j], inp)
        if args.method == "both":
            wp = float(pt.frequencies[j])
            rows.append([j + 1, f"{w:.6g}", f"{wp:.6g}", _err(wp / w - 1), f"{w / two_pi:.5g}",
                         f"{two_pi / w:.5g}", ch])
            csv_rows.append([j + 1, w, w / two_pi, two_pi / w, wp, wp / two_pi, two_pi / wp,
                             wp / w - 1, ch])
        else:
            rows.append([j + 1, f"{w:.6g}", f"{w / two_pi:.5g}", f"{two_pi / w:.5g}", ch])
            csv_rows.append([j + 1, w, w / two_pi, two_pi / w, ch])
    label = {"exact": "exact (generalized eigenproblem)",
             "perturbation": "first-order perturbation (§2.1, §3.1)",
             "both": "exact and first-order perturbation"}[args.method]
    print(f"\nmodes: {label}" + (f"; first {n} of {s.n_dof}" if n < s.n_dof else ""))
    print(_table(header, rows, "r" * (len(header) - 1) + "l"))
    print(f"\ntuned pairs (|α| <= τ γ^1/2, τ = {tau:g}):")
    if pt.tuned_pairs:
        print(_table(["item", "beam mode", "Ω [rad/s]", "α", "γ", "ζ"],
                     [[_item_label(inp, p.item), p.mode, f"{p.Omega:.6g}", _signed(p.alpha, ".4g"),
                       f"{p.gamma:.4g}", f"{p.zeta:.4g}"] for p in pt.tuned_pairs], "lrrrrr"))
    else:
        print("  none: every item is detuned from every beam mode (Eq. 2.1.5 holds)")
    multi = [c for c in pt.clusters if len(c.items) + len(c.modes) > 2]
    if multi:
        print("clusters solved as one block (more than one tuned pair share an item or a mode):")
        for c in multi:
            print(f"  items {', '.join(_item_label(inp, i) for i in c.items)} with beam modes "
                  f"{', '.join(str(m) for m in c.modes)}")
    if args.csv:
        _write_csv(args.csv, csv_head, csv_rows)
    if args.plot:
        from . import plot

        which = list(range(1, min(n, 6, s.n_dof) + 1))
        try:
            fig = plot.mode_shapes(s, main_res, which=which,
                                   item_names=[nm or f"item {r + 1}"
                                               for r, nm in enumerate(inp.item_names)],
                                   units=inp.units["length"],
                                   title=f"{inp.title}: {main_res.method} modes")
            plot.save(fig, args.plot)
        except ImportError as exc:
            raise CommandError(f"--plot: {exc}") from None
        except OSError as exc:
            raise CommandError(f"{args.plot}: cannot write: {exc.strerror or exc}") from None
        print(f"wrote {args.plot} (modes {which[0]}–{which[-1]})")
    return 0


# ---------------------------------------------------------------------------- respond
def _cmd_respond(args: argparse.Namespace) -> int:
    inp = _read(args.system)
    s, ld, an = inp.system, inp.load, inp.analysis
    t_end = _guard(inp, "analysis.t_end", an.window, s, ld)
    nt = int(math.floor(t_end / an.dt + 1e-9))
    if nt + 1 > 5_000_000:
        raise InputError(inp.path, "analysis.dt",
                         f"{nt + 1} time points (t_end {t_end:.6g} s / dt {an.dt:.6g} s) is too "
                         "many; raise dt or lower t_end")
    t0 = time.perf_counter()
    if args.method == "newmark":
        h = _guard(inp, "analysis", s.newmark, ld, an.dt, t_end)
    else:
        t = np.arange(nt + 1) * an.dt
        h = _guard(inp, "equipment", s.response, ld, t, method=args.method,
                   tuning_threshold=an.tuning_threshold)
    elapsed = time.perf_counter() - t0
    u = np.asarray(h.equipment_displacement)
    rel = np.asarray(h.equipment_relative_displacement)
    t = np.asarray(h.t)
    L = inp.units["length"]
    print(_describe(inp))
    print(f"\nresponse: {args.method}, dt = {an.dt:g} s, t = 0 … {t[-1]:.4g} s "
          f"({t.size} points, {elapsed:.2f} s)"
          + ("" if an.t_end is not None else " — the default window, System.default_t_end"))
    if s.n_equipment == 0:
        print("  no equipment in the file: nothing to report")
    rows = []
    for r, e in enumerate(s.equipment):
        k = int(np.argmax(np.abs(u[:, r])))
        kr = int(np.argmax(np.abs(rel[:, r])))
        rows.append([_item_label(inp, r), f"{e.x:.4g}", f"{abs(u[k, r]):.5e}", f"{t[k]:.4f}",
                     f"{abs(rel[kr, r]):.5e}", f"{t[kr]:.4f}"])
    if rows:
        print(_table(["item", f"x [{L}]", f"peak |u| [{L}]", "at t [s]",
                      f"peak |u − y(x)| [{L}]", "at t [s]"], rows, "lrrrrr"))
        print("  (u: item displacement from the supports; u − y(x): relative to the beam under it)")
    if args.csv:
        head = ["t"] + [f"u_{r + 1}" for r in range(s.n_equipment)] + \
               [f"u_{r + 1}_relative" for r in range(s.n_equipment)]
        _write_csv(args.csv, head, np.column_stack([t, u, rel]).tolist())
    if args.plot:
        from . import plot

        try:
            fig = plot.time_history(h, item_names=[n or f"item {r + 1}" for r, n in
                                                   enumerate(inp.item_names)],
                                    units=L, title=f"{inp.title} ({args.method})")
            plot.save(fig, args.plot)
        except ImportError as exc:
            raise CommandError(f"--plot: {exc}") from None
        except OSError as exc:
            raise CommandError(f"{args.plot}: cannot write: {exc.strerror or exc}") from None
        print(f"wrote {args.plot}")
    return 0


# ------------------------------------------------------------------------------- peak
_FORMULAS = {"srss": "srss (Eq. 4.1.1)", "tuned": "tuned (Eq. 4.1.5)"}


def _cmd_peak(args: argparse.Namespace) -> int:
    inp = _read(args.system)
    s, ld, an = inp.system, inp.load, inp.analysis
    t_end = _guard(inp, "analysis.t_end", an.window, s, ld)
    est_note = ""
    try:
        est: list[Any] | None = s.peak_estimate(ld, tuning_threshold=an.tuning_threshold)
    except NotImplementedError as exc:  # e.g. an item in two tuned pairs: no estimate (§4)
        est, est_note = None, str(exc)
    except ValueError as exc:
        raise InputError(inp.path, "equipment", str(exc)) from None
    t0 = time.perf_counter()
    exact = _guard(inp, "analysis", s.peak_response, ld, method="exact", dt=an.dt, t_end=t_end)
    nm = (_guard(inp, "analysis", s.peak_response, ld, method="newmark", dt=an.dt, t_end=t_end)
          if "newmark" in an.methods else None)
    elapsed = time.perf_counter() - t0
    L = inp.units["length"]
    print(_describe(inp))
    print(f"\npeak |u| of each item [{L}]: estimate from the load's response spectrum (§4) vs "
          f"the exact state-space solution (dt = {an.dt:g} s, 0 … {t_end:.4g} s, {elapsed:.2f} s)")
    head = ["item", "formula", "mode", "α", "γ", "estimate", "exact", "error"]
    if nm is not None:
        head += ["Newmark", "error"]
    rows = []
    csv_rows = []
    for r in range(s.n_equipment):
        ex = float(exact[r])
        if est is None:
            row = [_item_label(inp, r), "n/a", "-", "-", "-", "n/a", f"{ex:.5e}", "n/a"]
            crow = [r + 1, inp.item_names[r], "", "", "", "", "", ex, ""]
        else:
            e = est[r]
            err = e.estimate / ex - 1.0 if ex > 0 else math.nan
            tuned = e.formula == "tuned"
            row = [_item_label(inp, r), _FORMULAS.get(e.formula, e.formula),
                   str(e.mode) if tuned else "-", _signed(e.alpha, ".4g") if tuned else "-",
                   f"{e.gamma:.4g}" if tuned else "-", f"{e.estimate:.5e}", f"{ex:.5e}",
                   _err(err)]
            crow = [r + 1, inp.item_names[r], e.formula, e.mode, e.alpha if tuned else "",
                    e.gamma if tuned else "", e.estimate, ex, err]
        if nm is not None:
            row += [f"{float(nm[r]):.5e}", _err(float(nm[r]) / ex - 1.0 if ex > 0 else math.nan)]
            crow += [float(nm[r])]
        rows.append(row)
        csv_rows.append(crow)
    if rows:
        print(_table(head, rows, "ll" + "r" * (len(head) - 2)))
    else:
        print("  no equipment in the file: nothing to report")
    if est_note:
        print(f"  no estimate: {est_note}")
    print("  srss: Eq. 4.1.1, the SRSS of the item's modal peaks (item detuned from every mode)\n"
          "  tuned: Eq. 4.1.5, the beat of the tuned pair (item, beam mode) with α, γ of §3.1;"
          f" τ = {an.tuning_threshold:g}")
    if args.csv:
        _write_csv(args.csv, ["item", "name", "formula", "mode", "alpha", "gamma", "estimate",
                              "exact", "relative_error"] + (["newmark"] if nm is not None else []),
                   csv_rows)
    return 0


# ------------------------------------------------------------------------------ sweep
def _values(text: str) -> list[float]:
    """``0.001,0.01``, ``start:stop:num`` (numpy.linspace) or a mix of both."""
    out: list[float] = []
    for part in text.split(","):
        part = part.strip()
        if not part:
            raise argparse.ArgumentTypeError(f"empty value in {text!r}")
        if ":" in part:
            bits = part.split(":")
            if len(bits) != 3:
                raise argparse.ArgumentTypeError(f"a range is start:stop:num, got {part!r}")
            try:
                a, b = float(bits[0]), float(bits[1])
                n = int(bits[2])
            except ValueError:
                raise argparse.ArgumentTypeError(
                    f"a range is start:stop:num with an integer num, got {part!r}") from None
            if n < 1 or n > 100_000:
                raise argparse.ArgumentTypeError(f"num must be in [1, 100000], got {n}")
            out += [float(v) for v in np.linspace(a, b, n)]
        else:
            try:
                v = float(part)
            except ValueError:
                raise argparse.ArgumentTypeError(f"not a number: {part!r}") from None
            out.append(v)
    if not all(math.isfinite(v) for v in out):
        raise argparse.ArgumentTypeError(f"values must be finite, got {text!r}")
    return out


def _methods(text: str) -> list[str]:
    ms = [m.strip() for m in text.split(",") if m.strip()]
    for m in ms:
        if m not in PEAK_METHODS:
            raise argparse.ArgumentTypeError(
                f"methods are {', '.join(PEAK_METHODS)}; got {m!r}")
    if not ms:
        raise argparse.ArgumentTypeError("give at least one method")
    return list(dict.fromkeys(ms))


_SWEEP_OPTS = {"mass_ratio": "--mass-ratio", "detuning": "--detuning", "x": "--position",
               "position": "--position", "damping_ratio": "--damping-ratio", "mode": "--mode",
               "item": "--item", "threads": "--threads", "methods": "--methods"}


def _cmd_sweep(args: argparse.Namespace) -> int:
    from ._sweep import sweep

    inp = _read(args.system)
    s, ld, an = inp.system, inp.load, inp.analysis
    m = s.n_equipment
    if m == 0:
        raise InputError(inp.path, "equipment", "a sweep needs at least one [[equipment]] item")
    if not 1 <= args.item <= m:
        raise CommandError(f"--item: must be in 1..{m} (the items of {inp.path}), got {args.item}")
    if args.mode is not None and args.mode < 1:
        raise CommandError(f"--mode: must be >= 1, got {args.mode}")
    methods = args.methods or list(an.methods)
    sizes = [len(v) if v is not None else 1 for v in
             (args.mass_ratio, args.detuning, args.position, args.damping_ratio)]
    total = int(np.prod(sizes))
    if total > 1_000_000:
        raise CommandError(f"the grid has {total} configurations; at most 1000000")
    print(_describe(inp))
    print(f"\nsweep of item {_item_label(inp, args.item - 1)}: {total} configurations "
          f"({' × '.join(str(n) for n in sizes)} of γ, α, x, ξ); methods {', '.join(methods)}")
    t0 = time.perf_counter()
    try:
        res = sweep(s, ld, mass_ratio=args.mass_ratio, detuning=args.detuning,
                    position=args.position, damping_ratio=args.damping_ratio, methods=methods,
                    item=args.item - 1, mode=args.mode, threads=args.threads, dt=an.dt,
                    t_end=an.t_end, tuning_threshold=an.tuning_threshold,
                    progress=_progress_wanted(args))
    except (ValueError, NotImplementedError) as exc:
        msg = str(exc)
        head = msg.split(" ", 1)[0].split("[", 1)[0]
        opt = _SWEEP_OPTS.get(head)
        if isinstance(exc, NotImplementedError) and "spectrum" in methods:
            msg += "; --methods exact (or exact,newmark) skips the estimate"
        if opt is None:
            raise InputError(inp.path, f"equipment[{args.item}]", msg) from None
        raise CommandError(f"{opt}: {msg}") from None
    elapsed = time.perf_counter() - t0
    recs = res.records()
    both = "spectrum" in methods and "exact" in methods
    L = inp.units["length"]
    print(f"done in {elapsed:.2f} s on {args.threads or os.cpu_count() or 1} threads")
    head = ["γ", "α", f"x [{L}]", "ξ"] + [f"{mm} [{L}]" for mm in methods] + \
           (["formula"] if "spectrum" in methods else []) + (["error"] if both else [])
    rows = []
    csv_rows = []
    for r in recs:
        row = [f"{r['mass_ratio']:.4g}", _signed(r['detuning'], ".4g"), f"{r['position']:.4g}",
               f"{r['damping_ratio']:.4g}"] + [f"{r[mm]:.4e}" for mm in methods]
        crow = [r["mass_ratio"], r["detuning"], r["position"], r["damping_ratio"]] + \
               [r[mm] for mm in methods]
        if "spectrum" in methods:
            row.append(r["formula"])
            crow.append(r["formula"])
        if both:
            e = r["spectrum"] / r["exact"] - 1.0 if r["exact"] > 0 else math.nan
            row.append(_err(e))
            crow.append(e)
        rows.append(row)
        csv_rows.append(crow)
    limit = 40
    shown = rows if len(rows) <= limit else rows[:limit]
    print(_table(head, shown, "r" * len(head)))
    if len(rows) > limit:
        print(f"  … {len(rows) - limit} more rows" + ("" if args.csv else "; --csv FILE writes all"))
    if both:
        errs = np.array([c[-1] for c in csv_rows], dtype=float)
        k = int(np.nanargmax(np.abs(errs)))
        print(f"largest |estimate/exact − 1|: {_err(errs[k])} at γ = {recs[k]['mass_ratio']:.4g}, "
              f"α = {_signed(recs[k]['detuning'], '.4g')}, x = {recs[k]['position']:.4g}, "
              f"ξ = {recs[k]['damping_ratio']:.4g} ({recs[k]['formula']})")
    if args.csv:
        _write_csv(args.csv, ["mass_ratio", "detuning", "position", "damping_ratio"] + methods +
                   (["formula"] if "spectrum" in methods else []) +
                   (["relative_error"] if both else []), csv_rows)
    return 0


# ----------------------------------------------------------------------------- parser
class _Formatter(argparse.HelpFormatter):
    """Wraps each line of a description separately (blank lines separate paragraphs)."""

    def __init__(self, prog: str) -> None:
        import shutil

        width = min(100, shutil.get_terminal_size((100, 24)).columns - 2)
        super().__init__(prog, max_help_position=30, width=max(width, 60))

    def _fill_text(self, text: str, width: int, indent: str) -> str:
        import textwrap

        return "\n".join(textwrap.fill(line, width, initial_indent=indent,
                                        subsequent_indent=indent + ("  " if line.startswith(
                                            "example") else ""))
                         if line.strip() else "" for line in text.splitlines())


def build_parser() -> argparse.ArgumentParser:
    import beamequip as be

    parser = argparse.ArgumentParser(
        prog="beamequip", formatter_class=_Formatter,
        description="Equipment on a simply supported beam hit by an impact force: modes, time "
                    "histories and peak responses, with the estimates of the paper beside "
                    "exact solutions.",
        epilog="Start with `beamequip paper`. Input files: docs/toml.md; examples/*.toml.\n"
               "`beamequip COMMAND --help` explains each command.")
    parser.add_argument("--version", action="version", version=f"beamequip {be.__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)

    p = sub.add_parser(
        "paper", formatter_class=_Formatter, help="regenerate the paper's numerical example (§5)",
        description="Regenerate the paper's numerical example (§5): Tables 1-2, the example's "
                    "frequencies and peaks, estimate vs exact peaks, the checks of Figs. 2 and 4, "
                    "and a summary of the largest errors. With --out, also the Fig. 3 sweeps, CSV "
                    "files of every table and figure, PNG figures (needs matplotlib) and "
                    "report.md.",
        epilog="example: beamequip paper --out paper-out")
    p.add_argument("--out", metavar="DIR", help="write CSV files, figures/ and report.md to DIR")
    p.add_argument("--quick", action="store_true",
                   help="with --out: Fig. 3 with 13 detunings per panel instead of 61")
    p.add_argument("--dt", type=_positive_float, default=1e-4, metavar="S",
                   help="time step of Newmark and the exact peaks [s] (default 1e-4)")
    p.add_argument("--threads", type=_positive_int, default=None, metavar="N",
                   help="threads for the Fig. 3 sweeps (default: all cores)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=_cmd_paper)

    sysarg = {"metavar": "SYSTEM.toml", "help": "input file (docs/toml.md)"}
    p = sub.add_parser(
        "modes", formatter_class=_Formatter, help="natural frequencies, periods and tuned pairs",
        description="Natural frequencies [rad/s] and [Hz], periods [s] and where each mode's "
                    "kinetic energy sits, then the tuned pairs (item, beam mode) and clusters "
                    "found by the perturbation analysis (§3.1).",
        epilog="example: beamequip modes examples/paper.toml --method both")
    p.add_argument("system", **sysarg)
    p.add_argument("--method", choices=("exact", "perturbation", "both"), default="exact",
                   help="exact eigen-solution, first-order perturbation, or both side by side "
                        "(default exact)")
    p.add_argument("--first", type=_positive_int, metavar="N", help="list only the first N modes")
    p.add_argument("--csv", metavar="FILE", help="write the table to FILE")
    p.add_argument("--plot", metavar="FILE.png",
                   help="plot the shapes of the first modes (up to 6, or --first N) with the "
                        "items marked (needs matplotlib)")
    p.set_defaults(func=_cmd_modes)

    p = sub.add_parser(
        "respond", formatter_class=_Formatter, help="equipment time histories and their peaks",
        description="Time histories of every item's displacement over [0, t_end] at the step "
                    "dt of [analysis] (t_end default: System.default_t_end, the window holding a "
                    "tuned pair's beat maximum); prints the peaks.",
        epilog="example: beamequip respond examples/paper.toml --csv u.csv --plot u.png")
    p.add_argument("system", **sysarg)
    p.add_argument("--method", choices=("newmark", "exact", "closed_form"), default="exact",
                   help="newmark (average acceleration), exact (state space) or closed_form "
                        "(the first-order modal solution of §2.2/§3.2); default exact")
    p.add_argument("--csv", metavar="FILE",
                   help="write t, u_k and u_k_relative (to the beam) of every item k")
    p.add_argument("--plot", metavar="FILE.png", help="plot the histories (needs matplotlib)")
    p.set_defaults(func=_cmd_respond)

    p = sub.add_parser(
        "peak", formatter_class=_Formatter, help="estimated vs exact peak of every item",
        description="Peak displacement of every item: the estimate of §4 from the load's "
                    "response spectrum (SRSS, Eq. 4.1.1, or the tuned-pair Eq. 4.1.5) beside the "
                    "exact state-space peak and the relative error; Newmark too when [analysis] "
                    "methods lists it.",
        epilog="example: beamequip peak examples/steel_floor_si.toml")
    p.add_argument("system", **sysarg)
    p.add_argument("--csv", metavar="FILE", help="write the table to FILE")
    p.set_defaults(func=_cmd_peak)

    p = sub.add_parser(
        "sweep", formatter_class=_Formatter, help="peaks over a grid of one item's parameters",
        description="Peak response of one item over a grid: every combination of the values "
                    "given replaces the item by Equipment.tuned(beam, mode, mass_ratio, position, "
                    "detuning, damping_ratio). An axis left out keeps the item's own value. The "
                    "grid runs on threads in the C++ core, with a progress bar.\n\n"
                    "VALUES: a list 0.001,0.01,0.1 or a range start:stop:num (numpy.linspace), "
                    "or both: 0,0.05:0.3:6",
        epilog="example: beamequip sweep examples/paper.toml --mass-ratio 0.001,0.01,0.1 "
               "--detuning -0.3:0.3:61 --csv fig3.csv")
    p.add_argument("system", **sysarg)
    p.add_argument("--mass-ratio", type=_values, metavar="VALUES",
                   help="effective mass ratios γ against --mode")
    p.add_argument("--detuning", type=_values, metavar="VALUES", help="detunings α (|α| < 2)")
    p.add_argument("--position", type=_values, metavar="VALUES",
                   help="item positions x [length unit of the file]")
    p.add_argument("--damping-ratio", type=_values, metavar="VALUES",
                   help="item damping ratios ξ")
    p.add_argument("--item", type=int, default=1, metavar="K",
                   help="the swept item, counted from 1 in file order (default 1)")
    p.add_argument("--mode", type=int, metavar="L",
                   help="beam mode the item is tuned to (default: the nearest in frequency)")
    p.add_argument("--methods", type=_methods, metavar="LIST",
                   help="peak methods among spectrum,exact,newmark (default [analysis] methods)")
    p.add_argument("--threads", type=_positive_int, metavar="N",
                   help="threads (default: all cores)")
    p.add_argument("--csv", metavar="FILE", help="write one row per configuration to FILE")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=_cmd_sweep)
    return parser


def _positive_float(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not (math.isfinite(v) and v > 0):
        raise argparse.ArgumentTypeError(f"must be positive, got {text}")
    return v


def _positive_int(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {v}")
    return v


_VALUE_OPTIONS = ("--mass-ratio", "--detuning", "--position", "--damping-ratio")


def _join_negative_values(argv: Sequence[str]) -> list[str]:
    """``--detuning -0.3:0.3:61`` → ``--detuning=-0.3:0.3:61`` (argparse would take the value
    for an option because it starts with '-')."""
    out: list[str] = []
    i = 0
    while i < len(argv):
        a = argv[i]
        if (a in _VALUE_OPTIONS and i + 1 < len(argv) and len(argv[i + 1]) > 1
                and argv[i + 1][0] == "-" and (argv[i + 1][1].isdigit() or argv[i + 1][1] == ".")):
            out.append(f"{a}={argv[i + 1]}")
            i += 2
            continue
        out.append(a)
        i += 1
    return out


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status (0 ok, 2 error)."""
    for stream in (sys.stdout, sys.stderr):  # Greek letters on a non-UTF-8 console: no crash
        enc = (getattr(stream, "encoding", None) or "").lower().replace("-", "")
        if enc and enc != "utf8" and hasattr(stream, "reconfigure"):
            try:
                stream.reconfigure(errors="replace")
            except (ValueError, OSError):  # pragma: no cover
                pass
    parser = build_parser()
    args = parser.parse_args(_join_negative_values(sys.argv[1:] if argv is None else list(argv)))
    with warnings.catch_warnings():
        _route_warnings(args)
        return _run(args)


def _route_warnings(args: argparse.Namespace) -> None:
    """Warnings as one line each, ``beamequip: warning: <file>: <message>``, each text once.

    ``beamequip paper`` computes the paper's edge cases on purpose and reports their errors
    beside the exact values: its AccuracyWarnings are not shown.
    """
    import beamequip as be

    category = getattr(be, "AccuracyWarning", None)
    if args.command == "paper":
        if category is not None:
            warnings.simplefilter("ignore", category)
        return
    if category is not None:
        warnings.filterwarnings("always", category=category)
    seen: set[str] = set()
    where = f"{args.system}: " if getattr(args, "system", None) else ""

    def show(message: Warning | str, category: type[Warning], filename: str, lineno: int,
             file: Any = None, line: str | None = None) -> None:
        text = str(message)
        if text in seen:
            return
        seen.add(text)
        sys.stdout.flush()
        print(f"beamequip: warning: {where}{text}", file=sys.stderr)

    warnings.showwarning = show


def _run(args: argparse.Namespace) -> int:
    try:
        return int(args.func(args) or 0)
    except (InputError, CommandError) as exc:
        sys.stdout.flush()
        print(f"beamequip: error: {exc}", file=sys.stderr)
        return EXIT_ERROR
    except (ValueError, NotImplementedError) as exc:
        sys.stdout.flush()
        print(f"beamequip: error: {exc}", file=sys.stderr)
        return EXIT_ERROR
    except ImportError as exc:
        print(f"beamequip: error: {exc}", file=sys.stderr)
        return EXIT_ERROR
    except BrokenPipeError:  # e.g. `beamequip paper | head`
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 0
    except KeyboardInterrupt:
        print("beamequip: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
