#pragma once
// The paper's numerical example (§5.2) for the C++ tests, defined once: the beam, the item at
// L/4 tuned to a beam mode, the 0.05 s rectangular pulse at 3L/4 (consistent imperial units:
// lb, in, s; Omega_1 = 147.54 rad/s, docs/derivation.md (Part I) §7).
#include "beamequip/beam.hpp"
#include "beamequip/constants.hpp"
#include "beamequip/equipment.hpp"
#include "beamequip/load.hpp"
#include "beamequip/system.hpp"

namespace paper {

inline constexpr double kEI = 1.728e10;        // [lb in^2]
inline constexpr double kRhoA = 0.3729;        // [lb s^2 / in^2]
inline constexpr double kL = 120.0;            // [in]
inline constexpr double kXe = kL / 4;          // the item (Table 1, Figs. 3-4)
inline constexpr double kXp = 3 * kL / 4;      // the load
inline constexpr double kDuration = 0.05;      // the pulse [s]
inline constexpr double kDampingRatio = 0.001; // the item's xi of Figs. 3a-c
using beamequip::kPi;

inline beamequip::Beam beam() { return beamequip::Beam(kEI, kRhoA, kL); }

/// The pulse of amplitude [lb] at x (default 3L/4), lasting `duration` [s].
inline beamequip::ImpactLoad pulse(double amplitude = 1.0, double duration = kDuration,
                                   double x = kXp) {
    return beamequip::ImpactLoad::rectangular(amplitude, duration, x);
}

/// One item tuned to beam `mode` with mass ratio gamma, detuning alpha, damping ratio xi at x.
inline beamequip::Equipment item(double gamma = 0.01, double alpha = 0.0,
                                 double xi = kDampingRatio, int mode = 1, double x = kXe) {
    return beamequip::Equipment::tuned(beam(), mode, gamma, x, alpha, xi);
}

/// The beam with that one item in n_modes modes.
inline beamequip::System system(double gamma = 0.01, double alpha = 0.0,
                                double xi = kDampingRatio, int n_modes = 10, int mode = 1,
                                double x = kXe) {
    return beamequip::System(beam(), {item(gamma, alpha, xi, mode, x)}, n_modes);
}

}  // namespace paper
