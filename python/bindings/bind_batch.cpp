#include <optional>

#include "beamequip/batch.hpp"
#include "bindings.hpp"

using beamequip::ImpactLoad;
using beamequip::System;
using beamequip::Variations;

namespace {

// {name: 1-D array} -> Variations (an unknown name: InvalidArgument "vary", the names listed).
Variations variations(const py::dict& columns) {
    Variations v;
    for (auto [key, value] : columns) {
        const std::string name = py::str(key);
        const Eigen::VectorXd a =
            as_vector(py::cast<FloatArray>(value), ("vary['" + name + "']").c_str());
        beamequip::variation(v, name).assign(a.data(), a.data() + a.size());
    }
    return v;
}

}  // namespace

void bind_batch(py::module_& m) {
    m.attr("VARIATION_PARAMETERS") = py::tuple(py::cast(beamequip::variation_parameters()));
    m.attr("BATCH_ADVICE_KEPT") = beamequip::kBatchAdviceKept;

    m.def(
        "check_variations",
        [](const System& base, const ImpactLoad& load, const py::dict& columns, int item) {
            const Variations v = variations(columns);
            beamequip::check_variations(base, load, v, item);
            return beamequip::batch_size(v);
        },
        "base"_a, "load"_a, "columns"_a, "item"_a = 0,
        R"doc(Check the varied values of a batch before any work (see beamequip.monte_carlo).

Parameters
----------
base : System
load : ImpactLoad
columns : dict[str, array]
    Per parameter of ``VARIATION_PARAMETERS`` its values, one per configuration.
item : int
    The item whose frequency, damping ratio, mass and position vary.

Returns
-------
int
    The number of configurations.

Raises
------
InvalidArgumentError
    A bad value, named with its index (``"mass[17] must be positive and finite, got -0.2"``),
    columns of different lengths, an unknown name (parameter ``vary``), a bad item.
)doc");

    m.def(
        "configuration",
        [](const System& base, const ImpactLoad& load, const py::dict& columns, int item,
           std::size_t k) {
            const Variations v = variations(columns);
            beamequip::check_variations(base, load, v, item);
            if (k >= beamequip::batch_size(v)) {
                throw beamequip::InvalidArgument(
                    "k", "< the number of configurations (" +
                             std::to_string(beamequip::batch_size(v)) + ")",
                    std::to_string(k), static_cast<double>(k));
            }
            auto [s, l] = beamequip::configuration(base, load, v, item, k);
            return py::make_tuple(std::move(s), std::move(l));
        },
        "base"_a, "load"_a, "columns"_a, "item"_a, "k"_a,
        R"doc((System, ImpactLoad) of configuration k of a batch: item ``item`` rebuilt by
``Equipment.from_frequency(mass, omega, damping_ratio, x)`` when its frequency, damping ratio
or mass varies (the others keep the base item's values), else moved to the varied position;
the load's knot values scaled to the varied amplitude (the knot value of the largest
magnitude), its knot times to the varied duration, moved to the varied position. What is not
varied is the base's own.)doc");

    m.def(
        "evaluate_batch",
        [](const System& base, const ImpactLoad& load, const py::dict& columns, int item,
           std::vector<std::string> methods, int threads, double dt, std::optional<double> t_end,
           double tuning_threshold, std::string spectrum, std::size_t first_index,
           py::object progress) {
            const Variations v = variations(columns);
            beamequip::BatchOptions o;
            o.item = item;
            o.methods = std::move(methods);
            o.threads = threads;
            o.dt = dt;
            o.t_end = t_end;
            o.tuning_threshold = tuning_threshold;
            o.spectrum = std::move(spectrum);
            o.first_index = first_index;
            std::atomic<std::size_t> done{0};
            std::atomic<bool> cancel{false};
            o.progress = &done;
            o.cancel = &cancel;
            const std::size_t n = beamequip::batch_size(v);
            auto [result, interrupted] = bindings::interruptible(
                [&] { return beamequip::evaluate_batch(base, load, v, o); }, cancel, done, n,
                progress);
            // Ctrl-C: the configurations that ran are returned (the caller reports them);
            // any other error of a signal handler or of the progress callback is raised.
            if (interrupted && !interrupted->matches(PyExc_KeyboardInterrupt)) {
                throw std::move(*interrupted);
            }
            py::array_t<bool> evaluated(static_cast<py::ssize_t>(n));
            auto e = evaluated.mutable_unchecked<1>();
            for (std::size_t k = 0; k < n; ++k) e(static_cast<py::ssize_t>(k)) = result.evaluated[k];
            py::dict out;
            out["methods"] = result.methods;
            out["peaks"] = result.peaks;
            out["evaluated"] = evaluated;
            out["complete"] = result.complete;
            out["interrupted"] = interrupted.has_value();
            out["advice"] = bindings::advice_records(result.advice);
            out["advised"] = result.advised;
            return out;
        },
        "base"_a, "load"_a, "columns"_a, "item"_a = 0,
        "methods"_a = std::vector<std::string>{"envelope"}, "threads"_a = 0, "dt"_a = 1e-4,
        "t_end"_a = py::none(), "tuning_threshold"_a = beamequip::kDefaultTuningThreshold,
        "spectrum"_a = "residual_psv", "first_index"_a = 0, "progress"_a = py::none(),
        R"doc(Peaks of item ``item`` for every configuration of a batch, on the core's pool.

Low level (see beamequip.monte_carlo): each configuration (``configuration``) is evaluated by
the analysis layer's peak_response for every method, with ``dt``, ``t_end`` (None: each
configuration's own default window) and ``tuning_threshold`` as ``System.peak_response`` has
them. ``progress(done, total)`` is called every 50 ms. Ctrl-C stops the pool within one
configuration: the result then has ``interrupted`` True and NaN peaks where it did not reach.

Returns
-------
dict
    ``methods``; ``peaks`` (n, n_methods) [length]; ``evaluated`` (n,) bool; ``complete``;
    ``interrupted``; ``advice``, the first ``BATCH_ADVICE_KEPT`` distinct advisories as
    (rule, item, message) records, in configuration order; ``advised``, the number of
    configurations with advice. Advice is returned, not warned: a batch may run on a
    cluster's worker.
)doc");
}
