"""Pure-NumPy twin of the beamequip C++ core.

Same names, signatures, attributes and error messages as the compiled
``beamequip`` package (the contract is ``docs/api.md``, which also says which parts are
independent checks and which are ports of the core); it exists to check the core against and
to benchmark it. Everything is NumPy (no SciPy), and it imports without the compiled core:
``import beamequip.reference`` never loads ``beamequip._core``.

Public names: :class:`Structure`, :class:`Beam`, :class:`ModalStructure`, :data:`SUPPORTS`,
:class:`Equipment`, :class:`ImpactLoad`,
:class:`System`, :class:`ModalResult`, :class:`TimeHistory`,
:func:`response_spectrum`, :class:`ResponseSpectrum`, :class:`PeakEstimate`,
:class:`TunedPair`, :class:`Cluster`, :class:`EnvelopeEstimate`, :class:`PoleModel`,
:func:`pole_model`, :func:`required_n_modes`, :func:`truncation_tail`, and the constants of
:mod:`._constants`.
"""

from ._advice import required_n_modes, truncation_tail
from ._constants import (
    ALPHA_MAX,
    CANCELLATION,
    DEFAULT_TUNING_THRESHOLD,
    DOMINANT_SHARE,
    ENVELOPE_TOLERANCE,
    ENVELOPE_WARNING,
    FIRST_ORDER_MARGIN,
    GROUP_COUPLING,
    MAX_COUNT,
    MAX_EIGENVALUE_SPREAD,
    MAX_STEPS,
    MODAL_CONDITION_FLOOR,
    NEAR_CLAMPED_END,
    NEAR_DOUBLE,
    NEAR_PINNED_END,
    NODE_TOLERANCE,
    PARTICIPATION,
    PI,
    POLISH_ACCEPTANCE,
    POLISH_SEPARATION,
    REFINE_REGIONS,
    RESONANT,
    SPECTRUM_GUARD,
    STEPS_PER_PERIOD,
    TRUNCATION_FACTOR,
    UNCOUPLED,
    VALIDATED_DAMPING,
    VALIDATED_MASS_RATIO,
)
from .analysis import ESTIMATE_METHODS, MODE_METHODS, PEAK_METHODS, RESPONSE_METHODS
from .beam import SUPPORTS, Beam
from .envelope import EnvelopeEstimate
from .equipment import Equipment
from .load import ImpactLoad
from .modal_structure import ModalStructure
from .perturbation import Cluster, TunedPair
from .poles import PoleModel, pole_model
from .response import PeakEstimate
from .results import ModalResult, TimeHistory
from .spectrum import ResponseSpectrum, response_spectrum
from .structure import Structure
from .system import System

__all__ = [
    "Structure",
    "Beam",
    "ModalStructure",
    "SUPPORTS",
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
    "EnvelopeEstimate",
    "PoleModel",
    "pole_model",
    "required_n_modes",
    "truncation_tail",
    "ALPHA_MAX",
    "DEFAULT_TUNING_THRESHOLD",
    "DOMINANT_SHARE",
    "ENVELOPE_TOLERANCE",
    "ENVELOPE_WARNING",
    "FIRST_ORDER_MARGIN",
    "GROUP_COUPLING",
    "MAX_EIGENVALUE_SPREAD",
    "NEAR_DOUBLE",
    "CANCELLATION",
    "PARTICIPATION",
    "NODE_TOLERANCE",
    "PI",
    "REFINE_REGIONS",
    "RESONANT",
    "SPECTRUM_GUARD",
    "STEPS_PER_PERIOD",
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
    "ESTIMATE_METHODS",
    "MODE_METHODS",
    "PEAK_METHODS",
    "RESPONSE_METHODS",
]
