// An FE code's own modes handed to the core: a ModalStructure from frequencies and
// mass-normalized shapes at named points (here those of a simply supported beam, written out
// as an FE program would export them), an item tuned to mode 1 at point "A", a load at "P";
// the same analysis on the Beam itself beside it: the exact modes and peak, the spectrum (§4)
// estimate and the envelope estimate with its bound, which takes nothing but Omega_i and
// phi_i at the item and load points. Prints both: they agree to round-off.
#include <beamequip/analysis.hpp>
#include <beamequip/beam.hpp>
#include <beamequip/modal_structure.hpp>

#include <cmath>
#include <cstdio>
#include <tuple>
#include <variant>

int main() {
    using namespace beamequip;
    const Beam beam(1.728e10, 0.3729, 120.0);  // the paper's beam: lb in^2, lb s^2/in^2, in
    const int n = 10;
    // what an FE model's eigen-solution gives: Omega_i and Phi at the points (Phi^T M Phi = I)
    const ModalStructure fe(beam.frequencies(n), {{"A", beam.mode_shapes(n, 30.0)},
                                                  {"P", beam.mode_shapes(n, 90.0)}});
    const System on_fe(fe, {Equipment::tuned(fe, 1, 0.01, "A", 0.0, 0.001)}, n);
    const System on_beam(beam, {Equipment::tuned(beam, 1, 0.01, 30.0, 0.0, 0.001)}, n);
    const ImpactLoad at_p = ImpactLoad::rectangular(1.0, 0.05, "P");
    const ImpactLoad at_90 = ImpactLoad::rectangular(1.0, 0.05, 90.0);
    std::printf("%-16s %12s %12s %14s %14s %14s %14s\n", "structure", "omega_1", "omega_2",
                "exact peak", "spectrum", "envelope", "bound");
    const double w_fe = modes(on_fe).result.frequencies[0];
    const double w_beam = modes(on_beam).result.frequencies[0];
    double envelope[2] = {0.0, 0.0};
    int k = 0;
    for (const auto& [name, s, load] : {std::tuple{"ModalStructure", &on_fe, &at_p},
                                        std::tuple{"Beam", &on_beam, &at_90}}) {
        const ModalResult r = modes(*s).result;
        const double exact = peak_response(*s, *load, "exact").result.peaks[0];
        const double estimate = peak_response(*s, *load, "spectrum").result.peaks[0];
        const EnvelopeEstimate e =
            std::get<std::vector<EnvelopeEstimate>>(peak_estimate(*s, *load, "envelope").result)[0];
        envelope[k++] = e.estimate;
        std::printf("%-16s %12.6f %12.6f %14.6e %14.6e %14.6e %14.6e\n", name, r.frequencies[0],
                    r.frequencies[1], exact, estimate, e.estimate, e.bound);
    }
    // the same Omega_i and phi_i values reach both systems: the results agree to round-off
    const bool same =
        std::abs(w_fe / w_beam - 1.0) < 1e-12 && std::abs(envelope[0] / envelope[1] - 1.0) < 1e-12;
    return same ? 0 : 1;
}
