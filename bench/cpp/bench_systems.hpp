#pragma once
// The systems and the load of the C++ benchmarks (bench_core.cpp) and of the instruction-count
// driver (envelope_profile.cpp): one definition, so that both measure the same cases.
#include <cmath>
#include <vector>

#include "beamequip/beam.hpp"
#include "beamequip/load.hpp"
#include "beamequip/system.hpp"

namespace beamequip::bench {

/// The paper's beam (§5.2): EI [lb·in²], ρA [lb·s²/in²], L [in].
inline Beam paper_beam() { return Beam(1.728e10, 0.3729, 120.0); }

/// m items, item r tuned to beam mode r + 1 at one of its antinodes (gamma 0.001 but for item
/// 0: the pairs stay disjoint); item 0 is the paper's item at L/4 tuned to mode 1, gamma 0.01;
/// damping ratio 0.001 each; n beam modes.
inline System make_system(int m, int n) {
    const Beam b = paper_beam();
    std::vector<Equipment> items;
    for (int r = 0; r < m; ++r) {
        const int k = r + 1, j = k / 3;
        const double x = r == 0 ? b.L() / 4 : b.L() * (2 * j + 1) / (2.0 * k);
        items.push_back(Equipment::tuned(b, k, r == 0 ? 0.01 : 0.001, x, 0.0, 0.001));
    }
    return System(b, items, n);
}

/// m detuned items in one frequency band (the band family of the scaling in items): item r at
/// 0.5 x 10^{r/(m-1)} Omega_1 (log-spaced over 0.5 to 5 Omega_1; 0.5 Omega_1 for m = 1), mass
/// 1 % of the beam's shared among the items, damping ratio 0.02, at x = L (0.1 + 0.8 frac(0.618 r));
/// n beam modes. From m = 2 on the band's ends stay where they are: more items add no faster
/// item, unlike make_system, whose item r is (r + 1)² times faster than item 0 (its search
/// spans as many more periods of the pulse).
inline System make_band_system(int m, int n) {
    const Beam b = paper_beam();
    const double Om1 = b.frequencies(1)[0];
    std::vector<Equipment> items;
    for (int r = 0; r < m; ++r) {
        const double w = Om1 * 0.5 * std::pow(10.0, m > 1 ? static_cast<double>(r) / (m - 1) : 0.0);
        const double mass = 0.01 * b.rhoA() * b.L() / m;
        const double frac = 0.618 * r - std::floor(0.618 * r);
        items.emplace_back(mass, mass * w * w, 2.0 * 0.02 * mass * w, b.L() * (0.1 + 0.8 * frac));
    }
    return System(b, items, n);
}

/// The rectangular impact of the benchmarks: 1 lb for 0.05 s at x = 90 in.
inline const ImpactLoad& pulse() {
    static const ImpactLoad load = ImpactLoad::rectangular(1.0, 0.05, 90.0);
    return load;
}

}  // namespace beamequip::bench
