#include <exception>

#include "beamequip/build_info.hpp"
#include "beamequip/constants.hpp"
#include "bindings.hpp"

namespace {

// beamequip::InvalidArgument -> beamequip.InvalidArgumentError(parameter, requirement, value,
// shown=..., item=...), a ValueError with those attributes.
void translate(std::exception_ptr p) {
    try {
        if (p) std::rethrow_exception(p);
    } catch (const beamequip::InvalidArgument& e) {
        py::object value = e.number() ? py::object(py::float_(*e.number()))
                                      : py::object(py::str(e.value()));
        py::object item = e.item() >= 0 ? py::object(py::int_(e.item())) : py::object(py::none());
        py::object err = bindings::invalid_argument_error(e.parameter(), e.requirement(), value,
                                                          "shown"_a = e.value(), "item"_a = item);
        PyErr_SetObject(bindings::invalid_argument_error.ptr(), err.ptr());
    }
}

}  // namespace

PYBIND11_MODULE(_core, m) {
    m.doc() = "beamequip._core: the C++/Eigen core of beamequip (see beamequip for the API).";
    // The diagnostics classes live in pure Python (beamequip._warnings, beamequip._errors) so
    // that the NumPy twin raises the very same classes; the module keeps them alive.
    py::object warning = py::module_::import("beamequip._warnings").attr("AccuracyWarning");
    py::object error = py::module_::import("beamequip._errors").attr("InvalidArgumentError");
    m.attr("AccuracyWarning") = warning;
    m.attr("InvalidArgumentError") = error;
    bindings::accuracy_warning = warning;
    bindings::invalid_argument_error = error;
    py::register_exception_translator(&translate);

    // The constants of the core's rules (constants.hpp), one source for the facade.
    m.attr("PI") = beamequip::kPi;
    m.attr("NODE_TOLERANCE") = beamequip::kNodeTolerance;
    m.attr("DEFAULT_TUNING_THRESHOLD") = beamequip::kDefaultTuningThreshold;
    m.attr("ALPHA_MAX") = beamequip::kAlphaMax;
    m.attr("VALIDATED_MASS_RATIO") = beamequip::kValidatedMassRatio;
    m.attr("VALIDATED_DAMPING") = beamequip::kValidatedDamping;
    m.attr("STEPS_PER_PERIOD") = beamequip::kStepsPerPeriod;
    m.attr("MAX_EIGENVALUE_SPREAD") = beamequip::kMaxEigenvalueSpread;
    m.attr("TRUNCATION_FACTOR") = beamequip::kTruncationFactor;
    m.attr("ENVELOPE_TOLERANCE") = beamequip::kEnvelopeTolerance;
    m.attr("ENVELOPE_WARNING") = beamequip::kEnvelopeWarning;
    m.attr("SPECTRUM_GUARD") = beamequip::kSpectrumGuard;
    m.attr("GROUP_COUPLING") = beamequip::kGroupCoupling;
    m.attr("RESONANT") = beamequip::kResonant;
    m.attr("DOMINANT_SHARE") = beamequip::kDominantShare;
    m.attr("FIRST_ORDER_MARGIN") = beamequip::kFirstOrderMargin;
    m.attr("PARTICIPATION") = beamequip::kParticipation;
    m.attr("REFINE_REGIONS") = beamequip::kRefineRegions;
    m.attr("NEAR_DOUBLE") = beamequip::kNearDouble;
    m.attr("CANCELLATION") = beamequip::kCancellation;
    m.attr("UNCOUPLED") = beamequip::kUncoupled;
    m.attr("POLISH_SEPARATION") = beamequip::kPolishSeparation;
    m.attr("POLISH_ACCEPTANCE") = beamequip::kPolishAcceptance;
    m.attr("MODAL_CONDITION_FLOOR") = beamequip::kModalConditionFloor;
    m.attr("NEAR_CLAMPED_END") = beamequip::kNearClampedEnd;
    m.attr("NEAR_PINNED_END") = beamequip::kNearPinnedEnd;
    m.attr("MAX_STEPS") = beamequip::kMaxSteps;
    m.attr("MAX_COUNT") = beamequip::kMaxCount;

    bind_structure(m);
    bind_model(m);
    bind_load(m);
    bind_results(m);
    bind_spectrum(m);
    bind_sweep(m);
    bind_response(m);  // before bind_system: System.peak_estimate returns PeakEstimate
    bind_envelope(m);
    bind_system(m);
    bind_batch(m);
    bind_pickle(m);  // after the classes it extends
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
