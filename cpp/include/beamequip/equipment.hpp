#pragma once
/// \file equipment.hpp
/// One equipment item: a mass-spring-dashpot oscillator attached to the primary structure at a
/// point x (paper §1: a coordinate along the beam).

#include "beamequip/point.hpp"
#include "beamequip/structure.hpp"

namespace beamequip {

/// A single-degree-of-freedom equipment item attached to the structure at the point x.
class Equipment {
public:
    /// \param mass       m_r [mass], > 0
    /// \param stiffness  k_r [force / length], > 0
    /// \param damping    c_r [force * time / length], >= 0
    /// \param x          attachment point x_r: a coordinate [length] (finite; checked against
    ///                   [0, L] by System) or a point name of a ModalStructure (non-empty)
    Equipment(double mass, double stiffness, double damping, Point x);

    /// Item tuned (or detuned by `detuning`) to mode `mode` of the structure, with the paper's
    /// definitions: mass ratio gamma = m phi_l(x)^2 (Eq. 1.9 with the square restored,
    /// docs/derivation.md (Part I) §1; on the simply supported beam 2 m / (rhoA L)
    /// sin^2(l pi x / L)), detuning alpha = (omega - Omega_l) / Omega with
    /// Omega = (omega + Omega_l) / 2 (Eq. 3.1.4), so omega = Omega_l (2 + alpha) / (2 - alpha);
    /// m = gamma / phi_l(x)^2, k = m omega^2, c = 2 xi m omega.
    /// \throws InvalidArgument for mode outside [1, mode_count()], mass_ratio <= 0, x not a
    ///         point of the structure or at a node of the mode (Structure::is_node),
    ///         |detuning| >= 2, damping_ratio < 0, or non-finite values.
    static Equipment tuned(const Structure& structure, int mode, double mass_ratio,
                           const Point& x, double detuning = 0.0, double damping_ratio = 0.0);

    /// Item of mass m with the fixed-base frequency omega [rad/s] and damping ratio xi:
    /// k = m omega^2, c = 2 xi m omega.
    /// \throws InvalidArgument for mass <= 0, omega <= 0, damping_ratio < 0, non-finite values.
    static Equipment from_frequency(double mass, double omega, double damping_ratio, Point x);

    double mass() const { return m_mass; }
    double stiffness() const { return m_stiffness; }
    double damping() const { return m_damping; }
    /// The attachment point.
    const Point& x() const { return m_x; }
    /// Fixed-base natural frequency omega_r = sqrt(k/m) [rad/s].
    double frequency() const;
    /// Fixed-base damping ratio xi_r = c / (2 sqrt(k m)) [-].
    double damping_ratio() const;

private:
    double m_mass, m_stiffness, m_damping;
    Point m_x;
};

}  // namespace beamequip
