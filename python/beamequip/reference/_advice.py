"""Accuracy advisories, the twin of cpp/src/advice.cpp: the same rules and the same messages.

Each rule returns a list of :class:`Advice`; :func:`warn` issues them as
:class:`beamequip.AccuracyWarning` (with ``rule`` and ``item``). The rules are listed in
``docs/errors.md``; which rule goes with which method is decided in :mod:`.analysis` only.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._warnings import AccuracyWarning
from ._constants import (
    ENVELOPE_WARNING,
    PI,
    SPECTRUM_GUARD,
    STEPS_PER_PERIOD,
    TRUNCATION_FACTOR,
    VALIDATED_DAMPING,
    VALIDATED_MASS_RATIO,
)
from ._validate import fail, fmt
from .perturbation import detuning, perturbation_tuned_pairs, tuning_edge
from .structure import MAX_MODES

__all__ = [
    "Advice",
    "damping_advice",
    "envelope_advice",
    "spectrum_guard_advice",
    "perturbation_advice",
    "required_n_modes",
    "rise_time",
    "time_step_advice",
    "truncation_advice",
    "truncation_frequency",
    "truncation_tail",
    "warn",
]


@dataclass(frozen=True)
class Advice:
    """One advisory: its rule ("mass_ratio", "tuning_threshold", "time_step", "truncation",
    "envelope", "spectrum_vs_envelope", "window", "damping"), the equipment index it is about
    (None for the whole system) and the sentence."""

    rule: str
    item: int | None
    message: str


def perturbation_advice(system: Any, tau: float) -> list[Advice]:
    """W1: couplings γ_ri beyond the validated range; W2: items detuned but within 1.5x of the
    tuning threshold."""
    out = []
    st = system.structure
    n = system.n_modes
    Om = st.frequencies(n)
    for r, e in enumerate(system.equipment):
        w = e.frequency
        phi = st.mode_shapes(n, e.x)
        gmax, imax = 0.0, 0
        worst, iworst, worst_alpha, worst_edge = 0.0, 0, 0.0, 0.0
        for i in range(n):
            if st.is_node_value(i + 1, phi[i]):
                continue
            g = math.sqrt(e.mass) * phi[i]
            if g * g > gmax:
                gmax, imax = g * g, i + 1
            alpha = abs(detuning(w, Om[i]))
            edge = tuning_edge(tau, g)
            if edge < alpha <= 1.5 * edge and edge / alpha > worst:  # alpha > edge >= 0 here
                worst, iworst, worst_alpha, worst_edge = edge / alpha, i + 1, alpha, edge
        if iworst:
            out.append(
                Advice(
                    "tuning_threshold",
                    r,
                    f"equipment[{r}] is treated as detuned from beam mode {iworst} with |alpha| = "
                    f"{fmt(worst_alpha)}, within 1.5x of the tuning threshold "
                    f"min(tau*gamma^(1/2), 0.343) = {fmt(worst_edge)}: the detuned formulas are least "
                    "accurate there; compare with method='exact'",
                )
            )
        if gmax > VALIDATED_MASS_RATIO:
            out.append(
                Advice(
                    "mass_ratio",
                    r,
                    f"equipment[{r}] has the effective mass ratio gamma = {fmt(gmax)} against beam "
                    f"mode {imax}, beyond {fmt(VALIDATED_MASS_RATIO)}, the largest the validation "
                    "tables cover (Tables 1-2: tuned frequency errors up to 3.2% for mode 1, 7.4% for "
                    "mode 3 at 0.1); compare with method='exact'",
                )
            )
    return out


def damping_advice(system: Any, tau: float) -> list[Advice]:
    """W8 (the first-order closed form and §4): an item of a tuned pair
    (``perturbation_tuned_pairs``, the one definition) whose damping ratio exceeds
    VALIDATED_DAMPING, for its lowest such mode. The pairs are formed only where some item is
    damped that much."""
    out: list[Advice] = []
    zeta = [e.damping_ratio for e in system.equipment]
    if not any(z > VALIDATED_DAMPING for z in zeta):
        return out
    warned: set[int] = set()
    for p in perturbation_tuned_pairs(system, tau):  # by item, then mode
        if p.item in warned or not zeta[p.item] > VALIDATED_DAMPING:
            continue
        warned.add(p.item)
        out.append(
            Advice(
                "damping",
                p.item,
                f"equipment[{p.item}] has the damping ratio {fmt(zeta[p.item])} and is tuned to "
                f"beam mode {p.mode}, beyond {fmt(VALIDATED_DAMPING)}, the largest at which the "
                "first-order closed form of a tuned pair is checked (it takes damping as "
                "small): use method='envelope' or compare with method='exact'",
            )
        )
    return out


def time_step_advice(system: Any, dt: float) -> list[Advice]:
    """W3: every exact mode up to 3x max(item frequencies, Ω_1) needs 20 steps per period."""
    w_items = float(system.structure.frequencies(1)[0])
    for e in system.equipment:
        w_items = max(w_items, e.frequency)
    limit = 2.0 * math.pi / (STEPS_PER_PERIOD * dt)
    needed = 3.0 * w_items
    if needed > limit:
        return [
            Advice(
                "time_step",
                None,
                f"dt = {fmt(dt)} s gives fewer than {fmt(STEPS_PER_PERIOD)} steps per period to modes "
                f"up to {fmt(needed)} rad/s (3x the highest item or fundamental frequency): use dt <= "
                f"{fmt(2.0 * math.pi / (STEPS_PER_PERIOD * needed))} s for period errors below 0.8%",
            )
        ]
    return []


def rise_time(load: Any) -> float:
    """max|p| / max|dp/dt| over the load's sloped pieces (its length if none is sloped) [s]."""
    t, p = [float(v) for v in load.times], [float(v) for v in load.values]
    slope = max(abs(p[k] - p[k - 1]) / (t[k] - t[k - 1]) for k in range(1, len(t)))
    pmax = max(abs(v) for v in p)
    return pmax / slope if slope > 0.0 and pmax > 0.0 else t[-1] - t[0]


def truncation_frequency(equipment: Any, load: Any = None) -> float:
    """3 x the highest item frequency and (with a load) 3 x 2π/rise_time [rad/s]."""
    needed = TRUNCATION_FACTOR * max((e.frequency for e in equipment), default=0.0)
    if load is not None:
        needed = max(needed, TRUNCATION_FACTOR * 2.0 * math.pi / rise_time(load))
    return needed


def _modes_reaching(structure: Any, needed: float, start: int) -> int:
    """The smallest n >= start with Ω_n >= needed (past the structure's last mode when none
    reaches it)."""
    return max(start, 1, structure.modes_below(needed) + 1)


def required_n_modes(structure: Any, equipment: Any, load: Any = None) -> int:
    """The automatic n_modes: every mode of a ModalStructure; on a beam the truncation rule,
    the smallest n with Ω_n >= :func:`truncation_frequency` (at most MAX_MODES)."""
    # the points as System checks them (an item or a load off the structure returned a count)
    equipment = list(equipment)
    for r, e in enumerate(equipment):
        structure.check_point(f"equipment[{r}].x", e.x, item=r)
    if load is not None:
        structure.check_point("load.x", load.x)
    if structure.bounded:
        return int(structure.mode_count)
    return min(
        _modes_reaching(structure, truncation_frequency(list(equipment), load), 1), MAX_MODES
    )


def truncation_tail(n: int) -> float:
    """Σ_{i>n} i⁻⁴ / ζ(4): the largest share of a static deflection the modes above n carry."""
    if n < 1:
        fail("n", ">= 1", n, shown=str(n))
    N = n + 1001.0
    tail = 1.0 / (3.0 * N**3) + 1.0 / (2.0 * N**4) + 2.0 / (3.0 * N**5)
    for i in range(n + 1000, n, -1):
        tail += (1.0 / i) ** 4
    return tail / (math.pi**4 / 90.0)


def truncation_advice(system: Any, load: Any) -> list[Advice]:
    """W4: Ω_n below :func:`truncation_frequency` of the items and the load."""
    needed = truncation_frequency(system.equipment, load)
    st = system.structure
    top = float(st.frequencies(system.n_modes)[-1])
    if top < needed:
        n = min(_modes_reaching(st, needed, system.n_modes), MAX_MODES)
        if st.bounded and n > st.mode_count:
            remedy = f"give the structure modes up to {fmt(needed)} rad/s (it has {st.mode_count})"
        else:
            remedy = f"use n_modes >= {n}"
        return [
            Advice(
                "truncation",
                None,
                f"n_modes = {system.n_modes} retains {'' if st.bounded else 'beam '}modes up to "
                f"{fmt(top)} rad/s, below {fmt(needed)} rad/s = max(3x the highest item "
                f"frequency, 3x 2pi/{fmt(rise_time(load))} s, the load's rise time): {remedy}",
            )
        ]
    return []


def _peaks_at_the_window_end(e: Any) -> bool:
    """W7: the peak within half a period of the dominant pole (largest |share|) from t_end."""
    if not e.estimate > 0.0:
        return False
    half_period = 0.0
    if len(e.shares):
        j = int(np.argmax(np.abs(e.shares)))
        half_period = PI / float(e.frequencies[j])
    return bool(e.t_end - e.time <= max(half_period, 1e-9 * e.t_end))


def envelope_advice(estimates: Any) -> list[Advice]:
    """W5: an unrefined summed pole, or neglected poles beyond ENVELOPE_WARNING of the
    estimate; W7: the peak within half a period of the end of the window."""
    out = []
    for e in estimates:
        r = e.item
        if not e.refined:
            out.append(
                Advice(
                    "envelope",
                    r,
                    f"equipment[{r}]: the envelope estimate sums a first-order pole that could not "
                    "be refined to its exact root, so it may be off by more than "
                    f"{fmt(100.0 * ENVELOPE_WARNING)}%; compare with modes='exact'",
                )
            )
        if e.estimate > 0.0 and e.neglected > ENVELOPE_WARNING * e.estimate:
            out.append(
                Advice(
                    "envelope",
                    r,
                    f"equipment[{r}]: the poles left out of the envelope's phased sum may carry up "
                    f"to {fmt(100.0 * e.neglected / e.estimate)}% of its estimate; lower the "
                    "tolerance, or compare with method='exact'",
                )
            )
        if _peaks_at_the_window_end(e):
            out.append(
                Advice(
                    "window",
                    r,
                    f"equipment[{r}]: the envelope estimate peaks within half a period of its "
                    f"dominant pole from the end of the window, t_end = {fmt(e.t_end)} s; the "
                    "response may still rise after it (a longer t_end may give a larger peak)",
                )
            )
    return out


def spectrum_guard_advice(spectrum: Any, envelope: Any) -> list[Advice]:
    """W6: items whose §4 estimate is more than 15 % from the envelope estimate."""
    out = []
    for r, (s, e) in enumerate(zip(spectrum, envelope, strict=False)):
        if not e.estimate > 0.0:
            continue
        d = s.estimate / e.estimate - 1.0
        if abs(d) > SPECTRUM_GUARD:
            out.append(
                Advice(
                    "spectrum_vs_envelope",
                    r,
                    f"equipment[{r}]: the estimate of §4 (formula '{s.formula}') is "
                    f"{fmt(100.0 * d)}% from the envelope estimate {fmt(e.estimate)}, more than "
                    f"{fmt(100.0 * SPECTRUM_GUARD)}%: the paper's formula is off here; use "
                    "method='envelope'",
                )
            )
    return out


def warn(advice: list[Advice], stacklevel: int = 3) -> None:
    """Issue each advisory as an AccuracyWarning (attributed to the caller of the API)."""
    for a in advice:
        warnings.warn(AccuracyWarning(a.message, rule=a.rule, item=a.item), stacklevel=stacklevel)
