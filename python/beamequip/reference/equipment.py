"""Equipment items: mass–spring–dashpot oscillators attached to the primary structure."""

from __future__ import annotations

import math

from . import _validate as _v
from .structure import Structure

__all__ = ["Equipment"]


class Equipment:
    r"""One equipment item: a mass on a spring and dashpot attached at ``x``.

    Parameters
    ----------
    mass : float
        :math:`m_r` [mass], > 0 and finite.
    stiffness : float
        :math:`k_r` [force / length], > 0 and finite.
    damping : float
        :math:`c_r` [force · time / length], >= 0 and finite.
    x : float or str
        Attachment point: a coordinate :math:`x_r` [length], finite, checked against
        [0, L] when a :class:`~beamequip.reference.System` is built on a beam; or the
        name of a point of a :class:`~beamequip.reference.ModalStructure`.

    Notes
    -----
    The item enters the Lagrangian of Eq. 1.2 through
    :math:`\tfrac12 m_r \dot u_r^2 - \tfrac12 k_r [y(x_r,t) - u_r]^2` and the
    dissipative forces of Eqs. 1.3–1.4.
    """

    __slots__ = ("_m", "_k", "_c", "_x")

    def __init__(self, mass: float, stiffness: float, damping: float, x: float | str) -> None:
        self._m = _v.positive("mass", mass)
        self._k = _v.positive("stiffness", stiffness)
        self._c = _v.nonnegative("damping", damping)
        self._x = _v.point("x", x)

    @property
    def mass(self) -> float:
        """Mass :math:`m_r` [mass]."""
        return self._m

    @property
    def stiffness(self) -> float:
        """Spring stiffness :math:`k_r` [force / length]."""
        return self._k

    @property
    def damping(self) -> float:
        """Dashpot coefficient :math:`c_r` [force · time / length]."""
        return self._c

    @property
    def x(self) -> float | str:
        """Attachment point: a coordinate :math:`x_r` [length] or a point name."""
        return self._x

    @property
    def frequency(self) -> float:
        r"""Fixed-base frequency :math:`\omega_r = \sqrt{k_r/m_r}` [rad/s]."""
        return math.sqrt(self._k / self._m)

    @property
    def damping_ratio(self) -> float:
        r"""Fixed-base damping ratio :math:`\xi_r = c_r / (2\sqrt{k_r m_r})` [-]."""
        km = self._k * self._m  # sqrt(k) sqrt(m) where the product under- or overflows
        root = math.sqrt(km) if 0.0 < km < math.inf else math.sqrt(self._k) * math.sqrt(self._m)
        return self._c / (2.0 * root)

    @staticmethod
    def tuned(
        structure: Structure,
        mode: int,
        mass_ratio: float,
        x: float | str,
        detuning: float = 0.0,
        damping_ratio: float = 0.0,
    ) -> Equipment:
        r"""An item with a given effective mass ratio and detuning to mode ``mode``.

        Parameters
        ----------
        structure : Beam or ModalStructure
            The structure the item will sit on.
        mode : int
            Mode l it is tuned to, >= 1 and at most the structure's mode count.
        mass_ratio : float
            Effective mass ratio :math:`\gamma = m\varphi_l(x)^2` (below Eq. 1.9, with the
            square the OCR lost; docs/derivation.md Part I §1; on the simply supported beam
            :math:`(2 m/\rho A L)\sin^2(l\pi x/L)`), > 0 and finite.
        x : float or str
            A point of the structure (a coordinate in [0, L], a point name), not at a node
            of mode l.
        detuning : float, optional
            :math:`\alpha = (\omega - \Omega_l)/\Omega` with
            :math:`\Omega = (\omega + \Omega_l)/2` (§3.1); finite, |α| < 2.
        damping_ratio : float, optional
            :math:`\xi = c/(2 m\omega)` [-], >= 0 and finite.

        Returns
        -------
        Equipment
            With :math:`m = \gamma/\varphi_l(x)^2`,
            :math:`\omega = \Omega_l (2+\alpha)/(2-\alpha)`,
            :math:`k = m\omega^2`, :math:`c = 2\xi m\omega`.
        """
        if not isinstance(structure, Structure):
            raise TypeError(
                f"structure must be a Beam or a ModalStructure, got {type(structure).__name__}"
            )
        mode = _v.integer_at_least("mode", mode, 1)
        count = structure.mode_count
        if count is not None and mode > count:
            _v.fail("mode", f"<= {count} (the modes the structure has)", mode, shown=str(mode))
        gamma = _v.positive("mass_ratio", mass_ratio)
        xs = structure.check_point("x", x)
        alpha = _v.finite("detuning", detuning)
        if not abs(alpha) < 2.0:
            _v.fail("detuning", "in (-2, 2)", alpha)
        xi = _v.nonnegative("damping_ratio", damping_ratio)
        # at a node the item does not couple to the mode: gamma = 0 for every mass
        phi = float(structure.mode_shape(mode, xs))
        if structure.is_node_value(mode, phi):
            shown = f"'{xs}'" if isinstance(xs, str) else None
            _v.fail("x", f"away from the nodes of mode {mode}", xs if shown is None else shown)
        mass = structure._tuned_mass(mode, xs, gamma)  # gamma = m phi_l(x)^2
        omega_l = structure.frequency(mode)
        omega = omega_l * (2.0 + alpha) / (2.0 - alpha)
        return Equipment(mass, mass * omega * omega, 2.0 * xi * mass * omega, xs)

    @staticmethod
    def from_frequency(
        *,
        mass: float,
        frequency: float | None = None,
        omega: float | None = None,
        damping_ratio: float = 0.0,
        x: float | str,
    ) -> Equipment:
        r"""An item given by its mass, natural frequency and damping ratio.

        Parameters
        ----------
        mass : float
            m [mass], > 0.
        frequency : float, optional
            Natural frequency f [Hz] (as the TOML input has it), > 0; ω = 2πf.
        omega : float, optional
            Natural frequency ω [rad/s] (give ``frequency`` or ``omega``, not both).
        damping_ratio : float, optional
            ξ = c/(2mω), >= 0.
        x : float or str
            Attachment point: a coordinate [length] or a point name.

        Returns
        -------
        Equipment
            k = mω², c = 2ξmω.
        """
        if (frequency is None) == (omega is None):
            _v.fail(
                "omega" if frequency is not None else "frequency",
                "given alone (frequency in Hz or omega in rad/s, one of the two)",
                "both" if frequency is not None else "neither",
            )
        if frequency is not None:
            w = 2.0 * math.pi * _v.positive("frequency", frequency)
        else:
            w = _v.positive("omega", omega)
        m = _v.positive("mass", mass)
        xi = _v.nonnegative("damping_ratio", damping_ratio)
        return Equipment(m, m * w * w, 2.0 * xi * m * w, x)

    def __repr__(self) -> str:
        return (
            f"Equipment(mass={self._m!r}, stiffness={self._k!r}, "
            f"damping={self._c!r}, x={self._x!r})"
        )
