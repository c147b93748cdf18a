#include "beamequip/load.hpp"

#include <algorithm>
#include <cmath>

#include "beamequip/constants.hpp"
#include "beamequip/validate.hpp"

namespace beamequip {

ImpactLoad::ImpactLoad(Eigen::VectorXd times, Eigen::VectorXd values, Point x, std::string kind)
    : m_t(std::move(times)), m_p(std::move(values)), m_x(std::move(x)), m_kind(std::move(kind)) {
    if (m_t.size() != m_p.size()) {
        fail("p", "of the same length as t (" + std::to_string(m_t.size()) + ")",
             static_cast<double>(m_p.size()));
    }
    if (m_t.size() < 2) fail("t", "of length >= 2", static_cast<double>(m_t.size()));
    for (Eigen::Index k = 0; k < m_t.size(); ++k) {
        require_finite("t[" + std::to_string(k) + "]", m_t[k]);
        require_finite("p[" + std::to_string(k) + "]", m_p[k]);
        if (k > 0 && !(m_t[k] > m_t[k - 1])) {
            fail("t", "strictly increasing (t[" + std::to_string(k) +
                          "] = " + format_value(m_t[k]) + " after " +
                              format_value(m_t[k - 1]) + ")",
                 m_t[k]);
        }
    }
    require_non_negative("t[0]", m_t[0]);
    require_point("x", m_x);
}

ImpactLoad ImpactLoad::rectangular(double amplitude, double duration, const Point& x) {
    require_finite("amplitude", amplitude);
    require_positive("duration", duration);
    Eigen::VectorXd t(2), p(2);
    t << 0.0, duration;
    p << amplitude, amplitude;
    return ImpactLoad(t, p, x, "rectangular");
}

ImpactLoad ImpactLoad::half_sine(double amplitude, double duration, const Point& x,
                                 int n_segments) {
    require_finite("amplitude", amplitude);
    require_positive("duration", duration);
    // one segment joins sin 0 = 0 to sin pi = 0: the zero load, every peak 0
    if (n_segments < 2) {
        fail("n_segments", ">= 2 (one segment is the zero load)", static_cast<double>(n_segments));
    }
    Eigen::VectorXd t(n_segments + 1), p(n_segments + 1);
    for (int k = 0; k <= n_segments; ++k) {
        t[k] = duration * k / n_segments;
        p[k] = amplitude * std::sin(kPi * k / n_segments);
    }
    p[n_segments] = 0.0;  // sin(pi) is 1e-16, not 0: keep the end exact
    return ImpactLoad(t, p, x, "half_sine");
}

ImpactLoad ImpactLoad::triangular(double amplitude, double duration, const Point& x) {
    require_finite("amplitude", amplitude);
    require_positive("duration", duration);
    Eigen::VectorXd t(3), p(3);
    t << 0.0, 0.5 * duration, duration;
    p << 0.0, amplitude, 0.0;
    return ImpactLoad(t, p, x, "triangular");
}

ImpactLoad ImpactLoad::sampled(const Eigen::VectorXd& times, const Eigen::VectorXd& values,
                               const Point& x) {
    return ImpactLoad(times, values, x, "sampled");
}

double ImpactLoad::evaluate(double t) const {
    require_finite("t", t);
    const Eigen::Index n = m_t.size();
    if (!(t >= m_t[0]) || t > m_t[n - 1]) return 0.0;
    if (t == m_t[n - 1]) return m_p[n - 1];
    // First knot strictly after t: t lies in [t_{k-1}, t_k).
    const double* begin = m_t.data();
    const Eigen::Index k = std::upper_bound(begin, begin + n, t) - begin;
    const double s = (t - m_t[k - 1]) / (m_t[k] - m_t[k - 1]);
    return m_p[k - 1] + s * (m_p[k] - m_p[k - 1]);
}

void ImpactLoad::moments(double a, double b, double& i0, double& i1) const {
    i0 = 0.0;
    i1 = 0.0;
    const Eigen::Index n = m_t.size();
    if (b <= m_t[0] || a >= m_t[n - 1]) return;
    // Segments [t_{k-1}, t_k] that meet (a, b).
    const double* begin = m_t.data();
    Eigen::Index k = std::upper_bound(begin, begin + n, a) - begin;
    if (k < 1) k = 1;
    for (; k < n && m_t[k - 1] < b; ++k) {
        const double t0 = m_t[k - 1], t1 = m_t[k];
        const double c = std::max(a, t0), d = std::min(b, t1);
        if (d <= c) continue;
        const double slope = (m_p[k] - m_p[k - 1]) / (t1 - t0);
        const double pc = m_p[k - 1] + slope * (c - t0);
        const double pd = m_p[k - 1] + slope * (d - t0);
        const double h = d - c, tc = c - a, td = d - a;
        i0 += 0.5 * h * (pc + pd);
        // Exact for a linear p times the linear weight (t - a).
        i1 += h * (pc * (2.0 * tc + td) + pd * (tc + 2.0 * td)) / 6.0;
    }
}

double ImpactLoad::impulse(double a, double b) const {
    double i0, i1;
    moments(a, b, i0, i1);
    return i0;
}

std::pair<double, double> ImpactLoad::step_moments(double a, double b) const {
    require_finite("a", a);
    require_finite("b", b);
    if (!(b > a)) fail("b", "> a (" + format_value(a) + ")", b);
    double i0, i1;
    moments(a, b, i0, i1);
    const double h = b - a;
    const double f1 = 6.0 * i1 / (h * h) - 2.0 * i0 / h;
    const double f0 = 4.0 * i0 / h - 6.0 * i1 / (h * h);
    return {f0, f1};
}

}  // namespace beamequip
