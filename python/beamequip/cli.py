"""The ``beamequip`` command line (also ``python -m beamequip``).

Commands::

    beamequip paper [--out DIR] [--quick]       the paper's example: tables, figures, report.md
    beamequip modes SYSTEM.toml [--method exact|perturbation|both] [--csv FILE]
    beamequip respond SYSTEM.toml [--method newmark|exact|closed_form] [--csv FILE] [--plot PNG]
    beamequip peak SYSTEM.toml [--csv FILE]
    beamequip sweep SYSTEM.toml --mass-ratio ... --detuning ... [--csv FILE]
    beamequip montecarlo SYSTEM.toml --samples N [--scheduler ADDRESS] [--out DIR]

SYSTEM.toml is the input format of ``docs/toml.md``. Each command is a small function that
calls one library function (:func:`beamequip.report.run`, :mod:`beamequip.summary`) and prints
what it returns. Every error is one line ``beamequip: error: <file>: <key>: <what>`` on stderr
with exit status 2, every warning one line ``beamequip: warning: <file>: <what>``; items are
counted from 1 in file order and named (``item 2 (pump)``) in both.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time
import warnings
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ._format import render_text, write_csv
from .io import PEAK_METHODS, Input, InputError, input_error, item_label, relabel

EXIT_ERROR = 2


class CommandError(Exception):
    """An error to print as ``beamequip: error: <message>`` (exit status 2)."""


class _Context:
    """The input file being worked on: its path and item names label errors and warnings."""

    path = ""
    names: tuple[str, ...] = ()


def _read(path: str) -> Input:
    from .io import read_input

    inp = read_input(path)
    _Context.path, _Context.names = str(inp.path), inp.item_names
    return inp


def _library(
    inp: Input, fn: Callable[..., Any], *args: Any, default: str = "equipment", **kw: Any
) -> Any:
    """Call a library function on an input; an error of the core names the file and the key
    its parameter came from."""
    try:
        return fn(inp, *args, **kw)
    except ValueError as exc:
        if isinstance(exc, InputError):
            raise
        raise input_error(inp.path, exc, inp.item_names, default=default) from None


def _write_csv(path: str, header: Sequence[str], rows: Sequence[Sequence[Any]]) -> None:
    try:
        write_csv(path, header, rows)
    except OSError as exc:
        raise CommandError(f"{path}: cannot write: {exc.strerror or exc}") from None
    print(f"wrote {path} ({len(rows)} rows)")


def _plot(path: str, make: Callable[[], Any]) -> None:
    from . import plot

    try:
        plot.save(make(), path)
    except ImportError as exc:
        raise CommandError(f"--plot: {exc}") from None
    except OSError as exc:
        raise CommandError(f"{path}: cannot write: {exc.strerror or exc}") from None


def _print_summary(inp: Input, summary: Any) -> None:
    from .summary import describe

    print(describe(inp))
    print(render_text(summary.sections, heading="{}"))


def _progress_wanted(args: argparse.Namespace) -> bool:
    return not getattr(args, "no_progress", False)


def _names(inp: Input) -> list[str]:
    return [n or f"item {r + 1}" for r, n in enumerate(inp.item_names)]


# ------------------------------------------------------------------------------ paper
def _cmd_paper(args: argparse.Namespace) -> int:
    import beamequip as be

    from . import paper, report

    t0 = time.perf_counter()
    W1 = float(paper.beam().frequencies(1)[0])
    print(f"beamequip {be.__version__}: the numerical example of the paper (§5)")
    print(
        f"beam: EI = {paper.EI:g} lb·in², ρA = {paper.RHOA:g} lb·s²/in², L = {paper.L:g} in; "
        f"Ω1 = {W1:.5g} rad/s, T1 = {2 * math.pi / W1:.4g} s"
    )
    print("units: in, lb, s; every response is per lb of load")
    if args.out is not None:
        n = report.N_ALPHA_QUICK if args.quick else report.N_ALPHA_FULL
        print(
            f"Fig. 3: estimate vs exact peak over α ∈ [−0.3, 0.3], {n} points per panel", flush=True
        )
    try:
        rep = report.run(
            dt=args.dt,
            quick=args.quick,
            out=args.out,
            threads=args.threads,
            progress=_progress_wanted(args),
            log=lambda s: print("  " + s, flush=True),
        )
    except OSError as exc:
        raise CommandError(
            f"{exc.filename or args.out}: cannot write: {exc.strerror or exc}"
        ) from None
    print(rep.text())
    if rep.written:
        n_csv = sum(p.suffix == ".csv" for p in rep.written)
        n_png = sum(p.suffix == ".png" for p in rep.written)
        if n_png:
            print(f"wrote {n_csv} CSV files, {n_png} figures and report.md to {args.out}")
        else:
            print(f"wrote {n_csv} CSV files and report.md to {args.out}; {rep.figures_skipped}")
    print(
        f"done in {time.perf_counter() - t0:.2f} s"
        + (
            ""
            if args.out
            else "; `beamequip paper --out DIR` also writes CSV files, figures and report.md"
        )
    )
    return 0


# ------------------------------------------------------------------------------ modes
def _cmd_modes(args: argparse.Namespace) -> int:
    from . import summary

    inp = _read(args.system)
    res = _library(inp, summary.modes, method=args.method, first=args.first, default="analysis")
    _print_summary(inp, res)
    if args.csv:
        _write_csv(args.csv, res.csv_header, res.csv_rows)
    if args.plot:
        from . import plot

        s = inp.system
        which = list(range(1, min(args.first or 6, 6, s.n_dof) + 1))
        _plot(
            args.plot,
            lambda: plot.mode_shapes(
                s,
                res.result,
                which=which,
                item_names=_names(inp),
                units=inp.units["length"],
                title=f"{inp.title}: {res.result.method} modes",
            ),
        )
        print(f"wrote {args.plot} (modes {which[0]}–{which[-1]})")
    return 0


# ---------------------------------------------------------------------------- respond
def _cmd_respond(args: argparse.Namespace) -> int:
    from . import summary

    inp = _read(args.system)
    res = _library(inp, summary.respond, method=args.method, default="analysis")
    _print_summary(inp, res)
    if args.csv:
        _write_csv(args.csv, res.csv_header, res.csv_rows)
    if args.plot:
        from . import plot

        _plot(
            args.plot,
            lambda: plot.time_history(
                res.result,
                item_names=_names(inp),
                units=inp.units["length"],
                title=f"{inp.title} ({args.method})",
                envelope=True,
                system=inp.system,
                load=inp.load,
            ),
        )
        print(f"wrote {args.plot}")
    return 0


# ------------------------------------------------------------------------------- peak
def _cmd_peak(args: argparse.Namespace) -> int:
    from . import summary

    inp = _read(args.system)
    res = _library(inp, summary.peak)
    _print_summary(inp, res)
    if args.csv:
        _write_csv(args.csv, res.csv_header, res.csv_rows)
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
                    f"a range is start:stop:num with an integer num, got {part!r}"
                ) from None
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


def _positions(text: str) -> list[float | str]:
    """Like :func:`_values`, and a part that is not a number is a point's name (of a modal
    structure): ``A,B,P`` or ``10:110:11``."""
    out: list[float | str] = []
    for part in text.split(","):
        name = part.strip()
        if name and ":" not in name:
            try:
                float(name)
            except ValueError:
                out.append(name)
                continue
        out += _values(part)
    return out


def _methods(text: str, valid: Sequence[str] = PEAK_METHODS) -> list[str]:
    ms = [m.strip() for m in text.split(",") if m.strip()]
    for m in ms:
        if m not in valid:
            raise argparse.ArgumentTypeError(f"methods are {', '.join(valid)}; got {m!r}")
    if not ms:
        raise argparse.ArgumentTypeError("give at least one method")
    return list(dict.fromkeys(ms))


def _core_methods(text: str) -> list[str]:
    """Any peak method of the core (``beamequip.PEAK_METHODS``, the envelope too)."""
    import beamequip as be

    return _methods(text, tuple(be.PEAK_METHODS))


_SWEEP_OPTS = {
    "mass_ratio": "--mass-ratio",
    "detuning": "--detuning",
    "x": "--position",
    "position": "--position",
    "damping_ratio": "--damping-ratio",
    "mode": "--mode",
    "item": "--item",
    "threads": "--threads",
    "methods": "--methods",
}


def _check_item(inp: Input, item: int, needs: str) -> None:
    """--item K (from 1) names an item of the file; ``needs``: "a sweep needs"."""
    m = inp.system.n_equipment
    if m == 0:
        raise InputError(inp.path, "equipment", f"{needs} at least one [[equipment]] item")
    if not 1 <= item <= m:
        raise CommandError(f"--item: must be in 1..{m} (the items of {inp.path}), got {item}")


def _cmd_sweep(args: argparse.Namespace) -> int:
    from . import summary

    inp = _read(args.system)
    _check_item(inp, args.item, "a sweep needs")
    if args.mode is not None and args.mode < 1:
        raise CommandError(f"--mode: must be >= 1, got {args.mode}")
    methods = args.methods or list(inp.analysis.methods)
    sizes = [
        len(v) if v is not None else 1
        for v in (args.mass_ratio, args.detuning, args.position, args.damping_ratio)
    ]
    if int(np.prod(sizes)) > 1_000_000:
        raise CommandError(f"the grid has {int(np.prod(sizes))} configurations; at most 1000000")
    try:
        res = summary.sweep(
            inp,
            args.item - 1,
            methods,
            mass_ratio=args.mass_ratio,
            detuning=args.detuning,
            position=args.position,
            damping_ratio=args.damping_ratio,
            mode=args.mode,
            threads=args.threads,
            progress=_progress_wanted(args),
        )
    except ValueError as exc:
        opt = _SWEEP_OPTS.get(str(getattr(exc, "parameter", "")).split("[", 1)[0])
        if opt is None:
            raise input_error(
                inp.path, exc, inp.item_names, default=f"equipment[{args.item}]"
            ) from None
        raise CommandError(f"{opt}: {relabel(str(exc), inp.item_names)}") from None
    _print_summary(inp, res)
    if args.csv:
        _write_csv(args.csv, res.csv_header, res.csv_rows)
    return 0


# ------------------------------------------------------------------------- montecarlo
def _client(address: str | None) -> Any:
    """A dask.distributed Client of the scheduler at ``address``, or None."""
    if address is None:
        return None
    try:
        from distributed import Client
    except ImportError:
        raise CommandError(
            "--scheduler needs dask.distributed: python -m pip install 'beamequip[cluster]'"
        ) from None
    try:
        return Client(address, timeout=30)
    except (OSError, TimeoutError, ValueError) as exc:
        raise CommandError(f"--scheduler: cannot connect to {address}: {exc}") from None


def _montecarlo_error(inp: Input, exc: ValueError, item: int) -> Exception:
    """A sampled value of a [vary] entry names its key and its sample; the rest as usual."""
    from ._core import VARIATION_PARAMETERS

    param = str(getattr(exc, "parameter", ""))
    name, _, index = param.partition("[")
    if name in VARIATION_PARAMETERS and index:
        what = f"sample {index.rstrip(']')} must be {exc.requirement}, got {exc.shown}"  # type: ignore[attr-defined]
        return InputError(inp.path, f"vary.{name}", what)
    opt = _SWEEP_OPTS.get(name)
    if opt is not None:
        return CommandError(f"{opt}: {relabel(str(exc), inp.item_names)}")
    return input_error(inp.path, exc, inp.item_names, default=f"equipment[{item}]")


def _cmd_montecarlo(args: argparse.Namespace) -> int:
    from . import summary

    inp = _read(args.system)
    _check_item(inp, args.item, "a Monte Carlo run needs")
    if not inp.vary:
        raise InputError(
            inp.path,
            "vary",
            'missing: a [vary] table of distributions, e.g. frequency = { dist = "uniform", '
            "low = 5.5, high = 6.5 } (docs/toml.md)",
        )
    client = _client(args.scheduler)
    try:
        res = summary.montecarlo(
            inp,
            args.samples,
            item=args.item - 1,
            methods=args.methods,
            seed=args.seed,
            client=client,
            chunk_size=args.chunk_size,
            threads=args.threads,
            levels=args.level or (),
            progress=_progress_wanted(args),
        )
    except ValueError as exc:
        if isinstance(exc, InputError):
            raise
        raise _montecarlo_error(inp, exc, args.item) from None
    finally:
        if client is not None:
            client.close()
    _print_summary(inp, res)
    result = res.result
    if args.out is not None:
        out = Path(args.out)
        try:
            out.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise CommandError(f"{out}: cannot create: {exc.strerror or exc}") from None
        _write_csv(str(out / "montecarlo.csv"), res.csv_header, res.csv_rows)
        if result.n:
            from . import plot

            png = out / "montecarlo.png"
            try:
                plot.save(
                    plot.monte_carlo(
                        result,
                        units=inp.units["length"],
                        levels=args.level or (),
                        title=f"{inp.title}: peak of "
                        f"{item_label(result.item, inp.item_names[result.item])}, "
                        f"{result.n} samples ({result.methods[0]})",
                    ),
                    png,
                )
            except ImportError as exc:
                print(f"no figure: {exc}")
            except OSError as exc:
                raise CommandError(f"{png}: cannot write: {exc.strerror or exc}") from None
            else:
                print(f"wrote {png}")
    if not result.complete:
        print("beamequip: interrupted", file=sys.stderr)
        return 130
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

        return "\n".join(
            textwrap.fill(
                line,
                width,
                initial_indent=indent,
                subsequent_indent=indent + ("  " if line.startswith("example") else ""),
            )
            if line.strip()
            else ""
            for line in text.splitlines()
        )


def build_parser() -> argparse.ArgumentParser:
    import beamequip as be

    parser = argparse.ArgumentParser(
        prog="beamequip",
        formatter_class=_Formatter,
        description="Equipment on a beam (simply supported, clamped, a cantilever) or on any "
        "structure given by its modes, hit by an impact force: modes, time histories and peak "
        "responses, with the estimates of the paper beside exact solutions.",
        epilog="Start with `beamequip paper`. Input files: docs/toml.md; examples/*.toml.\n"
        "`beamequip COMMAND --help` explains each command.",
    )
    parser.add_argument("--version", action="version", version=f"beamequip {be.__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)

    p = sub.add_parser(
        "paper",
        formatter_class=_Formatter,
        help="regenerate the paper's numerical example (§5)",
        description="Regenerate the paper's numerical example (§5): Tables 1-2, the example's "
        "frequencies and peaks, estimate vs exact peaks, the checks of Figs. 2 and 4, "
        "and a summary of the largest errors. With --out, also the Fig. 3 sweeps, CSV "
        "files of every table and figure, PNG figures (needs matplotlib) and "
        "report.md.",
        epilog="example: beamequip paper --out paper-out",
    )
    p.add_argument("--out", metavar="DIR", help="write CSV files, figures/ and report.md to DIR")
    p.add_argument(
        "--quick",
        action="store_true",
        help="with --out: Fig. 3 with 13 detunings per panel instead of 61",
    )
    p.add_argument(
        "--dt",
        type=_positive_float,
        default=1e-4,
        metavar="S",
        help="time step of Newmark and the exact peaks [s] (default 1e-4)",
    )
    _add_run_arguments(p, "threads for the Fig. 3 sweeps (default: all cores)")
    p.set_defaults(func=_cmd_paper)

    sysarg: dict[str, Any] = {"metavar": "SYSTEM.toml", "help": "input file (docs/toml.md)"}
    p = sub.add_parser(
        "modes",
        formatter_class=_Formatter,
        help="natural frequencies, periods and tuned pairs",
        description="Natural frequencies [rad/s] and [Hz], periods [s] and where each mode's "
        "kinetic energy sits, then the tuned pairs (item, beam mode) and clusters "
        "found by the perturbation analysis (§3.1).",
        epilog="example: beamequip modes examples/paper.toml --method both",
    )
    p.add_argument("system", **sysarg)
    p.add_argument(
        "--method",
        choices=("exact", "perturbation", "both"),
        default="exact",
        help="exact eigen-solution, first-order perturbation, or both side by side (default exact)",
    )
    p.add_argument("--first", type=_positive_int, metavar="N", help="list only the first N modes")
    p.add_argument("--csv", metavar="FILE", help="write the table to FILE")
    p.add_argument(
        "--plot",
        metavar="FILE.png",
        help="plot the shapes of the first modes (up to 6, or --first N) with the "
        "items marked (needs matplotlib)",
    )
    p.set_defaults(func=_cmd_modes)

    p = sub.add_parser(
        "respond",
        formatter_class=_Formatter,
        help="equipment time histories and their peaks",
        description="Time histories of every item's displacement over [0, t_end] at the step "
        "dt of [analysis] (t_end default: System.default_t_end, the window holding a "
        "tuned pair's beat maximum); prints the peaks.",
        epilog="example: beamequip respond examples/paper.toml --csv u.csv --plot u.png",
    )
    p.add_argument("system", **sysarg)
    p.add_argument(
        "--method",
        choices=("newmark", "exact", "closed_form"),
        default="exact",
        help="newmark (average acceleration), exact (state space) or closed_form "
        "(the first-order modal solution of §2.2/§3.2); default exact",
    )
    p.add_argument(
        "--csv", metavar="FILE", help="write t, u_k and u_k_relative (to the beam) of every item k"
    )
    p.add_argument("--plot", metavar="FILE.png", help="plot the histories (needs matplotlib)")
    p.set_defaults(func=_cmd_respond)

    p = sub.add_parser(
        "peak",
        formatter_class=_Formatter,
        help="estimated vs exact peak of every item",
        description="Peak displacement of every item: the estimate of §4 from the load's "
        "response spectrum (SRSS, Eq. 4.1.1, or the tuned-pair Eq. 4.1.5) beside the "
        "exact state-space peak and the relative error; Newmark too when [analysis] "
        "methods lists it.",
        epilog="example: beamequip peak examples/steel_floor_si.toml",
    )
    p.add_argument("system", **sysarg)
    p.add_argument("--csv", metavar="FILE", help="write the table to FILE")
    p.set_defaults(func=_cmd_peak)

    p = sub.add_parser(
        "sweep",
        formatter_class=_Formatter,
        help="peaks over a grid of one item's parameters",
        description="Peak response of one item over a grid: every combination of the values "
        "given replaces the item by Equipment.tuned(structure, mode, mass_ratio, position, "
        "detuning, damping_ratio). An axis left out keeps the item's own value. The "
        "grid runs on threads in the C++ core, with a progress bar.\n\n"
        "VALUES: a list 0.001,0.01,0.1 or a range start:stop:num (numpy.linspace), "
        "or both: 0,0.05:0.3:6",
        epilog="example: beamequip sweep examples/paper.toml --mass-ratio 0.001,0.01,0.1 "
        "--detuning -0.3:0.3:61 --csv fig3.csv",
    )
    p.add_argument("system", **sysarg)
    p.add_argument(
        "--mass-ratio",
        type=_values,
        metavar="VALUES",
        help="effective mass ratios γ against --mode",
    )
    p.add_argument("--detuning", type=_values, metavar="VALUES", help="detunings α (|α| < 2)")
    p.add_argument(
        "--position",
        type=_positions,
        metavar="VALUES",
        help="item positions x [length unit of the file], or point names of a modal structure",
    )
    p.add_argument("--damping-ratio", type=_values, metavar="VALUES", help="item damping ratios ξ")
    p.add_argument(
        "--item",
        type=int,
        default=1,
        metavar="K",
        help="the swept item, counted from 1 in file order (default 1)",
    )
    p.add_argument(
        "--mode",
        type=int,
        metavar="L",
        help="beam mode the item is tuned to (default: the nearest in frequency)",
    )
    p.add_argument(
        "--methods",
        type=_methods,
        metavar="LIST",
        help="peak methods among spectrum,exact,newmark (default [analysis] methods)",
    )
    p.add_argument("--csv", metavar="FILE", help="write one row per configuration to FILE")
    _add_run_arguments(p, "threads (default: all cores)")
    p.set_defaults(func=_cmd_sweep)

    p = sub.add_parser(
        "montecarlo",
        formatter_class=_Formatter,
        help="the distribution of an item's peak over uncertain parameters",
        description="Monte Carlo: each sample is the system of the file with the item's "
        "frequency, damping ratio, mass or position, or the load's amplitude, duration or "
        "position drawn from the distributions of the file's [vary] table (docs/toml.md); "
        "prints the quantiles of the item's peak and P(peak > u) with 95% Wilson intervals. "
        "Runs on the C++ core's threads, or on a Dask cluster with --scheduler (the extra "
        "beamequip[cluster]); the same --seed gives the same numbers on either. Ctrl-C "
        "stops it and reports the samples completed.",
        epilog="example: beamequip montecarlo examples/paper_montecarlo.toml --samples 100000 "
        "--level 1.1e-5 --out mc-out",
    )
    p.add_argument("system", **sysarg)
    p.add_argument("--samples", type=_positive_int, required=True, metavar="N", help="samples")
    p.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="run on the Dask cluster of this scheduler (e.g. tcp://10.0.0.5:8786)",
    )
    p.add_argument(
        "--out",
        metavar="DIR",
        help="write montecarlo.csv (one row per sample) and montecarlo.png to DIR",
    )
    p.add_argument(
        "--item",
        type=int,
        default=1,
        metavar="K",
        help="the varied item, counted from 1 in file order (default 1)",
    )
    p.add_argument(
        "--methods",
        type=_core_methods,
        default=["envelope"],
        metavar="LIST",
        help="peak methods among envelope,exact,spectrum,newmark (default envelope)",
    )
    p.add_argument("--seed", type=int, default=0, metavar="S", help="seed (default 0)")
    p.add_argument(
        "--level",
        type=_values,
        metavar="VALUES",
        help="limits u [length unit of the file] whose exceedance P(peak > u) is printed",
    )
    p.add_argument("--chunk-size", type=_positive_int, metavar="N", help="samples per task")
    _add_run_arguments(p, "threads here (default: all cores)")
    p.set_defaults(func=_cmd_montecarlo)
    return parser


def _add_run_arguments(p: argparse.ArgumentParser, threads_help: str) -> None:
    """--threads N and --no-progress, the options of every command that runs the core's pool."""
    p.add_argument("--threads", type=_positive_int, default=None, metavar="N", help=threads_help)
    p.add_argument("--no-progress", action="store_true", help="no progress bar")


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
        if (
            a in _VALUE_OPTIONS
            and i + 1 < len(argv)
            and len(argv[i + 1]) > 1
            and argv[i + 1][0] == "-"
            and (argv[i + 1][1].isdigit() or argv[i + 1][1] == ".")
        ):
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
    _Context.path, _Context.names = getattr(args, "system", "") or "", ()
    with warnings.catch_warnings():
        _route_warnings(args)
        return _run(args)


def _route_warnings(args: argparse.Namespace) -> None:
    """Warnings as one line each, ``beamequip: warning: <file>: <message>``, each text once,
    items named as in the tables (``item 1 (rack)``).

    ``beamequip paper`` computes the paper's edge cases on purpose and reports their errors
    beside the exact values: its AccuracyWarnings are not shown.
    """
    from ._warnings import AccuracyWarning

    if args.command == "paper":
        warnings.simplefilter("ignore", AccuracyWarning)
        return
    warnings.filterwarnings("always", category=AccuracyWarning)
    seen: set[str] = set()

    def show(
        message: Warning | str,
        category: type[Warning],
        filename: str,
        lineno: int,
        file: Any = None,
        line: str | None = None,
    ) -> None:
        text = relabel(str(message), _Context.names)
        if text in seen:
            return
        seen.add(text)
        sys.stdout.flush()
        where = f"{_Context.path}: " if _Context.path else ""
        print(f"beamequip: warning: {where}{text}", file=sys.stderr)

    warnings.showwarning = show


def _run(args: argparse.Namespace) -> int:
    try:
        return int(args.func(args) or 0)
    except (InputError, CommandError) as exc:
        sys.stdout.flush()
        print(f"beamequip: error: {exc}", file=sys.stderr)
        return EXIT_ERROR
    except ValueError as exc:
        sys.stdout.flush()
        print(f"beamequip: error: {relabel(str(exc), _Context.names)}", file=sys.stderr)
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
