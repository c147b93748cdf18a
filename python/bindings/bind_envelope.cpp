#include "beamequip/envelope.hpp"
#include "beamequip/poles.hpp"
#include "bindings.hpp"

using beamequip::EnvelopeEstimate;
using beamequip::PoleModel;

void bind_envelope(py::module_& m) {
    py::class_<PoleModel>(m, "PoleModel", R"doc(
The pole–residue form of the item displacements for a unit load at one point.

u_r(t) = Σ_j w_j Re[R_rj q_j(t)], q_j' = s_j q_j + p(t), q_j(0) = 0 (docs/derivation.md
(Part IV) §1).

Attributes
----------
poles : ndarray (nP,) complex
    s_j [rad/s], Im s_j > 0 (one of each conjugate pair) or real (over-damped).
weights : ndarray (nP,)
    w_j: 2 for a complex pole, 1 for a real one.
residues : ndarray (m, nP) complex
    R_rj [length/(force·time)].
states : list of int
    The unperturbed state each pole's mode is mostly made of (0..m−1: item r; m+i−1: beam
    mode i).
first_order_error : ndarray (nP,)
    |s_first − s|/|s| where a first-order pole was refined, −1 where not, 0 for 'exact'.
exact : list of bool
    Where the pole and its residues are exact.
groups : list of int
    The Ritz group of each pole (−1: a pole of its own).
undamped_frequencies : ndarray (N,)
    The undamped natural frequencies [rad/s]: exact for 'exact', the Rayleigh quotients of the
    perturbation modes for 'perturbation'.
method : str
    'exact' or 'perturbation'.
x_p : float or str
    The load position [length].
)doc")
        .def_readonly("poles", &PoleModel::poles)
        .def_readonly("weights", &PoleModel::weights)
        .def_readonly("residues", &PoleModel::residues)
        .def_readonly("states", &PoleModel::states)
        .def_readonly("first_order_error", &PoleModel::first_order_error)
        .def_readonly("exact", &PoleModel::exact)
        .def_readonly("groups", &PoleModel::groups)
        .def_readonly("undamped_frequencies", &PoleModel::undamped_frequencies)
        .def_readonly("strong_coupling", &PoleModel::strong_coupling)
        .def_readonly("method", &PoleModel::method)
        .def_readonly("x_p", &PoleModel::x_p)
        .def("__repr__", [](const PoleModel& p) {
            return "PoleModel(method='" + p.method + "', n_poles=" + std::to_string(p.size()) +
                   ", x_p=" + fmt(p.x_p) + ")";
        });

    m.def(
        "pole_model",
        [](const beamequip::System& s, const beamequip::Point& x_p, const std::string& modes,
           double tuning_threshold, bool refine) {
            py::gil_scoped_release release;
            if (modes == "exact") return beamequip::exact_pole_model(s, x_p);
            if (modes != "perturbation") {
                throw std::invalid_argument("modes must be one of 'perturbation', 'exact', got '" +
                                            modes + "'");
            }
            PoleModel pm = beamequip::first_order_pole_model(s, x_p, tuning_threshold);
            if (refine) {
                std::vector<Eigen::Index> all(static_cast<std::size_t>(pm.size()));
                for (Eigen::Index j = 0; j < pm.size(); ++j) all[static_cast<std::size_t>(j)] = j;
                beamequip::refine_poles(s, pm, all);
            }
            return pm;
        },
        "system"_a, "x_p"_a, "modes"_a = "perturbation",
        "tuning_threshold"_a = beamequip::kDefaultTuningThreshold, "refine"_a = false, R"doc(
The pole–residue model of a system's item displacements for a load at x_p.

Parameters
----------
system : System
x_p : float or str
    Load position [length].
modes : {'perturbation', 'exact'}
    'perturbation': the first-order model (perturbation modes, damped Rayleigh–Ritz groups);
    'exact': the complex eigen-solution of the state matrix.
tuning_threshold : float, default 3
    τ of the perturbation analysis.
refine : bool, default False
    With 'perturbation': refine every pole to the exact root (Newton on the reduced
    characteristic matrix).

Returns
-------
PoleModel
)doc");

    py::class_<EnvelopeEstimate>(m, "EnvelopeEstimate", R"doc(
The envelope estimate of one item's peak displacement (docs/derivation.md (Part IV)).

Attributes
----------
item : int
    Equipment index r (0-based).
formula : str
    'envelope'.
estimate : float
    max_t |u_r(t)| of the phased sum of the summed poles [length].
bound : float
    An upper bound of the exact peak over all t >= 0 [length].
time : float
    When the estimated peak occurs [s].
during_pulse : bool
    The peak lies within the load's duration.
t_end : float
    End of the window searched [s].
neglected : float
    Bound of the contribution of the poles left out of the sum [length].
n_poles : int
    Poles summed with their phases.
frequencies, damping_ratios, shares : ndarray
    The dominant poles at the peak (|share| >= 5 %, at least one), largest first: |s_j|
    [rad/s], −Re s_j/|s_j|, and their signed share of u_r(time).
states : list of int
    Their unperturbed states (0..m−1: item r; m+i−1: beam mode i).
modes : str
    'perturbation' or 'exact': the model actually used.
fallback : str
    Why the exact model replaced the first-order one ('' if it did not).
first_order_error : float
    Largest relative correction the refinement made to a summed first-order pole.
refined : bool
    Every summed pole is exact.
)doc")
        .def_readonly("item", &EnvelopeEstimate::item)
        .def_readonly("formula", &EnvelopeEstimate::formula)
        .def_readonly("estimate", &EnvelopeEstimate::estimate)
        .def_readonly("bound", &EnvelopeEstimate::bound)
        .def_readonly("time", &EnvelopeEstimate::time)
        .def_readonly("during_pulse", &EnvelopeEstimate::during_pulse)
        .def_readonly("t_end", &EnvelopeEstimate::t_end)
        .def_readonly("neglected", &EnvelopeEstimate::neglected)
        .def_readonly("n_poles", &EnvelopeEstimate::n_poles)
        .def_readonly("frequencies", &EnvelopeEstimate::frequencies)
        .def_readonly("damping_ratios", &EnvelopeEstimate::damping_ratios)
        .def_readonly("shares", &EnvelopeEstimate::shares)
        .def_readonly("states", &EnvelopeEstimate::states)
        .def_readonly("modes", &EnvelopeEstimate::modes)
        .def_readonly("fallback", &EnvelopeEstimate::fallback)
        .def_readonly("first_order_error", &EnvelopeEstimate::first_order_error)
        .def_readonly("refined", &EnvelopeEstimate::refined)
        .def("__repr__", [](const EnvelopeEstimate& e) {
            return "EnvelopeEstimate(item=" + std::to_string(e.item) + ", estimate=" +
                   fmt(e.estimate) + ", bound=" + fmt(e.bound) + ", time=" + fmt(e.time) +
                   ", n_poles=" + std::to_string(e.n_poles) + ")";
        });
}
