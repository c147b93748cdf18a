// Newmark integrator: one-degree-of-freedom checks, convergence order, energy, impulse.
#include <gtest/gtest.h>

#include <cmath>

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
}
