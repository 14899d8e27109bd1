#include "dedstream/core/parallel.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

using namespace dedstream;

// Every index once, whatever the thread count; the count set is the count read.
TEST(Parallel, EveryIndexRunsOnceOnAnyThreadCount) {
    const int threads = parallel_threads();
    EXPECT_GE(threads, 1);
    for (int n : {1, 2, 3}) {
        set_parallel_threads(n);
        EXPECT_EQ(parallel_threads(), parallel_build() ? n : 1);
        std::vector<int> hits(10007, 0);
        parallel_for(static_cast<std::int64_t>(hits.size()),
                     [&](std::int64_t i) { ++hits[static_cast<std::size_t>(i)]; });
        for (std::size_t i = 0; i < hits.size(); ++i) ASSERT_EQ(hits[i], 1) << "index " << i << ", threads " << n;
    }
    set_parallel_threads(threads);
}

// An exception inside the loop comes out of it (it would end the program on
// a worker thread): the lowest index's, on any thread count.
TEST(Parallel, AnExceptionComesOutOfTheLoopTheLowestIndexFirst) {
    const int threads = parallel_threads();
    for (int n : {1, 2}) {
        set_parallel_threads(n);
        try {
            parallel_for(5000, [](std::int64_t i) {
                if (i == 4321 || i == 1234) throw std::runtime_error("item " + std::to_string(i));
            });
            ADD_FAILURE() << "no exception, threads " << n;
        } catch (const std::runtime_error& e) {
            EXPECT_STREQ(e.what(), "item 1234") << "threads " << n;
        }
    }
    set_parallel_threads(threads);
}
