#pragma once
/// \file advice.hpp
/// Accuracy advisories: inputs the core computes correctly but whose numbers may mislead. The
/// Python bindings turn each message into a beamequip.AccuracyWarning; a C++ caller reads them.

#include <string>
#include <vector>

#include "beamequip/load.hpp"
#include "beamequip/modal.hpp"
#include "beamequip/system.hpp"

namespace beamequip {

/// Largest effective mass ratio the validation tables cover (Tables 1-2: gamma <= 0.1, where
/// the tuned frequency errors reach 3.2% (mode 1) and 7.4% (mode 3)).
constexpr double kValidatedMassRatio = 0.1;

/// Steps per period below which a mode counts as under-resolved: 20 steps keep Newmark's period
/// error (omega dt)^2/12 below 0.8% and the sampling loss of a peak, 1 - cos(pi/20), at 1.2%.
constexpr double kStepsPerPeriod = 20.0;

/// Perturbation results (method "perturbation" and the spectrum estimates built on it):
///  - any item-mode coupling gamma_ri > kValidatedMassRatio (beyond the validation tables);
///  - an item treated as detuned from a mode with a < |alpha| <= 1.5 a, a = min(tau |g|,
///    kAlphaMax) the tuning threshold, where the detuned formulas are least accurate (one
///    message per item, for the mode nearest to its threshold).
std::vector<std::string> perturbation_advice(const System& system, double tuning_threshold);

/// A time grid of step dt for Newmark or the sampled exact peak: every exact mode up to 3x the
/// highest of (item frequencies, Omega_1) needs kStepsPerPeriod steps per period.
std::vector<std::string> time_step_advice(const System& system, double dt);

/// Beam-mode truncation: the highest retained beam frequency Omega_n should reach
/// max(3 x the highest item frequency, 3 x 2 pi / t_rise), t_rise = max|p| / max|dp/dt| over
/// the load's sloped pieces (its length if none is sloped): the modes the items and the load's
/// fastest change excite.
std::vector<std::string> truncation_advice(const System& system, const ImpactLoad& load);

}  // namespace beamequip
