#pragma once
/// \file advice.hpp
/// Accuracy advisories: inputs the core computes correctly but whose numbers may mislead
/// (docs/errors.md, rules W1-W4). The analysis layer (analysis.hpp) returns them beside every
/// result; the Python bindings turn each into a beamequip.AccuracyWarning.

#include <string>
#include <vector>

#include "beamequip/envelope.hpp"
#include "beamequip/equipment.hpp"
#include "beamequip/load.hpp"
#include "beamequip/modal.hpp"
#include "beamequip/peak.hpp"
#include "beamequip/system.hpp"

namespace beamequip {

/// One advisory.
struct Advice {
    /// The rule: "mass_ratio" (W1), "tuning_threshold" (W2), "time_step" (W3), "truncation" (W4),
    /// "envelope" (W5), "spectrum_vs_envelope" (W6), "window" (W7), "damping" (W8).
    std::string rule;
    /// The equipment index (0-based) the advice is about, -1 if it is about the whole system.
    int item = -1;
    /// The whole sentence, e.g. "equipment[0] has the effective mass ratio gamma = 0.11 ...".
    std::string message;
};

/// Perturbation results (method "perturbation" and the estimates built on it):
///  - W1: any item-mode coupling gamma_ri > kValidatedMassRatio (beyond the validation tables);
///  - W2: an item treated as detuned from a mode with a < |alpha| <= 1.5 a, a = tuning_edge(tau,
///    g) the tuning threshold, where the detuned formulas are least accurate (one message per
///    item, for the mode nearest to its threshold).
std::vector<Advice> perturbation_advice(const System& system, double tuning_threshold);

/// W8, for the first-order closed form and §4 (the perturbation's modes are undamped and need
/// none): an item of a tuned pair (perturbation_tuned_pairs) whose damping ratio exceeds
/// kValidatedDamping (one message per item, for its lowest such mode). Called after those
/// methods succeeded, so the analysis's errors cannot arise here.
std::vector<Advice> damping_advice(const System& system, double tuning_threshold);

/// W3: a time grid of step dt for Newmark or the sampled exact peak: every exact mode up to 3x
/// the highest of (item frequencies, Omega_1) needs kStepsPerPeriod steps per period.
std::vector<Advice> time_step_advice(const System& system, double dt);

/// The load's rise time [s]: max|p| / max|dp/dt| over its sloped pieces (its fastest change; a
/// jump is left to the quasi-static response of the retained modes), or its length when no
/// piece is sloped (a rectangular pulse).
double rise_time(const ImpactLoad& load);

/// The beam frequency the retained modes should reach [rad/s]: kTruncationFactor times the
/// highest item frequency and times 2 pi / rise_time(load) (the modes the items and the load's
/// fastest change excite; the load term is left out when `load` is null).
double truncation_frequency(const std::vector<Equipment>& equipment, const ImpactLoad* load);

/// The automatic n_modes of System(n_modes=None) in Python. A structure without a bound on
/// its modes (a Beam): the truncation rule, the smallest n >= 1 with Omega_n >=
/// truncation_frequency(equipment, load) (at most Structure::kMaxModes); the omitted modes
/// then respond quasi-statically, their static share at most truncation_tail(n). A structure
/// given by its modes (a ModalStructure): every mode it has.
int required_n_modes(const Structure& structure, const std::vector<Equipment>& equipment,
                     const ImpactLoad* load);

/// The largest share of a static beam deflection the modes above n carry:
/// sum_{i>n} i^-4 / sum_{i>=1} i^-4 (mode i's static flexibility is phi_i^2/Omega_i^2 ~ i^-4):
/// 1.8% for n = 2, 0.18% for n = 5, 0.0036% for n = 20 [-].
double truncation_tail(int n);

/// W4: mode truncation: Omega_n below truncation_frequency(items, &load) (the remedy: more
/// modes, or, when the structure has no more, modes from its FE model up to that frequency).
std::vector<Advice> truncation_advice(const System& system, const ImpactLoad& load);

/// The envelope estimate's own diagnostics (docs/derivation.md (Part IV) §5):
///  - W5 "envelope": a summed pole that could not be refined to its exact root, or poles left
///    out whose bound exceeds kEnvelopeWarning of the estimate: it may be off by more;
///  - W7 "window": the estimated peak lies at the end of the window (the response may still
///    rise after t_end).
std::vector<Advice> envelope_advice(const std::vector<EnvelopeEstimate>& estimates);

/// W6 "spectrum_vs_envelope": an item whose §4 estimate differs from its envelope estimate by
/// more than kSpectrumGuard (the envelope is within a few % of the exact peak, so the paper's
/// formula is off by about as much).
std::vector<Advice> spectrum_guard_advice(const std::vector<PeakEstimate>& spectrum,
                                          const std::vector<EnvelopeEstimate>& envelope);

}  // namespace beamequip
