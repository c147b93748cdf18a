#pragma once
/// \file structure.hpp
/// The primary structure, as every formula of the project sees it: its natural frequencies
/// Omega_i, its mass-normalized mode shapes phi_i at the attachment and load points, and its
/// modal damping ratios (docs/derivation.md, Part V). Two implementations: Beam (a uniform
/// Euler–Bernoulli beam on one of four supports, beam.hpp) and ModalStructure (any structure
/// given by its modes, e.g. from an FE model, modal_structure.hpp). A C++ FE code may also
/// derive its own.

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <optional>
#include <string>

#include "beamequip/constants.hpp"
#include "beamequip/point.hpp"

namespace beamequip {

/// The primary structure's modal data. Modes are numbered from 1, frequencies ascending in i,
/// shapes mass-normalized (int rhoA phi_i phi_j dx = delta_ij for a beam; Phi^T M Phi = I in
/// the FE model's units for a ModalStructure), so that the structure's generalized mass is
/// the identity and its stiffness diag(Omega_i^2) (Eq. 1.2). Implementations are immutable:
/// a System shares one between threads.
class Structure {
public:
    /// mode_count() of a continuum: every mode number i >= 1 exists.
    static constexpr int kUnboundedModes = std::numeric_limits<int>::max();

    virtual ~Structure() = default;

    /// The number of modes the structure has (kUnboundedModes for a Beam).
    virtual int mode_count() const = 0;
    /// Natural frequency Omega_i of mode i in [1, mode_count()] [rad/s].
    /// \throws InvalidArgument for i outside that range (parameter "i")
    virtual double frequency(int i) const = 0;
    /// Omega_1..Omega_n [rad/s]; n in [1, mode_count()] (parameter "n").
    virtual Eigen::VectorXd frequencies(int n) const;
    /// Mass-normalized shape phi_i at the point p [1/sqrt(mass)].
    /// \throws InvalidArgument for a bad i or a point the structure does not have ("x")
    virtual double mode_shape(int i, const Point& p) const = 0;
    /// (phi_1(p), ..., phi_n(p)) [1/sqrt(mass)]; n in [1, mode_count()].
    virtual Eigen::VectorXd mode_shapes(int n, const Point& p) const = 0;
    /// mode_shapes(n, p) into `out`, in its storage when it has n entries already (the
    /// default copies the result of mode_shapes; Beam and ModalStructure write in place).
    virtual void mode_shapes_into(int n, const Point& p, Eigen::VectorXd& out) const;
    /// The scale of mode i that the node test measures a value against [1/sqrt(mass)]: a
    /// beam's interior amplitude sqrt(2/(rhoA L)), a ModalStructure's largest |phi| over its
    /// modes and points.
    virtual double mode_amplitude(int i) const = 0;
    /// The structure's own modal damping ratios zeta_1..zeta_n [-], or nothing when it has
    /// none (a Beam: the System's uniform beam_damping_ratio applies).
    virtual std::optional<Eigen::VectorXd> damping_ratios(int n) const;
    /// Throw InvalidArgument naming `name` (and `item`, the equipment index or -1) when p is
    /// not a point of the structure: a Beam takes a coordinate in [0, L], a ModalStructure
    /// one of its point names.
    virtual void check_point(const std::string& name, const Point& p, int item = -1) const = 0;
    /// A copy of the structure (a System keeps one, shared by the systems built from it).
    virtual std::shared_ptr<const Structure> clone() const = 0;
    /// What a consistent set of units means for this structure, for the messages that
    /// suspect inconsistent units ("EI, rhoA and L must be in one consistent system, ...").
    virtual std::string units_hint() const;
    /// The mass m that has the effective mass ratio gamma = m phi_l(p)^2 against mode l at p
    /// (Equipment::tuned): gamma / phi_l(p)^2 [mass]; p must not be a node of mode l.
    virtual double tuned_mass(int l, const Point& p, double mass_ratio) const;
    /// The number of modes i with Omega_i < omega, at most mode_count() (for a Beam at most
    /// kMaxModes) — the one search of modes by frequency (the automatic n_modes, the nearest
    /// mode, the truncation check of the perturbation analysis).
    virtual int modes_below(double omega) const;

    /// The node test, the project's one rule: a value phi = phi_i(p) of mode i counts as a
    /// node (no coupling) when |phi| <= kNodeTolerance * mode_amplitude(i).
    bool is_node_value(int i, double phi) const {
        return (phi < 0.0 ? -phi : phi) <= kNodeTolerance * mode_amplitude(i);
    }
    /// p is a node of mode i (is_node_value of phi_i(p)).
    bool is_node(int i, const Point& p) const { return is_node_value(i, mode_shape(i, p)); }
    /// true when the structure has a finite number of modes (a ModalStructure).
    bool bounded() const { return mode_count() != kUnboundedModes; }
    /// The mode whose frequency is nearest to omega [rad/s] (the lower one on a tie).
    int nearest_mode(double omega) const;

    /// The largest mode number modes_below() searches on a structure without a bound.
    static constexpr int kMaxModes = 100000;

protected:
    /// InvalidArgument for a mode number i outside [1, mode_count()] (parameter `name`).
    void require_mode(const char* name, int i) const;
};

}  // namespace beamequip
