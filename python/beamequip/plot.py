"""Figures: mode shapes, time histories with the closed-form envelope, peak against detuning
(the paper's Fig. 3), response spectra, the paper's Figs. 2 and 4, and the distribution of a
Monte Carlo run's peak.

Needs matplotlib (``python -m pip install "beamequip[plot]"``); it is imported when a
function here is first called, with the non-interactive Agg backend when there is no display.
Every function returns the matplotlib ``Figure``; :func:`save` writes it to a PNG and closes it.
"""

from __future__ import annotations

import math
import os
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

__all__ = [
    "fig2",
    "fig4",
    "mode_shapes",
    "monte_carlo",
    "paper_spectrum",
    "peak_vs_detuning",
    "pyplot",
    "response_spectrum",
    "save",
    "time_history",
]

_COLORS = ("#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f")


def _has_display() -> bool:
    if sys.platform in ("win32", "darwin"):
        return True
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


def pyplot() -> Any:
    """``matplotlib.pyplot``, imported on first use (Agg backend when there is no display).

    Raises
    ------
    ImportError
        matplotlib is not installed (with the command that installs it).
    """
    if "matplotlib.pyplot" in sys.modules:
        return sys.modules["matplotlib.pyplot"]
    try:
        import matplotlib
    except ImportError:
        raise ImportError(
            'beamequip.plot needs matplotlib: python -m pip install "beamequip[plot]" '
            "(or python -m pip install matplotlib)"
        ) from None
    if not os.environ.get("MPLBACKEND") and not _has_display():
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save(fig: Any, path: str | Path, dpi: int = 150) -> Path:
    """Write ``fig`` to ``path`` (format from the suffix, e.g. .png) and close it."""
    plt = pyplot()
    p = Path(path)
    fig.savefig(p, dpi=dpi, bbox_inches="tight")
    plt.close(fig)
    return p


def _new(
    nrows: int = 1, ncols: int = 1, figsize: tuple[float, float] = (7.5, 4.5), **kw: Any
) -> tuple[Any, Any]:
    plt = pyplot()
    fig, axes = plt.subplots(nrows, ncols, figsize=figsize, squeeze=False, **kw)
    return fig, axes


_SUPERSCRIPT = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")


def _scale(values: Any, units: str) -> tuple[float, str]:
    """A power of ten for a linear axis and the unit label with it: values × factor are
    O(1–1000), the label reads "[10⁻⁵ in/lb]"."""
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    top = float(np.max(np.abs(v))) if v.size else 0.0
    if top == 0.0:
        return 1.0, units
    e = int(math.floor(math.log10(top)))
    if -2 <= e <= 3:
        return 1.0, units
    return 10.0**-e, f"10{str(e).translate(_SUPERSCRIPT)} {units}"


# ------------------------------------------------------------------------- mode shapes
def mode_shapes(
    system: Any,
    modes: Any = None,
    which: Sequence[int] | None = None,
    n: int = 4,
    item_names: Sequence[str] | None = None,
    units: str = "length",
    title: str | None = None,
    x_points: int = 401,
) -> Any:
    """Mode shapes of the combined system along the beam, with the items marked.

    One panel per mode: the beam deflection y(x) = Σ_i φ_i(x) ψ_{m+i} and, at each item's
    position, a stem from the beam to the item's displacement u_r, all in one scale in which
    the largest of max|y| and the |u_r| is 1 (a mode that is almost all item motion shows a
    nearly still beam). The panel's title gives the items' share of the mode's kinetic
    energy; the label u/y, the item's displacement over the beam's under it (its sign: with
    the beam or against it), is shown where the beam moves there (|y(x_r)| at least 5% of
    max|y|), "y ≈ 0 (node)" otherwise.

    Parameters
    ----------
    system : System
    modes : ModalResult, optional
        Default ``system.modes()`` (exact).
    which : sequence of int, optional
        Mode numbers to show, counted from 1; default the first ``n``.
    item_names : sequence of str, optional
    units : str
        Length unit of the x axis.
    """
    if modes is None:
        modes = system.modes()
    which = list(range(1, min(n, system.n_dof) + 1)) if which is None else list(which)
    st = system.structure
    items = list(system.equipment)
    m = len(items)
    names = list(item_names) if item_names else [f"item {r + 1}" for r in range(m)]
    n = system.n_modes
    if hasattr(st, "L"):  # a beam: its deflection along the span, the supported ends marked
        x = np.linspace(0.0, st.L, x_points)
        phi = np.array([st.mode_shape(i, x) for i in range(1, n + 1)])  # (n, nx)
        x_items = [float(e.x) for e in items]
        ends = zip((0.0, st.L), st.supports.split("-"), strict=True)
        supports = [xe for xe, kind in ends if kind != "free"]
        span = (-0.02 * st.L, 1.02 * st.L)
    else:  # a structure given by its modes: its deflection at its points, in their order
        points = list(st.points)
        x = np.arange(len(points), dtype=float)
        phi = np.array([st.mode_shapes(n, p) for p in points]).T  # (n, n_points)
        x_items = [float(points.index(e.x)) for e in items]
        supports = []
        span = (-0.5, len(points) - 0.5)
    phi_items = np.array([st.mode_shapes(n, e.x) for e in items]).reshape(m, -1)
    mass = np.diag(np.asarray(system.M))
    fig, axes = _new(len(which), 1, figsize=(7.5, 2.1 * len(which) + 0.9), sharex=True)
    for row, j in enumerate(which):
        ax = axes[row, 0]
        psi = np.asarray(modes.shapes[:, j - 1])
        y = psi[m:] @ phi
        yb = phi_items @ psi[m:]  # the beam under each item
        u = psi[:m]
        top = max(float(np.max(np.abs(y))), float(np.max(np.abs(u), initial=0.0))) or 1.0
        ke = mass * psi**2
        item_share = float(ke[:m].sum() / ke.sum()) if ke.sum() > 0 else 0.0
        ax.axhline(0.0, color="0.75", lw=0.8, zorder=0)
        ax.plot(
            x,
            y / top,
            color="k",
            lw=1.8,
            marker="" if hasattr(st, "L") else "s",
            label=("beam deflection y(x)" if hasattr(st, "L") else "deflection y at the points")
            if row == 0
            else None,
        )
        ymax = float(np.max(np.abs(y)))
        for r, xr in enumerate(x_items):
            c = _COLORS[r % len(_COLORS)]
            ax.plot([xr, xr], [yb[r] / top, u[r] / top], color=c, lw=1.2, ls=":")
            ax.plot(
                [xr],
                [u[r] / top],
                marker="o",
                ms=8,
                color=c,
                ls="none",
                label=f"{names[r]}: displacement u" if row == 0 else None,
            )
            if abs(yb[r]) >= 0.05 * ymax and ymax > 0:
                txt = f"u/y = {u[r] / yb[r]:+.3g}"
            else:
                txt = "y ≈ 0 (node)"
            ax.annotate(
                txt,
                (xr, 0.5 * (yb[r] + u[r]) / top),
                xytext=(7, 0),
                textcoords="offset points",
                fontsize=8,
                color=c,
                va="center",
                bbox={"fc": "white", "ec": "none", "alpha": 0.7, "pad": 0.5},
            )
        ax.plot(
            supports,
            [0.0] * len(supports),
            ls="none",
            marker="^",
            ms=9,
            color="0.35",
            label="supports" if row == 0 and supports else None,
        )
        w = float(modes.frequencies[j - 1])
        ax.set_ylim(-1.3, 1.3)
        ax.set_yticks([-1, 0, 1])
        ax.set_ylabel("shape")
        share = (
            f"; {'item' if m == 1 else 'items'} {100 * item_share:.0f}% of the kinetic energy"
            if m
            else ""
        )
        ax.set_title(
            f"mode {j}: ω = {w:.5g} rad/s, f = {w / (2 * math.pi):.4g} Hz{share}",
            loc="left",
            fontsize=9,
            pad=3,
        )
    if hasattr(st, "L"):
        axes[-1, 0].set_xlabel(f"position along the beam x [{units}]")
    else:
        axes[-1, 0].set_xticks(x, list(st.points))
        axes[-1, 0].set_xlabel("point of the structure")
    axes[-1, 0].set_xlim(*span)
    handles, labels = axes[0, 0].get_legend_handles_labels()
    axes[-1, 0].annotate(
        "one scale per mode: the largest of max|y| and |u| is 1; u/y: the item's "
        "displacement over the beam's under it",
        (0.0, -0.42),
        xycoords="axes fraction",
        fontsize=8,
        color="0.3",
    )
    # the title, then the legend's rows, then the panels: room reserved at the top [in]
    height = fig.get_figheight()
    top = 1.0 - (0.4 + 0.22 * math.ceil(len(labels) / 3)) / height
    fig.tight_layout(rect=(0.0, 0.0, 1.0, top))
    fig.legend(
        handles,
        labels,
        loc="lower center",
        ncol=min(3, len(labels)),
        fontsize=9,
        frameon=False,
        bbox_to_anchor=(0.5, top),
    )
    fig.suptitle(title or f"{modes.method} modes", y=1.0 - 0.08 / height, va="top", fontsize=11)
    return fig


# ------------------------------------------------------------------------ time history
def _history_arrays(history: Any) -> tuple[np.ndarray, np.ndarray, str]:
    if hasattr(history, "equipment_displacement"):
        return (
            np.asarray(history.t),
            np.asarray(history.equipment_displacement),
            str(getattr(history, "method", "")),
        )
    t, u = history
    u = np.asarray(u, dtype=float)
    return np.asarray(t, dtype=float), (u[:, None] if u.ndim == 1 else u), ""


def _closed_form_envelope(
    history: Any, system: Any = None, load: Any = None, tuning_threshold: float | None = None
) -> np.ndarray | None:
    """The items' closed-form envelope 2|Σ_j c_j q_j(t)| at the history's times (nt, m):
    the history's own when it is a closed form, else that of ``system.response(load, t,
    method="closed_form")`` when a system and a load are given (None if not, or if the closed
    form does not cover the system)."""
    env = getattr(history, "equipment_envelope", None)
    if env is not None:
        return np.asarray(env)
    if system is None or load is None:
        return None
    kw = {} if tuning_threshold is None else {"tuning_threshold": tuning_threshold}
    try:
        cf = system.response(load, np.asarray(history.t), method="closed_form", **kw)
    except ValueError:
        return None
    return np.asarray(cf.equipment_envelope)


def time_history(
    history: Any,
    items: Sequence[int] | None = None,
    item_names: Sequence[str] | None = None,
    units: str = "length",
    envelope: bool = True,
    title: str | None = None,
    separate: bool | None = None,
    system: Any = None,
    load: Any = None,
) -> Any:
    """Equipment displacement u_r(t), with the closed-form envelope and the peak marked.

    Parameters
    ----------
    history : TimeHistory or (t, u)
        A ``TimeHistory`` (its ``equipment_displacement`` is plotted) or arrays t (nt,) and
        u (nt,) or (nt, m).
    items : sequence of int, optional
        Item indices (from 0) to show; default all.
    units : str
        Length unit of the displacement axis.
    envelope : bool
        Draw ±2|Σ_j c_j q_j(t)|, the envelope of the closed form (§2.2/§3.2): the history's own
        for a closed-form history (never below it), else that of the closed form of
        ``system`` under ``load`` at the same times (drawn when both are given).
    separate : bool, optional
        One panel per item (default when there is more than one item).
    """
    t, U, method = _history_arrays(history)
    idx = list(range(U.shape[1])) if items is None else list(items)
    names = list(item_names) if item_names else [f"item {r + 1}" for r in range(U.shape[1])]
    if separate is None:
        separate = len(idx) > 1
    env = _closed_form_envelope(history, system, load) if envelope else None
    own = method == "closed_form"
    nrows = len(idx) if separate else 1
    fig, axes = _new(nrows, 1, figsize=(8.0, 2.6 * nrows + 1.4 if separate else 4.6), sharex=True)
    for k, r in enumerate(idx):
        ax = axes[k if separate else 0, 0]
        c = _COLORS[r % len(_COLORS)]
        f, ulab = _scale(U[:, r] if separate else U[:, idx], units)
        u = U[:, r] * f
        j = int(np.argmax(np.abs(u)))
        ax.plot(t, u, color=c, lw=0.9, label=f"{names[r]}: u(t)")
        if env is not None:
            e = env[:, r] * f
            lab = (
                "envelope 2|Σ c_j q_j(t)| of this closed form"
                if own
                else "envelope of the closed form (§2.2/§3.2) of this system"
            )
            ax.plot(
                t,
                e,
                color=c,
                lw=1.3,
                ls="--",
                alpha=0.8,
                label=lab if (k == 0 or separate) else None,
            )
            ax.plot(t, -e, color=c, lw=1.3, ls="--", alpha=0.8)
        ax.plot(
            [t[j]],
            [u[j]],
            "o",
            color="k",
            ms=5,
            zorder=5,
            mfc=c,
            label=f"peak |u| = {abs(u[j]) / f:.4g} {units} at t = {t[j]:.4g} s",
        )
        ax.axhline(0.0, color="0.75", lw=0.7, zorder=0)
        ax.set_ylabel(f"u [{ulab}]")
        top = float(np.max(np.abs(U[:, idx] * f))) if not separate else abs(float(u[j]))
        if env is not None:
            top = max(top, float(np.max(env[:, idx if not separate else [r]] * f)))
        if top > 0:
            ax.set_ylim(-1.1 * top, (1.25 + 0.12 * (3 if separate else len(idx) + 2)) * top)
        ax.legend(
            loc="upper right",
            fontsize=8,
            ncol=1 if separate or len(idx) == 1 else 2,
            framealpha=0.95,
        )
    axes[-1, 0].set_xlabel("time t [s]")
    axes[-1, 0].set_xlim(t[0], t[-1])
    fig.suptitle(
        title or f"equipment displacement{' (' + method + ')' if method else ''}", fontsize=11
    )
    fig.tight_layout()
    return fig


# ---------------------------------------------------------------- peak vs detuning
def peak_vs_detuning(
    data: Any,
    units: str = "in/lb",
    title: str | None = None,
    error_panel: bool = True,
) -> Any:
    """Fig. 3 style: peak |u| of the item against the detuning α, the estimates and exact.

    Parameters
    ----------
    data : dict or list of dict
        ``beamequip.paper.fig3_data`` output(s) (keys alpha, estimate, exact, formula, gamma;
        with ``envelope`` the envelope estimate is drawn too, dashed).
    units : str
        Unit of the peak (the paper's pulse is 1 lb: in/lb).
    error_panel : bool
        A lower panel with the relative error of the estimate [%].
    """
    datas = [data] if isinstance(data, dict) else list(data)
    rows = 2 if error_panel else 1
    fig, axes = _new(
        rows,
        1,
        figsize=(7.5, 6.0 if error_panel else 4.5),
        sharex=True,
        gridspec_kw={"height_ratios": [3, 1.4]} if error_panel else None,
    )
    ax = axes[0, 0]
    f, ulab = _scale(np.concatenate([np.asarray(d["exact"], dtype=float) for d in datas]), units)
    for k, d in enumerate(datas):
        c = _COLORS[k % len(_COLORS)]
        a = np.asarray(d["alpha"], dtype=float)
        est = np.asarray(d["estimate"], dtype=float) * f
        ex = np.asarray(d["exact"], dtype=float) * f
        lab = f" (γ = {d['gamma']:g})" if len(datas) > 1 else ""
        ax.plot(a, ex, "o", color=c, ms=4, mfc="none", label=f"exact{lab}")
        ax.plot(a, est, "-", color=c, lw=1.6, label=f"estimate (§4){lab}")
        env = None
        if "envelope" in d:
            env = np.asarray(d["envelope"], dtype=float) * f
            ax.plot(a, env, "--", color="0.15", lw=1.2, label=f"envelope estimate{lab}")
        tuned = np.array([f == "tuned" for f in d["formula"]])
        if len(datas) == 1 and tuned.any():
            _shade(ax, a, tuned, "tuned formula (Eq. 4.1.5)")
            if (~tuned).any():
                _shade(ax, a, ~tuned, "SRSS (Eq. 4.1.1)", color="#f7efdc")
        if error_panel:
            err = 100.0 * (est / ex - 1.0)
            axes[1, 0].plot(a, err, ".-", color=c, lw=1.0, ms=4, label="§4")
            if env is not None:
                axes[1, 0].plot(
                    a, 100.0 * (env / ex - 1.0), "--", color="0.15", lw=1.0, label="envelope"
                )
                axes[1, 0].legend(fontsize=8, loc="lower right")
    ax.set_ylabel(f"peak |u| [{ulab}]")
    top = (
        max(
            float(
                np.nanmax(
                    np.concatenate(
                        [
                            np.asarray(d["exact"], dtype=float),
                            np.asarray(d["estimate"], dtype=float),
                        ]
                    )
                )
            )
            for d in datas
        )
        * f
    )
    ax.set_ylim(0.0, top * (1.25 + 0.1 * len(datas) + (0.04 if len(datas) == 1 else 0.0)))
    ax.legend(fontsize=9, loc="upper right", framealpha=0.95)
    if title is None:
        d0 = datas[0]
        g = f"γ = {d0['gamma']:g}, " if len(datas) == 1 else ""
        title = f"peak item displacement vs detuning ({g}ξ = {d0['damping_ratio']:g})"
    ax.set_title(title, fontsize=11)
    last = axes[-1, 0]
    if error_panel:
        last.axhline(0.0, color="0.5", lw=0.8)
        last.set_ylabel("estimate/exact − 1 [%]")
    last.set_xlabel("detuning α = (ω − Ω₁)/Ω")
    fig.tight_layout()
    return fig


def estimate_errors(
    spectrum_errors: Any,
    envelope_errors: Any,
    title: str | None = None,
    limit: float = 0.5,
    zoom: float = 0.02,
) -> Any:
    """Histograms of estimate/exact − 1 [%]: the paper's estimate (§4) and the envelope
    estimate side by side on one scale (±``limit``, errors beyond it piled into the outermost
    bins, their count written there; the ±10 % band shaded), and the envelope's alone on a
    scale of ±``zoom``."""
    fig, axes = _new(1, 3, figsize=(12.0, 3.8), gridspec_kw={"width_ratios": [1, 1, 0.8]})
    lim = 100.0 * limit
    for ax, errs, name, color, span in (
        (axes[0, 0], spectrum_errors, "estimate of §4 (the paper's)", _COLORS[0], lim),
        (axes[0, 1], envelope_errors, "envelope estimate", _COLORS[1], lim),
        (axes[0, 2], envelope_errors, f"envelope, ±{100 * zoom:g} %", _COLORS[1], 100.0 * zoom),
    ):
        e = 100.0 * np.asarray(errs, dtype=float)
        total = e.size  # NaN: no estimate (refused); counted, not drawn
        e = e[np.isfinite(e)]
        low, high = int(np.count_nonzero(e < -span)), int(np.count_nonzero(e > span))
        if span > 10.0:
            ax.axvspan(-10.0, 10.0, color="#e8f0f9", zorder=0, label="±10 %")
        ax.hist(
            np.clip(e, -span, span),
            bins=np.linspace(-span, span, 41),
            color=color,
            edgecolor="white",
            lw=0.5,
        )
        ax.axvline(0.0, color="0.4", lw=0.8)
        for count, x, ha in ((low, -span, "left"), (high, span, "right")):
            if count:
                ax.annotate(
                    f"{count} beyond",
                    (x, 0),
                    xytext=(0, 4),
                    textcoords="offset points",
                    ha=ha,
                    fontsize=8,
                )
        within = int(np.count_nonzero(np.abs(e) <= 10.0))
        head = f"{name}: {within}/{total} within ±10 %" if span > 10.0 else name
        ax.set_title(head, fontsize=10)
        ax.set_xlabel("estimate/exact − 1 [%]")
    axes[0, 0].set_ylabel("items")
    axes[0, 0].legend(fontsize=8, loc="upper left")
    if title:
        fig.suptitle(title, fontsize=11)
    fig.tight_layout()
    return fig


def _shade(ax: Any, a: np.ndarray, mask: np.ndarray, label: str, color: str = "#e8f0f9") -> None:
    """Shade the α ranges where mask holds (midpoints between grid points as edges)."""
    edges = np.concatenate([[a[0]], 0.5 * (a[1:] + a[:-1]), [a[-1]]])
    first = True
    k = 0
    while k < a.size:
        if mask[k]:
            j = k
            while j + 1 < a.size and mask[j + 1]:
                j += 1
            ax.axvspan(
                edges[k], edges[j + 1], color=color, zorder=0, label=label if first else None
            )
            first = False
            k = j + 1
        else:
            k += 1


# ---------------------------------------------------------------- response spectrum
_SPECTRUM_UNITS = {"SD": "{L}", "SV": "{L}/s", "PSV": "{L}/s", "PSA": "{L}/s²"}
_SPECTRUM_NAMES = {
    "SD": "S_D (peak displacement)",
    "SV": "S_V (peak velocity)",
    "PSV": "PSV = ω S_D",
    "PSA": "PSA = ω² S_D",
}


def response_spectrum(
    spectrum: Any,
    quantity: str = "SD",
    labels: Sequence[str] | None = None,
    units: str = "length",
    hz: bool = False,
    marks: dict[str, float] | None = None,
    logy: bool = False,
    title: str | None = None,
) -> Any:
    """A response spectrum (or several) against frequency.

    Parameters
    ----------
    spectrum : ResponseSpectrum or sequence of them
        From ``beamequip.response_spectrum``.
    quantity : {"SD", "SV", "PSV", "PSA"}
    units : str
        Length unit of S_D. The spectrum is that of x'' + 2ξωx' + ω²x = p(t), a unit-mass
        oscillator (S_D in m for p in N and the unit mass 1 kg; in for lb and 1 lb·s²/in).
    hz : bool
        Frequency axis in Hz instead of rad/s.
    marks : dict, optional
        Vertical lines at named frequencies [rad/s], e.g. {"Ω₁": 147.5}.
    """
    if quantity not in _SPECTRUM_UNITS:
        raise ValueError(f"quantity must be one of {sorted(_SPECTRUM_UNITS)}, got {quantity!r}")
    specs = [spectrum] if hasattr(spectrum, "omega") else list(spectrum)
    fig, axes = _new(1, 1, figsize=(7.5, 4.5))
    ax = axes[0, 0]
    scale = 1.0 / (2 * math.pi) if hz else 1.0
    f, ulab = (
        (1.0, units)
        if logy
        else _scale(np.concatenate([np.asarray(getattr(sp, quantity)) for sp in specs]), "")
    )
    for k, s in enumerate(specs):
        w = np.asarray(s.omega) * scale
        v = np.asarray(getattr(s, quantity)) * f
        if labels is not None:
            lab = labels[k]
        else:
            lab = f"ξ = {s.damping_ratio:g}{', residual (after the load)' if s.residual else ''}"
        ax.plot(w, v, color=_COLORS[k % len(_COLORS)], lw=1.5, label=lab)
    for name, om in (marks or {}).items():
        ax.axvline(om * scale, color="0.4", ls=":", lw=1.0)
        ax.annotate(
            name,
            (om * scale, 1.0),
            xycoords=("data", "axes fraction"),
            xytext=(3, -12),
            textcoords="offset points",
            fontsize=9,
            color="0.3",
        )
    unit = _SPECTRUM_UNITS[quantity].format(L=units)
    if logy:
        ax.set_yscale("log")
    else:
        ax.set_ylim(bottom=0.0)
        unit = f"{ulab.strip()} {unit}".strip() if f != 1.0 else unit
    ax.set_xlabel("frequency f [Hz]" if hz else "frequency ω [rad/s]")
    ax.set_ylabel(f"{_SPECTRUM_NAMES[quantity]} [{unit}]")
    ax.set_xlim(left=0.0)
    ax.legend(fontsize=9)
    ax.set_title(title or "response spectrum of the load (unit-mass oscillator)", fontsize=11)
    fig.tight_layout()
    return fig


# ------------------------------------------------------------------ the paper's figures
def fig2(data: dict[str, Any], claim: float = 0.04) -> Any:
    """Fig. 2: ρ/θ against α; (a) γ = 0.01 for each ξ, (b) ξ = 0.01 for each γ.

    ``data`` is ``beamequip.paper.fig2_data()``; the paper's claim ρ/θ < ``claim`` at
    γ = ξ = 0.01 is drawn as a dotted line. The legends sit below the panels, clear of the
    curves.
    """
    a = np.asarray(data["alpha"])
    xi = np.asarray(data["xi"])
    gam = np.asarray(data["gamma"])
    r = np.asarray(data["rho_over_theta"])
    fig, axes = _new(1, 2, figsize=(11.0, 5.0), sharey=True)
    ig = int(np.argmin(np.abs(gam - 0.01)))
    ix = int(np.argmin(np.abs(xi - 0.01)))
    for k in range(xi.size):
        axes[0, 0].plot(
            a, r[ig, k], color=_COLORS[k % len(_COLORS)], lw=1.4, label=f"ξ = {xi[k]:g}"
        )
    for k in range(gam.size):
        axes[0, 1].plot(
            a, r[k, ix], color=_COLORS[k % len(_COLORS)], lw=1.4, label=f"γ = {gam[k]:g}"
        )
    for ax, sub in zip(axes[0], (f"(a) γ = {gam[ig]:g}", f"(b) ξ = {xi[ix]:g}"), strict=True):
        ax.axhline(
            claim, color="k", ls=":", lw=1.1, label=f"paper: ρ/θ < {claim:g} at γ = ξ = 0.01"
        )
        ax.set_xlabel("detuning α")
        ax.set_title(sub, fontsize=11)
        ax.set_xlim(a[0], a[-1])
        ax.legend(
            fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=3, frameon=False
        )
    m = float(data["max_over_alpha"][ig, ix])
    am = float(abs(data["argmax_alpha"][ig, ix]))
    for ax in axes[0]:
        ax.plot([-am, am], [m, m], "kx", ms=7)
    axes[0, 0].annotate(
        f"max {m:.4f} at |α| = {am:.4g}",
        (am, m),
        xytext=(8, 6),
        textcoords="offset points",
        fontsize=8,
    )
    axes[0, 0].set_ylabel("ρ/θ (Eqs. 3.2.12–3.2.13)")
    axes[0, 0].set_ylim(0.0, min(0.3, 1.15 * float(np.nanmax(np.where(np.isfinite(r), r, 0)))))
    fig.suptitle("Fig. 2: ρ/θ of the damped tuned pair against the detuning", fontsize=12)
    fig.tight_layout()
    return fig


def fig4(data: dict[str, Any], units: str = "in/lb") -> Any:
    """Fig. 4: the damped beat of the tuned item, exact and closed form (§3.2).

    ``data`` is ``beamequip.paper.fig4_data()``; the envelope drawn is the closed form's,
    2|Σ_j c_j q_j(t)| (``closed_form_envelope``); the measured and predicted beat periods are
    given in the title. The two peak estimates are marked where ``data`` has them: the
    envelope estimate at its time (on the side of the exact history's sign there) and the §4
    estimate as a level ±.
    """
    t = np.asarray(data["t"])
    ex = np.asarray(data["exact"])
    cf = np.asarray(data["closed_form"])
    env = np.asarray(data["closed_form_envelope"])
    fig, axes = _new(1, 1, figsize=(8.5, 4.8))
    ax = axes[0, 0]
    f, ulab = _scale(ex, units)
    ax.plot(t, ex * f, color=_COLORS[0], lw=0.8, label="exact (state space)")
    ax.plot(t, cf * f, color=_COLORS[1], lw=0.8, alpha=0.75, label="closed form (§3.2)")
    ax.plot(t, env * f, "k--", lw=1.1, label="envelope of the closed form, 2|Σ c_j q_j(t)|")
    ax.plot(t, -env * f, "k--", lw=1.1)
    if "spectrum_estimate" in data:
        level = float(data["spectrum_estimate"]) * f
        ax.axhline(level, color=_COLORS[2], lw=1.0, ls=":", label="§4 estimate (±)")
        ax.axhline(-level, color=_COLORS[2], lw=1.0, ls=":")
    if "envelope_estimate" in data:
        te = float(data["envelope_time"])
        side = 1.0 if np.interp(te, t, ex) >= 0.0 else -1.0
        ax.plot(
            [te],
            [side * float(data["envelope_estimate"]) * f],
            "o",
            ms=6,
            mfc="none",
            mec="k",
            mew=1.2,
            label="envelope estimate (its peak and time)",
        )
    meas = data.get("beat_period_measured")
    pred = data["beat_period_predicted"]
    txt = (
        f"beat period measured {meas:.4g} s, predicted 2π/(θΩ) = {pred:.4g} s"
        if meas
        else f"beat period predicted 2π/(θΩ) = {pred:.4g} s"
    )
    ax.set_title(
        f"Fig. 4: damped beat of the tuned item (α = 0, γ = 0.01, ξ = 0.05)\n{txt}", fontsize=10
    )
    ax.set_xlabel("time t [s]")
    ax.set_ylabel(f"u [{ulab}]")
    ax.set_xlim(t[0], t[-1])
    ax.axhline(0.0, color="0.75", lw=0.7, zorder=0)
    ax.legend(fontsize=9, loc="upper right")
    fig.tight_layout()
    return fig


def paper_spectrum(load: Any, damping_ratio: float, fundamental: float, omega: Any = None) -> Any:
    """The displacement spectra the estimates of §4 read, for the paper's pulse: the
    whole-history S_D at the item's damping ratio ξ (the SRSS terms, Eq. 4.1.1) and the
    residual S_D of the free vibration after the pulse at ξ/2 (the tuned estimate, Eq. 4.1.5,
    reads it at Ω: each of a tuned pair's two modes carries half the item's damping, the
    pair's envelope decaying as e^{−ξΩt/2})."""
    import beamequip as be

    w = np.linspace(20.0, 1500.0, 1000) if omega is None else np.asarray(omega, dtype=float)
    specs = [
        be.response_spectrum(load, w, damping_ratio),
        be.response_spectrum(load, w, 0.5 * damping_ratio, residual=True),
    ]
    fig = response_spectrum(
        specs,
        quantity="SD",
        units="in",
        marks={"Ω₁": fundamental, "Ω₂": 4 * fundamental},
        logy=True,
        labels=[
            f"whole history, ξ = {damping_ratio:g} (SRSS terms, Eq. 4.1.1)",
            f"residual (free vibration after the pulse), ξ/2 = {0.5 * damping_ratio:g}: "
            "the tuned estimate's (Eq. 4.1.5),\neach mode of a tuned pair carrying half "
            "the item's damping",
        ],
        title=f"S_D of x'' + 2ξωx' + ω²x = p(t), p: the 1 lb × {float(load.duration):g} s "
        "pulse (unit mass)",
    )
    ax = fig.axes[0]  # the legend below the axes, clear of the curves and the marks
    ax.legend(fontsize=9, loc="upper center", bbox_to_anchor=(0.5, -0.14), frameon=False)
    fig.set_figheight(5.3)
    fig.tight_layout()
    return fig


# ------------------------------------------------------------------------- Monte Carlo
def monte_carlo(
    result: Any,
    method: str | None = None,
    units: str = "length",
    title: str | None = None,
    levels: Sequence[float] = (),
) -> Any:
    """The distribution of a Monte Carlo run's peak: a histogram (left) and the exceedance
    curve P(peak > u) on a logarithmic axis with its 95 % Wilson band (right).

    Parameters
    ----------
    result : MonteCarloResult
    method : str, optional
        The peak method shown; default the first computed.
    units : str
        Unit of the peak, for the axis labels.
    levels : sequence of float
        Limits to mark on both panels, each with its exceedance probability.
    """
    from ._montecarlo import wilson_interval

    m = method or result.methods[0]
    peaks = np.sort(np.asarray(result.peaks[m], dtype=float))
    n = peaks.size
    f, ulab = _scale(peaks, units)
    fig, axes = _new(1, 2, figsize=(10.0, 4.2))
    h, e = axes[0, 0], axes[0, 1]
    h.hist(
        peaks * f,
        bins=max(10, min(60, int(round(2 * n ** (1 / 3))))),
        color=_COLORS[0],
        alpha=0.8,
        edgecolor="white",
        linewidth=0.4,
    )
    h.set_xlabel(f"peak |u| [{ulab}]")
    h.set_ylabel("samples")
    for q, ls in ((0.5, "--"), (0.95, "-."), (0.99, ":")):
        v = float(np.quantile(peaks, q)) * f
        h.axvline(v, color="k", ls=ls, lw=1.0, label=f"{100 * q:g}% quantile {v:.4g}")
    # P(peak > u) for u in [x_k, x_k+1) of the sorted peaks: (n - 1 - k)/n (a step down at
    # each peak; 1 below the smallest, 0 from the largest on)
    k_above = n - 1 - np.arange(n)
    p = k_above / n
    lo, hi = wilson_interval(k_above, n)
    x = peaks * f
    e.fill_between(
        x, lo, hi, step="post", color=_COLORS[0], alpha=0.2, lw=0, label="95% Wilson interval"
    )
    e.step(x, p, where="post", color=_COLORS[0], lw=1.4, label="P(peak > u)")
    e.set_yscale("log")
    e.set_ylim(max(0.2 / n, 1e-7), 1.3)
    e.set_xlabel(f"u [{ulab}]")
    e.set_ylabel("exceedance probability")
    for k, level in enumerate(levels):
        c = _COLORS[(k + 1) % len(_COLORS)]
        pl, (l1, l2) = result.exceedance(level, method=m)
        lab = f"u = {level * f:.4g}: P = {pl:.3g} [{l1:.2g}, {l2:.2g}]"
        e.axvline(level * f, color=c, lw=1.0, ls="--", label=lab)
        h.axvline(level * f, color=c, lw=1.0, ls="--")
    h.legend(fontsize=8, loc="upper right", framealpha=0.95)
    e.legend(fontsize=8, loc="lower left", framealpha=0.95)
    e.grid(True, which="both", color="0.9", lw=0.5)
    if title is None:
        varied = ", ".join(result.samples) or "nothing"
        title = f"peak of item {result.item + 1} ({m}), {n} samples; varied: {varied}"
    fig.suptitle(title, fontsize=11)
    fig.tight_layout()
    return fig
