#include "beamequip/spectrum.hpp"
#include "bindings.hpp"

using beamequip::ResponseSpectrum;

void bind_spectrum(py::module_& m) {
    py::class_<ResponseSpectrum>(m, "ResponseSpectrum", R"doc(
Response spectrum of an impact force (§4): peaks of x'' + 2ξωx' + ω²x = p(t) from rest.

Attributes
----------
omega : ndarray
    Oscillator frequencies ω [rad/s].
SD : ndarray
    Spectral displacement max|x| [force·s²] (per unit oscillator mass; multiply by
    φ(x_p)φ(x_r) [1/mass] to get a displacement).
SV : ndarray
    Relative-velocity spectrum max|x'|.
PSV, PSA : ndarray
    Pseudo-velocity ωS_D and pseudo-acceleration ω²S_D (Eq. 4.1.6).
damping_ratio : float
residual : bool
    True if the peaks are those of the free vibration after the load only.
)doc")
        .def_readonly("omega", &ResponseSpectrum::omega)
        .def_readonly("SD", &ResponseSpectrum::SD)
        .def_readonly("SV", &ResponseSpectrum::SV)
        .def_readonly("PSV", &ResponseSpectrum::PSV)
        .def_readonly("PSA", &ResponseSpectrum::PSA)
        .def_readonly("damping_ratio", &ResponseSpectrum::damping_ratio)
        .def_readonly("residual", &ResponseSpectrum::residual)
        .def("__repr__", [](const ResponseSpectrum& s) {
            return "ResponseSpectrum(n=" + std::to_string(s.omega.size()) +
                   ", damping_ratio=" + fmt(s.damping_ratio) +
                   ", residual=" + (s.residual ? "True" : "False") + ")";
        });

    m.def(
        "response_spectrum",
        [](const beamequip::ImpactLoad& load, const FloatArray& omega, double damping_ratio,
           bool residual, int threads) {
            const Eigen::VectorXd w = as_vector(omega, "omega", true);
            py::gil_scoped_release release;
            return beamequip::response_spectrum(load, w, damping_ratio, residual, threads);
        },
        "load"_a, "omega"_a, "damping_ratio"_a, "residual"_a = false, "threads"_a = 1,
          R"doc(
Exact response spectrum of a piecewise-linear force history (§4).

Each linear piece of p(t) is solved in closed form; the extrema inside a piece are located
exactly (the roots of x'' in closed form, the roots of x' by bracketed Newton between them),
and the free vibration after the load is included (its first extremum, in closed form). A
rigorous bound on each piece (the chord plus h²/8 max|x''|, and whether x' can change sign)
skips the root search where the piece cannot raise the running peak.

Parameters
----------
load : ImpactLoad
omega : array_like (n,)
    Frequencies ω [rad/s], each > 0, non-empty.
damping_ratio : float
    ξ in [0, 1).
residual : bool, default False
    True: the spectrum of the free vibration after the load alone.
threads : int, default 1
    Threads sharing the oscillators (0: all hardware threads); the result does not depend
    on it.

Returns
-------
ResponseSpectrum
)doc");
}
