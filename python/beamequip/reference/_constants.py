"""Every number the twin's rules are built on, each defined once (the core's are in
``cpp/include/beamequip/constants.hpp`` and ``beamequip._core``; the tests hold them equal)."""

from __future__ import annotations

import math

__all__ = [
    "ALPHA_MAX",
    "DEFAULT_TUNING_THRESHOLD",
    "DOMINANT_SHARE",
    "ENVELOPE_TOLERANCE",
    "ENVELOPE_WARNING",
    "FIRST_ORDER_MARGIN",
    "GROUP_COUPLING",
    "PARTICIPATION",
    "REFINE_REGIONS",
    "NEAR_DOUBLE",
    "CANCELLATION",
    "MODAL_CONDITION_FLOOR",
    "NEAR_CLAMPED_END",
    "NEAR_PINNED_END",
    "MAX_STEPS",
    "MAX_COUNT",
    "POLISH_ACCEPTANCE",
    "POLISH_SEPARATION",
    "UNCOUPLED",
    "RESONANT",
    "SPECTRUM_GUARD",
    "MAX_EIGENVALUE_SPREAD",
    "NODE_TOLERANCE",
    "PI",
    "STEPS_PER_PERIOD",
    "TRUNCATION_FACTOR",
    "VALIDATED_DAMPING",
    "VALIDATED_MASS_RATIO",
]

PI: float = math.pi
"""π to the precision of a double."""

NODE_TOLERANCE: float = 1e-8
"""|φ_i| at or below this times the mode's amplitude (|sin(iπx/L)| on the simply supported
beam) counts as a node of mode i: no coupling (``Structure.is_node``)."""

DEFAULT_TUNING_THRESHOLD: float = 3.0
r"""Default :math:`\tau`: item and mode are tuned when :math:`|\alpha| \le 3\gamma^{1/2}`.

At the switch the detuned formulas miss the pair's own level shift, a relative frequency error
of about :math:`\gamma^{1/2}/(4\tau)`; keeping it within the paper's "about 3%" for every
γ <= 0.1 needs τ >= 2.64. The switch's mode-shape error is about :math:`1/(64\tau^6)` = 2e-5 at
τ = 3 (``docs/derivation.md`` Part II §5 has the α-sweep behind these numbers).
"""

ALPHA_MAX: float = 6.0 - 4.0 * math.sqrt(2.0)
r"""Largest |α| ever treated as tuned: 6 − 4√2 = 0.343, i.e. ω/Ω_l within (1/√2, √2)
(``docs/derivation.md`` Part II §4)."""

VALIDATED_MASS_RATIO: float = 0.1
"""Largest effective mass ratio the validation tables cover (Tables 1–2)."""

VALIDATED_DAMPING: float = 0.1
"""Largest damping ratio of a tuned item at which the first-order closed form is checked
(``python bench/envelope_checks.py damping``); beyond it the advisory W8."""

STEPS_PER_PERIOD: float = 20.0
"""20 steps per period: Newmark period error (ω dt)²/12 < 0.8%, peak sampling loss 1.2%."""

MAX_EIGENVALUE_SPREAD: float = 1e12
"""Largest λ_max/λ_min that exact modes accept (ε·1e12 = 2e-4: four digits left in the lowest
shape)."""

TRUNCATION_FACTOR: float = 3.0
"""The retained beam modes reach this multiple of the highest item frequency and of 2π/t_rise."""

# ---- the envelope estimate (docs/derivation.md (Part IV))

ENVELOPE_TOLERANCE: float = 0.01
"""Default share of the estimate the poles left out of the phased sum may carry (their bound)."""

ENVELOPE_WARNING: float = 0.10
"""An envelope estimate whose diagnostics allow more than this error is flagged (rule W5)."""

SPECTRUM_GUARD: float = 0.15
"""The §4 estimate is flagged where it differs from the envelope estimate by more (rule W6)."""

GROUP_COUPLING: float = 0.1
"""First-order modes form one Ritz group when |K_ab − λ̄M_ab| + ω̄|C_ab| > 0.1 |λ_a − λ_b|."""

RESONANT: float = 0.3
"""An item is at resonance with a pole s when |m s² + κ(s)| < 0.3 |κ(s)|."""

FIRST_ORDER_MARGIN: float = 8.0
"""A beam mode's pole left out of the sum is made exact first when its first-order bound exceeds
tolerance/8 of the estimate (an item mode's pole always is; Part IV §3)."""

PARTICIPATION: float = 0.3
"""An item takes part in a mode when |m_r^½ ψ_r| is at least 0.3 of the mode's largest entry."""

REFINE_REGIONS: int = 4
"""A pole that found no exact root of its own tries this many sets of poles: its Ritz group, then
that grown by the group of the nearest pole outside it, and so on (Part IV §2)."""

NEAR_DOUBLE: float = 1e-3
"""Two poles within this relative distance (a pole and its conjugate too) are nearly double."""

CANCELLATION: float = 100.0
"""A summed pole of a nearly double pair whose term exceeds this times the item's estimate
cancels against its partner (a damped tuned pair near its exceptional point): the refined
model's residues lose their digits there, and the envelope estimate takes the exact model
(Part IV §5)."""

UNCOUPLED: float = 1e-7
"""A summed beam-mode pole within this relative distance of the mode's uncoupled pole, carrying
at least the tolerance of the estimate: the items all but uncoupled from the mode (an item
within a few 1e-6 L of a support), where the refined residues are unreliable; the envelope
estimate takes the exact model (Part IV §5)."""

DOMINANT_SHARE: float = 0.05
"""A pole is dominant at the peak when it carries at least 5 % of u_r there."""

POLISH_SEPARATION: float = 1e-3
"""The polish of the exact solution's complex modes (docs/derivation.md, Part I §4, "Weakly
coupled items") solves each entry off its own resonance from its row of Eq. 1.6 where the
row's denominator is at least this share of the sum of its terms' magnitudes; the entries
nearer resonance, and always the nearest (the mode's carrier), are kept."""

POLISH_ACCEPTANCE: float = 1e-8
"""The polish may move an entry by at most this share of the mode's largest; beyond it (a solve
gone astray: the solved items' system nearly singular) the dense vector is kept."""

NEAR_CLAMPED_END: float = 1.0
"""Within β x <= this of a clamped end a beam's mode shape is taken without the exponential
form, which cancels there (good to eps / (β x)² relative only; docs/derivation.md, Part V §3);
at 1 the two forms meet to round-off."""

NEAR_PINNED_END: float = 1.0
"""Within β (L − x) <= this of the pinned end x = L of a clamped–pinned beam its mode shape is
taken in the form about that end, A sin t + B sinh t (the exponential form cancels there, good
to eps / (β (L − x)) relative only; docs/derivation.md, Part V §3); at 1 the two meet to
round-off."""

MAX_STEPS: int = 2147483646
"""The most steps of dt a time grid may take (the core's step count is an int; kMaxSteps)."""

MAX_COUNT: int = 1000000000
"""The largest count the API takes (modes, segments, a mode number): an int in the core
(kMaxCount)."""

MODAL_CONDITION_FLOOR: float = 1e-4
"""A complex mode with |a| / (2 |s| Σ_k M̄_kk |y_k|²) below this, a = yᵀ(2sM̄ + C̄)y, is nearly
defective (a pair near its exceptional point): it keeps its dense shape and load factor, with
no polish or symmetric normalization."""
