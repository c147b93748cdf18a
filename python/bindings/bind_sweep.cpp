#include <chrono>
#include <exception>
#include <future>
#include <thread>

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
           double tuning_threshold, std::string spectrum, py::object progress) {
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
            std::atomic<std::size_t> done{0};
            o.progress = &done;
            const std::size_t total = beamequip::sweep_size(grid);
            beamequip::SweepResult result;
            {
                // The pool runs without the GIL; this thread wakes every 0.1 s to report
                // progress to Python (and only then takes the GIL).
                py::gil_scoped_release release;
                auto job = std::async(std::launch::async,
                                      [&] { return beamequip::sweep(base, load, grid, o); });
                while (job.wait_for(std::chrono::milliseconds(100)) != std::future_status::ready) {
                    if (!progress.is_none()) {
                        py::gil_scoped_acquire acquire;
                        progress(done.load(), total);
                    }
                }
                result = job.get();  // rethrows an error of the sweep
            }
            if (!progress.is_none()) progress(done.load(), total);
            // The advisories of the grid: the first few distinct ones, then a count.
            constexpr std::size_t kShown = 5;
            std::vector<beamequip::Advice> shown(
                result.advice.begin(),
                result.advice.begin() + std::min(result.advice.size(), kShown));
            if (result.advice.size() > kShown) {
                shown.push_back({"sweep", -1,
                                 std::to_string(result.advice.size() - kShown) +
                                     " more accuracy advisories in this sweep (see the "
                                     "single-system entry points for each configuration)"});
            }
            bindings::warn_accuracy(shown);
            py::dict out;
            out["axes"] = py::make_tuple(result.axes.mass_ratio, result.axes.detuning,
                                         result.axes.position, result.axes.damping_ratio);
            out["methods"] = result.methods;
            out["peaks"] = result.peaks;
            out["formula"] = result.formula;
            out["shape"] = result.shape;
            return out;
        },
        "base"_a, "load"_a, "mass_ratio"_a, "detuning"_a, "position"_a, "damping_ratio"_a,
        "item"_a = 0, "mode"_a = 0, "methods"_a = std::vector<std::string>{"spectrum", "exact"},
        "threads"_a = 0, "dt"_a = 1e-4, "t_end"_a = 0.0, "tuning_threshold"_a = beamequip::kDefaultTuningThreshold,
        "spectrum"_a = "residual_psv", "progress"_a = py::none(),
        "Low-level grid sweep in the core (see beamequip.sweep for the documented facade).");
}
