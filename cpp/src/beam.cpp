#include "beamequip/beam.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "beamequip/validate.hpp"

namespace beamequip {

namespace {

// 1/cosh z and tanh z for z > 0 without overflow.
double sech(double z) {
    const double e = std::exp(-z);
    return 2.0 * e / (1.0 + e * e);
}

// The characteristic equation of a support case clamped at x = 0, f(z) = 0 at z = beta L, in
// a form bounded for every z (cosh z divided out), and its derivative:
//   clamped-clamped  cos z cosh z = 1   ->  f = cos z - sech z
//   clamped-free     cos z cosh z = -1  ->  f = cos z + sech z
//   clamped-pinned   tan z = tanh z     ->  f = sin z - cos z tanh z
// Near a root |f'| is about 1, so the root is as accurate as f: to machine precision.
void characteristic(Supports s, double z, double& f, double& df) {
    const double c = std::cos(z), sn = std::sin(z), h = sech(z), t = std::tanh(z);
    switch (s) {
        case Supports::ClampedClamped:
            f = c - h;
            df = -sn + h * t;
            return;
        case Supports::ClampedFree:
            f = c + h;
            df = -sn - h * t;
            return;
        default:  // ClampedPinned
            f = sn - c * t;
            df = c + sn * t - c * h * h;
            return;
    }
}

// beta_i L of a support case clamped at x = 0: Newton's method from the asymptotic root
// (i + 1/2) pi, (i - 1/2) pi, (i + 1/4) pi, which is within e^{-z} of it (the first
// cantilever root, 1.875 from 1.571, needs five steps).
double clamped_root(Supports s, int i) {
    const double offset = s == Supports::ClampedClamped ? 0.5
                          : s == Supports::ClampedFree  ? -0.5
                                                        : 0.25;
    double z = (i + offset) * kPi;
    for (int k = 0; k < 100; ++k) {
        double f = 0.0, df = 0.0;
        characteristic(s, z, f, df);
        const double dz = f / df;
        z -= dz;
        if (std::abs(dz) <= 4.0 * std::numeric_limits<double>::epsilon() * z) break;
    }
    return z;
}

// The constants of mode i of a beam clamped at x = 0, for
//   phi(x) (rhoA L)^{1/2} = a e^{-beta x} + b e^{-beta (L - x)} - cos(beta x) + sigma sin(beta x),
// the decaying-exponential form of cosh - cos - sigma (sinh - sin) (a = (1 + sigma)/2,
// b = (1 - sigma) e^{beta L}/2), with sigma and b written in E = e^{-z}, z = beta L
// (docs/derivation.md, Part V §2):
//   clamped-clamped, clamped-pinned  sigma = (cosh z - cos z)/(sinh z - sin z)
//                                          = (1 + E^2 - 2 E cos z)/(1 - E^2 - 2 E sin z),
//                                    (1 - sigma) e^z = 2 (cos z - sin z - E)/(1 - E^2 - 2 E sin z)
//   clamped-free                     sigma = (sinh z - sin z)/(cosh z + cos z)
//                                          = (1 - E^2 - 2 E sin z)/(1 + E^2 + 2 E cos z),
//                                    (1 - sigma) e^z = 2 (E + cos z + sin z)/(1 + E^2 + 2 E cos z)
struct ClampedMode {
    double z, sigma, a, b;
    double mirror;  // clamped-clamped: phi(L - x) = mirror phi(x), (-1)^(i+1); otherwise 0
    // clamped-pinned: (rhoA L)^{1/2} phi = pinned_sin sin t + pinned_sinh sinh t about the
    // pinned end, t = beta (L - x); otherwise 0
    double pinned_sin, pinned_sinh;
};

ClampedMode clamped_mode(Supports s, int i) {
    ClampedMode m{};
    m.z = clamped_root(s, i);
    const double E = std::exp(-m.z), c = std::cos(m.z), sn = std::sin(m.z);
    double one_minus_sigma_ez = 0.0;
    if (s == Supports::ClampedFree) {
        const double D = 1.0 + E * E + 2.0 * E * c;
        m.sigma = (1.0 - E * E - 2.0 * E * sn) / D;
        one_minus_sigma_ez = 2.0 * (E + c + sn) / D;
    } else {
        const double D = 1.0 - E * E - 2.0 * E * sn;
        m.sigma = (1.0 + E * E - 2.0 * E * c) / D;
        one_minus_sigma_ez = 2.0 * (c - sn - E) / D;
    }
    m.a = 0.5 * (1.0 + m.sigma);
    m.b = 0.5 * one_minus_sigma_ez;
    m.mirror = s == Supports::ClampedClamped ? (i % 2 == 1 ? 1.0 : -1.0) : 0.0;
    if (s == Supports::ClampedPinned) {
        // the exponential form with x = L - xi_L, cos(z - t) and sin(z - t) expanded: the
        // cos t and cosh t parts vanish by the pinned end's conditions (sigma sin z = cos z,
        // a e^{-z} = -b), which leaves -(sin z + sigma cos z) sin t - 2 b sinh t
        m.pinned_sin = -(sn + m.sigma * c);
        m.pinned_sinh = -2.0 * m.b;
    }
    return m;
}

// cosh t - cos t - sigma (sinh t - sin t) by its series, for t = beta x <= kNearClampedEnd
// (constants.hpp) of a clamped end, where the exponential form below cancels
double near_clamped_end(double sigma, double t) {
    const double t2 = t * t, t4 = t2 * t2;
    // (cosh t - cos t) / (2 t^2) and (sinh t - sin t) / (2 t^3)
    double cosh_cos = 0.0, sinh_sin = 0.0;
    // the terms 1/(4k+2)! and 1/(4k+3)!, k = 4 down to 0 (Horner in t^4)
    constexpr double even[5] = {1.0 / 2.0, 1.0 / 720.0, 1.0 / 3628800.0, 1.0 / 87178291200.0,
                                1.0 / 6402373705728000.0};
    constexpr double odd[5] = {1.0 / 6.0, 1.0 / 5040.0, 1.0 / 39916800.0, 1.0 / 1307674368000.0,
                               1.0 / 121645100408832000.0};
    for (int k = 4; k >= 0; --k) {
        cosh_cos = cosh_cos * t4 + even[k];
        sinh_sin = sinh_sin * t4 + odd[k];
    }
    return 2.0 * t2 * (cosh_cos - sigma * t * sinh_sin);
}

// (rhoA L)^{1/2} phi(x) of a clamped mode at xi = x / L in [0, 1], xi_far = (L - x) / L (formed
// from L - x, which is exact for x >= L/2, so that it keeps its digits next to x = L).
double clamped_value(const ClampedMode& m, double xi, double xi_far) {
    const double bx = m.z * xi;
    if (bx <= kNearClampedEnd) return near_clamped_end(m.sigma, bx);
    if (m.mirror != 0.0 && m.z * xi_far <= kNearClampedEnd) {
        return m.mirror * near_clamped_end(m.sigma, m.z * xi_far);
    }
    if (m.pinned_sin != 0.0 && m.z * xi_far <= kNearPinnedEnd) {
        const double t = m.z * xi_far;
        return m.pinned_sin * std::sin(t) + m.pinned_sinh * std::sinh(t);
    }
    return m.a * std::exp(-bx) + m.b * std::exp(-(m.z - bx)) - std::cos(bx) +
           m.sigma * std::sin(bx);
}

// sin(i pi x / L) of a pinned-pinned beam from the nearer end: for x > L/2 as
// (-1)^(i+1) sin(i pi (L - x) / L), L - x being exact there, so that phi keeps its digits next
// to x = L as next to x = 0 (the direct form holds it to eps L / (L - x) relative only).
double pinned_sine(int i, double x, double L) {
    if (!(x > 0.5 * L)) return std::sin(i * kPi * x / L);
    const double s = std::sin(i * kPi * (L - x) / L);
    return i % 2 == 1 ? s : -s;
}

}  // namespace

std::string supports_name(Supports s) { return supports_names()[static_cast<int>(s)]; }

const std::vector<std::string>& supports_names() {
    static const std::vector<std::string> names{"pinned-pinned", "clamped-clamped",
                                                "clamped-pinned", "clamped-free"};
    return names;
}

Supports supports_from_name(const std::string& name) {
    const auto& names = supports_names();
    for (std::size_t k = 0; k < names.size(); ++k) {
        if (names[k] == name) return static_cast<Supports>(k);
    }
    std::string listed;
    for (const auto& v : names) listed += (listed.empty() ? "'" : ", '") + v + "'";
    fail("supports", "one of " + listed, "'" + name + "'");
}

Beam::Beam(double EI, double rhoA, double L, const std::string& supports)
    : Beam(EI, rhoA, L, supports_from_name(supports)) {}

Beam::Beam(double EI, double rhoA, double L, Supports supports)
    : m_EI(EI), m_rhoA(rhoA), m_L(L), m_amp(0.0), m_supports(supports) {
    require_positive("EI", EI);
    require_positive("rhoA", rhoA);
    require_positive("L", L);
    // Every derived quantity must be a finite positive number too (no overflow to inf or
    // underflow to 0 downstream).
    const double w1 = frequency(1), amp = std::sqrt(2.0 / (rhoA * L));
    m_amp = amp;
    if (!(std::isfinite(w1) && w1 > 0.0 && std::isfinite(amp) && amp > 0.0)) {
        const std::string omega1 = supports == Supports::PinnedPinned
                                       ? "Omega_1 = (pi/L)^2 sqrt(EI/rhoA)"
                                       : "Omega_1 = (beta_1 L/L)^2 sqrt(EI/rhoA)";
        fail("EI", "such that " + omega1 + " and sqrt(2/(rhoA L)) are positive and finite (got "
                   "Omega_1 = " + format_value(w1) + ")",
             EI);
    }
}

double Beam::root(int i) const {
    require_mode("i", i);
    return m_supports == Supports::PinnedPinned ? i * kPi : clamped_root(m_supports, i);
}

double Beam::frequency(int i) const {
    require_mode("i", i);
    const double k = (m_supports == Supports::PinnedPinned ? i * kPi
                                                           : clamped_root(m_supports, i)) /
                     m_L;
    return k * k * std::sqrt(m_EI / m_rhoA);
}

Eigen::VectorXd Beam::frequencies(int n) const {
    require_mode("n", n);
    Eigen::VectorXd w(n);
    for (int i = 0; i < n; ++i) w[i] = frequency(i + 1);
    return w;
}

double Beam::coordinate(const char* name, const Point& p) const {
    check_point(name, p);
    return p.coordinate();
}

void Beam::check_point(const std::string& name, const Point& p, int item) const {
    // the message is built only when the check fails (the check runs on every analysis call)
    const auto range = [&] { return "in [0, L] = [0, " + format_value(m_L) + "]"; };
    if (p.is_named()) {
        fail_item(item, name, "a coordinate " + range() + " (a named point needs a ModalStructure)",
                  p.to_string());
    }
    const double x = p.coordinate();
    if (!std::isfinite(x) || x < 0.0 || x > m_L) fail_item(item, name, range(), x);
}

double Beam::mode_shape(int i, const Point& p) const {
    require_mode("i", i);
    const double x = coordinate("x", p);
    if (m_supports == Supports::PinnedPinned) return m_amp * pinned_sine(i, x, m_L);
    return clamped_value(clamped_mode(m_supports, i), x / m_L, (m_L - x) / m_L) /
           std::sqrt(m_rhoA * m_L);
}

Eigen::VectorXd Beam::mode_shapes(int n, const Point& p) const {
    Eigen::VectorXd phi;
    mode_shapes_into(n, p, phi);
    return phi;
}

void Beam::mode_shapes_into(int n, const Point& p, Eigen::VectorXd& phi) const {
    require_mode("n", n);
    const double x = coordinate("x", p);
    phi.resize(n);
    if (m_supports == Supports::PinnedPinned) {
        for (int i = 0; i < n; ++i) phi[i] = m_amp * pinned_sine(i + 1, x, m_L);
        return;
    }
    const double scale = 1.0 / std::sqrt(m_rhoA * m_L), xi = x / m_L, xi_far = (m_L - x) / m_L;
    for (int i = 0; i < n; ++i) {
        phi[i] = scale * clamped_value(clamped_mode(m_supports, i + 1), xi, xi_far);
    }
}

std::vector<double> Beam::nodes(int i) const {
    require_mode("i", i);
    std::vector<double> out;
    if (m_supports == Supports::PinnedPinned) {
        for (int k = 0; k <= i; ++k) out.push_back(k * m_L / i);  // sin(k pi) = 0
        return out;
    }
    // the clamped end, the interior zeros (sign changes on a grid of 8 points per half-wave,
    // then bisection to adjacent doubles), and a clamped or pinned far end
    const ClampedMode m = clamped_mode(m_supports, i);
    out.push_back(0.0);
    const int cells = 8 * (i + 1);
    double lo = 0.0, f_lo = 0.0;
    for (int k = 1; k < cells; ++k) {
        const double xi = static_cast<double>(k) / cells, f = clamped_value(m, xi, 1.0 - xi);
        if (f == 0.0) out.push_back(xi * m_L);  // a zero on the grid itself
        if (k > 1 && ((f_lo < 0.0 && f > 0.0) || (f_lo > 0.0 && f < 0.0))) {
            double a = lo, b = xi, fa = f_lo;
            for (int it = 0; it < 200; ++it) {
                const double mid = 0.5 * (a + b);
                if (mid <= a || mid >= b) break;
                const double fm = clamped_value(m, mid, 1.0 - mid);
                if (fm == 0.0) {
                    a = b = mid;
                    break;
                }
                if ((fm < 0.0) == (fa < 0.0)) {
                    a = mid;
                    fa = fm;
                } else {
                    b = mid;
                }
            }
            out.push_back(0.5 * (a + b) * m_L);
        }
        lo = xi;
        f_lo = f;
    }
    if (m_supports != Supports::ClampedFree) out.push_back(m_L);
    return out;
}

double Beam::tuned_mass(int l, const Point& x, double mass_ratio) const {
    if (m_supports != Supports::PinnedPinned) return Structure::tuned_mass(l, x, mass_ratio);
    const double s = pinned_sine(l, coordinate("x", x), m_L);
    return mass_ratio * m_rhoA * m_L / (2.0 * s * s);
}

std::shared_ptr<const Structure> Beam::clone() const { return std::make_shared<Beam>(*this); }

std::string Beam::units_hint() const {
    return "EI, rhoA and L must be in one consistent system, e.g. N*m^2, kg/m and m, or "
           "lb*in^2, lb*s^2/in^2 and in";
}

}  // namespace beamequip
