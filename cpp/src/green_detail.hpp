#pragma once
// Internal (not installed): closed_form_model (green.hpp) into storage the caller keeps.
#include "beamequip/green.hpp"

namespace beamequip::detail {

/// closed_form_model(system, x_p, tuning_threshold, want_coefficients) into `out`. Every member
/// is written; for the paper's model in out's own storage, with the analysis's buffers kept per
/// thread: a repeated model of a system of one size allocates nothing (the general first-order
/// model still builds its pole model).
void closed_form_model(const System& system, const Point& x_p, double tuning_threshold,
                       bool want_coefficients, GreenModel& out);

}  // namespace beamequip::detail
