#pragma once
/// \file analysis.hpp
/// The analysis layer: every computation the API offers, chosen by method, each returning its
/// result together with its accuracy advice (advice.hpp). The rules of which advice goes with
/// which method live here and nowhere else: the Python bindings are plain wrappers of these
/// functions (they turn the advice into beamequip.AccuracyWarning), sweep() evaluates its grid
/// with them, and a C++ caller of, say, the exact peak gets the same advice.
///
/// Adding a peak method is one entry in one table of analysis.cpp: an estimate method (a
/// function returning its own record type, an alternative of PeakEstimates) is reached by both
/// peak_estimate(method) and peak_response(method).

#include <Eigen/Core>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "beamequip/advice.hpp"
#include "beamequip/constants.hpp"
#include "beamequip/envelope.hpp"
#include "beamequip/history.hpp"
#include "beamequip/load.hpp"
#include "beamequip/modal.hpp"
#include "beamequip/newmark.hpp"
#include "beamequip/peak.hpp"
#include "beamequip/system.hpp"

namespace beamequip {

/// A result and the accuracy advice that goes with it (empty when there is none).
template <class T>
struct Advised {
    T result;
    std::vector<Advice> advice;
};

/// The options of the analyses; each method reads the fields it needs.
struct AnalysisOptions {
    double dt = 1e-4;                ///< Newmark step / sampling interval of the exact peak [s]
    std::optional<double> t_end;     ///< end of the window [s]; empty: default_t_end(system, load)
    double tuning_threshold = kDefaultTuningThreshold;  ///< tau of the tuning rule (§3.1)
    std::string spectrum = "residual_psv";  ///< spectrum value of the tuned estimate (peak.hpp)
    /// The envelope's pole model (envelope.hpp): "perturbation" (refined where it matters) or
    /// "exact".
    std::string modes = "perturbation";
    double tolerance = kEnvelopeTolerance;  ///< share the envelope's neglected poles may carry
    /// The envelope's bound (EnvelopeOptions::bound); peak_response() clears it, as it returns
    /// the estimates only.
    bool envelope_bound = true;
};

/// Methods of modes(): "exact" (Eq. 1.7), "perturbation" (§2.1, §3.1).
const std::vector<std::string>& mode_methods();
/// Modal properties by `method`; "perturbation" carries W1/W2 (perturbation_advice).
/// \throws InvalidArgument  an unknown method, and as exact_modes / perturbation_modes
Advised<ModalResult> modes(const System& system, const std::string& method = "exact",
                           double tuning_threshold = kDefaultTuningThreshold);

/// The records of peak_estimate(), one type per estimate method ("spectrum": PeakEstimate,
/// "envelope": EnvelopeEstimate). Every record type has `estimate` [length] and `formula`.
using PeakEstimates = std::variant<std::vector<PeakEstimate>, std::vector<EnvelopeEstimate>>;

/// Estimate methods, the methods of peak_estimate(): "spectrum" (§4, peak.hpp), "envelope"
/// (the phased modal sum, envelope.hpp).
const std::vector<std::string>& estimate_methods();
/// Peak estimate of every item by `method`, in item order, with its advice. "spectrum":
/// perturbation_advice, truncation_advice and, where the §4 estimate is more than
/// kSpectrumGuard from the envelope estimate, spectrum_guard_advice; "envelope":
/// envelope_advice and truncation_advice.
/// \throws InvalidArgument  an unknown method, and as the method
Advised<PeakEstimates> peak_estimate(const System& system, const ImpactLoad& load,
                                     const std::string& method = "spectrum",
                                     const AnalysisOptions& options = {});

/// Peak |u_r| of every item and, for an estimate, how each was formed.
struct PeakResponse {
    Eigen::VectorXd peaks;             ///< (m,) [length], in item order
    std::vector<std::string> formula;  ///< per item: the estimate's formula; "" for newmark/exact
};

/// Methods of peak_response(): "newmark", "exact" (time integration over the window), then
/// every estimate method.
const std::vector<std::string>& peak_methods();
/// Check a list of peak methods before any work (sweep(), evaluate_batch()): non-empty, each
/// one of peak_methods(). \throws InvalidArgument  parameter "methods"
void check_peak_methods(const std::vector<std::string>& methods);
/// Peak |u_r| of every item by `method`: "newmark" (newmark_peak) and "exact" (exact_peak,
/// sampled every dt) over [0, t_end], with time_step_advice and truncation_advice; an estimate
/// method gives the estimates of peak_estimate() and its advice.
Advised<PeakResponse> peak_response(const System& system, const ImpactLoad& load,
                                    const std::string& method = "newmark",
                                    const AnalysisOptions& options = {});

/// Methods of response(): "exact" (propagator.hpp), "closed_form" (green.hpp).
const std::vector<std::string>& response_methods();
/// Time history at the times t by `method`: "exact" with truncation_advice, "closed_form"
/// (the tuned pairs of the perturbation analysis) with perturbation_advice too.
Advised<TimeHistory> response(const System& system, const ImpactLoad& load,
                              const Eigen::VectorXd& t, const std::string& method = "exact",
                              double tuning_threshold = kDefaultTuningThreshold);

/// Newmark time history (newmark.hpp) with time_step_advice and truncation_advice.
Advised<TimeHistory> newmark_response(const System& system, const ImpactLoad& load,
                                      const NewmarkOptions& options);

}  // namespace beamequip
