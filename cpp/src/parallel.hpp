#pragma once
// Internal (not installed): the core's one pool of threads. Every batch of independent tasks
// (the sweep's and the Monte Carlo batches' configurations, the spectrum's oscillator groups)
// runs through parallel_for, and only there.

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace beamequip::detail {

/// The pool size for `requested` threads (0: all hardware threads) and n tasks: at least 1,
/// at most n.
inline unsigned pool_size(int requested, std::size_t n) {
    unsigned t = requested > 0 ? static_cast<unsigned>(requested)
                               : std::max(1u, std::thread::hardware_concurrency());
    return static_cast<unsigned>(std::max<std::size_t>(1, std::min<std::size_t>(t, n)));
}

/// Call task(i) for every i in [0, n), handing out chunks of `chunk` consecutive tasks from
/// an atomic counter, in increasing order, to `threads` workers (the calling thread is one of
/// them). The first exception thrown by a task stops the hand-out and is rethrown here after
/// every worker has finished. The hand-out also stops when `*cancel` becomes true (checked
/// before every task, so a cancellation takes effect within one task's time); the tasks
/// already started finish. Returns true when every task ran, false when cancelled.
template <class Task>
bool parallel_for(std::size_t n, unsigned threads, std::size_t chunk, Task&& task,
                  const std::atomic<bool>* cancel = nullptr) {
    chunk = std::max<std::size_t>(1, chunk);
    std::atomic<std::size_t> next{0}, finished{0};
    std::exception_ptr error;
    std::mutex error_mutex;
    auto worker = [&] {
        for (;;) {
            const std::size_t begin = next.fetch_add(chunk, std::memory_order_relaxed);
            if (begin >= n) return;
            try {
                for (std::size_t i = begin; i < std::min(n, begin + chunk); ++i) {
                    if (cancel && cancel->load(std::memory_order_relaxed)) {
                        next.store(n);
                        return;
                    }
                    task(i);
                    finished.fetch_add(1, std::memory_order_relaxed);
                }
            } catch (...) {
                std::lock_guard<std::mutex> lock(error_mutex);
                if (!error) error = std::current_exception();
                next.store(n);
                return;
            }
        }
    };
    if (threads <= 1) {
        worker();
    } else {
        std::vector<std::thread> pool;
        for (unsigned k = 1; k < threads; ++k) pool.emplace_back(worker);
        worker();
        for (auto& t : pool) t.join();
    }
    if (error) std::rethrow_exception(error);
    return finished.load() == n;
}

}  // namespace beamequip::detail
