#include <limits>
#include <optional>

#include "beamequip/sweep.hpp"
#include "bindings.hpp"

using beamequip::SweepGrid;
using beamequip::SweepOptions;

void bind_sweep(py::module_& m) {
    m.def(
        "sweep",
        [](const beamequip::System& base, const beamequip::ImpactLoad& load,
           std::vector<double> mass_ratio, std::vector<double> detuning,
           std::vector<beamequip::Point> position, std::vector<double> damping_ratio, int item,
           int mode,
           std::vector<std::string> methods, int threads, double dt, double t_end,
           double tuning_threshold, std::string spectrum, py::object progress, std::size_t begin,
           std::optional<std::size_t> end) {
            SweepGrid grid{std::move(mass_ratio), std::move(detuning), std::move(position),
                           std::move(damping_ratio)};
            SweepOptions o;
            o.item = item;
            o.mode = mode;
            o.methods = std::move(methods);
            o.threads = threads;
            o.dt = dt;
            o.t_end = t_end;
            o.tuning_threshold = tuning_threshold;
            o.spectrum = std::move(spectrum);
            o.begin = begin;
            o.end = end.value_or(std::numeric_limits<std::size_t>::max());
            std::atomic<std::size_t> done{0};
            std::atomic<bool> cancel{false};
            o.progress = &done;
            o.cancel = &cancel;
            const std::size_t size = beamequip::sweep_size(grid);
            const std::size_t total = std::min(o.end, size) - std::min(o.begin, size);
            // Ctrl-C stops the pool within one configuration and is raised here.
            auto [result, interrupted] = bindings::interruptible(
                [&] { return beamequip::sweep(base, load, grid, o); }, cancel, done, total,
                progress);
            if (interrupted) throw std::move(*interrupted);
            py::dict out;
            out["axes"] = py::make_tuple(result.axes.mass_ratio, result.axes.detuning,
                                         result.axes.position, result.axes.damping_ratio);
            out["methods"] = result.methods;
            out["peaks"] = result.peaks;
            out["formula"] = result.formula;
            out["shape"] = result.shape;
            out["begin"] = result.begin;
            out["advice"] = bindings::advice_records(result.advice);
            return out;
        },
        "base"_a, "load"_a, "mass_ratio"_a, "detuning"_a, "position"_a, "damping_ratio"_a,
        "item"_a = 0, "mode"_a = 0, "methods"_a = std::vector<std::string>{"spectrum", "exact"},
        "threads"_a = 0, "dt"_a = 1e-4, "t_end"_a = 0.0,
        "tuning_threshold"_a = beamequip::kDefaultTuningThreshold, "spectrum"_a = "residual_psv",
        "progress"_a = py::none(), "begin"_a = 0, "end"_a = py::none(),
        "Low-level grid sweep in the core, configurations [begin, end) of the flattened grid "
        "(see beamequip.sweep for the documented facade). The advisories come back as "
        "(rule, item, message) records under 'advice'; Ctrl-C stops the pool and is raised.");
}
