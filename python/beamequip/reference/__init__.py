"""Pure-NumPy twin of the beamequip C++ core.

Same names, signatures, attributes and error messages as the compiled
``beamequip`` package (the contract is ``docs/api.md``); it exists to check
the core against and to benchmark it. Everything is NumPy: no SciPy.

Public names: :class:`Beam`, :class:`Equipment`, :class:`ImpactLoad`,
:class:`System`, :class:`ModalResult`, :class:`TimeHistory`.
"""

from .beam import Beam
from .equipment import Equipment
from .load import ImpactLoad
from .results import ModalResult, TimeHistory
from .system import System

__all__ = ["Beam", "Equipment", "ImpactLoad", "System", "ModalResult", "TimeHistory"]
