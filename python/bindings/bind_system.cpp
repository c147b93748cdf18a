#include <optional>

#include "beamequip/modal.hpp"
#include "beamequip/newmark.hpp"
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
            [](const System& s, const std::string& method) {
                if (method == "exact") return beamequip::exact_modes(s);
                bad_method(method, {"exact"});
            },
            "method"_a = "exact", py::call_guard<py::gil_scoped_release>(), R"doc(
Modal properties of the combined system.

Parameters
----------
method : {'exact'}
    'exact': the generalized symmetric-definite eigenproblem K̄ψ = λM̄ψ (Eq. 1.7).

Returns
-------
ModalResult
)doc")
        .def("default_t_end", &beamequip::default_t_end, "load"_a,
             py::call_guard<py::gil_scoped_release>(),
             "Window [s] containing the beat maximum: duration + max(10 T_1, 2π/Δω_min), capped "
             "at duration + 1000 T_1.")
        .def(
            "newmark",
            [](const System& s, const ImpactLoad& load, double dt, double t_end, double beta,
               double gamma) {
                return beamequip::newmark(s, load, options(s, load, dt, t_end, beta, gamma));
            },
            "load"_a, "dt"_a, "t_end"_a, "beta"_a = 0.25, "gamma"_a = 0.5,
            py::call_guard<py::gil_scoped_release>(), R"doc(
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
               std::optional<double> t_end) {
                if (method == "newmark") {
                    return beamequip::newmark_peak(s, load, options(s, load, dt, t_end, 0.25, 0.5));
                }
                if (method == "exact") {
                    const auto o = options(s, load, dt, t_end, 0.25, 0.5);
                    return beamequip::exact_peak(s, load, o.dt, o.t_end);
                }
                bad_method(method, {"newmark", "exact"});
            },
            "load"_a, "method"_a = "newmark", "dt"_a = 1e-4, "t_end"_a = py::none(),
            py::call_guard<py::gil_scoped_release>(), R"doc(
Peak |u_r| of every item [length], in the order the items were given.

Parameters
----------
load : ImpactLoad
method : {'newmark', 'exact'}
    'newmark': average-acceleration Newmark, stepping without storing the history.
    'exact': exact state-space propagation (complex modes; exact for piecewise-linear loads),
    sampled on the same grid.
dt : float
    Step [s] (for 'exact': the sampling interval of the peak search).
t_end : float, optional
    End of the window [s]; default ``default_t_end(load)``.

Returns
-------
ndarray (m,)
)doc")
        .def(
            "response",
            [](const System& s, const ImpactLoad& load, const Eigen::VectorXd& t,
               const std::string& method) {
                if (method == "exact") return beamequip::exact_response_at(s, load, t);
                bad_method(method, {"exact"});
            },
            "load"_a, "t"_a, "method"_a = "exact", py::call_guard<py::gil_scoped_release>(),
            R"doc(
Time history at the given times.

Parameters
----------
load : ImpactLoad
t : array_like (nt,)
    Non-decreasing times [s], t[0] >= 0.
method : {'exact'}
    'exact': state-space propagation with complex modes, exact for piecewise-linear loads
    (the interval between two times is split at the load's knots).

Returns
-------
TimeHistory
)doc")
        .def("__repr__", [](const System& s) {
            return "System(beam=" + py::repr(py::cast(s.beam())).cast<std::string>() +
                   ", n_equipment=" + std::to_string(s.n_equipment()) +
                   ", n_modes=" + std::to_string(s.n_modes()) + ")";
        });
}
