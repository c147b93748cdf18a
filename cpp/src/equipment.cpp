#include "beamequip/equipment.hpp"

#include <cmath>

#include "beamequip/validate.hpp"

namespace beamequip {

Equipment::Equipment(double mass, double stiffness, double damping, Point x)
    : m_mass(mass), m_stiffness(stiffness), m_damping(damping), m_x(std::move(x)) {
    require_positive("mass", mass);
    require_positive("stiffness", stiffness);
    require_non_negative("damping", damping);
    require_point("x", m_x);
}

Equipment Equipment::tuned(const Structure& structure, int mode, double mass_ratio,
                           const Point& x, double detuning, double damping_ratio) {
    if (mode < 1) fail("mode", ">= 1", static_cast<double>(mode));
    if (mode > structure.mode_count()) {
        fail("mode",
             "<= " + std::to_string(structure.mode_count()) + " (the modes the structure has)",
             static_cast<double>(mode));
    }
    require_positive("mass_ratio", mass_ratio);
    structure.check_point("x", x);
    require_finite("detuning", detuning);
    if (std::abs(detuning) >= 2.0) fail("detuning", "in (-2, 2)", detuning);
    require_non_negative("damping_ratio", damping_ratio);
    // At a node the item does not couple to the mode: gamma = 0 for every mass.
    const double phi = structure.mode_shape(mode, x);
    if (structure.is_node_value(mode, phi)) {
        const std::string where = "away from the nodes of mode " + std::to_string(mode);
        if (x.is_named()) fail("x", where, x.to_string());
        fail("x", where, x.coordinate());
    }
    const double mass = structure.tuned_mass(mode, x, mass_ratio);  // gamma = m phi_l(x)^2
    const double omega = structure.frequency(mode) * (2.0 + detuning) / (2.0 - detuning);
    return Equipment(mass, mass * omega * omega, 2.0 * damping_ratio * mass * omega, x);
}

Equipment Equipment::from_frequency(double mass, double omega, double damping_ratio, Point x) {
    require_positive("mass", mass);
    require_positive("omega", omega);
    require_non_negative("damping_ratio", damping_ratio);
    return Equipment(mass, mass * omega * omega, 2.0 * damping_ratio * mass * omega, std::move(x));
}

double Equipment::frequency() const { return std::sqrt(m_stiffness / m_mass); }

double Equipment::damping_ratio() const {
    // sqrt(k m), but sqrt(k) sqrt(m) where the product under- or overflows (tiny/huge items)
    const double km = m_stiffness * m_mass;
    const double root = km > 0.0 && std::isfinite(km) ? std::sqrt(km)
                                                      : std::sqrt(m_stiffness) * std::sqrt(m_mass);
    return m_damping / (2.0 * root);
}

}  // namespace beamequip
