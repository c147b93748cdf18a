// Model layer: beam, equipment, loads, assembly (Eq. 1.6) and exact modes.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "beamequip/beam.hpp"
#include "beamequip/equipment.hpp"
#include "beamequip/load.hpp"
#include "beamequip/modal.hpp"
#include "beamequip/system.hpp"
#include "paper.hpp"

using namespace beamequip;

namespace {
Beam paper_beam() { return paper::beam(); }
}  // namespace

TEST(Beam, PaperFundamentalFrequency) {
    // §5.2: T_1 = 0.0426 s, Omega_1 = 147.54 rad/s (docs/derivation.md (Part I) §7).
    const Beam b = paper_beam();
    EXPECT_NEAR(b.frequency(1), 147.54, 0.01);
    EXPECT_NEAR(2 * kPi / b.frequency(1), 0.04259, 1e-5);
    EXPECT_DOUBLE_EQ(b.frequency(3), 9.0 * b.frequency(1));
}

TEST(Beam, ModesAreMassNormalized) {
    // int_0^L rhoA phi_i phi_j dx = delta_ij, by the midpoint rule on 20000 cells
    // (error ~ (i pi h / L)^2 / 24 ~ 1e-8 for i <= 3).
    const Beam b = paper_beam();
    const int cells = 20000;
    const double h = b.L() / cells;
    for (int i = 1; i <= 3; ++i) {
        for (int j = 1; j <= 3; ++j) {
            double s = 0.0;
            for (int k = 0; k < cells; ++k) {
                const double x = (k + 0.5) * h;
                s += b.rhoA() * b.mode_shape(i, x) * b.mode_shape(j, x) * h;
            }
            EXPECT_NEAR(s, i == j ? 1.0 : 0.0, 1e-7);
        }
    }
}

TEST(Beam, RejectsBadInput) {
    EXPECT_THROW(Beam(-1.0, 1.0, 1.0), std::invalid_argument);
    EXPECT_THROW(Beam(1.0, 0.0, 1.0), std::invalid_argument);
    EXPECT_THROW(Beam(1.0, 1.0, std::nan("")), std::invalid_argument);
    const Beam b = paper_beam();
    EXPECT_THROW(b.mode_shape(0, 1.0), std::invalid_argument);
    EXPECT_THROW(b.mode_shape(1, 121.0), std::invalid_argument);
    try {
        Beam(-2.5, 1.0, 1.0);
        FAIL();
    } catch (const std::invalid_argument& e) {
        EXPECT_EQ(std::string(e.what()), "EI must be positive and finite, got -2.5");
    }
}

TEST(Equipment, TunedDefinitions) {
    const Beam b = paper_beam();
    const double x = b.L() / 4;
    const Equipment e = Equipment::tuned(b, 1, 0.01, x, 0.1, 0.05);
    const double s = std::sin(kPi * x / b.L());
    EXPECT_NEAR(2 * e.mass() / (b.rhoA() * b.L()) * s * s, 0.01, 1e-15);
    const double Omega = 0.5 * (e.frequency() + b.frequency(1));
    EXPECT_NEAR((e.frequency() - b.frequency(1)) / Omega, 0.1, 1e-14);
    EXPECT_NEAR(e.damping_ratio(), 0.05, 1e-15);
    EXPECT_THROW(Equipment::tuned(b, 0, 0.01, x), std::invalid_argument);
    EXPECT_THROW(Equipment::tuned(b, 1, -0.01, x), std::invalid_argument);
    EXPECT_THROW(Equipment::tuned(b, 2, 0.01, b.L() / 2), std::invalid_argument);  // node
    EXPECT_THROW(Equipment(1.0, 1.0, -1.0, 0.0), std::invalid_argument);
}

TEST(Load, EvaluateAndMoments) {
    const ImpactLoad r = paper::pulse(3.0);
    EXPECT_EQ(r.evaluate(-1e-9), 0.0);
    EXPECT_EQ(r.evaluate(0.0), 3.0);
    EXPECT_EQ(r.evaluate(0.05), 3.0);
    EXPECT_EQ(r.evaluate(0.050001), 0.0);
    // A step straddling the end of the pulse: impulse 3 * 0.004 of a 0.01 step.
    auto f = r.step_moments(0.046, 0.056);
    EXPECT_NEAR(0.5 * 0.01 * (f.first + f.second), 3.0 * 0.004, 1e-15);
    // Inside the pulse the moments reproduce the end values.
    f = r.step_moments(0.01, 0.02);
    EXPECT_NEAR(f.first, 3.0, 1e-12);
    EXPECT_NEAR(f.second, 3.0, 1e-12);
    const ImpactLoad tri = ImpactLoad::triangular(2.0, 1.0, 0.0);
    EXPECT_NEAR(tri.impulse(0.0, 2.0), 1.0, 1e-15);
    EXPECT_NEAR(tri.evaluate(0.25), 1.0, 1e-15);
    Eigen::VectorXd t(3), p(3);
    t << 0.0, 0.2, 0.1;
    p << 1.0, 1.0, 1.0;
    EXPECT_THROW(ImpactLoad::sampled(t, p, 0.0), std::invalid_argument);
    t << 0.0, 0.1, 0.2;
    p << 1.0, std::nan(""), 1.0;
    EXPECT_THROW(ImpactLoad::sampled(t, p, 0.0), std::invalid_argument);
    EXPECT_THROW(ImpactLoad::rectangular(1.0, 0.0, 0.0), std::invalid_argument);
}

TEST(System, AssemblyFollowsEq16) {
    const Beam b = paper_beam();
    const Equipment e(2.0, 5000.0, 3.0, 30.0);
    const System s(b, {e}, 4, 0.02);
    ASSERT_EQ(s.n_dof(), 5);
    for (int i = 0; i < 4; ++i) {
        const double phi_i = b.mode_shape(i + 1, 30.0);
        EXPECT_DOUBLE_EQ(s.K()(0, 1 + i), -5000.0 * phi_i);
        EXPECT_DOUBLE_EQ(s.C()(1 + i, 0), -3.0 * phi_i);
        for (int j = 0; j < 4; ++j) {
            const double phi_j = b.mode_shape(j + 1, 30.0);
            const double Om = b.frequency(i + 1);
            EXPECT_NEAR(s.K()(1 + i, 1 + j), (i == j ? Om * Om : 0.0) + 5000.0 * phi_i * phi_j,
                        1e-9 * Om * Om);
            EXPECT_NEAR(s.C()(1 + i, 1 + j), (i == j ? 0.04 * Om : 0.0) + 3.0 * phi_i * phi_j,
                        1e-12);
        }
    }
    EXPECT_DOUBLE_EQ(s.M()(0, 0), 2.0);
    EXPECT_DOUBLE_EQ(s.K()(0, 0), 5000.0);
    EXPECT_THROW(System(b, {Equipment(1.0, 1.0, 0.0, 130.0)}, 3), std::invalid_argument);
    EXPECT_THROW(System(b, {}, 0), std::invalid_argument);
    EXPECT_THROW(s.load_vector(-1.0), std::invalid_argument);
}

TEST(Modal, BareBeamAndOrthogonality) {
    const Beam b = paper_beam();
    const System bare(b, {}, 6);
    const ModalResult r = exact_modes(bare);
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(r.frequencies[i], b.frequency(i + 1), 1e-9 * b.frequency(i + 1));
    const Equipment e1 = Equipment::tuned(b, 1, 0.01, 30.0, 0.0, 0.01);
    const Equipment e2 = Equipment::tuned(b, 3, 0.05, 50.0, 0.1, 0.0);
    const System s(b, {e1, e2}, 10);
    const ModalResult q = exact_modes(s);
    const Eigen::MatrixXd I = q.shapes.transpose() * s.M() * q.shapes;
    EXPECT_LT((I - Eigen::MatrixXd::Identity(12, 12)).cwiseAbs().maxCoeff(), 1e-10);
    const Eigen::MatrixXd W = q.shapes.transpose() * s.K() * q.shapes;
    const Eigen::VectorXd w2 = q.frequencies.cwiseProduct(q.frequencies);
    EXPECT_LT((W - Eigen::MatrixXd(w2.asDiagonal())).cwiseAbs().maxCoeff() / w2.maxCoeff(), 1e-10);
    for (int j = 1; j < 12; ++j) EXPECT_GT(q.frequencies[j], q.frequencies[j - 1]);
}

TEST(Modal, AModeWithANodeAtTheItemKeepsItsFrequencyToRoundOff) {
    // An item at L/2 sits on a node of every even mode: its coupling there is the rounding of
    // sin(i pi / 2), ~1e-16, which moves Omega_i by ~1e-32 relative. The exact frequency of such
    // a mode is then Omega_i to the rounding of the Rayleigh quotient, a few eps (docs/
    // derivation.md Part I §2); the eigen-solver's own eigenvalue held it only to
    // eps lambda_max / lambda_i (mode 2 here: 2.3e-13 off, 1056 eps).
    const Beam b = paper_beam();
    const int n = 20;
    const System s(b, {Equipment::tuned(b, 1, 0.01, 60.0, 0.0, 0.01)}, n);
    const ModalResult r = exact_modes(s);
    for (int i = 2; i <= n; i += 2) {
        const double Om = b.frequency(i);
        double nearest = r.frequencies[0];
        for (Eigen::Index j = 1; j < r.frequencies.size(); ++j) {
            if (std::abs(r.frequencies[j] - Om) < std::abs(nearest - Om))
                nearest = r.frequencies[j];
        }
        EXPECT_LE(std::abs(nearest / Om - 1.0), 8.0 * std::numeric_limits<double>::epsilon()) << i;
    }
}
