#pragma once
/// \file beam.hpp
/// The primary structure: a simply supported uniform Euler–Bernoulli beam (paper §1).

#include <Eigen/Core>
#include <cmath>

#include "beamequip/constants.hpp"

namespace beamequip {

/// Simply supported uniform Euler–Bernoulli beam with mass-normalized modes.
///
/// Modes: phi_i(x) = sqrt(2/(rhoA L)) sin(i pi x / L), so that the generalized masses
/// M_ij = delta_ij and stiffnesses K_ij = Omega_i^2 delta_ij (Eq. 1.2).
class Beam {
public:
    /// \param EI    bending stiffness [force * length^2], > 0
    /// \param rhoA  mass per unit length [mass / length], > 0
    /// \param L     span [length], > 0
    /// \throws InvalidArgument on a non-positive or non-finite value
    Beam(double EI, double rhoA, double L);

    double EI() const { return m_EI; }
    double rhoA() const { return m_rhoA; }
    double L() const { return m_L; }

    /// Natural frequency of mode i >= 1: Omega_i = (i pi / L)^2 sqrt(EI / rhoA) [rad/s].
    double frequency(int i) const;
    /// Omega_1..Omega_n [rad/s]; n >= 1.
    Eigen::VectorXd frequencies(int n) const;
    /// Mass-normalized mode shape phi_i(x) [1/sqrt(mass)]; i >= 1, x in [0, L].
    double mode_shape(int i, double x) const;
    /// (phi_1(x), ..., phi_n(x)) at one point x in [0, L].
    Eigen::VectorXd mode_shapes(int n, double x) const;
    /// Largest |phi_i(x)| over the span, the scale of mode i: sqrt(2/(rhoA L)) for every i
    /// [1/sqrt(mass)].
    double mode_amplitude(int /*i*/) const { return m_amp; }

    /// The node test, the project's one rule: a value phi = phi_i(x) of mode i counts as a node
    /// (no coupling) when |phi| <= kNodeTolerance * mode_amplitude(i), i.e.
    /// |sin(i pi x / L)| <= 1e-8. Stated on the mode's value and scale so that it carries over
    /// to any structure's modes (issue 11).
    bool is_node_value(int i, double phi) const {
        return std::abs(phi) <= kNodeTolerance * mode_amplitude(i);
    }
    /// x in [0, L] is a node of mode i >= 1 (is_node_value of phi_i(x)).
    bool is_node(int i, double x) const { return is_node_value(i, mode_shape(i, x)); }
    /// The mode i >= 1 whose frequency Omega_i = i^2 Omega_1 is nearest to omega [rad/s] (the
    /// lower one on a tie).
    int nearest_mode(double omega) const;

private:
    double m_EI, m_rhoA, m_L, m_amp;
};

}  // namespace beamequip
