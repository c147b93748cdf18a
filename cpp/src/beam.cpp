#include "beamequip/beam.hpp"

#include <algorithm>
#include <cmath>

#include "beamequip/validate.hpp"

namespace beamequip {

namespace {
void require_mode(const char* name, int i) {
    if (i < 1) fail(name, ">= 1", static_cast<double>(i));
}
}  // namespace

Beam::Beam(double EI, double rhoA, double L) : m_EI(EI), m_rhoA(rhoA), m_L(L), m_amp(0.0) {
    require_positive("EI", EI);
    require_positive("rhoA", rhoA);
    require_positive("L", L);
    // Every derived quantity must be a finite positive number too (no overflow to inf or
    // underflow to 0 downstream).
    const double w1 = frequency(1), amp = std::sqrt(2.0 / (rhoA * L));
    m_amp = amp;
    if (!(std::isfinite(w1) && w1 > 0.0 && std::isfinite(amp) && amp > 0.0)) {
        fail("EI", "such that Omega_1 = (pi/L)^2 sqrt(EI/rhoA) and sqrt(2/(rhoA L)) are positive "
                   "and finite (got Omega_1 = " + format_value(w1) + ")",
             EI);
    }
}

double Beam::frequency(int i) const {
    require_mode("i", i);
    const double k = i * kPi / m_L;
    return k * k * std::sqrt(m_EI / m_rhoA);
}

Eigen::VectorXd Beam::frequencies(int n) const {
    require_mode("n", n);
    Eigen::VectorXd w(n);
    for (int i = 0; i < n; ++i) w[i] = frequency(i + 1);
    return w;
}

int Beam::nearest_mode(double omega) const {
    require_positive("omega", omega);
    const double c = std::max(1.0, std::round(std::sqrt(omega / frequency(1))));
    if (!(c < 1e8)) fail("omega", "within the first 1e8 beam modes", omega);
    int best = static_cast<int>(c);
    for (const int i : {best - 1, best + 1}) {
        if (i >= 1 && std::abs(omega - frequency(i)) < std::abs(omega - frequency(best))) best = i;
    }
    return best;
}

double Beam::mode_shape(int i, double x) const {
    require_mode("i", i);
    require_in_beam("x", x, m_L);
    return m_amp * std::sin(i * kPi * x / m_L);
}

Eigen::VectorXd Beam::mode_shapes(int n, double x) const {
    require_mode("n", n);
    require_in_beam("x", x, m_L);
    Eigen::VectorXd phi(n);
    for (int i = 0; i < n; ++i) phi[i] = m_amp * std::sin((i + 1) * kPi * x / m_L);
    return phi;
}

}  // namespace beamequip
