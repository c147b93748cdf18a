#pragma once
/// \file equipment.hpp
/// One equipment item: a mass-spring-dashpot oscillator attached to the beam at x (paper §1).

#include "beamequip/beam.hpp"

namespace beamequip {

/// A single-degree-of-freedom equipment item attached to the beam at position x.
class Equipment {
public:
    /// \param mass       m_r [mass], > 0
    /// \param stiffness  k_r [force / length], > 0
    /// \param damping    c_r [force * time / length], >= 0
    /// \param x          attachment point x_r [length]; checked against [0, L] by System
    Equipment(double mass, double stiffness, double damping, double x);

    /// Item tuned (or detuned by `detuning`) to beam mode `mode`, with the paper's definitions:
    /// mass ratio gamma = 2 m / (rhoA L) sin^2(l pi x / L) (Eq. 1.9 with the square restored,
    /// docs/derivation.md (Part I) §1), detuning alpha = (omega - Omega_l) / Omega with
    /// Omega = (omega + Omega_l) / 2 (Eq. 3.1.4), so omega = Omega_l (2 + alpha) / (2 - alpha);
    /// k = m omega^2, c = 2 xi m omega.
    /// \throws InvalidArgument for mode < 1, mass_ratio <= 0, x outside [0, L] or at a node of
    ///         the mode (Beam::is_node), |detuning| >= 2, damping_ratio < 0, or non-finite values.
    static Equipment tuned(const Beam& beam, int mode, double mass_ratio, double x,
                           double detuning = 0.0, double damping_ratio = 0.0);

    /// Item of mass m with the fixed-base frequency omega [rad/s] and damping ratio xi:
    /// k = m omega^2, c = 2 xi m omega.
    /// \throws InvalidArgument for mass <= 0, omega <= 0, damping_ratio < 0, non-finite values.
    static Equipment from_frequency(double mass, double omega, double damping_ratio, double x);

    double mass() const { return m_mass; }
    double stiffness() const { return m_stiffness; }
    double damping() const { return m_damping; }
    double x() const { return m_x; }
    /// Fixed-base natural frequency omega_r = sqrt(k/m) [rad/s].
    double frequency() const;
    /// Fixed-base damping ratio xi_r = c / (2 sqrt(k m)) [-].
    double damping_ratio() const;

private:
    double m_mass, m_stiffness, m_damping, m_x;
};

}  // namespace beamequip
