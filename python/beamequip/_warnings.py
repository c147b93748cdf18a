"""The warning category of beamequip (pure Python: shared by the core and the NumPy twin)."""


class AccuracyWarning(UserWarning):
    """A result computed correctly that may still mislead: a perturbation estimate beyond the
    validated mass ratios, an item near the tuning threshold, a time step too coarse for the
    modes that matter, or too few beam modes for the items and the load. ``docs/errors.md``
    lists the rules."""
