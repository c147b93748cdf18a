#pragma once
/// \file perturbation.hpp
/// Modal properties of the combined system by first-order matrix perturbation (paper §2.1,
/// §3.1; derivation and every correction to the OCR text: docs/derivation.md (Part II)).
///
/// The combined system's modes are built from the subsystems' modes alone. In the transformed
/// space psi = T psi', T = diag(m_r^{-1/2}, I) (Eq. 1.8), the eigenproblem is
/// lambda psi' = E psi' (Eq. 1.9) with
///   * H = diag(omega_r^2, Omega_i^2) (Eq. 1.11), zeroth order (Eqs. 2.1.1-2.1.2);
///   * W_{r,m+i} = W_{m+i,r} = -omega_r^2 g_ri (Eq. 1.12), first order, with the signed
///     coupling g_ri = sqrt(m_r) phi_i(x_r) (g_ri^2 = gamma_ri);
///   * V_{m+i,m+j} = sum_r omega_r^2 g_ri g_rj, second order (used only to split what first
///     order leaves degenerate).
/// The unperturbed states (m items, then n beam modes) are grouped into clusters:
///   (a) item r and beam mode i are tuned when |alpha_ri| <= min(tau |g_ri|, kAlphaMax);
///   (b) two items are tuned to each other when their gap is within 2 tau times their
///       second-order (van Vleck) coupling through the beam modes tuned to neither;
///   (c) a guard applies (a) between every solved cluster mode and every outside state and
///       merges what it finds; clusters only grow, so the iteration ends.
/// Each cluster's first-order block (H with the item-mode couplings -omega_r Omega_ri g_ri,
/// Omega_ri = (omega_r + Omega_i)/2; for one item and one mode the 2x2 block behind
/// Eqs. 3.1.3-3.1.8) is solved exactly; block eigenvalues left degenerate on the scale of the
/// second-order coupling are split by the second-order operator. A single state is the
/// non-degenerate case of Eqs. 2.1.1-2.1.5. Every mode then gets its first-order components
/// on the states outside its cluster (Eqs. 2.1.3-2.1.5, 3.1.5-3.1.7).
///
/// The NumPy twin python/beamequip/reference/perturbation.py follows the same steps (forming
/// the clusters, solving them, assembling the modes) function by function.

#include "beamequip/constants.hpp"
#include "beamequip/modal.hpp"
#include "beamequip/system.hpp"

namespace beamequip {

/// Detuning of an item of fixed-base frequency omega from a beam mode of frequency Omega_l
/// (Eq. 3.1.4): alpha = (omega - Omega_l) / Omega, Omega = (omega + Omega_l) / 2 [-].
inline double detuning(double omega, double Omega_l) {
    return (omega - Omega_l) / (0.5 * (omega + Omega_l));
}

/// The tuning rule (a), the project's one definition of a tuned pair: an item and a beam mode
/// with detuning alpha and signed coupling g (g^2 = gamma) are tuned when
/// |alpha| <= tuning_edge(tau, g) = min(tau |g|, kAlphaMax). Used by the perturbation analysis
/// (pairs, the merge guard, the truncation check) and the accuracy advice (W2).
inline double tuning_edge(double tau, double g) {
    const double edge = tau * (g < 0.0 ? -g : g);
    return edge < kAlphaMax ? edge : kAlphaMax;
}
/// See tuning_edge().
inline bool is_tuned(double alpha, double g, double tau) {
    return (alpha < 0.0 ? -alpha : alpha) <= tuning_edge(tau, g);
}

/// The §3.1 parameters of item `item` (fixed-base frequency omega [rad/s], signed coupling g
/// [-]) against beam mode `mode` (frequency Omega_l [rad/s]):
/// Omega = (omega + Omega_l)/2 [rad/s], alpha = (omega - Omega_l)/Omega [-], gamma = g^2 [-],
/// zeta = [(alpha^2 + gamma)^{1/2} - alpha]/g [-] (Eq. 3.1.9 with the signed g for
/// gamma^{1/2}). To first order the pair's modes are (1, -zeta) (upper) and (zeta, 1)
/// (lower) in (sqrt(m_k) u_k, U_l).
/// \param item  equipment index (0-based), only stored
/// \param mode  beam mode number (1-based), only stored
/// \throws InvalidArgument if omega or Omega_l is not positive and finite, g is not
///         finite, or g = 0 (the item sits at a node of the mode: gamma = 0, zeta undefined).
TunedPair tuned_pair(int item, int mode, double omega, double Omega_l, double g);

/// Modes of `system` by first-order matrix perturbation (§2.1: Eqs. 2.1.1-2.1.5; §3.1:
/// Eqs. 3.1.1-3.1.9; clusters of more than two states solved as one block).
///
/// \param system            the combined system (only the beam, the items' mass, stiffness
///                          and position, and n_modes are used; damping is ignored)
/// \param tuning_threshold  tau > 0 of rule (a) above [-]
/// \return frequencies ascending [rad/s]; shapes (N, N) in Y = (u, U), mass-normalized to
///         first order (Phi^T M Phi = I + O(gamma)), with the sign convention of exact_modes;
///         method = "perturbation"; tuned_pairs (every rule-(a) pair, by item then mode);
///         clusters (every block of more than one state, in the order of their first state).
/// \throws InvalidArgument if tuning_threshold is not positive and finite; if an item
///         is tuned (rule (a)) to a beam mode above n_modes ("n_modes must be >= l ...");
///         if a block eigenvalue is not positive (gamma too large for the method).
ModalResult perturbation_modes(const System& system,
                               double tuning_threshold = kDefaultTuningThreshold);

/// perturbation_modes(system, tuning_threshold).tuned_pairs, with the same checks and the same
/// errors (the clusters are still formed, solved and guarded), without assembling the modes.
std::vector<TunedPair> perturbation_tuned_pairs(const System& system,
                                                double tuning_threshold = kDefaultTuningThreshold);

/// perturbation_modes(system, tuning_threshold) without the modes (frequencies and shapes
/// empty): its tuned_pairs and clusters, with the same checks and errors.
ModalResult perturbation_structure(const System& system,
                                   double tuning_threshold = kDefaultTuningThreshold);

}  // namespace beamequip
