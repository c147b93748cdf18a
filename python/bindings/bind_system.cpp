#include <optional>

#include "beamequip/advice.hpp"
#include "beamequip/green.hpp"
#include "beamequip/modal.hpp"
#include "beamequip/newmark.hpp"
#include "beamequip/peak.hpp"
#include "beamequip/perturbation.hpp"
#include "beamequip/propagator.hpp"
#include "beamequip/system.hpp"
#include "beamequip/validate.hpp"
#include "bindings.hpp"

using beamequip::ImpactLoad;
using beamequip::NewmarkOptions;
using beamequip::System;

namespace {

std::string choices(std::initializer_list<const char*> names) {
    std::string s;
    for (const char* n : names) s += (s.empty() ? "'" : ", '") + std::string(n) + "'";
    return s;
}

[[noreturn]] void bad_method(const std::string& method, std::initializer_list<const char*> valid) {
    throw std::invalid_argument("method must be one of " + choices(valid) + ", got '" + method +
                                "'");
}

NewmarkOptions options(const System& s, const ImpactLoad& load, double dt,
                       std::optional<double> t_end, double beta, double gamma) {
    NewmarkOptions o;
    o.dt = dt;
    o.beta = beta;
    o.gamma = gamma;
    o.t_end = t_end ? *t_end : beamequip::default_t_end(s, load);
    return o;
}

// Run f without the GIL; the advisories it collects are issued as AccuracyWarning afterwards
// (warnings need the GIL).
template <class F>
auto run_and_advise(F&& f) {
    std::vector<std::string> advice;
    auto result = [&] {
        py::gil_scoped_release release;
        return f(advice);
    }();
    warn_accuracy(advice);
    return result;
}

void append(std::vector<std::string>& to, std::vector<std::string> from) {
    to.insert(to.end(), std::make_move_iterator(from.begin()), std::make_move_iterator(from.end()));
}

}  // namespace

void bind_system(py::module_& m) {
    py::class_<System>(m, "System", R"doc(
Beam + m equipment items in n beam modes: the M̄, C̄, K̄ of Eq. 1.6.

Parameters
----------
beam : Beam
equipment : list of Equipment
    Items (may be empty); each x_r in [0, L].
n_modes : int
    Number n of beam modes retained, >= 1.
beam_damping_ratio : float, default 0
    Modal damping ratio of every beam mode (the paper's beam is undamped).

Notes
-----
Unknowns Y = (u_1..u_m, U_1..U_n): u_r is the displacement of item r relative to the fixed
supports, U_i the modal coordinate of beam mode i. A System never changes after construction.
)doc")
        .def(py::init<beamequip::Beam, std::vector<beamequip::Equipment>, int, double>(), "beam"_a,
             "equipment"_a, "n_modes"_a, "beam_damping_ratio"_a = 0.0)
        .def_property_readonly("beam", &System::beam)
        .def_property_readonly("equipment", &System::equipment, "The items (a copy).")
        .def_property_readonly("n_modes", &System::n_modes)
        .def_property_readonly("n_equipment", &System::n_equipment)
        .def_property_readonly("n_dof", &System::n_dof)
        .def_property_readonly("beam_damping_ratio", &System::beam_damping_ratio)
        .def_property_readonly("M", &System::M, "Mass matrix M̄ (Eq. 1.6), (N, N).")
        .def_property_readonly("C", &System::C, "Damping matrix C̄ (Eq. 1.6), (N, N).")
        .def_property_readonly("K", &System::K, "Stiffness matrix K̄ (Eq. 1.6), (N, N).")
        .def("load_vector", &System::load_vector, "x_p"_a,
             "P/p(t) = (0, ..., 0, φ_1(x_p), ..., φ_n(x_p)) of Eq. 1.6; x_p in [0, L].")
        .def(
            "modes",
            [](const System& s, const std::string& method, double tuning_threshold) {
                return run_and_advise([&](std::vector<std::string>& advice) {
                    if (method == "exact") return beamequip::exact_modes(s);
                    if (method == "perturbation") {
                        auto r = beamequip::perturbation_modes(s, tuning_threshold);
                        advice = beamequip::perturbation_advice(s, tuning_threshold);
                        return r;
                    }
                    bad_method(method, {"exact", "perturbation"});
                });
            },
            "method"_a = "exact", "tuning_threshold"_a = beamequip::kDefaultTuningThreshold,
            R"doc(
Modal properties of the combined system.

Parameters
----------
method : {'exact', 'perturbation'}
    'exact': the generalized symmetric-definite eigenproblem K̄ψ = λM̄ψ (Eq. 1.7), solved as
    the standard problem for M̄^{-1/2} K̄ M̄^{-1/2}.
    'perturbation': first-order matrix perturbation from the subsystems' modes, no eigen-solve
    of the whole system. Detuned states: Eqs. 2.1.1–2.1.5 (zeroth-order frequencies, first-order
    eigenvectors through the couplings −ω_r² g_ri, g_ri = m_r^{1/2} φ_i(x_r) signed). Tuned and
    nearly tuned item–mode pairs (|α| <= τ γ^{1/2}, |α| <= 6 − 4√2): the degenerate (subspace)
    method of Eqs. 3.1.1–3.1.9, with ζ of Eq. 3.1.9 in ``tuned_pairs``. Larger clusters (two
    items on one mode, items tuned to each other) are solved as one small block, split at
    second order where first order leaves them degenerate (``clusters``).
tuning_threshold : float, default 3
    τ > 0 of the tuning rule |α_ri| <= τ γ_ri^{1/2} (§3.1); used by 'perturbation' only.

Returns
-------
ModalResult
    Frequencies ascending [rad/s]; shapes (N, N) in Y = (u, U), mass-normalized (exactly for
    'exact', to first order, Φᵀ M̄ Φ = I + O(γ), for 'perturbation'); in each column the entry
    of largest |M̄^{1/2} φ| is positive.

Raises
------
ValueError
    An unknown method; for 'perturbation': tuning_threshold not positive and finite, an item
    tuned to a beam mode above n_modes ("n_modes must be >= l ..."), or a coupling so large
    that a block eigenvalue is not positive ("gamma must be small ...").
)doc")
        .def("default_t_end", &beamequip::default_t_end, "load"_a,
             py::call_guard<py::gil_scoped_release>(),
             "Window [s] containing the beat maximum: duration + max(10 T_1, 2π/Δω_min), capped "
             "at duration + 1000 T_1.")
        .def(
            "newmark",
            [](const System& s, const ImpactLoad& load, double dt, double t_end, double beta,
               double gamma) {
                return run_and_advise([&](std::vector<std::string>& advice) {
                    auto h = beamequip::newmark(s, load, options(s, load, dt, t_end, beta, gamma));
                    advice = beamequip::time_step_advice(s, dt);
                    append(advice, beamequip::truncation_advice(s, load));
                    return h;
                });
            },
            "load"_a, "dt"_a, "t_end"_a, "beta"_a = 0.25, "gamma"_a = 0.5, R"doc(
Time history of Eq. 1.6 by implicit Newmark with a constant step, from rest.

Parameters
----------
load : ImpactLoad
dt : float
    Step [s], > 0.
t_end : float
    End time [s], >= dt; n_steps = floor(t_end/dt + 1e-9).
beta, gamma : float
    Newmark parameters (0.25, 0.5: average acceleration, unconditionally stable, no
    numerical damping).

Notes
-----
Each step carries the exact impulse and first moment of p(t) over the step, and the
acceleration jumps with the load between steps, so jumps of the load lose no impulse.

Returns
-------
TimeHistory
)doc")
        .def(
            "peak_response",
            [](const System& s, const ImpactLoad& load, const std::string& method, double dt,
               std::optional<double> t_end, double tuning_threshold) {
                return run_and_advise([&](std::vector<std::string>& advice) {
                    if (method == "newmark" || method == "exact") {
                        const auto o = options(s, load, dt, t_end, 0.25, 0.5);
                        auto r = method == "newmark" ? beamequip::newmark_peak(s, load, o)
                                                     : beamequip::exact_peak(s, load, o.dt, o.t_end);
                        advice = beamequip::time_step_advice(s, dt);
                        append(advice, beamequip::truncation_advice(s, load));
                        return r;
                    }
                    if (method == "spectrum") {
                        auto r = beamequip::spectrum_peak(s, load, tuning_threshold);
                        advice = beamequip::perturbation_advice(s, tuning_threshold);
                        append(advice, beamequip::truncation_advice(s, load));
                        return r;
                    }
                    bad_method(method, {"newmark", "exact", "spectrum"});
                });
            },
            "load"_a, "method"_a = "newmark", "dt"_a = 1e-4, "t_end"_a = py::none(),
            "tuning_threshold"_a = beamequip::kDefaultTuningThreshold, R"doc(
Peak |u_r| of every item [length], in the order the items were given.

Parameters
----------
load : ImpactLoad
method : {'newmark', 'exact', 'spectrum'}
    'newmark': average-acceleration Newmark, stepping without storing the history.
    'exact': exact state-space propagation (complex modes; exact for piecewise-linear loads),
    sampled on the same grid t_k = k dt.
    'spectrum': the estimate of §4 from the response spectrum of the load, no time
    integration (see ``peak_estimate``; ``dt`` and ``t_end`` are not used).
dt : float
    Step [s] (for 'exact': the sampling interval of the peak search).
t_end : float, optional
    End of the window [s]; default ``default_t_end(load)``.
tuning_threshold : float, default 3
    τ of the tuned-pair rule |α| <= τ γ^{1/2} (§3.1), for 'spectrum'.

Returns
-------
ndarray (m,)
)doc")
        .def(
            "peak_estimate",
            [](const System& s, const ImpactLoad& load, double tuning_threshold,
               const std::string& spectrum) {
                return run_and_advise([&](std::vector<std::string>& advice) {
                    auto r = beamequip::peak_estimate(s, load, tuning_threshold, spectrum);
                    advice = beamequip::perturbation_advice(s, tuning_threshold);
                    append(advice, beamequip::truncation_advice(s, load));
                    return r;
                });
            },
            "load"_a, "tuning_threshold"_a = beamequip::kDefaultTuningThreshold,
            "spectrum"_a = "residual_psv", R"doc(
Peak displacement of every item estimated from the response spectrum of the load (§4).

Detuned items: Eq. 4.1.1, re-derived from Eq. 2.2.4 (SRSS; the beam modes' contributions to
the item's own modal coordinate add before squaring). An item of a tuned pair (§3.1):
Eqs. 4.1.5/4.1.7 (corrected), |φ_l(x_p)φ_l(x_k)| e^{−Γ} S/(Ω(θ² + ξ²)^{1/2}),
Γ = arctan(θ/ξ)/(θ/ξ), θ of Eq. 3.2.12, combined in quadrature with the SRSS of the
non-dominant terms. Derivation: docs/derivation.md (Part III) §5.

Parameters
----------
load : ImpactLoad
tuning_threshold : float, default 3
    τ: item r and beam mode i are a tuned pair when |α_ri| <= τ γ_ri^{1/2} (§3.1).
spectrum : {'residual_psv', 'residual_sv', 'psv', 'sv'}
    S of the tuned estimate at (Ω, ξ/2). 'residual_psv' (default): the pseudo-velocity
    ΩS_D of the free vibration after the load, which the derivation gives; 'residual_sv':
    its relative velocity; 'psv', 'sv': whole-history values (for comparison).

Returns
-------
list of PeakEstimate
    One per item, in item order. Systems with a cluster beyond one item tuned to one beam
    mode (two items on one mode, items tuned to each other), for which the paper gives no
    formula, get 'modal_srss': the SRSS over the poles of the general first-order model.
)doc")
        .def(
            "response",
            [](const System& s, const ImpactLoad& load, const FloatArray& t_array,
               const std::string& method, double tuning_threshold) {
                const Eigen::VectorXd t = as_vector(t_array, "t");
                return run_and_advise([&](std::vector<std::string>& advice) {
                    advice = beamequip::truncation_advice(s, load);
                    if (method == "exact") return beamequip::exact_response_at(s, load, t);
                    if (method == "closed_form") {
                        append(advice, beamequip::perturbation_advice(s, tuning_threshold));
                        return beamequip::closed_form_response(s, load, t, tuning_threshold);
                    }
                    bad_method(method, {"exact", "closed_form"});
                });
            },
            "load"_a, "t"_a, "method"_a = "exact",
            "tuning_threshold"_a = beamequip::kDefaultTuningThreshold,
            R"doc(
Time history at the given times.

Parameters
----------
load : ImpactLoad
t : array_like (nt,)
    Times [s], each >= 0 (non-decreasing for 'exact').
method : {'exact', 'closed_form'}
    'exact': state-space propagation with complex modes, exact for piecewise-linear loads
    (the interval between two times is split at the load's knots).
    'closed_form': the first-order modal model of §2.2/§3.2 (Eq. 2.2.4 for detuned items, the
    tuned pair's Green's functions of Eqs. 3.2.6–3.2.9 by residues), convolved exactly with
    the load; all N unknowns (acceleration from q' = s q + p, with p(t+)).
tuning_threshold : float, default 3
    τ of the tuned-pair rule |α| <= τ γ^{1/2} (§3.1), for 'closed_form'.

Returns
-------
TimeHistory
    For 'closed_form': the paper's Green's functions where every cluster of the perturbation
    analysis is one item tuned to one beam mode, else the general first-order model (every
    perturbation mode, clusters as damped Rayleigh–Ritz groups).
)doc")
        .def("__repr__", [](const System& s) {
            return "System(beam=" + py::repr(py::cast(s.beam())).cast<std::string>() +
                   ", n_equipment=" + std::to_string(s.n_equipment()) +
                   ", n_modes=" + std::to_string(s.n_modes()) + ")";
        });
}
