#pragma once
/// \file beam.hpp
/// The primary structure: a simply supported uniform Euler–Bernoulli beam (paper §1).

#include <Eigen/Core>

namespace beamequip {

/// |sin(i pi x / L)| at or below this counts as a node of mode i: no coupling there (used by
/// Equipment::tuned, the perturbation analysis, the closed form and the accuracy advice alike).
constexpr double kNodeTolerance = 1e-8;

/// Simply supported uniform Euler–Bernoulli beam with mass-normalized modes.
///
/// Modes: phi_i(x) = sqrt(2/(rhoA L)) sin(i pi x / L), so that the generalized masses
/// M_ij = delta_ij and stiffnesses K_ij = Omega_i^2 delta_ij (Eq. 1.2).
class Beam {
public:
    /// \param EI    bending stiffness [force * length^2], > 0
    /// \param rhoA  mass per unit length [mass / length], > 0
    /// \param L     span [length], > 0
    /// \throws std::invalid_argument on a non-positive or non-finite value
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

private:
    double m_EI, m_rhoA, m_L;
};

}  // namespace beamequip
