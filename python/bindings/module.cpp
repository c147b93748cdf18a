#include "beamequip/build_info.hpp"
#include "beamequip/validate.hpp"
#include "bindings.hpp"

#include <pybind11/warnings.h>

std::string fmt(double v) { return beamequip::format_value(v); }

Eigen::VectorXd as_vector(const FloatArray& a, const char* name, bool allow_scalar) {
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
    throw std::invalid_argument(std::string(name) + " must be a one-dimensional array, got shape " +
                                shape);
}

namespace {
py::handle g_accuracy_warning;  // the AccuracyWarning type, owned by the module
}

void warn_accuracy(const std::vector<std::string>& messages) {
    for (const auto& msg : messages) py::warnings::warn(msg.c_str(), g_accuracy_warning, 2);
}

PYBIND11_MODULE(_core, m) {
    m.doc() = "beamequip._core: the C++/Eigen core of beamequip (see beamequip for the API).";
    // Results that are computed right but may mislead (docs/errors.md lists the rules).
    // The category lives in pure Python (beamequip._warnings) so that the NumPy twin raises the
    // very same class; the module keeps it alive.
    py::object category = py::module_::import("beamequip._warnings").attr("AccuracyWarning");
    m.attr("AccuracyWarning") = category;
    g_accuracy_warning = category;
    bind_model(m);
    bind_load(m);
    bind_results(m);
    bind_spectrum(m);
    bind_sweep(m);
    bind_response(m);  // before bind_system: System.peak_estimate returns PeakEstimate
    bind_envelope(m);
    bind_system(m);
    m.def(
        "build_info",
        [] {
            const auto b = beamequip::build_info();
            py::dict d;
            d["version"] = b.version;
            d["eigen_version"] = b.eigen_version;
            d["eigen_source"] = b.eigen_source;
            d["eigen_dir"] = b.eigen_dir;
            d["compiler"] = b.compiler;
            d["build_type"] = b.build_type;
            return d;
        },
        "How the core was built: Eigen version and source ('system' or 'cmeel'), compiler, "
        "build type.");
}
