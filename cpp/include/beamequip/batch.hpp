#pragma once
/// \file batch.hpp
/// Batches of configurations, the samples of a Monte Carlo run: a base system and load, and per
/// configuration new values of some of item `item`'s frequency, damping ratio, mass and
/// position and of the load's amplitude, duration and position. Each configuration is its own
/// System and ImpactLoad (configuration()), evaluated by analysis::peak_response on the core's
/// pool of threads, the same function and the same pool as sweep().

#include <Eigen/Core>
#include <atomic>
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "beamequip/advice.hpp"
#include "beamequip/constants.hpp"
#include "beamequip/equipment.hpp"
#include "beamequip/load.hpp"
#include "beamequip/system.hpp"

namespace beamequip {

/// The varied parameters, one column per parameter and one entry per configuration. An empty
/// column keeps the base value; the others all have the batch's length.
struct Variations {
    std::vector<double> frequency;       ///< omega of item `item` [rad/s], > 0
    std::vector<double> damping_ratio;   ///< xi of item `item` [-], >= 0
    std::vector<double> mass;            ///< m of item `item` [mass], > 0
    std::vector<double> position;        ///< x of item `item` [length], in [0, L]
    std::vector<double> load_amplitude;  ///< the load's amplitude (load_amplitude()) [force]
    std::vector<double> load_duration;   ///< the load's duration (ImpactLoad::duration) [s], > 0
    std::vector<double> load_position;   ///< x_p of the load [length], in [0, L]
};

/// The names of the parameters, in the order of the fields of Variations: "frequency",
/// "damping_ratio", "mass", "position", "load_amplitude", "load_duration", "load_position".
const std::vector<std::string>& variation_parameters();

/// The column of Variations named `name` (one of variation_parameters()).
/// \throws InvalidArgument  an unknown name (parameter "vary", the names listed)
std::vector<double>& variation(Variations& v, const std::string& name);
const std::vector<double>& variation(const Variations& v, const std::string& name);

/// The number of configurations: the common length of the non-empty columns (0 if all are
/// empty). \throws InvalidArgument  columns of different lengths
std::size_t batch_size(const Variations& v);

/// The amplitude of a load: its knot value of the largest magnitude (the first of equal ones),
/// e.g. `amplitude` of ImpactLoad::rectangular, and of half_sine for an even n_segments [force].
double load_amplitude(const ImpactLoad& load);

/// An item moved to the point x of the structure (today a coordinate along the beam [length]);
/// mass, stiffness and damping kept.
Equipment placed(const Equipment& item, const Point& x);
/// A load moved to the point x of the structure (today a coordinate along the beam [length]).
ImpactLoad placed(const ImpactLoad& load, const Point& x);

/// Check every value of a batch before any work: the columns' lengths, each value (a bad one is
/// named with its configuration's index, offset by `first_index`: "mass[17] must be positive
/// and finite, got -0.2"), the item index, a base load of nonzero amplitude when the
/// amplitude varies.
/// \throws InvalidArgument
void check_variations(const System& base, const ImpactLoad& load, const Variations& v, int item,
                      std::size_t first_index = 0);

/// The system and the load of configuration k (0-based, within the batch):
///  - item `item`: when its frequency, damping ratio or mass varies,
///    Equipment::from_frequency(m, omega, xi, x) from the varied values and the base item's
///    own (omega = sqrt(k/m), xi = c / (2 sqrt(k m))), so that the others keep their values;
///    else the base item, moved to the varied position (placed());
///  - the load: the base load's knot values scaled by load_amplitude / load_amplitude(base),
///    its knot times by load_duration / base.duration(), moved to load_position (placed());
///  - the beam, the other items, n_modes and the beam's damping of the base system.
/// Unvaried, a part is the base's own (bit for bit).
/// \throws InvalidArgument  as check_variations for configuration k, and as System
std::pair<System, ImpactLoad> configuration(const System& base, const ImpactLoad& load,
                                            const Variations& v, int item, std::size_t k);

/// What to compute per configuration.
struct BatchOptions {
    int item = 0;  ///< the item whose peak is recorded (and whose parameters vary)
    /// any of peak_methods() (analysis.hpp)
    std::vector<std::string> methods{"envelope"};
    int threads = 0;              ///< pool size; 0: all hardware threads
    double dt = 1e-4;             ///< step / sampling interval of exact and newmark [s]
    std::optional<double> t_end;  ///< window [s]; empty: default_t_end of each configuration
    double tuning_threshold = kDefaultTuningThreshold;  ///< tau of the tuning rule (§3.1)
    std::string spectrum = "residual_psv";  ///< spectrum value of the tuned estimate
    std::size_t first_index = 0;  ///< index of the batch's first configuration in the run
    std::atomic<std::size_t>* progress = nullptr;  ///< incremented once per configuration
    /// Set by another thread to stop: no configuration starts after it is seen (those running
    /// finish); BatchResult::evaluated says which ran.
    const std::atomic<bool>* cancel = nullptr;
};

/// How many distinct advisories a batch keeps (in configuration order); the rest are counted.
inline constexpr std::size_t kBatchAdviceKept = 5;

/// The peaks of a batch.
struct BatchResult {
    std::vector<std::string> methods;
    /// (n, n_methods) [length]: the peak |u| of item `item` per configuration and method;
    /// NaN where a cancelled batch did not reach
    Eigen::MatrixXd peaks;
    std::vector<unsigned char> evaluated;  ///< per configuration: 1 if it ran
    bool complete = true;                  ///< every configuration ran
    /// The first kBatchAdviceKept distinct advisories (by message), in configuration order:
    /// those peak_response gives each configuration, per method.
    std::vector<Advice> advice;
    std::size_t advised = 0;  ///< configurations with at least one advisory
};

/// Evaluate every configuration of the batch: configuration(k) by peak_response (analysis.hpp)
/// for every method with the options' dt, t_end and tuning threshold, so that each peak equals
/// that of peak_response on the configuration's own system and load. Runs on the core's pool
/// (parallel_for); a configuration's numbers do not depend on the thread count.
/// \throws InvalidArgument  check_variations, a bad option (before any work starts); an error
///         of one configuration's analysis, its parameter prefixed "sample[k]."
BatchResult evaluate_batch(const System& base, const ImpactLoad& load, const Variations& v,
                           const BatchOptions& options);

}  // namespace beamequip
