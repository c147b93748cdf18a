"""Modal data files: a structure given by its modes (an FE model's eigen-solution), read into
the arguments of :class:`beamequip.ModalStructure` and written back.

Two formats (``docs/toml.md``, ``[structure] kind = "modal"``):

* CSV, one row per mode, a header naming the columns::

      # any comment lines
      mode, omega, damping_ratio, A, B, P
      1, 52.31, 0.02, 0.01234, -0.00410, 0.00812
      2, 198.7, 0.02, ...

  ``omega`` [rad/s] or ``frequency`` [Hz] (one of the two) is required; ``mode`` (1, 2, ...
  in order) and ``damping_ratio`` are optional; every other column is a point, its values
  the mass-normalized mode shapes there (ΦᵀMΦ = I in the units of the items' masses).
  Separators: comma, semicolon, tab or spaces.
* NPZ (``numpy.savez``): ``frequencies`` (n,) [rad/s], ``point_names`` (k,) str,
  ``shapes`` (k, n), optionally ``damping_ratios`` (n,).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["ModalData", "read_modal_data", "write_modal_csv"]

ModalData = tuple[np.ndarray, dict[str, np.ndarray], "np.ndarray | None"]
"""(frequencies [rad/s], {point name: shapes}, damping ratios or None)."""

_RESERVED = ("mode", "omega", "frequency", "damping_ratio")


def read_modal_data(path: str | Path) -> ModalData:
    """The modal data of a CSV or NPZ file (by its suffix; anything but ``.npz`` is CSV).

    Raises
    ------
    OSError
        The file cannot be read.
    ValueError
        What is wrong, e.g. ``"line 4: not a number in '...'"`` or ``"no point columns"``.
    """
    p = Path(path)
    if p.suffix.lower() == ".npz":
        return _read_npz(p)
    return _read_csv(p)


def _split(line: str) -> list[str]:
    for sep in (",", ";", "\t"):
        if sep in line:
            return [c.strip() for c in line.split(sep)]
    return line.split()


def _read_csv(path: Path) -> ModalData:
    text = path.read_text(encoding="utf-8-sig")
    header: list[str] | None = None
    rows: list[list[float]] = []
    for n, line in enumerate(text.splitlines(), start=1):
        s = line.strip()
        if not s or s.startswith("#"):
            continue
        cols = _split(s)
        if header is None:
            header = cols
            if len(set(header)) != len(header):
                dup = next(c for c in header if header.count(c) > 1)
                raise ValueError(f"line {n}: column {dup!r} appears twice")
            continue
        if len(cols) != len(header):
            raise ValueError(f"line {n}: expected {len(header)} columns, got {len(cols)}")
        try:
            vals = [float(c) for c in cols]
        except ValueError:
            raise ValueError(f"line {n}: not a number in {s!r}") from None
        if not all(math.isfinite(v) for v in vals):
            raise ValueError(f"line {n}: values must be finite, got {s!r}")
        rows.append(vals)
    if header is None:
        raise ValueError("no header line (mode, omega, <point>, ...)")
    if not rows:
        raise ValueError("no modes (one row per mode after the header)")
    data = np.array(rows)
    col = {name: data[:, k] for k, name in enumerate(header)}
    if ("omega" in col) == ("frequency" in col):
        raise ValueError("needs one column 'omega' [rad/s] or 'frequency' [Hz], not both or none")
    w = col["omega"] if "omega" in col else 2.0 * math.pi * col["frequency"]
    if "mode" in col and not np.array_equal(col["mode"], np.arange(1, len(rows) + 1)):
        raise ValueError("column 'mode' must count 1, 2, ... in order")
    points = {name: col[name] for name in header if name not in _RESERVED}
    if not points:
        raise ValueError("no point columns (one column of mode shapes per point)")
    return w, points, col.get("damping_ratio")


def _read_npz(path: Path) -> ModalData:
    with np.load(path, allow_pickle=False) as z:
        missing = [k for k in ("frequencies", "point_names", "shapes") if k not in z.files]
        if missing:
            raise ValueError(f"missing array(s) {', '.join(missing)} (has {', '.join(z.files)})")
        w = np.asarray(z["frequencies"], dtype=float)
        names = [str(v) for v in np.atleast_1d(z["point_names"])]
        shapes = np.atleast_2d(np.asarray(z["shapes"], dtype=float))
        zeta = np.asarray(z["damping_ratios"], dtype=float) if "damping_ratios" in z.files else None
    if shapes.shape != (len(names), w.size):
        raise ValueError(
            f"shapes must have shape (len(point_names), len(frequencies)) = "
            f"({len(names)}, {w.size}), got {shapes.shape}"
        )
    return w, dict(zip(names, shapes, strict=True)), zeta


def _csv_name_problem(name: str) -> str | None:
    """Why `name` would not read back as the same point column, or None."""
    if name in _RESERVED:
        return "is a column of the format's own (" + ", ".join(_RESERVED) + ")"
    if name != name.strip():
        return "has leading or trailing white space (the reader strips it)"
    if "," in name or "\n" in name or "\r" in name:
        return "contains the separator ',' or a line break"
    return None


def write_modal_csv(path: str | Path, structure: Any) -> None:
    """Write a ModalStructure (or the modal data of one) as the CSV format above.

    Raises
    ------
    ValueError
        A point name that would not read back as itself (``points['A,B']``): one of the
        format's own columns, with white space around it, or with a comma or a line
        break in it. Nothing is written then.
    """
    w = np.asarray(structure.frequencies(), dtype=float)
    points: dict[str, np.ndarray] = structure.points
    for name in points:
        why = _csv_name_problem(name)
        if why:
            raise ValueError(f"points[{name!r}]: the point name {why}; rename the point")
    zeta = structure.damping_ratios
    head = ["mode", "omega"] + (["damping_ratio"] if zeta is not None else []) + list(points)
    lines = ["# mode shapes mass-normalized (Phi^T M Phi = I); omega in rad/s", ",".join(head)]
    for i in range(w.size):
        vals = [str(i + 1), repr(float(w[i]))]
        if zeta is not None:
            vals.append(repr(float(zeta[i])))
        vals += [repr(float(points[name][i])) for name in points]
        lines.append(",".join(vals))
    Path(path).write_text("\n".join(lines) + "\n", encoding="utf-8")
