#pragma once
/// \file sweep.hpp
/// Parameter sweeps (e.g. the paper's Fig. 3): one item's mass ratio, detuning, position and
/// damping ratio varied over a grid, every configuration evaluated on a pool of threads.

#include <Eigen/Core>
#include <atomic>
#include <cstddef>
#include <string>
#include <vector>

#include "beamequip/load.hpp"
#include "beamequip/system.hpp"

namespace beamequip {

/// The grid: every combination of the four lists (none may be empty).
struct SweepGrid {
    std::vector<double> mass_ratio;     ///< gamma of the swept item against `mode` [-]
    std::vector<double> detuning;       ///< alpha [-]
    std::vector<double> position;       ///< x of the swept item [length]
    std::vector<double> damping_ratio;  ///< xi of the swept item [-]
};

/// What to compute per configuration.
struct SweepOptions {
    int item = 0;                    ///< index of the swept item in the base system
    int mode = 1;                    ///< beam mode the item is tuned to
    std::vector<std::string> methods{"spectrum", "exact"};  ///< any of spectrum, exact, newmark
    int threads = 0;                 ///< pool size; 0: all hardware threads
    double dt = 1e-4;                ///< step / sampling interval of exact and newmark [s]
    double t_end = 0.0;              ///< window [s]; 0: default_t_end of each configuration
    double tuning_threshold = 3.0;   ///< tau of the tuned-pair rule (spectrum)
    std::string spectrum = "residual_psv";  ///< spectrum value of the tuned estimate
    std::atomic<std::size_t>* progress = nullptr;  ///< incremented once per configuration
};

/// Peaks of the swept item, flattened in C order over
/// (mass_ratio, detuning, position, damping_ratio).
struct SweepResult {
    std::vector<std::string> methods;
    Eigen::MatrixXd peaks;              ///< (n_configurations, n_methods) [length]
    std::vector<std::string> formula;   ///< per configuration: "srss"/"tuned" (spectrum) or ""
    std::vector<Eigen::Index> shape;    ///< grid sizes (4 entries)
    /// The accuracy advisories (advice.hpp) of the configurations, each distinct message once,
    /// in grid order: the same rules as the single-system entry points, per method.
    std::vector<std::string> advice;
};

/// Number of configurations of a grid.
std::size_t sweep_size(const SweepGrid& grid);

/// Evaluate the grid. Each configuration is an independent System built from `base` with item
/// `options.item` replaced by Equipment::tuned(beam, mode, gamma, x, alpha, xi); nothing is
/// shared between threads but the read-only inputs.
/// \throws std::invalid_argument on a bad grid or option (before any work starts).
SweepResult sweep(const System& base, const ImpactLoad& load, const SweepGrid& grid,
                  const SweepOptions& options);

}  // namespace beamequip
