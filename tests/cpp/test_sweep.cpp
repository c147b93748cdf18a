// Threaded sweeps: the same numbers on any number of threads, equal to one-off computations.
#include <gtest/gtest.h>

#include <atomic>

#include "beamequip/beam.hpp"
#include "beamequip/modal.hpp"
#include "beamequip/newmark.hpp"
#include "beamequip/peak.hpp"
#include "beamequip/perturbation.hpp"
#include "beamequip/propagator.hpp"
#include "beamequip/sweep.hpp"
#include "paper.hpp"

using namespace beamequip;

namespace {
struct Paper {
    Beam beam = paper::beam();
    ImpactLoad load = paper::pulse();
    System base = paper::system(0.01, 0.0, paper::kDampingRatio, 8);
};
}  // namespace

TEST(Sweep, ThreadsGiveIdenticalResults) {
    Paper p;
    SweepGrid grid;
    grid.mass_ratio = {0.001, 0.01};
    grid.detuning = {-0.2, -0.05, 0.0, 0.05, 0.2};
    grid.position = {30.0, 40.0};
    grid.damping_ratio = {0.001};
    SweepOptions o;
    o.t_end = 0.3;
    std::atomic<std::size_t> done{0};
    o.progress = &done;
    o.threads = 1;
    const SweepResult one = sweep(p.base, p.load, grid, o);
    EXPECT_EQ(done.load(), sweep_size(grid));
    o.threads = 2;
    const SweepResult two = sweep(p.base, p.load, grid, o);
    o.threads = 7;  // more threads than cores: still the same answer
    const SweepResult seven = sweep(p.base, p.load, grid, o);
    ASSERT_EQ(one.peaks.rows(), 20);
    EXPECT_EQ(one.peaks, two.peaks);  // bitwise: every configuration is computed alone
    EXPECT_EQ(one.peaks, seven.peaks);
    EXPECT_EQ(one.formula, two.formula);
}

TEST(Sweep, EqualsOneOffComputation) {
    Paper p;
    SweepGrid grid;
    grid.mass_ratio = {0.01};
    grid.detuning = {0.1};
    grid.position = {40.0};
    grid.damping_ratio = {0.02};
    SweepOptions o;
    o.methods = {"spectrum", "exact", "newmark"};
    o.t_end = 0.4;
    const SweepResult r = sweep(p.base, p.load, grid, o);
    const System s(p.beam, {Equipment::tuned(p.beam, 1, 0.01, 40.0, 0.1, 0.02)}, 8);
    const PeakEstimate est = peak_estimate(s, p.load, 3.0)[0];
    EXPECT_DOUBLE_EQ(r.peaks(0, 0), est.estimate);
    EXPECT_EQ(r.formula[0], est.formula);
    EXPECT_DOUBLE_EQ(r.peaks(0, 1), exact_peak(s, p.load, 1e-4, 0.4)[0]);
    NewmarkOptions no;
    no.t_end = 0.4;
    EXPECT_DOUBLE_EQ(r.peaks(0, 2), newmark_peak(s, p.load, no)[0]);
}

TEST(Sweep, RejectsBadGridBeforeWork) {
    Paper p;
    SweepGrid grid{{0.01}, {0.0}, {30.0}, {0.001}};
    SweepOptions o;
    grid.mass_ratio = {-0.01};
    EXPECT_THROW(sweep(p.base, p.load, grid, o), std::invalid_argument);
    grid.mass_ratio = {0.01};
    grid.position = {60.0};
    o.mode = 2;  // L/2 is a node of mode 2
    EXPECT_THROW(sweep(p.base, p.load, grid, o), std::invalid_argument);
    o.mode = 1;
    grid.position = {30.0};
    o.methods = {"spline"};
    EXPECT_THROW(sweep(p.base, p.load, grid, o), std::invalid_argument);
    o.methods = {"exact"};
    o.item = 3;
    EXPECT_THROW(sweep(p.base, p.load, grid, o), std::invalid_argument);
}

TEST(Sweep, AnEmptyAxisKeepsTheBaseItemsValue) {
    // the base item (gamma 0.01, alpha 0, x = L/4, xi 0.001 against mode 1): empty axes and
    // mode 0 (the nearest beam mode) reproduce it exactly
    Paper p;
    SweepOptions o;
    o.methods = {"spectrum"};
    o.mode = 0;
    const SweepResult r = sweep(p.base, p.load, SweepGrid{}, o);
    ASSERT_EQ(r.peaks.rows(), 1);
    EXPECT_EQ(r.shape, (std::vector<Eigen::Index>{1, 1, 1, 1}));
    const double single =
        peak_estimate(p.base, p.load, 3.0)[0].estimate;
    EXPECT_NEAR(r.peaks(0, 0), single, 1e-12 * single);
    EXPECT_EQ(p.beam.nearest_mode(p.beam.frequency(3) * 1.1), 3);
    EXPECT_EQ(p.beam.nearest_mode(1.0), 1);
}

TEST(Sweep, ErrorInsideAWorkerReachesTheCaller) {
    // gamma = 5 makes the perturbation block indefinite: spectrum estimation throws inside a
    // worker thread; the sweep must rethrow it, not crash or return garbage.
    Paper p;
    SweepGrid grid{{0.01, 5.0}, {0.0, 0.01}, {30.0}, {0.001}};
    SweepOptions o;
    o.methods = {"spectrum"};
    o.threads = 2;
    EXPECT_THROW(sweep(p.base, p.load, grid, o), std::invalid_argument);
}
