#pragma once
/// \file modal.hpp
/// Modal properties of the combined system: the exact generalized eigen-solution of Eq. 1.7.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "beamequip/constants.hpp"
#include "beamequip/load.hpp"
#include "beamequip/system.hpp"

namespace beamequip {

/// An (equipment item, beam mode) pair treated as tuned by the perturbation analysis (§3.1).
struct TunedPair {
    int item = 0;        ///< equipment index r (0-based)
    int mode = 1;        ///< beam mode number l (1-based)
    double Omega = 0.0;  ///< average frequency (omega_k + Omega_l)/2 [rad/s]
    double alpha = 0.0;  ///< detuning (omega_k - Omega_l)/Omega [-]
    double gamma = 0.0;  ///< effective mass ratio gamma_kl [-]
    double zeta = 0.0;   ///< eigenvector factor zeta of Eq. 3.1.9 [-]
};

/// A group of unperturbed states (equipment items and beam modes) that the perturbation
/// analysis solved as one block: a tuned pair (§3.1), an item with several modes, several items
/// on one mode, items tuned to each other. Only groups of more than one state are reported.
struct Cluster {
    std::vector<int> items;  ///< equipment indices r (0-based), ascending
    std::vector<int> modes;  ///< beam mode numbers i (1-based), ascending
};

/// Modal properties: frequencies ascending [rad/s], mass-normalized shapes (columns).
struct ModalResult {
    Eigen::VectorXd frequencies;        ///< omega_j [rad/s], ascending
    Eigen::MatrixXd shapes;             ///< column j is mode j in Y = (u, U), Phi^T M Phi = I
    std::string method;                 ///< "exact" or "perturbation"
    std::vector<TunedPair> tuned_pairs; ///< empty for "exact"
    /// Blocks of more than one state solved together by "perturbation", ordered by their
    /// first state (items before beam modes); empty for "exact".
    std::vector<Cluster> clusters;
    /// Periods 2 pi / omega_j [s].
    Eigen::VectorXd periods() const;
};

/// Exact modes: the generalized symmetric-definite eigenproblem K psi = lambda M psi (Eq. 1.7),
/// solved as the standard problem for M^{-1/2} K M^{-1/2} (M̄ is diagonal).
/// Sign convention: in each column the entry of largest |M^{1/2} psi| is positive (the first
/// such entry when several agree to 1e-12 relative).
/// \throws std::runtime_error if the eigen-solver does not converge or K is not positive
///         definite; InvalidArgument if the eigenvalue spread exceeds kMaxEigenvalueSpread.
ModalResult exact_modes(const System& system);

/// Time window [s] that contains the beat maximum of a tuned pair after the load:
/// duration + max(10 T_1, 2 pi / dw_min), capped at duration + 1000 T_1, where T_1 is the
/// longest exact period and dw_min the smallest gap between consecutive exact frequencies.
double default_t_end(const System& system, const ImpactLoad& load);

/// The rule of default_t_end() for given natural frequencies [rad/s] (any order, all > 0):
/// duration + max(10 T_1, 2 pi / dw_min), capped at duration + 1000 T_1 [s].
double beat_window(const Eigen::VectorXd& frequencies, double duration);

/// Apply the sign convention above to the columns of `shapes` in place.
void normalize_signs(const Eigen::VectorXd& mass_diagonal, Eigen::MatrixXd& shapes);

}  // namespace beamequip
