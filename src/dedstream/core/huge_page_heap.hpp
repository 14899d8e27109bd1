#pragma once
// The first tens of MiB of the process's heap on transparent huge pages, for
// programs (the `dedstream` command) whose runs are short.
//
// Why: on the virtual machines dedstream is measured on, the first write to a
// fresh 4 KiB page costs ~8 µs (the kernel's fault under the hypervisor), and
// a 2 MiB huge page ~100 µs, 0.2 µs per 4 KiB (bench/small_runs prints both).
// A 1000-grain run touches ~1000 fresh pages: 8 of its 20 ms went to page
// faults. glibc's own switch for this (GLIBC_TUNABLES=glibc.malloc.hugetlb=1)
// is read only from the environment at start-up, so the program does the same
// itself, once, before its runs allocate.
//
// How: glibc's main heap grows from one end; this grows it now by `bytes`
// (virtual memory only: nothing is touched), places its top on a 2 MiB
// boundary, gives the kernel MADV_HUGEPAGE for the range, and raises glibc's
// mmap threshold to 32 MiB (the largest it adapts to by itself) so that the
// arrays of a small run are carved from that range rather than mapped anew.
// Where the kernel has no transparent huge pages (or they are off), or glibc's
// heap is not laid out as expected, nothing is advised and the heap stays as
// it was: only the cost changes, never a result.
#include <cstddef>
#include <cstdint>

namespace dedstream::memory {

struct HugePageHeap {
    std::uintptr_t begin = 0;  // the advised range [begin, end) of the heap, 2 MiB aligned
    std::uintptr_t end = 0;
    bool advised() const { return end > begin; }
};

// Call once, early (before large allocations), from a program's main thread.
// Later allocations up to `bytes` in all (at most 28 MiB: the range is carved
// from glibc's heap below its mmap threshold) land in the advised range.
HugePageHeap put_heap_on_huge_pages(std::size_t bytes);

}  // namespace dedstream::memory
