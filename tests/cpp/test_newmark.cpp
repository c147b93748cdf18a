// Newmark integrator: one-degree-of-freedom checks, convergence order, energy, impulse.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "beamequip/beam.hpp"
#include "beamequip/errors.hpp"
#include "beamequip/newmark.hpp"
#include "paper.hpp"

using namespace beamequip;

namespace {

// Bare beam with one mode: U'' + W^2 U = phi_1(x_p) p(t), an SDOF oscillator.
struct OneMode {
    Beam beam = paper::beam();
    System system{beam, {}, 1};
    double W = beam.frequency(1);
    double phi_p = beam.mode_shape(1, 90.0);
};

// Exact U(t) of the undamped SDOF under a rectangular pulse F on [0, td].
double exact_rect(double W, double F, double td, double t) {
    const double st = F / (W * W);
    if (t <= td) return st * (1.0 - std::cos(W * t));
    return st * (std::cos(W * (t - td)) - std::cos(W * t));
}
}  // namespace

TEST(Newmark, OneModePeakIsTwiceStatic) {
    // A rectangular pulse longer than T_1/2 drives the undamped mode to twice its static value.
    OneMode c;
    const ImpactLoad load = paper::pulse(1000.0);
    NewmarkOptions o;
    o.dt = 1e-5;
    o.t_end = 0.1;
    const TimeHistory h = newmark(c.system, load, o);
    const double peak = h.displacement.col(0).cwiseAbs().maxCoeff();
    // Phase error of average acceleration ~ (W dt)^2 / 12 ~ 2e-6: the peak is resolved to
    // 1 - cos(W dt / 2) ~ 3e-7 of its value.
    EXPECT_NEAR(peak, 2.0 * c.phi_p * 1000.0 / (c.W * c.W), 2e-5 * peak);
}

TEST(Newmark, SecondOrderConvergence) {
    OneMode c;
    const double F = c.phi_p * 1000.0, td = 0.0213;  // a jump between grid points
    const ImpactLoad load = ImpactLoad::rectangular(1000.0, td, 90.0);
    double err[3];
    const double dts[3] = {4e-4, 2e-4, 1e-4};
    for (int k = 0; k < 3; ++k) {
        NewmarkOptions o;
        o.dt = dts[k];
        o.t_end = 0.2;
        const TimeHistory h = newmark(c.system, load, o);
        double e = 0.0;
        for (Eigen::Index i = 0; i < h.t.size(); ++i) {
            e = std::max(e, std::abs(h.displacement(i, 0) - exact_rect(c.W, F, td, h.t[i])));
        }
        err[k] = e;
    }
    const double p1 = std::log2(err[0] / err[1]), p2 = std::log2(err[1] / err[2]);
    EXPECT_NEAR(p1, 2.0, 0.2);
    EXPECT_NEAR(p2, 2.0, 0.2);
}

TEST(Newmark, EnergyConservedInFreeVibration) {
    // Average acceleration conserves the discrete energy of an undamped linear system exactly
    // once the load is zero: drift only by round-off.
    const Beam beam = paper::beam();
    const Equipment e(0.5, 9000.0, 0.0, 30.0);
    const System s(beam, {e}, 8);
    const ImpactLoad load = ImpactLoad::rectangular(1000.0, 0.01, 90.0);
    NewmarkOptions o;
    o.dt = 2e-4;
    o.t_end = 0.5;
    const TimeHistory h = newmark(s, load, o);
    auto energy = [&](Eigen::Index i) {
        const Eigen::VectorXd u = h.displacement.row(i).transpose();
        const Eigen::VectorXd v = h.velocity.row(i).transpose();
        return 0.5 * v.dot(s.M() * v) + 0.5 * u.dot(s.K() * u);
    };
    const double e0 = energy(100);  // t = 0.02 s, after the load
    for (Eigen::Index i = 100; i < h.t.size(); i += 97) EXPECT_NEAR(energy(i), e0, 1e-10 * e0);
}

TEST(Newmark, PeakMatchesHistory) {
    const Beam beam = paper::beam();
    const System s(beam, {paper::item()}, 5);
    const ImpactLoad load = paper::pulse(1000.0);
    NewmarkOptions o;
    o.dt = 1e-4;
    o.t_end = 0.6;
    const TimeHistory h = newmark(s, load, o);
    const Eigen::VectorXd peak = newmark_peak(s, load, o);
    EXPECT_DOUBLE_EQ(peak[0], h.displacement.col(0).cwiseAbs().maxCoeff());
}

TEST(Newmark, RejectsBadOptions) {
    OneMode c;
    const ImpactLoad load = paper::pulse();
    NewmarkOptions o;
    o.dt = 0.0;
    EXPECT_THROW(newmark_peak(c.system, load, o), std::invalid_argument);
    o.dt = 1e-3;
    o.t_end = 1e-4;
    EXPECT_THROW(newmark_peak(c.system, load, o), std::invalid_argument);
    const ImpactLoad outside = ImpactLoad::rectangular(1.0, 0.05, 200.0);
    o.t_end = 1.0;
    EXPECT_THROW(newmark_peak(c.system, outside, o), std::invalid_argument);
    // more steps than an int counts (kMaxSteps): the count overflowed and the peak came out 0
    o.dt = 1e-4;
    o.t_end = 3e5;
    try {
        newmark_peak(c.system, load, o);
        ADD_FAILURE() << "3e9 steps accepted";
    } catch (const InvalidArgument& e) {
        EXPECT_EQ(e.parameter(), "t_end");
    }
    // linear acceleration (beta = 1/6) beyond omega_max dt = 2 sqrt(3): the history blew up
    o.t_end = 1.0;
    o.beta = 1.0 / 6.0;
    o.dt = 4.0 / c.system.structure().frequencies(c.system.n_modes()).maxCoeff();
    try {
        newmark_peak(c.system, load, o);
        ADD_FAILURE() << "an unstable step accepted";
    } catch (const InvalidArgument& e) {
        EXPECT_EQ(e.parameter(), "dt");
    }
}

namespace {
// m items, item r tuned to beam mode r + 1 at one of its antinodes (bench/cpp/bench_core.cpp).
System tuned_items(int m, int n, double beam_damping, double xi) {
    const Beam b(1.728e10, 0.3729, 120.0);
    std::vector<Equipment> items;
    for (int r = 0; r < m; ++r) {
        const int k = r + 1, j = k / 3;
        const double x = r == 0 ? b.L() / 4 : b.L() * (2 * j + 1) / (2.0 * k);
        items.push_back(Equipment::tuned(b, k, r == 0 ? 0.01 : 0.001, x, 0.0, xi));
    }
    return System(b, items, n, beam_damping);
}
}  // namespace

TEST(Newmark, StructuredStepEqualsDenseStep) {
    // The structured step runs the same recurrence as the dense one; only the linear algebra
    // (Woodbury against a dense Cholesky) differs, so peaks and histories agree to round-off
    // amplified by the condition of K_eff and accumulated over the 3000 steps (measured
    // 1e-12 to 8e-12 of the largest displacement): 1e-10 relative, the bound of issue 12.
    const Beam b(1.728e10, 0.3729, 120.0);
    const ImpactLoad load = ImpactLoad::sampled(
        (Eigen::VectorXd(5) << 0.0, 0.01, 0.0213, 0.03, 0.05).finished(),
        (Eigen::VectorXd(5) << 1.0, -2.0, 3.0, 0.5, 1.0).finished(), 90.0);
    std::vector<System> systems = {
        tuned_items(1, 20, 0.0, 0.001), tuned_items(10, 50, 0.0, 0.001),
        tuned_items(3, 12, 0.02, 0.05), System(b, {}, 7, 0.01),
        // a heavy, stiff, strongly damped item (omega ~ 40 Omega_1) and a light soft one
        System(b, {Equipment(5.0, 5.0 * std::pow(40.0 * b.frequency(1), 2), 3e4, 17.0),
                   Equipment(0.01, 10.0, 0.3, 61.0)}, 15, 0.005)};
    for (std::size_t c = 0; c < systems.size(); ++c) {
        const System& s = systems[c];
        NewmarkOptions o;
        o.dt = 2e-4;
        o.t_end = 0.6;
        const TimeHistory hs = newmark(s, load, o);
        o.solver = NewmarkSolver::dense;
        const TimeHistory hd = newmark(s, load, o);
        const double scale = hd.displacement.cwiseAbs().maxCoeff();
        EXPECT_LT((hs.displacement - hd.displacement).cwiseAbs().maxCoeff(), 1e-10 * scale) << c << " diff " << (hs.displacement - hd.displacement).cwiseAbs().maxCoeff() / scale;
        EXPECT_LT((hs.acceleration - hd.acceleration).cwiseAbs().maxCoeff(),
                  1e-10 * hd.acceleration.cwiseAbs().maxCoeff()) << c;
        if (s.n_equipment() == 0) continue;
        const Eigen::VectorXd pd = newmark_peak(s, load, o);
        o.solver = NewmarkSolver::structured;
        const Eigen::VectorXd ps = newmark_peak(s, load, o);
        for (int r = 0; r < s.n_equipment(); ++r) {
            EXPECT_NEAR(ps[r], pd[r], 1e-10 * pd[r]) << "system " << c << " item " << r;
        }
    }
}
