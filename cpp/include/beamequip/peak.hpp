#pragma once
/// \file peak.hpp
/// Peak equipment displacement from the response spectrum of the load, without time
/// integration (paper §4; derivation: docs/derivation.md (Part III) §5).
///
/// * Detuned item r, Eq. 4.1.1 re-derived from Eq. 2.2.4 (the contributions of all beam modes
///   to the item's own modal coordinate add before squaring):
///       |u_r|max ~ { [sum_i c_ri]^2 S_D(omega_r, xi_r)^2 + sum_i c_ri^2 S_D(Omega_i, zeta_b)^2 }^{1/2},
///   c_ri = omega_r^2 phi_i(x_r) phi_i(x_p)/(Omega_i^2 - omega_r^2), S_D the whole-history
///   spectral displacement; the two modes of another item's tuned pair enter as two more terms.
/// * Item k of a tuned pair (k, l), Eqs. 4.1.5/4.1.7 (corrected):
///       |u_k|max ~ |phi_l(x_p) phi_l(x_k)| e^{-Gamma} S / (Omega (theta^2 + xi^2)^{1/2}),
///   Gamma = arctan(theta/xi)/(theta/xi), theta of Eq. 3.2.12, xi the mean envelope decay of
///   the pair's poles, S by default the residual (free-vibration) pseudo-velocity
///   Omega S_D^res(Omega, xi/2); combined in quadrature with the SRSS of the non-dominant terms
///   (the other beam modes and the pair's response to the non-dominant part of its load).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "beamequip/green.hpp"
#include "beamequip/load.hpp"
#include "beamequip/modal.hpp"
#include "beamequip/system.hpp"

namespace beamequip {

/// The estimated peak |u_r| of one item and how it was obtained.
struct PeakEstimate {
    int item = 0;               ///< equipment index r (0-based)
    double estimate = 0.0;      ///< estimated max_t |u_r(t)| [length]
    /// "srss" (Eq. 4.1.1), "tuned" (Eqs. 4.1.5/4.1.7), or "modal_srss": the SRSS over the poles
    /// of the general first-order model, for systems with a cluster beyond one item tuned to one
    /// mode, where the paper gives no formula (docs/derivation.md (Part IV) §6)
    std::string formula;
    // --- the tuned formula (all 0 / "" for "srss")
    int mode = 0;               ///< tuned beam mode l (1-based), 0 if none
    double Omega = 0.0;         ///< the pair's mean frequency [rad/s]
    double alpha = 0.0;         ///< the pair's detuning [-]
    double gamma = 0.0;         ///< the pair's effective mass ratio [-]
    double theta = 0.0;         ///< beat rate theta (Eq. 3.2.12, corrected) [-]
    double rho = 0.0;           ///< decay split rho (Eq. 3.2.13, corrected) [-]
    double xi = 0.0;            ///< mean envelope decay ratio xi_m of the pair's poles [-]
    double Gamma = 0.0;         ///< arctan(theta/xi)/(theta/xi) (Eq. 4.1.5) [-]
    std::string spectrum;       ///< the spectrum value used: residual_psv, residual_sv, psv, sv
    double spectrum_value = 0.0;  ///< S of Eq. 4.1.5 at (Omega, xi/2) [force * time]
    double dominant = 0.0;      ///< the Eq. 4.1.5 term [length]
    double non_dominant = 0.0;  ///< SRSS of the non-dominant terms, added in quadrature [length]
    // --- the SRSS terms (all terms for "srss", the non-dominant ones for "tuned")
    Eigen::VectorXd coefficients;    ///< c_j [1/mass]
    Eigen::VectorXd omegas;          ///< oscillator frequencies [rad/s]
    Eigen::VectorXd damping_ratios;  ///< oscillator damping ratios [-]
    Eigen::VectorXd SD;              ///< whole-history S_D(omega_j, xi_j) [force * time^2]
};

/// The spectrum choices of the tuned estimate, the first being the default (the derivation's).
inline const std::vector<std::string>& peak_spectra() {
    static const std::vector<std::string> names{"residual_psv", "residual_sv", "psv", "sv"};
    return names;
}

/// Peak estimate of every item (§4), in item order, on closed_form_model(system, x_p, tau).
/// \param tuning_threshold  tau of the perturbation analysis
/// \param spectrum  S of the tuned estimate: "residual_psv" (default: Omega S_D of the free
///                  vibration after the load, which the derivation gives), "residual_sv"
///                  (its relative velocity), "psv", "sv" (whole-history values)
/// \throws InvalidArgument  a bad spectrum name, or a bad input of closed_form_model
std::vector<PeakEstimate> peak_estimate(const System& system, const ImpactLoad& load,
                                        double tuning_threshold = kDefaultTuningThreshold,
                                        const std::string& spectrum = "residual_psv");

/// The estimates of peak_estimate() as a vector (m,) [length]: the form of
/// System.peak_response(load, method="spectrum").
Eigen::VectorXd spectrum_peak(const System& system, const ImpactLoad& load,
                              double tuning_threshold = kDefaultTuningThreshold,
                              const std::string& spectrum = "residual_psv");

}  // namespace beamequip
