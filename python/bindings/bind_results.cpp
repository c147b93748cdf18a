#include "beamequip/history.hpp"
#include "beamequip/modal.hpp"
#include "bindings.hpp"

using beamequip::Cluster;
using beamequip::ModalResult;
using beamequip::TimeHistory;
using beamequip::TunedPair;

void bind_results(py::module_& m) {
    py::class_<TunedPair>(m, "TunedPair",
                          "An (equipment item, beam mode) pair treated as tuned (§3.1).")
        .def_readonly("item", &TunedPair::item, "Equipment index r (0-based).")
        .def_readonly("mode", &TunedPair::mode, "Beam mode number l (1-based).")
        .def_readonly("Omega", &TunedPair::Omega, "Average frequency Ω = (ω_k + Ω_l)/2 [rad/s].")
        .def_readonly("alpha", &TunedPair::alpha, "Detuning α = (ω_k − Ω_l)/Ω.")
        .def_readonly("gamma", &TunedPair::gamma, "Effective mass ratio γ_kl.")
        .def_readonly("zeta", &TunedPair::zeta, "Eigenvector factor ζ (Eq. 3.1.9).")
        .def("__repr__", [](const TunedPair& p) {
            return "TunedPair(item=" + std::to_string(p.item) + ", mode=" + std::to_string(p.mode) +
                   ", Omega=" + fmt(p.Omega) + ", alpha=" + fmt(p.alpha) +
                   ", gamma=" + fmt(p.gamma) + ", zeta=" + fmt(p.zeta) + ")";
        });

    py::class_<Cluster>(m, "Cluster", R"doc(
A group of unperturbed states solved as one block by the perturbation method (more than one
state: a tuned pair, an item with several modes, several items on one mode, items tuned to
each other).

Attributes
----------
items : tuple of int
    Equipment indices (0-based), ascending.
modes : tuple of int
    Beam mode numbers (1-based), ascending.
)doc")
        .def_property_readonly(
            "items", [](const Cluster& c) { return py::tuple(py::cast(c.items)); },
            "Equipment indices (0-based), ascending.")
        .def_property_readonly(
            "modes", [](const Cluster& c) { return py::tuple(py::cast(c.modes)); },
            "Beam mode numbers (1-based), ascending.")
        .def("__repr__", [](const Cluster& c) {
            const auto tup = [](const std::vector<int>& v) {
                std::string s = "(";
                for (std::size_t j = 0; j < v.size(); ++j) {
                    s += (j ? ", " : "") + std::to_string(v[j]);
                }
                return s + (v.size() == 1 ? ",)" : ")");
            };
            return "Cluster(items=" + tup(c.items) + ", modes=" + tup(c.modes) + ")";
        });

    py::class_<ModalResult>(m, "ModalResult", R"doc(
Modal properties of the combined system.

Attributes
----------
frequencies : ndarray (N,)
    Natural frequencies ω_j [rad/s], ascending.
shapes : ndarray (N, N)
    Column j is mode j in Y = (u_1..u_m, U_1..U_n), mass-normalized (Φᵀ M̄ Φ = I). In each
    column the entry of largest |M̄^{1/2} φ| is positive.
periods : ndarray (N,)
    2π/ω_j [s].
method : str
tuned_pairs : list of TunedPair
    The (item, mode) pairs treated as tuned by 'perturbation', by item then mode; empty for
    'exact'.
clusters : list of Cluster
    Every block of more than one state solved together by 'perturbation'; empty for 'exact'.
)doc")
        .def_readonly("frequencies", &ModalResult::frequencies)
        .def_readonly("shapes", &ModalResult::shapes)
        .def_property_readonly("periods", &ModalResult::periods)
        .def_readonly("method", &ModalResult::method)
        .def_readonly("tuned_pairs", &ModalResult::tuned_pairs)
        .def_readonly("clusters", &ModalResult::clusters)
        .def("__repr__", [](const ModalResult& r) {
            std::string s = "ModalResult(method='" + r.method + "', N=" +
                            std::to_string(r.frequencies.size()) + ", frequencies=[";
            for (Eigen::Index j = 0; j < std::min<Eigen::Index>(r.frequencies.size(), 4); ++j) {
                s += (j ? ", " : "") + fmt(r.frequencies[j]);
            }
            return s + (r.frequencies.size() > 4 ? ", ...]" : "]") + " rad/s, tuned_pairs=" +
                   std::to_string(r.tuned_pairs.size()) + ")";
        });

    py::class_<TimeHistory>(m, "TimeHistory", R"doc(
Time history of all unknowns Y = (u_1..u_m, U_1..U_n); rows are time points.

Attributes
----------
t : ndarray (nt,)
    Times [s].
displacement, velocity, acceleration : ndarray (nt, N)
    Items first (u_r [length]), then beam modal coordinates U_i.
equipment_displacement : ndarray (nt, m)
    u_r(t) [length], relative to the fixed supports.
equipment_relative_displacement : ndarray (nt, m)
    u_r(t) − y(x_r, t) [length]: the stretch of each item's spring.
method : str
)doc")
        .def_readonly("t", &TimeHistory::t)
        .def_readonly("displacement", &TimeHistory::displacement)
        .def_readonly("velocity", &TimeHistory::velocity)
        .def_readonly("acceleration", &TimeHistory::acceleration)
        .def_readonly("method", &TimeHistory::method)
        .def_property_readonly(
            "envelope",
            [](const TimeHistory& h) -> py::object {
                if (h.envelope.size() == 0 && h.method != "closed_form") return py::none();
                return py::cast(h.envelope);
            },
            "For method 'closed_form': (nt, N) 2|Σ_j c_j q_j(t)|, the modulus of the analytic "
            "signal whose real part is the displacement (never below it; the exact envelope of "
            "the closed-form history after the load). None for the other methods.")
        .def_property_readonly(
            "equipment_envelope",
            [](const TimeHistory& h) -> py::object {
                if (h.envelope.size() == 0 && h.method != "closed_form") return py::none();
                return py::cast(Eigen::MatrixXd(h.envelope.leftCols(h.n_equipment())));
            },
            "envelope[:, :m] (the items), or None.")
        .def_property_readonly("equipment_displacement", &TimeHistory::equipment_displacement)
        .def_property_readonly("equipment_relative_displacement",
                               &TimeHistory::equipment_relative_displacement)
        .def(
            "beam_displacement",
            [](const TimeHistory& h, py::object x) -> py::object {
                if (py::isinstance<py::float_>(x) || py::isinstance<py::int_>(x) ||
                    py::isinstance<py::str>(x)) {
                    return py::cast(h.beam_displacement(x.cast<beamequip::Point>()));
                }
                const Eigen::VectorXd xs = as_vector(x.cast<FloatArray>(), "x");
                Eigen::MatrixXd y(h.t.size(), xs.size());
                for (Eigen::Index j = 0; j < xs.size(); ++j) y.col(j) = h.beam_displacement(xs[j]);
                return py::cast(y);
            },
            "x"_a,
            "Deflection of the structure y(x, t) = Σ φ_i(x) U_i(t) [length]: (nt,) at one point "
            "(a coordinate or a point name), (nt, len(x)) for an array of coordinates.")
        .def("__repr__", [](const TimeHistory& h) {
            return "TimeHistory(method='" + h.method + "', nt=" + std::to_string(h.t.size()) +
                   ", t_end=" + fmt(h.t.size() ? h.t[h.t.size() - 1] : 0.0) +
                   ", N=" + std::to_string(h.displacement.cols()) + ")";
        });
}
