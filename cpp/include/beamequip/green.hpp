#pragma once
/// \file green.hpp
/// Closed-form response of the combined system from the first-order modal model (paper §2.1,
/// §2.2, §3.1, §3.2; derivation: docs/derivation.md (Part III) §3–4).
///
/// Every Green's function of the first-order model is a sum of complex exponentials,
///
///     Y(t) = sum_j 2 Re[ c_j q_j(t) ],    q_j(t) = int_0^t e^{s_j (t - tau)} p(tau) dtau,
///
/// with poles s_j in the upper half plane and one coefficient vector c_j (N entries: the m
/// equipment rows, then the n beam-modal rows) per pole:
///   * a detuned equipment mode r (Eqs. 2.1.3–2.1.5, 2.2.1–2.2.2) and a detuned beam mode i
///     (Eq. 2.2.3) are single-degree-of-freedom oscillators, h_{w,xi}(t) = e^{-xi w t}
///     sin(w_d t)/w_d = 2 Re[e^{s t}/(2 i w_d)], s = -xi w + i w_d;
///   * a tuned pair (item k, beam mode l) is the 2x2 system of Eqs. 3.2.3–3.2.5, inverted by
///     the Laplace transform and residues (Eqs. 3.2.6–3.2.8, regenerated; the printed
///     Eqs. 3.2.10–3.2.13 are garbled): two poles near i Omega.
/// The convolution of e^{s(t - tau)} with a linear load piece is exact (phi_1, phi_2
/// functions), so the closed form carries no quadrature error: what separates it from
/// exact_response_at is the first-order perturbation model alone (O(gamma) for detuned items,
/// O(gamma^{1/2}) for a tuned pair).

#include <Eigen/Core>
#include <complex>
#include <stdexcept>
#include <string>
#include <vector>

#include "beamequip/errors.hpp"
#include "beamequip/history.hpp"
#include "beamequip/load.hpp"
#include "beamequip/modal.hpp"
#include "beamequip/perturbation.hpp"  // perturbation_tuned_pairs
#include "beamequip/system.hpp"

namespace beamequip {

/// One single-degree-of-freedom contribution coefficient * (h_{omega, xi} * p)(t) to an item's
/// displacement: a term of the SRSS estimate (Eq. 4.1.1 as re-derived from Eq. 2.2.4).
struct SrssTerm {
    double coefficient = 0.0;    ///< [1/mass]: item displacement per unit-mass oscillator response
    double omega = 0.0;          ///< oscillator frequency [rad/s]
    double damping_ratio = 0.0;  ///< oscillator damping ratio [-], in [0, 1)
};

/// The ingredients of the tuned estimate (Eq. 4.1.5) of one pair, from its two poles.
struct TunedPairModel {
    TunedPair pair;          ///< the pair as given
    double theta = 0.0;      ///< beat rate theta of Eq. 3.2.12 (corrected): |Re sqrt(disc)| [-]
    double rho = 0.0;        ///< decay split rho of Eq. 3.2.13 (corrected) [-]
    double xi = 0.0;         ///< mean envelope decay xi_m (= xi_k + zeta_l): e^{-xi_m Omega t/2}
    double amplitude = 0.0;  ///< |phi_l(x_p) phi_l(x_k)| [1/mass]
};

/// The first-order modal model of a System for one load position.
struct GreenModel {
    Eigen::VectorXcd poles;          ///< s_j [rad/s], Im s_j > 0 (nP)
    Eigen::MatrixXcd coefficients;   ///< (N, nP): Y(t) = sum_j 2 Re[coefficients(:, j) q_j(t)]
    std::vector<TunedPair> pairs;    ///< the tuned pairs used (as given)
    std::vector<int> pair_of_item;   ///< per item: index into `pairs`/`tuned`, or -1 if detuned
    std::vector<std::vector<SrssTerm>> srss;  ///< per item: its SRSS terms (Eq. 4.1.1); for a
                                              ///< tuned item the non-dominant terms (§5.2a)
    std::vector<TunedPairModel> tuned;        ///< per pair, in the order of `pairs`
    /// true: the paper's model (every cluster one item tuned to one beam mode); false: the
    /// general first-order model of closed_form_model (no pairs, one SRSS term per pole).
    bool paper = true;
};

/// Build the first-order model (Eqs. 2.1.3–2.1.5, 3.2.3–3.2.9) for a load at x_p.
/// Couplings at a node (Structure::is_node_value) are exactly 0.
/// \param pairs  the tuned pairs (of the perturbation analysis: perturbation_tuned_pairs()); only
///               disjoint pairs are supported (one item per mode and one mode per item).
///               Omega, alpha, gamma and zeta of each pair are used as given.
/// \throws InvalidArgument  x_p not a point of the structure; a pair with item outside [0, m), mode
///         outside [1, n], non-finite or non-positive Omega/gamma, non-finite alpha/zeta; an
///         over-damped item or mode (damping ratio >= 1); an item resonant with a beam mode
///         (omega_r = Omega_i, coupled) that is not in `pairs`; an item or a mode in more
///         than one pair (closed_form_model covers that)
GreenModel green_model(const System& system, const Point& x_p,
                       const std::vector<TunedPair>& pairs);

/// green_model() without the closed-form poles and coefficients (`poles` and `coefficients`
/// empty): the SRSS terms, pair_of_item and the tuned-pair models that peak_estimate() uses,
/// the same values, with the same checks and errors.
GreenModel green_model_terms(const System& system, const Point& x_p,
                             const std::vector<TunedPair>& pairs);

/// true if every cluster is one item tuned to one beam mode: the paper's model applies.
bool paper_model_applies(const std::vector<Cluster>& clusters);

/// The first-order model of the closed form and of the §4 estimate, for any system: the
/// paper's (green_model with the tuned pairs of the perturbation analysis) where every
/// cluster of the perturbation analysis is one item tuned to one beam mode; otherwise the
/// general first-order model: every pole of first_order_pole_model (the perturbation modes,
/// any cluster, as damped Rayleigh–Ritz groups), `paper` false, no pairs, and per item one
/// SRSS term per pole with the coefficient 2 omega_d |R_rj| (docs/derivation.md (Part IV) §6).
/// \throws std::invalid_argument  as perturbation_modes and green_model
GreenModel closed_form_model(const System& system, const Point& x_p,
                             double tuning_threshold = kDefaultTuningThreshold,
                             bool want_coefficients = true);

/// Closed-form history of all N unknowns at the times t (any order, each finite and >= 0):
/// displacement Y = sum_j 2 Re[c_j q_j], velocity Y' = sum_j 2 Re[c_j s_j q_j] (every Green's
/// function starts at 0), acceleration Y'' = sum_j 2 Re[c_j s_j^2 q_j] + p(t+) sum_j 2 Re[c_j s_j]
/// (from q' = s q + p, with the right limit p(t+), 0 at and after the last knot, as the exact
/// history of docs/api.md), from closed_form_model(system, load.x(), tuning_threshold).
/// Detuned items: Eq. 2.2.4; a tuned pair: Eqs. 3.2.9/3.2.13–3.2.14; other clusters: the
/// general first-order model. method = "closed_form".
/// \throws InvalidArgument  a bad t or a bad input of closed_form_model
TimeHistory closed_form_response(const System& system, const ImpactLoad& load,
                                 const Eigen::VectorXd& t,
                                 double tuning_threshold = kDefaultTuningThreshold);

/// e^z, phi_1(z) = (e^z - 1)/z and phi_2(z) = (e^z - 1 - z)/z^2 (Taylor series for |z| < 1):
/// the three coefficients of a linear piece's exact step, with one exponential for all three.
void phi12(std::complex<double> z, std::complex<double>& ez, std::complex<double>& p1,
           std::complex<double>& p2);

}  // namespace beamequip
