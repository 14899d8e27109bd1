#pragma once
// Loops over independent items (grains) on several threads: OpenMP when the
// build has it (CMake's FindOpenMP; GCC's libgomp), one thread otherwise.
// Every iteration writes only its own slots, so a result never depends on
// the thread count (tests/core/parallel_test.cpp, and the observers' tests
// at 1 and 2 threads).
#include <cstdint>
#include <exception>

namespace dedstream {

// The threads a parallel_for started from this thread uses: OMP_NUM_THREADS,
// else one per core; 1 in a build without OpenMP.
int parallel_threads();
// Sets it for the loops this thread starts (a sweep's workers, which already
// run one point per core, set 1). n >= 1.
void set_parallel_threads(int n);
// Whether this build runs parallel_for on several threads at all.
bool parallel_build();

// f(i) for i in [0, n), in chunks handed to whichever thread is free (the
// items' costs differ: a grain with contacts has several flights). An
// exception may not leave a thread of the loop (that ends the program): the
// one of the lowest index is rethrown after the loop, whatever the threads.
template <typename F>
void parallel_for(std::int64_t n, F&& f) {
    std::exception_ptr error;
    std::int64_t error_at = n;
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic, 256)
#endif
    for (std::int64_t i = 0; i < n; ++i) {
        try {
            f(i);
        } catch (...) {
#ifdef _OPENMP
#pragma omp critical(dedstream_parallel_for_error)
#endif
            if (i < error_at) {
                error_at = i;
                error = std::current_exception();
            }
        }
    }
    if (error) std::rethrow_exception(error);
}

}  // namespace dedstream
