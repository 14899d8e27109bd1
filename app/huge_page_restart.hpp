#pragma once
// A large run's heap on transparent huge pages, by starting the command again.
//
// Why: a run of 10^5 grains or more spends much of its time in first touches
// of fresh memory, ~8 us a 4 KiB page on the virtual machines measured. The
// command puts the first 28 MiB of its main heap on huge pages itself
// (core/huge_page_heap.hpp); beyond that, and in every other thread's malloc
// arena (a slab worker's), pages are 4 KiB. glibc's own switch for all of its
// heap, GLIBC_TUNABLES=glibc.malloc.hugetlb=1, is read only when a program
// starts: 10^6 steady-state grains in slabs on two threads took 7.1 s with it
// against 9.0 s, and 474 MiB against 527 (docs/performance.md).
//
// How: once `dedstream run` has read and checked its case (before any output
// or work), a run estimated at a second or more starts the same command again
// in place (exec of itself: same process, arguments and environment) with
// that setting added. Not when the user's GLIBC_TUNABLES already names
// glibc.malloc.hugetlb (which also keeps the new process from starting
// again), under an MPI launcher, where the kernel's transparent huge pages
// are off, or with DEDSTREAM_HUGE_PAGES=off; DEDSTREAM_HUGE_PAGES=always
// restarts any run (for the tests), auto (or unset) is the default, and any
// other value is warned about and taken as auto. Only where memory lies changes: the
// results are the same.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace dedstream::app {

// main's arguments, which a restart repeats.
void remember_command_line(int argc, char** argv);

// GLIBC_TUNABLES for the restart: `current` (nullptr when unset) with
// glibc.malloc.hugetlb=1 added; nullopt when it already sets
// glibc.malloc.hugetlb (the user's choice stands).
std::optional<std::string> tunables_with_huge_pages(const char* current);

// Starts the command again as above when the run is estimated at
// `estimated_seconds` >= 1 (or DEDSTREAM_HUGE_PAGES says always), first
// removing the (empty) directories `created` that this process made for
// --out, which the new one makes again. Returns only when it does not
// restart (or when the exec fails: the run then goes on here).
void restart_on_huge_pages_if_large(double estimated_seconds, bool quiet,
                                    const std::vector<std::filesystem::path>& created);

}  // namespace dedstream::app
