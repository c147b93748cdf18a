#include "beamequip/load.hpp"
#include "bindings.hpp"

using beamequip::ImpactLoad;

void bind_load(py::module_& m) {
    py::class_<ImpactLoad>(m, "ImpactLoad", R"doc(
Transverse impact force p(t) at the point x of the structure (the P of Eq. 1.6): piecewise
linear. x is a coordinate along a beam [length] or the name of a point of a ModalStructure.

Knots (t_k, p_k), t strictly increasing from t_0 >= 0; p = 0 before t_0 and after the last
knot, linear in between (a nonzero first or last value is a jump). Build one with
``rectangular``, ``half_sine``, ``triangular`` or ``sampled``.
)doc")
        .def_static("rectangular", &ImpactLoad::rectangular, "amplitude"_a, "duration"_a, "x"_a,
                    "p(t) = amplitude [force] for 0 <= t <= duration [s], else 0; at the point x.")
        .def_static(
            "half_sine",
            [](double amplitude, double duration, const beamequip::Point& x,
               py::handle n_segments) {
                return ImpactLoad::half_sine(amplitude, duration, x,
                                             as_count(n_segments, "n_segments", 1));
            },
            "amplitude"_a, "duration"_a, "x"_a, "n_segments"_a = 256,
                    "amplitude·sin(πt/duration) on [0, duration], as its piecewise-linear "
                    "interpolant on n_segments segments (error <= (π/n)²/8·amplitude).")
        .def_static("triangular", &ImpactLoad::triangular, "amplitude"_a, "duration"_a, "x"_a,
                    "Symmetric triangle: 0 at t = 0, amplitude at duration/2, 0 at duration.")
        .def_static(
            "sampled",
            [](const FloatArray& t, const FloatArray& p, const beamequip::Point& x) {
                const Eigen::VectorXd tv = as_vector(t, "t");  // t first: named first
                const Eigen::VectorXd pv = as_vector(p, "p");
                return ImpactLoad::sampled(tv, pv, x);
            },
            "t"_a, "p"_a, "x"_a,
                    "Samples (t_k [s], p_k [force]), linear in between, zero after the last.")
        .def_property_readonly("x", &ImpactLoad::x,
                               "Load point x_p: a coordinate [length] or a point name.")
        .def_property_readonly("times", &ImpactLoad::times, "Knot times [s].")
        .def_property_readonly("values", &ImpactLoad::values, "Force at the knots [force].")
        .def_property_readonly("duration", &ImpactLoad::duration,
                               "Time of the last knot [s]; p = 0 afterwards.")
        .def_property_readonly("kind", &ImpactLoad::kind)
        .def("evaluate", py::vectorize(&ImpactLoad::evaluate), "t"_a,
             "p(t) [force], right-continuous at jumps; t a float or an array.")
        .def("step_moments", &ImpactLoad::step_moments, "a"_a, "b"_a,
             "(f0, f1): the linear function on [a, b] with the load's impulse and first moment.")
        .def("__repr__", [](const ImpactLoad& l) {
            return "ImpactLoad(kind='" + l.kind() + "', knots=" + std::to_string(l.times().size()) +
                   ", duration=" + fmt(l.duration()) + ", x=" + fmt(l.x()) + ")";
        });
}
