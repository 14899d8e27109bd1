#include "dedstream/core/huge_page_heap.hpp"

#include <malloc.h>
#include <sys/mman.h>

#include <algorithm>
#include <cstdlib>

namespace dedstream::memory {

namespace {

constexpr std::uintptr_t huge_page = std::uintptr_t{2} << 20;
constexpr std::size_t mmap_threshold = std::size_t{32} << 20;  // glibc's largest (64-bit)
constexpr std::size_t chunk_header = 2 * sizeof(std::size_t);  // a glibc chunk: prev_size, size; then the data

std::uintptr_t address(const void* p) { return reinterpret_cast<std::uintptr_t>(p); }
std::uintptr_t round_up(std::uintptr_t a) { return (a + huge_page - 1) & ~(huge_page - 1); }
std::uintptr_t round_down(std::uintptr_t a) { return a & ~(huge_page - 1); }

}  // namespace

HugePageHeap put_heap_on_huge_pages(std::size_t bytes) {
    // The block below must come from the heap, not from a mapping of its own: below the mmap threshold.
    bytes = std::min(bytes, mmap_threshold - 2 * huge_page);
    if (bytes < huge_page) return {};
    // Freed memory at the heap's top stays in the process (up to the trim threshold), so the range is not
    // given back by the first large free and handed out again as fresh 4 KiB pages.
    if (mallopt(M_MMAP_THRESHOLD, static_cast<int>(mmap_threshold)) == 0) return {};
    if (mallopt(M_TRIM_THRESHOLD, static_cast<int>(4 * bytes + mmap_threshold)) == 0) return {};

    // Grow the heap by `bytes` plus a page of slack: larger than any free hole a young heap has, the block
    // is carved from the top. Freed, it joins the top again, which then starts at the block's chunk.
    const std::size_t grown = bytes + huge_page;
    void* block = std::malloc(grown);
    if (block == nullptr) return {};
    const std::uintptr_t start = address(block);
    // Past 64 KiB: the pad below is too large for glibc's caches of small freed chunks, so it comes from the top.
    const std::uintptr_t boundary = round_up(start + (std::uintptr_t{64} << 10));
    std::free(block);

    // A pad from the top's start to just below the boundary (never freed; its pages past the header are never
    // touched, so it costs address space only): the top then starts there, its first block's data on the
    // boundary.
    const std::size_t pad_chunk = boundary - start;  // both 16-aligned: exactly the chunk glibc makes for it
    static const void* pad = nullptr;                // held for the process's life (reachable, for leak checkers)
    pad = std::malloc(pad_chunk - sizeof(std::size_t));
    if (address(pad) != start) return {};  // another layout: leave it be (the pad is address space only)

    HugePageHeap heap{boundary, round_down(start - chunk_header + grown)};
    if (!heap.advised() || madvise(reinterpret_cast<void*>(heap.begin), heap.end - heap.begin, MADV_HUGEPAGE) != 0)
        return {};
    return heap;
}

}  // namespace dedstream::memory
