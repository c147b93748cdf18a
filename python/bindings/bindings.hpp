#pragma once
// Shared scaffolding of the pybind11 bindings: one bind_<area>() per file, registered from
// module.cpp, and the helpers every area uses (arrays in, counts in, advice out).
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <future>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "beamequip/advice.hpp"
#include "beamequip/errors.hpp"
#include "beamequip/point.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace pybind11::detail {
/// beamequip::Point <-> Python: a str is a named point (of a ModalStructure), a number a
/// coordinate along a beam; back to Python as the same str or float.
template <>
struct type_caster<beamequip::Point> {
    PYBIND11_TYPE_CASTER(beamequip::Point, const_name("float | str"));
    bool load(handle src, bool convert) {
        if (isinstance<str>(src)) {
            value = beamequip::Point(src.cast<std::string>());
            return true;
        }
        make_caster<double> x;
        if (!x.load(src, convert)) return false;
        value = beamequip::Point(cast_op<double>(x));
        return true;
    }
    static handle cast(const beamequip::Point& p, return_value_policy, handle) {
        if (p.is_named()) return str(p.name()).release();
        return float_(p.coordinate()).release();
    }
};
}  // namespace pybind11::detail

void bind_structure(py::module_& m);
void bind_model(py::module_& m);
void bind_load(py::module_& m);
void bind_results(py::module_& m);
void bind_system(py::module_& m);
void bind_spectrum(py::module_& m);
void bind_sweep(py::module_& m);
void bind_response(py::module_& m);
void bind_envelope(py::module_& m);
void bind_batch(py::module_& m);
void bind_pickle(py::module_& m);

namespace bindings {

/// The Python classes of the project's diagnostics (pure Python, beamequip._warnings and
/// beamequip._errors, shared with the NumPy twin); set once by module.cpp, kept alive by the
/// module's attributes.
inline py::handle accuracy_warning;
inline py::handle invalid_argument_error;

/// "%.6g" as in every message of the project.
inline std::string fmt(double v) { return beamequip::format_value(v); }
/// A point as the __repr__ of a class writes it: 60 or 'A'.
inline std::string fmt(const beamequip::Point& p) { return p.to_string(); }

/// Throw beamequip::InvalidArgument for a non-numeric value ("shape (2, 2)", "'foo'").
[[noreturn]] inline void fail(const std::string& name, const std::string& requirement,
                              const std::string& shown) {
    throw beamequip::InvalidArgument(name, requirement, shown);
}

/// A float array from Python as an Eigen vector: one-dimensional (a scalar too if
/// `allow_scalar`), else InvalidArgument "<name> must be a one-dimensional array, got shape
/// (...)". Non-numeric input fails earlier, in pybind11's conversion, as TypeError.
using FloatArray = py::array_t<double, py::array::forcecast>;
inline Eigen::VectorXd as_vector(const FloatArray& a, const char* name, bool allow_scalar = false) {
    if (a.ndim() == 1 || (allow_scalar && a.ndim() == 0)) {
        const auto n = static_cast<Eigen::Index>(a.size());
        Eigen::VectorXd v(n);
        if (a.ndim() == 0) {
            v[0] = *a.data();
        } else {
            for (Eigen::Index k = 0; k < n; ++k) v[k] = a.at(k);
        }
        return v;
    }
    std::string shape = "(";
    for (py::ssize_t d = 0; d < a.ndim(); ++d) {
        shape += (d ? ", " : "") + std::to_string(a.shape(d));
    }
    shape += a.ndim() == 1 ? ",)" : ")";
    fail(name, "a one-dimensional array", "shape " + shape);
}

/// A count from Python (n_modes, n, i, mode, n_segments): an int, or a float with an integral
/// value (20.0); else a one-line error naming the parameter, as the NumPy twin gives it:
/// InvalidArgument "<name> must be an integer >= <minimum>, got 1.5", TypeError for a bool or
/// a non-number, InvalidArgument "<name> must be >= <minimum>, got 0" below the minimum.
inline int as_count(py::handle v, const char* name, int minimum) {
    if (py::isinstance<py::bool_>(v)) {
        throw py::type_error(std::string(name) + " must be an integer, got " +
                             py::repr(v).cast<std::string>());
    }
    const auto at_most = [] {  // built only for the message
        return "<= " + std::to_string(beamequip::kMaxCount) +
               " (the largest count the core takes, MAX_COUNT)";
    };
    long long n = 0;
    if (py::isinstance<py::int_>(v) || py::hasattr(v, "__index__")) {
        // compared as Python ints: one beyond long long must not reach the cast
        const py::int_ i(py::reinterpret_borrow<py::object>(v));
        if (i > py::int_(beamequip::kMaxCount)) {
            throw beamequip::InvalidArgument(name, at_most(), py::str(i).cast<std::string>(),
                                             i.cast<double>());
        }
        if (i < py::int_(minimum)) {
            throw beamequip::InvalidArgument(name, ">= " + std::to_string(minimum),
                                             py::str(i).cast<std::string>(), i.cast<double>());
        }
        n = i.cast<long long>();
    } else if (py::isinstance<py::float_>(v) || py::hasattr(v, "__float__")) {
        const double x = py::float_(py::reinterpret_borrow<py::object>(v)).cast<double>();
        if (!(std::isfinite(x) && x == std::floor(x))) {
            throw beamequip::InvalidArgument(
                name, "an integer >= " + std::to_string(minimum), fmt(x), x);
        }
        if (x > beamequip::kMaxCount) throw beamequip::InvalidArgument(name, at_most(), fmt(x), x);
        if (x < minimum) {
            throw beamequip::InvalidArgument(name, ">= " + std::to_string(minimum), fmt(x), x);
        }
        n = static_cast<long long>(x);
    } else {
        throw py::type_error(std::string(name) + " must be an integer, got " +
                             std::string(py::str(py::type::of(v).attr("__name__"))));
    }
    return static_cast<int>(n);
}

/// Issue every advisory as a beamequip.AccuracyWarning carrying .rule and .item, attributed to
/// the Python code that called the core (the GIL must be held).
inline void warn_accuracy(const std::vector<beamequip::Advice>& advice) {
    if (advice.empty()) return;
    py::object warn = py::module_::import("warnings").attr("warn");
    for (const auto& a : advice) {
        py::object item = a.item >= 0 ? py::object(py::int_(a.item)) : py::object(py::none());
        py::object w = accuracy_warning(a.message, "rule"_a = a.rule, "item"_a = item);
        warn(w, "stacklevel"_a = 1);
    }
}

/// Run f without the GIL; its advice is issued as AccuracyWarning afterwards (warnings need
/// the GIL) and its result returned: the whole of a binding of an analysis-layer function.
template <class F>
auto advised(F&& f) {
    auto r = [&] {
        py::gil_scoped_release release;
        return f();
    }();
    warn_accuracy(r.advice);
    return std::move(r.result);
}

/// The advisories as data, (rule, item or None, message) tuples: what a chunk evaluated on a
/// cluster's worker sends back for the caller to issue.
inline py::list advice_records(const std::vector<beamequip::Advice>& advice) {
    py::list out;
    for (const auto& a : advice) {
        py::object item = a.item >= 0 ? py::object(py::int_(a.item)) : py::object(py::none());
        out.append(py::make_tuple(a.rule, item, a.message));
    }
    return out;
}

/// How often a long call of the core reports progress and looks for Ctrl-C.
inline constexpr std::chrono::milliseconds kPollInterval{50};

/// Run `job` (a call of the core that reads `cancel` and counts into `done`) on a thread of its
/// own without the GIL, while this thread reports `progress(done, total)` (unless None) every
/// kPollInterval and looks for Ctrl-C. A pending signal (PyErr_CheckSignals: its handler
/// raises, KeyboardInterrupt for SIGINT) or an exception of `progress` sets `cancel`; the job,
/// which checks the flag before each configuration, then stops within one configuration's
/// time. Returns the job's result and that Python error, if any (the caller re-raises it or
/// reports what the job completed). An error of the job itself is rethrown.
template <class F>
auto interruptible(F&& job, std::atomic<bool>& cancel, const std::atomic<std::size_t>& done,
                   std::size_t total, const py::object& progress) {
    using Result = decltype(job());
    std::optional<py::error_already_set> error;  // destroyed with the GIL held
    std::optional<Result> result;
    {
        py::gil_scoped_release release;
        auto running = std::async(std::launch::async, std::forward<F>(job));
        while (running.wait_for(kPollInterval) != std::future_status::ready) {
            if (error) continue;  // cancelled: wait for the configurations in flight
            py::gil_scoped_acquire acquire;
            try {
                if (PyErr_CheckSignals() != 0) throw py::error_already_set();
                if (!progress.is_none()) progress(done.load(), total);
            } catch (py::error_already_set& e) {
                error.emplace(std::move(e));
                cancel.store(true);
            }
        }
        result.emplace(running.get());  // rethrows an error of the job
    }
    if (!error && !progress.is_none()) progress(done.load(), total);
    return std::make_pair(std::move(*result), std::move(error));
}

}  // namespace bindings

using bindings::as_count;
using bindings::as_vector;
using bindings::FloatArray;
using bindings::fmt;
