// The envelope's default window (window.hpp). docs/derivation.md (Part IV) §3, "The window".
#include "window.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numeric>
#include <optional>

#include "beamequip/modal.hpp"  // exact_modes, beat_window
#include "modal_detail.hpp"
#include "stable_sort.hpp"

namespace beamequip::detail {

namespace {

// A cluster grows by one frequency on each side, at most kClusterGrowths times, until the root
// count between its bounds equals its size.
constexpr int kClusterGrowths = 8;
// The relative width of a span at which bisection stops: roots that close are one to
// round-off (their gap, below 1e-13 of them, is far below any cap gap w1/1000 the spectra of
// a model reach).
constexpr double kCountResolution = 1e-13;
// An isolated root: at most kFalsiSteps steps of regula falsi (Illinois), which stops once its
// bracket is within kFalsiWidth of the root (the accuracy of the eigenvalue it follows; a
// root of a pair 1e-4 apart then gives their gap, and the window, to about 1e-11).
constexpr int kFalsiSteps = 100;
constexpr double kFalsiWidth = 1e-15;

enum class Counted { solved, capped, failed };

using Span = WindowBuffers::Span;

// The root in (s.lo, s.hi], the only one there (s.below_hi = s.below_lo + 1): bisection on ν
// until no Ω_i lies in the span (T is continuous there), then regula falsi on the eigenvalue of
// T(iω) that changes sign at the root, its bracket kept by ν.
bool isolated_root(Characteristic& ch, Span s, double& root) {
    while (s.lo <= 0.0 || ch.modes_below(s.lo) != ch.modes_below(s.hi)) {
        const double mid = 0.5 * (s.lo + s.hi);
        if (s.hi - s.lo <= kCountResolution * s.hi) {
            root = mid;  // at a natural frequency of the structure, to round-off
            return true;
        }
        const int c = ch.undamped_count(mid);
        if (c == s.below_lo) {
            s.lo = mid;
        } else if (c == s.below_hi) {
            s.hi = mid;
        } else {
            return false;  // not monotone (round-off), or the eigen-solver failed
        }
    }
    const int k = ch.n_items() - (s.below_hi - ch.modes_below(s.hi));
    if (k < 0 || k >= ch.n_items()) return false;
    if (ch.undamped_count(s.lo) != s.below_lo) return false;
    double f_lo = ch.count_eigenvalue(k);
    if (ch.undamped_count(s.hi) != s.below_hi) return false;
    double f_hi = ch.count_eigenvalue(k);
    if (!(f_lo <= 0.0 && f_hi > 0.0)) return false;
    int side = 0;
    for (int step = 0; step < kFalsiSteps && s.hi - s.lo > kFalsiWidth * s.hi; ++step) {
        double x = (s.lo * f_hi - s.hi * f_lo) / (f_hi - f_lo);
        if (!(x > s.lo && x < s.hi)) x = 0.5 * (s.lo + s.hi);
        const int c = ch.undamped_count(x);
        if (c != s.below_lo && c != s.below_hi) return false;
        const double f = ch.count_eigenvalue(k);
        if (c == s.below_lo) {
            s.lo = x;
            f_lo = f;
            if (side == -1) f_hi *= 0.5;  // Illinois: the end kept twice has its value halved
            side = -1;
        } else {
            s.hi = x;
            f_hi = f;
            if (side == 1) f_lo *= 0.5;
            side = 1;
        }
        if (f == 0.0) break;
    }
    root = f_hi > f_lo ? std::clamp((s.lo * f_hi - s.hi * f_lo) / (f_hi - f_lo), s.lo, s.hi)
                       : 0.5 * (s.lo + s.hi);
    return true;
}

// Settle the cluster of the frequencies at sorted positions [lo, hi] (one frequency, or all)
// by the root count: [lo, hi] grows until ν(b) − ν(a) equals its size, a and b halfway to the
// frequencies outside it (a = 0 below the lowest, b twice the highest above it); its roots,
// found in ascending order by bisection on ν, then replace its frequencies, exact. Where a span
// of two or more roots is narrower than the cap gap of a lower bound of the lowest frequency,
// the rule's cap is proven (`witness`: the span's width, a bound of the smallest gap): only the
// lowest root still matters then.
Counted count_cluster(Characteristic& ch, Eigen::VectorXd& w, std::vector<char>& exact,
                      const std::vector<Eigen::Index>& idx, std::size_t lo, std::size_t hi,
                      double& witness, WindowBuffers& buf) {
    const std::size_t n = idx.size();
    double a = 0.0, b = 0.0;
    int ca = 0, cb = 0;
    bool matched = false;
    for (int g = 0; g <= kClusterGrowths && !matched; ++g) {
        if (g > 0) {
            if (lo == 0 && hi + 1 == n) break;
            if (lo > 0) --lo;
            if (hi + 1 < n) ++hi;
        }
        a = lo == 0 ? 0.0 : 0.5 * (w[idx[lo - 1]] + w[idx[lo]]);
        b = hi + 1 == n ? 2.0 * w[idx[hi]] : 0.5 * (w[idx[hi]] + w[idx[hi + 1]]);
        ca = a > 0.0 ? ch.undamped_count(a) : 0;
        cb = ch.undamped_count(b);
        if (ca < 0 || cb < 0) return Counted::failed;
        matched = cb - ca == static_cast<int>(hi - lo + 1);
    }
    // a cluster that holds the lowest root must hold the lowest frequency
    if (!matched || (ca == 0 && lo != 0)) return Counted::failed;
    const bool has_lowest = ca == 0;
    // the lowest exact frequency where known (the outer loop refines it first)
    double w1 = !has_lowest && exact[static_cast<std::size_t>(idx[0])] ? w[idx[0]] : 0.0;
    bool capped = false;
    std::vector<double>& roots = buf.roots;
    roots.clear();
    std::vector<Span>& spans = buf.spans;
    spans.assign(1, Span{a, b, ca, cb});
    while (!spans.empty()) {
        const Span s = spans.back();
        spans.pop_back();
        const int k = s.below_hi - s.below_lo;
        if (k < 0) return Counted::failed;
        const bool holds_lowest = s.below_lo == 0;
        if (k == 0 || (capped && !holds_lowest)) continue;
        if (k == 1) {
            double r = 0.0;
            if (!isolated_root(ch, s, r)) return Counted::failed;
            if (holds_lowest) w1 = r;
            roots.push_back(r);
            continue;
        }
        const double width = s.hi - s.lo;
        // ω1 > s.lo where the span holds it
        const double w1_bound = holds_lowest ? s.lo : w1;
        if (w1_bound > 0.0 && width < beat_cap_gap(w1_bound)) {
            capped = true;
            witness = width;
            if (!holds_lowest) continue;  // the lowest root is still wanted, in this span
        }
        if (width <= kCountResolution * s.hi) {
            if (!capped) return Counted::failed;  // roots one to round-off, no cap proven
            w1 = 0.5 * (s.lo + s.hi);             // holds_lowest: the lowest, to round-off
            roots.push_back(w1);
            continue;
        }
        const double mid = 0.5 * (s.lo + s.hi);
        const int cm = ch.undamped_count(mid);
        if (cm < 0) return Counted::failed;
        spans.push_back(Span{mid, s.hi, cm, s.below_hi});  // popped after the lower half
        spans.push_back(Span{s.lo, mid, s.below_lo, cm});
    }
    if (capped) {
        if (has_lowest) {
            if (!(w1 > 0.0)) return Counted::failed;
            w[idx[0]] = w1;
            exact[static_cast<std::size_t>(idx[0])] = 1;
        }
        return Counted::capped;
    }
    if (roots.size() != hi - lo + 1) return Counted::failed;
    for (std::size_t k = 0; k < roots.size(); ++k) {
        w[idx[lo + k]] = roots[k];
        exact[static_cast<std::size_t>(idx[lo + k])] = 1;
    }
    return Counted::solved;
}

}  // namespace

double model_window(const System& system, const PoleModel& model, double duration,
                    Characteristic* ch, WindowBuffers& buf, WindowRoute* route) {
    WindowRoute taken = WindowRoute::roots;
    Eigen::VectorXd& w = buf.w;
    w = model.undamped_frequencies;
    bool capped = false;
    double witness = 0.0;  // with capped: a bound of the smallest gap, below the cap gap
    // the exact modes decide (a cluster the count does not settle)
    auto dense = [&] {
        if (route) *route = WindowRoute::exact_modes;
        return beat_window(exact_modes(system).frequencies, duration);
    };
    auto done = [&](WindowRoute r) {
        if (route) *route = r;
        return capped ? beat_window_rule(w.minCoeff(), witness, duration)
                      : beat_window_in_place(w, duration);
    };
    if (model.method == "exact") return done(WindowRoute::model);
    const Eigen::Index n = w.size();
    std::vector<char>& exact = buf.exact;
    exact.assign(static_cast<std::size_t>(n), 0);
    // the damped characteristic's data, its damping left out by undamped_root (no second
    // set-up)
    std::optional<Characteristic> own;
    if (!ch) ch = &own.emplace(system, model.x_p);
    std::vector<Eigen::Index>& idx = buf.idx;
    idx.resize(static_cast<std::size_t>(n));
    for (Eigen::Index guard = 0; guard <= n; ++guard) {
        std::iota(idx.begin(), idx.end(), Eigen::Index{0});
        stable_sort(
            idx.begin(), idx.end(), [&](Eigen::Index a, Eigen::Index b) { return w[a] < w[b]; },
            buf.merge);
        if (guard == 0 && model.strong_coupling) {
            // the Rayleigh quotients of blocks first order cannot hold need not show which
            // pair is the closest: every frequency by the root count
            const Counted c = count_cluster(*ch, w, exact, idx, 0, idx.size() - 1, witness, buf);
            if (c == Counted::failed) return dense();
            taken = WindowRoute::counted;
            capped = c == Counted::capped;
            continue;  // sorted again
        }
        std::vector<Eigen::Index>& todo = buf.todo;
        todo.clear();
        if (!exact[static_cast<std::size_t>(idx[0])]) todo.push_back(idx[0]);
        if (!capped) {
            double gap = HUGE_VAL;
            std::size_t close = 0;
            for (std::size_t q = 1; q < idx.size(); ++q) {
                const double g = w[idx[q]] - w[idx[q - 1]];
                if (g > 0.0 && g < gap) {
                    gap = g;
                    close = q;
                }
            }
            if (close > 0) {
                for (Eigen::Index j : {idx[close - 1], idx[close]}) {
                    // the lowest is often one of the closest pair: refined once
                    if (!exact[static_cast<std::size_t>(j)] && j != idx[0]) todo.push_back(j);
                }
            }
        }
        if (todo.empty()) return done(taken);
        for (Eigen::Index j : todo) {
            if (exact[static_cast<std::size_t>(j)]) continue;
            double near = 0.5 * w[j];
            for (Eigen::Index q = 0; q < n; ++q) {
                if (q != j) near = std::min(near, 0.5 * std::abs(w[q] - w[j]));
            }
            double wr = 0.0;
            if (near > 0.0 && ch->undamped_root(w[j], near, wr) && std::abs(wr - w[j]) < near) {
                w[j] = std::abs(wr);
                exact[static_cast<std::size_t>(j)] = 1;
                continue;
            }
            const auto p =
                static_cast<std::size_t>(std::find(idx.begin(), idx.end(), j) - idx.begin());
            const Counted c = count_cluster(*ch, w, exact, idx, p, p, witness, buf);
            if (c == Counted::failed) return dense();
            taken = WindowRoute::counted;
            capped = capped || c == Counted::capped;
            break;  // the cluster's frequencies moved: sorted again
        }
    }
    return done(taken);
}

}  // namespace beamequip::detail
