// The paper's tuned case (§5): one item at L/4 tuned to beam mode 1, a 0.05 s rectangular
// pulse at 3L/4. Prints the exact modes, the Newmark peak, the exact peak and the spectrum
// estimate of the item, through the analysis layer (analysis.hpp), with its accuracy advice.
#include <beamequip/analysis.hpp>
#include <beamequip/beam.hpp>

#include <cstdio>

int main() {
    using namespace beamequip;
    const Beam beam(1.728e10, 0.3729, 120.0);  // lb in^2, lb s^2/in^2, in
    const ImpactLoad pulse = ImpactLoad::rectangular(1.0, 0.05, 90.0);  // 1 lb, 0.05 s, 3L/4
    std::printf("%8s %10s %10s %14s %14s %14s\n", "gamma", "omega_1", "omega_2", "Newmark peak",
                "exact peak", "estimate");
    for (double gamma : {0.001, 0.01, 0.1, 0.2}) {
        const System system(beam, {Equipment::tuned(beam, 1, gamma, 30.0, 0.0, 0.001)}, 20);
        const ModalResult modes = beamequip::modes(system).result;
        const double newmark = peak_response(system, pulse, "newmark").result.peaks[0];
        const double exact = peak_response(system, pulse, "exact").result.peaks[0];
        const Advised<PeakResponse> estimate = peak_response(system, pulse, "spectrum");
        std::printf("%8.3g %10.3f %10.3f %14.6e %14.6e %14.6e\n", gamma, modes.frequencies[0],
                    modes.frequencies[1], newmark, exact, estimate.result.peaks[0]);
        for (const Advice& a : estimate.advice) std::printf("  advice: %s\n", a.message.c_str());
    }
    return 0;
}
