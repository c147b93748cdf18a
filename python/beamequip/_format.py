"""Formatting shared by the command line and the paper's report: numbers, tables, sections,
CSV files. One definition of each: every table the project prints or writes goes through
:class:`Table`, every CSV file through :func:`write_csv`.

A report is a list of :class:`Section` built once; :func:`render_text` prints it on a
terminal and :func:`render_markdown` writes it as Markdown (``report.md``).
"""

from __future__ import annotations

import csv
import math
import unicodedata
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

__all__ = [
    "Figure",
    "Section",
    "Table",
    "csv_value",
    "fmt_err",
    "fmt_signed",
    "md_table",
    "render_markdown",
    "render_text",
    "text_table",
    "write_csv",
]


# ----------------------------------------------------------------------------- numbers
def fmt_err(e: float | None) -> str:
    """A relative error as a signed percentage with 3 significant digits ("n/a" if none)."""
    if e is None or not math.isfinite(e):
        return "n/a"
    return f"{100.0 * e:+.3g}%"


def fmt_signed(v: float, spec: str = "g") -> str:
    """A signed number ("+0.1", "-0.1"), with zero written as "0"."""
    return "0" if v == 0 else format(v, "+" + spec)


def csv_value(v: Any) -> Any:
    """A value as a CSV cell: floats with 10 significant digits, booleans as 0/1."""
    if isinstance(v, (bool, np.bool_)):
        return int(bool(v))
    if isinstance(v, (float, np.floating)):
        return f"{float(v):.10g}"
    return v


# ------------------------------------------------------------------------------ tables
def _width(s: str) -> int:
    """Display width: combining marks (the bar of M̄) take no column."""
    return sum(0 if unicodedata.combining(ch) else 1 for ch in s)


def text_table(
    headers: Sequence[str],
    rows: Iterable[Sequence[Any]],
    align: str | None = None,
    indent: str = "",
) -> str:
    """A plain-text table; ``align`` one character per column ('l' or 'r', default right)."""
    cells = [[str(c) for c in r] for r in rows]
    widths = [max([_width(h)] + [_width(r[k]) for r in cells]) for k, h in enumerate(headers)]
    al = align or "r" * len(headers)

    def pad(c: str, w: int, a: str) -> str:
        fill = " " * (w - _width(c))
        return c + fill if a == "l" else fill + c

    def line(row: Sequence[str]) -> str:
        cells = (pad(c, w, a) for c, w, a in zip(row, widths, al, strict=True))
        return (indent + "  ".join(cells)).rstrip()

    out = [line(headers), indent + "  ".join("-" * w for w in widths)]
    out += [line(r) for r in cells]
    return "\n".join(out)


def md_table(
    headers: Sequence[str], rows: Iterable[Sequence[Any]], align: str | None = None
) -> str:
    """A Markdown table; ``align`` as for :func:`text_table`."""
    al = align or "r" * len(headers)
    sep = ["---:" if a == "r" else ":---" for a in al]
    out = [
        "| " + " | ".join(h.replace("|", "\\|") for h in headers) + " |",
        "| " + " | ".join(sep) + " |",
    ]
    out += ["| " + " | ".join(str(c).replace("|", "\\|") for c in r) + " |" for r in rows]
    return "\n".join(out)


@dataclass
class Table:
    """A table: a header, its rows (cells already formatted) and the column alignment."""

    header: Sequence[str]
    rows: Sequence[Sequence[Any]]
    align: str | None = None


@dataclass
class Figure:
    """A figure of the report, by file stem (``fig3a``), shown in Markdown only."""

    stem: str
    alt: str


Block = str | Table | Figure


@dataclass
class Section:
    """A heading and its blocks, in order: notes (str), tables and figures.

    ``intro`` is prose for the Markdown rendering (the terminal shows the tables and notes);
    ``text_title`` the terminal's heading when it differs; ``level`` the Markdown heading level.
    """

    title: str
    blocks: list[Block] = field(default_factory=list)
    intro: str = ""
    text_title: str | None = None
    level: int = 2


def render_text(sections: Sequence[Section], heading: str = "== {}", indent: str = "  ") -> str:
    """The sections for a terminal: each heading, then its tables and notes, indented."""
    out: list[str] = []
    for s in sections:
        out.append("\n" + heading.format(s.text_title or s.title))
        for b in s.blocks:
            if isinstance(b, Table):
                out.append(text_table(b.header, b.rows, b.align, indent=indent))
            elif isinstance(b, str):
                out.append("\n".join(indent + ln if ln else ln for ln in b.splitlines()))
    return "\n".join(out)


def render_markdown(sections: Sequence[Section], figures: Mapping[str, str] | None = None) -> str:
    """The sections as Markdown; ``figures`` maps a figure's stem to its path (figures missing
    from it are left out)."""
    figures = figures or {}
    out: list[str] = []
    for s in sections:
        out.append(f"{'#' * s.level} {s.title}\n")
        if s.intro:
            out.append(s.intro + "\n")
        for b in s.blocks:
            if isinstance(b, Table):
                out.append(md_table(b.header, b.rows, b.align) + "\n")
            elif isinstance(b, Figure):
                if b.stem in figures:
                    out.append(f"\n![{b.alt}]({figures[b.stem]})\n")
            else:
                out.append(b + "\n")
    return "\n".join(out).replace("\n\n\n", "\n\n")


# ---------------------------------------------------------------------------------- CSV
def write_csv(path: str | Path, header: Sequence[str], rows: Iterable[Sequence[Any]]) -> Path:
    """Write a CSV file (values through :func:`csv_value`); raises OSError."""
    p = Path(path)
    with open(p, "w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        for r in rows:
            w.writerow([csv_value(v) for v in r])
    return p
