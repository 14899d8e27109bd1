#pragma once
// The paper's campaigns, run into one directory (what `dedstream reproduce`
// does before it draws the figures): the Figs. 4-6 sweeps and the campaigns
// beside them, each resumable, then the Figs. 7-8 runs with their density
// samples and contacts, and meta.json. Figures and report are drawn from these
// files by the Python layer.
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "dedstream/io/toml.hpp"

namespace dedstream::sweep {

struct ReproduceOptions {
    std::filesystem::path out_dir = "results/reproduce";
    std::vector<int> figures = {4, 5, 6, 7, 8};
    std::vector<std::string> studies = {"workplane", "batch_size", "models"};  // beyond the paper (study_sweeps)
    toml::table base;  // the case every run starts from (grains, seed, --set keys)
    int threads = 0;   // 0: all cores
    const std::atomic<bool>* stop = nullptr;
    // Called from the calling thread: a campaign starts (its title, its runs),
    // and its progress (runs done, total).
    std::function<void(const std::string& title, std::int64_t runs)> on_campaign;
    std::function<void(std::int64_t done, std::int64_t total)> progress;
    std::function<void()> on_campaign_done;
    double density_interval_us = 20.0;  // Figs. 7-8: density samples
    // The --set assignments already in `base`: checked against the campaigns
    // (check_reproduce_overrides) and recorded in meta.json, with the
    // campaigns that vary a key by design.
    std::vector<std::string> overrides;
};

struct ReproduceOutcome {
    bool interrupted = false;
    double wall_seconds = 0.0;
};

ReproduceOutcome reproduce_paper(const ReproduceOptions& options);

// Runs named cases in parallel, each into DIR/<name> (a run directory with the
// case's outputs); a directory already complete for its case is kept.
// Returns how many were run now.
struct NamedCase;
std::int64_t run_named_cases(const std::vector<NamedCase>& cases, const std::filesystem::path& dir, int threads);

}  // namespace dedstream::sweep
