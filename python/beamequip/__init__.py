"""beamequip: equipment on a simply supported beam hit by an impact force.

Modal properties of the combined equipment–beam system (exact and by matrix perturbation),
time histories (Newmark, exact) and peak equipment response, after
*Modal properties and equipment response of an equipment–continuous structure system*.

The classes are those of the C++ core ``beamequip._core``; ``beamequip.reference`` is a
pure-NumPy twin with the same names, used by the tests and the benchmarks.
Units are the user's, consistent; frequencies are angular [rad/s].
"""

from __future__ import annotations

from typing import Any

from ._warnings import AccuracyWarning
from ._core import (
    Beam,
    Cluster,
    Equipment,
    ImpactLoad,
    ModalResult,
    PeakEstimate,
    ResponseSpectrum,
    System,
    TimeHistory,
    TunedPair,
    response_spectrum,
)
from ._core import build_info as _build_info
from ._sweep import SweepResult, sweep

__version__ = "0.1.0"

__all__ = [
    "AccuracyWarning",
    "Beam",
    "Cluster",
    "Equipment",
    "ImpactLoad",
    "ModalResult",
    "PeakEstimate",
    "ResponseSpectrum",
    "SweepResult",
    "System",
    "TimeHistory",
    "TunedPair",
    "build_info",
    "response_spectrum",
    "sweep",
]


def build_info() -> dict[str, Any]:
    """How the C++ core was built.

    Returns
    -------
    dict
        ``version``, ``eigen_version``, ``eigen_source`` ('system': Debian's libeigen3-dev
        found by CMake; 'cmeel': the cmeel-eigen wheel of the build environment),
        ``eigen_dir``, ``compiler``, ``build_type``.
    """
    return dict(_build_info())
