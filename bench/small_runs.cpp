// Small runs as a user meets them (issue 27): whole processes against /bin/true,
// what a small run's observers cost, and where parallel_for's threads start to
// pay. A benchmark, not a test: it prints figures and judges nothing.
//
//   build/bench/small_runs [--runs N] [--dedstream PATH]
//       /bin/true, `dedstream --version` and the 1000-grain YADE case
//       (validation/yade/crosscheck.py's r15_G1000_medium: `dedstream run --set
//       powder.grains=1000 --set powder.radius_um=15 --set
//       process.carrier_gas_l_min=4 --set process.deposition_rate_g_min=50`) as
//       whole processes, in turn (A B C A B C ...: a machine whose speed drifts
//       slows all alike), N rounds after two of warm-up; the medians [min, max]
//       of the wall times and of the case's library wall (its summary's
//       wall_seconds), against the goals of issue 27; then what a page of fresh
//       memory costs at its first touch (a fresh process pays it for every page).
//   build/bench/small_runs --phases [--runs N] [--set KEY=VALUE]...
//       The same case (with the --set keys too) in this process (run_case), each variant in turn: all
//       observers, the caustic off (observe.caustic_step_mm = 0), no work plane
//       (RunOptions::work_plane = false: no paths recorded, no report), no
//       contact log; one thread and all. Medians of the library wall.
//   build/bench/small_runs --threshold [--runs N]
//       parallel_for's own cost on this machine (its first loop, which starts
//       the threads; a loop on threads already started; one after 50 ms idle,
//       when the threads sleep), then the case under the jets' drag (the
//       path walks the loops run) at G = 8 .. 2000 grains, with 2 threads
//       (threshold 0: every loop on the threads) and 1, in turn: what the
//       threads save or cost at each size, on a free machine and on a busy one
//       (core/parallel.hpp's threshold weighs the two). With --phases --set
//       'gas.model="jets"', the walks' own cost (all observers less no work plane).
#include <fcntl.h>
#include <spawn.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "dedstream/core/parallel.hpp"
#include "dedstream/io/run_request.hpp"
#include "dedstream/simulation.hpp"

extern char** environ;

using namespace dedstream;
using Clock = std::chrono::steady_clock;

namespace {

const std::vector<std::string> kCase = {"powder.grains=1000", "powder.radius_um=15", "process.carrier_gas_l_min=4",
                                        "process.deposition_rate_g_min=50"};
std::vector<std::string> extra_sets;  // --set KEY=VALUE: for --phases, on top of the case

struct Stats {
    double median, min, max;
};

Stats stats_of(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return {v[v.size() / 2], v.front(), v.back()};
}

double ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

// One process, its output into `out` (a file, or /dev/null); the wall time in ms.
double run_process(const std::vector<std::string>& argv, const std::string& out) {
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    posix_spawn_file_actions_t files;
    posix_spawn_file_actions_init(&files);
    posix_spawn_file_actions_addopen(&files, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&files, 2, "/dev/null", O_WRONLY, 0);
    const auto start = Clock::now();
    pid_t pid = 0;
    if (posix_spawn(&pid, args[0], &files, nullptr, args.data(), environ) != 0) {
        std::fprintf(stderr, "small_runs: cannot start %s\n", args[0]);
        std::exit(1);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    const double wall = ms(Clock::now() - start);
    posix_spawn_file_actions_destroy(&files);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        std::fprintf(stderr, "small_runs: %s failed (status %d)\n", args[0], status);
        std::exit(1);
    }
    return wall;
}

// "wall_seconds":X in the summary JSON, in ms.
double library_wall_ms(const std::string& file) {
    std::ifstream in(file);
    std::stringstream text;
    text << in.rdbuf();
    const std::string s = text.str();
    const auto at = s.find("\"wall_seconds\":");
    if (at == std::string::npos) {
        std::fprintf(stderr, "small_runs: no wall_seconds in %s\n", file.c_str());
        std::exit(1);
    }
    return 1e3 * std::strtod(s.c_str() + at + 15, nullptr);
}

// What touching fresh memory costs on this machine: the median over `runs` of the microseconds a 4 KiB page
// takes on its first write (16 MiB mapped anew each time; the kernel's page fault and zeroing), and the same
// with transparent huge pages asked for (madvise MADV_HUGEPAGE). A small run's page faults (perf stat -e
// page-faults) times the first figure is what its memory costs it.
std::pair<double, double> first_touch_us_per_page(int runs) {
    constexpr std::size_t bytes = std::size_t{16} << 20, page = 4096;
    std::vector<double> plain, huge;
    for (int k = 0; k < runs; ++k)
        for (const bool thp : {false, true}) {
            void* map = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
            if (map == MAP_FAILED) return {0.0, 0.0};
            if (thp) madvise(map, bytes, MADV_HUGEPAGE);
            auto* p = static_cast<volatile char*>(map);
            const auto start = Clock::now();
            for (std::size_t at = 0; at < bytes; at += page) p[at] = 1;
            (thp ? huge : plain).push_back(1000.0 * ms(Clock::now() - start) / (bytes / page));
            munmap(map, bytes);
        }
    return {stats_of(plain).median, stats_of(huge).median};
}

int processes(int runs, const std::string& dedstream) {
    const std::string json = "/tmp/small_runs_" + std::to_string(getpid()) + ".json";
    std::vector<std::string> run = {dedstream, "run", "--quiet", "--json"};
    for (const std::string& s : kCase) {
        run.push_back("--set");
        run.push_back(s);
    }
    std::vector<double> truth, version, whole, library;
    for (int k = -2; k < runs; ++k) {
        const double t = run_process({"/bin/true"}, "/dev/null");
        const double v = run_process({dedstream, "--version"}, "/dev/null");
        const double w = run_process(run, json);
        if (k < 0) continue;  // warm-up: page cache, the dynamic loader's cache
        truth.push_back(t);
        version.push_back(v);
        whole.push_back(w);
        library.push_back(library_wall_ms(json));
    }
    std::remove(json.c_str());
    const Stats t = stats_of(truth), v = stats_of(version), w = stats_of(whole), l = stats_of(library);
    std::printf(
        "small_runs: %d rounds in turn of /bin/true, %s --version and the 1000-grain case (%s run --set %s "
        "--set %s --set %s --set %s); wall ms, median [min, max]\n",
        runs, dedstream.c_str(), dedstream.c_str(), kCase[0].c_str(), kCase[1].c_str(), kCase[2].c_str(),
        kCase[3].c_str());
    std::printf("  %-34s %8.2f [%.2f, %.2f]\n", "/bin/true", t.median, t.min, t.max);
    std::printf("  %-34s %8.2f [%.2f, %.2f]   /bin/true + %.2f ms (goal: + 3 ms at most)\n", "dedstream --version",
                v.median, v.min, v.max, v.median - t.median);
    std::printf("  %-34s %8.2f [%.2f, %.2f]   4 x /bin/true + %.2f ms (goal: + 8 ms at most)\n",
                "1000-grain case, whole process", w.median, w.min, w.max, w.median - 4.0 * t.median);
    std::printf("  %-34s %8.2f [%.2f, %.2f]   (goal: below 6 ms)\n", "1000-grain case, library wall", l.median, l.min,
                l.max);
    const auto [plain, huge] = first_touch_us_per_page(std::min(runs, 5));
    std::printf("  %-34s %8.2f us a 4 KiB page (%.2f with transparent huge pages)\n", "first touch of fresh memory",
                plain, huge);
    return 0;
}

model::Case the_case(const std::vector<std::string>& more = {}) {
    io::RunRequest request;
    request.sets = kCase;
    request.sets.insert(request.sets.end(), extra_sets.begin(), extra_sets.end());
    request.sets.insert(request.sets.end(), more.begin(), more.end());
    return io::prepare_run(request).case_;
}

double library_wall(const model::Case& c, const RunOptions& o) { return 1e3 * run_case(c, o).wall_seconds; }

int phases(int runs) {
    struct Variant {
        const char* name;
        model::Case c;
        RunOptions options;
        int threads;  // 0: all
    };
    RunOptions all, no_plane, no_log;
    no_plane.work_plane = false;
    no_log.keep_contacts = false;
    const model::Case c = the_case();
    std::vector<Variant> variants = {
        {"all observers, all threads", c, all, 0},
        {"all observers, 1 thread", c, all, 1},
        {"caustic off (caustic_step_mm = 0)", the_case({"observe.caustic_step_mm=0"}), all, 1},
        {"no contact log", c, no_log, 1},
        {"no work plane (no paths, no report)", c, no_plane, 1},
    };
    const int cores = parallel_threads();
    std::vector<std::vector<double>> walls(variants.size());
    for (int k = -2; k < runs; ++k)
        for (std::size_t v = 0; v < variants.size(); ++v) {
            set_parallel_threads(variants[v].threads > 0 ? variants[v].threads : cores);
            const double w = library_wall(variants[v].c, variants[v].options);
            if (k >= 0) walls[v].push_back(w);
        }
    set_parallel_threads(cores);
    std::printf(
        "small_runs --phases: the 1000-grain case in this process, %d rounds in turn; library wall ms, median "
        "[min, max]\n",
        runs);
    for (std::size_t v = 0; v < variants.size(); ++v) {
        const Stats s = stats_of(walls[v]);
        std::printf("  %-40s %7.2f [%.2f, %.2f]\n", variants[v].name, s.median, s.min, s.max);
    }
    return 0;
}

// One parallel_for of n trivial items (on the threads: threshold 0), in ms.
double loop_ms(std::int64_t n) {
    std::vector<double> out(static_cast<std::size_t>(n));
    const auto start = Clock::now();
    parallel_for(n, [&](std::int64_t i) { out[static_cast<std::size_t>(i)] = static_cast<double>(i) * 0.5; });
    return ms(Clock::now() - start);
}

int threshold(int runs) {
    const int cores = parallel_threads();
    set_parallel_min_items(0);
    std::printf("small_runs --threshold: %d threads; parallel_for's own cost (trivial items, threshold 0), ms\n",
                cores);
    std::printf("  %-50s %8.3f\n", "the process's first loop (starts the threads)", loop_ms(2 * cores));
    std::vector<double> warm, idle;
    for (int k = 0; k < 200; ++k) warm.push_back(loop_ms(2 * cores));
    for (int k = 0; k < std::max(5, runs / 2); ++k) {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        idle.push_back(loop_ms(2 * cores));
    }
    const Stats w = stats_of(warm), i = stats_of(idle);
    std::printf("  %-50s %8.3f [%.3f, %.3f]\n", "a loop on running threads, median of 200", w.median, w.min, w.max);
    std::printf("  %-50s %8.3f [%.3f, %.3f]\n", "a loop after 50 ms idle (threads asleep)", i.median, i.min, i.max);
    std::printf(
        "the case under the jets' drag (gas.model = \"jets\"), G grains; library wall ms, median of %d in "
        "turn\n  %8s %12s %12s %8s\n",
        runs, "G", "1 thread", "2 threads", "2 / 1");
    for (const long long g : {8LL, 32LL, 128LL, 256LL, 512LL, 1000LL, 2000LL}) {
        const model::Case c = the_case({"gas.model=\"jets\"", "powder.grains=" + std::to_string(g)});
        RunOptions o;
        o.keep_contacts = false;
        std::vector<double> one, two;
        for (int k = -1; k < runs; ++k) {
            set_parallel_threads(1);
            const double a = library_wall(c, o);
            set_parallel_threads(std::max(2, cores));
            const double b = library_wall(c, o);
            if (k < 0) continue;
            one.push_back(a);
            two.push_back(b);
        }
        const double a = stats_of(one).median, b = stats_of(two).median;
        std::printf("  %8lld %12.3f %12.3f %8.3f\n", g, a, b, b / a);
    }
    set_parallel_threads(cores);
    set_parallel_min_items(default_parallel_min_items);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    int runs = 21;
    std::string mode = "processes", dedstream = DEDSTREAM_CLI;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--runs" && i + 1 < argc) {
            runs = std::max(1, std::atoi(argv[++i]));
        } else if (a == "--dedstream" && i + 1 < argc) {
            dedstream = argv[++i];
        } else if (a == "--set" && i + 1 < argc) {
            extra_sets.emplace_back(argv[++i]);
        } else if (a == "--phases" || a == "--threshold") {
            mode = a.substr(2);
        } else {
            std::fprintf(stderr,
                         "usage: small_runs [--runs N] [--dedstream PATH] | --phases [--runs N] [--set KEY=VALUE]... "
                         "| --threshold [--runs N]\n");
            return 2;
        }
    }
    if (mode == "phases") return phases(runs);
    if (mode == "threshold") return threshold(runs);
    return processes(runs, dedstream);
}
