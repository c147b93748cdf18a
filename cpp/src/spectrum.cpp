#include "beamequip/spectrum.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "beamequip/validate.hpp"

namespace beamequip {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Free (homogeneous) motion y(tau) = e^{-s tau} (A cos wd tau + B sin wd tau) written from its
// initial value and rate; gives y, y', y'' in closed form.
struct Damped {
    double sigma, wd, w2;
    double y0, v0;  // y(0), y'(0)
    double value(double t) const {
        const double e = std::exp(-sigma * t), c = std::cos(wd * t), s = std::sin(wd * t);
        return e * (y0 * c + (v0 + sigma * y0) / wd * s);
    }
    double rate(double t) const {
        const double e = std::exp(-sigma * t), c = std::cos(wd * t), s = std::sin(wd * t);
        return e * (v0 * c - (w2 * y0 + sigma * v0) / wd * s);
    }
    double accel(double t) const {
        const double a0 = -2.0 * sigma * v0 - w2 * y0;
        const double e = std::exp(-sigma * t), c = std::cos(wd * t), s = std::sin(wd * t);
        return e * (a0 * c - (w2 * v0 + sigma * a0) / wd * s);
    }
    // Bound on |y| and |y'| over tau >= 0 (e^{-s tau} <= 1, |A cos + B sin| <= hypot(A, B)).
    double value_bound() const { return std::hypot(y0, (v0 + sigma * y0) / wd); }
    double rate_bound() const { return std::hypot(v0, (w2 * y0 + sigma * v0) / wd); }
    // Roots of y'' in (lo, hi): y'' = e^{-s t} (a cos + b sin) = 0 at wd t = phi + pi/2 + n pi.
    template <class F>
    void accel_roots(double lo, double hi, F&& f) const {
        const double a0 = -2.0 * sigma * v0 - w2 * y0;
        const double a = a0, b = -(w2 * v0 + sigma * a0) / wd;
        if (a == 0.0 && b == 0.0) return;
        const double phi = std::atan2(b, a) + 0.5 * kPi;
        double n = std::ceil((wd * lo - phi) / kPi);
        for (;; n += 1.0) {
            const double t = (phi + n * kPi) / wd;
            if (t <= lo) continue;
            if (t >= hi) break;
            f(t);
        }
    }
};

// Root of g = offset + y' on [lo, hi] where g changes sign and is monotone (no root of y''
// inside): Newton steps kept inside the shrinking bracket, bisection otherwise.
double rate_root(const Damped& d, double offset, double lo, double hi) {
    double glo = offset + d.rate(lo);
    double t = 0.5 * (lo + hi);
    for (int it = 0; it < 100; ++it) {
        const double g = offset + d.rate(t);
        if (g == 0.0) return t;
        if ((g < 0.0) == (glo < 0.0)) {
            lo = t;
            glo = g;
        } else {
            hi = t;
        }
        const double dg = d.accel(t);
        double tn = dg != 0.0 ? t - g / dg : 0.5 * (lo + hi);
        if (!(tn > lo && tn < hi)) tn = 0.5 * (lo + hi);
        if (std::abs(tn - t) <= 1e-15 * std::max(1.0, std::abs(t)) || hi - lo <= 4e-16 * hi) {
            return tn;
        }
        t = tn;
    }
    return t;
}

struct Tracker {
    double x = 0.0, v = 0.0;  // running maxima of |x|, |x'|
    void see(double xv, double vv) {
        x = std::max(x, std::abs(xv));
        v = std::max(v, std::abs(vv));
    }
};

// Extrema of x = xp + y and x' = s_over_w2 + y' on (0, h): x' extrema at roots of y'', x extrema
// at the roots of x' (one at most between consecutive roots of y'').
void scan_piece(const Damped& d, double p_a, double slope, double w2, double sigma, double h,
                Tracker& tr) {
    const double off_v = slope / w2;
    auto xp = [&](double t) { return (p_a + slope * t) / w2 - 2.0 * sigma * slope / (w2 * w2); };
    const double pmax = std::max(std::abs(xp(0.0)), std::abs(xp(h)));
    const bool need_x = pmax + d.value_bound() > tr.x;
    const bool need_v = std::abs(off_v) + d.rate_bound() > tr.v;
    if (!need_x && !need_v) return;
    double prev = 0.0;
    double gprev = off_v + d.rate(0.0);
    auto interval = [&](double next) {
        const double gnext = off_v + d.rate(next);
        if (need_x && ((gprev < 0.0) != (gnext < 0.0)) && gprev != 0.0 && gnext != 0.0) {
            const double r = rate_root(d, off_v, prev, next);
            tr.x = std::max(tr.x, std::abs(xp(r) + d.value(r)));
        }
        prev = next;
        gprev = gnext;
    };
    d.accel_roots(0.0, h, [&](double t) {
        if (need_v) tr.v = std::max(tr.v, std::abs(off_v + d.rate(t)));
        interval(t);
    });
    interval(h);
}

}  // namespace

OscillatorPeaks oscillator_peaks(const ImpactLoad& load, double omega, double xi) {
    require_positive("omega", omega);
    require_finite("damping_ratio", xi);
    if (xi < 0.0 || xi >= 1.0) fail("damping_ratio", "in [0, 1)", xi);
    const double w2 = omega * omega, sigma = xi * omega, wd = omega * std::sqrt(1.0 - xi * xi);
    const Eigen::VectorXd& t = load.times();
    const Eigen::VectorXd& p = load.values();
    double x = 0.0, v = 0.0;  // at rest until the first knot
    Tracker tr;
    for (Eigen::Index k = 1; k < t.size(); ++k) {
        const double h = t[k] - t[k - 1];
        const double slope = (p[k] - p[k - 1]) / h;
        // Particular solution of the linear piece p_a + slope tau: xp = (p_a + slope tau)/w^2
        // - 2 xi slope / w^3; the rest is free motion from the remaining initial state.
        const double xp0 = p[k - 1] / w2 - 2.0 * sigma * slope / (w2 * w2);
        const Damped d{sigma, wd, w2, x - xp0, v - slope / w2};
        scan_piece(d, p[k - 1], slope, w2, sigma, h, tr);
        x = xp0 + slope * h / w2 + d.value(h);
        v = slope / w2 + d.rate(h);
        tr.see(x, v);
    }
    // Free vibration after the last knot (the load drops to zero there).
    OscillatorPeaks out;
    const Damped f{sigma, wd, w2, x, v};
    Tracker res;
    res.see(x, v);
    if (xi == 0.0) {
        // Undamped: every extremum reaches the residual amplitude.
        res.x = std::max(res.x, f.value_bound());
        res.v = std::max(res.v, f.rate_bound());
    } else {
        // Extremum amplitudes decay by e^{-sigma pi / wd} from one to the next: the first
        // extremum after the end of the load is the largest.
        const double period = kPi / wd;
        double first_v_root = -1.0;
        f.accel_roots(0.0, 2.0 * period, [&](double r) {
            if (first_v_root < 0.0) first_v_root = r;
        });
        if (first_v_root >= 0.0) res.v = std::max(res.v, std::abs(f.rate(first_v_root)));
        // Roots of y' = e^{-s t}(v0 cos - ((w2 y0 + s v0)/wd) sin): closed form.
        const double a = v, b = -(w2 * x + sigma * v) / wd;
        if (a != 0.0 || b != 0.0) {
            const double phi = std::atan2(b, a) + 0.5 * kPi;
            double n = std::ceil(-phi / kPi);
            double r = (phi + n * kPi) / wd;
            if (r <= 0.0) r += period;
            res.x = std::max(res.x, std::abs(f.value(r)));
        }
    }
    out.residual_displacement = res.x;
    out.residual_velocity = res.v;
    out.displacement = std::max(tr.x, res.x);
    out.velocity = std::max(tr.v, res.v);
    return out;
}

ResponseSpectrum response_spectrum(const ImpactLoad& load, const Eigen::VectorXd& omega,
                                   double damping_ratio, bool residual) {
    if (omega.size() == 0) fail("omega", "a non-empty array", "an empty array");
    for (Eigen::Index j = 0; j < omega.size(); ++j) {
        require_positive("omega[" + std::to_string(j) + "]", omega[j]);
    }
    require_finite("damping_ratio", damping_ratio);
    if (damping_ratio < 0.0 || damping_ratio >= 1.0) fail("damping_ratio", "in [0, 1)", damping_ratio);
    ResponseSpectrum s;
    s.omega = omega;
    s.damping_ratio = damping_ratio;
    s.residual = residual;
    const Eigen::Index n = omega.size();
    s.SD.resize(n);
    s.SV.resize(n);
    for (Eigen::Index j = 0; j < n; ++j) {
        const OscillatorPeaks pk = oscillator_peaks(load, omega[j], damping_ratio);
        s.SD[j] = residual ? pk.residual_displacement : pk.displacement;
        s.SV[j] = residual ? pk.residual_velocity : pk.velocity;
    }
    s.PSV = omega.cwiseProduct(s.SD);
    s.PSA = omega.cwiseProduct(s.PSV);
    return s;
}

}  // namespace beamequip
