#include "beamequip/structure.hpp"

#include <algorithm>
#include <cmath>

#include "beamequip/validate.hpp"

namespace beamequip {

std::string Point::to_string() const { return m_named ? "'" + m_name + "'" : format_value(m_x); }

void Structure::require_mode(const char* name, int i) const {
    if (i < 1) fail(name, ">= 1", static_cast<double>(i));
    const int n = mode_count();
    if (i > n) {
        fail(name, "<= " + std::to_string(n) + " (the modes the structure has)",
             static_cast<double>(i));
    }
}

Eigen::VectorXd Structure::frequencies(int n) const {
    require_mode("n", n);
    Eigen::VectorXd w(n);
    for (int i = 0; i < n; ++i) w[i] = frequency(i + 1);
    return w;
}

void Structure::mode_shapes_into(int n, const Point& p, Eigen::VectorXd& out) const {
    out = mode_shapes(n, p);
}

std::optional<Eigen::VectorXd> Structure::damping_ratios(int /*n*/) const {
    return std::nullopt;
}

std::string Structure::units_hint() const {
    return "the frequencies must be in rad/s and the mode shapes mass-normalized in the items' "
           "mass unit";
}

double Structure::tuned_mass(int l, const Point& p, double mass_ratio) const {
    const double phi = mode_shape(l, p);
    return mass_ratio / (phi * phi);
}

int Structure::modes_below(double omega) const {
    // frequencies ascend in i: the largest i with Omega_i < omega by bisection on [0, top]
    const int top = std::min(mode_count(), kMaxModes);
    if (!(omega > frequency(1))) return 0;
    if (frequency(top) < omega) return top;
    int lo = 1, hi = top;  // Omega_lo < omega <= Omega_hi
    while (hi - lo > 1) {
        const int mid = lo + (hi - lo) / 2;
        if (frequency(mid) < omega) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    return lo;
}

int Structure::nearest_mode(double omega) const {
    require_positive("omega", omega);
    const int below = modes_below(omega);
    if (below == 0) return 1;
    const int top = std::min(mode_count(), kMaxModes);
    if (below >= top) {
        if (mode_count() > kMaxModes) {
            fail("omega", "within the first " + std::to_string(kMaxModes) + " modes", omega);
        }
        return top;
    }
    // Omega_below < omega <= Omega_{below + 1}
    return omega - frequency(below) <= frequency(below + 1) - omega ? below : below + 1;
}

}  // namespace beamequip
