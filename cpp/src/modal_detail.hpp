#pragma once
// Internal (not installed): beat_window (modal.hpp) on frequencies the caller lets it reorder.
#include <Eigen/Core>

namespace beamequip::detail {

/// beat_window(frequencies, duration), sorting `frequencies` in place instead of a copy.
double beat_window_in_place(Eigen::VectorXd& frequencies, double duration);

}  // namespace beamequip::detail
