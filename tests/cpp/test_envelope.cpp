// The pole models (poles.hpp) and the envelope estimate (envelope.hpp) against exact solutions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numeric>
#include <thread>
#include <utility>
#include <vector>

#include "beamequip/analysis.hpp"
#include "beamequip/beam.hpp"
#include "beamequip/envelope.hpp"
#include "beamequip/modal.hpp"
#include "beamequip/peak.hpp"
#include "beamequip/perturbation.hpp"
#include "beamequip/poles.hpp"
#include "beamequip/propagator.hpp"
#include "paper.hpp"

using namespace beamequip;

namespace {

// Two items tuned to mode 1 and one detuned item on the paper's beam with beam damping: a
// cluster (two items on one mode) beside a single mode.
System cluster_system() {
    const Beam b = paper::beam();
    const double W1 = b.frequency(1);
    const double wd = 2.7 * W1, md = 0.2;
    return System(b,
                  {Equipment::tuned(b, 1, 0.01, 30.0, 0.0, 0.002),
                   Equipment::tuned(b, 1, 0.005, 50.0, 0.01, 0.01),
                   Equipment(md, md * wd * wd, 2.0 * 0.02 * md * wd, 80.0)},
                  20, 0.01);
}

// max over the items of |a - b| / max |b|
double rel_diff(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b) {
    return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

// The exact peak on a fine grid (the reference of the estimates): dt = T_min / 400.
double exact_peak_of(const System& s, const ImpactLoad& load, int item, double t_end) {
    double w = s.beam_frequencies()[0];
    for (const auto& e : s.equipment()) w = std::max(w, e.frequency());
    const double dt = 2.0 * paper::kPi / w / 400.0;
    return exact_peak(s, load, dt, t_end)[item];
}

// The estimate of item 0 under paper::pulse() took the exact model, its fallback naming
// `reason`, and is within the envelope's budget of the exact peak (2 tolerance + sampling).
void expect_exact_model_fallback(const System& s, const std::string& reason) {
    const EnvelopeEstimate e = envelope_estimate(s, paper::pulse())[0];
    EXPECT_EQ(e.modes, "exact");
    EXPECT_NE(e.fallback.find(reason), std::string::npos) << e.fallback;
    EXPECT_NEAR(e.estimate / exact_peak_of(s, paper::pulse(), 0, e.t_end), 1.0,
                2.0 * kEnvelopeTolerance + 1e-4);
}

}  // namespace

TEST(Poles, RefinedFirstOrderModelIsTheExactOne) {
    // Newton on the reduced characteristic matrix against the dense eigen-solution: every pole
    // to 1e-10 (the dense solver's own error, eps ||A|| ~ eps Omega_20, is 1e-13 of the lowest
    // pole; Newton stops once a step is below 1e-10 |s|, or once its quadratic estimate of the
    // error left is below 1e-14 |s|), every residue to 1e-9 of the item's largest (inverse
    // iteration at the root)
    const System s = cluster_system();
    const PoleModel ex = exact_pole_model(s, paper::kXp);
    PoleModel fo = first_order_pole_model(s, paper::kXp, kDefaultTuningThreshold);
    ASSERT_EQ(fo.size(), ex.size());
    std::vector<Eigen::Index> all(static_cast<std::size_t>(fo.size()));
    for (Eigen::Index j = 0; j < fo.size(); ++j) all[static_cast<std::size_t>(j)] = j;
    EXPECT_TRUE(refine_poles(s, fo, all));
    for (Eigen::Index j = 0; j < fo.size(); ++j) {
        // the nearest exact pole
        Eigen::Index k = 0;
        (ex.poles.array() - fo.poles[j]).abs().minCoeff(&k);
        EXPECT_LT(std::abs(ex.poles[k] - fo.poles[j]), 1e-10 * std::abs(ex.poles[k])) << j;
        for (int r = 0; r < s.n_equipment(); ++r) {
            const double scale = ex.residues.row(r).cwiseAbs().maxCoeff();
            EXPECT_LT(std::abs(ex.residues(r, k) - fo.residues(r, j)), 1e-9 * scale) << j << " " << r;
        }
        EXPECT_TRUE(fo.exact[static_cast<std::size_t>(j)]);
        EXPECT_GE(fo.first_order_error[j], 0.0);
    }
}

TEST(Poles, FirstOrderModelIsFirstOrder) {
    // gamma = 1e-3: the first-order poles of the tuned pair within O(gamma) = 1e-3 relative
    // (measured ~1e-4 after Rayleigh-Ritz), not exact
    const System s = paper::system(1e-3, 0.0, 0.001, 10);
    const PoleModel ex = exact_pole_model(s, paper::kXp);
    const PoleModel fo = first_order_pole_model(s, paper::kXp, kDefaultTuningThreshold);
    ASSERT_EQ(fo.size(), ex.size());
    for (Eigen::Index j = 0; j < fo.size(); ++j) {
        EXPECT_LT(std::abs(fo.poles[j] - ex.poles[j]), 1e-3 * std::abs(ex.poles[j])) << j;
        EXPECT_FALSE(fo.exact[static_cast<std::size_t>(j)]);
    }
    EXPECT_GT(rel_diff(fo.poles, ex.poles), 1e-12);  // first order, not exact
}

TEST(Poles, ModelReproducesTheExactHistory) {
    // Eq. IV.1 with the exact model against the exact propagator: the modal sum is exact
    const System s = cluster_system();
    const ImpactLoad load = ImpactLoad::triangular(1.0, 0.02, paper::kXp);
    const PoleModel pm = exact_pole_model(s, paper::kXp);
    Eigen::VectorXd t(40);
    for (int k = 0; k < t.size(); ++k) t[k] = 0.003 + 0.0071 * k;  // inside and after the pulse
    const TimeHistory h = exact_response_at(s, load, t);
    for (int k = 0; k < t.size(); ++k) {
        // q_j(t) by the exact piece recurrence
        for (int r = 0; r < s.n_equipment(); ++r) {
            double u = 0.0;
            for (Eigen::Index j = 0; j < pm.size(); ++j) {
                const std::complex<double> sj = pm.poles[j];
                std::complex<double> q = 0.0, ez, p1, p2;
                const Eigen::VectorXd& tk = load.times();
                const Eigen::VectorXd& pk = load.values();
                for (Eigen::Index i = 0; i + 1 < tk.size() && tk[i] < t[k]; ++i) {
                    const double hh = std::min(tk[i + 1], t[k]) - tk[i];
                    const double sl = (pk[i + 1] - pk[i]) / (tk[i + 1] - tk[i]);
                    phi12(sj * hh, ez, p1, p2);
                    q = ez * q + pk[i] * hh * p1 + sl * hh * hh * p2;
                }
                if (t[k] > load.duration()) q *= std::exp(sj * (t[k] - load.duration()));
                u += pm.weights[j] * (pm.residues(r, j) * q).real();
            }
            const double scale = h.displacement.col(r).cwiseAbs().maxCoeff();
            EXPECT_NEAR(u, h.displacement(k, r), 1e-9 * scale) << k << " " << r;
        }
    }
}

TEST(Envelope, WithinTwoPercentOfTheExactPeakWithABound) {
    // 2 x tolerance (the neglected poles, exact residues) + the reference's sampling (T/400):
    // docs/derivation.md (Part IV) §5
    const double err = 2.0 * kEnvelopeTolerance + 1e-4;
    std::vector<std::pair<System, ImpactLoad>> cases;
    cases.emplace_back(paper::system(0.01, 0.0, 0.001, 20), paper::pulse());
    cases.emplace_back(paper::system(0.001, -0.15, 0.001, 20), paper::pulse());
    cases.emplace_back(paper::system(0.1, -0.3, 0.001, 20), paper::pulse());
    cases.emplace_back(cluster_system(), ImpactLoad::half_sine(1.0, 0.03, paper::kXp, 32));
    cases.emplace_back(cluster_system(), ImpactLoad::rectangular(1.0, 0.12, 40.0));  // long pulse
    for (const auto& [s, load] : cases) {
        for (const char* modes : {"perturbation", "exact"}) {
            EnvelopeOptions o;
            o.modes = modes;
            const std::vector<EnvelopeEstimate> est = envelope_estimate(s, load, o);
            ASSERT_EQ(static_cast<int>(est.size()), s.n_equipment());
            for (const EnvelopeEstimate& e : est) {
                const double ex = exact_peak_of(s, load, e.item, e.t_end);
                EXPECT_NEAR(e.estimate / ex, 1.0, err) << modes << " item " << e.item;
                EXPECT_GE(e.bound, ex) << modes << " item " << e.item;
                EXPECT_TRUE(e.refined);
                EXPECT_LE(e.neglected, 2.0 * kEnvelopeTolerance * e.estimate);
                EXPECT_EQ(e.formula, "envelope");
                ASSERT_GE(e.frequencies.size(), 1);
                EXPECT_NEAR(e.shares.sum(), 1.0, 0.5);  // the dominant ones carry most of it
            }
        }
    }
}

TEST(Envelope, DefaultWindowIsTheExactMethodsWindow) {
    // the rule of default_t_end on the undamped exact frequencies that fix it (refined by
    // Newton on the undamped characteristic matrix): the same window to round-off
    const System s = cluster_system();
    const ImpactLoad load = paper::pulse();
    for (const char* modes : {"perturbation", "exact"}) {
        EnvelopeOptions o;
        o.modes = modes;
        EXPECT_NEAR(envelope_estimate(s, load, o)[0].t_end / default_t_end(s, load), 1.0, 1e-9);
    }
}

TEST(Envelope, StrongCouplingIsSolvedOnItsBlockAndRefined) {
    // gamma = 1.5: the first-order block of the pair is not positive (perturbation_modes
    // refuses it). The pole model solves the pair on its block of the exact operator and the
    // refinement makes its poles exact: no exact model, the estimate within the envelope's
    // tolerance of the exact peak (twice it, and 1e-4 for the exact peak's sampling, as below).
    const Beam b = paper::beam();
    const System s(b, {Equipment::tuned(b, 1, 1.5, 60.0, 0.0, 0.01)}, 10);
    EXPECT_THROW(perturbation_modes(s, kDefaultTuningThreshold), std::invalid_argument);
    const EnvelopeEstimate e = envelope_estimate(s, paper::pulse())[0];
    EXPECT_EQ(e.modes, "perturbation");
    EXPECT_EQ(e.fallback, "");
    EXPECT_TRUE(e.refined);
    // the window from every undamped root by the count (window.hpp), the exact one's to 1e-9
    // (the dense solver's error in the gap)
    EXPECT_NEAR(e.t_end / default_t_end(s, paper::pulse()), 1.0, 1e-9);
    EXPECT_NEAR(e.estimate / exact_peak_of(s, paper::pulse(), 0, e.t_end), 1.0,
                2.0 * kEnvelopeTolerance + 1e-4);
}

TEST(Envelope, ItemDampedNearCriticallyKeepsEachPoleToARootOfItsKind) {
    // Items damped near critically, where first order gives a pair as complex (one pole of
    // weight 2) and the exact roots are two real ones (a), or two such items' pairs refine onto
    // one complex pair, one pole above the real axis and one below it (b). A complex pole takes
    // no real root and no pair another pole has taken, so the model is refined or the exact
    // one taken: the estimate within the envelope's tolerance of the exact peak (twice it, and
    // 1e-4 for the exact peak's sampling, as above), the bound above it. (Before, the estimate
    // of (a) was 53 times the exact peak, that of (b)'s first item 14 times.)
    const Beam b = paper::beam();
    const double w1 = b.frequencies(1)[0], T1 = 2.0 * paper::kPi / w1;
    auto item = [](double mass, double w, double zeta, double x) {
        return Equipment(mass, mass * w * w, 2.0 * zeta * mass * w, x);
    };
    const std::vector<std::pair<System, ImpactLoad>> cases = {
        {System(b, {item(0.0044748, 3.943 * w1, 0.9999, 73.32)}, 20, 0.002),
         ImpactLoad::rectangular(1.0, 0.0146 * T1, 100.8)},
        {System(b, {item(0.0086, 1.39 * w1, 0.99999, 46.2), item(0.98, 1.457 * w1, 0.994, 95.7)},
                20, 0.009),
         ImpactLoad::rectangular(1.0, 0.0095, 25.0)},
    };
    for (std::size_t c = 0; c < cases.size(); ++c) {
        const auto& [s, load] = cases[c];
        for (const EnvelopeEstimate& e : envelope_estimate(s, load)) {
            const double ex = exact_peak_of(s, load, e.item, e.t_end);
            EXPECT_NEAR(e.estimate / ex, 1.0, 2.0 * kEnvelopeTolerance + 1e-4)
                << "case " << c << " item " << e.item << " (" << e.fallback << ")";
            EXPECT_GE(e.bound, ex) << "case " << c << " item " << e.item;
        }
        // every pole refined to a root of its kind, above the axis, each pair once
        PoleModel pm = first_order_pole_model(s, load.x(), kDefaultTuningThreshold);
        std::vector<Eigen::Index> all(static_cast<std::size_t>(pm.size()));
        std::iota(all.begin(), all.end(), Eigen::Index{0});
        refine_poles(s, pm, all);
        for (Eigen::Index j = 0; j < pm.size(); ++j) {
            if (!pm.exact[static_cast<std::size_t>(j)]) continue;
            const std::complex<double> sj = pm.poles[j];
            if (pm.weights[j] == 2.0) {
                EXPECT_GT(sj.imag(), 0.5 * kSameRoot * std::abs(sj))
                    << "case " << c << " pole " << j;
            } else {
                EXPECT_EQ(sj.imag(), 0.0) << "case " << c << " pole " << j;
            }
            for (Eigen::Index q = j + 1; q < pm.size(); ++q) {
                if (!pm.exact[static_cast<std::size_t>(q)]) continue;
                EXPECT_GT(std::abs(pm.poles[q] - sj), kSameRoot * std::abs(sj))
                    << "case " << c << " poles " << j << ", " << q;
            }
        }
    }
}

TEST(Envelope, ItemTunedAboveTheModesFallsBackToTheExactModel) {
    // an item tuned to beam mode 12 of a 10-mode model: the perturbation analysis refuses it
    // ("n_modes must be >= 12"), the exact model has no such limit
    const Beam b = paper::beam();
    const System s(b, {Equipment::tuned(b, 12, 0.01, 45.0, 0.0, 0.01)}, 10);
    expect_exact_model_fallback(s, "n_modes");
}

TEST(Envelope, BeamDampedExactlyCriticallyTakesTheExactModel) {
    // ζ = 1 makes a beam mode a double pole, which has no residue: first order refuses it,
    // naming the parameter, and the estimate takes the exact model (the residue's NaN used to
    // keep the selection's loop from ending)
    const Beam b = paper::beam();
    const System s(b, {Equipment::tuned(b, 1, 0.01, 30.0, 0.0, 0.02)}, 4, 1.0);
    EXPECT_THROW(first_order_pole_model(s, paper::kXp, kDefaultTuningThreshold),
                 std::invalid_argument);
    expect_exact_model_fallback(s, "beam_damping_ratio");
}

TEST(Envelope, NearlyDoublePairTakesTheExactModel) {
    // the paper's pair (gamma = 0.01) damped at its exceptional point, to 16 digits, and at a
    // relative 1e-10 and 1e-9 from it: the pair's poles are 8.5e-7 to 4.5e-6 of |s| apart, and
    // the refined model's estimate was ×36 600, +5.7 % and +0.05 % off (`python
    // bench/envelope_checks.py limits`, at 7e41b02 for the errors);
    // the nearly double, cancelling pair takes the exact model. Far from the point (1 %) the
    // refined model stays.
    const Beam b = paper::beam();
    const double zeta_ep = 0.09972759200621464, alpha_ep = -0.009246360375151773;
    for (double d : {0.0, 1e-10, 1e-9}) {
        const System s(b, {Equipment::tuned(b, 1, 0.01, 30.0, alpha_ep, zeta_ep * (1.0 + d))}, 20);
        expect_exact_model_fallback(s, "nearly double pair");
    }
    const System far(b, {Equipment::tuned(b, 1, 0.01, 30.0, alpha_ep, zeta_ep * 1.01)}, 20);
    const EnvelopeEstimate e = envelope_estimate(far, paper::pulse())[0];
    EXPECT_EQ(e.modes, "perturbation");
    EXPECT_EQ(e.fallback, "");
}

TEST(Envelope, ItemAllButUncoupledTakesTheExactModel) {
    // two items 2e-6 L from a pinned end of a floor beam: beam mode 1's pole lies 1.2e-11 of
    // |s| from its uncoupled pole, and its refined residue at item 1 was off by its own size
    // (the estimate −28 %); within kUncoupled of it the estimate takes the exact model
    const Beam b(1.698e7, 159.0, 6.0);
    const System s(
        b,
        {Equipment(9.164454523552264, 698025.9279229266, 225.63647823896818, 6.0 - 1.2e-5),
         Equipment(6.141663646763668, 49542.718161080746, 2.8102684464123113, 6.0 - 1.2e-5)},
        20);
    const ImpactLoad load = ImpactLoad::half_sine(1.0, 0.04974723743437203, 4.2);
    const auto est = envelope_estimate(s, load);
    for (int r = 0; r < 2; ++r) {
        const EnvelopeEstimate& e = est[static_cast<std::size_t>(r)];
        EXPECT_EQ(e.modes, "exact");
        EXPECT_NE(e.fallback.find("all but uncoupled"), std::string::npos) << e.fallback;
        EXPECT_NEAR(e.estimate / exact_peak_of(s, load, r, e.t_end), 1.0,
                    2.0 * kEnvelopeTolerance + 1e-4);
    }
}

TEST(Envelope, LoadAmplitudeFarFromOneScalesExactly) {
    // computed for p / 2^k: the same digits for any amplitude, no overflow at 1e300
    const Beam b = paper::beam();
    const System s(b, {Equipment::tuned(b, 1, 0.01, 30.0, 0.0, 0.02)}, 20);
    const auto unit = envelope_estimate(s, ImpactLoad::rectangular(1.0, 0.05, paper::kXp))[0];
    for (double k : {-950.0, -520.0, 540.0, 990.0}) {
        const double a = std::ldexp(1.0, static_cast<int>(k));  // a power of two: exact
        const auto e = envelope_estimate(s, ImpactLoad::rectangular(a, 0.05, paper::kXp))[0];
        EXPECT_EQ(e.estimate, unit.estimate * a) << k;
        EXPECT_EQ(e.bound, unit.bound * a) << k;
        EXPECT_EQ(e.time, unit.time) << k;
    }
}

TEST(Envelope, BadOptionsNameTheParameter) {
    const System s = paper::system();
    auto parameter = [&](EnvelopeOptions o) {
        try {
            envelope_estimate(s, paper::pulse(), o);
        } catch (const InvalidArgument& e) {
            return e.parameter();
        }
        return std::string("no error");
    };
    EnvelopeOptions o;
    o.modes = "foo";
    EXPECT_EQ(parameter(o), "modes");
    o = {};
    o.tolerance = 0.0;
    EXPECT_EQ(parameter(o), "tolerance");
    o = {};
    o.t_end = -1.0;
    EXPECT_EQ(parameter(o), "t_end");
    o = {};
    o.tuning_threshold = 0.0;
    EXPECT_EQ(parameter(o), "tuning_threshold");
}

TEST(Envelope, AnalysisLayerGivesEstimatesAndAdvice) {
    // peak_response(envelope) is the records' estimate; the §4 estimate of Fig. 3a's worst
    // point (+195 %, SRSS at alpha = -0.15) is flagged by the guard W6
    const System s = paper::system(0.001, -0.15, 0.001, 20);
    const ImpactLoad load = paper::pulse();
    const auto est = peak_estimate(s, load, "envelope");
    const auto& records = std::get<std::vector<EnvelopeEstimate>>(est.result);
    const auto peaks = peak_response(s, load, "envelope");
    EXPECT_DOUBLE_EQ(peaks.result.peaks[0], records[0].estimate);
    EXPECT_EQ(peaks.result.formula[0], "envelope");
    const auto spec = peak_estimate(s, load, "spectrum");
    bool guard = false;
    for (const Advice& a : spec.advice) guard = guard || a.rule == "spectrum_vs_envelope";
    EXPECT_TRUE(guard);
    // a tolerance above kEnvelopeWarning: W5
    AnalysisOptions o;
    o.tolerance = 0.5;
    bool w5 = false;
    const auto loose = peak_estimate(s, load, "envelope", o);
    for (const Advice& a : loose.advice) w5 = w5 || a.rule == "envelope";
    const EnvelopeEstimate& e = std::get<std::vector<EnvelopeEstimate>>(loose.result)[0];
    EXPECT_EQ(w5, e.neglected > kEnvelopeWarning * e.estimate);
}

TEST(Envelope, RepeatedCallsOnOneThreadCarryNoState) {
    // The estimate keeps its buffers and characteristic matrix per thread from call to call
    // (envelope.cpp, Workspace). Each case is first computed alone, on a thread of its own (a
    // fresh workspace); then all of them on this thread, in one order and in the reverse order:
    // systems of different sizes and loads, with and without the bound, one that falls back to
    // the exact model. Every result must be the fresh one, bit for bit (the same operations on
    // the same inputs; only the storage is reused).
    const Beam b = paper::beam();
    std::vector<System> systems;
    systems.push_back(cluster_system());
    systems.push_back(paper::system(0.01, 0.0, 0.02, 20));
    systems.push_back(paper::system(0.002, 0.05, 0.01, 30));
    systems.push_back(System(b, {Equipment::tuned(b, 1, 1.5, 60.0, 0.0, 0.01)}, 10));
    systems.push_back(System(b,
                             {Equipment::tuned(b, 2, 0.004, 40.0, 0.0, 0.005),
                              Equipment::tuned(b, 3, 0.003, 100.0, 0.02, 0.02)},
                             12, 0.02));
    systems.push_back(System(b, {Equipment::tuned(b, 12, 0.01, 45.0, 0.0, 0.01)}, 10));
    const std::vector<ImpactLoad> loads = {paper::pulse(),
                                           ImpactLoad::half_sine(2.0, 0.2, 70.0)};
    struct Case {
        std::size_t system, load;
        bool bound;
    };
    std::vector<Case> cases;
    for (std::size_t k = 0; k < systems.size(); ++k) {
        for (std::size_t l = 0; l < loads.size(); ++l) cases.push_back({k, l, (k + l) % 2 == 0});
    }
    auto run = [&](const Case& c) {
        EnvelopeOptions o;
        o.bound = c.bound;
        return envelope_estimate(systems[c.system], loads[c.load], o);
    };
    std::vector<std::vector<EnvelopeEstimate>> fresh(cases.size());
    for (std::size_t q = 0; q < cases.size(); ++q) {
        std::thread([&, q] { fresh[q] = run(cases[q]); }).join();
    }
    auto check = [&](std::size_t q, const char* pass) {
        const std::vector<EnvelopeEstimate> e = run(cases[q]);
        ASSERT_EQ(e.size(), fresh[q].size());
        for (std::size_t r = 0; r < e.size(); ++r) {
            EXPECT_EQ(e[r].estimate, fresh[q][r].estimate) << pass << " " << q << " " << r;
            EXPECT_EQ(e[r].bound, fresh[q][r].bound) << pass << " " << q << " " << r;
            EXPECT_EQ(e[r].time, fresh[q][r].time) << pass << " " << q << " " << r;
            EXPECT_EQ(e[r].n_poles, fresh[q][r].n_poles) << pass << " " << q << " " << r;
            EXPECT_EQ(e[r].modes, fresh[q][r].modes) << pass << " " << q << " " << r;
        }
    };
    for (std::size_t q = 0; q < cases.size(); ++q) check(q, "forward");
    for (std::size_t q = cases.size(); q-- > 0;) check(q, "reverse");
    EXPECT_EQ(fresh[6][0].modes, "perturbation");  // the strongly coupled item: its block
    EXPECT_EQ(fresh[10][0].modes, "exact");        // tuned above the modes: the exact model
}

TEST(Poles, UndampedClusterHasNoPoleRightOfTheAxis) {
    // Two identical undamped items tuned to mode 1 (no damper anywhere): the cluster's Ritz
    // block (three states) goes through the non-symmetric eigen-solve, whose poles carry real
    // parts of round-off of either sign. A positive one is a negative damping ratio, which the
    // §4 estimate refused (-3.4e-19); every pole lies on or left of the axis, within round-off.
    const System s(paper::beam(),
                   {paper::item(0.01, 0.0, 0.0, 1, 71.69261079821078),
                    paper::item(0.01, 0.0, 0.0, 1, 19.441084943322924)},
                   20);
    const PoleModel pm = first_order_pole_model(s, paper::kXp, kDefaultTuningThreshold);
    for (Eigen::Index j = 0; j < pm.size(); ++j) {
        EXPECT_LE(pm.poles[j].real(), 0.0) << j;
        EXPECT_LE(std::abs(pm.poles[j].real()), 1e-12 * std::abs(pm.poles[j])) << j;
        EXPECT_GE(pm.damping_ratio(j), 0.0) << j;
    }
    const Eigen::VectorXd est = spectrum_peak(s, paper::pulse(), kDefaultTuningThreshold);
    for (Eigen::Index r = 0; r < est.size(); ++r) EXPECT_GT(est[r], 0.0) << r;
}

TEST(Poles, RefinedResiduesOfAnItemNextToAClampedEndKeepTheirDigits) {
    // A 1920 kg item 1.3 mm from the clamped end of a 12 m beam: at the beam modes' poles its
    // force is far below the null vector's largest entry, which the solve fixes only to eps of
    // that; its residues kept no digit (28bcab3's core fails 47 of these 64 checks). Solved
    // from its own row, each refined residue equals the exact model's to 1e-7 of itself (the
    // poles' round-off passed on by |s| over the distance to the next pole).
    const Beam b(5.12e8, 800.0, 12.0, Supports::ClampedClamped);
    const System s(
        b,
        {Equipment(0.5260484567731878, 9616.442868592087, 3.3242260552898824, 7.106138716744708),
         Equipment(1920.0, 26781518.78874778, 14583.365231350159, 0.001302624442138947)},
        30, 0.028637772026404922);
    const double x_p = 7.96766111415957;
    const PoleModel ex = exact_pole_model(s, x_p);
    PoleModel fo = first_order_pole_model(s, x_p, kDefaultTuningThreshold);
    std::vector<Eigen::Index> all(static_cast<std::size_t>(fo.size()));
    std::iota(all.begin(), all.end(), Eigen::Index{0});
    ASSERT_TRUE(refine_poles(s, fo, all));
    for (Eigen::Index j = 0; j < fo.size(); ++j) {
        Eigen::Index k = 0;
        (ex.poles.array() - fo.poles[j]).abs().minCoeff(&k);
        for (int r = 0; r < s.n_equipment(); ++r) {
            const std::complex<double> want = ex.weights[k] * ex.residues(r, k);
            const std::complex<double> got = fo.weights[j] * fo.residues(r, j);
            EXPECT_LT(std::abs(got - want), 1e-7 * std::abs(want)) << j << " " << r;
        }
    }
}
