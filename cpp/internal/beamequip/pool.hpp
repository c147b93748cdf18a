#pragma once
/// \file pool.hpp
/// The core's pool of threads (internal: not installed): every batch of independent
/// configurations (sweep.cpp, batch.cpp) is evaluated by parallel_for, and only there.

#include <atomic>
#include <cstddef>
#include <functional>

namespace beamequip {

/// Number of threads parallel_for runs for `requested` (0: every hardware thread) and `n` tasks:
/// at least 1, at most n.
unsigned pool_size(int requested, std::size_t n);

/// Run task(i) for every i in [0, n) on pool_size(threads, n) threads (one: on the calling
/// thread). Indices are handed out in increasing order, one at a time, so a thread never waits
/// for another while work is left. Each index is handed out at most once; nothing is shared
/// between the tasks but what the caller shares.
///
/// Handing out stops early when `*cancel` becomes true (checked before every index, so a
/// cancellation takes effect within one task's time) or when a task throws; the tasks already
/// started finish. The first exception thrown is rethrown once every thread has stopped.
///
/// \param cancel  a flag another thread may set, or nullptr
/// \returns true when every index ran, false when the run was cancelled
bool parallel_for(std::size_t n, int threads, const std::atomic<bool>* cancel,
                  const std::function<void(std::size_t)>& task);

}  // namespace beamequip
