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
/// This is a line-by-line port of python/beamequip/reference/perturbation.py
/// (_perturbation_core, _solve_cluster, _check_positive, _coupling, _check_truncation).

#include "beamequip/modal.hpp"
#include "beamequip/system.hpp"

namespace beamequip {

/// Default tuning threshold tau: item r and beam mode i are tuned when
/// |alpha_ri| <= tau gamma_ri^{1/2} (§3.1). At the switch the detuned formulas miss the pair's
/// own level shift, a relative frequency error of about gamma^{1/2}/(4 tau) (within the
/// paper's "about 3%" for gamma <= 0.1 needs tau >= 2.64); the switch's mode-shape error is
/// about 1/(64 tau^6) = 2e-5 at tau = 3 (docs/derivation.md (Part II) §5).
constexpr double kDefaultTuningThreshold = 3.0;

/// Largest |alpha| ever treated as tuned: 6 - 4 sqrt(2) = 0.343, i.e. omega/Omega_l within
/// (1/sqrt(2), sqrt(2)) (docs/derivation.md (Part II) §4). The literal is sqrt(2) rounded to
/// the nearest double, so the value equals 6.0 - 4.0 * std::sqrt(2.0) bit for bit (and the
/// reference's ALPHA_MAX).
constexpr double kAlphaMax = 6.0 - 4.0 * 1.41421356237309504880;

/// The §3.1 parameters of item `item` (fixed-base frequency omega [rad/s], signed coupling g
/// [-]) against beam mode `mode` (frequency Omega_l [rad/s]):
/// Omega = (omega + Omega_l)/2 [rad/s], alpha = (omega - Omega_l)/Omega [-], gamma = g^2 [-],
/// zeta = [(alpha^2 + gamma)^{1/2} - alpha]/g [-] (Eq. 3.1.9 with the signed g for
/// gamma^{1/2}). To first order the pair's modes are (1, -zeta) (upper) and (zeta, 1)
/// (lower) in (sqrt(m_k) u_k, U_l).
/// \param item  equipment index (0-based), only stored
/// \param mode  beam mode number (1-based), only stored
/// \throws std::invalid_argument if omega or Omega_l is not positive and finite, g is not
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
/// \throws std::invalid_argument if tuning_threshold is not positive and finite; if an item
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
