#include "beamequip/peak.hpp"
#include "bindings.hpp"

using beamequip::PeakEstimate;

namespace {

py::dict details(const PeakEstimate& e) {
    py::dict d;
    d["mode"] = e.mode;
    d["Omega"] = e.Omega;
    d["alpha"] = e.alpha;
    d["gamma"] = e.gamma;
    d["theta"] = e.theta;
    d["rho"] = e.rho;
    d["xi"] = e.xi;
    d["Gamma"] = e.Gamma;
    d["spectrum"] = e.spectrum;
    d["spectrum_value"] = e.spectrum_value;
    d["dominant"] = e.dominant;
    d["non_dominant"] = e.non_dominant;
    d["coefficients"] = e.coefficients;
    d["omegas"] = e.omegas;
    d["damping_ratios"] = e.damping_ratios;
    d["SD"] = e.SD;
    return d;
}

}  // namespace

void bind_response(py::module_& m) {
    py::class_<PeakEstimate>(m, "PeakEstimate", R"doc(
Estimated peak displacement of one item from the response spectrum of the load (§4).

Attributes
----------
item : int
    Equipment index r (0-based).
estimate : float
    Estimated max |u_r(t)| [length].
formula : str
    'srss': Eq. 4.1.1 as re-derived from Eq. 2.2.4 (the beam modes' contributions to the
    item's own modal coordinate add before squaring), for a detuned item;
    'tuned': Eqs. 4.1.5/4.1.7 (corrected) for an item of a tuned pair,
    |φ_l(x_p)φ_l(x_k)| e^{−Γ} S / (Ω (θ² + ξ²)^{1/2}), in quadrature with the SRSS of the
    non-dominant terms.
mode : int
    Tuned beam mode l (1-based); 0 for 'srss'.
Omega, alpha, gamma : float
    The pair's mean frequency [rad/s], detuning and effective mass ratio (0 for 'srss').
theta, rho : float
    θ and ρ of Eqs. 3.2.12–3.2.13 (corrected), from the pair's poles.
xi : float
    Mean envelope decay ratio of the pair's poles (ξ_k + ζ_b): envelope e^{−ξΩt/2}.
Gamma : float
    Γ = arctan(θ/ξ)/(θ/ξ) of Eq. 4.1.5.
spectrum : str
    The spectrum value S of the tuned formula ('residual_psv', ...); '' for 'srss'.
spectrum_value : float
    S at (Ω, ξ/2) [force·time].
dominant, non_dominant : float
    The Eq. 4.1.5 term and the SRSS of the non-dominant terms [length] (0 for 'srss').
coefficients, omegas, damping_ratios, SD : ndarray
    The SRSS terms c_j·(h_{ω_j, ξ_j} * p) (Eq. 4.1.1): coefficient [1/mass], frequency
    [rad/s], damping ratio and whole-history S_D(ω_j, ξ_j) [force·time²]; all terms for
    'srss', the non-dominant ones for 'tuned'.
details : dict
    Everything above but item, estimate and formula, by name.
)doc")
        .def_readonly("item", &PeakEstimate::item)
        .def_readonly("estimate", &PeakEstimate::estimate)
        .def_readonly("formula", &PeakEstimate::formula)
        .def_readonly("mode", &PeakEstimate::mode)
        .def_readonly("Omega", &PeakEstimate::Omega)
        .def_readonly("alpha", &PeakEstimate::alpha)
        .def_readonly("gamma", &PeakEstimate::gamma)
        .def_readonly("theta", &PeakEstimate::theta)
        .def_readonly("rho", &PeakEstimate::rho)
        .def_readonly("xi", &PeakEstimate::xi)
        .def_readonly("Gamma", &PeakEstimate::Gamma)
        .def_readonly("spectrum", &PeakEstimate::spectrum)
        .def_readonly("spectrum_value", &PeakEstimate::spectrum_value)
        .def_readonly("dominant", &PeakEstimate::dominant)
        .def_readonly("non_dominant", &PeakEstimate::non_dominant)
        .def_readonly("coefficients", &PeakEstimate::coefficients)
        .def_readonly("omegas", &PeakEstimate::omegas)
        .def_readonly("damping_ratios", &PeakEstimate::damping_ratios)
        .def_readonly("SD", &PeakEstimate::SD)
        .def_property_readonly("details", &details)
        .def("__repr__", [](const PeakEstimate& e) {
            std::string s = "PeakEstimate(item=" + std::to_string(e.item) +
                            ", estimate=" + fmt(e.estimate) + ", formula='" + e.formula + "'";
            if (e.formula == "tuned") s += ", mode=" + std::to_string(e.mode);
            return s + ")";
        });
}
