// dedstream reproduce [--out DIR] [--grains N] [--figures 4,5,6,7,8]
//                     [--studies workplane,batch_size,models[,gas][,laser]]
//                     [--set KEY=VALUE]... [--threads N]
//
// Runs the paper's campaigns (resumable, like sweeps), then draws the figures
// and writes report.md with the Python layer (python3 -m dedstream.figures).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "commands.hpp"
#include "dedstream/io/case_error.hpp"
#include "dedstream/io/case_file.hpp"
#include "dedstream/io/key_schema.hpp"
#include "dedstream/sweep/paper_campaigns.hpp"
#include "dedstream/sweep/reproduce.hpp"
#include "interrupt.hpp"
#include "number_options.hpp"

#ifndef DEDSTREAM_PYTHON_DIR
#define DEDSTREAM_PYTHON_DIR "python"
#endif
#ifndef DEDSTREAM_REFERENCE_DIR
#define DEDSTREAM_REFERENCE_DIR "data/paper_reference"
#endif

namespace dedstream::app {

namespace {

struct ReproduceArgs {
    std::string out_dir = "results/reproduce";
    std::string grains = "10000";
    std::string figures = "4,5,6,7,8";
    std::string studies = "workplane,batch_size,models";
    std::vector<std::string> sets;
    std::string threads = "0";
    bool quiet = false;
    bool no_plots = false;
    std::string sample_interval_us = "20";
};

// The numbers, read and checked before anything runs.
struct ReproduceNumbers {
    std::int64_t grains;
    int threads;
    double sample_interval_us;
};

ReproduceNumbers numbers_of(const ReproduceArgs& a) {
    ReproduceNumbers n;
    // powder.grains' own range: --grains sets that key.
    const io::KeyDecl& grains = *io::find_key("powder.grains");
    n.grains =
        integer_option("--grains", a.grains, grains.integer_range->first, grains.integer_range->second, grains.allowed);
    n.threads =
        static_cast<int>(integer_option("--threads", a.threads, 0, 1024, "an integer from 0 to 1024; 0 for all cores"));
    const char* interval_allowed = "a number of microseconds, 0.01 <= value <= 1000000";
    const double us = number_option("--sample-interval-us", a.sample_interval_us, interval_allowed);
    if (!(us >= 0.01 && us <= 1e6))
        throw io::CaseError(fmt::format("invalid value for --sample-interval-us: {} (allowed: {})",
                                        a.sample_interval_us, interval_allowed));
    n.sample_interval_us = us;
    return n;
}

// "none": no figure of the paper (then --studies names what to run).
std::vector<int> parse_figures(const std::string& text) {
    std::vector<int> out;
    if (text == "none") return out;
    std::stringstream in(text);
    std::string item;
    while (std::getline(in, item, ',')) {
        if (item != "4" && item != "5" && item != "6" && item != "7" && item != "8")
            throw io::CaseError(
                fmt::format("invalid value for --figures: {} (allowed: a comma-separated list of 4, 5, "
                            "6, 7, 8, or none)",
                            text));
        if (std::find(out.begin(), out.end(), std::stoi(item)) != out.end())
            throw io::CaseError(
                fmt::format("invalid value for --figures: {} ({} is listed twice; allowed: each "
                            "figure once)",
                            text, item));
        out.push_back(std::stoi(item));
    }
    if (out.empty()) throw io::CaseError("invalid value for --figures: empty (allowed: e.g. 4,5,6,7,8, or none)");
    return out;
}

std::vector<std::string> parse_studies(const std::string& text) {
    const std::vector<std::string> known = sweep::study_names();
    std::string allowed;
    for (const auto& k : known) allowed += (allowed.empty() ? "" : ", ") + k;
    std::vector<std::string> out;
    std::stringstream in(text);
    for (std::string item; std::getline(in, item, ',');) {
        if (std::find(known.begin(), known.end(), item) == known.end())
            throw io::CaseError(
                fmt::format("invalid value for --studies: {} (allowed: a comma-separated list of {}, "
                            "or none)",
                            text, allowed));
        if (std::find(out.begin(), out.end(), item) != out.end())
            throw io::CaseError(
                fmt::format("invalid value for --studies: {} ({} is listed twice; allowed: each study once)", text,
                            item));
        out.push_back(item);
    }
    // No study is "none", said so; an empty value is more likely a script's unset variable.
    if (out.empty())
        throw io::CaseError(
            fmt::format("invalid value for --studies: empty (allowed: a comma-separated list of {}, or none)",
                        allowed));
    return out;
}

int reproduce(const ReproduceArgs& a) {
    const auto start = std::chrono::steady_clock::now();
    const ReproduceNumbers n = numbers_of(a);
    sweep::ReproduceOptions o;
    o.out_dir = a.out_dir;
    o.figures = parse_figures(a.figures);
    o.studies = a.studies == "none" ? std::vector<std::string>{} : parse_studies(a.studies);
    if (o.figures.empty() && o.studies.empty())
        throw io::CaseError(
            "invalid values for --figures and --studies: none and none (allowed: at least one figure or study)");
    for (const auto& r : sweep::check_reproduce_overrides(a.sets, o.figures, o.studies))
        for (const auto& campaign : r.not_applied_in)
            if (!a.quiet)
                std::fprintf(stderr, "dedstream reproduce: --set %s applies to every run but %s's, which varies it\n",
                             r.assignment.c_str(), campaign.c_str());
    io::apply_override(o.base, "powder.grains=" + std::to_string(n.grains));
    io::apply_overrides(o.base, a.sets);
    io::build_case(o.base);  // refuse a bad key before anything runs
    o.threads = n.threads;
    o.density_interval_us = n.sample_interval_us;
    o.overrides = a.sets;
    o.stop = &interrupt_flag();
    SweepProgress progress(!a.quiet, "runs");
    o.on_campaign = [&](const std::string& title, std::int64_t runs) {
        if (!a.quiet) std::fprintf(stderr, "%s (%lld runs)\n", title.c_str(), static_cast<long long>(runs));
        progress = SweepProgress(!a.quiet, "runs");
    };
    o.progress = [&](std::int64_t done, std::int64_t total) { progress.update(done, total); };
    o.on_campaign_done = [&] { progress.finish(); };
    const InterruptGuard guard;
    const sweep::ReproduceOutcome r = sweep::reproduce_paper(o);
    if (r.interrupted) {
        std::fprintf(stderr, "dedstream reproduce: interrupted; run the same command again to resume\n");
        return 130;
    }
    const std::filesystem::path out(a.out_dir);

    if (a.no_plots) {
        fmt::print("dedstream reproduce: data in {} (figures skipped)\n", out.string());
        return 0;
    }
    const char* python = std::getenv("DEDSTREAM_PYTHON");
    const std::string cmd = fmt::format(
        "PYTHONPATH='{}'${{PYTHONPATH:+:$PYTHONPATH}} '{}' -m dedstream.figures '{}' --reference '{}' --figures '{}' "
        "--studies '{}'{}",
        DEDSTREAM_PYTHON_DIR, python ? python : "/usr/bin/python3", out.string(), DEDSTREAM_REFERENCE_DIR, a.figures,
        a.studies, a.quiet ? " --quiet" : "");
    const int rc = std::system(cmd.c_str());
    if (rc != 0) {
        std::fprintf(stderr, "dedstream reproduce: the figure script failed (%s); the data is kept in %s\n",
                     cmd.c_str(), out.string().c_str());
        return 1;
    }
    fmt::print("dedstream reproduce: figures, data and report.md in {} ({:.0f} s)\n", out.string(),
               std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    return 0;
}

}  // namespace

void add_reproduce_command(CLI::App& app, int& exit_code) {
    auto a = std::make_shared<ReproduceArgs>();
    CLI::App* cmd = app.add_subcommand("reproduce", "Run the paper's campaigns, draw Figs. 4-8, write report.md");
    cmd->add_option("--out", a->out_dir, "Output directory")->capture_default_str()->type_name("DIR");
    cmd->add_option("--grains", a->grains, "Grains per run (powder.grains: <allowed:powder.grains>)")
        ->capture_default_str()
        ->type_name("N");
    cmd->add_option("--figures", a->figures, "Which figures, e.g. 4,8, or none")->capture_default_str();
    cmd->add_option("--studies", a->studies,
                    "Which studies beyond the paper: workplane, batch_size, models, gas, laser (gas and laser not in "
                    "the default), or none")
        ->capture_default_str();
    cmd->add_option("--set", a->sets, "Override a case key in every run, e.g. process.insertion=poisson")
        ->type_name("KEY=VALUE")
        ->allow_extra_args(false);
    cmd->add_option("--threads", a->threads, "Runs at once, 0 to 1024 (default 0: all cores)")->type_name("N");
    cmd->add_option("--sample-interval-us", a->sample_interval_us,
                    "Fig. 7 density sampling interval [us], 0.01 to 1000000")
        ->capture_default_str()
        ->type_name("US");
    cmd->add_flag("--no-plots", a->no_plots, "Run the campaigns only");
    cmd->add_flag("--quiet", a->quiet, "No progress output");
    cmd->callback([a, &exit_code] { exit_code = reproduce(*a); });
}

}  // namespace dedstream::app
