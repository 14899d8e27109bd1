#pragma once
// A stable sort of records by a 64-bit key: least significant byte first,
// eight counting passes (Knuth, TAOCP 3, 5.2.5), each skipped when every key
// has the same byte there. It gives the order std::stable_sort gives, in a
// fifth of std::sort's time for the caustic's thousand crossings a plane (7.7
// against 39 us; 0.89 against 7.3 ms for 10^5: build/bench/kernels_bench
// --benchmark_filter=Sort), whose comparisons of random keys mispredict about
// every other branch.
//
// The key of a non-negative double is its bits (std::bit_cast<std::uint64_t>):
// for +0 and every positive double, NaN aside, they order as the doubles do.
#include <array>
#include <cstdint>
#include <type_traits>
#include <utility>
#include <vector>

namespace dedstream {

// Sorts `records` ascending by key(record), stably, with `scratch` as the passes' second buffer (resized).
template <class T, class Key>
void radix_sort_by_key(std::vector<T>& records, std::vector<T>& scratch, Key&& key) {
    static_assert(std::is_trivially_copyable_v<T>);
    const std::size_t n = records.size();
    if (n < 2) return;
    std::array<std::array<std::uint32_t, 256>, 8> count{};  // per byte, per value: the keys that have it
    for (const T& r : records) {
        const std::uint64_t k = key(r);
        for (std::size_t b = 0; b < 8; ++b) ++count[b][(k >> (8 * b)) & 0xff];
    }
    scratch.resize(n);
    T* from = records.data();
    T* to = scratch.data();
    const std::uint64_t some_key = key(records.front());
    for (std::size_t b = 0; b < 8; ++b) {
        std::array<std::uint32_t, 256>& at = count[b];
        if (at[(some_key >> (8 * b)) & 0xff] == n) continue;  // one value of this byte: the pass moves nothing
        std::uint32_t start = 0;
        for (std::uint32_t& c : at) start += std::exchange(c, start);  // counts -> first places
        for (std::size_t i = 0; i < n; ++i) to[at[(key(from[i]) >> (8 * b)) & 0xff]++] = from[i];
        std::swap(from, to);
    }
    if (from != records.data()) records.swap(scratch);  // the sorted records are the scratch's
}

}  // namespace dedstream
