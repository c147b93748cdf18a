#pragma once
/// \file envelope.hpp
/// The envelope estimate of each item's peak displacement: the phased modal sum, without a time
/// history (derivation, error bound and proof of the bound: docs/derivation.md (Part IV)).
///
/// From the pole–residue model (poles.hpp), u_r(t) = Σ_j w_j Re[R_rj q_j(t)] exactly, where
/// q_j is the response of the first-order mode s_j to the load: during the pulse a closed-form
/// piecewise recurrence, after it the free phasor q_j(t) = Q_j e^{s_j (t − t_d)} with
/// Q_j = ∫ e^{s_j (t_d − τ)} p(τ) dτ, the load's Laplace transform at the pole. The poles are
/// ranked by a bound of what each can contribute, w_j |R_rj| max_t |q_j(t)|; the smallest set
/// carrying all but a fraction `tolerance` of the peak is summed *with its phases* and its
/// maximum is found by a search on the envelope scale: samples at 8 per period of the fastest
/// summed pole, refined by Newton's method on du/dt, the search cut where the monotone envelope
/// Σ_j w_j |R_rj Q_j| e^{Re s_j τ} falls below the best value found. Close modes (a tuned pair,
/// a cluster of items on one mode, items tuned to each other) thus beat exactly, the peak
/// during a long pulse is included, and the neglected poles' share is bounded.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "beamequip/constants.hpp"
#include "beamequip/load.hpp"
#include "beamequip/perturbation.hpp"
#include "beamequip/poles.hpp"
#include "beamequip/system.hpp"

namespace beamequip {

/// What the envelope estimate uses.
struct EnvelopeOptions {
    /// "perturbation" (default): the first-order model (first_order_pole_model), its summed
    /// poles refined to the exact roots (refine_poles); "exact": exact_pole_model.
    std::string modes = "perturbation";
    double t_end = 0.0;  ///< end of the window [s]; 0: the default window (see below)
    double tuning_threshold = kDefaultTuningThreshold;  ///< τ of the perturbation analysis
    /// Largest share of the estimate the neglected poles may carry (their bound) [-].
    double tolerance = kEnvelopeTolerance;
    /// Compute `bound` (and `neglected` with exact residues): every pole is made exact, after
    /// the search (the estimate does not depend on it). peak_response() skips it.
    bool bound = true;
};

/// The envelope estimate of one item's peak and how it was obtained.
struct EnvelopeEstimate {
    int item = 0;              ///< equipment index r (0-based)
    std::string formula = "envelope";  ///< how it was formed (every estimate record has one)
    double estimate = 0.0;     ///< max_t |u_r(t)| of the phased sum of the summed poles [length]
    /// Upper bound of the exact peak over all t >= 0: Σ_j w_j |R_rj| min(∫|p| dt, TV(p)/|s_j|)
    /// over every pole, each exact (Part IV §4) [length]; 0 when not asked for
    /// (EnvelopeOptions::bound).
    double bound = 0.0;
    double time = 0.0;         ///< time of the estimated peak [s]
    bool during_pulse = false; ///< the peak lies within the load's duration
    double t_end = 0.0;        ///< end of the window searched [s]
    /// Bound of what the poles left out of the sum contribute [length] (with exact residues when
    /// the bound is computed, else with those the selection used).
    double neglected = 0.0;
    int n_poles = 0;           ///< poles summed with their phases
    /// The dominant poles at the peak, largest |share| first: every summed pole whose share of
    /// u_r(time) is at least 5%, and at least one.
    Eigen::VectorXd frequencies;     ///< |s_j| [rad/s]
    Eigen::VectorXd damping_ratios;  ///< −Re s_j/|s_j| [-]
    Eigen::VectorXd shares;          ///< w_j Re[R_rj q_j(time)] / u_r(time) [-] (signed)
    std::vector<int> states;         ///< unperturbed state of each (0..m-1 item, m+i-1 beam mode i)
    std::string modes;               ///< "perturbation" or "exact" (the model actually used)
    /// Why the exact model replaced the first-order one ("" if it did not): the perturbation
    /// analysis refused the system (its message), a pole that carries the peak could not be
    /// refined, a summed pair is nearly double and cancels (kNearDouble, kCancellation), or a
    /// summed beam pole is all but uncoupled (kUncoupled).
    std::string fallback;
    /// Largest relative correction refine_poles made to a summed first-order pole (the
    /// perturbation's error where it matters); 0 for "exact".
    double first_order_error = 0.0;
    bool refined = true;             ///< every summed pole is exact (refinement converged)
};

/// Names accepted for EnvelopeOptions::modes.
inline const std::vector<std::string>& envelope_modes() {
    static const std::vector<std::string> names{"perturbation", "exact"};
    return names;
}

/// Envelope estimate of every item (in item order). The default window is beat_window() of
/// the model's frequencies |s_j|, the rule of default_t_end().
/// Safe to call from several threads at once. Each thread keeps its own buffers and
/// characteristic matrix from one call to the next (sized by the largest system it has seen,
/// freed when the thread ends), so repeated calls on systems of one size do not allocate them.
/// \throws std::invalid_argument  a bad option (modes, t_end < 0, tolerance outside (0, 1),
///         tuning_threshold), the load outside the beam, and as the pole models
std::vector<EnvelopeEstimate> envelope_estimate(const System& system, const ImpactLoad& load,
                                                const EnvelopeOptions& options = {});

/// The estimates of envelope_estimate() as a vector (m,) [length].
Eigen::VectorXd envelope_peak(const System& system, const ImpactLoad& load,
                              const EnvelopeOptions& options = {});

}  // namespace beamequip
