"""Pure-NumPy twin of the beamequip C++ core.

Same names, signatures, attributes and error messages as the compiled
``beamequip`` package (the contract is ``docs/api.md``); it exists to check
the core against and to benchmark it. Everything is NumPy: no SciPy.

Public names: :class:`Beam`, :class:`Equipment`, :class:`ImpactLoad`,
:class:`System`, :class:`ModalResult`, :class:`TimeHistory`,
:func:`response_spectrum`, :class:`ResponseSpectrum`, :class:`PeakEstimate`,
:class:`TunedPair`, :class:`Cluster`.
"""

from .beam import Beam
from .equipment import Equipment
from .load import ImpactLoad
from .perturbation import Cluster, TunedPair
from .response import PeakEstimate
from .results import ModalResult, TimeHistory
from .spectrum import ResponseSpectrum, response_spectrum
from .system import System

__all__ = [
    "Beam",
    "Equipment",
    "ImpactLoad",
    "System",
    "ModalResult",
    "TimeHistory",
    "ResponseSpectrum",
    "response_spectrum",
    "PeakEstimate",
    "TunedPair",
    "Cluster",
]
