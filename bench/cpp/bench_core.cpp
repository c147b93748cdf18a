// Google Benchmark programs for the kernels of the core (issue 5): assembly + exact modes,
// Newmark steps, exact propagation, the response spectrum. Run:
//   cmake -S . -B build -DBEAMEQUIP_BUILD_BENCH=ON && cmake --build build && build/bench/cpp/beamequip_bench
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "beamequip/beam.hpp"
#include "beamequip/envelope.hpp"
#include "beamequip/modal.hpp"
#include "beamequip/peak.hpp"
#include "beamequip/perturbation.hpp"
#include "beamequip/green.hpp"
#include "beamequip/sweep.hpp"
#include "beamequip/newmark.hpp"
#include "beamequip/propagator.hpp"
#include "beamequip/spectrum.hpp"
#include "bench_systems.hpp"

using namespace beamequip;
using beamequip::bench::make_system;
using beamequip::bench::paper_beam;
using beamequip::bench::pulse;

namespace {

void BM_AssembleAndExactModes(benchmark::State& st) {
    const int m = static_cast<int>(st.range(0)), n = static_cast<int>(st.range(1));
    for (auto _ : st) {
        const System s = make_system(m, n);
        benchmark::DoNotOptimize(exact_modes(s).frequencies.data());
    }
}
BENCHMARK(BM_AssembleAndExactModes)->Args({1, 20})->Args({10, 50});

void BM_PerturbationModes(benchmark::State& st) {
    const System s = make_system(static_cast<int>(st.range(0)), static_cast<int>(st.range(1)));
    for (auto _ : st) benchmark::DoNotOptimize(perturbation_modes(s, 3.0).frequencies.data());
}
BENCHMARK(BM_PerturbationModes)->Args({1, 20})->Args({10, 50});

void BM_TunedPairs(benchmark::State& st) {
    const System s = make_system(1, 20);
    for (auto _ : st) benchmark::DoNotOptimize(perturbation_tuned_pairs(s, 3.0).data());
}
BENCHMARK(BM_TunedPairs);

void BM_SpectrumPeak(benchmark::State& st) {
    const System s = make_system(static_cast<int>(st.range(0)), static_cast<int>(st.range(1)));
    for (auto _ : st) {
        benchmark::DoNotOptimize(spectrum_peak(s, pulse(), 3.0).data());
    }
}
BENCHMARK(BM_SpectrumPeak)->Args({1, 20})->Args({10, 50});

// The two estimates without a time history (issues 10 and 12), over items m and modes n: the
// envelope estimate (Part IV of docs/derivation.md: the peaks only, no bound, as
// peak_response(method="envelope")) and the §4 estimate (spectrum_peak). Their cost should
// grow linearly in m and n.
void BM_EnvelopeEstimate(benchmark::State& st) {
    const System s = make_system(static_cast<int>(st.range(0)), static_cast<int>(st.range(1)));
    EnvelopeOptions o;
    o.bound = false;
    for (auto _ : st) benchmark::DoNotOptimize(envelope_peak(s, pulse(), o).data());
}
void BM_SpectrumEstimate(benchmark::State& st) {
    const System s = make_system(static_cast<int>(st.range(0)), static_cast<int>(st.range(1)));
    for (auto _ : st) benchmark::DoNotOptimize(spectrum_peak(s, pulse(), 3.0).data());
}
#define BEAMEQUIP_ESTIMATE_SIZES                                                              \
    ArgNames({"m", "n"})->Args({1, 20})->Args({3, 20})->Args({10, 20})->Args({1, 50})        \
        ->Args({1, 100})->Args({3, 100})->Unit(benchmark::kMicrosecond)
BENCHMARK(BM_EnvelopeEstimate)->BEAMEQUIP_ESTIMATE_SIZES;
BENCHMARK(BM_SpectrumEstimate)->BEAMEQUIP_ESTIMATE_SIZES;
#undef BEAMEQUIP_ESTIMATE_SIZES

// The envelope estimate on the band family (make_band_system: m detuned items log-spaced over
// 0.5 to 5 Ω₁, n = 20): the scaling in items with the items' frequencies kept in one band. In
// make_system's family item r is also (r + 1)² times faster than item 0, and its search spans
// as many more periods of the pulse.
void BM_EnvelopeEstimateBand(benchmark::State& st) {
    const System s = bench::make_band_system(static_cast<int>(st.range(0)), 20);
    EnvelopeOptions o;
    o.bound = false;
    for (auto _ : st) benchmark::DoNotOptimize(envelope_peak(s, pulse(), o).data());
}
BENCHMARK(BM_EnvelopeEstimateBand)
    ->ArgNames({"m"})->Arg(1)->Arg(2)->Arg(4)->Arg(8)->Arg(16)->Arg(32)->Arg(64)
    ->Unit(benchmark::kMicrosecond);

// Newmark peak over 40 000 steps; range(2) = 1 for the dense step (the test oracle, the
// kernel of issue 5), 0 for the structured O(mN) step (issue 12).
void BM_NewmarkPeak(benchmark::State& st) {
    const int m = static_cast<int>(st.range(0)), n = static_cast<int>(st.range(1));
    const System s = make_system(m, n);
    NewmarkOptions o;
    o.dt = 1e-4;
    o.t_end = 4.0;  // 40 000 steps
    o.solver = st.range(2) ? NewmarkSolver::dense : NewmarkSolver::structured;
    for (auto _ : st) benchmark::DoNotOptimize(newmark_peak(s, pulse(), o).data());
    st.counters["ns_per_step"] = benchmark::Counter(
        40000.0, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_NewmarkPeak)
    ->ArgNames({"m", "n", "dense"})
    ->Args({1, 20, 0})->Args({1, 20, 1})
    ->Args({1, 200, 0})->Args({1, 200, 1})
    ->Args({10, 50, 0})->Args({10, 50, 1})
    ->Unit(benchmark::kMillisecond);

// The floating-point work of one Newmark step on N = 21, counted as in issue 5: two dense
// matrix-vector products and two triangular solves, nothing else.
void BM_NewmarkStepFloor(benchmark::State& st) {
    const System s = make_system(1, 20);
    const int N = s.n_dof();
    Eigen::MatrixXd keff = s.K() + 2e4 * s.C();
    keff.diagonal() += s.mass_diagonal() * 4e8;
    const Eigen::LLT<Eigen::MatrixXd> llt(keff);
    Eigen::VectorXd x = Eigen::VectorXd::Ones(N), y(N), z(N);
    for (auto _ : st) {
        y.noalias() = s.C() * x;
        z.noalias() = s.K() * y;
        llt.matrixL().solveInPlace(z);
        llt.matrixU().solveInPlace(z);
        x = z * 1e-9;
        benchmark::DoNotOptimize(x.data());
    }
}
BENCHMARK(BM_NewmarkStepFloor);

void BM_ExactPeak(benchmark::State& st) {
    const int m = static_cast<int>(st.range(0)), n = static_cast<int>(st.range(1));
    const System s = make_system(m, n);
    for (auto _ : st) benchmark::DoNotOptimize(exact_peak(s, pulse(), 1e-4, 4.0).data());
    st.counters["ns_per_step"] = benchmark::Counter(
        40000.0, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_ExactPeak)->Args({1, 20})->Args({1, 200})->Unit(benchmark::kMillisecond);

// Set-up of the exact propagator, m = 1: range(1) = 0 the structured set-up (undamped beam,
// O(N^2 m^2)), 1 the general dense eigen-solve of the 2N state matrix (the set-up before).
void BM_ExactSetup(benchmark::State& st) {
    const System s = make_system(1, static_cast<int>(st.range(0)));
    const PropagatorKind kind = st.range(1) ? PropagatorKind::modal_general : PropagatorKind::automatic;
    for (auto _ : st) {
        ExactPropagator p(s, pulse(), kind);
        benchmark::DoNotOptimize(p.modal_rcond());
    }
}
BENCHMARK(BM_ExactSetup)
    ->ArgNames({"n", "general"})
    ->Args({20, 0})->Args({20, 1})->Args({200, 0})->Args({200, 1})
    ->Unit(benchmark::kMillisecond);

// Issue 12: the cost per exact step early (t in [0, 0.4] s) and late ([3.6, 4.0] s) in a
// long window, 50 items on 60 beam modes, tuned (range(1) = 0) or detuned by alpha = 0.2
// (range(1) = 1); range(0) = 0: early, 1: late. The loop is exact_peak's (drops included);
// the steps before the timed window run paused.
void BM_ExactStepEarlyLate(benchmark::State& st) {
    const bool late = st.range(0) != 0, detuned = st.range(1) != 0;
    const Beam b = paper_beam();
    std::vector<Equipment> items;
    for (int r = 0; r < 50; ++r) {
        const int k = r + 1, j = k / 3;
        const double x = r == 0 ? b.L() / 4 : b.L() * (2 * j + 1) / (2.0 * k);
        items.push_back(Equipment::tuned(b, k, r == 0 ? 0.01 : 0.001, x, detuned ? 0.2 : 0.0, 0.001));
    }
    const System s(b, items, 60);
    const double dt = 1e-4;
    const int first = late ? 36000 : 0, steps = 4000;
    for (auto _ : st) {
        st.PauseTiming();
        ExactPropagator p(s, pulse());
        Eigen::VectorXd peak = Eigen::VectorXd::Zero(s.n_equipment());
        auto step = [&](int k) {
            p.advance_to(k * dt);
            peak = peak.cwiseMax(p.equipment_displacement().cwiseAbs());
            if (k % 64 == 0) p.drop_negligible_modes(peak, kModeDropTolerance);
        };
        for (int k = 1; k <= first; ++k) step(k);
        st.ResumeTiming();
        for (int k = first + 1; k <= first + steps; ++k) step(k);
        benchmark::DoNotOptimize(peak.data());
        st.counters["active_modes"] = p.active_modes();
    }
    st.counters["ns_per_step"] = benchmark::Counter(
        steps, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_ExactStepEarlyLate)
    ->ArgNames({"late", "detuned"})
    ->Args({0, 0})->Args({1, 0})->Args({0, 1})->Args({1, 1})
    ->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(3);

void BM_ResponseSpectrum(benchmark::State& st) {
    // The 0.05 s pulse sampled on 20 000 points over 2 s, 1000 frequencies.
    const int ns = 20000, nw = 1000;
    Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(ns, 0.0, 2.0), p(ns);
    for (int k = 0; k < ns; ++k) p[k] = t[k] <= 0.05 ? 1.0 : 0.0;
    const ImpactLoad load = ImpactLoad::sampled(t, p, 90.0);
    const Eigen::VectorXd w = Eigen::VectorXd::LinSpaced(nw, 10.0, 3000.0);
    for (auto _ : st) benchmark::DoNotOptimize(response_spectrum(load, w, 0.05).SD.data());
    st.counters["ns_per_oscillator_sample"] =
        benchmark::Counter(double(ns) * nw, benchmark::Counter::kIsIterationInvariantRate |
                                                benchmark::Counter::kInvert);
}
BENCHMARK(BM_ResponseSpectrum)->Unit(benchmark::kMillisecond);

// Issue 12's record: white noise, 20 000 samples at 1e-3 s; 1000 periods 0.01-10 s
// (geometric), xi = 5 %. range(0): threads.
void BM_ResponseSpectrumWhiteNoise(benchmark::State& st) {
    const int ns = 20000, nw = 1000;
    Eigen::VectorXd t(ns), p(ns), w(nw);
    unsigned long long seed = 12345;
    for (int k = 0; k < ns; ++k) {
        t[k] = k * 1e-3;
        // a sum of 12 uniforms (an approximately normal sample), from a 64-bit LCG
        double s = -6.0;
        for (int j = 0; j < 12; ++j) {
            seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
            s += static_cast<double>(seed >> 11) * 0x1.0p-53;
        }
        p[k] = s;
    }
    for (int j = 0; j < nw; ++j) w[j] = 2.0 * 3.14159265358979323846 / (0.01 * std::pow(1000.0, j / (nw - 1.0)));
    const ImpactLoad load = ImpactLoad::sampled(t, p, 90.0);
    const int threads = static_cast<int>(st.range(0));
    for (auto _ : st) {
        benchmark::DoNotOptimize(response_spectrum(load, w, 0.05, false, threads).SD.data());
    }
    st.counters["ns_per_oscillator_sample"] =
        benchmark::Counter(double(ns) * nw, benchmark::Counter::kIsIterationInvariantRate |
                                                benchmark::Counter::kInvert);
}
BENCHMARK(BM_ResponseSpectrumWhiteNoise)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

void BM_Sweep(benchmark::State& st) {
    // Fig. 3 style: 24 detunings of the paper's item, spectrum estimate and exact peak.
    const System s = make_system(1, 20);
    SweepGrid grid;
    grid.mass_ratio = {0.01};
    for (int k = 0; k < 24; ++k) grid.detuning.push_back(-0.3 + 0.6 * k / 23.0);
    grid.position = {30.0};
    grid.damping_ratio = {0.001};
    SweepOptions o;
    o.threads = static_cast<int>(st.range(0));
    for (auto _ : st) benchmark::DoNotOptimize(sweep(s, pulse(), grid, o).peaks.data());
}
BENCHMARK(BM_Sweep)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
