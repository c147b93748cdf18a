#pragma once
/// \file beam.hpp
/// A uniform Euler–Bernoulli beam on one of four supports (paper §1: pinned-pinned), its
/// frequencies from the characteristic equation and its mass-normalized modes
/// (docs/derivation.md, Part V §1–3).

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "beamequip/structure.hpp"

namespace beamequip {

/// The supports of a beam; the first-named end is at x = 0.
enum class Supports {
    PinnedPinned,    ///< "pinned-pinned": simply supported (the paper's beam), sin(beta L) = 0
    ClampedClamped,  ///< "clamped-clamped": cos(beta L) cosh(beta L) = 1
    ClampedPinned,   ///< "clamped-pinned": tan(beta L) = tanh(beta L)
    ClampedFree,     ///< "clamped-free": a cantilever, cos(beta L) cosh(beta L) = -1
};

/// The name of a support case as the API spells it ("pinned-pinned", ...).
std::string supports_name(Supports s);
/// The support case of a name; InvalidArgument ("supports must be one of ...") otherwise.
Supports supports_from_name(const std::string& name);
/// Every support case's name, in the order of the enum.
const std::vector<std::string>& supports_names();

/// Uniform Euler–Bernoulli beam with mass-normalized modes.
///
/// Omega_i = (beta_i L)^2 / L^2 sqrt(EI / rhoA), beta_i L the i-th root of the support case's
/// characteristic equation (pinned-pinned: i pi exactly), found to machine precision. Modes:
/// pinned-pinned phi_i(x) = sqrt(2/(rhoA L)) sin(i pi x / L); clamped at x = 0,
/// phi_i(x) = (rhoA L)^{-1/2} [cosh bx - cos bx - sigma_i (sinh bx - sin bx)], evaluated in the
/// decaying-exponential form a_i e^{-bx} + b_i e^{-b(L-x)} - cos bx + sigma_i sin bx (no
/// cancellation of large cosh and sinh for high modes). Either way int_0^L rhoA phi_i phi_j dx =
/// delta_ij, so the generalized masses are the identity and the stiffnesses Omega_i^2 delta_ij
/// (Eq. 1.2).
class Beam final : public Structure {
public:
    /// \param EI        bending stiffness [force * length^2], > 0
    /// \param rhoA      mass per unit length [mass / length], > 0
    /// \param L         span [length], > 0
    /// \param supports  the support case (default: the paper's simply supported beam)
    /// \throws InvalidArgument on a non-positive or non-finite value
    Beam(double EI, double rhoA, double L, Supports supports = Supports::PinnedPinned);
    /// The same with the support case by name ("pinned-pinned", "clamped-clamped",
    /// "clamped-pinned", "clamped-free").
    Beam(double EI, double rhoA, double L, const std::string& supports);
    Beam(double EI, double rhoA, double L, const char* supports)
        : Beam(EI, rhoA, L, std::string(supports)) {}

    double EI() const { return m_EI; }
    double rhoA() const { return m_rhoA; }
    double L() const { return m_L; }
    Supports supports() const { return m_supports; }

    /// kUnboundedModes: every mode number exists.
    int mode_count() const override { return kUnboundedModes; }
    /// beta_i L, the i-th root of the characteristic equation [-], i >= 1 (pinned-pinned:
    /// i pi; otherwise Newton's method on a form without overflow, to machine precision).
    double root(int i) const;
    /// Natural frequency of mode i >= 1: Omega_i = (beta_i L / L)^2 sqrt(EI / rhoA) [rad/s].
    double frequency(int i) const override;
    /// Omega_1..Omega_n [rad/s]; n >= 1.
    Eigen::VectorXd frequencies(int n) const override;
    /// Mass-normalized mode shape phi_i(x) [1/sqrt(mass)]; i >= 1, x a coordinate in [0, L].
    double mode_shape(int i, const Point& x) const override;
    /// (phi_1(x), ..., phi_n(x)) at one coordinate x in [0, L].
    Eigen::VectorXd mode_shapes(int n, const Point& x) const override;
    void mode_shapes_into(int n, const Point& x, Eigen::VectorXd& out) const override;
    /// The interior amplitude of every mode, sqrt(2/(rhoA L)) [1/sqrt(mass)] (the largest
    /// |phi_i| of a pinned-pinned beam; the other supports' modes approach it away from the
    /// ends, a free end reaches sqrt(2) times it).
    double mode_amplitude(int /*i*/) const override { return m_amp; }
    /// A coordinate in [0, L]; a named point is refused ("x must be a coordinate ...").
    void check_point(const std::string& name, const Point& p, int item = -1) const override;
    /// gamma / phi_l(x)^2; on the simply supported beam in the paper's form
    /// gamma rhoA L / (2 sin^2(l pi x / L)) (the same number, to the last bit of the paper's).
    double tuned_mass(int l, const Point& x, double mass_ratio) const override;
    std::shared_ptr<const Structure> clone() const override;
    std::string units_hint() const override;
    /// The nodes of mode i, ascending: every x in [0, L] with phi_i(x) = 0 (the pinned and
    /// clamped ends, and the i - 1 interior zeros, to machine precision).
    std::vector<double> nodes(int i) const;

private:
    double coordinate(const char* name, const Point& p) const;
    double m_EI, m_rhoA, m_L, m_amp;
    Supports m_supports;
};

}  // namespace beamequip
