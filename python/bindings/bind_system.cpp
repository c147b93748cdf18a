#include <optional>

#include "beamequip/advice.hpp"
#include "beamequip/analysis.hpp"
#include "beamequip/modal.hpp"
#include "beamequip/system.hpp"
#include "arguments.hpp"
#include "bindings.hpp"

using beamequip::AnalysisOptions;
using beamequip::ImpactLoad;
using beamequip::Point;
using beamequip::Structure;
using beamequip::System;
using bindings::advised;

namespace {

// The equipment argument: a list (or any iterable) of Equipment, with one-line errors (a single
// Equipment passed without a list is the common slip).
std::vector<beamequip::Equipment> as_items(py::handle equipment) {
    if (py::isinstance<beamequip::Equipment>(equipment)) {
        throw py::type_error(
            "equipment must be a list of Equipment, got a single Equipment (write [item])");
    }
    if (!py::isinstance<py::iterable>(equipment) || py::isinstance<py::str>(equipment)) {
        throw py::type_error("equipment must be a list of Equipment, got " +
                             std::string(py::str(py::type::of(equipment).attr("__name__"))));
    }
    std::vector<beamequip::Equipment> items;
    int r = 0;
    for (py::handle e : equipment) {
        if (!py::isinstance<beamequip::Equipment>(e)) {
            throw py::type_error(beamequip::item_name(r) + " must be an Equipment, got " +
                                 std::string(py::str(py::type::of(e).attr("__name__"))));
        }
        items.push_back(e.cast<beamequip::Equipment>());
        ++r;
    }
    return items;
}

System make_system(const std::shared_ptr<Structure>& structure, py::handle equipment,
                   py::handle n_modes, double beam_damping_ratio, const ImpactLoad* load) {
    std::vector<beamequip::Equipment> items = as_items(equipment);
    const int n = n_modes.is_none() ? beamequip::required_n_modes(*structure, items, load)
                                    : as_count(n_modes, "n_modes", 1);
    // the structure is immutable: the System shares the Python object's, no copy
    return System(std::shared_ptr<const Structure>(structure), std::move(items), n,
                  beam_damping_ratio);
}

// The system's structure for Python (immutable: shared, not copied).
std::shared_ptr<Structure> shared_structure(const System& s) {
    return std::const_pointer_cast<Structure>(s.shared_structure());
}

AnalysisOptions analysis_options(double dt, std::optional<double> t_end, double tau,
                                 std::string spectrum = "residual_psv",
                                 std::string modes = "perturbation",
                                 double tolerance = beamequip::kEnvelopeTolerance) {
    AnalysisOptions o;
    o.dt = dt;
    o.t_end = t_end;
    o.tuning_threshold = tau;
    o.spectrum = std::move(spectrum);
    o.modes = std::move(modes);
    o.tolerance = tolerance;
    return o;
}

}  // namespace

void bind_system(py::module_& m) {
    auto cls = py::class_<System>(m, "System", R"doc(
A primary structure + m equipment items in n of its modes: the M̄, C̄, K̄ of Eq. 1.6.

Parameters
----------
structure : Beam or ModalStructure
    The primary structure (the paper's: a simply supported Beam).
equipment : list of Equipment
    Items (may be empty); each x_r a point of the structure (a coordinate in [0, L] of a
    beam, a point name of a ModalStructure).
n_modes : int, optional
    Number n of modes retained, >= 1 and at most a ModalStructure's mode count (an integral
    float such as 20.0 is accepted). Default (None): a ModalStructure keeps every mode; a
    beam the truncation rule of the accuracy advice (W4, docs/errors.md), the smallest n
    with Ω_n >= 3·max(ω_r) and, when ``load`` is given, Ω_n >= 3·2π/t_rise of the load
    (``required_n_modes``). The omitted modes then respond quasi-statically; their share of
    a static deflection is at most ``truncation_tail(n)`` (1.8% for n = 2, 0.18% for n = 5,
    0.0036% for n = 20).
beam_damping_ratio : float, default 0
    Modal damping ratio of every mode (the paper's beam is undamped); must stay 0 when the
    structure has damping ratios of its own (a ModalStructure given ``damping_ratios``).
load : ImpactLoad, optional
    Only read when n_modes is None: the load whose rise time the modes must resolve.

Notes
-----
Unknowns Y = (u_1..u_m, U_1..U_n): u_r is the displacement of item r relative to the fixed
supports, U_i the modal coordinate of mode i of the structure (a "beam mode" in the paper's
terms). A System never changes after construction.
)doc")
        .def(py::init([](const std::shared_ptr<Structure>& structure, py::handle equipment,
                         py::handle n_modes, double beam_damping_ratio, const ImpactLoad* load) {
                 return make_system(structure, equipment, n_modes, beam_damping_ratio, load);
             }),
             "structure"_a, "equipment"_a, "n_modes"_a = py::none(), "beam_damping_ratio"_a = 0.0,
             py::kw_only(), "load"_a = py::none())
        .def_property_readonly("structure", &shared_structure,
                               "The primary structure (a Beam or a ModalStructure).")
        .def_property_readonly(
            "beam", &shared_structure,
            "The primary structure (the paper's name for it; the same object as ``structure``).")
        .def_property_readonly("equipment", &System::equipment, "The items (a copy).")
        .def_property_readonly("n_modes", &System::n_modes)
        .def_property_readonly("n_equipment", &System::n_equipment)
        .def_property_readonly("n_dof", &System::n_dof)
        .def_property_readonly("beam_damping_ratio", &System::beam_damping_ratio,
                               "The uniform modal damping ratio given (0 when the structure's own "
                               "damping_ratios apply).")
        .def_property_readonly("damping_ratios", &System::damping_ratios,
                               "ζ_1..ζ_n, the damping ratio of each retained mode (n,).")
        .def_property_readonly("M", &System::M, "Mass matrix M̄ (Eq. 1.6), (N, N).")
        .def_property_readonly("C", &System::C, "Damping matrix C̄ (Eq. 1.6), (N, N).")
        .def_property_readonly("K", &System::K, "Stiffness matrix K̄ (Eq. 1.6), (N, N).")
        .def("load_vector", &System::load_vector, "x_p"_a,
             "P/p(t) = (0, ..., 0, φ_1(x_p), ..., φ_n(x_p)) of Eq. 1.6; x_p a point of the "
             "structure.")
        .def(
            "modes",
            [](const System& s, const std::string& method, double tuning_threshold) {
                return advised([&] { return beamequip::modes(s, method, tuning_threshold); });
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
                beamequip::NewmarkOptions o;
                o.dt = dt;
                o.t_end = t_end;
                o.beta = beta;
                o.gamma = gamma;
                return advised([&] { return beamequip::newmark_response(s, load, o); });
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
)doc");

    // The two hot methods take their arguments through bindings::Parameters (arguments.hpp):
    // a call with a keyword costs pybind11 about 1k instructions for each declared parameter.
    // Their docstrings start with the signature Parameters writes, in place of pybind11's.
    {
        py::options options;
        options.disable_function_signatures();
        static const auto* const peak_response_args = new bindings::Parameters(
            "System.peak_response",
            {{"load", "ImpactLoad", {}},
             {"method", "str", py::str("newmark")},
             {"dt", "float", py::float_(1e-4)},
             {"t_end", "float | None", py::none()},
             {"tuning_threshold", "float", py::float_(beamequip::kDefaultTuningThreshold)},
             {"modes", "str", py::str("perturbation")},
             {"tolerance", "float", py::float_(beamequip::kEnvelopeTolerance)}},
            5, "numpy.ndarray[numpy.float64]");
        static const std::string peak_response_doc = peak_response_args->signature() + R"doc(

Peak |u_r| of every item [length], in the order the items were given.

Parameters
----------
load : ImpactLoad
method : {'newmark', 'exact', 'spectrum', 'envelope'}
    'newmark': average-acceleration Newmark, stepping without storing the history.
    'exact': exact state-space propagation (complex modes; exact for piecewise-linear loads),
    sampled on the same grid t_k = k dt.
    'spectrum': the estimate of §4 from the response spectrum of the load, no time
    integration (see ``peak_estimate``; ``dt`` and ``t_end`` are not used).
    'envelope': the maximum of the phased modal sum over [0, t_end] (see ``peak_estimate``;
    ``dt`` is not used): within 2 % of 'exact' (docs/derivation.md (Part IV)).
dt : float
    Step [s] (for 'exact': the sampling interval of the peak search).
t_end : float, optional
    End of the window [s]; default ``default_t_end(load)`` ('envelope': the same rule on its
    pole model's frequencies).
tuning_threshold : float, default 3
    τ of the tuned-pair rule |α| <= τ γ^{1/2} (§3.1), for 'spectrum' and 'envelope'.
modes : {'perturbation', 'exact'}, keyword-only
    The pole model of 'envelope' (see ``peak_estimate``).
tolerance : float, keyword-only, default 0.01
    The share of the estimate the poles left out of 'envelope' may carry.

Returns
-------
ndarray (m,)
)doc";
        cls.def(
            "peak_response",
            [](const System& s, const py::args& args, const py::kwargs& kwargs) {
                const bindings::Parameters& P = *peak_response_args;
                const auto a = P.bind<7>(args, kwargs);
                const ImpactLoad& load = P.get<const ImpactLoad&>(a, 0);
                const std::string method = P.get<std::string>(a, 1);
                const AnalysisOptions o = analysis_options(
                    P.get<double>(a, 2), P.get<std::optional<double>>(a, 3), P.get<double>(a, 4),
                    "residual_psv", P.get<std::string>(a, 5), P.get<double>(a, 6));
                return advised([&] { return beamequip::peak_response(s, load, method, o); }).peaks;
            },
            peak_response_doc.c_str());
        static const auto* const peak_estimate_args = new bindings::Parameters(
            "System.peak_estimate",
            {{"load", "ImpactLoad", {}},
             {"tuning_threshold", "float", py::float_(beamequip::kDefaultTuningThreshold)},
             {"spectrum", "str", py::str("residual_psv")},
             {"method", "str", py::str("spectrum")},
             {"modes", "str", py::str("perturbation")},
             {"t_end", "float | None", py::none()},
             {"tolerance", "float", py::float_(beamequip::kEnvelopeTolerance)}},
            4, "list[PeakEstimate] | list[EnvelopeEstimate]");
        static const std::string peak_estimate_doc = peak_estimate_args->signature() + R"doc(

Peak displacement of every item, estimated without a time history.

method='spectrum' (default), the paper's estimate (§4) from the response spectrum of the
load. Detuned items: Eq. 4.1.1, re-derived from Eq. 2.2.4 (SRSS; the beam modes'
contributions to the item's own modal coordinate add before squaring). An item of a tuned
pair (§3.1): Eqs. 4.1.5/4.1.7 (corrected), |φ_l(x_p)φ_l(x_k)| e^{−Γ} S/(Ω(θ² + ξ²)^{1/2}),
Γ = arctan(θ/ξ)/(θ/ξ), θ of Eq. 3.2.12, combined in quadrature with the SRSS of the
non-dominant terms. Derivation: docs/derivation.md (Part III) §5. An AccuracyWarning marks
every item where it is more than 15 % from the envelope estimate.

method='envelope', the phased modal sum (docs/derivation.md (Part IV)): every item's
displacement as Σ_j w_j Re[R_rj q_j(t)] over the poles s_j of the system (first-order
perturbation poles, those that carry the peak refined to the exact roots by Newton's method
on the reduced characteristic equation; or the exact model), q_j the closed-form response of
pole j to the load (in-pulse recurrence, free phasor after it); the poles that can carry all
but ``tolerance`` of the peak summed with their phases, their maximum over the window found on
the envelope scale. Within 2 % of the exact peak, with an upper bound of it.

Parameters
----------
load : ImpactLoad
tuning_threshold : float, default 3
    τ: item r and beam mode i are a tuned pair when |α_ri| <= τ γ_ri^{1/2} (§3.1).
spectrum : {'residual_psv', 'residual_sv', 'psv', 'sv'}
    S of the tuned estimate at (Ω, ξ/2). 'residual_psv' (default): the pseudo-velocity
    ΩS_D of the free vibration after the load, which the derivation gives; 'residual_sv':
    its relative velocity; 'psv', 'sv': whole-history values (for comparison).
method : {'spectrum', 'envelope'}
    The estimate (see above).
modes : {'perturbation', 'exact'}, keyword-only
    'envelope': the pole model. 'perturbation' (default): first-order poles and residues (any
    cluster; one too strongly coupled for first order on its own block of the exact operator),
    the summed ones refined to exact; the exact model replaces it where the perturbation
    analysis refuses the system (an item tuned above n_modes), a pole cannot be refined, a
    summed pair is nearly double and cancels (a damped tuned pair near its exceptional point),
    or a summed beam pole is all but uncoupled (an item a few 1e-6 L from a support)
    (``fallback`` says why). 'exact': the complex eigen-solution of the state matrix.
t_end : float, keyword-only, optional
    'envelope': end of the window [s]; default: the rule of ``default_t_end`` on the model's
    frequencies.
tolerance : float, keyword-only, default 0.01
    'envelope': the share of the estimate the poles left out may carry, in (0, 1).

Returns
-------
list of PeakEstimate ('spectrum') or list of EnvelopeEstimate ('envelope')
    One per item, in item order. 'spectrum' on systems with a cluster beyond one item tuned
    to one beam mode (two items on one mode, items tuned to each other), for which the paper
    gives no formula: 'modal_srss', the SRSS over the poles of the general first-order model.
)doc";
        cls.def(
            "peak_estimate",
            [](const System& s, const py::args& args, const py::kwargs& kwargs) {
                const bindings::Parameters& P = *peak_estimate_args;
                const auto a = P.bind<7>(args, kwargs);
                const ImpactLoad& load = P.get<const ImpactLoad&>(a, 0);
                const std::string method = P.get<std::string>(a, 3);
                const AnalysisOptions o = analysis_options(
                    1e-4, P.get<std::optional<double>>(a, 5), P.get<double>(a, 1),
                    P.get<std::string>(a, 2), P.get<std::string>(a, 4), P.get<double>(a, 6));
                return advised([&] { return beamequip::peak_estimate(s, load, method, o); });
            },
            peak_estimate_doc.c_str());
    }
    cls.def(
            "response",
            [](const System& s, const ImpactLoad& load, const FloatArray& t_array,
               const std::string& method, double tuning_threshold) {
                const Eigen::VectorXd t = as_vector(t_array, "t");
                return advised(
                    [&] { return beamequip::response(s, load, t, method, tuning_threshold); });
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
            const py::object st = py::cast(shared_structure(s));
            return "System(structure=" + py::repr(st).cast<std::string>() +
                   ", n_equipment=" + std::to_string(s.n_equipment()) +
                   ", n_modes=" + std::to_string(s.n_modes()) + ")";
        });

    m.def(
        "required_n_modes",
        [](const Structure& structure, py::handle equipment, const ImpactLoad* load) {
            return beamequip::required_n_modes(structure, as_items(equipment), load);
        },
        "structure"_a, "equipment"_a, "load"_a = py::none(), R"doc(
The automatic n_modes of ``System(n_modes=None)``. A beam: the smallest n >= 1 with
Ω_n >= 3·max_r ω_r and, with a load, Ω_n >= 3·2π/t_rise (t_rise = max|p|/max|dp/dt| over the
load's sloped pieces, or its length) -- the truncation rule W4 of docs/errors.md. A
ModalStructure: every mode it has.
)doc");
    m.def("truncation_tail", &beamequip::truncation_tail, "n"_a, R"doc(
The largest share of a static beam deflection carried by the modes above n,
Σ_{i>n} i⁻⁴ / Σ_{i≥1} i⁻⁴ (1.8% for n = 2, 0.18% for n = 5, 0.0036% for n = 20): what
retaining n modes leaves out once the omitted modes respond quasi-statically.
)doc");
    m.attr("MODE_METHODS") = py::tuple(py::cast(beamequip::mode_methods()));
    m.attr("PEAK_METHODS") = py::tuple(py::cast(beamequip::peak_methods()));
    m.attr("ESTIMATE_METHODS") = py::tuple(py::cast(beamequip::estimate_methods()));
    m.attr("RESPONSE_METHODS") = py::tuple(py::cast(beamequip::response_methods()));
}
