#pragma once
/// \file poles.hpp
/// The pole–residue form of the item displacements for a load at one point (derivation:
/// docs/derivation.md (Part IV) §1–2).
///
/// For zero initial conditions every item displacement is a finite sum over the poles s_j of
/// the system (the roots of det(s² M̄ + s C̄ + K̄), Eq. 1.6):
///
///     u_r(t) = Σ_j w_j Re[ R_rj q_j(t) ],   q_j' = s_j q_j + p(t),  q_j(0) = 0,
///
/// with one pole of each complex-conjugate pair kept (w_j = 2) and real poles of over-damped
/// modes once (w_j = 1). R_rj is the residue at s_j of the transfer function u_r(s)/p(s),
/// which already contains the load's mode shapes at x_p. Everything is built from the
/// structure's frequencies Ω_i, damping ratios and mode shapes at the attachment and load
/// points only, so it carries over to any primary structure.
///
/// Three ways to obtain it:
///  * exact_pole_model: the complex eigen-solution of the state matrix (O(N³));
///  * first_order_pole_model: the first-order perturbation modes (§2.1, §3.1, any cluster),
///    with each group of modes that damping or the first-order residue couples solved as one
///    small damped Rayleigh–Ritz block (no eigen-solve of the whole system);
///  * refine_poles: Newton's method on the reduced characteristic matrix (m items and the
///    beam modes near the pole), which turns a first-order pole into the exact root and gives
///    its exact residue, O(m² n) per pole.

#include <Eigen/Core>
#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include "beamequip/system.hpp"

namespace beamequip {

/// The pole–residue model of the m item displacements under a unit load at x_p.
struct PoleModel {
    Eigen::VectorXcd poles;      ///< s_j [rad/s]; Im s_j > 0, or real (over-damped)
    Eigen::VectorXd weights;     ///< w_j: 2 for a complex pole (its conjugate implied), 1 if real
    Eigen::MatrixXcd residues;   ///< (m, nP) R_rj [length / (force · time)]
    /// Per pole: the unperturbed state its mode is mostly made of (0..m-1: item r,
    /// m + i - 1: beam mode i), by the largest |M̄^{1/2} ψ| entry of its mode shape.
    std::vector<int> states;
    /// Per pole: the relative error |s_first − s|/|s| of the first-order pole that
    /// refine_poles() corrected, or -1 where the pole was not refined (0 everywhere for the
    /// exact model).
    Eigen::VectorXd first_order_error;
    /// Per pole: true where the pole and its residues are exact (exact model, or refined).
    std::vector<bool> exact;
    /// Per pole: its Ritz group (the first-order model solves each group as one damped block;
    /// its poles share their errors), -1 for a pole of its own (every pole of the exact model).
    std::vector<int> groups;
    std::string method;          ///< "exact" or "perturbation"
    Point x_p = 0.0;             ///< the load point the residues are for
    /// (N, nP) residues of all N unknowns Y = (u, U), items first (rows 0..m-1 equal
    /// `residues`); filled only where asked for (first_order_pole_model with all_rows).
    Eigen::MatrixXcd all_residues;
    /// The N undamped natural frequencies [rad/s], ascending: exact (exact_modes) for the
    /// exact model, the Rayleigh quotients of the perturbation modes for the first-order one.
    Eigen::VectorXd undamped_frequencies;
    /// First-order model only: a cluster too strongly coupled for first order was solved on
    /// its block of the exact operator. Its residues, and those of the modes it couples to,
    /// carry no first-order bound, so the envelope refines every pole before it judges any.
    bool strong_coupling = false;

    Eigen::Index size() const { return poles.size(); }
    /// Undamped-equivalent natural frequency |s_j| [rad/s].
    double frequency(Eigen::Index j) const { return std::sqrt(std::norm(poles[j])); }
    /// Damping ratio −Re s_j / |s_j| [-].
    double damping_ratio(Eigen::Index j) const { return -poles[j].real() / frequency(j); }
};

/// Exact pole model from the complex eigen-solution of the state matrix in the undamped modal
/// basis, A = [0 W; −W −Φᵀ C̄ Φ] (well scaled for beam frequencies that span decades).
/// \throws std::invalid_argument  x_p not a point of the structure
/// \throws std::runtime_error     the eigen-solver fails, or the state matrix is defective to
///         working precision (rcond of its eigenvectors below 1e-12)
PoleModel exact_pole_model(const System& system, const Point& x_p);

/// First-order pole model: the perturbation modes (perturbation_modes(system, tau), any
/// cluster; a cluster too strongly coupled for first order, which perturbation_modes refuses,
/// solved on its block of M̄^{-1/2} K̄ M̄^{-1/2} instead), grouped where their damping or
/// stiffness coupling is not negligible against their frequency gap, each group solved as a
/// damped Rayleigh–Ritz block (Φ_gᵀ M̄ Φ_g, Φ_gᵀ C̄ Φ_g, Φ_gᵀ K̄ Φ_g), the products formed with
/// the structure of Eq. 1.6 (diagonal + rank m).
/// \throws std::invalid_argument  as perturbation_modes for an item tuned above n_modes; x_p
///         not a point of the structure
/// With `all_rows` also the residues of the beam-modal unknowns (all_residues): the first-order
/// closed form of every unknown.
PoleModel first_order_pole_model(const System& system, const Point& x_p, double tuning_threshold,
                                 bool all_rows = false);

/// Refine the poles `which` of a first-order model to the exact roots of the characteristic
/// equation, with exact residues (first_order_error and exact updated). A pole whose Newton
/// iteration does not converge, converges onto a pole refined before it, or onto a root of
/// the other kind (a real root for a complex pole, which stands for a conjugate pair: an item
/// damped near critically; or a complex root for a real pole), is retried with that root
/// deflated; if it still fails it is left first-order and the function returns false. A
/// complex pole's root is kept above the real axis, as every complex pole of a model.
bool refine_poles(const System& system, PoleModel& model, const std::vector<Eigen::Index>& which);

}  // namespace beamequip
