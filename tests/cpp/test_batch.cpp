// Batches of configurations (a Monte Carlo run's samples): each configuration's peak equals
// peak_response on its own system and load, whatever the number of threads; a cancelled batch
// stops early and says which configurations ran; bad values are named with their index. Also
// the sweep's chunks ([begin, end) of the grid) and its cancellation, on the same pool.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "beamequip/analysis.hpp"
#include "beamequip/batch.hpp"
#include "beamequip/sweep.hpp"
#include "paper.hpp"

using namespace beamequip;

namespace {

// Ten configurations of the paper's system: the item's frequency across the tuning peak, its
// damping ratio, mass and position, and the pulse's amplitude, duration and position all vary.
Variations ten() {
    const double w1 = paper::beam().frequency(1);
    Variations v;
    for (int k = 0; k < 10; ++k) {
        v.frequency.push_back(w1 * (0.9 + 0.02 * k));
        v.damping_ratio.push_back(0.001 + 0.002 * k);
        v.mass.push_back(0.02 + 0.001 * k);
        v.position.push_back(25.0 + k);
        v.load_amplitude.push_back(1.0 + 0.1 * k);
        v.load_duration.push_back(0.04 + 0.002 * k);
        v.load_position.push_back(85.0 + k);
    }
    return v;
}

}  // namespace

TEST(Batch, EachPeakEqualsPeakResponseOfItsOwnSystem) {
    const System base = paper::system();
    const ImpactLoad load = paper::pulse();
    const Variations v = ten();
    BatchOptions o;
    o.methods = {"envelope", "exact", "spectrum"};
    o.threads = 2;
    const BatchResult r = evaluate_batch(base, load, v, o);
    ASSERT_TRUE(r.complete);
    ASSERT_EQ(r.peaks.rows(), 10);
    for (std::size_t k = 0; k < 10; ++k) {
        // the system and load built by hand, by the rule of configuration()
        const System s(paper::beam(),
                       {Equipment::from_frequency(v.mass[k], v.frequency[k], v.damping_ratio[k],
                                                  v.position[k])},
                       base.n_modes());
        const double a = v.load_amplitude[k];
        const ImpactLoad l = ImpactLoad::rectangular(a, v.load_duration[k], v.load_position[k]);
        AnalysisOptions ao;  // dt 1e-4, each configuration's default window
        for (std::size_t j = 0; j < o.methods.size(); ++j) {
            const double direct = peak_response(s, l, o.methods[j], ao).result.peaks[0];
            // The rectangular pulse scaled from amplitude 1 and duration 0.05 has the knots
            // (0, 0.05 * (td / 0.05)) and the values a * (1 / 1): round-off of one product in
            // the duration, hence a relative 1e-12 and not bitwise equality here.
            EXPECT_NEAR(r.peaks(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(j)),
                        direct, 1e-12 * direct)
                << o.methods[j] << " configuration " << k;
        }
        EXPECT_EQ(r.evaluated[k], 1);
    }
}

TEST(Batch, UnvariedPartsAreTheBasesOwn) {
    const System base = paper::system();
    const ImpactLoad load = paper::pulse(2.0);
    Variations v;
    v.load_position = {80.0};
    const auto [s, l] = configuration(base, load, v, 0, 0);
    EXPECT_EQ(s.K(), base.K());  // bitwise
    EXPECT_EQ(s.C(), base.C());
    EXPECT_EQ(l.values(), load.values());
    EXPECT_EQ(l.x(), 80.0);
    Variations w;
    w.position = {33.0};
    const auto [s2, l2] = configuration(base, load, w, 0, 0);
    EXPECT_EQ(s2.equipment()[0].stiffness(), base.equipment()[0].stiffness());
    EXPECT_EQ(s2.equipment()[0].x(), 33.0);
    EXPECT_EQ(l2.x(), load.x());
    EXPECT_DOUBLE_EQ(load_amplitude(load), 2.0);
    EXPECT_DOUBLE_EQ(load_amplitude(ImpactLoad::triangular(-3.0, 0.1, 10.0)), -3.0);
}

TEST(Batch, ThreadsGiveIdenticalPeaks) {
    const System base = paper::system();
    const ImpactLoad load = paper::pulse();
    const Variations v = ten();
    BatchOptions o;
    o.methods = {"envelope", "exact"};
    o.threads = 1;
    const BatchResult one = evaluate_batch(base, load, v, o);
    o.threads = 2;
    const BatchResult two = evaluate_batch(base, load, v, o);
    o.threads = 7;
    const BatchResult seven = evaluate_batch(base, load, v, o);
    EXPECT_EQ(one.peaks, two.peaks);  // bitwise: every configuration is computed alone
    EXPECT_EQ(one.peaks, seven.peaks);
    EXPECT_EQ(one.advised, two.advised);
}

TEST(Batch, CancelledBeforeItStartsRunsNothing) {
    const System base = paper::system();
    const ImpactLoad load = paper::pulse();
    std::atomic<bool> cancel{true};
    BatchOptions o;
    o.cancel = &cancel;
    o.threads = 2;
    const BatchResult r = evaluate_batch(base, load, ten(), o);
    EXPECT_FALSE(r.complete);
    for (auto e : r.evaluated) EXPECT_EQ(e, 0);
    EXPECT_TRUE(std::isnan(r.peaks(0, 0)));
}

TEST(Batch, CancelStopsARunningBatchAfterTheConfigurationsInFlight) {
    // 400 exact peaks (about 1 ms each): the flag set after the first few stops the pool
    // before the end; the configurations that ran have their peaks, the others NaN.
    const System base = paper::system();
    const ImpactLoad load = paper::pulse();
    Variations v;
    v.load_amplitude.assign(400, 1.0);
    std::atomic<bool> cancel{false};
    std::atomic<std::size_t> done{0};
    BatchOptions o;
    o.methods = {"exact"};
    o.threads = 2;
    o.cancel = &cancel;
    o.progress = &done;
    std::thread stopper([&] {
        while (done.load() < 5) std::this_thread::yield();
        cancel.store(true);
    });
    const BatchResult r = evaluate_batch(base, load, v, o);
    stopper.join();
    EXPECT_FALSE(r.complete);
    std::size_t ran = 0;
    for (std::size_t k = 0; k < 400; ++k) {
        const bool nan = std::isnan(r.peaks(static_cast<Eigen::Index>(k), 0));
        EXPECT_EQ(r.evaluated[k] == 1, !nan);
        ran += r.evaluated[k];
    }
    EXPECT_EQ(ran, done.load());
    EXPECT_GE(ran, 5u);
    EXPECT_LT(ran, 400u);
}

TEST(Batch, BadValuesAreNamedWithTheirIndex) {
    const System base = paper::system();
    const ImpactLoad load = paper::pulse();
    Variations v;
    v.mass = {0.02, 0.03, -0.01};
    BatchOptions o;
    o.first_index = 100;  // the batch's first configuration is sample 100 of the run
    try {
        evaluate_batch(base, load, v, o);
        FAIL() << "no error";
    } catch (const InvalidArgument& e) {
        EXPECT_EQ(e.parameter(), "mass[102]");
        EXPECT_EQ(*e.number(), -0.01);
    }
    v.mass = {0.02};
    v.damping_ratio = {0.01, -0.5};
    try {
        check_variations(base, load, v, 0);
        FAIL() << "no error";
    } catch (const InvalidArgument& e) {
        EXPECT_EQ(e.parameter(), "mass");  // the lengths disagree
    }
    v.mass.clear();
    try {
        check_variations(base, load, v, 0);
        FAIL() << "no error";
    } catch (const InvalidArgument& e) {
        EXPECT_EQ(e.parameter(), "damping_ratio[1]");
    }
    Variations w;
    w.position = {130.0};
    EXPECT_THROW(check_variations(base, load, w, 0), InvalidArgument);
    EXPECT_THROW(check_variations(base, load, Variations{}, 1), InvalidArgument);  // item
    w.position.clear();
    w.load_amplitude = {1.0};
    const ImpactLoad zero = ImpactLoad::sampled(Eigen::Vector2d(0.0, 0.1), Eigen::Vector2d::Zero(),
                                                90.0);
    EXPECT_THROW(check_variations(base, zero, w, 0), InvalidArgument);
    EXPECT_THROW(variation(w, "stiffness"), InvalidArgument);
    EXPECT_EQ(&variation(w, "load_amplitude"), &w.load_amplitude);
}

TEST(Sweep, ChunksOfTheGridEqualTheWholeGrid) {
    const System base = paper::system(0.01, 0.0, paper::kDampingRatio, 8);
    const ImpactLoad load = paper::pulse();
    SweepGrid grid;
    grid.mass_ratio = {0.001, 0.01};
    grid.detuning = {-0.1, 0.0, 0.1};
    SweepOptions o;
    o.methods = {"envelope", "exact"};
    const SweepResult whole = sweep(base, load, grid, o);
    ASSERT_EQ(whole.peaks.rows(), 6);
    for (std::size_t begin = 0; begin < 6; begin += 4) {
        o.begin = begin;
        o.end = begin + 4;  // the last chunk is clipped to the grid
        const SweepResult part = sweep(base, load, grid, o);
        EXPECT_EQ(part.begin, begin);
        ASSERT_EQ(part.peaks.rows(), static_cast<Eigen::Index>(std::min<std::size_t>(4, 6 - begin)));
        EXPECT_EQ(part.peaks, whole.peaks.middleRows(static_cast<Eigen::Index>(begin),
                                                     part.peaks.rows()));
    }
    o.begin = 7;
    EXPECT_THROW(sweep(base, load, grid, o), InvalidArgument);
}

TEST(Sweep, CancelledSweepSaysSo) {
    const System base = paper::system(0.01, 0.0, paper::kDampingRatio, 8);
    std::atomic<bool> cancel{true};
    SweepOptions o;
    o.cancel = &cancel;
    SweepGrid grid;
    grid.detuning = {-0.1, 0.0, 0.1};
    const SweepResult r = sweep(base, paper::pulse(), grid, o);
    EXPECT_FALSE(r.complete);
    EXPECT_TRUE(std::isnan(r.peaks(0, 0)));
}
