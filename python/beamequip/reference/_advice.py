"""Accuracy advisories, the twin of cpp/src/advice.cpp: the same rules and the same messages.

Each function returns a list of messages; :func:`warn` issues them as
:class:`beamequip.AccuracyWarning`. The rules are listed in ``docs/errors.md``.
"""

from __future__ import annotations

import math
import warnings
from typing import Any

from .._warnings import AccuracyWarning
from ._validate import fmt
from .perturbation import ALPHA_MAX

VALIDATED_MASS_RATIO = 0.1
"""Largest effective mass ratio the validation tables cover (Tables 1–2)."""
STEPS_PER_PERIOD = 20.0
"""20 steps per period: Newmark period error (ω dt)²/12 < 0.8%, peak sampling loss 1.2%."""


def perturbation_advice(system: Any, tau: float) -> list[str]:
    """Couplings γ_ri beyond the validated range; items detuned but within 1.5x of the threshold."""
    out = []
    beam = system.beam
    n = system.n_modes
    Om = beam.frequencies(n)
    node = 1e-8 * math.sqrt(2.0 / (beam.rhoA * beam.L))
    for r, e in enumerate(system.equipment):
        w = e.frequency
        phi = beam.mode_shapes(n, e.x)
        gmax, imax = 0.0, 0
        worst, iworst, worst_alpha, worst_edge = 0.0, 0, 0.0, 0.0
        for i in range(n):
            if abs(phi[i]) <= node:
                continue
            g = math.sqrt(e.mass) * phi[i]
            if g * g > gmax:
                gmax, imax = g * g, i + 1
            alpha = abs(w - Om[i]) / (0.5 * (w + Om[i]))
            edge = min(tau * abs(g), ALPHA_MAX)
            if edge < alpha <= 1.5 * edge and edge / alpha > worst:  # alpha > edge >= 0 here
                worst, iworst, worst_alpha, worst_edge = edge / alpha, i + 1, alpha, edge
        if iworst:
            out.append(
                f"equipment[{r}] is treated as detuned from beam mode {iworst} with |alpha| = "
                f"{fmt(worst_alpha)}, within 1.5x of the tuning threshold "
                f"min(tau*gamma^(1/2), 0.343) = {fmt(worst_edge)}: the detuned formulas are least "
                "accurate there; compare with method='exact'"
            )
        if gmax > VALIDATED_MASS_RATIO:
            out.append(
                f"equipment[{r}] has the effective mass ratio gamma = {fmt(gmax)} against beam "
                f"mode {imax}, beyond {fmt(VALIDATED_MASS_RATIO)}, the largest the validation "
                "tables cover (Tables 1-2: tuned frequency errors up to 3.2% for mode 1, 7.4% for "
                "mode 3 at 0.1); compare with method='exact'"
            )
    return out


def time_step_advice(system: Any, dt: float) -> list[str]:
    """Every exact mode up to 3x max(item frequencies, Ω_1) needs 20 steps per period."""
    w_items = float(system.beam.frequencies(1)[0])
    for e in system.equipment:
        w_items = max(w_items, e.frequency)
    limit = 2.0 * math.pi / (STEPS_PER_PERIOD * dt)
    needed = 3.0 * w_items
    if needed > limit:
        return [
            f"dt = {fmt(dt)} s gives fewer than {fmt(STEPS_PER_PERIOD)} steps per period to modes "
            f"up to {fmt(needed)} rad/s (3x the highest item or fundamental frequency): use dt <= "
            f"{fmt(2.0 * math.pi / (STEPS_PER_PERIOD * needed))} s for period errors below 0.8%"
        ]
    return []


def truncation_advice(system: Any, load: Any) -> list[str]:
    """Ω_n should reach max(3x the highest item frequency, 3·2π/t_rise).

    t_rise = max|p| / max|dp/dt| over the load's sloped pieces (its length if none is sloped).
    """
    w_items = max((e.frequency for e in system.equipment), default=0.0)
    t, p = [float(v) for v in load.times], [float(v) for v in load.values]
    slope = max(abs(p[k] - p[k - 1]) / (t[k] - t[k - 1]) for k in range(1, len(t)))
    pmax = max(abs(v) for v in p)
    t_min = pmax / slope if slope > 0.0 and pmax > 0.0 else t[-1] - t[0]
    needed = max(3.0 * w_items, 6.0 * math.pi / t_min)
    top = float(system.beam.frequencies(system.n_modes)[-1])
    if top < needed:
        n = system.n_modes
        while float(system.beam.frequencies(n)[-1]) < needed and n < 100000:
            n += 1
        return [
            f"n_modes = {system.n_modes} retains beam modes up to {fmt(top)} rad/s, below "
            f"{fmt(needed)} rad/s = max(3x the highest item frequency, 3x 2pi/{fmt(t_min)} s, the "
            f"load's rise time): use n_modes >= {n}"
        ]
    return []


def warn(messages: list[str]) -> None:
    """Issue each message as an AccuracyWarning (attributed to the caller of the API)."""
    for msg in messages:
        warnings.warn(msg, AccuracyWarning, stacklevel=3)
