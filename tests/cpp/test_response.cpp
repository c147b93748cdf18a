// Closed-form response (green.hpp) and peak estimates (peak.hpp) against the exact solution.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "beamequip/beam.hpp"
#include "beamequip/green.hpp"
#include "beamequip/peak.hpp"
#include "beamequip/propagator.hpp"
#include "paper.hpp"

using namespace beamequip;

namespace {

using paper::kPi;
using paper::kXe;
using paper::kXp;
const Beam kBeam = paper::beam();

System paper_system(double gamma, double alpha, double xi, int n_modes = 10) {
    return paper::system(gamma, alpha, xi, n_modes);
}

ImpactLoad paper_pulse() { return paper::pulse(); }

// Grid (k + 1/2) dt: avoids the load's knots, where the exact history's acceleration takes
// p(t_last) and the closed form p(t_last+) = 0.
Eigen::VectorXd offset_grid(double dt, int n) {
    Eigen::VectorXd t(n);
    for (int k = 0; k < n; ++k) t[k] = (k + 0.5) * dt;
    return t;
}

// max_t |a - b| / max_t |b| of column j of a history field.
double col_error(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, int j) {
    return (a.col(j) - b.col(j)).cwiseAbs().maxCoeff() / b.col(j).cwiseAbs().maxCoeff();
}

}  // namespace

TEST(ClosedForm, DetunedItemConvergesToExactAtOrderGamma) {
    // alpha = 0.4 (omega = 1.5 Omega_1), undamped so that the O(xi) cross-damping the modal
    // model drops sets no floor. The first-order model drops O(gamma) terms (second-order
    // eigenvector components, O(gamma) frequency shifts over a fixed window), so the error of
    // every row -- the item and the beam modes -- falls by ~10 from gamma = 1e-3 to 1e-4.
    const ImpactLoad load = paper_pulse();
    const Eigen::VectorXd t = offset_grid(2e-4, 2500);
    double err[2][3][3];  // [gamma][field][row: item, beam mode 1, beam mode 2]
    const double gammas[2] = {1e-3, 1e-4};
    for (int g = 0; g < 2; ++g) {
        const System s = paper_system(gammas[g], 0.4, 0.0);
        const std::vector<TunedPair> pairs = perturbation_tuned_pairs(s);
        EXPECT_TRUE(pairs.empty());
        const TimeHistory ex = exact_response_at(s, load, t);
        const TimeHistory cf = closed_form_response(s, load, t);
        EXPECT_EQ(cf.method, "closed_form");
        ASSERT_EQ(cf.displacement.cols(), s.n_dof());
        for (int row = 0; row < 3; ++row) {
            err[g][0][row] = col_error(cf.displacement, ex.displacement, row);
            err[g][1][row] = col_error(cf.velocity, ex.velocity, row);
            err[g][2][row] = col_error(cf.acceleration, ex.acceleration, row);
        }
    }
    // measured 0.0062 (item displacement) at gamma = 1e-4: the first-order model's own error
    EXPECT_LT(err[1][0][0], 0.01);
    for (int f = 0; f < 3; ++f) {
        for (int row = 0; row < 3; ++row) {
            const double ratio = err[0][f][row] / err[1][f][row];
            EXPECT_GT(ratio, 7.0) << "field " << f << " row " << row;  // predicted 10
            EXPECT_LT(ratio, 14.0) << "field " << f << " row " << row;
        }
    }
}

TEST(ClosedForm, BareBeamIsExact) {
    // Without items the beam modes are independent damped oscillators: the modal model is
    // exact and so is the convolution; only round-off separates it from the exact propagator.
    const System s(kBeam, {}, 6, 0.02);
    const ImpactLoad load = ImpactLoad::sampled((Eigen::VectorXd(4) << 0.001, 0.004, 0.0102, 0.016).finished(),
                                                (Eigen::VectorXd(4) << 2.0, -1.0, 3.0, 0.5).finished(),
                                                50.0);
    const Eigen::VectorXd t = offset_grid(1e-4, 3000);
    const TimeHistory ex = exact_response_at(s, load, t);
    const TimeHistory cf = closed_form_response(s, load, t);
    for (int j = 0; j < s.n_dof(); ++j) {
        EXPECT_LT(col_error(cf.displacement, ex.displacement, j), 1e-9) << j;
        EXPECT_LT(col_error(cf.velocity, ex.velocity, j), 1e-9) << j;
        EXPECT_LT(col_error(cf.acceleration, ex.acceleration, j), 1e-9) << j;
    }
}

TEST(ClosedForm, TunedPairWithinOrderSqrtGamma) {
    // alpha = 0, gamma = 1e-4, one envelope period: the residues are taken at s = i Omega,
    // relative O(gamma^{1/2}) = 1% on the dominant term (measured 1.1%).
    const double gamma = 1e-4;
    const System s = paper_system(gamma, 0.0, 0.001);
    const std::vector<TunedPair> pairs = perturbation_tuned_pairs(s);
    ASSERT_EQ(pairs.size(), 1u);
    EXPECT_EQ(pairs[0].item, 0);
    EXPECT_EQ(pairs[0].mode, 1);
    const double lambda = std::sqrt(gamma) * kBeam.frequency(1) / 2.0;
    const int n = 12000;
    const Eigen::VectorXd t = offset_grid(kPi / lambda / n, n);
    const TimeHistory ex = exact_response_at(s, paper_pulse(), t);
    const TimeHistory cf = closed_form_response(s, paper_pulse(), t);
    EXPECT_LT(col_error(cf.displacement, ex.displacement, 0), 0.02);
    EXPECT_LT(col_error(cf.displacement, ex.displacement, 1), 0.02);  // the tuned beam mode
}

TEST(PeakEstimate, TunedEstimateWithin5PercentOfExactPeak) {
    // gamma = 0.001 near tuning: first-order model ~gamma^{1/2} = 3%, short-pulse step of
    // Eq. 4.1.4 ~(lambda t_d)^2/2 < 1%: 5% (the paper's "good agreement"; measured +0.1%).
    const ImpactLoad load = paper_pulse();
    for (double alpha : {-0.02, 0.0, 0.02}) {
        const System s = paper_system(1e-3, alpha, 0.001);
        const std::vector<PeakEstimate> est = peak_estimate(s, load);
        ASSERT_EQ(est.size(), 1u);
        EXPECT_EQ(est[0].formula, "tuned");
        EXPECT_EQ(est[0].mode, 1);
        EXPECT_GT(est[0].dominant, 10.0 * est[0].non_dominant);
        const double exact = exact_peak(s, load, 1e-4, default_t_end(s, load))[0];
        EXPECT_NEAR(est[0].estimate / exact, 1.0, 0.05) << "alpha " << alpha;
        EXPECT_DOUBLE_EQ(spectrum_peak(s, load)[0], est[0].estimate);
    }
}

TEST(PeakEstimate, SrssAddsBeamContributionsBeforeSquaring) {
    // omega_r = 0.1 Omega_1: u_r is almost the equipment mode alone, whose modal load sums
    // over the beam modes (Eq. 2.2.1's D_r); the quasi-static beam terms are
    // O((omega/Omega_1)^2) = 1%: 2% budget. Eq. 4.1.1 as printed is off by +13%.
    const double wr = 0.1 * kBeam.frequency(1), m = 1e-3 * 0.3729 * 120.0 / 2.0;
    const System s(kBeam, {Equipment(m, m * wr * wr, 2.0 * 0.001 * m * wr, kXe)}, 10);
    const ImpactLoad load = ImpactLoad::rectangular(1.0, 0.6, kXp);
    const std::vector<PeakEstimate> est = peak_estimate(s, load);
    EXPECT_EQ(est[0].formula, "srss");
    const double exact = exact_peak(s, load, 2e-4, 6.0)[0];
    EXPECT_NEAR(est[0].estimate / exact, 1.0, 0.02);
    // the printed form: every term squared separately, all at S_D(omega_r)
    double printed = 0.0;
    for (Eigen::Index j = 1; j < est[0].coefficients.size(); ++j) {
        printed += std::pow(est[0].coefficients[j] * est[0].SD[0], 2) +
                   std::pow(est[0].coefficients[j] * est[0].SD[j], 2);
    }
    EXPECT_GT(std::sqrt(printed) / exact - 1.0, 0.08);
}

TEST(PeakEstimate, ThetaZeroGivesFiniteEstimate) {
    // alpha = 0, xi^2 > gamma: theta = 0 and Gamma -> 1 (arctan(x)/x at x = 0), not 0/0.
    const System s = paper_system(1e-4, 0.0, 0.05);
    const std::vector<PeakEstimate> est = peak_estimate(s, paper_pulse());
    EXPECT_EQ(est[0].formula, "tuned");
    EXPECT_LT(est[0].theta, 1e-6);
    EXPECT_NEAR(est[0].Gamma, 1.0, 1e-9);
    EXPECT_TRUE(std::isfinite(est[0].estimate));
    EXPECT_GT(est[0].estimate, 0.0);
}

TEST(ClosedForm, BadInputThrows) {
    const System s = paper_system(1e-3, 0.0, 0.001);
    const ImpactLoad load = paper_pulse();
    const std::vector<TunedPair> pairs = perturbation_tuned_pairs(s);
    const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(5, 0.0, 0.1);
    Eigen::VectorXd bad_t = t;
    bad_t[2] = -0.5;
    EXPECT_THROW(closed_form_response(s, load, bad_t), std::invalid_argument);
    bad_t[2] = std::nan("");
    EXPECT_THROW(closed_form_response(s, load, bad_t), std::invalid_argument);
    EXPECT_THROW(closed_form_response(s, ImpactLoad::rectangular(1.0, 0.05, 130.0), t),
                 std::invalid_argument);
    // the paper's model checks the pairs it is given
    TunedPair p = pairs[0];
    p.item = 1;  // only one item
    EXPECT_THROW(green_model(s, kXp, {p}), std::invalid_argument);
    p = pairs[0];
    p.mode = 11;  // 10 modes
    EXPECT_THROW(green_model(s, kXp, {p}), std::invalid_argument);
    p = pairs[0];
    p.gamma = 0.0;
    EXPECT_THROW(green_model(s, kXp, {p}), std::invalid_argument);
    EXPECT_THROW(green_model(s, kXp, {pairs[0], pairs[0]}), std::invalid_argument);  // not disjoint
    try {
        peak_estimate(s, load, 3.0, "foo");
        FAIL() << "no throw";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("spectrum must be one of"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("'foo'"), std::string::npos);
    }
    EXPECT_THROW(perturbation_tuned_pairs(s, 0.0), std::invalid_argument);
    // over-damped item: no under-damped closed form
    const double m = 0.01, k = m * 150.0 * 150.0;
    const System od(kBeam, {Equipment(m, k, 2.5 * std::sqrt(k * m), kXe)}, 4);
    EXPECT_THROW(closed_form_response(od, load, t), std::invalid_argument);
}
