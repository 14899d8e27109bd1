#include "dedstream/sweep/reproduce.hpp"

#include <algorithm>
#include <chrono>
#include <exception>
#include <mutex>
#include <thread>

#include <nlohmann/json.hpp>

#include "dedstream/core/parallel.hpp"
#include "dedstream/io/case_file.hpp"
#include "dedstream/io/results.hpp"
#include "dedstream/io/run_directory.hpp"
#include "dedstream/simulation.hpp"
#include "dedstream/sweep/paper_campaigns.hpp"
#include "dedstream/sweep/sweep_runner.hpp"
#include "dedstream/version.hpp"

namespace dedstream::sweep {

namespace {

bool has(const std::vector<int>& v, int x) { return std::find(v.begin(), v.end(), x) != v.end(); }

void write_meta(const ReproduceOptions& o, const model::Case& base_case, const std::vector<OverrideReach>& reach,
                double wall_seconds) {
    nlohmann::ordered_json meta;
    meta["grains"] = base_case.powder.grains;
    meta["seed"] = base_case.run.seed;
    meta["engine"] = model::to_string(base_case.run.engine);
    meta["insertion"] = model::to_string(base_case.process.insertion);
    meta["timestep_factor"] = base_case.run.timestep_factor;
    meta["wall_seconds"] = wall_seconds;
    meta["dedstream_version"] = version;
    meta["figures"] = o.figures;
    meta["studies"] = o.studies;
    meta["overrides"] = o.overrides;
    nlohmann::ordered_json not_applied = nlohmann::ordered_json::object();
    for (const auto& r : reach)
        if (!r.not_applied_in.empty()) not_applied[r.assignment] = r.not_applied_in;
    meta["overrides_not_applied_in"] = not_applied;  // campaigns that vary the key by design
    io::write_file_atomically(o.out_dir / "meta.json", meta.dump(2) + "\n");
}

}  // namespace

namespace {
// Named runs into OUT/<campaign>/<run>, then its campaign.json with the timing.
void run_named_campaign(const ReproduceOptions& o, const Campaign& campaign, const std::vector<NamedCase>& runs) {
    const auto runs_start = std::chrono::steady_clock::now();
    if (o.on_campaign) o.on_campaign(campaign.title, static_cast<std::int64_t>(runs.size()));
    const std::int64_t computed = run_named_cases(runs, o.out_dir / campaign.name, o.threads);
    if (o.on_campaign_done) o.on_campaign_done();
    write_campaign_json(campaign, runs, o.out_dir / campaign.name,
                        {std::chrono::duration<double>(std::chrono::steady_clock::now() - runs_start).count(), computed,
                         static_cast<std::int64_t>(runs.size()) - computed});
}
}  // namespace

std::int64_t run_named_cases(const std::vector<NamedCase>& cases, const std::filesystem::path& dir, int threads) {
    std::vector<const NamedCase*> todo;
    for (const NamedCase& n : cases)
        if (!io::run_directory_complete(dir / n.name, n.case_)) todo.push_back(&n);
    const unsigned hardware = std::max(1u, std::thread::hardware_concurrency());
    const std::size_t workers = std::min<std::size_t>(todo.size(), threads > 0 ? threads : hardware);
    std::atomic<std::size_t> next{0};
    std::exception_ptr error;
    std::mutex m;
    std::vector<std::thread> pool;
    for (std::size_t w = 0; w < workers; ++w)
        pool.emplace_back([&] {
            if (workers > 1) set_parallel_threads(1);  // the cases already share the cores
            for (std::size_t k; (k = next.fetch_add(1)) < todo.size();) {
                try {
                    RunOptions o;
                    io::run_to_directory(todo[k]->case_, dir / todo[k]->name, o);
                } catch (...) {
                    std::lock_guard<std::mutex> lock(m);
                    if (!error) error = std::current_exception();
                }
            }
        });
    for (auto& t : pool) t.join();
    if (error) std::rethrow_exception(error);
    return static_cast<std::int64_t>(todo.size());
}

ReproduceOutcome reproduce_paper(const ReproduceOptions& o) {
    const auto start = std::chrono::steady_clock::now();
    const std::vector<OverrideReach> reach = check_reproduce_overrides(o.overrides, o.figures, o.studies);
    const model::Case base_case = io::build_case(o.base);
    io::prepare_output_directory(o.out_dir, "--out");
    ReproduceOutcome outcome;

    // Figs. 4-6 and the campaigns beside them: resumable sweeps.
    std::vector<Campaign> campaigns = paper_sweeps(o.base, o.figures);
    for (Campaign& c : study_sweeps(o.base, o.studies)) campaigns.push_back(std::move(c));
    for (const Campaign& c : campaigns) {
        const auto points = campaign_points(c);
        if (o.on_campaign) o.on_campaign(c.title, static_cast<std::int64_t>(points.size()));
        SweepOptions so;
        so.threads = o.threads;
        so.stop = o.stop;
        so.progress = o.progress;
        const SweepOutcome r = run_sweep(points, o.out_dir / c.name, so);
        if (o.on_campaign_done) o.on_campaign_done();
        if (r.interrupted) {
            outcome.interrupted = true;
            return outcome;
        }
        write_campaign_json(c, points, o.out_dir / c.name, {r.wall_seconds, r.computed, r.reused});
    }
    // Figs. 7-8: three runs with density samples and every contact.
    if (has(o.figures, 7) || has(o.figures, 8)) {
        run_named_campaign(o, density_campaign(o.base, o.density_interval_us),
                           density_runs(o.base, o.density_interval_us));
    }
    // The gas study: run directories, for the per-grain files its split needs.
    if (std::find(o.studies.begin(), o.studies.end(), "gas") != o.studies.end())
        run_named_campaign(o, gas_campaign(o.base), gas_runs(o.base));
    outcome.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    write_meta(o, base_case, reach, outcome.wall_seconds);
    return outcome;
}

}  // namespace dedstream::sweep
