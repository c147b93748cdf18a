"""Type stubs of the C++ core beamequip._core (python/bindings/*.cpp); docs/api.md is the
contract, the docstrings of the compiled module give the equations and units."""

from collections.abc import Callable, Iterable, Mapping, Sequence
from typing import Any, overload

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._errors import InvalidArgumentError as InvalidArgumentError
from ._warnings import AccuracyWarning as AccuracyWarning

_Array = NDArray[np.float64]

PI: float
NODE_TOLERANCE: float
DEFAULT_TUNING_THRESHOLD: float
ALPHA_MAX: float
VALIDATED_MASS_RATIO: float
VALIDATED_DAMPING: float
STEPS_PER_PERIOD: float
MAX_EIGENVALUE_SPREAD: float
TRUNCATION_FACTOR: float
ENVELOPE_TOLERANCE: float
ENVELOPE_WARNING: float
SPECTRUM_GUARD: float
GROUP_COUPLING: float
RESONANT: float
DOMINANT_SHARE: float
FIRST_ORDER_MARGIN: float
REFINE_REGIONS: int
NEAR_DOUBLE: float
CANCELLATION: float
UNCOUPLED: float
POLISH_SEPARATION: float
POLISH_ACCEPTANCE: float
MODAL_CONDITION_FLOOR: float
NEAR_CLAMPED_END: float
NEAR_PINNED_END: float
MAX_STEPS: int
MAX_COUNT: int
PARTICIPATION: float
MODE_METHODS: tuple[str, ...]
PEAK_METHODS: tuple[str, ...]
ESTIMATE_METHODS: tuple[str, ...]
RESPONSE_METHODS: tuple[str, ...]

SUPPORTS: tuple[str, ...]

_Point = float | str

class Structure:
    @property
    def mode_count(self) -> int | None: ...
    @overload
    def mode_shape(self, i: int | float, x: _Point) -> float: ...
    @overload
    def mode_shape(self, i: int | float, x: Sequence[float] | NDArray[Any]) -> _Array: ...
    def mode_shapes(self, n: int | float, x: _Point) -> _Array: ...
    def mode_amplitude(self, i: int | float) -> float: ...
    def is_node(self, i: int | float, x: _Point) -> bool: ...
    def nearest_mode(self, omega: float) -> int: ...

class Beam(Structure):
    def __init__(
        self, EI: float, rhoA: float, L: float, supports: str = "pinned-pinned"
    ) -> None: ...
    @property
    def EI(self) -> float: ...
    @property
    def rhoA(self) -> float: ...
    @property
    def L(self) -> float: ...
    @property
    def supports(self) -> str: ...
    def frequencies(self, n: int | float) -> _Array: ...
    def nodes(self, i: int | float) -> list[float]: ...

class ModalStructure(Structure):
    def __init__(
        self,
        frequencies: ArrayLike,
        points: Mapping[str, ArrayLike],
        damping_ratios: ArrayLike | None = None,
    ) -> None: ...
    def frequencies(self, n: int | float | None = None) -> _Array: ...
    @property
    def points(self) -> dict[str, _Array]: ...
    @property
    def damping_ratios(self) -> _Array | None: ...

class Equipment:
    def __init__(self, mass: float, stiffness: float, damping: float, x: _Point) -> None: ...
    @staticmethod
    def tuned(
        structure: Structure,
        mode: int | float,
        mass_ratio: float,
        x: _Point,
        detuning: float = 0.0,
        damping_ratio: float = 0.0,
    ) -> Equipment: ...
    @staticmethod
    def from_frequency(
        *,
        mass: float,
        frequency: float | None = None,
        omega: float | None = None,
        damping_ratio: float = 0.0,
        x: _Point,
    ) -> Equipment: ...
    @property
    def mass(self) -> float: ...
    @property
    def stiffness(self) -> float: ...
    @property
    def damping(self) -> float: ...
    @property
    def x(self) -> _Point: ...
    @property
    def frequency(self) -> float: ...
    @property
    def damping_ratio(self) -> float: ...

class ImpactLoad:
    @staticmethod
    def rectangular(amplitude: float, duration: float, x: _Point) -> ImpactLoad: ...
    @staticmethod
    def half_sine(
        amplitude: float, duration: float, x: _Point, n_segments: int | float = 256
    ) -> ImpactLoad: ...
    @staticmethod
    def triangular(amplitude: float, duration: float, x: _Point) -> ImpactLoad: ...
    @staticmethod
    def sampled(t: ArrayLike, p: ArrayLike, x: _Point) -> ImpactLoad: ...
    @property
    def x(self) -> _Point: ...
    @property
    def times(self) -> _Array: ...
    @property
    def values(self) -> _Array: ...
    @property
    def duration(self) -> float: ...
    @property
    def kind(self) -> str: ...
    @overload
    def evaluate(self, t: float) -> float: ...
    @overload
    def evaluate(self, t: ArrayLike) -> _Array: ...
    def step_moments(self, a: float, b: float) -> tuple[float, float]: ...

class TunedPair:
    @property
    def item(self) -> int: ...
    @property
    def mode(self) -> int: ...
    @property
    def Omega(self) -> float: ...
    @property
    def alpha(self) -> float: ...
    @property
    def gamma(self) -> float: ...
    @property
    def zeta(self) -> float: ...

class Cluster:
    @property
    def items(self) -> tuple[int, ...]: ...
    @property
    def modes(self) -> tuple[int, ...]: ...

class ModalResult:
    @property
    def frequencies(self) -> _Array: ...
    @property
    def shapes(self) -> _Array: ...
    @property
    def periods(self) -> _Array: ...
    @property
    def method(self) -> str: ...
    @property
    def tuned_pairs(self) -> list[TunedPair]: ...
    @property
    def clusters(self) -> list[Cluster]: ...

class TimeHistory:
    @property
    def t(self) -> _Array: ...
    @property
    def displacement(self) -> _Array: ...
    @property
    def velocity(self) -> _Array: ...
    @property
    def acceleration(self) -> _Array: ...
    @property
    def method(self) -> str: ...
    @property
    def envelope(self) -> _Array | None: ...
    @property
    def equipment_envelope(self) -> _Array | None: ...
    @property
    def equipment_displacement(self) -> _Array: ...
    @property
    def equipment_relative_displacement(self) -> _Array: ...
    @overload
    def beam_displacement(self, x: _Point) -> _Array: ...
    @overload
    def beam_displacement(self, x: ArrayLike) -> _Array: ...

class PeakEstimate:
    item: int
    estimate: float
    formula: str
    mode: int
    Omega: float
    alpha: float
    gamma: float
    theta: float
    rho: float
    xi: float
    Gamma: float
    spectrum: str
    spectrum_value: float
    dominant: float
    non_dominant: float
    coefficients: _Array
    omegas: _Array
    damping_ratios: _Array
    SD: _Array
    @property
    def details(self) -> dict[str, Any]: ...

class PoleModel:
    poles: NDArray[np.complex128]
    weights: _Array
    residues: NDArray[np.complex128]
    states: list[int]
    first_order_error: _Array
    exact: list[bool]
    groups: list[int]
    undamped_frequencies: _Array
    strong_coupling: bool
    method: str
    x_p: _Point

class EnvelopeEstimate:
    item: int
    formula: str
    estimate: float
    bound: float
    time: float
    during_pulse: bool
    t_end: float
    neglected: float
    n_poles: int
    frequencies: _Array
    damping_ratios: _Array
    shares: _Array
    states: list[int]
    modes: str
    fallback: str
    first_order_error: float
    refined: bool

class ResponseSpectrum:
    @property
    def omega(self) -> _Array: ...
    @property
    def SD(self) -> _Array: ...
    @property
    def SV(self) -> _Array: ...
    @property
    def PSV(self) -> _Array: ...
    @property
    def PSA(self) -> _Array: ...
    @property
    def damping_ratio(self) -> float: ...
    @property
    def residual(self) -> bool: ...

class System:
    def __init__(
        self,
        structure: Structure,
        equipment: Iterable[Equipment],
        n_modes: int | float | None = None,
        beam_damping_ratio: float = 0.0,
        *,
        load: ImpactLoad | None = None,
    ) -> None: ...
    @property
    def structure(self) -> Structure: ...
    @property
    def beam(self) -> Structure: ...
    @property
    def equipment(self) -> list[Equipment]: ...
    @property
    def n_modes(self) -> int: ...
    @property
    def n_equipment(self) -> int: ...
    @property
    def n_dof(self) -> int: ...
    @property
    def beam_damping_ratio(self) -> float: ...
    @property
    def damping_ratios(self) -> _Array: ...
    @property
    def M(self) -> _Array: ...
    @property
    def C(self) -> _Array: ...
    @property
    def K(self) -> _Array: ...
    def load_vector(self, x_p: _Point) -> _Array: ...
    def modes(self, method: str = "exact", tuning_threshold: float = ...) -> ModalResult: ...
    def default_t_end(self, load: ImpactLoad) -> float: ...
    def newmark(
        self, load: ImpactLoad, dt: float, t_end: float, beta: float = 0.25, gamma: float = 0.5
    ) -> TimeHistory: ...
    def peak_response(
        self,
        load: ImpactLoad,
        method: str = "newmark",
        dt: float = 1e-4,
        t_end: float | None = None,
        tuning_threshold: float = ...,
        *,
        modes: str = "perturbation",
        tolerance: float = ...,
    ) -> _Array: ...
    def peak_estimate(
        self,
        load: ImpactLoad,
        tuning_threshold: float = ...,
        spectrum: str = "residual_psv",
        method: str = "spectrum",
        *,
        modes: str = "perturbation",
        t_end: float | None = None,
        tolerance: float = ...,
    ) -> list[PeakEstimate] | list[EnvelopeEstimate]: ...
    def response(
        self,
        load: ImpactLoad,
        t: ArrayLike,
        method: str = "exact",
        tuning_threshold: float = ...,
    ) -> TimeHistory: ...

def response_spectrum(
    load: ImpactLoad,
    omega: ArrayLike,
    damping_ratio: float,
    residual: bool = False,
    threads: int = 1,
) -> ResponseSpectrum: ...
def required_n_modes(
    structure: Structure, equipment: Iterable[Equipment], load: ImpactLoad | None = None
) -> int: ...
def truncation_tail(n: int) -> float: ...
def sweep(
    base: System,
    load: ImpactLoad,
    mass_ratio: Sequence[float],
    detuning: Sequence[float],
    position: Sequence[_Point],
    damping_ratio: Sequence[float],
    item: int = 0,
    mode: int = 0,
    methods: Sequence[str] = ("spectrum", "exact"),
    threads: int = 0,
    dt: float = 1e-4,
    t_end: float = 0.0,
    tuning_threshold: float = ...,
    spectrum: str = "residual_psv",
    progress: Callable[[int, int], Any] | None = None,
    begin: int = 0,
    end: int | None = None,
) -> dict[str, Any]: ...

VARIATION_PARAMETERS: tuple[str, ...]
BATCH_ADVICE_KEPT: int

def check_variations(
    base: System, load: ImpactLoad, columns: Mapping[str, ArrayLike], item: int = 0
) -> int: ...
def configuration(
    base: System, load: ImpactLoad, columns: Mapping[str, ArrayLike], item: int, k: int
) -> tuple[System, ImpactLoad]: ...
def evaluate_batch(
    base: System,
    load: ImpactLoad,
    columns: Mapping[str, ArrayLike],
    item: int = 0,
    methods: Sequence[str] = ("envelope",),
    threads: int = 0,
    dt: float = 1e-4,
    t_end: float | None = None,
    tuning_threshold: float = ...,
    spectrum: str = "residual_psv",
    first_index: int = 0,
    progress: Callable[[int, int], Any] | None = None,
) -> dict[str, Any]: ...
def pole_model(
    system: System,
    x_p: _Point,
    modes: str = "perturbation",
    tuning_threshold: float = ...,
    refine: bool = False,
) -> PoleModel: ...
def build_info() -> dict[str, str]: ...
