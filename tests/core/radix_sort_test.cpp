#include "dedstream/core/radix_sort.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <random>
#include <vector>

using namespace dedstream;

namespace {

struct Record {
    double key;
    std::uint32_t index;  // its place before the sort: ties must keep it ascending
};

std::uint64_t bits_of(const Record& r) { return std::bit_cast<std::uint64_t>(r.key); }

// The reference path: std::stable_sort by the doubles themselves.
void expect_same_as_stable_sort(std::vector<Record> records) {
    for (std::uint32_t i = 0; i < records.size(); ++i) records[i].index = i;
    std::vector<Record> want = records;
    std::stable_sort(want.begin(), want.end(), [](const Record& a, const Record& b) { return a.key < b.key; });
    std::vector<Record> scratch;
    radix_sort_by_key(records, scratch, bits_of);
    ASSERT_EQ(records.size(), want.size());
    for (std::size_t i = 0; i < want.size(); ++i) {
        ASSERT_EQ(records[i].key, want[i].key) << "at " << i;
        ASSERT_EQ(records[i].index, want[i].index) << "at " << i;
    }
}

}  // namespace

// Squared radii as the caustic sorts them, of every size from none to 10^5,
// with and without ties, and keys that share their high bytes (the skipped
// passes) or differ only in them.
TEST(RadixSort, OrdersNonNegativeDoublesAsStableSortDoes) {
    std::mt19937_64 rng(3);
    std::normal_distribution<double> position(0.0, 1e-3);
    for (const std::size_t n : {0, 1, 2, 3, 17, 1000, 100000}) {
        std::vector<Record> radii(n);
        for (Record& r : radii) {
            const double x = position(rng), y = position(rng);
            r.key = x * x + y * y;
        }
        expect_same_as_stable_sort(radii);
        // Ties: a few values only, among them +0.
        std::vector<Record> few(n);
        for (Record& r : few) r.key = static_cast<double>(rng() % 5) * 0.25;
        expect_same_as_stable_sort(few);
        // Keys one ulp apart (only the lowest byte differs) and powers of two (only the exponent does).
        std::vector<Record> close(n), scales(n);
        for (std::size_t i = 0; i < n; ++i) {
            close[i].key = std::nextafter(1.0, 2.0 + static_cast<double>(rng() % 200));
            for (std::uint64_t k = rng() % 200; k > 0; --k) close[i].key = std::nextafter(close[i].key, 2.0);
            scales[i].key = std::ldexp(1.0, static_cast<int>(rng() % 60) - 30);
        }
        expect_same_as_stable_sort(close);
        expect_same_as_stable_sort(scales);
    }
}

// Every key the same: each pass is skipped and nothing moves.
TEST(RadixSort, LeavesEqualKeysInPlace) {
    std::vector<Record> same(50, Record{2.5, 0});
    expect_same_as_stable_sort(same);
}
