"""The numerical example of the paper (§5), in its consistent imperial units.

The beam of §5.2 has EI = 1.728e10 lb·in², ρA = 0.3729 lb·s²/in², L = 120 in, which give
Ω_1 = 147.54 rad/s and T_1 = 0.04259 s as the paper states. The SI values printed beside them
are not consistent with these: ρA = 2.571e4 kg/m should read 2571 kg/m and L = 3.658 m should
read 3.048 m (EI = 49.59 MN·m² is right). This module uses the imperial values throughout:
lengths in inches, forces in pounds, times in seconds.

Equipment sits at L/4 (Table 1, Figs. 3–4) or L/2 (Tables 1–2); the load is a rectangular
pulse of 0.05 s at 3L/4. The paper does not give the load's amplitude; every response is
linear in it, so the default is 1 lb.
"""

from __future__ import annotations

from types import ModuleType
from typing import Any

EI: float = 1.728e10
"""Bending stiffness [lb·in²] (§5.2)."""
RHOA: float = 0.3729
"""Mass per unit length [lb·s²/in²] (§5.2)."""
L: float = 120.0
"""Span [in] (§5.2)."""
X_QUARTER: float = L / 4
X_MID: float = L / 2
X_LOAD: float = 3 * L / 4
"""Load position x_p = 3L/4 [in] (§5.2)."""
PULSE_DURATION: float = 0.05
"""Duration of the rectangular impact pulse [s] (§5.2)."""
MASS_RATIOS: tuple[float, ...] = (0.001, 0.01, 0.1)
"""Effective mass ratios γ of Tables 1–2 and Figs. 3a–c."""
DAMPING_RATIO: float = 0.001
"""Equipment damping ratio ξ of Figs. 3a–c."""
N_MODES: int = 20
"""Beam modes retained by default (Ω_20 = 400 Ω_1: far above the pulse's content)."""


def _impl(impl: ModuleType | None) -> ModuleType:
    if impl is None:
        import beamequip

        return beamequip
    return impl


def beam(impl: ModuleType | None = None) -> Any:
    """The paper's beam (§5.2) as a ``Beam`` of ``impl`` (default: the C++ core)."""
    return _impl(impl).Beam(EI, RHOA, L)


def load(amplitude: float = 1.0, impl: ModuleType | None = None) -> Any:
    """The 0.05 s rectangular pulse of §5.2 at x_p = 3L/4; amplitude [lb]."""
    return _impl(impl).ImpactLoad.rectangular(amplitude, PULSE_DURATION, X_LOAD)


def system(
    mode: int = 1,
    mass_ratio: float = 0.01,
    detuning: float = 0.0,
    damping_ratio: float = DAMPING_RATIO,
    position: float = X_QUARTER,
    n_modes: int = N_MODES,
    impl: ModuleType | None = None,
) -> Any:
    """One item on the paper's beam, tuned to beam mode ``mode``.

    Parameters
    ----------
    mode : int
        Beam mode l the item is tuned to.
    mass_ratio : float
        γ_kl = 2m/(ρA L)·sin²(lπx/L).
    detuning : float
        α = (ω − Ω_l)/Ω, Ω = (ω + Ω_l)/2.
    damping_ratio : float
        Equipment damping ratio ξ.
    position : float
        Item position x [in] (L/4 or L/2 in the paper).
    n_modes : int
        Beam modes retained.
    impl : module, optional
        ``beamequip`` (default) or ``beamequip.reference``.
    """
    m = _impl(impl)
    b = m.Beam(EI, RHOA, L)
    item = m.Equipment.tuned(b, mode, mass_ratio, position, detuning, damping_ratio)
    return m.System(b, [item], n_modes)


def example_rows(dt: float = 1e-4, n_frequencies: int = 3) -> list[dict[str, Any]]:
    """The main job's summary: for each γ of the paper, item at L/4 tuned to mode 1.

    Returns one row per γ with the exact frequencies of the first modes [rad/s] and the
    Newmark peak of the equipment displacement [in] under a 1 lb pulse (``dt`` [s], window
    ``System.default_t_end``).
    """
    rows = []
    for gamma in MASS_RATIOS:
        s = system(mass_ratio=gamma)
        p = load()
        rows.append(
            {
                "gamma": gamma,
                "frequencies": list(s.modes().frequencies[:n_frequencies]),
                "t_end": s.default_t_end(p),
                "newmark_peak": float(s.peak_response(p, method="newmark", dt=dt)[0]),
            }
        )
    return rows
