// The analysis layer (analysis.hpp): each method's result with its advice, the structured
// errors (errors.hpp), the one node and tuning rules, the truncation rule.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "beamequip/beam.hpp"
#include "beamequip/analysis.hpp"
#include "beamequip/errors.hpp"
#include "beamequip/green.hpp"
#include "beamequip/perturbation.hpp"
#include "beamequip/propagator.hpp"
#include "beamequip/sweep.hpp"
#include "paper.hpp"

using namespace beamequip;

namespace {

bool has_rule(const std::vector<Advice>& advice, const std::string& rule) {
    return std::any_of(advice.begin(), advice.end(),
                       [&](const Advice& a) { return a.rule == rule; });
}

// The InvalidArgument thrown by f (fails the test if none is).
template <class F>
InvalidArgument error_of(F f) {
    try {
        f();
    } catch (const InvalidArgument& e) {
        return e;
    }
    ADD_FAILURE() << "no InvalidArgument thrown";
    return InvalidArgument("", "", "");
}

}  // namespace

TEST(Analysis, EachMethodCarriesItsAdvice) {
    // gamma = 0.2 is beyond the validation tables (W1): the perturbation-based methods say so,
    // the exact ones do not; a coarse dt (W3) is said by the time-grid methods only.
    const System s = paper::system(0.2, 0.0, 0.01, 10);
    const ImpactLoad load = paper::pulse();
    EXPECT_TRUE(modes(s, "exact").advice.empty());
    const auto pt = modes(s, "perturbation");
    ASSERT_TRUE(has_rule(pt.advice, "mass_ratio"));
    EXPECT_EQ(pt.advice[0].item, 0);
    EXPECT_EQ(pt.advice[0].message.rfind("equipment[0] has the effective mass ratio", 0), 0u);
    AnalysisOptions o;
    o.dt = 2e-3;  // 3 omega_max ~ 3 x 160 rad/s needs dt <= 4e-3 / 3
    o.t_end = 0.1;
    const auto nm = peak_response(s, load, "newmark", o);
    EXPECT_TRUE(has_rule(nm.advice, "time_step"));
    EXPECT_FALSE(has_rule(nm.advice, "mass_ratio"));
    const auto sp = peak_response(s, load, "spectrum", o);
    EXPECT_TRUE(has_rule(sp.advice, "mass_ratio"));
    EXPECT_FALSE(has_rule(sp.advice, "time_step"));
    EXPECT_TRUE(has_rule(response(s, load, Eigen::VectorXd::LinSpaced(5, 0.0, 0.1), "closed_form")
                             .advice,
                         "mass_ratio"));
    EXPECT_FALSE(has_rule(response(s, load, Eigen::VectorXd::LinSpaced(5, 0.0, 0.1), "exact")
                              .advice,
                          "mass_ratio"));
}

TEST(Analysis, PeakResponseOfAnEstimateIsItsEstimate) {
    const System s = paper::system(0.01, 0.05, 0.001, 10);
    const ImpactLoad load = paper::pulse();
    const auto pr = peak_response(s, load, "spectrum");
    const auto pe = peak_estimate(s, load, "spectrum");
    const auto& records = std::get<std::vector<PeakEstimate>>(pe.result);
    ASSERT_EQ(records.size(), 1u);
    EXPECT_EQ(pr.result.peaks[0], records[0].estimate);
    EXPECT_EQ(pr.result.formula[0], records[0].formula);
    EXPECT_EQ(pr.result.peaks[0],
              spectrum_peak(s, load, kDefaultTuningThreshold)[0]);
    // the exact peak of the analysis layer is exact_peak on the default window
    const auto ex = peak_response(s, load, "exact");
    EXPECT_EQ(ex.result.peaks[0], exact_peak(s, load, 1e-4, default_t_end(s, load))[0]);
    EXPECT_EQ(ex.result.formula[0], "");
}

TEST(Analysis, MethodListsAndUnknownMethods) {
    EXPECT_EQ(peak_methods(),
              (std::vector<std::string>{"newmark", "exact", "spectrum", "envelope"}));
    EXPECT_EQ(estimate_methods(), (std::vector<std::string>{"spectrum", "envelope"}));
    const System s = paper::system();
    const InvalidArgument e = error_of([&] { modes(s, "foo"); });
    EXPECT_EQ(e.parameter(), "method");
    EXPECT_EQ(e.value(), "'foo'");
    EXPECT_FALSE(e.number().has_value());
    EXPECT_EQ(std::string(e.what()), "method must be one of 'exact', 'perturbation', got 'foo'");
    EXPECT_EQ(error_of([&] { peak_response(s, paper::pulse(), "spline"); }).requirement(),
              "one of 'newmark', 'exact', 'spectrum', 'envelope'");
    EXPECT_EQ(error_of([&] { peak_estimate(s, paper::pulse(), "exact"); }).parameter(), "method");
}

TEST(Errors, InvalidArgumentCarriesItsParts) {
    const InvalidArgument e = error_of([] { Beam(-2.5, 1.0, 1.0); });
    EXPECT_EQ(e.parameter(), "EI");
    EXPECT_EQ(e.requirement(), "positive and finite");
    EXPECT_EQ(e.value(), "-2.5");
    ASSERT_TRUE(e.number().has_value());
    EXPECT_EQ(*e.number(), -2.5);
    EXPECT_EQ(e.item(), -1);
    // an item's parameter names the item
    const Beam b = paper::beam();
    const InvalidArgument x = error_of([&] {
        System(b, {paper::item(), Equipment(1.0, 1.0, 0.0, -0.5)}, 3);
    });
    EXPECT_EQ(x.parameter(), "equipment[1].x");
    EXPECT_EQ(x.item(), 1);
    // and a std::invalid_argument handler still sees it
    EXPECT_THROW(Beam(0.0, 1.0, 1.0), std::invalid_argument);
}

TEST(Errors, IllConditioningNamesItsCause) {
    // examples/steel_floor_si.toml with L = 6000 (mm) and SI EI, rhoA: the beam's period is
    // 19 hours, the sensor's 1/60 s.
    const Beam mm(1.698e7, 159.0, 6000.0);
    const System s(mm, {Equipment::from_frequency(1.5, 2 * kPi * 60.0, 0.02, 4500.0)}, 30);
    const InvalidArgument e = error_of([&] { exact_modes(s); });
    EXPECT_EQ(e.parameter(), "K");
    const std::string msg = e.what();
    EXPECT_NE(msg.find("equipment[0] has the fixed-base frequency 376.991 rad/s"),
              std::string::npos)
        << msg;
    EXPECT_NE(msg.find("the units look inconsistent"), std::string::npos) << msg;
    EXPECT_EQ(msg.find("better modelled"), std::string::npos) << msg;
    // the shown value is never the limit itself
    EXPECT_NE(e.value(), "1e+12");
    // a plausible beam with a 'rigid' item: the item is blamed, not the units
    const System stiff(paper::beam(), {Equipment(1.0, 1e20, 0.0, paper::kXe)}, 10);
    const std::string m2 = error_of([&] { exact_modes(stiff); }).what();
    EXPECT_NE(m2.find("better modelled as a rigid mass"), std::string::npos) << m2;
    EXPECT_EQ(m2.find("units"), std::string::npos) << m2;
}

TEST(Rules, NodeTestIsOneRule) {
    const Beam b = paper::beam();
    EXPECT_TRUE(b.is_node(2, paper::kL / 2));
    EXPECT_TRUE(b.is_node(3, 0.0));
    EXPECT_FALSE(b.is_node(1, paper::kXe));
    EXPECT_TRUE(b.is_node_value(1, 0.5 * kNodeTolerance * b.mode_amplitude(1)));
    EXPECT_FALSE(b.is_node_value(1, 2.0 * kNodeTolerance * b.mode_amplitude(1)));
    // Equipment::tuned refuses exactly what is_node calls a node
    EXPECT_THROW(Equipment::tuned(b, 2, 0.01, paper::kL / 2), InvalidArgument);
}

TEST(Rules, TuningRuleIsOneRule) {
    // |alpha| <= min(tau |g|, kAlphaMax), the same predicate for pairs and advice
    EXPECT_TRUE(is_tuned(0.3, 0.1, 3.0));
    EXPECT_FALSE(is_tuned(0.3001, 0.1, 3.0));
    EXPECT_TRUE(is_tuned(-0.3, -0.1, 3.0));
    EXPECT_EQ(tuning_edge(3.0, 1.0), kAlphaMax);
    EXPECT_DOUBLE_EQ(detuning(3.0, 1.0), 1.0);
    // an item just inside the edge is a pair; just outside it is W2's "near the threshold"
    const double g = std::sqrt(0.01);
    for (const double f : {0.99, 1.01}) {
        const double alpha = f * 3.0 * g;
        const System s = paper::system(0.01, alpha, 0.001, 10);
        const bool pair = !perturbation_tuned_pairs(s).empty();
        EXPECT_EQ(pair, f < 1.0);
        EXPECT_EQ(has_rule(perturbation_advice(s, kDefaultTuningThreshold), "tuning_threshold"),
                  f > 1.0);
    }
}

TEST(Rules, TruncationRule) {
    // the paper's item (omega ~ Omega_1) and pulse (0.05 s): 3 x 2 pi / 0.05 = 377 rad/s
    // needs Omega_2 = 590 rad/s; without the load, 3 omega = 443 rad/s also needs mode 2
    const Beam b = paper::beam();
    const ImpactLoad load = paper::pulse();
    EXPECT_EQ(required_n_modes(b, {paper::item()}, &load), 2);
    EXPECT_EQ(required_n_modes(b, {}, nullptr), 1);
    const ImpactLoad fast = paper::pulse(1.0, 1e-3);  // 3 x 2 pi / 1 ms = 18850 rad/s
    const int n = required_n_modes(b, {paper::item()}, &fast);
    EXPECT_GE(b.frequency(n), 3.0 * 2.0 * kPi / 1e-3);
    EXPECT_LT(b.frequency(n - 1), 3.0 * 2.0 * kPi / 1e-3);
    // the advice is the same rule
    EXPECT_TRUE(truncation_advice(System(b, {paper::item()}, n - 1), fast).size() == 1);
    EXPECT_TRUE(truncation_advice(System(b, {paper::item()}, n), fast).empty());
    // the tail sum_{i>n} i^-4 / zeta(4), against the direct sum to 1e6 terms
    for (const int k : {1, 2, 5, 20}) {
        double tail = 0.0;
        for (int i = 1000000; i > k; --i) tail += std::pow(static_cast<double>(i), -4.0);
        EXPECT_NEAR(truncation_tail(k), tail / (std::pow(kPi, 4) / 90.0), 1e-15);
    }
    EXPECT_NEAR(truncation_tail(2), 0.0183, 1e-4);
}

TEST(Sweep, AdviceIsThatOfEachConfiguration) {
    // the sweep's advice is the union of what peak_response says for each configuration
    const System base = paper::system(0.01, 0.0, 0.001, 8);
    const ImpactLoad load = paper::pulse();
    SweepGrid grid{{0.01, 0.2}, {0.0}, {paper::kXe}, {0.001}};
    SweepOptions o;
    o.methods = {"spectrum"};
    o.threads = 1;
    const SweepResult r = sweep(base, load, grid, o);
    const auto single = peak_response(paper::system(0.2, 0.0, 0.001, 8), load, "spectrum");
    for (const Advice& a : single.advice) {
        EXPECT_TRUE(std::any_of(r.advice.begin(), r.advice.end(),
                                [&](const Advice& b) { return b.message == a.message; }))
            << a.message;
    }
    EXPECT_TRUE(has_rule(r.advice, "mass_ratio"));
}

TEST(ClosedForm, EnvelopeBoundsTheHistoryAndDecaysAsTheMode) {
    // The bare beam in one mode under the pulse: after the load U(t) = A e^{-zeta W t} sin(...),
    // so the closed form's envelope 2|sum c q| is A e^{-zeta W t}: never below |U|, touching it
    // at the crests, and decaying by e^{-zeta W dt} between two times after the load.
    const Beam b = paper::beam();
    const System s(b, {}, 1, 0.02);
    const ImpactLoad load = paper::pulse();
    const double W = b.frequency(1), zeta = 0.02;
    const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(4001, 0.0, 0.4);
    const TimeHistory h = response(s, load, t, "closed_form").result;
    ASSERT_EQ(h.envelope.rows(), t.size());
    const Eigen::VectorXd u = h.displacement.col(0), e = h.envelope.col(0);
    EXPECT_TRUE(((e - u.cwiseAbs()).array() >= -1e-15 * e.maxCoeff()).all());
    const Eigen::Index k1 = 2000, k2 = 3000;  // t = 0.2 s, 0.3 s: after the 0.05 s pulse
    EXPECT_NEAR(e[k2] / e[k1], std::exp(-zeta * W * (t[k2] - t[k1])), 1e-12);
    // the crests of |U| reach the envelope to the sampling of the grid (W dt = 0.015 rad:
    // 1 - cos(0.0075) = 3e-5)
    EXPECT_NEAR(u.segment(k1, 1000).cwiseAbs().cwiseQuotient(e.segment(k1, 1000)).maxCoeff(), 1.0,
                1e-4);
    // the exact history has none
    EXPECT_EQ(response(s, load, t, "exact").result.envelope.size(), 0);
}
