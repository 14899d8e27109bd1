#include "dedstream/core/huge_page_heap.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "dedstream/model/presets.hpp"
#include "dedstream/simulation.hpp"

using namespace dedstream;

namespace {

bool under_address_sanitizer() {
#if defined(__SANITIZE_ADDRESS__)
    return true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
    return true;
#endif
#endif
    return false;
}

// The kernel's setting: "always [madvise] never" with the one in force in brackets.
bool kernel_gives_huge_pages_when_advised() {
    std::ifstream in("/sys/kernel/mm/transparent_hugepage/enabled");
    std::string s;
    std::getline(in, s);
    return s.find("[always]") != std::string::npos || s.find("[madvise]") != std::string::npos;
}

// The VmFlags line of the mapping holding address a in /proc/self/smaps ("hg": MADV_HUGEPAGE).
std::string vm_flags_at(std::uintptr_t a) {
    std::ifstream in("/proc/self/smaps");
    bool inside = false;
    for (std::string line; std::getline(in, line);) {
        std::uintptr_t lo = 0, hi = 0;
        char dash = 0;
        std::istringstream head(line);
        if (head >> std::hex >> lo >> dash >> hi && dash == '-') {
            inside = lo <= a && a < hi;
        } else if (inside && line.rfind("VmFlags:", 0) == 0) {
            return line;
        }
    }
    return {};
}

long minor_faults() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return u.ru_minflt;
}

}  // namespace

// In a process of its own (the heap's layout and glibc's settings are the process's): the heap's next
// allocations land in the advised range, the mapping there is marked MADV_HUGEPAGE, and writing 4 MiB
// there takes a few page faults, not the 1024 of 4 KiB pages.
TEST(HugePageHeap, TheNextAllocationsLandOnAdvisedHugePages) {
    if (under_address_sanitizer()) GTEST_SKIP() << "ASan's allocator is not glibc's";
    if (!kernel_gives_huge_pages_when_advised()) GTEST_SKIP() << "transparent huge pages are off in this kernel";
    EXPECT_EXIT(
        {
            const memory::HugePageHeap heap = memory::put_heap_on_huge_pages(std::size_t{16} << 20);
            if (!heap.advised()) {
                std::fprintf(stderr, "not advised\n");
                std::exit(1);
            }
            if (heap.begin % (std::uintptr_t{2} << 20) != 0 || heap.end - heap.begin < (std::size_t{14} << 20)) {
                std::fprintf(stderr, "range [%#lx, %#lx)\n", heap.begin, heap.end);
                std::exit(2);
            }
            std::vector<char> block(std::size_t{4} << 20);  // value-initialised: written, page by page
            const auto at = reinterpret_cast<std::uintptr_t>(block.data());
            if (at < heap.begin || at + block.size() > heap.end) {
                std::fprintf(stderr, "block at %#lx outside [%#lx, %#lx)\n", at, heap.begin, heap.end);
                std::exit(3);
            }
            if (vm_flags_at(at).find(" hg") == std::string::npos) {
                std::fprintf(stderr, "flags: %s\n", vm_flags_at(at).c_str());
                std::exit(4);
            }
            std::vector<char> second(std::size_t{4} << 20);
            const long before = minor_faults();
            for (std::size_t i = 0; i < second.size(); i += 4096) second[i] = static_cast<char>(i);
            std::vector<char> third(std::size_t{4} << 20, 1);
            const long faults = minor_faults() - before;
            if (faults > 64) {
                std::fprintf(stderr, "%ld page faults for 4 MiB\n", faults);
                std::exit(5);
            }
            std::exit(second[4096] + third[0] == 1 ? 0 : 6);
        },
        ::testing::ExitedWithCode(0), "");
}

// Where the memory comes from changes no result: a run after the heap is placed is the run without it.
TEST(HugePageHeap, ARunOnTheAdvisedHeapIsTheSameRun) {
    if (under_address_sanitizer()) GTEST_SKIP() << "ASan's allocator is not glibc's";
    model::Case c = model::default_case();
    c.powder.grains = 300;
    const RunResult plain = run_case(c);
    EXPECT_EXIT(
        {
            memory::put_heap_on_huge_pages(std::size_t{16} << 20);
            const RunResult r = run_case(c);
            const bool same =
                r.contacts == plain.contacts && r.stats.events == plain.stats.events &&
                r.mean_rebound_deg == plain.mean_rebound_deg &&
                r.standoffs[0].fraction == plain.standoffs[0].fraction &&
                r.standoffs[1].fraction == plain.standoffs[1].fraction &&
                r.stream.caustic.waist.z_m == plain.stream.caustic.waist.z_m &&
                r.stream.caustic.waist.z_standard_error_m == plain.stream.caustic.waist.z_standard_error_m;
            std::exit(same ? 0 : 1);
        },
        ::testing::ExitedWithCode(0), "");
}
