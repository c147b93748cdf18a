// The internal root finders of the envelope estimate against dense eigen-solutions: the tuned
// pair's Ritz block in closed form (ritz_pair.hpp), and the refined poles of systems with many
// items (Newton on the eigenvalue of the characteristic matrix nearest zero, characteristic.hpp).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "beamequip/envelope.hpp"
#include "beamequip/modal.hpp"
#include "beamequip/modal_structure.hpp"
#include "beamequip/perturbation.hpp"
#include "beamequip/poles.hpp"
#include "characteristic.hpp"
#include "paper.hpp"
#include "perturbation_detail.hpp"
#include "ritz_pair.hpp"
#include "stable_sort.hpp"
#include "window.hpp"

using namespace beamequip;
using cd = std::complex<double>;

namespace {

// The block's poles (Im s > 0) and residues y β of P(s)⁻¹ b by the 4×4 state matrix of the
// state (w̄ y, ẏ), w̄² the mean of the block's eigenvalues (both halves of one size, as the
// production path scales it, so that the eigen-solver keeps its digits).
void dense_pair(const Eigen::Matrix2d& M, const Eigen::Matrix2d& C, const Eigen::Matrix2d& K,
                const Eigen::Vector2d& b, std::vector<cd>& poles, std::vector<Eigen::Vector2cd>& res) {
    const Eigen::Matrix2d Mi = M.inverse();
    const double wbar = std::sqrt(0.5 * (K(0, 0) / M(0, 0) + K(1, 1) / M(1, 1)));
    Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
    A.topRightCorner<2, 2>() = wbar * Eigen::Matrix2d::Identity();
    A.bottomLeftCorner<2, 2>() = -Mi * K / wbar;
    A.bottomRightCorner<2, 2>() = -Mi * C;
    Eigen::Vector4d B = Eigen::Vector4d::Zero();
    B.tail<2>() = Mi * b;
    Eigen::EigenSolver<Eigen::Matrix4d> es(A);
    const Eigen::Matrix4cd V = es.eigenvectors();
    const Eigen::Vector4cd beta = V.partialPivLu().solve(B.cast<cd>());
    for (int j = 0; j < 4; ++j) {
        if (es.eigenvalues()[j].imag() <= 0.0) continue;
        poles.push_back(es.eigenvalues()[j]);
        res.push_back(V.col(j).head<2>() / wbar * beta[j]);
    }
}

}  // namespace

TEST(RitzPair, ClosedFormEqualsTheEigenSolverOnRandomBlocks) {
    // 400 seeded blocks like the first-order model's tuned pairs: frequencies within a factor
    // 1.6, coupling up to 30 % of the mean stiffness, damping ratios 0.01 % to 10 %. Their two
    // poles are at least 2 % apart, so both methods carry about eps / 0.02 ~ 1e-14 of relative
    // error: 1e-12 has margin.
    std::mt19937_64 rng(20261220);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    int solved = 0;
    for (int trial = 0; trial < 400; ++trial) {
        const double w1 = 10.0 + 1000.0 * u(rng), w2 = w1 * (1.0 + 0.6 * u(rng));
        Eigen::Matrix2d M, K, C;
        const double m01 = 0.2 * (u(rng) - 0.5);
        M << 1.0 + 0.1 * u(rng), m01, m01, 1.0 + 0.1 * u(rng);
        const double k01 = 0.3 * (u(rng) - 0.5) * w1 * w2;
        K << w1 * w1, k01, k01, w2 * w2;
        const double z1 = std::pow(10.0, -4.0 + 3.0 * u(rng)), z2 = std::pow(10.0, -4.0 + 3.0 * u(rng));
        const double c01 = (u(rng) - 0.5) * std::sqrt(z1 * z2 * w1 * w2);
        C << 2.0 * z1 * w1, c01, c01, 2.0 * z2 * w2;
        const Eigen::Vector2d b(u(rng) - 0.5, u(rng) - 0.5);
        std::vector<cd> poles;
        std::vector<Eigen::Vector2cd> res;
        dense_pair(M, C, K, b, poles, res);
        detail::PairPoles pp;
        if (!detail::pair_poles(M, C, K, b, pp)) continue;  // the eigen-solver decides there
        ++solved;
        ASSERT_EQ(poles.size(), 2u);
        double scale = 0.0;
        for (const auto& r : res) scale = std::max(scale, r.cwiseAbs().maxCoeff());
        for (int q = 0; q < 2; ++q) {
            std::size_t k = 0;
            for (std::size_t j = 1; j < poles.size(); ++j) {
                if (std::abs(poles[j] - pp.s[q]) < std::abs(poles[k] - pp.s[q])) k = j;
            }
            EXPECT_LT(std::abs(poles[k] - pp.s[q]), 1e-12 * std::abs(poles[k])) << trial;
            EXPECT_LT((res[k] - pp.y[q] * pp.beta[q]).cwiseAbs().maxCoeff(), 1e-12 * scale) << trial;
        }
        EXPECT_GT(std::abs(pp.s[0] - pp.s[1]), 0.0);
    }
    // the closed form takes (nearly) every such block: the eigen-solver is the exception
    EXPECT_GE(solved, 390) << solved;
}

TEST(RitzPair, DeclinesDoubleAndOverdampedRoots) {
    const Eigen::Matrix2d M = Eigen::Matrix2d::Identity();
    const Eigen::Vector2d b(1.0, 0.5);
    detail::PairPoles pp;
    // two equal uncoupled modes: a double root, left to the eigen-solver
    Eigen::Matrix2d K = 100.0 * Eigen::Matrix2d::Identity();
    Eigen::Matrix2d C = 0.2 * Eigen::Matrix2d::Identity();
    EXPECT_FALSE(detail::pair_poles(M, C, K, b, pp));
    // an over-damped mode: real roots
    K << 100.0, 1.0, 1.0, 150.0;
    C << 50.0, 0.0, 0.0, 0.2;
    EXPECT_FALSE(detail::pair_poles(M, C, K, b, pp));
    // a mode of zero or negative stiffness
    K << -1.0, 0.0, 0.0, 100.0;
    C = 0.1 * Eigen::Matrix2d::Identity();
    EXPECT_FALSE(detail::pair_poles(M, C, K, b, pp));
}

namespace {

// m items on the paper's beam at random places, each tuned to one of modes 1-3 or (near a node
// of that mode) detuned, with item and beam damping; 20 modes.
System random_system(std::mt19937_64& rng, int m) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const Beam b = paper::beam();
    std::vector<Equipment> items;
    for (int r = 0; r < m; ++r) {
        const double x = b.L() * (0.07 + 0.86 * u(rng));
        const int mode = 1 + static_cast<int>(3 * u(rng));
        if (std::abs(std::sin(mode * paper::kPi * x / b.L())) < 0.3) {
            const double w = b.frequency(1) * (0.4 + 6.0 * u(rng)), mass = 0.05 * u(rng) + 0.01;
            items.emplace_back(mass, mass * w * w, 2.0 * 0.01 * mass * w, x);
        } else {
            items.push_back(Equipment::tuned(b, mode, 0.001 + 0.01 * u(rng), x,
                                             0.05 * (u(rng) - 0.5), 0.001 + 0.03 * u(rng)));
        }
    }
    return System(b, items, 20, 0.01 * u(rng));
}

// The first-order pole model of s for a load at xp, false where the perturbation analysis
// refuses the system (too strongly coupled for first order: the exact model is taken there).
bool first_order_model(const System& s, const Point& xp, PoleModel& out) {
    try {
        out = first_order_pole_model(s, xp, kDefaultTuningThreshold);
    } catch (const std::invalid_argument&) {
        return false;
    }
    return true;
}

// Every pole of a model, to refine them all.
std::vector<Eigen::Index> all_poles(const PoleModel& model) {
    std::vector<Eigen::Index> all(static_cast<std::size_t>(model.size()));
    for (Eigen::Index j = 0; j < model.size(); ++j) all[static_cast<std::size_t>(j)] = j;
    return all;
}

// A seed 1e-3 off the exact undamped frequency w[j] (one draw from rng) and the step limit
// `gap`: half the distance to the nearest other frequency, at most w[j]/2. False where the
// seed lies farther from w[j] than half the gap (a root too close to the next).
bool undamped_seed(const Eigen::VectorXd& w, Eigen::Index j, std::mt19937_64& rng, double& seed,
                   double& gap) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    gap = 0.5 * w[j];
    for (Eigen::Index q = 0; q < w.size(); ++q) {
        if (q != j) gap = std::min(gap, 0.5 * std::abs(w[q] - w[j]));
    }
    seed = w[j] * (1.0 + 1e-3 * (u(rng) - 0.5));
    return std::abs(seed - w[j]) <= 0.5 * gap;
}

// `trials` seeded systems of m_min to m_min + 2 items at random places, tuned to random modes
// or detuned, with beam damping, refined from the first-order model: every refined pole equals
// the dense eigen-solution's to 1e-10 and every residue to 1e-9 of the item's largest, as in
// RefinedFirstOrderModelIsTheExactOne (Newton's stopping rule leaves an error far below both:
// a step below 1e-10 |s|, or an estimated 1e-14 |s| in the quadratic regime). Returns how many
// systems were checked (the others fall back to the exact model).
int check_refined_random_systems(int m_min, int trials, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    int checked = 0;
    for (int trial = 0; trial < trials; ++trial) {
        const int m = m_min + trial % 3;
        const System s = random_system(rng, m);
        const Point xp = paper::beam().L() * (0.1 + 0.8 * u(rng));
        PoleModel fo;
        if (!first_order_model(s, xp, fo)) continue;
        const PoleModel ex = exact_pole_model(s, xp);
        EXPECT_EQ(fo.size(), ex.size());
        if (fo.size() != ex.size()) continue;
        // a cluster too far off: the exact model is taken there
        if (!refine_poles(s, fo, all_poles(fo))) continue;
        ++checked;
        for (Eigen::Index j = 0; j < fo.size(); ++j) {
            Eigen::Index k = 0;
            (ex.poles.array() - fo.poles[j]).abs().minCoeff(&k);
            EXPECT_LT(std::abs(ex.poles[k] - fo.poles[j]), 1e-10 * std::abs(ex.poles[k]))
                << trial << " " << j;
            for (int r = 0; r < m; ++r) {
                const double scale = ex.residues.row(r).cwiseAbs().maxCoeff();
                EXPECT_LT(std::abs(ex.residues(r, k) - fo.residues(r, j)), 1e-9 * scale)
                    << trial << " " << j << " " << r;
            }
        }
    }
    return checked;
}

}  // namespace

TEST(Poles, RefinedPolesOfManyItemsAreExact) {
    // 4 to 6 items: characteristic matrices larger than 2 x 2 (Newton on the eigenvalue nearest
    // zero)
    const int checked = check_refined_random_systems(4, 12, 7);
    EXPECT_GE(checked, 8) << checked;  // most systems take this path, not a fallback
}

TEST(Poles, RefinedPolesOfSixToEightItemsAreExact) {
    // 6 to 8 items: Newton on the eigenvalue nearest zero with the matrix factored once per
    // root where that converges fast (Characteristic::frozen_root, from 6 items on)
    const int checked = check_refined_random_systems(6, 12, 13);
    EXPECT_GE(checked, 8) << checked;
}

namespace {

// A structure by modal data with n modes in nearly repeated pairs (a symmetric floor's): n/2
// frequencies uniform in [1, 60] x 2π·5 rad/s, each with a partner 1e-4 to 2e-2 above it
// (log-uniform), modal damping 1 %, standard normal shapes at m + 1 points; m items, each
// within ±5 % of one of the ten lowest modes, mass 0.002 to 0.02, damping ratio 2 %. The items
// couple several modes at once, so the first-order poles of a pair can be off by more than
// their spacing (python's random_systems.modal_systems draws the same kind).
System modal_system(std::mt19937_64& rng, int n, int m) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::normal_distribution<double> g(0.0, 1.0);
    const double w1 = 2.0 * kPi * 5.0;
    std::vector<double> w;
    for (int k = 0; k < n / 2; ++k) {
        const double base = w1 * (1.0 + 59.0 * u(rng));
        w.push_back(base);
        w.push_back(base * (1.0 + std::exp(std::log(1e-4) + u(rng) * std::log(200.0))));
    }
    std::sort(w.begin(), w.end());
    const Eigen::VectorXd freq = Eigen::Map<const Eigen::VectorXd>(w.data(), n);
    std::vector<ModalStructure::NamedShapes> points;
    for (int k = 0; k <= m; ++k) {
        Eigen::VectorXd phi(n);
        for (int i = 0; i < n; ++i) phi[i] = g(rng);
        points.emplace_back("p" + std::to_string(k), phi);
    }
    auto structure =
        std::make_shared<ModalStructure>(freq, points, Eigen::VectorXd::Constant(n, 0.01));
    std::vector<Equipment> items;
    for (int r = 0; r < m; ++r) {
        const double wr =
            freq[static_cast<Eigen::Index>(10 * u(rng))] * (1.0 + 0.1 * (u(rng) - 0.5));
        const double mass = 0.002 * std::exp(u(rng) * std::log(10.0));
        items.emplace_back(mass, mass * wr * wr, 2.0 * 0.02 * mass * wr,
                           Point("p" + std::to_string(r)));
    }
    return System(structure, items, n, 0.0);
}

}  // namespace

TEST(Poles, RootsOfNearlyRepeatedModesGoToTheirGroup) {
    // Structures by modal data with nearly repeated modes, 60 to 100 modes and 4 to 8 items:
    // where a first-order pole lies farther from its root than half the distance to the next
    // pole, the refinement finds the root among the poles near it (refine_poles' second pass).
    // Every pole of every system is refined; each equals a different exact eigenvalue to 1e-10
    // and its residues the exact ones to 1e-9 of the item's largest, as in
    // check_refined_random_systems.
    std::mt19937_64 rng(20261224);
    int checked = 0, beyond = 0;
    for (int trial = 0; trial < 10; ++trial) {
        const int n = 60 + 10 * (trial % 5), m = 4 + trial % 5;
        const System s = modal_system(rng, n, m);
        const Point xp("p" + std::to_string(m));
        PoleModel fo;
        if (!first_order_model(s, xp, fo)) continue;
        const PoleModel ex = exact_pole_model(s, xp);
        ASSERT_EQ(fo.size(), ex.size());
        // the poles the first pass alone would miss: the exact root nearest to the seed no
        // nearer than half the distance to the next pole
        for (Eigen::Index j = 0; j < fo.size(); ++j) {
            double gap = HUGE_VAL;
            for (Eigen::Index q = 0; q < fo.size(); ++q) {
                if (q != j) gap = std::min(gap, std::abs(fo.poles[q] - fo.poles[j]));
            }
            beyond += (ex.poles.array() - fo.poles[j]).abs().minCoeff() >= 0.5 * gap;
        }
        ASSERT_TRUE(refine_poles(s, fo, all_poles(fo))) << trial;
        ++checked;
        std::vector<char> taken(static_cast<std::size_t>(ex.size()), 0);
        for (Eigen::Index j = 0; j < fo.size(); ++j) {
            Eigen::Index k = 0;
            (ex.poles.array() - fo.poles[j]).abs().minCoeff(&k);
            EXPECT_LT(std::abs(ex.poles[k] - fo.poles[j]), 1e-10 * std::abs(ex.poles[k]))
                << trial << " " << j;
            EXPECT_FALSE(taken[static_cast<std::size_t>(k)]) << trial << " " << j;
            taken[static_cast<std::size_t>(k)] = 1;
            for (int r = 0; r < m; ++r) {
                const double scale = ex.residues.row(r).cwiseAbs().maxCoeff();
                EXPECT_LT(std::abs(ex.residues(r, k) - fo.residues(r, j)), 1e-9 * scale)
                    << trial << " " << j << " " << r;
            }
        }
    }
    EXPECT_GE(checked, 8) << checked;
    EXPECT_GE(beyond, 5) << beyond;  // the second pass is exercised
}

TEST(Poles, BlockShiftGivesTheRootsOfTheFactoredShift) {
    // 12 to 14 and 28 to 30 items: frozen_root's shift is the block of factor_block() (the
    // items coupled most strongly, the others by their diagonal, with Olsen's correction) where
    // the items left out couple weakly. Its roots and residues are those of the same iteration
    // on the LU of A (validated against the dense eigen-solution above): the two stop by the
    // same rule (a step below 1e-14 |s|, the null vector's direction settled to 1e-13), so they
    // agree to some 1e-13 of |s| and of the item's largest residue; 1e-11 leaves a hundredfold
    // margin for the conditioning of clusters. The poles are also the dense eigen-solution's to
    // 1e-10 |s|, as above. The residues are held to the LU path, not to the dense solution: on
    // one of these systems (a cluster near mode 2) both paths, alike to 1e-13, differ from the
    // dense residues by slightly more than the 1e-9 used above, so at this size the dense
    // solver's own error is of that order.
    std::mt19937_64 rng(17);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    int checked = 0, block_roots = 0;
    for (int trial = 0; trial < 9; ++trial) {
        const int m = trial < 6 ? 12 + trial % 3 : 28 + trial % 3;
        const System s = random_system(rng, m);
        const Point xp = paper::beam().L() * (0.1 + 0.8 * u(rng));
        PoleModel block;
        if (!first_order_model(s, xp, block)) continue;
        PoleModel lu = block;
        const std::vector<Eigen::Index> all = all_poles(block);
        detail::Characteristic with_block(s, xp), with_lu(s, xp);
        with_lu.allow_block_shift(false);
        const bool ok_block = refine_poles(with_block, block, all);
        const bool ok_lu = refine_poles(with_lu, lu, all);
        EXPECT_EQ(ok_block, ok_lu) << trial;
        EXPECT_EQ(with_lu.block_roots(), 0);
        if (!ok_block || !ok_lu) continue;
        block_roots += with_block.block_roots();
        ++checked;
        const PoleModel ex = exact_pole_model(s, xp);
        ASSERT_EQ(ex.size(), block.size());
        for (Eigen::Index j = 0; j < block.size(); ++j) {
            EXPECT_LT(std::abs(block.poles[j] - lu.poles[j]), 1e-11 * std::abs(lu.poles[j]))
                << trial << " " << j;
            Eigen::Index k = 0;
            (ex.poles.array() - block.poles[j]).abs().minCoeff(&k);
            EXPECT_LT(std::abs(ex.poles[k] - block.poles[j]), 1e-10 * std::abs(ex.poles[k]))
                << trial << " " << j;
        }
        for (int r = 0; r < m; ++r) {
            const double scale = lu.residues.row(r).cwiseAbs().maxCoeff();
            for (Eigen::Index j = 0; j < block.size(); ++j) {
                EXPECT_LT(std::abs(block.residues(r, j) - lu.residues(r, j)), 1e-11 * scale)
                    << trial << " " << j << " " << r;
            }
        }
    }
    EXPECT_GE(checked, 6) << checked;
    EXPECT_GE(block_roots, 100) << block_roots;  // the block path is taken, not only the LU
}

TEST(Poles, ARootDividedOutIsNotFoundAgain) {
    // Identical items at one point: their relative motions leave the beam at rest, so the
    // item's own pole s_i is a root of multiplicity m - 1, and first order puts m - 1 seeds on
    // it. A search with s_i divided out used to end on s_i again, or creep back to it for all
    // its 50 steps (the quotient's Newton converges only linearly to a multiple root), each
    // step an LU, search after search: 30 such items took 3.4e9 instructions, 25 times the
    // cost of the exact model the estimate then falls back to (docs/performance.md).
    for (int m : {3, 4, 8}) {
        const Equipment e = paper::item(0.01, 0.0, 0.02);
        const System s(paper::beam(), std::vector<Equipment>(static_cast<std::size_t>(m), e), 10);
        const double w = std::sqrt(e.stiffness() / e.mass());
        const double xi = e.damping_ratio();
        const cd s_i(-xi * w, w * std::sqrt(1.0 - xi * xi));
        detail::Characteristic ch(s, paper::kXp);
        cd root;
        ASSERT_TRUE(ch.root(s_i, {}, 0.1 * std::abs(s_i), root)) << m;
        EXPECT_LT(std::abs(root - s_i), kSameRoot * std::abs(s_i)) << m;
        EXPECT_FALSE(ch.root(s_i, {s_i}, 0.1 * std::abs(s_i), root)) << m << " " << root;
    }
}

TEST(Poles, RefinedPolesOfFewItemsAreExact) {
    // 1 to 3 items: near the low modes the matrix is 2 x 2 or smaller (Newton on det A)
    const int checked = check_refined_random_systems(1, 30, 11);
    EXPECT_GE(checked, 20) << checked;
}

TEST(Poles, UndampedRootsAreTheExactFrequencies) {
    // Characteristic::undamped_root (real arithmetic on A(iω)) from a seed 1e-3 off each exact
    // undamped frequency of the lowest six (exact_modes, the dense symmetric eigen-solution),
    // on 24 seeded systems of 1 to 6 items: both of its paths (det A where A is 2 x 2 or
    // smaller, the eigenvalue nearest zero above). Tolerance 1e-9 relative: the dense solver's
    // own error in ω_j is about eps (Ω_20/ω_j)², 2e-11 for the lowest, and Newton's stopping
    // rule leaves 1e-14.
    std::mt19937_64 rng(23);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    int large = 0, small = 0;
    for (int trial = 0; trial < 24; ++trial) {
        const int m = 1 + trial % 6;
        const System s = random_system(rng, m);
        const Eigen::VectorXd w = exact_modes(s).frequencies;
        detail::Characteristic ch(s, paper::beam().L() * (0.1 + 0.8 * u(rng)));
        for (Eigen::Index j = 0; j < 6; ++j) {
            double seed = 0.0, gap = 0.0;
            if (!undamped_seed(w, j, rng, seed, gap)) continue;
            double root = 0.0;
            ASSERT_TRUE(ch.undamped_root(seed, gap, root)) << trial << " " << j;
            EXPECT_LT(std::abs(root - w[j]), 1e-9 * w[j]) << trial << " " << j;
            // the kept modes: those near i seed (the damping shifts their poles by O(zeta^2),
            // far less than the radius)
            (static_cast<int>(ch.near(cd(0.0, seed), gap).size()) + m > 2 ? large : small) += 1;
        }
    }
    EXPECT_GE(large, 40);  // both paths taken
    EXPECT_GE(small, 10);
}

TEST(Poles, UndampedRootsOfManyItemsAreTheExactFrequencies) {
    // From sixteen items on, undamped_root is frozen_root with the damping zeroed (the block
    // shift, complex arithmetic on the real A(iω)): the same roots as the real path and as the
    // dense solution, on 6 seeded systems of 16 to 18 and 28 to 30 items; tolerances as above
    // (the dense solver's error, 1e-9; the two iterations' stopping rules, 1e-12 between them)
    std::mt19937_64 rng(31);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    int checked = 0, block_roots = 0;
    for (int trial = 0; trial < 6; ++trial) {
        const int m = trial < 4 ? 16 + trial % 3 : 28 + trial % 3;
        const System s = random_system(rng, m);
        const Eigen::VectorXd w = exact_modes(s).frequencies;
        const Point xp = paper::beam().L() * (0.1 + 0.8 * u(rng));
        detail::Characteristic with_block(s, xp), real_path(s, xp);
        real_path.allow_block_shift(false);
        for (Eigen::Index j = 0; j < 8; ++j) {
            double seed = 0.0, gap = 0.0;
            if (!undamped_seed(w, j, rng, seed, gap)) continue;
            double a = 0.0, b = 0.0;
            ASSERT_TRUE(with_block.undamped_root(seed, gap, a)) << trial << " " << j;
            ASSERT_TRUE(real_path.undamped_root(seed, gap, b)) << trial << " " << j;
            EXPECT_LT(std::abs(a - w[j]), 1e-9 * w[j]) << trial << " " << j;
            EXPECT_LT(std::abs(a - b), 1e-12 * w[j]) << trial << " " << j;
            ++checked;
        }
        block_roots += with_block.block_roots();
        EXPECT_EQ(real_path.block_roots(), 0);
    }
    EXPECT_GE(checked, 24) << checked;
    EXPECT_GE(block_roots, 36) << block_roots;  // the block path is taken, not only the LU
}

namespace {

// Whether the envelope's window of s under load was found from its own model's roots (false
// where the perturbation analysis refuses s or the exact model is taken, whose window is exact
// anyway); there it equals default_t_end's from the exact modes to round-off.
bool window_is_default(const System& s, const ImpactLoad& load, int trial) {
    EnvelopeOptions o;
    o.bound = false;
    std::vector<EnvelopeEstimate> e;
    try {
        e = envelope_estimate(s, load, o);
    } catch (const std::invalid_argument&) {
        return false;
    }
    if (e[0].modes != "perturbation") return false;
    EXPECT_NEAR(e[0].t_end / default_t_end(s, load), 1.0, 1e-9) << trial;
    return true;
}

}  // namespace

TEST(Envelope, DefaultWindowIsTheExactMethodsWindowOnRandomSystems) {
    // the window from the undamped roots (undamped_root, seeded by the first-order model)
    // equals default_t_end's from the exact modes, to round-off, on 12 seeded systems
    std::mt19937_64 rng(29);
    const ImpactLoad load = ImpactLoad::rectangular(1.0, 0.05, 90.0);
    int checked = 0;
    for (int trial = 0; trial < 12; ++trial) {
        const System s = random_system(rng, 1 + trial % 4);
        checked += window_is_default(s, load, trial);
    }
    EXPECT_GE(checked, 8);
}

TEST(Envelope, DefaultWindowIsTheExactMethodsWindowOnModalData) {
    // The window of nearly repeated modes (its closest pair's first-order frequencies can be off
    // by more than their gap; where an undamped root is not found in its disc, the exact modes
    // give the window): the same as default_t_end's from the exact modes, to round-off, on the
    // modal systems of RootsOfNearlyRepeatedModesGoToTheirGroup.
    std::mt19937_64 rng(20261226);
    int checked = 0;
    for (int trial = 0; trial < 8; ++trial) {
        const int n = 60 + 10 * (trial % 5), m = 4 + trial % 5;
        const System s = modal_system(rng, n, m);
        const ImpactLoad load = ImpactLoad::half_sine(1.0, 0.05, Point("p" + std::to_string(m)));
        checked += window_is_default(s, load, trial);
    }
    EXPECT_GE(checked, 6) << checked;
}

TEST(Poles, UndampedCountIsTheNumberOfExactFrequenciesBelow) {
    // Characteristic::undamped_count (Sylvester's law of inertia on T(iω)) against the dense
    // eigen-solution (exact_modes): at the midpoint of every gap between consecutive exact
    // frequencies it is the number below, and on either side of each frequency, a tenth of its
    // gaps off, too. Beam systems of 1 to 6 items and modal data with nearly repeated pairs
    // of 4 to 8 items. No tolerance: a count is exact where ω is not within round-off of a
    // root (the points are at least 1e-5 of a frequency from any: the modal pairs' gaps are
    // 1e-4 of theirs and more).
    std::mt19937_64 rng(20261224);
    int checked = 0;
    for (int trial = 0; trial < 16; ++trial) {
        const bool modal = trial % 2 == 1;
        const int m = modal ? 4 + trial % 5 : 1 + trial % 6;
        const System s =
            modal ? modal_system(rng, 60 + 10 * (trial % 3), m) : random_system(rng, m);
        const Eigen::VectorXd w = exact_modes(s).frequencies;  // ascending
        detail::Characteristic ch(s, modal ? Point("p" + std::to_string(m)) : Point(1.0));
        for (Eigen::Index j = 0; j < w.size(); ++j) {
            const double below = j == 0 ? w[0] : w[j] - w[j - 1];
            const double above = j + 1 == w.size() ? w[j] : w[j + 1] - w[j];
            const int k = static_cast<int>(j);
            EXPECT_EQ(ch.undamped_count(w[j] - 0.1 * below), k) << trial << " " << j;
            EXPECT_EQ(ch.undamped_count(w[j] + 0.1 * above), k + 1) << trial << " " << j;
            if (j + 1 < w.size()) {
                EXPECT_EQ(ch.undamped_count(0.5 * (w[j] + w[j + 1])), k + 1) << trial << " " << j;
            }
            ++checked;
        }
    }
    EXPECT_GT(checked, 500);
}

TEST(Envelope, WindowOfNearlyRepeatedModesIsCountedNotSolvedDensely) {
    // Where Newton misses an undamped root of a nearly repeated pair in its disc, the window's
    // root count settles the cluster around it (or proves the rule's cap) instead of the dense
    // eigen-solution: on 12 seeded modal systems of 60 to 160 modes and 2 to 8 items the window
    // is default_t_end's to 1e-9 (the dense solver's error in a gap the rule does not cap,
    // about eps (w_max/w_1)² w_1 / (2 gap) <= 500 eps (w_max/w_1)², is at most 4e-10 here),
    // none takes the exact modes, and at least eight take the count.
    std::mt19937_64 rng(20261225);
    int counted = 0, checked = 0;
    for (int trial = 0; trial < 12; ++trial) {
        const int n = 60 + 20 * (trial % 6), m = 2 + trial % 7;
        const System s = modal_system(rng, n, m);
        const Point xp("p" + std::to_string(m));
        PoleModel fo;
        if (!first_order_model(s, xp, fo)) continue;
        const ImpactLoad load = ImpactLoad::rectangular(1.0, 0.02, xp);
        detail::WindowBuffers buf;
        detail::WindowRoute route = detail::WindowRoute::model;
        const double t = detail::model_window(s, fo, load.duration(), nullptr, buf, &route);
        EXPECT_NEAR(t / default_t_end(s, load), 1.0, 1e-9) << trial;
        EXPECT_NE(static_cast<int>(route), static_cast<int>(detail::WindowRoute::exact_modes))
            << trial;
        counted += route == detail::WindowRoute::counted;
        ++checked;
    }
    EXPECT_GE(checked, 10);
    EXPECT_GE(counted, 8) << counted;
}

TEST(Poles, PerturbationShapesOfAnySignAreThePerturbationModes) {
    // the pole model's perturbation modes skip only the sign convention: every frequency is
    // the same and every shape the same or negated, exactly (a negation is exact)
    std::mt19937_64 rng(31);
    int checked = 0;
    for (int trial = 0; trial < 24; ++trial) {
        const System s = random_system(rng, 1 + trial % 6);
        ModalResult signed_modes;
        try {
            signed_modes = perturbation_modes(s, kDefaultTuningThreshold);
        } catch (const std::invalid_argument&) {
            continue;
        }
        ModalResult any;
        detail::perturbation_modes_any_sign(s, kDefaultTuningThreshold, any, false);
        ++checked;
        ASSERT_EQ(any.frequencies, signed_modes.frequencies) << trial;
        for (Eigen::Index j = 0; j < any.shapes.cols(); ++j) {
            const bool same = any.shapes.col(j) == signed_modes.shapes.col(j);
            const bool negated = any.shapes.col(j) == -signed_modes.shapes.col(j);
            EXPECT_TRUE(same || negated) << trial << " " << j;
        }
    }
    EXPECT_GE(checked, 18);
}

TEST(Poles, FirstOrderPolesOfSingleModesAreTheirDenseRayleighQuotients) {
    // A pole of its own (no Ritz group) is the root of ψᵀM̄ψ s² + ψᵀC̄ψ s + ψᵀK̄ψ = 0 of its
    // perturbation mode ψ, with beam residues ψ_b (ψᵀP)/(ψᵀM̄ψ (s − s̄)) and item residues
    // either the cluster row ψ_r β or the item's own equation κ_r y_r/(m_r s² + κ_r) β,
    // y_r = Σ_i φ_i(x_r) ψ_i. Here every product is formed with the dense matrices of Eq. 1.6
    // (System::M, C, K), independently of the model's structured ones that skip the zero beam
    // entries. Both sides are a few dozen operations on numbers of one scale: 1e-12 relative.
    std::mt19937_64 rng(37);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    int poles = 0;
    for (int trial = 0; trial < 24; ++trial) {
        const System s = random_system(rng, 1 + trial % 6);
        const Point xp = paper::beam().L() * (0.1 + 0.8 * u(rng));
        PoleModel fo;
        ModalResult pm;
        try {
            fo = first_order_pole_model(s, xp, kDefaultTuningThreshold, true);
            pm = perturbation_modes(s, kDefaultTuningThreshold);
        } catch (const std::invalid_argument&) {
            continue;
        }
        const int m = s.n_equipment(), n = s.n_modes(), N = m + n;
        const Eigen::VectorXd P = s.load_vector(xp);
        std::vector<cd> dense(static_cast<std::size_t>(N));
        for (int j = 0; j < N; ++j) {
            const Eigen::VectorXd psi = pm.shapes.col(j);
            const double Md = psi.dot(s.M() * psi), Cd = psi.dot(s.C() * psi);
            const double Kd = psi.dot(s.K() * psi);
            const double im = std::sqrt(std::max(0.0, 4.0 * Md * Kd - Cd * Cd)) / (2.0 * Md);
            dense[static_cast<std::size_t>(j)] = cd(-Cd / (2.0 * Md), im);
        }
        for (Eigen::Index p = 0; p < fo.size(); ++p) {
            if (fo.groups[static_cast<std::size_t>(p)] != -1 || fo.weights[p] != 2.0) continue;
            const cd sp = fo.poles[p];
            int j = 0;
            for (int q = 1; q < N; ++q) {
                if (std::abs(dense[static_cast<std::size_t>(q)] - sp) <
                    std::abs(dense[static_cast<std::size_t>(j)] - sp)) {
                    j = q;
                }
            }
            ++poles;
            EXPECT_LT(std::abs(dense[static_cast<std::size_t>(j)] - sp), 1e-12 * std::abs(sp))
                << trial << " " << p;
            const Eigen::VectorXd psi = pm.shapes.col(j);
            const double Md = psi.dot(s.M() * psi);
            const cd beta = psi.dot(P) / (Md * cd(0.0, 2.0 * sp.imag()));
            const Eigen::VectorXcd beam = psi.tail(n).cast<cd>() * beta;
            const double scale = beam.cwiseAbs().maxCoeff();
            EXPECT_LT((fo.all_residues.col(p).tail(n) - beam).cwiseAbs().maxCoeff(), 1e-12 * scale)
                << trial << " " << p;
            const Eigen::VectorXd y = s.mode_shapes_at_items() * psi.tail(n);
            for (int r = 0; r < m; ++r) {
                const Equipment& e = s.equipment()[static_cast<std::size_t>(r)];
                const cd kap = e.stiffness() + e.damping() * sp;
                const cd own = kap * y[r] / (e.mass() * sp * sp + kap) * beta;
                const cd row = psi[r] * beta;
                const cd got = fo.residues(r, p);
                const double tol = 1e-12 * std::max(std::abs(own), std::abs(row));
                EXPECT_TRUE(std::abs(got - own) <= tol || std::abs(got - row) <= tol)
                    << trial << " " << p << " " << r;
            }
        }
    }
    EXPECT_GE(poles, 300);
}

// detail::stable_sort gives std::stable_sort's order: 400 seeded arrays of 0 to 300 keys with
// many ties (each element carries its position, so that any instability shows), one buffer
// reused throughout.
TEST(Internal, StableSortIsTheStandardStableSort) {
    std::mt19937_64 rng(20261222);
    std::vector<std::pair<int, int>> buffer;
    for (int trial = 0; trial < 400; ++trial) {
        const int n = static_cast<int>(rng() % 301);
        const int keys = 1 + static_cast<int>(rng() % 12);
        std::vector<std::pair<int, int>> a(static_cast<std::size_t>(n));
        for (int i = 0; i < n; ++i) {
            a[static_cast<std::size_t>(i)] = {static_cast<int>(rng() % keys), i};
        }
        if (trial % 5 == 0) std::sort(a.begin(), a.end());  // already sorted runs
        auto expected = a;
        const auto by_key = [](const std::pair<int, int>& x, const std::pair<int, int>& y) {
            return x.first > y.first;
        };
        std::stable_sort(expected.begin(), expected.end(), by_key);
        detail::stable_sort(a.begin(), a.end(), by_key, buffer);
        ASSERT_EQ(a, expected) << trial;
    }
}
