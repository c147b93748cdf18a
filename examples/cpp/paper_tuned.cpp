// The paper's tuned case (§5): one item at L/4 tuned to beam mode 1, a 0.05 s rectangular
// pulse at 3L/4. Prints the exact modes, the Newmark peak, the exact peak, the spectrum (§4)
// estimate and the envelope estimate with its upper bound, through the analysis layer
// (analysis.hpp), with the estimates' accuracy advice.
#include <beamequip/analysis.hpp>
#include <beamequip/beam.hpp>

#include <cstdio>
#include <variant>

int main() {
    using namespace beamequip;
    const Beam beam(1.728e10, 0.3729, 120.0);  // lb in^2, lb s^2/in^2, in
    const ImpactLoad pulse = ImpactLoad::rectangular(1.0, 0.05, 90.0);  // 1 lb, 0.05 s, 3L/4
    std::printf("%8s %10s %10s %13s %13s %13s %13s %13s\n", "gamma", "omega_1", "omega_2",
                "Newmark peak", "exact peak", "spectrum", "envelope", "bound");
    int unsafe = 0;  // envelope estimates more than 10 % off, or bounds below the exact peak
    for (double gamma : {0.001, 0.01, 0.1, 0.2}) {
        const System system(beam, {Equipment::tuned(beam, 1, gamma, 30.0, 0.0, 0.001)}, 20);
        const ModalResult modes = beamequip::modes(system).result;
        const double newmark = peak_response(system, pulse, "newmark").result.peaks[0];
        const double exact = peak_response(system, pulse, "exact").result.peaks[0];
        const Advised<PeakResponse> spectrum = peak_response(system, pulse, "spectrum");
        // the envelope's records carry the bound, the time of the peak and its dominant poles
        const Advised<PeakEstimates> envelope = peak_estimate(system, pulse, "envelope");
        const EnvelopeEstimate& e = std::get<std::vector<EnvelopeEstimate>>(envelope.result)[0];
        std::printf("%8.3g %10.3f %10.3f %13.6e %13.6e %13.6e %13.6e %13.6e\n", gamma,
                    modes.frequencies[0], modes.frequencies[1], newmark, exact,
                    spectrum.result.peaks[0], e.estimate, e.bound);
        std::printf("  envelope: peak at t = %.4f s, %d poles summed, dominant |s| =", e.time,
                    e.n_poles);
        for (Eigen::Index j = 0; j < e.frequencies.size(); ++j) {
            std::printf(" %.2f (share %+.2f)", e.frequencies[j], e.shares[j]);
        }
        std::printf(" rad/s\n");
        for (const Advice& a : spectrum.advice)
            std::printf("  spectrum advice: %s\n", a.message.c_str());
        for (const Advice& a : envelope.advice)
            std::printf("  envelope advice: %s\n", a.message.c_str());
        const double error = e.estimate / exact - 1.0;
        std::printf("  envelope/exact - 1 = %+.3f %%, spectrum/exact - 1 = %+.3f %%\n",
                    100.0 * error, 100.0 * (spectrum.result.peaks[0] / exact - 1.0));
        if (!(error >= -0.1 && error <= 0.1) || !(e.bound >= exact)) ++unsafe;
    }
    return unsafe == 0 ? 0 : 1;
}
