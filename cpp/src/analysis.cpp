#include "beamequip/analysis.hpp"

#include <algorithm>
#include <utility>

#include "beamequip/green.hpp"
#include "beamequip/perturbation.hpp"
#include "beamequip/propagator.hpp"
#include "beamequip/validate.hpp"

namespace beamequip {

namespace {

void append(std::vector<Advice>& to, std::vector<Advice> from) {
    to.insert(to.end(), std::make_move_iterator(from.begin()), std::make_move_iterator(from.end()));
}

// "method must be one of 'a', 'b', got 'c'"
[[noreturn]] void bad_method(const std::string& method, const std::vector<std::string>& valid) {
    std::string listed;
    for (const auto& v : valid) listed += (listed.empty() ? "'" : ", '") + v + "'";
    fail("method", "one of " + listed, "'" + method + "'");
}

// ---- the estimate methods: the one table (add a method here)
struct EstimateMethod {
    const char* name;
    PeakEstimates (*estimate)(const System&, const ImpactLoad&, const AnalysisOptions&);
    std::vector<Advice> (*advice)(const System&, const ImpactLoad&, const AnalysisOptions&,
                                  const PeakEstimates&);
};

std::vector<EnvelopeEstimate> envelope_of(const System& s, const ImpactLoad& load,
                                          const AnalysisOptions& o) {
    EnvelopeOptions eo;
    eo.modes = o.modes;
    // an explicit window must be one: the core's 0 (its default window) is not a value to take
    // from the caller, who would get the default where newmark and exact refuse it
    if (o.t_end) require_positive("t_end", *o.t_end);
    eo.t_end = o.t_end ? *o.t_end : 0.0;
    eo.tuning_threshold = o.tuning_threshold;
    eo.tolerance = o.tolerance;
    eo.bound = o.envelope_bound;
    return envelope_estimate(s, load, eo);
}

PeakEstimates spectrum_estimates(const System& s, const ImpactLoad& load,
                                 const AnalysisOptions& o) {
    return peak_estimate(s, load, o.tuning_threshold, o.spectrum);
}

// W1, W2, W8, W4 and the guard W6: the cheap accurate estimate checks the paper's formula
std::vector<Advice> spectrum_advice(const System& s, const ImpactLoad& load,
                                    const AnalysisOptions& o, const PeakEstimates& est) {
    std::vector<Advice> a = perturbation_advice(s, o.tuning_threshold);
    append(a, damping_advice(s, o.tuning_threshold));
    append(a, truncation_advice(s, load));
    AnalysisOptions guard = o;
    guard.envelope_bound = false;  // the guard compares estimates only
    append(a, spectrum_guard_advice(std::get<std::vector<PeakEstimate>>(est),
                                    envelope_of(s, load, guard)));
    return a;
}

PeakEstimates envelope_estimates(const System& s, const ImpactLoad& load,
                                 const AnalysisOptions& o) {
    return envelope_of(s, load, o);
}

// W5 and W4 (the perturbation's own W1/W2 do not apply: the poles that matter are exact)
std::vector<Advice> envelope_advice_of(const System& s, const ImpactLoad& load,
                                       const AnalysisOptions&, const PeakEstimates& est) {
    std::vector<Advice> a = envelope_advice(std::get<std::vector<EnvelopeEstimate>>(est));
    append(a, truncation_advice(s, load));
    return a;
}

const EstimateMethod kEstimateMethods[] = {
    {"spectrum", &spectrum_estimates, &spectrum_advice},
    {"envelope", &envelope_estimates, &envelope_advice_of},
};

const EstimateMethod* find_estimate(const std::string& method) {
    for (const auto& e : kEstimateMethods) {
        if (method == e.name) return &e;
    }
    return nullptr;
}

// The advice of a time grid of step dt (Newmark, the sampled exact peak).
std::vector<Advice> grid_advice(const System& s, const ImpactLoad& load, double dt) {
    std::vector<Advice> a = time_step_advice(s, dt);
    append(a, truncation_advice(s, load));
    return a;
}

}  // namespace

const std::vector<std::string>& mode_methods() {
    static const std::vector<std::string> names{"exact", "perturbation"};
    return names;
}

Advised<ModalResult> modes(const System& system, const std::string& method, double tau) {
    if (method == "exact") return {exact_modes(system), {}};
    if (method == "perturbation") {
        ModalResult r = perturbation_modes(system, tau);
        return {std::move(r), perturbation_advice(system, tau)};
    }
    bad_method(method, mode_methods());
}

const std::vector<std::string>& estimate_methods() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> v;
        for (const auto& e : kEstimateMethods) v.emplace_back(e.name);
        return v;
    }();
    return names;
}

Advised<PeakEstimates> peak_estimate(const System& system, const ImpactLoad& load,
                                     const std::string& method, const AnalysisOptions& o) {
    const EstimateMethod* e = find_estimate(method);
    if (!e) bad_method(method, estimate_methods());
    PeakEstimates r = e->estimate(system, load, o);
    std::vector<Advice> advice = e->advice(system, load, o, r);
    return {std::move(r), std::move(advice)};
}

const std::vector<std::string>& peak_methods() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> v{"newmark", "exact"};
        for (const auto& e : kEstimateMethods) v.emplace_back(e.name);
        return v;
    }();
    return names;
}

void check_peak_methods(const std::vector<std::string>& methods) {
    if (methods.empty()) fail("methods", "a non-empty list", "an empty list");
    const auto& valid = peak_methods();
    for (const auto& s : methods) {
        if (std::find(valid.begin(), valid.end(), s) != valid.end()) continue;
        std::string listed;
        for (const auto& v : valid) listed += (listed.empty() ? "'" : ", '") + v + "'";
        fail("methods", "a list of " + listed, "'" + s + "'");
    }
}

Advised<PeakResponse> peak_response(const System& system, const ImpactLoad& load,
                                    const std::string& method, const AnalysisOptions& o) {
    const int m = system.n_equipment();
    PeakResponse r;
    if (method == "newmark" || method == "exact") {
        NewmarkOptions no;
        no.dt = o.dt;
        no.t_end = o.t_end ? *o.t_end : default_t_end(system, load);
        r.peaks = method == "newmark" ? newmark_peak(system, load, no)
                                      : exact_peak(system, load, no.dt, no.t_end);
        r.formula.assign(static_cast<std::size_t>(m), "");
        return {std::move(r), grid_advice(system, load, o.dt)};
    }
    const EstimateMethod* e = find_estimate(method);
    if (!e) bad_method(method, peak_methods());
    AnalysisOptions peaks_only = o;
    peaks_only.envelope_bound = false;  // the estimates alone: no bound to compute
    const PeakEstimates est = e->estimate(system, load, peaks_only);
    std::visit(
        [&](const auto& records) {
            r.peaks.resize(static_cast<Eigen::Index>(records.size()));
            r.formula.clear();
            for (std::size_t k = 0; k < records.size(); ++k) {
                r.peaks[static_cast<Eigen::Index>(k)] = records[k].estimate;
                r.formula.push_back(records[k].formula);
            }
        },
        est);
    return {std::move(r), e->advice(system, load, o, est)};
}

const std::vector<std::string>& response_methods() {
    static const std::vector<std::string> names{"exact", "closed_form"};
    return names;
}

Advised<TimeHistory> response(const System& system, const ImpactLoad& load,
                              const Eigen::VectorXd& t, const std::string& method, double tau) {
    if (method == "exact") {
        TimeHistory h = exact_response_at(system, load, t);
        return {std::move(h), truncation_advice(system, load)};
    }
    if (method == "closed_form") {
        TimeHistory h = closed_form_response(system, load, t, tau);
        std::vector<Advice> a = perturbation_advice(system, tau);
        append(a, damping_advice(system, tau));
        append(a, truncation_advice(system, load));
        return {std::move(h), std::move(a)};
    }
    bad_method(method, response_methods());
}

Advised<TimeHistory> newmark_response(const System& system, const ImpactLoad& load,
                                      const NewmarkOptions& options) {
    TimeHistory h = newmark(system, load, options);
    return {std::move(h), grid_advice(system, load, options.dt)};
}

}  // namespace beamequip
