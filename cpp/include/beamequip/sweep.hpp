#pragma once
/// \file sweep.hpp
/// Parameter sweeps (e.g. the paper's Fig. 3): one item's mass ratio, detuning, position and
/// damping ratio varied over a grid, every configuration evaluated on a pool of threads.

#include <Eigen/Core>
#include <atomic>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "beamequip/advice.hpp"
#include "beamequip/constants.hpp"
#include "beamequip/load.hpp"
#include "beamequip/point.hpp"
#include "beamequip/system.hpp"

namespace beamequip {

/// The grid: every combination of the four lists. An empty list keeps the base item's own
/// value (its mass ratio and detuning against `mode`, its position, its damping ratio).
struct SweepGrid {
    std::vector<double> mass_ratio;     ///< gamma of the swept item against `mode` [-]
    std::vector<double> detuning;       ///< alpha [-]
    std::vector<Point> position;        ///< x of the swept item: coordinates or point names
    std::vector<double> damping_ratio;  ///< xi of the swept item [-]
};

/// What to compute per configuration.
struct SweepOptions {
    int item = 0;                    ///< index of the swept item in the base system
    int mode = 0;                    ///< mode the item is tuned to; 0: the nearest in frequency
    /// any of peak_methods() (analysis.hpp): newmark, exact, spectrum
    std::vector<std::string> methods{"spectrum", "exact"};
    int threads = 0;                 ///< pool size; 0: all hardware threads
    double dt = 1e-4;                ///< step / sampling interval of exact and newmark [s]
    double t_end = 0.0;              ///< window [s]; 0: default_t_end of each configuration
    double tuning_threshold = kDefaultTuningThreshold;  ///< tau of the tuned-pair rule
    std::string spectrum = "residual_psv";  ///< spectrum value of the tuned estimate
    std::atomic<std::size_t>* progress = nullptr;  ///< incremented once per configuration
    /// Set by another thread to stop the sweep: no configuration starts after it is seen (the
    /// ones running finish), and the result says which ran (SweepResult::complete).
    const std::atomic<bool>* cancel = nullptr;
    /// The part of the grid evaluated, [begin, end) of the flattened configurations (end is
    /// clipped to sweep_size): a cluster runs a grid in such chunks.
    std::size_t begin = 0;
    std::size_t end = std::numeric_limits<std::size_t>::max();
};

/// Peaks of the swept item, flattened in C order over
/// (mass_ratio, detuning, position, damping_ratio).
struct SweepResult {
    SweepGrid axes;                     ///< the axes evaluated (empty ones filled)
    int mode = 0;                       ///< the mode the item was tuned to
    std::vector<std::string> methods;
    /// (end - begin, n_methods) [length]: row k is configuration begin + k; NaN where a
    /// cancelled sweep did not reach
    Eigen::MatrixXd peaks;
    std::size_t begin = 0;              ///< the first configuration evaluated
    bool complete = true;               ///< false when cancelled before the last configuration
    /// per configuration: the formula of the first estimate method ("srss"/"tuned" for
    /// spectrum), "" without one
    std::vector<std::string> formula;
    std::vector<Eigen::Index> shape;    ///< grid sizes (4 entries)
    /// The accuracy advisories of the configurations, each distinct message once, in grid
    /// order: those analysis::peak_response gives each configuration, per method.
    std::vector<Advice> advice;
};

/// Number of configurations of a grid.
std::size_t sweep_size(const SweepGrid& grid);

/// Evaluate the grid (or its configurations [options.begin, options.end)). Each configuration is
/// an independent System built from `base` with item `options.item` replaced by
/// Equipment::tuned(structure, mode, gamma, x, alpha, xi), evaluated by peak_response()
/// (analysis.hpp) for every method, on the core's pool (parallel_for); nothing is shared between
/// threads but the read-only inputs.
/// \throws InvalidArgument on a bad grid or option (before any work starts).
SweepResult sweep(const System& base, const ImpactLoad& load, const SweepGrid& grid,
                  const SweepOptions& options);

}  // namespace beamequip
