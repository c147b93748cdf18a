#include "beamequip/beam.hpp"
#include "beamequip/equipment.hpp"
#include <optional>

#include "bindings.hpp"

using beamequip::Beam;
using beamequip::Equipment;

void bind_model(py::module_& m) {
    py::class_<Beam>(m, "Beam", R"doc(
Simply supported uniform Euler–Bernoulli beam (paper §1).

Parameters
----------
EI : float
    Bending stiffness [force·length²], > 0.
rhoA : float
    Mass per unit length [mass/length], > 0.
L : float
    Span [length], > 0.

Notes
-----
Modes are mass-normalized: φ_i(x) = sqrt(2/(ρA L)) sin(iπx/L), Ω_i = (iπ/L)² sqrt(EI/ρA),
so the beam's generalized mass is the identity and its stiffness diag(Ω_i²) (Eq. 1.2).
)doc")
        .def(py::init<double, double, double>(), "EI"_a, "rhoA"_a, "L"_a)
        .def_property_readonly("EI", &Beam::EI, "Bending stiffness [force·length²].")
        .def_property_readonly("rhoA", &Beam::rhoA, "Mass per unit length [mass/length].")
        .def_property_readonly("L", &Beam::L, "Span [length].")
        .def(
            "frequencies",
            [](const Beam& b, py::handle n) { return b.frequencies(as_count(n, "n", 1)); }, "n"_a,
            "Natural frequencies Ω_1..Ω_n [rad/s] of the bare beam, Ω_i = (iπ/L)² sqrt(EI/ρA).")
        .def(
            "mode_shape",
            [](const Beam& b, py::handle i_, py::object x) -> py::object {
                // i an integer (20.0 accepted, 1.9 and True refused); x a float or an array
                const int i = as_count(i_, "i", 1);
                if (py::isinstance<py::float_>(x) || py::isinstance<py::int_>(x)) {
                    return py::float_(b.mode_shape(i, x.cast<double>()));
                }
                return py::vectorize([&b, i](double xx) { return b.mode_shape(i, xx); })(
                    x.cast<FloatArray>());
            },
            "i"_a, "x"_a,
            "Mass-normalized mode shape φ_i(x) = sqrt(2/(ρA L)) sin(iπx/L) [1/sqrt(mass)]; "
            "x is a float or an array of positions in [0, L].")
        .def(
            "mode_shapes",
            [](const Beam& b, py::handle n, double x) { return b.mode_shapes(as_count(n, "n", 1), x); },
            "n"_a, "x"_a, "(φ_1(x), ..., φ_n(x)) at one position x in [0, L].")
        .def("is_node", [](const Beam& b, py::handle i, double x) {
                return b.is_node(as_count(i, "i", 1), x);
            }, "i"_a, "x"_a,
             "True when x is a node of mode i: |sin(iπx/L)| <= NODE_TOLERANCE (1e-8), where an "
             "item does not couple to the mode (the project's one node test).")
        .def("__repr__", [](const Beam& b) {
            return "Beam(EI=" + fmt(b.EI()) + ", rhoA=" + fmt(b.rhoA()) + ", L=" + fmt(b.L()) + ")";
        });

    py::class_<Equipment>(m, "Equipment", R"doc(
One equipment item: a mass–spring–dashpot oscillator attached to the beam at x (paper §1).

Parameters
----------
mass : float
    m_r [mass], > 0.
stiffness : float
    k_r [force/length], > 0.
damping : float
    c_r [force·time/length], >= 0.
x : float
    Attachment point x_r [length]; must lie in [0, L] of the System's beam.
)doc")
        .def(py::init<double, double, double, double>(), "mass"_a, "stiffness"_a, "damping"_a,
             "x"_a)
        .def_static(
            "tuned",
            [](const Beam& beam, py::handle mode, double mass_ratio, double x, double detuning,
               double damping_ratio) {
                return Equipment::tuned(beam, as_count(mode, "mode", 1), mass_ratio, x, detuning,
                                        damping_ratio);
            },
            "beam"_a, "mode"_a, "mass_ratio"_a, "x"_a, "detuning"_a = 0.0, "damping_ratio"_a = 0.0,
            R"doc(
An item tuned (or detuned) to beam mode ``mode``, in the paper's parameters.

Parameters
----------
beam : Beam
mode : int
    Beam mode number l >= 1.
mass_ratio : float
    Effective mass ratio γ_kl = 2m/(ρA L)·sin²(lπx/L) (Eq. 1.9, with the square restored), > 0.
x : float
    Position in [0, L], not at a node of mode l.
detuning : float
    α = (ω − Ω_l)/Ω with Ω = (ω + Ω_l)/2 (Eq. 3.1.4), |α| < 2.
damping_ratio : float
    ξ = c/(2 m ω), >= 0.
)doc")
        .def_static(
            "from_frequency",
            [](double mass, std::optional<double> frequency, std::optional<double> omega,
               double damping_ratio, double x) {
                if (frequency.has_value() == omega.has_value()) {
                    throw beamequip::InvalidArgument(
                        frequency ? "omega" : "frequency",
                        "given alone (frequency in Hz or omega in rad/s, one of the two)",
                        frequency ? "both" : "neither");
                }
                if (frequency && !(std::isfinite(*frequency) && *frequency > 0.0)) {
                    throw beamequip::InvalidArgument("frequency", "positive and finite",
                                                     fmt(*frequency), *frequency);
                }
                const double w = frequency ? 2.0 * beamequip::kPi * *frequency : *omega;
                return Equipment::from_frequency(mass, w, damping_ratio, x);
            },
            py::kw_only(), "mass"_a, "frequency"_a = py::none(), "omega"_a = py::none(),
            "damping_ratio"_a = 0.0, "x"_a, R"doc(
An item given by its mass, fixed-base natural frequency and damping ratio.

Parameters
----------
mass : float
    m [mass], > 0.
frequency : float, optional
    Natural frequency f [Hz] (as the TOML input has it), > 0; ω = 2πf.
omega : float, optional
    Natural frequency ω [rad/s], > 0 (give ``frequency`` or ``omega``, not both).
damping_ratio : float, default 0
    ξ = c/(2 m ω), >= 0.
x : float
    Attachment point [length].

Returns
-------
Equipment
    k = m ω², c = 2 ξ m ω.
)doc")
        .def_property_readonly("mass", &Equipment::mass, "m_r [mass].")
        .def_property_readonly("stiffness", &Equipment::stiffness, "k_r [force/length].")
        .def_property_readonly("damping", &Equipment::damping, "c_r [force·time/length].")
        .def_property_readonly("x", &Equipment::x, "Attachment point x_r [length].")
        .def_property_readonly("frequency", &Equipment::frequency,
                               "Fixed-base natural frequency ω_r = sqrt(k/m) [rad/s].")
        .def_property_readonly("damping_ratio", &Equipment::damping_ratio,
                               "Fixed-base damping ratio ξ_r = c/(2 sqrt(k m)).")
        .def("__repr__", [](const Equipment& e) {
            return "Equipment(mass=" + fmt(e.mass()) + ", stiffness=" + fmt(e.stiffness()) +
                   ", damping=" + fmt(e.damping()) + ", x=" + fmt(e.x()) + ")";
        });
}
