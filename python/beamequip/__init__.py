"""beamequip: equipment on a continuous structure hit by an impact force.

The structure is a beam (simply supported, the paper's case, or clamped or cantilevered) or
any structure given by its modes (``ModalStructure``, e.g. from an FE model). Modal
properties of the combined equipment–structure system (exact and by matrix perturbation),
time histories (Newmark, exact, closed form) and peak equipment response, after
*Modal properties and equipment response of an equipment–continuous structure system*.

The classes are those of the C++ core ``beamequip._core``, loaded on first use: importing
``beamequip.reference``, the pure-NumPy twin with the same names (used by the tests and the
benchmarks), does not load the core. Units are the user's, consistent; frequencies are
angular [rad/s].
"""

from __future__ import annotations

import importlib
from importlib import metadata as _metadata
from typing import TYPE_CHECKING, Any

from ._errors import InvalidArgumentError
from ._warnings import AccuracyWarning

if TYPE_CHECKING:  # the names the core provides, for type checkers
    from ._core import (
        ALPHA_MAX,
        CANCELLATION,
        DEFAULT_TUNING_THRESHOLD,
        DOMINANT_SHARE,
        ENVELOPE_TOLERANCE,
        ENVELOPE_WARNING,
        ESTIMATE_METHODS,
        FIRST_ORDER_MARGIN,
        GROUP_COUPLING,
        MAX_COUNT,
        MAX_EIGENVALUE_SPREAD,
        MAX_STEPS,
        MODAL_CONDITION_FLOOR,
        MODE_METHODS,
        NEAR_CLAMPED_END,
        NEAR_DOUBLE,
        NEAR_PINNED_END,
        NODE_TOLERANCE,
        PARTICIPATION,
        PEAK_METHODS,
        PI,
        POLISH_ACCEPTANCE,
        POLISH_SEPARATION,
        REFINE_REGIONS,
        RESONANT,
        RESPONSE_METHODS,
        SPECTRUM_GUARD,
        STEPS_PER_PERIOD,
        SUPPORTS,
        TRUNCATION_FACTOR,
        UNCOUPLED,
        VALIDATED_DAMPING,
        VALIDATED_MASS_RATIO,
        Beam,
        Cluster,
        EnvelopeEstimate,
        Equipment,
        ImpactLoad,
        ModalResult,
        ModalStructure,
        PeakEstimate,
        PoleModel,
        ResponseSpectrum,
        Structure,
        System,
        TimeHistory,
        TunedPair,
        pole_model,
        required_n_modes,
        response_spectrum,
        truncation_tail,
    )
    from ._montecarlo import MonteCarloInterrupted, MonteCarloResult, monte_carlo
    from ._sweep import SweepResult, sweep


def _version() -> str:
    """The version of pyproject.toml, as installed (the core's build_info has the same)."""
    try:
        return _metadata.version("beamequip")
    except _metadata.PackageNotFoundError:  # a source tree on sys.path, not installed
        return "0+unknown"


__version__ = _version()

_CORE_NAMES = frozenset(
    {
        "ALPHA_MAX",
        "CANCELLATION",
        "DEFAULT_TUNING_THRESHOLD",
        "DOMINANT_SHARE",
        "ENVELOPE_TOLERANCE",
        "ENVELOPE_WARNING",
        "ESTIMATE_METHODS",
        "FIRST_ORDER_MARGIN",
        "GROUP_COUPLING",
        "MAX_EIGENVALUE_SPREAD",
        "MODE_METHODS",
        "NEAR_DOUBLE",
        "NODE_TOLERANCE",
        "PARTICIPATION",
        "PEAK_METHODS",
        "PI",
        "REFINE_REGIONS",
        "RESONANT",
        "RESPONSE_METHODS",
        "SPECTRUM_GUARD",
        "STEPS_PER_PERIOD",
        "SUPPORTS",
        "TRUNCATION_FACTOR",
        "MODAL_CONDITION_FLOOR",
        "NEAR_CLAMPED_END",
        "NEAR_PINNED_END",
        "MAX_STEPS",
        "MAX_COUNT",
        "POLISH_ACCEPTANCE",
        "POLISH_SEPARATION",
        "UNCOUPLED",
        "VALIDATED_DAMPING",
        "VALIDATED_MASS_RATIO",
        "Beam",
        "Cluster",
        "EnvelopeEstimate",
        "Equipment",
        "ImpactLoad",
        "ModalResult",
        "ModalStructure",
        "PeakEstimate",
        "PoleModel",
        "ResponseSpectrum",
        "Structure",
        "System",
        "TimeHistory",
        "TunedPair",
        "pole_model",
        "required_n_modes",
        "response_spectrum",
        "truncation_tail",
    }
)
_SWEEP_NAMES = frozenset({"SweepResult", "sweep"})
_MONTE_CARLO_NAMES = frozenset({"MonteCarloInterrupted", "MonteCarloResult", "monte_carlo"})

__all__ = sorted(
    _CORE_NAMES
    | _SWEEP_NAMES
    | _MONTE_CARLO_NAMES
    | {"AccuracyWarning", "InvalidArgumentError", "build_info"}
)


def __getattr__(name: str) -> Any:
    """The core's names, imported from ``beamequip._core`` when first asked for."""
    if name in _CORE_NAMES:
        value = getattr(importlib.import_module("._core", __name__), name)
    elif name in _SWEEP_NAMES:
        value = getattr(importlib.import_module("._sweep", __name__), name)
    elif name in _MONTE_CARLO_NAMES:
        value = getattr(importlib.import_module("._montecarlo", __name__), name)
    else:
        raise AttributeError(f"module 'beamequip' has no attribute {name!r}")
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))


def build_info() -> dict[str, Any]:
    """How the C++ core was built.

    Returns
    -------
    dict
        ``version``, ``eigen_version``, ``eigen_source`` ('system': Debian's libeigen3-dev
        found by CMake; 'cmeel': the cmeel-eigen wheel of the build environment),
        ``eigen_dir``, ``compiler``, ``build_type``.
    """
    from ._core import build_info as _build_info

    return dict(_build_info())
