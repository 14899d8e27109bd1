#pragma once
// Work shared with one helper thread that the caller never waits for unless
// the helper has started it: for short loops (the stream report's caustic:
// walks, sorts and resamples of 0.1-2 ms each from 4000 to 10^4 grains),
// where an OpenMP team does not pay. Its end is a barrier: a loop started
// while the other core is busy waits for the woken thread to be scheduled
// (~12 ms, a scheduler slice; core/parallel.hpp), longer than the whole
// loop. Here the caller takes items too and, when none is left,
// withdraws the helper's share if the helper has not begun it: a busy
// machine costs the caller nothing but doing the work itself.
//
// Every item writes only its own slots, so a result never depends on which
// thread ran an item, nor on the thread count (tests/core/helper_thread_test.cpp).
// With parallel_threads() == 1 (--threads 1, a sweep's or a slab's worker,
// a build without OpenMP) everything runs on the caller, in order.
#include <atomic>
#include <cstdint>
#include <exception>
#include <type_traits>
#include <utility>

#include "dedstream/core/parallel.hpp"

namespace dedstream {

namespace detail {

// A piece of work offered to the helper: run(arg) once, by the helper if it
// takes it first, else by whoever finishes it.
struct HelperJob {
    void (*run)(void* arg) = nullptr;
    void* arg = nullptr;
    bool taken = false;     // the helper has begun it (under the helper's lock)
    bool finished = false;  // the helper has ended it (under the helper's lock)
};

// Starts the helper thread now, if it is available and not yet started (else
// the first offer does), e.g. before a run whose report will share its loops,
// so that its start costs the report nothing.
void start_helper();
// Wakes a sleeping helper to watch for an offer about to come (a thread woken
// from sleep takes ~50-200 us to run here): e.g. when a run ends, before its
// report. No-op if it is not started.
void nudge_helper();
// Offers the job to the helper thread (started on first use).
void offer_to_helper(HelperJob& job);
// Returns once the job has run: here, if the helper has not taken it, else
// when the helper ends it.
void finish_with_helper(HelperJob& job);
// Whether sharing may use the helper: more than one thread allowed, and not
// called on the helper itself (whose own share then runs in order).
bool helper_available();
// The workers for_each_shared may use here: 2 when the helper is available, else 1 (a loop split in parts, one a
// worker, splits it only when there are two).
inline int shared_workers() { return helper_available() ? 2 : 1; }
// While one lives, the loops started on this thread run on it alone, as with
// one thread (work too small to pay for the helper's start and first touches
// of memory in a fresh process).
class HelperOff {
public:
    HelperOff();
    ~HelperOff();
    HelperOff(const HelperOff&) = delete;
    HelperOff& operator=(const HelperOff&) = delete;

private:
    bool before_;
};
// For tests: while false, the helper takes no job (as on a machine whose other
// core is busy), so every share is withdrawn and run by the caller.
void set_helper_takes_jobs(bool takes);

}  // namespace detail

// f(i, worker) for i in [0, n): worker 0 is the calling thread, 1 the helper
// (for scratch space per worker). Items are handed out one at a time, in
// index order, to whichever thread asks; an exception may not leave a
// thread, so the one of the lowest index is rethrown after the loop.
template <typename F>
void for_each_shared(std::int64_t n, F&& f) {
    if (n <= 0) return;
    if (n == 1 || !detail::helper_available()) {
        for (std::int64_t i = 0; i < n; ++i) f(i, 0);
        return;
    }
    struct Share {
        std::remove_reference_t<F>* f = nullptr;
        std::int64_t n = 0;
        std::atomic<std::int64_t> next{0};
        std::exception_ptr error[2] = {};
        std::int64_t error_at[2] = {};
        void take(int worker) {
            error_at[worker] = n;
            for (std::int64_t i; (i = next.fetch_add(1, std::memory_order_relaxed)) < n;) {
                try {
                    (*f)(i, worker);
                } catch (...) {
                    if (i < error_at[worker]) {
                        error_at[worker] = i;
                        error[worker] = std::current_exception();
                    }
                }
            }
        }
    } share;
    share.f = &f;
    share.n = n;
    detail::HelperJob job;
    job.run = [](void* s) { static_cast<Share*>(s)->take(1); };
    job.arg = &share;
    share.error_at[1] = n;
    detail::offer_to_helper(job);
    share.take(0);
    detail::finish_with_helper(job);  // the helper's items all ended (or its share, withdrawn, found none left)
    const int first = share.error_at[0] <= share.error_at[1] ? 0 : 1;
    if (share.error[first]) std::rethrow_exception(share.error[first]);
}

// A task begun on the helper when it is free, while the caller goes on;
// finish() (or the destructor) returns once it has run, here if the helper
// had not begun it. Exceptions thrown by the task come out of finish().
template <typename F>
class SharedTask {
public:
    explicit SharedTask(F f) : f_(std::move(f)) {
        if (!detail::helper_available()) return;  // runs in finish()
        job_.run = [](void* self) { static_cast<SharedTask*>(self)->run_once(); };
        job_.arg = this;
        detail::offer_to_helper(job_);
        offered_ = true;
    }
    SharedTask(const SharedTask&) = delete;
    SharedTask& operator=(const SharedTask&) = delete;
    ~SharedTask() {
        try {
            finish();
        } catch (...) {  // already reported by an explicit finish(), or dropped with the caller's own exception
        }
    }
    void finish() {
        if (offered_) {
            offered_ = false;
            detail::finish_with_helper(job_);
        } else if (!ran_) {
            run_once();
        }
        if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
    }

private:
    void run_once() {
        ran_ = true;
        try {
            f_();
        } catch (...) {
            error_ = std::current_exception();
        }
    }
    F f_;
    detail::HelperJob job_;
    bool offered_ = false;
    bool ran_ = false;
    std::exception_ptr error_;
};

}  // namespace dedstream
