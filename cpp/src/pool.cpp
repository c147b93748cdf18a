#include "beamequip/pool.hpp"

#include <algorithm>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace beamequip {

unsigned pool_size(int requested, std::size_t n) {
    const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
    const unsigned want = requested > 0 ? static_cast<unsigned>(requested) : hw;
    return static_cast<unsigned>(std::max<std::size_t>(1, std::min<std::size_t>(want, n)));
}

bool parallel_for(std::size_t n, int threads, const std::atomic<bool>* cancel,
                  const std::function<void(std::size_t)>& task) {
    std::atomic<std::size_t> next{0};
    std::atomic<std::size_t> finished{0};
    std::exception_ptr error;
    std::mutex error_mutex;
    auto worker = [&] {
        for (;;) {
            if (cancel && cancel->load(std::memory_order_relaxed)) return;
            const std::size_t i = next.fetch_add(1, std::memory_order_relaxed);
            if (i >= n) return;
            try {
                task(i);
                finished.fetch_add(1, std::memory_order_relaxed);
            } catch (...) {
                std::lock_guard<std::mutex> lock(error_mutex);
                if (!error) error = std::current_exception();
                next.store(n);  // stop handing out work
                return;
            }
        }
    };
    const unsigned size = pool_size(threads, n);
    if (size <= 1) {
        worker();
    } else {
        std::vector<std::thread> pool;
        pool.reserve(size);
        for (unsigned k = 0; k < size; ++k) pool.emplace_back(worker);
        for (auto& t : pool) t.join();
    }
    if (error) std::rethrow_exception(error);
    return finished.load() == n;
}

}  // namespace beamequip
