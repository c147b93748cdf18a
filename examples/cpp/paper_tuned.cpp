// The paper's tuned case (§5): one item at L/4 tuned to beam mode 1, a 0.05 s rectangular
// pulse at 3L/4. Prints the exact modes, the Newmark peak and the exact peak of the item.
#include <beamequip/modal.hpp>
#include <beamequip/newmark.hpp>
#include <beamequip/propagator.hpp>

#include <cstdio>

int main() {
    using namespace beamequip;
    const Beam beam(1.728e10, 0.3729, 120.0);  // lb in^2, lb s^2/in^2, in
    const ImpactLoad pulse = ImpactLoad::rectangular(1.0, 0.05, 90.0);  // 1 lb, 0.05 s, 3L/4
    std::printf("%8s %10s %10s %14s %14s\n", "gamma", "omega_1", "omega_2", "Newmark peak",
                "exact peak");
    for (double gamma : {0.001, 0.01, 0.1}) {
        const System system(beam, {Equipment::tuned(beam, 1, gamma, 30.0, 0.0, 0.001)}, 20);
        const ModalResult modes = exact_modes(system);
        NewmarkOptions options;
        options.dt = 1e-4;
        options.t_end = default_t_end(system, pulse);
        const double newmark = newmark_peak(system, pulse, options)[0];
        const double exact = exact_peak(system, pulse, options.dt, options.t_end)[0];
        std::printf("%8.3g %10.3f %10.3f %14.6e %14.6e\n", gamma, modes.frequencies[0],
                    modes.frequencies[1], newmark, exact);
    }
    return 0;
}
