#pragma once
// Internal (not installed): beat_window (modal.hpp) on frequencies the caller lets it reorder,
// and its rule for the envelope's window (window.cpp), which may know the gap only as a bound.
#include <Eigen/Core>

namespace beamequip::detail {

/// beat_window(frequencies, duration), sorting `frequencies` in place instead of a copy.
double beat_window_in_place(Eigen::VectorXd& frequencies, double duration);

/// The rule of beat_window() from the lowest frequency w1 [rad/s] and the smallest positive
/// gap between consecutive frequencies (HUGE_VAL or 0: none) [s].
double beat_window_rule(double w1, double min_gap, double duration);

/// The gap below which the rule gives its cap, whatever the gap [rad/s]: a proof that some gap
/// is smaller settles the window without the gap itself.
double beat_cap_gap(double w1);

}  // namespace beamequip::detail
