#pragma once
// Internal (not installed): the envelope's default window, the rule of default_t_end() on the
// undamped exact natural frequencies, found from the pole model's. docs/derivation.md
// (Part IV) §3, "The window".
#include <Eigen/Core>
#include <vector>

#include "beamequip/poles.hpp"
#include "beamequip/system.hpp"
#include "characteristic.hpp"

namespace beamequip::detail {

/// How model_window() found the frequencies the rule needs.
enum class WindowRoute {
    model,        ///< the model's own (an exact model)
    roots,        ///< undamped roots by Newton, each in its disc
    counted,      ///< a cluster of them, or the proof of the cap, by the root count
    exact_modes,  ///< the exact modes (a cluster the root count did not settle)
};

/// The buffers of model_window(), kept by the caller from call to call.
struct WindowBuffers {
    Eigen::VectorXd w;
    std::vector<char> exact;
    std::vector<Eigen::Index> idx, merge, todo;
    std::vector<double> roots;
    struct Span {
        double lo, hi;           // the roots in (lo, hi] [rad/s]
        int below_lo, below_hi;  // ν(lo), ν(hi)
    };
    std::vector<Span> spans;
};

/// The window [s]: beat_window_rule() of the lowest undamped exact natural frequency and the
/// smallest gap between consecutive ones. Starting from the model's undamped frequencies
/// (exact for an exact model, Rayleigh quotients for the first-order one), the lowest and the
/// closest pair are refined by Newton on the undamped characteristic matrix (undamped_root,
/// each within half the distance to the nearest other frequency) until all three are exact.
/// Where Newton does not settle a root in its disc, the root count (undamped_count) settles
/// the cluster around it: its roots by bisection on the count and Newton, or the proof that
/// two lie closer than the rule's cap gap. A model with PoleModel::strong_coupling (Rayleigh
/// quotients of blocks first order cannot hold, which need not show the closest pair) has
/// every frequency by the count. Should the count not settle a cluster, the exact modes give
/// the window. `ch`: the characteristic of the system (nullptr: one is built);
/// `route`, if given, is set to the way taken.
double model_window(const System& system, const PoleModel& model, double duration,
                    Characteristic* ch, WindowBuffers& buf, WindowRoute* route = nullptr);

}  // namespace beamequip::detail
