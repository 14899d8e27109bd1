// dedstream sweep SWEEP.toml [--out DIR] [--set KEY=VALUE]... [--threads N]
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "commands.hpp"
#include "dedstream/sweep/sweep_runner.hpp"
#include "dedstream/sweep/sweep_spec.hpp"
#include "interrupt.hpp"

namespace dedstream::app {

namespace {

struct SweepArgs {
    std::string file;
    std::string out_dir;
    std::vector<std::string> sets;
    int threads = 0;
    bool quiet = false;
};

int sweep(const SweepArgs& a) {
    const sweep::SweepSpec spec = sweep::read_sweep_file(a.file, a.sets);
    const std::vector<sweep::SweepPoint> points = sweep::expand(spec);
    const std::string out = a.out_dir.empty() ? "results/" + std::filesystem::path(a.file).stem().string() : a.out_dir;
    SweepProgress progress(!a.quiet, "points");
    sweep::SweepOptions o;
    o.threads = a.threads;
    o.stop = &interrupt_flag();
    o.progress = [&](std::int64_t done, std::int64_t total) { progress.update(done, total); };
    const InterruptGuard guard;
    const sweep::SweepOutcome r = sweep::run_sweep(points, out, o);
    progress.finish();
    if (r.interrupted) {
        std::fprintf(stderr,
                     "dedstream sweep: interrupted with %lld of %lld points done (kept in %s/points); run the same "
                     "command again to finish the rest\n",
                     static_cast<long long>(r.computed + r.reused), static_cast<long long>(r.total), out.c_str());
        return 130;
    }
    fmt::print("dedstream sweep: {} points ({} run now, {} reused) in {:.1f} s -> {}/results.csv\n", r.total,
               r.computed, r.reused, r.wall_seconds, out);
    return 0;
}

}  // namespace

void add_sweep_command(CLI::App& app, int& exit_code) {
    auto a = std::make_shared<SweepArgs>();
    CLI::App* cmd = app.add_subcommand("sweep", "Run the cartesian product of case keys (resumable)");
    cmd->add_option("sweep", a->file, "Sweep file (TOML: base, [grid], [set])")->required();
    cmd->add_option("--out", a->out_dir, "Result directory (default results/<sweep name>)")->type_name("DIR");
    cmd->add_option("--set", a->sets, "Override a case key for every point")->type_name("KEY=VALUE");
    cmd->add_option("--threads", a->threads, "Points run at once (default: all cores)")->check(CLI::NonNegativeNumber);
    cmd->add_flag("--quiet", a->quiet, "No progress bar");
    cmd->callback([a, &exit_code] { exit_code = sweep(*a); });
}

}  // namespace dedstream::app
