// Perturbation modal analysis (§2.1, §3.1, clusters) against the exact eigen-solution.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "beamequip/beam.hpp"
#include "beamequip/equipment.hpp"
#include "beamequip/modal.hpp"
#include "beamequip/perturbation.hpp"
#include "beamequip/system.hpp"
#include "paper.hpp"

using namespace beamequip;

namespace {
using paper::kL;
Beam paper_beam() { return paper::beam(); }

// The message of the std::invalid_argument thrown by f ("" if none).
template <class F>
std::string error_of(F f) {
    try {
        f();
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    return "";
}

bool starts_with(const std::string& s, const std::string& prefix) {
    return s.compare(0, prefix.size(), prefix) == 0;
}
}  // namespace

TEST(Perturbation, Constants) {
    EXPECT_EQ(kDefaultTuningThreshold, 3.0);
    EXPECT_EQ(kAlphaMax, 6.0 - 4.0 * std::sqrt(2.0));
}

TEST(Perturbation, PaperTunedPairWithinOnePercent) {
    // Table 1: one item exactly tuned to mode 1, gamma = 0.01. The pair splits to
    // Omega (1 +- gamma^{1/2})^{1/2}; first order leaves O(gamma) (0.23% and 0.27% at L/4, L/2).
    const Beam b = paper_beam();
    for (const double x : {kL / 4, kL / 2}) {
        const System s(b, {Equipment::tuned(b, 1, 0.01, x)}, 10);
        const ModalResult ex = exact_modes(s);
        const ModalResult pt = perturbation_modes(s);
        EXPECT_EQ(pt.method, "perturbation");
        ASSERT_EQ(pt.frequencies.size(), 11);
        ASSERT_EQ(pt.shapes.rows(), 11);
        ASSERT_EQ(pt.shapes.cols(), 11);
        EXPECT_TRUE(pt.frequencies.allFinite());
        EXPECT_TRUE(pt.shapes.allFinite());
        for (Eigen::Index j = 0; j < 11; ++j) {
            EXPECT_NEAR(pt.frequencies[j] / ex.frequencies[j], 1.0, 0.01) << "mode " << j;
            if (j > 0) {
                EXPECT_LE(pt.frequencies[j - 1], pt.frequencies[j]);
            }
        }
        const double W1 = b.frequency(1);
        EXPECT_NEAR(pt.frequencies[0], W1 * std::sqrt(1.0 - 0.1), 1e-10 * W1);
        EXPECT_NEAR(pt.frequencies[1], W1 * std::sqrt(1.0 + 0.1), 1e-10 * W1);
        ASSERT_EQ(pt.tuned_pairs.size(), 1u);
        const TunedPair& p = pt.tuned_pairs[0];
        EXPECT_EQ(p.item, 0);
        EXPECT_EQ(p.mode, 1);
        EXPECT_NEAR(p.Omega, W1, 1e-12 * W1);
        EXPECT_NEAR(p.alpha, 0.0, 1e-14);
        EXPECT_NEAR(p.gamma, 0.01, 1e-14);
        EXPECT_NEAR(p.zeta, 1.0, 1e-12);  // sin(pi x/L) > 0 at both positions
        ASSERT_EQ(pt.clusters.size(), 1u);
        EXPECT_EQ(pt.clusters[0].items, std::vector<int>({0}));
        EXPECT_EQ(pt.clusters[0].modes, std::vector<int>({1}));
        // the shapes: mass-normalized to first order, and the pair's composition (1, -zeta),
        // (zeta, 1) in (sqrt(m) u, U_1): equal components, opposite / equal signs
        const Eigen::MatrixXd G = pt.shapes.transpose() * s.M() * pt.shapes;
        EXPECT_LT((G - Eigen::MatrixXd::Identity(11, 11)).cwiseAbs().maxCoeff(), 0.05);
        const double sm = std::sqrt(s.equipment()[0].mass());
        EXPECT_NEAR(pt.shapes(1, 0) / (sm * pt.shapes(0, 0)), 1.0, 1e-12);   // lower
        EXPECT_NEAR(pt.shapes(1, 1) / (sm * pt.shapes(0, 1)), -1.0, 1e-12);  // upper
        // every column against exact: e^T M e = O(gamma) in the pair, smaller elsewhere
        for (Eigen::Index j = 0; j < 11; ++j) {
            Eigen::VectorXd e = ex.shapes.col(j), a = pt.shapes.col(j);
            a /= std::sqrt(a.dot(s.M() * a));
            if (a.dot(s.M() * e) < 0) a = -a;
            const Eigen::VectorXd d = e - a;
            EXPECT_LT(d.dot(s.M() * d), j < 2 ? 0.2 * 0.01 : 1e-4) << "mode " << j;
        }
    }
}

TEST(Perturbation, DetunedFrequenciesAreTheSubsystems) {
    // Eqs. 2.1.1-2.1.2: no tuned pair, the first-order frequencies are omega_r and Omega_i.
    const Beam b = paper_beam();
    const double W1 = b.frequency(1);
    const double m0 = 1e-3 * b.rhoA() * kL / 2;
    std::vector<Equipment> items;
    const double f[3] = {2.0, 6.0, 0.5};
    const double xs[3] = {0.31 * kL, 0.58 * kL, 0.83 * kL};
    for (int r = 0; r < 3; ++r) {
        const double w = f[r] * W1;
        items.emplace_back(m0 * (r + 1), m0 * (r + 1) * w * w, 0.0, xs[r]);
    }
    const System s(b, items, 8);
    const ModalResult pt = perturbation_modes(s);
    EXPECT_TRUE(pt.tuned_pairs.empty());
    EXPECT_TRUE(pt.clusters.empty());
    std::vector<double> expect;
    for (const Equipment& e : items) expect.push_back(e.frequency());
    for (int i = 1; i <= 8; ++i) expect.push_back(b.frequency(i));
    std::sort(expect.begin(), expect.end());
    ASSERT_EQ(pt.frequencies.size(), 11);
    for (int j = 0; j < 11; ++j) EXPECT_DOUBLE_EQ(pt.frequencies[j], expect[j]) << j;
    // and they are within O(gamma) of exact
    const ModalResult ex = exact_modes(s);
    for (int j = 0; j < 11; ++j) EXPECT_NEAR(pt.frequencies[j] / ex.frequencies[j], 1.0, 1e-2);
    // first-order eigenvectors (Eq. 2.1.5): item r's mode has U_i = mu_ri/(omega_r^2 - Omega_i^2)
    // in M^{1/2} space, mu_ri = -omega_r^2 g_ri
    const Equipment& e0 = items[0];
    const double w0 = e0.frequency();
    const int j0 = static_cast<int>(std::find(expect.begin(), expect.end(), w0) - expect.begin());
    const double sm = std::sqrt(e0.mass());
    EXPECT_NEAR(pt.shapes(0, j0) * sm, 1.0, 1e-15);
    for (int i = 1; i <= 8; ++i) {
        const double g = sm * b.mode_shape(i, e0.x());
        const double Wi = b.frequency(i);
        EXPECT_NEAR(pt.shapes(2 + i, j0), -w0 * w0 * g / (w0 * w0 - Wi * Wi), 1e-15) << i;
    }
}

TEST(Perturbation, TwoItemsOnOneModeAreOneCluster) {
    // Block {item 0, item 1, mode 1} at exact tuning: Omega^2 (1 - (g0 + g1)^{1/2}),
    // Omega^2 (the antiresonant combination), Omega^2 (1 + (g0 + g1)^{1/2}).
    const Beam b = paper_beam();
    const double W1 = b.frequency(1);
    for (const double g : {1e-4, 1e-3, 1e-2}) {
        const System s(b, {Equipment::tuned(b, 1, g, kL / 4), Equipment::tuned(b, 1, 2 * g, 0.4 * kL)},
                       10);
        const ModalResult pt = perturbation_modes(s);
        ASSERT_EQ(pt.clusters.size(), 1u);
        EXPECT_EQ(pt.clusters[0].items, std::vector<int>({0, 1}));
        EXPECT_EQ(pt.clusters[0].modes, std::vector<int>({1}));
        ASSERT_EQ(pt.tuned_pairs.size(), 2u);
        EXPECT_EQ(pt.tuned_pairs[0].item, 0);
        EXPECT_EQ(pt.tuned_pairs[1].item, 1);
        EXPECT_EQ(pt.tuned_pairs[0].mode, 1);
        EXPECT_EQ(pt.tuned_pairs[1].mode, 1);
        const double r = std::sqrt(3 * g);
        EXPECT_NEAR(pt.frequencies[0], W1 * std::sqrt(1 - r), 1e-12 * W1);
        EXPECT_NEAR(pt.frequencies[1], W1, 1e-12 * W1);
        EXPECT_NEAR(pt.frequencies[2], W1 * std::sqrt(1 + r), 1e-12 * W1);
        // first order against exact: O(gamma) (about 0.35 gamma here)
        const ModalResult ex = exact_modes(s);
        for (Eigen::Index j = 0; j < ex.frequencies.size(); ++j) {
            EXPECT_NEAR(pt.frequencies[j] / ex.frequencies[j], 1.0, 3 * g) << j;
        }
    }
}

TEST(Perturbation, ItemWithoutCouplingIsExactlyItsOwnMode) {
    const Beam b = paper_beam();
    const double W1 = b.frequency(1);
    const System s(b, {Equipment(2.0, 2.0 * W1 * W1, 0.0, 0.0), Equipment::tuned(b, 1, 0.01, kL / 4)},
                   6);
    const ModalResult pt = perturbation_modes(s);
    EXPECT_TRUE(pt.shapes.allFinite());
    Eigen::Index j = 0;
    pt.shapes.row(0).cwiseAbs().maxCoeff(&j);
    EXPECT_NEAR(pt.shapes(0, j), 1.0 / std::sqrt(2.0), 1e-15);
    EXPECT_NEAR(pt.shapes.col(j).cwiseAbs().sum(), 1.0 / std::sqrt(2.0), 1e-15);
    EXPECT_NEAR(pt.frequencies[j], W1, 1e-14 * W1);
}

TEST(Perturbation, BadInputThrows) {
    const Beam b = paper_beam();
    const System s(b, {Equipment::tuned(b, 1, 0.01, kL / 4)}, 5);
    EXPECT_EQ(error_of([&] { perturbation_modes(s, 0.0); }),
              "tuning_threshold must be positive and finite, got 0");
    EXPECT_EQ(error_of([&] { perturbation_modes(s, -1.0); }),
              "tuning_threshold must be positive and finite, got -1");
    EXPECT_EQ(error_of([&] { perturbation_modes(s, std::nan("")); }),
              "tuning_threshold must be positive and finite, got nan");
    // an item tuned to a mode the truncated model lacks
    const System s12(b, {Equipment::tuned(b, 12, 0.01, 0.3 * kL)}, 10);
    EXPECT_NO_THROW(exact_modes(s12));
    const std::string t = error_of([&] { perturbation_modes(s12); });
    EXPECT_TRUE(starts_with(t, "n_modes must be >= 12 to include beam mode(s) [")) << t;
    EXPECT_NE(t.find("to which equipment[0] is tuned"), std::string::npos) << t;
    EXPECT_TRUE(t.size() > 6 && t.substr(t.size() - 6) == "got 10") << t;
    EXPECT_NO_THROW(perturbation_modes(System(b, {Equipment::tuned(b, 12, 0.01, 0.3 * kL)}, 12)));
    // gamma > 1: the first-order block is not positive definite
    const System big(b, {Equipment::tuned(b, 1, 1.5, kL / 4)}, 5);
    const std::string gm = error_of([&] { perturbation_modes(big); });
    EXPECT_TRUE(starts_with(gm, "gamma must be small for method='perturbation' (the first-order "
                                "block of equipment [0] and beam modes [1] has the eigenvalue "))
        << gm;
    EXPECT_TRUE(gm.size() > 7 && gm.substr(gm.size() - 7) == "got 1.5") << gm;
    // a light item's block turned negative through a heavy one outside it (mass 1.2 of the
    // modal mass at 1.6 Omega_2) on the same mode: the heavy item and its gamma are named
    const double heavy = 1.2 * b.rhoA() * kL / 2, W2 = b.frequency(2);
    const System outside(b,
                         {Equipment::tuned(b, 2, 0.0015, kL / 4, 0.0, 0.01),
                          Equipment(heavy, heavy * (1.6 * W2) * (1.6 * W2), 0.0, 0.2 * kL)},
                         5);
    const std::string go = error_of([&] { perturbation_modes(outside); });
    EXPECT_NE(go.find("block of equipment [0] and beam modes [2] has the eigenvalue "),
              std::string::npos)
        << go;
    EXPECT_NE(go.find(" from its coupling through equipment [1] on the same modes;"),
              std::string::npos)
        << go;
    EXPECT_TRUE(go.size() > 11 && go.substr(go.size() - 11) == "got 1.08541") << go;
    // tuned_pair
    EXPECT_EQ(error_of([] { tuned_pair(0, 2, 100.0, 100.0, 0.0); }),
              "g must be nonzero (equipment[0] at a node of beam mode 2 has gamma = 0 and zeta "
              "undefined), got 0");
    EXPECT_EQ(error_of([] { tuned_pair(0, 1, -1.0, 100.0, 0.1); }),
              "omega must be positive and finite, got -1");
    EXPECT_EQ(error_of([] { tuned_pair(0, 1, 100.0, 0.0, 0.1); }),
              "Omega_l must be positive and finite, got 0");
    EXPECT_EQ(error_of([] { tuned_pair(0, 1, 100.0, 100.0, std::nan("")); }),
              "g must be finite, got nan");
}

TEST(Perturbation, TunedPairParameters) {
    // Eq. 3.1.9 with the signed g: zeta carries the sign of g.
    for (const double g : {0.1, -0.1}) {
        const TunedPair p = tuned_pair(3, 2, 105.0, 95.0, g);
        EXPECT_EQ(p.item, 3);
        EXPECT_EQ(p.mode, 2);
        EXPECT_DOUBLE_EQ(p.Omega, 100.0);
        EXPECT_DOUBLE_EQ(p.alpha, 0.1);
        EXPECT_DOUBLE_EQ(p.gamma, 0.01);
        EXPECT_NEAR(p.zeta, (std::sqrt(0.02) - 0.1) / g, 1e-15);
    }
}
