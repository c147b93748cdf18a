// The step loops and the repeated estimates allocate nothing but their results: allocations are
// counted while they run. With glibc, malloc itself is wrapped; under AddressSanitizer, which
// interposes malloc, its allocator's hooks count instead (every allocation, operator new
// included, goes through them). Skipped under ThreadSanitizer.
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>

#include "beamequip/envelope.hpp"
#include "beamequip/newmark.hpp"
#include "beamequip/peak.hpp"
#include "beamequip/propagator.hpp"
#include "paper.hpp"

#if defined(__SANITIZE_ADDRESS__)
// the sanitizer runtime's interface (sanitizer/allocator_interface.h, not always installed)
extern "C" int __sanitizer_install_malloc_and_free_hooks(
    void (*malloc_hook)(const volatile void*, std::size_t),
    void (*free_hook)(const volatile void*));
#define BEAMEQUIP_COUNT_MALLOC 1
#define BEAMEQUIP_COUNT_BY_HOOKS 1
#elif defined(__GLIBC__) && !defined(__SANITIZE_THREAD__)
#define BEAMEQUIP_COUNT_MALLOC 1
#endif

#ifdef BEAMEQUIP_COUNT_MALLOC
namespace {
std::atomic<long> g_mallocs{0};
std::atomic<bool> g_counting{false};
void count_one() {
    if (g_counting.load(std::memory_order_relaxed)) g_mallocs.fetch_add(1);
}
}  // namespace
#ifdef BEAMEQUIP_COUNT_BY_HOOKS
namespace {
void on_malloc(const volatile void*, std::size_t) { count_one(); }
void on_free(const volatile void*) {}
const int g_hooks = __sanitizer_install_malloc_and_free_hooks(on_malloc, on_free);
}  // namespace
#else
extern "C" void* __libc_malloc(std::size_t);
extern "C" void* malloc(std::size_t n) {
    count_one();
    return __libc_malloc(n);
}
#endif
#endif

using namespace beamequip;

namespace {
template <class F>
long count_mallocs(F&& f) {
#ifdef BEAMEQUIP_COUNT_MALLOC
    g_mallocs = 0;
    g_counting = true;
    f();
    g_counting = false;
    return g_mallocs.load();
#else
    f();
    return -1;
#endif
}
}  // namespace

TEST(NoAllocation, NewmarkAndExactStepLoops) {
#ifndef BEAMEQUIP_COUNT_MALLOC
    GTEST_SKIP() << "malloc cannot be counted in this build";
#endif
    const System s = paper::system(0.01, 0.0, paper::kDampingRatio, 20);
    const ImpactLoad load = paper::pulse();
    NewmarkOptions o;
    o.dt = 1e-4;
    o.t_end = 0.2;
    NewmarkStepper stepper(s, load, o);
    stepper.step();  // warm up
    // Sanity: the counter sees allocations at all.
    EXPECT_GT(count_mallocs([] { Eigen::VectorXd v(1000); v.setZero(); }), 0);
    EXPECT_EQ(count_mallocs([&] {
                  for (int k = 1; k < stepper.n_steps(); ++k) stepper.step();
              }),
              0);
    o.solver = NewmarkSolver::dense;  // the oracle step too
    NewmarkStepper dense(s, load, o);
    dense.step();
    EXPECT_EQ(count_mallocs([&] {
                  for (int k = 1; k < dense.n_steps(); ++k) dense.step();
              }),
              0);
    ExactPropagator p(s, load);
    p.advance_to(1e-4);
    const Eigen::VectorXd scale = Eigen::VectorXd::Ones(1);
    EXPECT_EQ(count_mallocs([&] {
                  for (int k = 2; k <= 2000; ++k) {  // across the pulse's end at 0.05 s
                      p.advance_to(k * 1e-4);
                      p.equipment_displacement();
                      if (k % 64 == 0) p.drop_negligible_modes(scale, 1e-13);
                  }
              }),
              0);
}

namespace {
// The systems of the estimates' tests: the paper's tuned pair, detuned, and three items on
// three modes (clusters and Ritz groups of at most two states).
std::vector<System> estimate_systems() {
    using paper::item;
    return {
        paper::system(0.01, 0.0, 0.02, 20),
        paper::system(0.01, 0.4, 0.02, 20),
        System(paper::beam(),
               {item(0.01, 0.0, 0.02, 1, paper::kL / 4), item(0.005, 0.3, 0.01, 2, paper::kL / 3),
                item(0.02, -0.2, 0.03, 3, 0.6 * paper::kL)},
               20),
    };
}
std::vector<ImpactLoad> estimate_loads() { return {paper::pulse(), paper::pulse(1.0, 0.004)}; }

// f(system, load) for each of those systems under two loads; returns how many cases ran.
template <class F>
int for_each_case(F&& f) {
    int cases = 0;
    for (const System& s : estimate_systems()) {
        for (const ImpactLoad& load : estimate_loads()) {
            f(s, load, cases);
            ++cases;
        }
    }
    return cases;
}

// The heap blocks an envelope estimate's result owns: the vector, and each record's non-empty
// arrays (its strings are short enough to be kept in place: no fallback message here).
long result_blocks(const std::vector<EnvelopeEstimate>& est) {
    long blocks = est.empty() ? 0 : 1;
    for (const EnvelopeEstimate& e : est) {
        blocks += e.frequencies.size() > 0;
        blocks += e.damping_ratios.size() > 0;
        blocks += e.shares.size() > 0;
        blocks += !e.states.empty();
        EXPECT_TRUE(e.fallback.empty());
    }
    return blocks;
}
}  // namespace

// A repeated envelope estimate of one system allocates only its result: the perturbation
// analysis, the pole model, the refinement, the window and the search keep their buffers per
// thread (systems whose clusters and Ritz groups have at most two states; a larger block
// allocates in its eigen-solve).
TEST(NoAllocation, RepeatedEnvelopeEstimateAllocatesOnlyItsResult) {
#ifndef BEAMEQUIP_COUNT_MALLOC
    GTEST_SKIP() << "malloc cannot be counted in this build";
#endif
    const int cases = for_each_case([](const System& s, const ImpactLoad& load, int k) {
        for (bool bound : {false, true}) {
            EnvelopeOptions o;
            o.bound = bound;
            const auto first = envelope_estimate(s, load, o);  // the buffers grow here
            ASSERT_EQ(first.front().modes, "perturbation");
            std::vector<EnvelopeEstimate> again;
            const long mallocs = count_mallocs([&] { again = envelope_estimate(s, load, o); });
            EXPECT_EQ(mallocs, result_blocks(again)) << k << " " << bound;
            EXPECT_EQ(again.front().estimate, first.front().estimate) << k << " " << bound;
        }
    });
    EXPECT_EQ(cases, 6);
}

// A repeated §4 estimate of one system allocates only its result (the peaks): the perturbation
// analysis, the closed-form model and the prepared load keep their storage per thread.
TEST(NoAllocation, RepeatedSpectrumEstimateAllocatesOnlyItsResult) {
#ifndef BEAMEQUIP_COUNT_MALLOC
    GTEST_SKIP() << "malloc cannot be counted in this build";
#endif
    const int cases = for_each_case([](const System& s, const ImpactLoad& load, int k) {
        const Eigen::VectorXd first = spectrum_peak(s, load);  // the buffers grow here
        Eigen::VectorXd again;
        EXPECT_EQ(count_mallocs([&] { again = spectrum_peak(s, load); }), 1) << k;
        EXPECT_EQ(again, first) << k;
    });
    EXPECT_EQ(cases, 6);
}
