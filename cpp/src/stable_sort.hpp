#pragma once
// Internal (not installed): a stable sort that keeps its buffer. std::stable_sort allocates a
// temporary buffer on every call, and the estimates sort small arrays on every call.
#include <algorithm>
#include <cstddef>
#include <iterator>
#include <utility>
#include <vector>

namespace beamequip::detail {

/// Sort [first, last) stably by `less`: the order std::stable_sort gives (a stable order is
/// unique). Runs of 16 are insertion-sorted in place, then merged pairwise (std::merge keeps
/// the first run's element first on ties) through `buffer`, which keeps its capacity from
/// call to call: no allocation once it has grown to the largest size sorted.
template <class It, class Less>
void stable_sort(It first, It last, Less less,
                 std::vector<typename std::iterator_traits<It>::value_type>& buffer) {
    using T = typename std::iterator_traits<It>::value_type;
    const std::ptrdiff_t n = last - first;
    constexpr std::ptrdiff_t kRun = 16;
    for (std::ptrdiff_t lo = 0; lo < n; lo += kRun) {
        const std::ptrdiff_t hi = std::min(n, lo + kRun);
        for (std::ptrdiff_t i = lo + 1; i < hi; ++i) {
            T v = std::move(first[i]);
            std::ptrdiff_t j = i;
            for (; j > lo && less(v, first[j - 1]); --j) first[j] = std::move(first[j - 1]);
            first[j] = std::move(v);
        }
    }
    if (n <= kRun) return;
    buffer.resize(static_cast<std::size_t>(n));
    T* buf = buffer.data();
    bool in_buffer = false;  // where the runs of this pass are
    for (std::ptrdiff_t w = kRun; w < n; w *= 2) {
        for (std::ptrdiff_t lo = 0; lo < n; lo += 2 * w) {
            const std::ptrdiff_t mid = std::min(n, lo + w), hi = std::min(n, lo + 2 * w);
            if (in_buffer) {
                std::merge(buf + lo, buf + mid, buf + mid, buf + hi, first + lo, less);
            } else {
                std::merge(first + lo, first + mid, first + mid, first + hi, buf + lo, less);
            }
        }
        in_buffer = !in_buffer;
    }
    if (in_buffer) std::move(buf, buf + n, first);
}

}  // namespace beamequip::detail
