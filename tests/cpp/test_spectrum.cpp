// Response spectrum of a sampled record: threads share the oscillators and change nothing;
// the cheap test never drops an extremum (against every piece searched, via oscillator_peaks
// on a load whose pieces all differ in length and so take the untabled path).
#include <gtest/gtest.h>

#include <cmath>

#include "beamequip/spectrum.hpp"

using namespace beamequip;

namespace {
// A white-noise-like record on a uniform grid from a fixed LCG (uniforms summed).
ImpactLoad noise_record(int n, double dt) {
    Eigen::VectorXd t(n), p(n);
    unsigned long long seed = 7;
    for (int k = 0; k < n; ++k) {
        t[k] = k * dt;
        double s = -3.0;
        for (int j = 0; j < 6; ++j) {
            seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
            s += static_cast<double>(seed >> 11) * 0x1.0p-53;
        }
        p[k] = s;
    }
    return ImpactLoad::sampled(t, p, 0.0);
}
}  // namespace

TEST(Spectrum, ThreadsShareOscillatorsAndChangeNothing) {
    const ImpactLoad load = noise_record(3000, 1e-3);
    Eigen::VectorXd w(37);
    for (int j = 0; j < w.size(); ++j) w[j] = 0.6 * std::pow(5000.0, j / 36.0);
    const ResponseSpectrum one = response_spectrum(load, w, 0.05, false, 1);
    for (int threads : {0, 2, 5}) {
        const ResponseSpectrum many = response_spectrum(load, w, 0.05, false, threads);
        for (Eigen::Index j = 0; j < w.size(); ++j) {
            EXPECT_EQ(many.SD[j], one.SD[j]) << threads << " " << j;
            EXPECT_EQ(many.SV[j], one.SV[j]) << threads << " " << j;
        }
    }
    EXPECT_THROW(response_spectrum(load, w, 0.05, false, -1), std::invalid_argument);
}

TEST(Spectrum, TabledRecordEqualsItsPiecesOneByOne) {
    // The same record with every third sample time moved up by 0-10 ulp: more distinct piece
    // lengths than PreparedLoad tables, so each piece is solved by its own closed form. The
    // two paths agree to the effect of the nudge (<= 10 ulp of t = 2 s against h = 1e-3 s:
    // ~4e-12 relative) and the closed form's own loss ~eps/(w h)^2 (w h >= 6e-3 here:
    // ~6e-12 per piece): 1e-9 relative.
    const ImpactLoad load = noise_record(2000, 1e-3);
    Eigen::VectorXd t = load.times();
    for (Eigen::Index k = 1; k + 1 < t.size(); k += 3) {
        for (Eigen::Index j = 0; j < k % 11; ++j) t[k] = std::nextafter(t[k], 10.0);
    }
    const ImpactLoad nudged = ImpactLoad::sampled(t, load.values(), 0.0);
    EXPECT_FALSE(PreparedLoad(load).steps().empty());
    EXPECT_TRUE(PreparedLoad(nudged).steps().empty());
    for (double w : {6.0, 60.0, 600.0, 4000.0}) {
        for (double xi : {0.0, 0.05}) {
            const OscillatorPeaks a = oscillator_peaks(load, w, xi);
            const OscillatorPeaks b = oscillator_peaks(nudged, w, xi);
            EXPECT_NEAR(a.displacement, b.displacement, 1e-9 * b.displacement) << w << " " << xi;
            EXPECT_NEAR(a.velocity, b.velocity, 1e-9 * b.velocity) << w << " " << xi;
        }
    }
}
