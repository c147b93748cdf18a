#include "beamequip/spectrum.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>
#include <string>

#include "beamequip/constants.hpp"
#include "beamequip/validate.hpp"

namespace beamequip {

namespace {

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
    // Bound on |y| and |y'| over tau >= 0 (e^{-s tau} <= 1, |A cos + B sin| <= |A| + |B|).
    // (|A| + |B| >= hypot(A, B): a valid bound, within sqrt(2) of the tight one, that neither
    // overflows for huge loads nor costs what std::hypot's care does.)
    double value_bound() const { return std::abs(y0) + std::abs((v0 + sigma * y0) / wd); }
    double rate_bound() const { return std::abs(v0) + std::abs((w2 * y0 + sigma * v0) / wd); }
    // The exact amplitudes of y and y' when sigma = 0 (undamped free vibration).
    double value_amplitude() const { return std::hypot(y0, v0 / wd); }
    double rate_amplitude() const { return std::hypot(v0, w2 * y0 / wd); }
    // Zeros in (lo, hi) of e^{-s t}(a cos wd t + b sin wd t): wd t = atan2(b, a) + pi/2 + n pi;
    // f(t) is called for each in order, at most max_count times.
    template <class F>
    void sinusoid_roots(double a, double b, double lo, double hi, int max_count, F&& f) const {
        if (a == 0.0 && b == 0.0) return;
        const double phi = std::atan2(b, a) + 0.5 * kPi;
        double n = std::ceil((wd * lo - phi) / kPi);
        for (int found = 0; found < max_count; n += 1.0) {
            const double t = (phi + n * kPi) / wd;
            if (t <= lo) continue;
            if (t >= hi) break;
            f(t);
            ++found;
        }
    }
    // Zeros of y'' (the extrema of y') in (lo, hi).
    template <class F>
    void accel_roots(double lo, double hi, F&& f, int max_count = 1 << 30) const {
        const double a0 = -2.0 * sigma * v0 - w2 * y0;
        sinusoid_roots(a0, -(w2 * v0 + sigma * a0) / wd, lo, hi, max_count, f);
    }
    // Zeros of y' (the extrema of y) in (lo, hi).
    template <class F>
    void rate_roots(double lo, double hi, F&& f, int max_count = 1 << 30) const {
        sinusoid_roots(v0, -(w2 * y0 + sigma * v0) / wd, lo, hi, max_count, f);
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

// Extrema of x = xp + y and x' = B + y' on (0, h), xp linear, B = slope/w^2 constant.
// The extrema of a damped sinusoid alternate in sign and shrink (e^{-sigma pi/wd} per half
// period), so x' = B + y' takes its extreme values at the first two zeros of y'' in the piece;
// on a constant piece (slope 0) the same holds for x and the zeros of y'. A sloped piece
// needs every zero of x' = B + y': x' is monotone between consecutive zeros of y'', so each
// is bracketed and found by safeguarded Newton.
void scan_piece(const Damped& d, double p_a, double slope, double w2, double sigma, double h,
                Tracker& tr, bool velocity) {
    const double off_v = slope / w2;
    auto xp = [&](double t) { return (p_a + slope * t) / w2 - 2.0 * sigma * slope / (w2 * w2); };
    const double pmax = std::max(std::abs(xp(0.0)), std::abs(xp(h)));
    const bool need_x = pmax + d.value_bound() > tr.x;
    const bool need_v = velocity && std::abs(off_v) + d.rate_bound() > tr.v;
    if (need_v) {
        d.accel_roots(0.0, h, [&](double t) { tr.v = std::max(tr.v, std::abs(off_v + d.rate(t))); },
                      2);
    }
    if (!need_x) return;
    if (slope == 0.0) {
        d.rate_roots(0.0, h, [&](double t) { tr.x = std::max(tr.x, std::abs(xp(t) + d.value(t))); },
                     2);
        return;
    }
    double prev = 0.0;
    double gprev = off_v + d.rate(0.0);
    auto interval = [&](double next) {
        const double gnext = off_v + d.rate(next);
        if (((gprev < 0.0) != (gnext < 0.0)) && gprev != 0.0 && gnext != 0.0) {
            const double r = rate_root(d, off_v, prev, next);
            tr.x = std::max(tr.x, std::abs(xp(r) + d.value(r)));
        }
        prev = next;
        gprev = gnext;
    };
    d.accel_roots(0.0, h, interval);
    interval(h);
}

}  // namespace

namespace {

// The load's knots with every interior knot that lies on the line through its neighbours
// removed (to 4 ulp of the largest |p|): the same piecewise-linear function, so the same exact
// response, in fewer pieces. A sampled pulse with a long constant or zero tail becomes a few
// pieces.
void merge_collinear(const ImpactLoad& load, std::vector<double>& t, std::vector<double>& p) {
    const Eigen::VectorXd& T = load.times();
    const Eigen::VectorXd& P = load.values();
    const double tol = 4.0 * std::numeric_limits<double>::epsilon() * P.cwiseAbs().maxCoeff();
    t.assign(1, T[0]);
    p.assign(1, P[0]);
    const Eigen::Index n = T.size();
    for (Eigen::Index k = 1; k + 1 < n; ++k) {
        const double ta = t.back(), pa = p.back();
        const double on_line = pa + (P[k + 1] - pa) * (T[k] - ta) / (T[k + 1] - ta);
        if (std::abs(P[k] - on_line) > tol) {
            t.push_back(T[k]);
            p.push_back(P[k]);
        }
    }
    t.push_back(T[n - 1]);
    p.push_back(P[n - 1]);
}

OscillatorPeaks peaks_on_pieces(const std::vector<double>& t, const std::vector<double>& p,
                                double omega, double xi, bool velocity) {
    const double w2 = omega * omega, sigma = xi * omega, wd = omega * std::sqrt(1.0 - xi * xi);
    double x = 0.0, v = 0.0;  // at rest until the first knot
    Tracker tr;
    double h_cached = -1.0, e = 0.0, c = 0.0, sn = 0.0;
    for (std::size_t k = 1; k < t.size(); ++k) {
        const double h = t[k] - t[k - 1];
        const double slope = (p[k] - p[k - 1]) / h;
        // Particular solution of the linear piece p_a + slope tau: xp = (p_a + slope tau)/w^2
        // - 2 xi slope / w^3; the rest is free motion from the remaining initial state.
        const double xp0 = p[k - 1] / w2 - 2.0 * sigma * slope / (w2 * w2);
        const Damped d{sigma, wd, w2, x - xp0, v - slope / w2};
        scan_piece(d, p[k - 1], slope, w2, sigma, h, tr, velocity);
        if (h != h_cached) {  // uniformly sampled loads reuse the piece's exponentials
            h_cached = h;
            e = std::exp(-sigma * h);
            c = std::cos(wd * h);
            sn = std::sin(wd * h);
        }
        x = xp0 + slope * h / w2 + e * (d.y0 * c + (d.v0 + sigma * d.y0) / wd * sn);
        v = slope / w2 + e * (d.v0 * c - (w2 * d.y0 + sigma * d.v0) / wd * sn);
        tr.see(x, v);
    }
    // Free vibration after the last knot (the load drops to zero there).
    OscillatorPeaks out;
    const Damped f{sigma, wd, w2, x, v};
    Tracker res;
    res.see(x, v);
    if (xi == 0.0) {
        // Undamped: every extremum reaches the residual amplitude.
        res.x = std::max(res.x, f.value_amplitude());
        if (velocity) res.v = std::max(res.v, f.rate_amplitude());
    } else {
        // Extremum amplitudes decay by e^{-sigma pi / wd} from one to the next: the first
        // extremum after the end of the load is the largest.
        const double period = kPi / wd;
        if (velocity) {
            f.accel_roots(
                0.0, 2.0 * period, [&](double r) { res.v = std::max(res.v, std::abs(f.rate(r))); },
                1);
        }
        f.rate_roots(
            0.0, 2.0 * period, [&](double r) { res.x = std::max(res.x, std::abs(f.value(r))); }, 1);
    }
    out.residual_displacement = res.x;
    out.residual_velocity = res.v;
    out.displacement = std::max(tr.x, res.x);
    out.velocity = velocity ? std::max(tr.v, res.v) : 0.0;
    if (!velocity) out.residual_velocity = 0.0;
    return out;
}

void check_oscillator(double omega, double xi) {
    require_positive("omega", omega);
    require_finite("damping_ratio", xi);
    if (xi < 0.0 || xi >= 1.0) fail("damping_ratio", "in [0, 1)", xi);
}

}  // namespace

OscillatorPeaks oscillator_peaks(const ImpactLoad& load, double omega, double xi) {
    return PreparedLoad(load).peaks(omega, xi);
}

PreparedLoad::PreparedLoad(const ImpactLoad& load) { merge_collinear(load, m_t, m_p); }

OscillatorPeaks PreparedLoad::peaks(double omega, double xi, bool velocity) const {
    check_oscillator(omega, xi);
    return peaks_on_pieces(m_t, m_p, omega, xi, velocity);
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
    const PreparedLoad prepared(load);
    for (Eigen::Index j = 0; j < n; ++j) {
        const OscillatorPeaks pk = prepared.peaks(omega[j], damping_ratio);
        s.SD[j] = residual ? pk.residual_displacement : pk.displacement;
        s.SV[j] = residual ? pk.residual_velocity : pk.velocity;
    }
    s.PSV = omega.cwiseProduct(s.SD);
    s.PSA = omega.cwiseProduct(s.PSV);
    return s;
}

}  // namespace beamequip
