#include "dedstream/core/helper_thread.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

using namespace dedstream;

namespace {

// The thread count for a test's body, restored after it.
class Threads {
public:
    explicit Threads(int n) : before_(parallel_threads()) { set_parallel_threads(n); }
    ~Threads() { set_parallel_threads(before_); }

private:
    int before_;
};

// The helper takes no job while it lives (as when the other core is busy).
class HelperBusy {
public:
    HelperBusy() { detail::set_helper_takes_jobs(false); }
    ~HelperBusy() { detail::set_helper_takes_jobs(true); }
};

#if defined(__SANITIZE_ADDRESS__)
constexpr bool built_with_address_sanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool built_with_address_sanitizer = true;
#else
constexpr bool built_with_address_sanitizer = false;
#endif
#else
constexpr bool built_with_address_sanitizer = false;
#endif

}  // namespace

// Every item once, on any thread count, with the helper taking jobs or not;
// the worker passed is 0 or 1 (0 alone with one thread).
TEST(HelperThread, EveryItemRunsOnceWhateverTheThreads) {
    for (int threads : {1, 2}) {
        for (bool busy : {false, true}) {
            const Threads t(threads);
            std::optional<HelperBusy> b;
            if (busy) b.emplace();
            std::vector<std::atomic<int>> hits(5003);
            std::atomic<int> bad_worker{0};
            for_each_shared(static_cast<std::int64_t>(hits.size()), [&](std::int64_t i, int worker) {
                hits[static_cast<std::size_t>(i)].fetch_add(1);
                if (worker < 0 || worker > 1 || (threads == 1 && worker != 0)) bad_worker.fetch_add(1);
            });
            for (std::size_t i = 0; i < hits.size(); ++i)
                ASSERT_EQ(hits[i].load(), 1) << "item " << i << ", threads " << threads << ", busy " << busy;
            EXPECT_EQ(bad_worker.load(), 0);
        }
    }
}

// With one thread, or with the helper not taking its share, every item runs
// on the calling thread, and the loop returns (it never waits for a helper
// that did not start).
TEST(HelperThread, AShareTheHelperHasNotBegunRunsOnTheCaller) {
    const std::thread::id caller = std::this_thread::get_id();
    for (int threads : {1, 2}) {
        const Threads t(threads);
        const HelperBusy busy;
        std::atomic<int> elsewhere{0};
        for_each_shared(64, [&](std::int64_t, int) {
            if (std::this_thread::get_id() != caller) elsewhere.fetch_add(1);
        });
        EXPECT_EQ(elsewhere.load(), 0) << "threads " << threads;
    }
}

// With two threads the helper does take a share: item 0 waits until another
// thread has begun item 1, so the two run on different threads (whichever of
// the caller and the helper asked first took item 0).
TEST(HelperThread, TheHelperTakesItemsWhenItIsFree) {
    if (!parallel_build()) GTEST_SKIP() << "a build without OpenMP runs one thread";
    const Threads t(2);
    std::atomic<bool> second_begun{false};
    std::atomic<bool> gave_up{false};
    std::thread::id on[2];
    for_each_shared(2, [&](std::int64_t i, int) {
        on[static_cast<std::size_t>(i)] = std::this_thread::get_id();
        if (i == 1) {
            second_begun = true;
            return;
        }
        const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
        while (!second_begun)
            if (std::chrono::steady_clock::now() > until) {
                gave_up = true;  // (then item 1 runs after it, on this thread, and the test fails below)
                return;
            }
    });
    EXPECT_FALSE(gave_up.load()) << "the helper took no item in 60 s";
    EXPECT_NE(on[0], on[1]);
}

// An exception in an item comes out of the loop: the lowest index's,
// whichever thread threw it.
TEST(HelperThread, AnExceptionComesOutOfTheLoopTheLowestIndexFirst) {
    for (int threads : {1, 2}) {
        const Threads t(threads);
        try {
            for_each_shared(3000, [](std::int64_t i, int) {
                if (i == 2900 || i == 1234) throw std::runtime_error("item " + std::to_string(i));
            });
            ADD_FAILURE() << "no exception, threads " << threads;
        } catch (const std::runtime_error& e) {
            EXPECT_STREQ(e.what(), "item 1234") << "threads " << threads;
        }
    }
}

// A shared task runs exactly once: on the helper, or in finish() when the
// helper has not begun it; its exception comes out of finish().
TEST(HelperThread, ASharedTaskRunsOnceAndItsExceptionComesOutOfFinish) {
    for (int threads : {1, 2}) {
        for (bool busy : {false, true}) {
            const Threads t(threads);
            std::optional<HelperBusy> b;
            if (busy) b.emplace();
            std::atomic<int> runs{0};
            {
                SharedTask task([&] { runs.fetch_add(1); });
                task.finish();
                EXPECT_EQ(runs.load(), 1);
                task.finish();  // a second finish runs nothing again
            }
            EXPECT_EQ(runs.load(), 1);
            {
                SharedTask on_destruction([&] { runs.fetch_add(1); });
            }
            EXPECT_EQ(runs.load(), 2) << "threads " << threads << ", busy " << busy;
            SharedTask failing([] { throw std::runtime_error("task failed"); });
            EXPECT_THROW(failing.finish(), std::runtime_error);
        }
    }
}

// A loop started on the helper (inside a shared task) runs there, in order:
// the helper never waits on itself.
TEST(HelperThread, ALoopInsideASharedTaskRunsOnItsThread) {
    if (!parallel_build()) GTEST_SKIP() << "a build without OpenMP runs one thread";
    const Threads t(2);
    std::atomic<bool> begun{false};
    std::thread::id task_thread;
    std::vector<std::thread::id> item_thread(100);
    std::vector<std::int64_t> rank(100, -1);
    std::atomic<std::int64_t> next_rank{0};
    SharedTask task([&] {
        task_thread = std::this_thread::get_id();
        begun = true;
        for_each_shared(100, [&](std::int64_t i, int) {
            item_thread[static_cast<std::size_t>(i)] = std::this_thread::get_id();
            rank[static_cast<std::size_t>(i)] = next_rank.fetch_add(1);
        });
    });
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (!begun && std::chrono::steady_clock::now() < until) std::this_thread::yield();
    ASSERT_TRUE(begun.load()) << "the helper did not begin the task in 60 s";
    task.finish();
    EXPECT_NE(task_thread, std::this_thread::get_id());
    for (std::size_t i = 0; i < rank.size(); ++i) {
        EXPECT_EQ(item_thread[i], task_thread) << "item " << i;
        EXPECT_EQ(rank[i], static_cast<std::int64_t>(i)) << "item " << i;
    }
}

// A child of fork() has no helper thread, only its parent's copy of the
// helper's state: its loops run on its own thread, and it exits (static
// destructors and all) instead of waiting for a helper it does not have.
TEST(HelperThread, AForkedChildRunsItsLoopsAloneAndExits) {
    const Threads t(2);
    for_each_shared(8, [](std::int64_t, int) {});  // the helper exists, and may be asleep or watching
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        const std::thread::id self = std::this_thread::get_id();
        int elsewhere = 0, runs = 0;
        for_each_shared(100, [&](std::int64_t, int) {
            ++runs;
            if (std::this_thread::get_id() != self) ++elsewhere;
        });
        SharedTask task([&] { ++runs; });
        task.finish();
        const int verdict = runs == 101 && elsewhere == 0 ? 0 : 3;
        // exit() runs the static destructors (where a helper joined at exit had hung); under AddressSanitizer
        // its leak check at exit would count the OpenMP runtime's state for threads the child does not have.
        if (built_with_address_sanitizer) _exit(verdict);
        std::exit(verdict);
    }
    int status = 0;
    pid_t done = 0;
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while ((done = waitpid(child, &status, WNOHANG)) == 0 && std::chrono::steady_clock::now() < until)
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    if (done == 0) {
        kill(child, SIGKILL);
        waitpid(child, &status, 0);
        FAIL() << "the forked child did not exit in 60 s";
    }
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 0) << "status 3: the child's loop ran elsewhere or missed items";
}

// While a HelperOff lives, this thread's loops run on it alone (small work);
// after it, the helper is available again.
TEST(HelperThread, HelperOffKeepsTheLoopsOnTheCaller) {
    if (!parallel_build()) GTEST_SKIP() << "a build without OpenMP runs one thread";
    const Threads t(2);
    EXPECT_TRUE(detail::helper_available());
    {
        const detail::HelperOff off;
        EXPECT_FALSE(detail::helper_available());
        const std::thread::id caller = std::this_thread::get_id();
        std::atomic<int> elsewhere{0};
        for_each_shared(200, [&](std::int64_t, int worker) {
            if (std::this_thread::get_id() != caller || worker != 0) elsewhere.fetch_add(1);
        });
        EXPECT_EQ(elsewhere.load(), 0);
    }
    EXPECT_TRUE(detail::helper_available());
}
