// The envelope estimate (and §4) called N times on the paper's system, for instruction counts:
//   valgrind --tool=callgrind build/dev/bench/cpp/beamequip_profile env 301
//   valgrind --tool=callgrind build/dev/bench/cpp/beamequip_profile env 1
// per call = (Ir of 301 calls − Ir of 1 call) / 300; callgrind_annotate --inclusive=yes splits it
// by function (docs/performance.md, the last section). Modes: env (peak_response envelope),
// envb (peak_estimate envelope, with the bound), spec (peak_response spectrum, with its guard),
// sec4 (spectrum_peak: the §4 formula alone, BM_SpectrumEstimate's call), setup and setupd
// (the construction of an ExactPropagator on that system: its beam undamped, the structured
// set-up, and with 2 % beam damping, the general one),
// and grid M N: envelope_peak without the bound on BM_EnvelopeEstimate's system of M items
// and N modes (bench_systems.hpp), for the scaling in items and modes, and band M N: the same on
// BM_EnvelopeEstimateBand's system (make_band_system: M items in one frequency band), and same M N:
// M identical items at one point (one degenerate cluster), e.g.
//   valgrind --tool=callgrind build/dev/bench/cpp/beamequip_profile grid 6 10 20   (and 1 ...)
#include <cstdio>
#include <cstdlib>
#include <string>

#include "beamequip/analysis.hpp"
#include "beamequip/beam.hpp"
#include "beamequip/envelope.hpp"
#include "beamequip/peak.hpp"
#include "beamequip/propagator.hpp"
#include "bench_systems.hpp"

int main(int argc, char** argv) {
    using namespace beamequip;
    const std::string what = argc > 1 ? argv[1] : "env";
    const int calls = argc > 2 ? std::atoi(argv[2]) : 301;
    if (what == "grid" || what == "band") {
        const int m = argc > 3 ? std::atoi(argv[3]) : 1, n = argc > 4 ? std::atoi(argv[4]) : 20;
        const System s = what == "grid" ? bench::make_system(m, n) : bench::make_band_system(m, n);
        EnvelopeOptions o;
        o.bound = false;
        double sum = 0.0;
        for (int k = 0; k < calls; ++k) sum += envelope_peak(s, bench::pulse(), o)[0];
        std::printf("%s m=%d n=%d: %d calls, mean %.9g\n", what.c_str(), m, n, calls, sum / calls);
        return 0;
    }
    const Beam beam = bench::paper_beam();
    if (what == "same") {
        // M identical items at one point (the paper's item, tuned to mode 1): one cluster of
        // M + 1 states whose M - 1 relative modes share one frequency
        const int m = argc > 3 ? std::atoi(argv[3]) : 10, n = argc > 4 ? std::atoi(argv[4]) : 20;
        const std::vector<Equipment> items(m, Equipment::tuned(beam, 1, 0.01, 30.0, 0.0, 0.001));
        const System s(beam, items, n);
        EnvelopeOptions o;
        o.bound = false;
        double sum = 0.0;
        for (int k = 0; k < calls; ++k) sum += envelope_peak(s, bench::pulse(), o)[0];
        std::printf("same m=%d n=%d: %d calls, mean %.9g\n", m, n, calls, sum / calls);
        return 0;
    }
    // one item at L/4 tuned to mode 1, gamma = 0.01, damping ratio 0.02 (bench/run.py's case)
    const System s(beam, {Equipment::tuned(beam, 1, 0.01, 30.0, 0.0, 0.02)}, 20,
                   what == "setupd" ? 0.02 : 0.0);
    const ImpactLoad load = ImpactLoad::rectangular(1.0, 0.05, 90.0);
    if (what == "setup" || what == "setupd") {
        std::size_t n = 0;
        for (int k = 0; k < calls; ++k) n += ExactPropagator(s, load).modal_setup().size();
        std::printf("%s: %d constructions (%zu)\n", what.c_str(), calls, n);
        return 0;
    }
    double sum = 0.0;
    for (int k = 0; k < calls; ++k) {
        if (what == "sec4") {
            sum += spectrum_peak(s, load, kDefaultTuningThreshold)[0];
        } else if (what == "envb") {
            const auto r = peak_estimate(s, load, "envelope");
            sum += std::get<std::vector<EnvelopeEstimate>>(r.result)[0].bound;
        } else {
            sum += peak_response(s, load, what == "spec" ? "spectrum" : "envelope").result.peaks[0];
        }
    }
    std::printf("%s: %d calls, mean %.9g\n", what.c_str(), calls, sum / calls);
    return 0;
}
