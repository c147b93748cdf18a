#include "beamequip/spectrum.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>
#include <string>

#include "beamequip/constants.hpp"
#include "beamequip/validate.hpp"
#include "parallel.hpp"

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

// Extrema of x = xp + y and x' = B + y' on (0, h), xp linear, B = slope/w^2 constant, for the
// peaks that want_x / want_v ask for (the caller's cheap test could not rule them out).
// The extrema of a damped sinusoid alternate in sign and shrink (e^{-sigma pi/wd} per half
// period), so x' = B + y' takes its extreme values at the first two zeros of y'' in the piece;
// on a constant piece (slope 0) the same holds for x and the zeros of y'. A sloped piece
// needs every zero of x' = B + y': x' is monotone between consecutive zeros of y'', so each
// is bracketed and found by safeguarded Newton.
void scan_piece(const Damped& d, double p_a, double slope, double w2, double sigma, double h,
                Tracker& tr, bool want_x, bool want_v) {
    const double off_v = slope / w2;
    auto xp = [&](double t) { return (p_a + slope * t) / w2 - 2.0 * sigma * slope / (w2 * w2); };
    // The bound of the whole free motion, |A| + |B| (e^{-sigma t} <= 1): a second test.
    const double pmax = std::max(std::abs(xp(0.0)), std::abs(xp(h)));
    const bool need_x = want_x && pmax + d.value_bound() > tr.x;
    const bool need_v = want_v && std::abs(off_v) + d.rate_bound() > tr.v;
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

// The exact map of one piece of length h: the state at its end from the state at its start
// and the load p0 + (p1 - p0) tau / h, x1 = fxx x + fxv v + gx0 p0 + gx1 p1 (v1 alike), and
// the constants of the cheap test of peaks_on_pieces.
struct PieceMap {
    double fxx = 0, fxv = 0, gx0 = 0, gx1 = 0, fvx = 0, fvv = 0, gv0 = 0, gv1 = 0;
    double h = -1.0, h2_8 = 0.0;  // h, h^2 / 8
    double hx = 0.0;              // min(1 / wd, h)
    double hv = 0.0;              // min(1, wd h)
};

struct Oscillator {
    double w2, sigma, wd;
    // The closed form over one piece: the particular part (p0 + slope tau)/w^2 - 2 xi slope/w^3
    // plus the free motion from the remaining state; e = e^{-sigma h}, c, sn = cos, sin wd h.
    void end_state(double x, double v, double p0, double slope, double h, double e, double c,
                   double sn, double& x1, double& v1) const {
        const double xp0 = p0 / w2 - 2.0 * sigma * slope / (w2 * w2);
        const double y0 = x - xp0, u0 = v - slope / w2;
        x1 = xp0 + slope * h / w2 + e * (y0 * c + (u0 + sigma * y0) / wd * sn);
        v1 = slope / w2 + e * (u0 * c - (w2 * y0 + sigma * u0) / wd * sn);
    }
    // The map. The closed form loses |x_p| / |gain| ~ (w h)^-2 of its digits to cancellation
    // in the load gains (the particular part p/w^2 is added and taken away), so for
    // w h < 1/4 the map is summed as the Taylor series of the exponential and its
    // phi-functions in the scaled state s = (w x, v), s' = S s / h + (0, p),
    // S = h [0 w; -w -2 sigma]:
    //   e^S = sum T_k,  int_0^h e^{S(h-t)/h} (t/h) dt = h sum T_k / ((k+1)(k+2)),
    //   int_0^h e^{S(h-t)/h} (1 - t/h) dt = h sum T_k / (k+2),   T_k = S^k / k!,
    // whose terms shrink at least 4-fold each (|S| <= 2 w h < 1/2), stopped when T_k is below
    // round-off of the smallest entry kept (~ w h). For w h >= 1/4 the closed form's response
    // to unit inputs (it is linear in x, v, p0, p1) loses at most 4 bits.
    PieceMap map(double h) const {
        PieceMap m;
        const double w = std::sqrt(w2);
        if (w * h < 0.25) {
            const double s01 = w * h, s10 = -w * h, s11 = -2.0 * sigma * h;
            double t00 = 1.0, t01 = 0.0, t10 = 0.0, t11 = 1.0;  // T_k
            double e00 = 0.0, e01 = 0.0, e10 = 0.0, e11 = 0.0;
            double a0 = 0.0, a1 = 0.0, b0 = 0.0, b1 = 0.0;  // second columns of the two sums
            const double stop = 1e-17 * std::min(1.0, w * h);
            for (int k = 0; k < 60; ++k) {
                e00 += t00;
                e01 += t01;
                e10 += t10;
                e11 += t11;
                const double c1 = 1.0 / (k + 2.0), c2 = c1 / (k + 1.0);
                a0 += c1 * t01;
                a1 += c1 * t11;
                b0 += c2 * t01;
                b1 += c2 * t11;
                if (std::max(std::max(std::abs(t00), std::abs(t01)),
                             std::max(std::abs(t10), std::abs(t11))) < stop) {
                    break;
                }
                // T_{k+1} = T_k S / (k + 1)
                const double r = 1.0 / (k + 1.0);
                const double n00 = t01 * s10 * r, n01 = (t00 * s01 + t01 * s11) * r;
                const double n10 = t11 * s10 * r, n11 = (t10 * s01 + t11 * s11) * r;
                t00 = n00;
                t01 = n01;
                t10 = n10;
                t11 = n11;
            }
            m.fxx = e00;
            m.fxv = e01 / w;
            m.fvx = e10 * w;
            m.fvv = e11;
            m.gx0 = h * a0 / w;
            m.gv0 = h * a1;
            m.gx1 = h * b0 / w;
            m.gv1 = h * b1;
        } else {
            const double e = std::exp(-sigma * h), c = std::cos(wd * h), sn = std::sin(wd * h);
            end_state(1.0, 0.0, 0.0, 0.0, h, e, c, sn, m.fxx, m.fvx);
            end_state(0.0, 1.0, 0.0, 0.0, h, e, c, sn, m.fxv, m.fvv);
            end_state(0.0, 0.0, 1.0, -1.0 / h, h, e, c, sn, m.gx0, m.gv0);
            end_state(0.0, 0.0, 0.0, 1.0 / h, h, e, c, sn, m.gx1, m.gv1);
        }
        m.h = h;
        m.h2_8 = 0.125 * h * h;
        m.hx = std::min(1.0 / wd, h);
        m.hv = std::min(1.0, wd * h);
        return m;
    }
};

}  // namespace

namespace {

// The load's knots with every interior knot that lies on the line through its neighbours
// removed (to 4 ulp of the largest |p|): the same piecewise-linear function, so the same exact
// response, in fewer pieces. A sampled pulse with a long constant or zero tail becomes a few
// pieces. Each knot after the first carries the slope of the piece that ends there and the
// index of its length among the distinct lengths (`steps`; left empty when there are more
// than kMaxSteps, or too few pieces per length to pay for a map each).
void prepare_knots(const ImpactLoad& load, std::vector<PreparedLoad::Knot>& kn,
                   std::vector<double>& steps) {
    const Eigen::VectorXd& T = load.times();
    const Eigen::VectorXd& P = load.values();
    const double tol = 4.0 * std::numeric_limits<double>::epsilon() * P.cwiseAbs().maxCoeff();
    kn.clear();
    kn.push_back({T[0], P[0], 0.0, 0});
    const Eigen::Index n = T.size();
    for (Eigen::Index k = 1; k + 1 < n; ++k) {
        const double ta = kn.back().t, pa = kn.back().p;
        const double on_line = pa + (P[k + 1] - pa) * (T[k] - ta) / (T[k + 1] - ta);
        if (std::abs(P[k] - on_line) > tol) kn.push_back({T[k], P[k], 0.0, 0});
    }
    kn.push_back({T[n - 1], P[n - 1], 0.0, 0});
    steps.clear();
    bool tabled = true;
    for (std::size_t k = 1; k < kn.size(); ++k) {
        const double h = kn[k].t - kn[k - 1].t;
        kn[k].slope = (kn[k].p - kn[k - 1].p) / h;
        if (!tabled) continue;
        std::size_t j = 0;
        while (j < steps.size() && steps[j] != h) ++j;
        if (j == PreparedLoad::kMaxSteps) {
            tabled = false;  // too many lengths: a map per piece
            continue;
        }
        if (j == steps.size()) steps.push_back(h);
        kn[k].step = static_cast<int>(j);
    }
    // A map costs about four closed-form pieces: table only when each is used more often.
    if (!tabled || kn.size() - 1 < 8 * steps.size()) steps.clear();
}

// The cheap test of a piece: can its interior raise the running peaks? On [0, h]
//   |x(t) - L(t)| <= h^2/8 max|x''|     (L the chord through the end values), and
//   x' has no zero in (0, h) if |x'(0)| or |x'(h)| exceeds h max|x''|
// (x' changes by at most h max|x''|). x'' = y'' = e^{-sigma t}(a0 cos wd t + b sin wd t), with
// a0 = x''(0) = p0 - 2 sigma v - w^2 x and b = -(w^2 v - slope + sigma a0)/wd, so
// |x''| <= |a0| + |b| min(1, wd t) <= |a0| + |w^2 v - slope + sigma a0| min(1/wd, h) = M2:
// the Taylor-size bound for short pieces, the amplitude bound for long ones. The same for x'
// with x''' = e^{-sigma t}(c3 cos + d3 sin), c3 = slope - 2 sigma a0 - w^2 v and
// |d3| <= sigma |b| + wd |a0|. Only the pieces the test cannot clear get the root search.
// kSafe covers the round-off of the bounds themselves.
constexpr double kSafe = 1.0 + 1e-12;

// Oscillators per lockstep group of response_spectrum.
constexpr std::size_t kLanes = 4;

// The state of L oscillators advanced in lockstep over the pieces, as Eigen arrays (the lanes
// of SIMD registers: the arithmetic is branch-free per lane); a lane whose cheap test fails
// gets the exact root search of scan_piece on its own.
template <int L>
struct LaneMaps {
    using A = Eigen::Array<double, L, 1>;
    A fxx, fxv, gx0, gx1, fvx, fvv, gv0, gv1, hx, hv;
    void set(int l, const PieceMap& m) {
        fxx[l] = m.fxx, fxv[l] = m.fxv, gx0[l] = m.gx0, gx1[l] = m.gx1;
        fvx[l] = m.fvx, fvv[l] = m.fvv, gv0[l] = m.gv0, gv1[l] = m.gv1;
        hx[l] = m.hx, hv[l] = m.hv;
    }
};

// Peaks of the free vibration after the last knot (the load drops to zero there), from the
// state (x, v) at the last knot, combined with the peaks tr of the loaded phase.
OscillatorPeaks finish(const Oscillator& osc, double xi, double x, double v, const Tracker& tr,
                       bool velocity) {
    OscillatorPeaks out;
    const Damped f{osc.sigma, osc.wd, osc.w2, x, v};
    Tracker res;
    res.see(x, v);
    if (xi == 0.0) {
        // Undamped: every extremum reaches the residual amplitude.
        res.x = std::max(res.x, f.value_amplitude());
        if (velocity) res.v = std::max(res.v, f.rate_amplitude());
    } else {
        // Extremum amplitudes decay by e^{-sigma pi / wd} from one to the next: the first
        // extremum after the end of the load is the largest.
        const double period = kPi / osc.wd;
        if (velocity) {
            f.accel_roots(
                0.0, 2.0 * period, [&](double r) { res.v = std::max(res.v, std::abs(f.rate(r))); },
                1);
        }
        f.rate_roots(
            0.0, 2.0 * period, [&](double r) { res.x = std::max(res.x, std::abs(f.value(r))); }, 1);
    }
    out.residual_displacement = res.x;
    out.residual_velocity = velocity ? res.v : 0.0;
    out.displacement = std::max(tr.x, res.x);
    out.velocity = velocity ? std::max(tr.v, res.v) : 0.0;
    return out;
}

// Peaks of L oscillators (omega[l], xi) under the prepared pieces into out[0..L-1].
template <int L>
void peaks_on_pieces(const std::vector<PreparedLoad::Knot>& kn, const std::vector<double>& steps,
                     const double* omega, double xi, bool velocity, OscillatorPeaks* out) {
    using A = Eigen::Array<double, L, 1>;
    Oscillator osc[L];
    A w2, sg, wd;
    for (int l = 0; l < L; ++l) {
        w2[l] = omega[l] * omega[l];
        sg[l] = xi * omega[l];
        wd[l] = omega[l] * std::sqrt(1.0 - xi * xi);
        osc[l] = Oscillator{w2[l], sg[l], wd[l]};
    }
    const A sg_wd = sg / wd, two_sg = 2.0 * sg;
    // The maps of every distinct piece length (a uniformly sampled record has a handful: the
    // rounding of its sample times), else one per piece.
    std::array<LaneMaps<L>, PreparedLoad::kMaxSteps> maps;
    const bool tabled = !steps.empty();
    for (std::size_t j = 0; j < steps.size(); ++j) {
        for (int l = 0; l < L; ++l) maps[j].set(l, osc[l].map(steps[j]));
    }
    // Without a table: the closed form of each piece, its exponentials kept while the piece
    // length repeats (the old path: few pieces, or many distinct lengths).
    double own_h = -1.0;
    A own_e = A::Zero(), own_c = A::Zero(), own_s = A::Zero(), own_hx = A::Zero(), own_hv = A::Zero();
    // At rest until the first knot; x''(t_0+) = p_0.
    A x = A::Zero(), v = A::Zero(), a = A::Constant(kn[0].p), trx = A::Zero(), trv = A::Zero();
    // The velocity test's margins are pushed below zero when velocity peaks are not wanted.
    const double no_v = velocity ? 0.0 : -std::numeric_limits<double>::infinity();
    // A load of a few pieces (the pulses of the estimates) is searched piece by piece: the
    // cheap test would cost more than it saves.
    const bool few = kn.size() <= 4;
    for (std::size_t k = 1; k < kn.size(); ++k) {
        const double p0 = kn[k - 1].p, p1 = kn[k].p, slope = kn[k].slope;
        const double h = kn[k].t - kn[k - 1].t, h2_8 = 0.125 * h * h;
        A x1, v1;
        const A* hx = &own_hx;
        const A* hv = &own_hv;
        if (tabled) {
            const LaneMaps<L>& m = maps[kn[k].step];
            x1 = m.fxx * x + m.fxv * v + (m.gx0 * p0 + m.gx1 * p1);
            v1 = m.fvx * x + m.fvv * v + (m.gv0 * p0 + m.gv1 * p1);
            hx = &m.hx;
            hv = &m.hv;
        } else {
            if (h != own_h) {
                own_h = h;
                for (int l = 0; l < L; ++l) {
                    own_e[l] = std::exp(-sg[l] * h);
                    own_c[l] = std::cos(wd[l] * h);
                    own_s[l] = std::sin(wd[l] * h);
                    own_hx[l] = std::min(1.0 / wd[l], h);
                    own_hv[l] = std::min(1.0, wd[l] * h);
                }
            }
            for (int l = 0; l < L; ++l) {
                osc[l].end_state(x[l], v[l], p0, slope, h, own_e[l], own_c[l], own_s[l], x1[l],
                                 v1[l]);
            }
        }
        const A a1 = p1 - two_sg * v1 - w2 * x1;  // x''(t_k): p is continuous there
        A need_x, need_v;
        if (few) {  // every piece to the search (its own bound still skips the hopeless ones)
            need_x.setZero();
            need_v.setConstant(no_v);
        } else {
            const A ax = x.abs(), ax1 = x1.abs(), av = v.abs(), av1 = v1.abs();
            const A aa = a.abs(), aa1 = a1.abs();
            const A c3 = slope - two_sg * a - w2 * v;  // third derivative at t_{k-1}+
            const A q = (c3 + sg * a).abs();
            const A M2 = (aa + q * *hx) * kSafe;
            const A M3 = (c3.abs() + (sg_wd * q + wd * aa) * *hv) * kSafe;
            // The margins of the running peaks after this piece's end values.
            const A tx = trx.max(ax1), tv = trv.max(av1);
            // A lane needs the search for x iff both margins are >= 0; for the velocity alike.
            need_x = (h * M2 - av.max(av1)).min(ax.max(ax1) + h2_8 * M2 - tx);
            need_v = (h * M3 - aa.max(aa1)).min(av.max(av1) + h2_8 * M3 - tv) + no_v;
        }
        trx = trx.max(x1.abs());
        trv = trv.max(v1.abs());
        if (need_x.max(need_v).maxCoeff() >= 0.0) {
            for (int l = 0; l < L; ++l) {
                const bool want_x = need_x[l] >= 0.0, want_v = need_v[l] >= 0.0;
                if (!want_x && !want_v) continue;
                // Particular solution of the linear piece p0 + slope tau: xp = (p0 + slope
                // tau)/w^2 - 2 xi slope / w^3; the rest is free motion from the remaining state.
                const double xp0 = p0 / w2[l] - 2.0 * sg[l] * slope / (w2[l] * w2[l]);
                const Damped d{sg[l], wd[l], w2[l], x[l] - xp0, v[l] - slope / w2[l]};
                Tracker tr{trx[l], trv[l]};
                scan_piece(d, p0, slope, w2[l], sg[l], h, tr, want_x, want_v);
                trx[l] = tr.x;
                trv[l] = tr.v;
            }
        }
        x = x1;
        v = v1;
        a = a1;
    }
    for (int l = 0; l < L; ++l) {
        out[l] = finish(osc[l], xi, x[l], v[l], Tracker{trx[l], trv[l]}, velocity);
    }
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

PreparedLoad::PreparedLoad(const ImpactLoad& load) { prepare_knots(load, m_knots, m_steps); }

void PreparedLoad::assign(const ImpactLoad& load) { prepare_knots(load, m_knots, m_steps); }

OscillatorPeaks PreparedLoad::peaks(double omega, double xi, bool velocity) const {
    check_oscillator(omega, xi);
    OscillatorPeaks out;
    peaks_on_pieces<1>(m_knots, m_steps, &omega, xi, velocity, &out);
    return out;
}

ResponseSpectrum response_spectrum(const ImpactLoad& load, const Eigen::VectorXd& omega,
                                   double damping_ratio, bool residual, int threads) {
    if (omega.size() == 0) fail("omega", "a non-empty array", "an empty array");
    for (Eigen::Index j = 0; j < omega.size(); ++j) {
        require_positive("omega[" + std::to_string(j) + "]", omega[j]);
    }
    require_finite("damping_ratio", damping_ratio);
    if (damping_ratio < 0.0 || damping_ratio >= 1.0) fail("damping_ratio", "in [0, 1)", damping_ratio);
    if (threads < 0) fail("threads", ">= 0 (0: all hardware threads)", static_cast<double>(threads));
    ResponseSpectrum s;
    s.omega = omega;
    s.damping_ratio = damping_ratio;
    s.residual = residual;
    const Eigen::Index n = omega.size();
    s.SD.resize(n);
    s.SV.resize(n);
    const PreparedLoad prepared(load);
    // Groups of kLanes oscillators run in lockstep (the last group padded with its own last
    // oscillator); groups are independent and write their own entries.
    const std::size_t nw = static_cast<std::size_t>(n);
    const std::size_t groups = (nw + kLanes - 1) / kLanes;
    const std::vector<PreparedLoad::Knot>& kn = prepared.knots();
    detail::parallel_for(groups, detail::pool_size(threads, groups), 2, [&](std::size_t g) {
        double w[kLanes];
        for (std::size_t l = 0; l < kLanes; ++l) w[l] = omega[std::min(g * kLanes + l, nw - 1)];
        OscillatorPeaks pk[kLanes];
        peaks_on_pieces<kLanes>(kn, prepared.steps(), w, damping_ratio, true, pk);
        for (std::size_t l = 0; l < kLanes && g * kLanes + l < nw; ++l) {
            const Eigen::Index i = static_cast<Eigen::Index>(g * kLanes + l);
            s.SD[i] = residual ? pk[l].residual_displacement : pk[l].displacement;
            s.SV[i] = residual ? pk[l].residual_velocity : pk[l].velocity;
        }
    });
    s.PSV = omega.cwiseProduct(s.SD);
    s.PSA = omega.cwiseProduct(s.PSV);
    return s;
}

}  // namespace beamequip
