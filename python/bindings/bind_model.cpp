#include "beamequip/equipment.hpp"
#include "beamequip/structure.hpp"
#include <optional>

#include "bindings.hpp"

using beamequip::Point;
using beamequip::Structure;
using beamequip::Equipment;

void bind_model(py::module_& m) {
    py::class_<Equipment>(m, "Equipment", R"doc(
One equipment item: a mass–spring–dashpot oscillator attached to the structure at x (paper §1).

Parameters
----------
mass : float
    m_r [mass], > 0.
stiffness : float
    k_r [force/length], > 0.
damping : float
    c_r [force·time/length], >= 0.
x : float or str
    Attachment point: a coordinate x_r [length] in [0, L] of the System's beam, or the name
    of a point of its ModalStructure.
)doc")
        .def(py::init<double, double, double, Point>(), "mass"_a, "stiffness"_a, "damping"_a,
             "x"_a)
        .def_static(
            "tuned",
            [](const Structure& structure, py::handle mode, double mass_ratio, const Point& x,
               double detuning, double damping_ratio) {
                return Equipment::tuned(structure, as_count(mode, "mode", 1), mass_ratio, x,
                                        detuning, damping_ratio);
            },
            "structure"_a, "mode"_a, "mass_ratio"_a, "x"_a, "detuning"_a = 0.0,
            "damping_ratio"_a = 0.0,
            R"doc(
An item tuned (or detuned) to mode ``mode`` of the structure, in the paper's parameters.

Parameters
----------
structure : Beam or ModalStructure
mode : int
    Mode number l >= 1 (at most the structure's mode count).
mass_ratio : float
    Effective mass ratio γ_kl = m φ_l(x)² (Eq. 1.9, with the square restored; on the simply
    supported beam 2m/(ρA L)·sin²(lπx/L)), > 0: m = γ/φ_l(x)².
x : float or str
    A point of the structure (a coordinate in [0, L], a point name), not at a node of mode l.
detuning : float
    α = (ω − Ω_l)/Ω with Ω = (ω + Ω_l)/2 (Eq. 3.1.4), |α| < 2.
damping_ratio : float
    ξ = c/(2 m ω), >= 0.
)doc")
        .def_static(
            "from_frequency",
            [](double mass, std::optional<double> frequency, std::optional<double> omega,
               double damping_ratio, const Point& x) {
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
x : float or str
    Attachment point: a coordinate [length] or a point name.

Returns
-------
Equipment
    k = m ω², c = 2 ξ m ω.
)doc")
        .def_property_readonly("mass", &Equipment::mass, "m_r [mass].")
        .def_property_readonly("stiffness", &Equipment::stiffness, "k_r [force/length].")
        .def_property_readonly("damping", &Equipment::damping, "c_r [force·time/length].")
        .def_property_readonly("x", &Equipment::x,
                               "Attachment point: a coordinate x_r [length] or a point name.")
        .def_property_readonly("frequency", &Equipment::frequency,
                               "Fixed-base natural frequency ω_r = sqrt(k/m) [rad/s].")
        .def_property_readonly("damping_ratio", &Equipment::damping_ratio,
                               "Fixed-base damping ratio ξ_r = c/(2 sqrt(k m)).")
        .def("__repr__", [](const Equipment& e) {
            return "Equipment(mass=" + fmt(e.mass()) + ", stiffness=" + fmt(e.stiffness()) +
                   ", damping=" + fmt(e.damping()) + ", x=" + fmt(e.x()) + ")";
        });
}
