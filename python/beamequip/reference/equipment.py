"""Equipment items: mass–spring–dashpot oscillators attached to the beam."""

from __future__ import annotations

import math

from . import _validate as _v
from .beam import Beam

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
    x : float
        Attachment point :math:`x_r` [length], finite. It is checked against
        [0, L] when a :class:`~beamequip.reference.System` is built.

    Notes
    -----
    The item enters the Lagrangian of Eq. 1.2 through
    :math:`\tfrac12 m_r \dot u_r^2 - \tfrac12 k_r [y(x_r,t) - u_r]^2` and the
    dissipative forces of Eqs. 1.3–1.4.
    """

    __slots__ = ("_m", "_k", "_c", "_x")

    def __init__(self, mass: float, stiffness: float, damping: float, x: float) -> None:
        self._m = _v.positive("mass", mass)
        self._k = _v.positive("stiffness", stiffness)
        self._c = _v.nonnegative("damping", damping)
        self._x = _v.finite("x", x)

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
    def x(self) -> float:
        """Attachment point :math:`x_r` [length]."""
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
        beam: Beam,
        mode: int,
        mass_ratio: float,
        x: float,
        detuning: float = 0.0,
        damping_ratio: float = 0.0,
    ) -> Equipment:
        r"""An item with a given effective mass ratio and detuning to beam mode ``mode``.

        Parameters
        ----------
        beam : Beam
            The beam the item will sit on.
        mode : int
            Beam mode l it is tuned to, >= 1.
        mass_ratio : float
            Effective mass ratio
            :math:`\gamma = (2 m/\rho A L)\sin^2(l\pi x/L)` (below Eq. 1.9,
            with the square the OCR lost; docs/derivation.md Part I §1), > 0 and finite.
        x : float
            Attachment point [length] in [0, L], not at a node of mode l.
        detuning : float, optional
            :math:`\alpha = (\omega - \Omega_l)/\Omega` with
            :math:`\Omega = (\omega + \Omega_l)/2` (§3.1); finite, |α| < 2.
        damping_ratio : float, optional
            :math:`\xi = c/(2 m\omega)` [-], >= 0 and finite.

        Returns
        -------
        Equipment
            With :math:`m = \gamma\rho A L/(2\sin^2(l\pi x/L))`,
            :math:`\omega = \Omega_l (2+\alpha)/(2-\alpha)`,
            :math:`k = m\omega^2`, :math:`c = 2\xi m\omega`.
        """
        if not isinstance(beam, Beam):
            raise TypeError(f"beam must be a Beam, got {type(beam).__name__}")
        mode = _v.integer_at_least("mode", mode, 1)
        gamma = _v.positive("mass_ratio", mass_ratio)
        xs = _v.in_beam("x", x, beam.L)
        alpha = _v.finite("detuning", detuning)
        if not abs(alpha) < 2.0:
            _v.fail("detuning", "in (-2, 2)", alpha)
        xi = _v.nonnegative("damping_ratio", damping_ratio)
        # at a node the item does not couple to the mode: gamma = 0 for every mass
        if beam.is_node(mode, xs):
            _v.fail("x", f"away from the nodes of mode {mode}", xs)
        s = math.sin(mode * math.pi * xs / beam.L)
        mass = gamma * beam.rhoA * beam.L / (2.0 * s * s)
        omega_l = float(beam.frequencies(mode)[mode - 1])
        omega = omega_l * (2.0 + alpha) / (2.0 - alpha)
        return Equipment(mass, mass * omega * omega, 2.0 * xi * mass * omega, xs)

    @staticmethod
    def from_frequency(
        *,
        mass: float,
        frequency: float | None = None,
        omega: float | None = None,
        damping_ratio: float = 0.0,
        x: float,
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
        x : float
            Attachment point [length].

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
