// The step loops allocate nothing: malloc is counted while stepping (glibc only; skipped under
// sanitizers, which interpose malloc themselves).
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>

#include "beamequip/newmark.hpp"
#include "beamequip/propagator.hpp"
#include "paper.hpp"

#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
#define BEAMEQUIP_COUNT_MALLOC 1
namespace {
std::atomic<long> g_mallocs{0};
std::atomic<bool> g_counting{false};
}  // namespace
extern "C" void* __libc_malloc(std::size_t);
extern "C" void* malloc(std::size_t n) {
    if (g_counting.load(std::memory_order_relaxed)) g_mallocs.fetch_add(1);
    return __libc_malloc(n);
}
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
