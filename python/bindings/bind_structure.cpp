// The primary structure: the Structure interface, Beam (four supports) and ModalStructure.
#include "beamequip/beam.hpp"
#include "beamequip/modal_structure.hpp"
#include "beamequip/structure.hpp"
#include "bindings.hpp"

#include <memory>

using beamequip::Beam;
using beamequip::ModalStructure;
using beamequip::Point;
using beamequip::Structure;

namespace {

// phi_i at x: a float for a point (a coordinate or a name), an array for an array of
// coordinates (a beam's positions).
py::object mode_shape_at(const Structure& s, int i, const py::object& x) {
    if (py::isinstance<py::str>(x) || py::isinstance<py::float_>(x) ||
        py::isinstance<py::int_>(x)) {
        return py::float_(s.mode_shape(i, x.cast<Point>()));
    }
    return py::vectorize([&s, i](double xx) { return s.mode_shape(i, xx); })(x.cast<FloatArray>());
}

// The points argument of ModalStructure: a mapping of names (str) to shape arrays (n,).
std::vector<ModalStructure::NamedShapes> as_points(py::handle points) {
    if (!py::hasattr(points, "items") || py::isinstance<py::str>(points)) {
        throw py::type_error("points must be a mapping of point names to shape arrays, got " +
                             std::string(py::str(py::type::of(points).attr("__name__"))));
    }
    std::vector<ModalStructure::NamedShapes> out;
    for (py::handle kv : points.attr("items")()) {
        const py::tuple pair = py::reinterpret_borrow<py::tuple>(kv);
        if (!py::isinstance<py::str>(pair[0])) {
            throw py::type_error("points must be named by strings, got " +
                                 py::repr(pair[0]).cast<std::string>());
        }
        const std::string name = pair[0].cast<std::string>();
        const std::string where = "points['" + name + "']";
        out.emplace_back(name, as_vector(pair[1].cast<FloatArray>(), where.c_str()));
    }
    return out;
}

}  // namespace

void bind_structure(py::module_& m) {
    py::class_<Structure, std::shared_ptr<Structure>>(m, "Structure", R"doc(
The primary structure as every formula sees it: natural frequencies Ω_i, mass-normalized
mode shapes φ_i at the attachment and load points, modal damping ratios. Not constructed
directly: a ``Beam`` or a ``ModalStructure`` is one.
)doc")
        .def_property_readonly(
            "mode_count",
            [](const Structure& s) -> py::object {
                if (!s.bounded()) return py::none();
                return py::int_(s.mode_count());
            },
            "The number of modes the structure has (None for a beam: every mode number).")
        .def(
            "mode_shape",
            [](const Structure& s, py::handle i, const py::object& x) {
                return mode_shape_at(s, as_count(i, "i", 1), x);
            },
            "i"_a, "x"_a,
            "Mass-normalized mode shape φ_i(x) [1/sqrt(mass)]: x a coordinate in [0, L] (or an "
            "array of them) on a beam, a point name on a ModalStructure.")
        .def(
            "mode_shapes",
            [](const Structure& s, py::handle n, const Point& x) {
                return s.mode_shapes(as_count(n, "n", 1), x);
            },
            "n"_a, "x"_a, "(φ_1(x), ..., φ_n(x)) at one point x.")
        .def(
            "mode_amplitude",
            [](const Structure& s, py::handle i) { return s.mode_amplitude(as_count(i, "i", 1)); },
            "i"_a,
            "The scale of mode i the node test measures against [1/sqrt(mass)]: sqrt(2/(ρA L)) "
            "on a beam, the largest |φ| over the modes and points of a ModalStructure.")
        .def(
            "is_node",
            [](const Structure& s, py::handle i, const Point& x) {
                return s.is_node(as_count(i, "i", 1), x);
            },
            "i"_a, "x"_a,
            "True when x is a node of mode i: |φ_i(x)| <= NODE_TOLERANCE (1e-8) times the mode's "
            "amplitude (sqrt(2/(ρA L)) on a beam, the largest |φ| over the modes and points "
            "of a ModalStructure), where an item does not couple to the mode (the project's "
            "one node test).")
        .def(
            "nearest_mode",
            [](const Structure& s, double omega) { return s.nearest_mode(omega); }, "omega"_a,
            "The mode whose frequency is nearest to omega [rad/s] (the lower one on a tie).");

    m.attr("SUPPORTS") = py::tuple(py::cast(beamequip::supports_names()));

    py::class_<Beam, Structure, std::shared_ptr<Beam>>(m, "Beam", R"doc(
Uniform Euler–Bernoulli beam on one of four supports (paper §1: pinned-pinned).

Parameters
----------
EI : float
    Bending stiffness [force·length²], > 0.
rhoA : float
    Mass per unit length [mass/length], > 0.
L : float
    Span [length], > 0.
supports : {'pinned-pinned', 'clamped-clamped', 'clamped-pinned', 'clamped-free'}
    The supports, the first-named end at x = 0 (default: simply supported, the paper's beam).

Notes
-----
Ω_i = (β_i L)²/L² sqrt(EI/ρA) with β_i L the i-th root of the characteristic equation (to
machine precision): sin βL = 0 (β_i L = iπ), cos βL cosh βL = 1, tan βL = tanh βL,
cos βL cosh βL = −1. Modes are mass-normalized, ∫ρA φ_i φ_j dx = δ_ij: pinned-pinned
φ_i(x) = sqrt(2/(ρA L)) sin(iπx/L); clamped at x = 0, (ρA L)^{-1/2}[cosh βx − cos βx −
σ_i(sinh βx − sin βx)], evaluated in a decaying-exponential form that stays accurate for
high modes (docs/derivation.md, Part V). So the beam's generalized mass is the identity and
its stiffness diag(Ω_i²) (Eq. 1.2).
)doc")
        .def(py::init<double, double, double, const std::string&>(), "EI"_a, "rhoA"_a, "L"_a,
             "supports"_a = "pinned-pinned")
        .def_property_readonly("EI", &Beam::EI, "Bending stiffness [force·length²].")
        .def_property_readonly("rhoA", &Beam::rhoA, "Mass per unit length [mass/length].")
        .def_property_readonly("L", &Beam::L, "Span [length].")
        .def_property_readonly(
            "supports", [](const Beam& b) { return beamequip::supports_name(b.supports()); },
            "The support case ('pinned-pinned', ...).")
        .def(
            "frequencies",
            [](const Beam& b, py::handle n) { return b.frequencies(as_count(n, "n", 1)); }, "n"_a,
            "Natural frequencies Ω_1..Ω_n [rad/s] of the bare beam, "
            "Ω_i = (β_i L/L)² sqrt(EI/ρA).")
        .def(
            "nodes", [](const Beam& b, py::handle i) { return b.nodes(as_count(i, "i", 1)); },
            "i"_a,
            "The nodes of mode i, ascending: every x in [0, L] with φ_i(x) = 0 (the pinned and "
            "clamped ends and the i − 1 interior zeros, to machine precision).")
        .def("__repr__", [](const Beam& b) {
            std::string s =
                "Beam(EI=" + fmt(b.EI()) + ", rhoA=" + fmt(b.rhoA()) + ", L=" + fmt(b.L());
            if (b.supports() != beamequip::Supports::PinnedPinned) {
                s += ", supports='" + beamequip::supports_name(b.supports()) + "'";
            }
            return s + ")";
        });

    py::class_<ModalStructure, Structure, std::shared_ptr<ModalStructure>>(m, "ModalStructure",
                                                                           R"doc(
Any primary structure given by its modes, e.g. from an FE model's eigen-solution.

Parameters
----------
frequencies : array_like (n,)
    Ω_1..Ω_n [rad/s], positive, finite, ascending (equal neighbours allowed).
points : mapping of str to array_like (n,)
    For each named point where an item or a load attaches, the mass-normalized mode shapes
    (φ_1, ..., φ_n) there [1/sqrt(mass)]: ΦᵀMΦ = I in the FE model's units, the items' masses
    in the same mass unit.
damping_ratios : array_like (n,), optional
    Modal damping ratios ζ_i >= 0; None: the structure gives none (the System's uniform
    beam_damping_ratio applies).

Notes
-----
Items and loads attach to a point by name: ``Equipment(..., x="A")``,
``ImpactLoad.rectangular(..., x="P")``. ``System(structure, items)`` keeps every mode by
default. The node test measures |φ_i| against the largest |φ| over every mode and point.
)doc")
        .def(py::init([](const FloatArray& frequencies, py::handle points,
                         std::optional<FloatArray> damping_ratios) {
                 Eigen::VectorXd w = as_vector(frequencies, "frequencies");
                 std::vector<ModalStructure::NamedShapes> pts = as_points(points);
                 std::optional<Eigen::VectorXd> z;
                 if (damping_ratios) z = as_vector(*damping_ratios, "damping_ratios");
                 return std::make_shared<ModalStructure>(std::move(w), std::move(pts),
                                                         std::move(z));
             }),
             "frequencies"_a, "points"_a, "damping_ratios"_a = py::none())
        .def(
            "frequencies",
            [](const ModalStructure& s, py::handle n) -> Eigen::VectorXd {
                if (n.is_none()) return s.all_frequencies();
                return s.frequencies(as_count(n, "n", 1));
            },
            "n"_a = py::none(), "Ω_1..Ω_n [rad/s] (n = None: every mode).")
        .def_property_readonly(
            "points",
            [](const ModalStructure& s) {
                py::dict d;
                for (std::size_t k = 0; k < s.point_names().size(); ++k) {
                    d[py::str(s.point_names()[k])] =
                        Eigen::VectorXd(s.shapes().row(static_cast<Eigen::Index>(k)).transpose());
                }
                return d;
            },
            "The points and their shapes, {name: (φ_1, ..., φ_n)} (a copy).")
        .def_property_readonly(
            "damping_ratios",
            [](const ModalStructure& s) -> py::object {
                if (!s.all_damping_ratios()) return py::none();
                return py::cast(*s.all_damping_ratios());
            },
            "ζ_1..ζ_n as given, or None.")
        .def("__repr__", [](const ModalStructure& s) {
            std::string names;
            for (const auto& p : s.point_names()) names += (names.empty() ? "'" : ", '") + p + "'";
            return "ModalStructure(n_modes=" + std::to_string(s.mode_count()) + ", points=[" +
                   names + "]" + (s.all_damping_ratios() ? ", damped" : "") + ")";
        });
}
