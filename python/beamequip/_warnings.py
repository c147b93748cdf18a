"""The warning category of beamequip (pure Python: shared by the core and the NumPy twin)."""

from __future__ import annotations


class AccuracyWarning(UserWarning):
    """A result computed correctly that may still mislead: a perturbation estimate beyond the
    validated mass ratios, an item near the tuning threshold, a time step too coarse for the
    modes that matter, or too few beam modes for the items and the load. ``docs/errors.md``
    lists the rules.

    Attributes
    ----------
    rule : str
        "mass_ratio" (W1), "tuning_threshold" (W2), "time_step" (W3), "truncation" (W4),
        "envelope" (W5), "spectrum_vs_envelope" (W6), "window" (W7), "damping" (W8), or "" for
        a summary.
    item : int or None
        The equipment index (0-based) the warning is about, None if it is about the system.
    """

    def __init__(self, message: str, rule: str = "", item: int | None = None) -> None:
        super().__init__(message)
        self.rule = rule
        self.item = item
