#include "huge_page_restart.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string_view>

#include <fmt/format.h>

#include "mpi_sweep.hpp"

extern char** environ;

namespace dedstream::app {

namespace {

std::vector<char*> command_line;

constexpr std::string_view hugetlb_tunable = "glibc.malloc.hugetlb";

// Whether the kernel gives transparent huge pages to a range that asks (its mode is "always" or "madvise").
bool transparent_huge_pages_on() {
    std::ifstream f("/sys/kernel/mm/transparent_hugepage/enabled");
    const std::string mode((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    return mode.find("[always]") != std::string::npos || mode.find("[madvise]") != std::string::npos;
}

bool under_mpi_launcher() {
    return mpi_launched_ranks() > 1 || std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") ||
           std::getenv("PMIX_RANK");
}

}  // namespace

void remember_command_line(int argc, char** argv) { command_line.assign(argv, argv + argc); }

std::optional<std::string> tunables_with_huge_pages(const char* current) {
    const std::string_view now = current ? current : "";
    // glibc's syntax: name=value pairs separated by ':'.
    for (std::size_t at = 0; at <= now.size();) {
        const std::size_t end = std::min(now.find(':', at), now.size());
        const std::string_view item = now.substr(at, end - at);
        if (item.substr(0, item.find('=')) == hugetlb_tunable) return std::nullopt;
        at = end + 1;
    }
    const std::string added = fmt::format("{}=1", hugetlb_tunable);
    return now.empty() ? added : fmt::format("{}:{}", now, added);
}

void restart_on_huge_pages_if_large(double estimated_seconds, bool quiet,
                                    const std::vector<std::filesystem::path>& created) {
#if defined(__linux__) && defined(__GLIBC__)
    const char* setting = std::getenv("DEDSTREAM_HUGE_PAGES");
    std::string_view mode = setting ? setting : "";
    if (!mode.empty() && mode != "off" && mode != "auto" && mode != "always") {
        std::fprintf(stderr,
                     "dedstream run: warning: DEDSTREAM_HUGE_PAGES=%s is not one of off, auto, always: taken as "
                     "auto\n",
                     setting);
        mode = "auto";
    }
    if (mode == "off" || command_line.empty()) return;
    if (mode != "always" && !(estimated_seconds >= 1.0)) return;
    const std::optional<std::string> tunables = tunables_with_huge_pages(std::getenv("GLIBC_TUNABLES"));
    if (!tunables || under_mpi_launcher() || !transparent_huge_pages_on()) return;
    // The environment as it is, GLIBC_TUNABLES replaced or added.
    const std::string entry = "GLIBC_TUNABLES=" + *tunables;
    std::vector<char*> env;
    for (char** e = environ; *e != nullptr; ++e)
        if (std::strncmp(*e, "GLIBC_TUNABLES=", 15) != 0) env.push_back(*e);
    env.push_back(const_cast<char*>(entry.c_str()));
    env.push_back(nullptr);
    std::vector<char*> args = command_line;
    args.push_back(nullptr);
    for (const std::filesystem::path& d : created) {  // deepest first; the new process makes them again
        std::error_code ec;
        if (!std::filesystem::remove(d, ec)) break;
    }
    if (!quiet)
        std::fprintf(stderr, "dedstream run: starting again with glibc's heap on huge pages (%s)\n", entry.c_str());
    std::fflush(stdout);
    std::fflush(stderr);
    execve("/proc/self/exe", args.data(), env.data());
    // Not restarted (no /proc, say): the run goes on here, its directories made again.
    for (auto d = created.rbegin(); d != created.rend(); ++d) {
        std::error_code ec;
        std::filesystem::create_directory(*d, ec);
    }
#else
    (void)estimated_seconds;
    (void)quiet;
    (void)created;
#endif
}

}  // namespace dedstream::app
