#include "dedstream/core/random.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

using dedstream::RandomGenerator;
using dedstream::RandomStream;

TEST(RandomGenerator, SameSeedStreamAndIndexGiveTheSameSequence) {
    RandomGenerator a(7, RandomStream::grain_placement, 42), b(7, RandomStream::grain_placement, 42);
    for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.next_u64(), b.next_u64());
}

TEST(RandomGenerator, SeedsStreamsAndIndicesAreIndependent) {
    std::set<std::uint64_t> firsts;
    for (std::uint64_t seed = 0; seed < 50; ++seed)
        for (std::uint64_t index = 0; index < 50; ++index) {
            firsts.insert(RandomGenerator(seed, RandomStream::grain_placement, index).next_u64());
            firsts.insert(RandomGenerator(seed, RandomStream::insertion_timing, index).next_u64());
        }
    EXPECT_EQ(firsts.size(), 5000u);
}

TEST(RandomGenerator, UniformHasTheMomentsOfU01) {
    RandomGenerator rng(1, RandomStream::grain_placement);
    const int n = 200000;
    double sum = 0, sum2 = 0;
    for (int i = 0; i < n; ++i) {
        const double u = rng.uniform();
        ASSERT_GE(u, 0.0);
        ASSERT_LT(u, 1.0);
        sum += u;
        sum2 += u * u;
    }
    const double mean = sum / n, var = sum2 / n - mean * mean;
    EXPECT_NEAR(mean, 0.5, 4 * std::sqrt(1.0 / 12 / n));
    EXPECT_NEAR(var, 1.0 / 12, 4 * std::sqrt(1.0 / 180 / n));
}

TEST(RandomGenerator, UniformOpenZeroIsNeverZero) {
    RandomGenerator rng(3, RandomStream::insertion_timing);
    for (int i = 0; i < 100000; ++i) {
        const double u = rng.uniform_open_zero();
        ASSERT_GT(u, 0.0);
        ASSERT_LE(u, 1.0);
    }
}

TEST(RandomGenerator, BelowIsUniformOverItsRange) {
    RandomGenerator rng(5, RandomStream::insertion_timing);
    int counts[4] = {0, 0, 0, 0};
    const int n = 40000;
    for (int i = 0; i < n; ++i) ++counts[rng.below(4)];
    for (int c : counts) EXPECT_NEAR(c, n / 4.0, 4 * std::sqrt(n * 0.25 * 0.75));
}
