#include "dedstream/core/helper_thread.hpp"

#include <pthread.h>
#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <deque>
#include <mutex>
#include <thread>

namespace dedstream::detail {

namespace {

thread_local bool on_helper = false;
thread_local bool helper_off = false;  // a HelperOff lives on this thread
// Set in a child of fork(), which has no helper thread (only its parent's copy
// of the state): the child's loops run on its own thread.
std::atomic<bool> forked_child{false};

// One thread for the whole process, started by the first offer. Jobs are
// taken in the order offered; a job's state changes under the lock, so that
// the caller, which owns the job, never frees it while the helper still
// touches it. Never destroyed (at exit the thread sleeps, holding nothing): a
// destructor would join the thread, and in a forked child, whose copy of the
// condition variables counts waiters that do not exist there, it would wait
// for ever.
class Helper {
public:
    void start() {
        const std::lock_guard lock(mutex_);
        if (!thread_.joinable()) thread_ = std::thread([this] { loop(); });
    }

    void offer(HelperJob& job) {
        {
            const std::lock_guard lock(mutex_);
            if (!thread_.joinable()) thread_ = std::thread([this] { loop(); });
            queue_.push_back(&job);
            offers_.fetch_add(1, std::memory_order_release);
        }
        wake_.notify_one();
    }

    void finish(HelperJob& job) {
        std::unique_lock lock(mutex_);
        if (!job.taken) {  // withdrawn: run here
            queue_.erase(std::find(queue_.begin(), queue_.end(), &job));
            lock.unlock();
            job.run(job.arg);
            return;
        }
        ended_.wait(lock, [&] { return job.finished; });
    }

    void nudge() {
        {
            const std::lock_guard lock(mutex_);
            if (!thread_.joinable()) return;
            nudged_ = true;
        }
        wake_.notify_one();
    }

    void set_takes_jobs(bool takes) {
        {
            const std::lock_guard lock(mutex_);
            takes_jobs_ = takes;
        }
        wake_.notify_one();
    }

    // fork(): the lock is held across it, so that the child's copy is not held by a thread the child lacks.
    void lock_for_fork() { mutex_.lock(); }
    void unlock_after_fork() { mutex_.unlock(); }

private:
    // Before sleeping, the helper watches for the next offer a while: a small run's report offers its loops
    // tens of microseconds apart, and a sleeping thread takes about as long to wake.
    void watch_for_offer(std::unique_lock<std::mutex>& lock) {
        if (!queue_.empty()) return;
        const std::uint64_t seen = offers_.load(std::memory_order_acquire);
        lock.unlock();
        const auto until = std::chrono::steady_clock::now() + watch_before_sleeping;
        for (int k = 1; offers_.load(std::memory_order_acquire) == seen; ++k) {
#if defined(__x86_64__) || defined(__i386__)
            __builtin_ia32_pause();
#endif
            if (k % 64 == 0 && std::chrono::steady_clock::now() > until) break;
        }
        lock.lock();
    }

    // Its first touches of its stack and of its own heap (a new malloc arena), made when it starts (during a
    // run): on the virtual machines measured, a fresh 4 KiB page costs ~8 us at its first write.
    static void touch_own_memory() {
        volatile char stack[64 << 10];
        for (std::size_t k = 0; k < sizeof stack; k += 4096) stack[k] = 0;
        // 64 KiB: within what glibc keeps at the top of a heap on free (its trim threshold, 128 KiB), so that the
        // helper's small scratch (plane_radii's, the spots') reuses these pages.
        constexpr std::size_t heap_bytes = std::size_t{64} << 10;
        char* volatile heap = static_cast<char*>(std::malloc(heap_bytes));
        if (heap == nullptr) return;
        for (std::size_t k = 0; k < heap_bytes; k += 4096) heap[k] = 0;
        std::free(heap);
    }

    void loop() {
        on_helper = true;
        touch_own_memory();
        std::unique_lock lock(mutex_);
        for (;;) {
            watch_for_offer(lock);
            wake_.wait(lock, [&] { return nudged_ || (takes_jobs_ && !queue_.empty()); });
            if (nudged_ && !(takes_jobs_ && !queue_.empty())) {  // awake now, watching for the offer to come
                nudged_ = false;
                continue;
            }
            nudged_ = false;
            HelperJob* job = queue_.front();
            queue_.pop_front();
            job->taken = true;
            lock.unlock();
            job->run(job->arg);
            lock.lock();
            job->finished = true;
            ended_.notify_all();  // (the Helper's condition, not the job's: the job may be gone once finished)
        }
    }

    static constexpr std::chrono::microseconds watch_before_sleeping{100};
    std::atomic<std::uint64_t> offers_{0};
    std::mutex mutex_;
    std::condition_variable wake_, ended_;
    std::deque<HelperJob*> queue_;
    bool nudged_ = false;
    bool takes_jobs_ = true;
    std::thread thread_;
};

Helper& helper() {
    static Helper* const h = [] {
        auto* made = new Helper;
        pthread_atfork([] { helper().lock_for_fork(); }, [] { helper().unlock_after_fork(); },
                       [] {
                           forked_child = true;
                           helper().unlock_after_fork();
                       });
        return made;
    }();
    return *h;
}

}  // namespace

void start_helper() {
    if (helper_available()) helper().start();
}

void nudge_helper() {
    if (helper_available()) helper().nudge();
}

void offer_to_helper(HelperJob& job) { helper().offer(job); }

void finish_with_helper(HelperJob& job) { helper().finish(job); }

bool helper_available() { return !on_helper && !helper_off && !forked_child && parallel_threads() > 1; }

HelperOff::HelperOff() : before_(helper_off) { helper_off = true; }

HelperOff::~HelperOff() { helper_off = before_; }

void set_helper_takes_jobs(bool takes) { helper().set_takes_jobs(takes); }

}  // namespace dedstream::detail
