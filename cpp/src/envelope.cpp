// The envelope estimate: the phased modal sum of the poles that matter, its maximum found on the
// envelope scale. docs/derivation.md (Part IV) §3–5.
#include "beamequip/envelope.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numeric>
#include <optional>
#include <stdexcept>

#include "beamequip/constants.hpp"
#include "beamequip/green.hpp"  // phi12
#include "beamequip/validate.hpp"
#include "characteristic.hpp"
#include "per_thread.hpp"
#include "stable_sort.hpp"
#include "window.hpp"

namespace beamequip {

namespace {

using cd = std::complex<double>;
constexpr double kTwoPi = 6.28318530717958647692;

// Samples per period of the fastest summed pole. At 8, a sampled local maximum is at least
// cos(pi/8) = 0.92 of the true one for a single mode; every sampled local maximum above
// kCandidate of the best sample is refined, which keeps a margin for sums of modes.
constexpr double kSamplesPerPeriod = 8.0;
constexpr double kCandidate = 0.9;
constexpr std::size_t kMaxCandidates = 8;
// A candidate's Newton step, in units of the sampling step h, below which the quadratic model
// gives its maximum (see search()).
constexpr double kQuadraticStep = 1e-5;

// The load as the recurrences use it: knots, the values divided by `scale`, ∫|p| and the total
// variation including the jumps from and to zero at the ends (Part IV §4). The problem is
// linear in p, so the estimates are computed for p / scale and multiplied by scale: the power
// of two that brings max |p| into [1, 2). Dividing by a power of two is exact, so a load of any
// other amplitude gives the same digits as before, and none overflows or underflows in the
// products (u'², u u'') that a peak of 1e160 or 1e-160 [length] would square.
struct Pulse {
    const Eigen::VectorXd& t;
    const Eigen::VectorXd& p;
    double scale = 1.0;
    double abs_impulse = 0.0, variation = 0.0;

    Pulse(const ImpactLoad& load, Eigen::VectorXd& scaled) : t(load.times()), p(scaled) {
        const double top = load.values().cwiseAbs().maxCoeff();
        if (top > 0.0) {
            int e = 0;
            std::frexp(top, &e);  // top = f 2^e, f in [0.5, 1)
            scale = std::ldexp(1.0, e - 1);
        }
        scaled = load.values() / scale;
        const Eigen::Index n = t.size();
        variation = std::abs(p[0]) + std::abs(p[n - 1]);
        for (Eigen::Index k = 0; k + 1 < n; ++k) {
            const double h = t[k + 1] - t[k], a = p[k], b = p[k + 1];
            variation += std::abs(b - a);
            // ∫|p| over a linear piece, exact also where p changes sign inside it:
            // h (a² + b²) / (2 (|a| + |b|)), written so that no square overflows
            const double aa = std::abs(a), ab = std::abs(b);
            const bool same = (a >= 0.0) == (b >= 0.0) || a == 0.0 || b == 0.0;
            abs_impulse += same ? 0.5 * h * (aa + ab)
                                : 0.5 * h * (aa * (aa / (aa + ab)) + ab * (ab / (aa + ab)));
        }
    }
    double duration() const { return t[t.size() - 1]; }
    // A bound of max_t |q(t)| for the pole s (Part IV §4).
    double modal_bound(cd s) const {
        return std::min(abs_impulse, variation / std::sqrt(std::norm(s)));
    }
};

// What pole j can contribute to item r: w_j |R_rj| max_t |q_j(t)| (Part IV §4), bounded.
double pole_bound(const PoleModel& model, const Pulse& P, int r, Eigen::Index j) {
    return model.weights[j] * std::sqrt(std::norm(model.residues(r, j))) *
           P.modal_bound(model.poles[j]);
}

// A summed pole whose term nearly cancels against a pole next to it: within kNearDouble |s_j|
// of another pole of the model (or of its own conjugate), and carrying more than
// kCancellation times the item's estimate. That is a nearly double pair (a damped tuned pair
// near its exceptional point; damping near critical), whose residues grow as 1/|s_j − s_k|
// and cancel: the estimate is their difference, and the residues from Newton's roots leave it
// with too few digits there (Part IV §5, "A nearly double pair"); the exact model's
// eigen-solution keeps them. Only the rare poles above the cancellation threshold are
// compared, so the check costs nothing on most systems.
bool cancels_with_a_near_pole(const PoleModel& model, const std::vector<Eigen::Index>& summed,
                              const std::vector<double>& c, double estimate) {
    const Eigen::Index nP = model.size();
    for (Eigen::Index j : summed) {
        if (!(c[static_cast<std::size_t>(j)] > kCancellation * estimate)) continue;
        const cd sj = model.poles[j];
        const double near2 = kNearDouble * kNearDouble * std::norm(sj);
        if (model.weights[j] == 2.0 && 4.0 * sj.imag() * sj.imag() < near2) return true;
        for (Eigen::Index k = 0; k < nP; ++k) {
            if (k != j && std::norm(sj - model.poles[k]) < near2) return true;
        }
    }
    return false;
}

// A summed pole of a beam mode that lies within kUncoupled |s_j| of the mode's own uncoupled
// pole −ζΩ + iΩ(1 − ζ²)^½ and carries at least `tolerance` of the item's estimate: the items
// couple to that mode so weakly (an item within a few 1e-6 L of a support, its mode shapes
// ~1e-5 of their peaks) that its pole's shift is below what the characteristic's round-off
// lets Newton's method resolve, and the refined residue (its sensitivity the inverse of that
// distance) can be off by its own size (Part IV §5, "An item all but uncoupled"); the exact
// model's eigen-solution is not.
bool beside_its_uncoupled_pole(const System& system, const PoleModel& model,
                               const std::vector<Eigen::Index>& summed,
                               const std::vector<double>& c, double floor) {
    const int m = system.n_equipment();
    const Eigen::VectorXd& Om = system.beam_frequencies();
    const Eigen::VectorXd& zeta = system.damping_ratios();
    for (Eigen::Index j : summed) {
        const int state = model.states[static_cast<std::size_t>(j)];
        if (state < m || model.weights[j] != 2.0 || !(c[static_cast<std::size_t>(j)] >= floor)) {
            continue;
        }
        const Eigen::Index i = state - m;
        if (!(zeta[i] < 1.0)) continue;
        const cd s0 = Om[i] * cd(-zeta[i], std::sqrt(1.0 - zeta[i] * zeta[i]));
        const cd sj = model.poles[j];
        if (std::norm(sj - s0) < kUncoupled * kUncoupled * std::norm(sj)) return true;
    }
    return false;
}

// The summed poles of one item: weighted residues wR_j = w_j R_rj, so u = Re Σ wR_j q_j.
struct Terms {
    std::vector<cd> s, wR;
    std::vector<Eigen::Index> index;  // pole index in the model
};

// Exact evaluation of u, u', u'' of the summed poles at time t, with the knot values qk of
// every q_j (row k: knot k) for times inside the pulse.
struct Evaluator {
    const Terms& T;
    const Pulse& P;
    const std::vector<cd>& qk;  // (n_knots × K), knot-major
    std::size_t K;

    void at(double t, double& u, double& du, double& d2u, std::vector<cd>* parts = nullptr) const {
        const Eigen::Index nk = P.t.size();
        const double td = P.duration();
        u = du = d2u = 0.0;
        if (parts) parts->assign(K, 0.0);
        if (t <= P.t[0]) return;
        Eigen::Index k = 0;
        double tau, p0, sl;
        if (t >= td) {
            k = nk - 1;
            tau = t - td;
            p0 = sl = 0.0;
        } else {
            k = std::upper_bound(P.t.data(), P.t.data() + nk, t) - P.t.data() - 1;
            tau = t - P.t[k];
            p0 = P.p[k];
            sl = (P.p[k + 1] - P.p[k]) / (P.t[k + 1] - P.t[k]);
        }
        const double pt = p0 + sl * tau;
        for (std::size_t j = 0; j < K; ++j) {
            const cd s = T.s[j];
            const cd z = s * tau;
            cd q;
            if (p0 == 0.0 && sl == 0.0) {
                q = detail::exp_finite(z) * qk[static_cast<std::size_t>(k) * K + j];
            } else {
                cd ez, f1, f2;
                phi12(z, ez, f1, f2);
                q = ez * qk[static_cast<std::size_t>(k) * K + j] + p0 * tau * f1 +
                    sl * tau * tau * f2;
            }
            const cd dq = s * q + pt;       // q' = s q + p
            const cd d2q = s * dq + sl;     // q'' = s q' + p'
            const cd a = T.wR[j] * q;
            u += a.real();
            du += (T.wR[j] * dq).real();
            d2u += (T.wR[j] * d2q).real();
            if (parts) (*parts)[j] = a;
        }
    }
};

struct Peak {
    double value = 0.0, time = 0.0;
};

// The search's buffers: the knot values qk of every q_j (read again by the Evaluator after
// the search), the recurrences' state and coefficients, the candidates.
struct SearchBuffers {
    std::vector<cd> qk, q, e, g1, g2, z, E;
    std::vector<std::pair<double, double>> cand;  // local maxima of the sampled |u|: (value, time)
};

// The maximum of |u| over [0, t_end] for the summed poles (Part IV §3).
Peak search(const Terms& T, const Pulse& P, double t_end, SearchBuffers& B) {
    std::vector<cd>& qk = B.qk;
    const std::size_t K = T.s.size();
    const Eigen::Index nk = P.t.size();
    double wmax = 0.0;
    for (const cd& s : T.s) wmax = std::max(wmax, std::norm(s));
    wmax = std::sqrt(wmax);
    const double h = kTwoPi / (kSamplesPerPeriod * wmax);
    const double td = P.duration();

    Peak best;
    auto& cand = B.cand;
    cand.clear();
    // the previous two samples |u| and their times
    double u1 = 0.0, u2 = 0.0, t1 = 0.0, t2 = 0.0;
    auto sample = [&](double t, double u) {
        const double a = std::abs(u);
        if (u1 >= u2 && u1 >= a && u1 > 0.0) {
            // Newton starts from the vertex of the parabola through the three samples (kept
            // between its neighbours): a step or two closer to the maximum than the sample
            const double d0 = t1 - t2, d2 = t1 - t;
            const double den = d0 * (u1 - a) - d2 * (u1 - u2);
            double tc = t1;
            if (den != 0.0 && d0 > 0.0) {
                tc = t1 - 0.5 * (d0 * d0 * (u1 - a) - d2 * d2 * (u1 - u2)) / den;
                tc = std::max(t2, std::min(t, tc));
            }
            cand.emplace_back(u1, tc);
        }
        if (a > best.value) best = {a, t};
        u2 = u1;
        u1 = a;
        t2 = t1;
        t1 = t;
        if (cand.size() > 4 * kMaxCandidates) {
            std::partial_sort(cand.begin(), cand.begin() + kMaxCandidates, cand.end(),
                              [](auto& x, auto& y) { return x.first > y.first; });
            cand.resize(kMaxCandidates);
        }
    };

    // --- during the pulse: the exact recurrence, each piece in equal sub-steps <= h
    qk.assign(static_cast<std::size_t>(nk) * K, 0.0);
    std::vector<cd>& q = B.q;
    std::vector<cd>& e = B.e;
    std::vector<cd>& g1 = B.g1;
    std::vector<cd>& g2 = B.g2;
    q.assign(K, 0.0);
    e.resize(K);
    g1.resize(K);
    g2.resize(K);
    double cached = -1.0;
    bool done = false;
    for (Eigen::Index k = 0; k + 1 < nk && !done; ++k) {
        const double L = P.t[k + 1] - P.t[k], sl = (P.p[k + 1] - P.p[k]) / L;
        const double stop = std::min(P.t[k + 1], t_end);
        const int nsub = std::max(1, static_cast<int>(std::ceil(L / h - 1e-9)));
        const double hh = L / nsub;
        // equal pieces (a half sine, a sampled record) differ in round-off only: reuse the
        // coefficients within 1e-12 relative, an error far below the estimate's
        if (std::abs(hh - cached) > 1e-12 * hh) {
            for (std::size_t j = 0; j < K; ++j) {
                const cd z = T.s[j] * hh;
                cd f1, f2;
                phi12(z, e[j], f1, f2);
                g1[j] = hh * f1;
                g2[j] = hh * hh * f2;
            }
            cached = hh;
        }
        for (int i = 0; i < nsub; ++i) {
            const double pa = P.p[k] + sl * (i * hh), t = P.t[k] + (i + 1) * hh;
            double u = 0.0;
            for (std::size_t j = 0; j < K; ++j) {
                q[j] = detail::mul(e[j], q[j]) + pa * g1[j] + sl * g2[j];
                u += detail::mul_re(T.wR[j], q[j]);
            }
            if (t > stop + 1e-12 * stop) {
                done = true;  // the window ends inside the pulse: the last sample is refined below
                break;
            }
            sample(t, u);
        }
        for (std::size_t j = 0; j < K; ++j) qk[static_cast<std::size_t>(k + 1) * K + j] = q[j];
    }
    if (done) t_end = std::min(t_end, td);

    // --- after the pulse: free phasors z_j = wR_j Q_j e^{s_j tau}
    if (!done && t_end > td) {
        std::vector<cd>& z = B.z;
        std::vector<cd>& E = B.E;
        z.resize(K);
        E.resize(K);
        for (std::size_t j = 0; j < K; ++j) {
            z[j] = T.wR[j] * q[j];
            E[j] = detail::exp_finite(T.s[j] * h);
        }
        // as many samples as a time grid may have steps (kMaxSteps): beyond, the count
        // overflowed and the free vibration was left out without a word
        const double samples = std::ceil((t_end - td) / h - 1e-9);
        if (!(samples <= kMaxSteps)) {
            fail("t_end",
                 "<= " + format_value(td + kMaxSteps * h) + " (" + std::to_string(kMaxSteps) +
                     " samples of the envelope's search, " + format_value(h) +
                     " apart: 1/8 of the fastest summed pole's period)",
                 t_end);
        }
        const long nsteps = static_cast<long>(samples);
        for (long i = 1; i <= nsteps; ++i) {
            double u = 0.0;
            if (i < nsteps) {
                for (std::size_t j = 0; j < K; ++j) {
                    z[j] = detail::mul(z[j], E[j]);
                    u += z[j].real();
                }
                sample(td + i * h, u);
            } else {  // the last sample exactly at t_end
                const double tau = t_end - td - (i - 1) * h;
                for (std::size_t j = 0; j < K; ++j) {
                    u += detail::mul_re(z[j], detail::exp_finite(T.s[j] * tau));
                }
                sample(t_end, u);
            }
            // |u(t')| <= Σ |z_j(t')| <= Σ |z_j(t)| for t' >= t (Re s_j <= 0): stop when even this
            // envelope cannot reach the best sample
            if (i % 8 == 0) {
                double env = 0.0;
                for (std::size_t j = 0; j < K; ++j) env += std::sqrt(std::norm(z[j]));
                if (env < best.value) break;
            }
        }
    }
    // the sample at t_end is a candidate even when |u| still rises there
    cand.emplace_back(u1, t1);

    // --- refine the candidates near the top by Newton's method on u' = 0
    const Evaluator ev{T, P, qk, K};
    const double floor = kCandidate * best.value;
    for (const auto& c : cand) {
        if (c.first < floor) continue;
        double t = c.second;
        bool moved = false;  // t stepped to and not yet evaluated
        for (int it = 0; it < 3; ++it) {
            double u, du, d2u;
            ev.at(t, u, du, d2u);
            moved = false;
            if (std::abs(u) > best.value) best = {std::abs(u), t};
            if (d2u == 0.0 || u * d2u >= 0.0) break;  // not near a maximum of |u|
            double step = -du / d2u;
            step = std::max(-h, std::min(h, step));
            const double tn = std::max(0.0, std::min(t_end, t + step));
            if (std::abs(tn - t) <= 1e-13 * std::max(1.0, t)) break;
            // A step below 1e-5 h after the pulse (u a sum of damped phasors, analytic there):
            // ω_max |step| < 1e-5, so the quadratic model's maximum u − u'²/(2u'') at t + step
            // is the true one to a relative (ω_max |step|)³ ≈ 1e-15, without another evaluation.
            if (std::abs(step) <= kQuadraticStep * h && t > td && tn == t + step) {
                const double top = std::abs(u - 0.5 * du * du / d2u);
                if (top > best.value) best = {top, tn};
                break;
            }
            t = tn;
            moved = true;
        }
        if (moved) {  // the last Newton step's end
            double u, du, d2u;
            ev.at(t, u, du, d2u);
            if (std::abs(u) > best.value) best = {std::abs(u), t};
        }
    }
    return best;
}

void check_options(const EnvelopeOptions& o) {
    const auto& names = envelope_modes();
    if (std::find(names.begin(), names.end(), o.modes) == names.end()) {
        std::string listed;
        for (const auto& s : names) listed += (listed.empty() ? "'" : ", '") + s + "'";
        fail("modes", "one of " + listed, "'" + o.modes + "'");
    }
    require_non_negative("t_end", o.t_end);
    require_positive("tuning_threshold", o.tuning_threshold);
    if (!(o.tolerance > 0.0 && o.tolerance < 1.0)) fail("tolerance", "in (0, 1)", o.tolerance);
}

}  // namespace

namespace {

// The poles `which` and every other pole of their Ritz groups, into `out`.
void with_groups(const PoleModel& model, const std::vector<Eigen::Index>& which,
                 std::vector<Eigen::Index>& out) {
    out = which;
    for (Eigen::Index j : which) {
        const int g = model.groups[static_cast<std::size_t>(j)];
        if (g < 0) continue;
        for (Eigen::Index q = 0; q < model.size(); ++q) {
            if (model.groups[static_cast<std::size_t>(q)] == g &&
                std::find(out.begin(), out.end(), q) == out.end()) {
                out.push_back(q);
            }
        }
    }
}

// The buffers of one estimate, kept per thread from call to call (workspace()): a repeated
// estimate of systems of one size reuses them, and the characteristic's matrices, instead of
// allocating them again.
struct Workspace {
    std::optional<detail::Characteristic> characteristic;
    PoleModel model;
    Eigen::VectorXd phi_p;  // the load's mode shapes φ_i(x_p)
    Eigen::VectorXd scaled_load;  // the load's values / Pulse::scale
    // why estimate_with refused the refined model (none: a pole could not be refined)
    enum class Refusal { none, near_double, uncoupled } refusal = Refusal::none;
    detail::WindowBuffers window;
    SearchBuffers search;
    Terms T;
    std::vector<Eigen::Index> order, summed, refine, doubtful, all, merge;
    std::vector<std::vector<Eigen::Index>> summed_sets;
    std::vector<double> c;
    std::vector<cd> parts;
    std::vector<std::size_t> idx, dom, merge_idx;
    std::vector<char> in_sum;

    // The characteristic of `system` for a load with mode shapes phi_p, in the storage of the
    // previous one.
    detail::Characteristic& characteristic_of(const System& system, const Eigen::VectorXd& phi_p) {
        if (characteristic) {
            characteristic->assign(system, phi_p);
        } else {
            characteristic.emplace(system, phi_p);
        }
        return *characteristic;
    }
};

Workspace& workspace() { return detail::per_thread<Workspace>(); }

// The estimates with a given model; false if a pole that matters could not be refined (the
// caller then takes the exact model).
bool estimate_with(const System& system, PoleModel& model, detail::Characteristic* ch,
                   const Pulse& P, const EnvelopeOptions& options, const std::string& fallback,
                   Workspace& ws, std::vector<EnvelopeEstimate>& out) {
    const Eigen::Index nP = model.size();
    const int m = system.n_equipment();
    out.assign(static_cast<std::size_t>(m), EnvelopeEstimate{});
    for (int r = 0; r < m; ++r) out[static_cast<std::size_t>(r)].item = r;
    if (nP == 0) return true;

    std::vector<Eigen::Index>& order = ws.order;
    order.resize(static_cast<std::size_t>(nP));
    const double t_end = options.t_end > 0.0
                             ? options.t_end
                             : detail::model_window(system, model, P.duration(), ch, ws.window);

    // every pole of the model refined (false if one could not be)
    auto refine_all = [&] {
        std::vector<Eigen::Index>& all = ws.all;
        all.resize(static_cast<std::size_t>(nP));
        std::iota(all.begin(), all.end(), Eigen::Index{0});
        return refine_poles(*ch, model, all);
    };
    // residues without a first-order bound (PoleModel::strong_coupling): every pole exact
    // before any is judged, so the summed sets are those of the exact model
    if (ch && model.strong_coupling && !refine_all()) return false;
    std::vector<double>& c = ws.c;
    c.assign(static_cast<std::size_t>(nP), 0.0);
    std::vector<std::vector<Eigen::Index>>& summed_sets = ws.summed_sets;
    summed_sets.resize(static_cast<std::size_t>(m));
    for (auto& set : summed_sets) set.clear();
    for (int r = 0; r < m; ++r) {
        EnvelopeEstimate& e = out[static_cast<std::size_t>(r)];
        e.t_end = t_end;
        e.modes = model.method;
        e.fallback = fallback;
        // rank the poles by what they can contribute
        auto contribution = [&](Eigen::Index j) { return pole_bound(model, P, r, j); };
        // the larger contribution first (a stable sort: ties keep their order)
        const auto larger = [&](Eigen::Index a, Eigen::Index b) {
            return c[static_cast<std::size_t>(a)] > c[static_cast<std::size_t>(b)];
        };
        std::iota(order.begin(), order.end(), Eigen::Index{0});
        for (Eigen::Index j = 0; j < nP; ++j) c[static_cast<std::size_t>(j)] = contribution(j);
        detail::stable_sort(order.begin(), order.end(), larger, ws.merge);
        double total = 0.0;
        for (double v : c) total += v;
        if (total == 0.0) continue;  // nothing reaches the item (zero load, or every node)

        // the summed set: start with the poles carrying half the bound (at least 2), refine
        // them, search; extend until the rest is below tolerance x estimate
        std::size_t k = 0;
        double rest = total, acc = 0.0;
        while (k < order.size() && (acc < 0.5 * total || k < 2)) acc += c[static_cast<std::size_t>(order[k++])];
        Peak pk;
        Terms& T = ws.T;
        std::vector<Eigen::Index>& summed = ws.summed;
        for (;;) {
            summed.assign(order.begin(), order.begin() + static_cast<long>(k));
            if (ch) {
                // with the poles of their Ritz groups: a group's poles share their first-order
                // errors, and a dark member (two items nearly in anti-phase) can be badly
                // under-ranked by its first-order residue
                std::vector<Eigen::Index>& refine = ws.refine;
                with_groups(model, summed, refine);
                if (!refine_poles(*ch, model, refine)) return false;
                for (Eigen::Index j : refine) c[static_cast<std::size_t>(j)] = contribution(j);
            }
            T.s.clear();
            T.wR.clear();
            T.index = summed;
            rest = 0.0;
            for (std::size_t q = k; q < order.size(); ++q) rest += c[static_cast<std::size_t>(order[q])];
            for (Eigen::Index j : summed) {
                T.s.push_back(model.poles[j]);
                T.wR.push_back(model.weights[j] * model.residues(r, j));
            }
            pk = search(T, P, t_end, ws.search);
            if (k == order.size()) break;
            // First-order residues are not to be trusted with the decision (they range from
            // 0.3 to 18 times the exact ones): every pole left out that could carry more than
            // tolerance / kFirstOrderMargin of the estimate is refined first, and so is every
            // pole of an item's mode, whatever its first-order bound: an item's mode reaches
            // the other items through the beam only at second order, and its own item through
            // first-order beam rows that a nearby split mode can make far too small (up to
            // thousands of times, Part IV §3). The rest is judged with its exact residues.
            if (ch) {
                std::vector<Eigen::Index>& doubtful = ws.doubtful;
                doubtful.clear();
                for (std::size_t q = k; q < order.size(); ++q) {
                    const Eigen::Index j = order[q];
                    if (model.exact[static_cast<std::size_t>(j)]) continue;
                    if (model.states[static_cast<std::size_t>(j)] < m ||
                        c[static_cast<std::size_t>(j)] * kFirstOrderMargin >
                            options.tolerance * pk.value) {
                        doubtful.push_back(j);
                    }
                }
                if (!doubtful.empty()) {
                    if (!refine_poles(*ch, model, doubtful)) return false;
                    for (Eigen::Index j : doubtful) c[static_cast<std::size_t>(j)] = contribution(j);
                }
            }
            rest = 0.0;
            for (std::size_t q = k; q < order.size(); ++q) rest += c[static_cast<std::size_t>(order[q])];
            // a non-finite term would never let the loop below end: the exact model instead
            if (!std::isfinite(rest) || !std::isfinite(pk.value)) return false;
            if (rest <= options.tolerance * pk.value) break;
            // re-rank what is left out, and add poles until the rest is below the tolerance
            detail::stable_sort(order.begin() + static_cast<long>(k), order.end(), larger, ws.merge);
            while (k < order.size() && rest > options.tolerance * pk.value) {
                rest -= c[static_cast<std::size_t>(order[k++])];
            }
            rest = std::max(rest, 0.0);
        }
        e.estimate = pk.value;
        e.time = pk.time;
        e.during_pulse = pk.time < P.duration();
        e.n_poles = static_cast<int>(k);
        e.neglected = rest;
        summed_sets[static_cast<std::size_t>(r)] = T.index;
        for (Eigen::Index j : T.index) {
            if (!model.exact[static_cast<std::size_t>(j)]) e.refined = false;
            e.first_order_error = std::max(e.first_order_error, model.first_order_error[j]);
        }
        if (ch && cancels_with_a_near_pole(model, T.index, c, pk.value)) {
            ws.refusal = Workspace::Refusal::near_double;
            return false;
        }
        if (ch &&
            beside_its_uncoupled_pole(system, model, T.index, c, options.tolerance * pk.value)) {
            ws.refusal = Workspace::Refusal::uncoupled;
            return false;
        }
        // the dominant poles at the peak
        const Evaluator ev{T, P, ws.search.qk, T.s.size()};
        double u, du, d2u;
        std::vector<cd>& parts = ws.parts;
        ev.at(pk.time, u, du, d2u, &parts);
        std::vector<std::size_t>& idx = ws.idx;
        idx.resize(parts.size());
        std::iota(idx.begin(), idx.end(), std::size_t{0});
        detail::stable_sort(
            idx.begin(), idx.end(),
            [&](std::size_t a, std::size_t b) {
                return std::abs(parts[a].real()) > std::abs(parts[b].real());
            },
            ws.merge_idx);
        std::vector<std::size_t>& dom = ws.dom;
        dom.clear();
        for (std::size_t q : idx) {
            if (dom.empty() || std::abs(parts[q].real()) >= kDominantShare * std::abs(u)) dom.push_back(q);
        }
        const Eigen::Index nd = static_cast<Eigen::Index>(dom.size());
        e.frequencies.resize(nd);
        e.damping_ratios.resize(nd);
        e.shares.resize(nd);
        e.states.resize(dom.size());
        for (Eigen::Index a = 0; a < nd; ++a) {
            const Eigen::Index j = T.index[dom[static_cast<std::size_t>(a)]];
            e.frequencies[a] = model.frequency(j);
            e.damping_ratios[a] = model.damping_ratio(j);
            e.shares[a] = u != 0.0 ? parts[dom[static_cast<std::size_t>(a)]].real() / u : 0.0;
            e.states[static_cast<std::size_t>(a)] = model.states[static_cast<std::size_t>(j)];
        }
    }
    // The bound (Part IV §4) with every pole exact: refine the rest (after the search, so the
    // estimates do not depend on whether the bound is asked for); the poles left out are
    // then counted with their exact residues too.
    if (!options.bound) return true;
    if (ch && !refine_all()) return false;
    std::vector<char>& in_sum = ws.in_sum;
    in_sum.resize(static_cast<std::size_t>(nP));
    for (int r = 0; r < m; ++r) {
        EnvelopeEstimate& e = out[static_cast<std::size_t>(r)];
        std::fill(in_sum.begin(), in_sum.end(), 0);
        for (Eigen::Index j : summed_sets[static_cast<std::size_t>(r)]) in_sum[static_cast<std::size_t>(j)] = 1;
        double bound = 0.0, left = 0.0;
        for (Eigen::Index j = 0; j < nP; ++j) {
            const double cj = pole_bound(model, P, r, j);
            bound += cj;
            if (!in_sum[static_cast<std::size_t>(j)]) left += cj;
        }
        e.bound = bound;
        if (!summed_sets[static_cast<std::size_t>(r)].empty()) e.neglected = left;
    }
    return true;
}

}  // namespace

std::vector<EnvelopeEstimate> envelope_estimate(const System& system, const ImpactLoad& load,
                                                const EnvelopeOptions& options) {
    check_options(options);
    const Point& x_p = load.x();
    Workspace& ws = workspace();
    // the load position is checked before any fallback below
    Eigen::VectorXd& phi_p = ws.phi_p;
    system.load_shapes(x_p, phi_p);
    const Pulse P(load, ws.scaled_load);
    std::vector<EnvelopeEstimate> out;
    // the estimates of p / scale, in the load's own units
    auto in_load_units = [&] {
        for (EnvelopeEstimate& e : out) {
            e.estimate *= P.scale;
            e.bound *= P.scale;
            e.neglected *= P.scale;
        }
    };
    if (options.modes != "exact") {
        std::string fallback;
        try {
            PoleModel& model = ws.model;
            first_order_pole_model(system, x_p, phi_p, options.tuning_threshold, false, model);
            detail::Characteristic& ch = ws.characteristic_of(system, phi_p);
            ws.refusal = Workspace::Refusal::none;
            if (estimate_with(system, model, &ch, P, options, "", ws, out)) {
                in_load_units();
                return out;
            }
            // a first-order pole that matters was too far from its exact root to be refined
            // (a strongly coupled cluster), or found only roots of the other kind (an item
            // damped near critically: its first-order pair is two real roots, or the reverse);
            // or a summed pair is nearly double and cancels (cancels_with_a_near_pole), or a
            // summed beam pole is all but uncoupled (beside_its_uncoupled_pole)
            switch (ws.refusal) {
                case Workspace::Refusal::near_double:
                    fallback =
                        "a summed pole's term cancels against a pole within a relative " +
                        format_value(kNearDouble) +
                        " of it (a nearly double pair: a damped tuned pair near its exceptional "
                        "point, or damping near critical), where the refined residues lose "
                        "their digits";
                    break;
                case Workspace::Refusal::uncoupled:
                    fallback =
                        "a summed beam-mode pole lies within a relative " +
                        format_value(kUncoupled) +
                        " of the mode's uncoupled pole (the items all but uncoupled from it: an "
                        "item within a few 1e-6 L of a support), where the refined residues "
                        "lose their digits";
                    break;
                case Workspace::Refusal::none:
                    fallback =
                        "a first-order pole that carries the peak is too far off its exact root "
                        "to be refined, or its exact roots are of the other kind (real for a "
                        "complex pole: damping near critical)";
                    break;
            }
        } catch (const std::invalid_argument& err) {
            // the perturbation analysis refuses the system (an item tuned to a mode above
            // n_modes; a cluster too strongly coupled for first order is solved on its block,
            // perturbation_modes_any_sign): the exact model has no such limit
            fallback = err.what();
        }
        PoleModel exact = exact_pole_model(system, x_p);
        estimate_with(system, exact, nullptr, P, options, fallback, ws, out);
        in_load_units();
        return out;
    }
    PoleModel exact = exact_pole_model(system, x_p);
    estimate_with(system, exact, nullptr, P, options, "", ws, out);
    in_load_units();
    return out;
}

Eigen::VectorXd envelope_peak(const System& system, const ImpactLoad& load,
                              const EnvelopeOptions& options) {
    const auto est = envelope_estimate(system, load, options);
    Eigen::VectorXd out(static_cast<Eigen::Index>(est.size()));
    for (std::size_t r = 0; r < est.size(); ++r) out[static_cast<Eigen::Index>(r)] = est[r].estimate;
    return out;
}

}  // namespace beamequip
