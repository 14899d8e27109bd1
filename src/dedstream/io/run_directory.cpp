#include "dedstream/io/run_directory.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <ctime>
#include <fstream>
#include <functional>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "dedstream/io/case_error.hpp"
#include "dedstream/io/case_file.hpp"
#include "dedstream/io/holder_file.hpp"
#include "dedstream/io/results.hpp"
#include "dedstream/slabs.hpp"

namespace dedstream::io {

namespace {

// Whether `name` is `stem` + ".partial.<pid>.<count>" (write_file_atomically's temporary names) for a stem
// that passes `ours`; the pid, if so.
std::optional<long> partial_pid(const std::string& name, const std::function<bool(const std::string&)>& ours) {
    const std::size_t at = name.rfind(".partial.");
    if (at == std::string::npos || at == 0 || !ours(name.substr(0, at))) return std::nullopt;
    const std::string rest = name.substr(at + 9);
    const std::size_t dot = rest.find('.');
    const auto digits = [](const std::string& d) {
        return !d.empty() && d.size() < 12 &&
               std::all_of(d.begin(), d.end(), [](char c) { return c >= '0' && c <= '9'; });
    };
    if (dot == std::string::npos || !digits(rest.substr(0, dot)) || !digits(rest.substr(dot + 1))) return std::nullopt;
    return std::stol(rest.substr(0, dot));
}

}  // namespace

RunDirectoryLock::RunDirectoryLock(const std::filesystem::path& dir) : path_(dir / lock_name) {
    const ProcessIdentity self = ProcessIdentity::of_this_process();
    const nlohmann::json me = {{"pid", self.pid},
                               {"host", self.host},
                               {"boot_id", self.boot_id},
                               {"start_ticks", self.start_ticks},
                               {"since_unix_s", std::chrono::duration_cast<std::chrono::seconds>(
                                                    std::chrono::system_clock::now().time_since_epoch())
                                                    .count()}};
    text_ = me.dump() + "\n";
    for (int attempt = 0; attempt < 8; ++attempt) {
        if (create_file_exclusively(path_, text_, "lock")) return;
        const std::string seen = read_whole_file(path_);
        const std::optional<std::string> holder = live_holder(seen);
        if (holder)
            throw CaseError(fmt::format(
                "cannot write the run directory {}: {} is writing into it (allowed: a directory no other run "
                "writes into at the same time; wait for that run, or choose another directory; if it is gone, "
                "remove {})",
                dir.string(), *holder, path_.string()));
        remove_if_unchanged(path_, seen);  // its holder is gone: take it over (or try again)
    }
    throw CaseError(fmt::format("cannot write the run directory {}: its lock {} keeps changing hands", dir.string(),
                                path_.string()));
}

RunDirectoryLock::~RunDirectoryLock() {
    std::error_code ignored;  // taken over meanwhile: the new holder's to remove
    if (read_whole_file(path_) == text_) std::filesystem::remove(path_, ignored);
}

// "run pid 1234 on host h (since 2026-12-24 13:40:01 UTC)" while that run lives, else nothing: a lock of
// this host whose process is gone (a kill, a crash) or that predates the last boot is stale; another host's
// processes cannot be asked, so its locks are held until removed.
std::optional<std::string> RunDirectoryLock::live_holder(const std::string& seen) const {
    if (seen.empty()) return std::nullopt;  // gone meanwhile
    try {
        const nlohmann::json j = nlohmann::json::parse(seen);
        ProcessIdentity holder_process;
        holder_process.pid = j.at("pid").get<std::int64_t>();
        holder_process.start_ticks = j.at("start_ticks").get<std::int64_t>();
        holder_process.host = j.at("host").get<std::string>();
        holder_process.boot_id = j.at("boot_id").get<std::string>();
        const std::time_t since = j.at("since_unix_s").get<std::time_t>();
        char when[32] = "?";
        std::tm utc{};
        if (gmtime_r(&since, &utc)) std::strftime(when, sizeof when, "%Y-%m-%d %H:%M:%S UTC", &utc);
        const std::string holder =
            fmt::format("run pid {} on {} (since {})", holder_process.pid, holder_process.host, when);
        if (holder_process.ended().value_or(false)) return std::nullopt;
        return holder;
    } catch (const std::exception&) {
        // Not a lock of ours (a foreign file, a damaged one): held for a minute, as an unreadable sweep claim.
        if (written_before(path_, unreadable_holder_file_age)) return std::nullopt;
        return fmt::format("an unreadable lock {}", path_.string());
    }
}

std::size_t remove_abandoned_partials(const std::filesystem::path& dir) {
    std::vector<std::string> files = {"case.toml", "summary.json"};
    for (const std::string& name : output_names())
        for (const std::string& file : output_files(name)) files.push_back(file);
    const auto run_file = [&](const std::string& stem) {
        return std::find(files.begin(), files.end(), stem) != files.end();
    };
    const auto vtk_file = [](const std::string& stem) {
        for (const char* ext : {".vtp", ".vti", ".pvd"})
            if (stem.size() > 4 && stem.compare(stem.size() - 4, 4, ext) == 0) return true;
        return false;
    };
    std::size_t removed = 0;
    for (const bool vtk : {false, true}) {
        std::error_code ec;
        for (auto it = std::filesystem::directory_iterator(vtk ? dir / "vtk" : dir, ec);
             !ec && it != std::filesystem::directory_iterator(); it.increment(ec)) {
            const std::filesystem::path& f = it->path();
            const std::optional<long> pid =
                partial_pid(f.filename().string(), vtk ? std::function(vtk_file) : std::function(run_file));
            std::error_code ignored;  // gone meanwhile, or not ours to remove: left
            if (!pid || !it->is_regular_file(ignored)) continue;
            // Its writer is gone (a killed run), or a minute has passed (as sweeps clean theirs; a writer on
            // another host of a shared directory cannot be asked).
            const bool writer_gone =
                *pid != static_cast<long>(getpid()) && ::kill(static_cast<pid_t>(*pid), 0) != 0 && errno == ESRCH;
            if ((writer_gone || written_before(f, unreadable_holder_file_age)) && std::filesystem::remove(f, ignored))
                ++removed;
        }
    }
    return removed;
}

RunResult run_to_directory(const model::Case& c, const std::filesystem::path& dir, RunOptions options,
                           const std::vector<inflow::InflowGrain>* replayed_inflow) {
    // A run in time slabs writes summary.json and case.toml alone (its grains are never in one run).
    const std::vector<std::unique_ptr<Output>> outputs =
        c.run.slab_grains > 0 ? std::vector<std::unique_ptr<Output>>{} : make_outputs(c);
    options.keep_contacts =
        std::any_of(outputs.begin(), outputs.end(), [](const auto& o) { return o->needs_contact_log(); });
    options.keep_crossings =
        options.keep_crossings ||  // a front end may want them without crossings.csv
        std::any_of(outputs.begin(), outputs.end(), [](const auto& o) { return o->needs_crossings(); });
    for (const auto& o : outputs)
        if (observe::Observer* observer = o->observer()) options.observers.push_back(observer);
    std::filesystem::create_directories(dir);
    const RunDirectoryLock lock(dir);  // before the work: a second run into dir is refused now, not after it
    // Time slabs keep each finished slab in DIR/slabs until the summary is written: a killed run continues.
    std::optional<SlabStore> slabs;
    if (c.run.slab_grains > 0) {
        slabs.emplace(dir / "slabs", slab_store_key(c));
        options.slab_store = &*slabs;
    }
    const RunResult r = run_case(c, options);
    write_run_directory(dir, FinishedRun{r, replayed_inflow}, outputs, options.progress);
    if (slabs) slabs->remove();
    return r;
}

std::string slab_store_key(const model::Case& c) {
    return fmt::format("results_revision = {}\n{}", results_revision, case_to_toml(c));
}

void write_run_directory(const std::filesystem::path& dir, const FinishedRun& run,
                         const std::vector<std::unique_ptr<Output>>& outputs, engines::ProgressSink* stop) {
    std::filesystem::create_directories(dir);
    remove_abandoned_partials(dir);
    std::vector<std::filesystem::path> written;
    // A stop request between two files (the sink throws from update(), as Ctrl-C does) ends the writing and
    // takes back what this call wrote, so that nothing of the run is left, let alone a complete directory.
    const auto checkpoint = [&] {
        if (!stop) return;
        try {
            stop->update(1.0, run.result.stats.simulated_s);
        } catch (...) {
            for (const std::filesystem::path& p : written) {
                std::error_code ignored;
                std::filesystem::remove_all(p, ignored);
            }
            throw;
        }
    };
    checkpoint();
    std::filesystem::remove(dir / "summary.json");  // the marker of a complete directory goes last
    write_file_atomically(dir / "case.toml", case_to_toml(run.result.case_));
    written.push_back(dir / "case.toml");
    for (const auto& o : outputs) {
        checkpoint();
        for (const std::string& file : output_files(o->name())) written.push_back(dir / file);
        o->write(dir, run);
    }
    for (const std::string& name : output_names()) {
        const bool chosen =
            std::any_of(outputs.begin(), outputs.end(), [&](const auto& o) { return o->name() == name; });
        if (!chosen)
            for (const std::string& file : output_files(name))
                std::filesystem::remove_all(dir / file);  // vtk/ is a directory
    }
    // The laser's maps are named by the stand-offs: an earlier run's go unless this run wrote them.
    const bool laser_chosen =
        std::any_of(outputs.begin(), outputs.end(), [](const auto& o) { return o->name() == "laser"; });
    std::vector<std::filesystem::path> stale;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
        const std::string file = entry.path().filename().string();
        if (file.rfind("laser_plane_", 0) != 0) continue;
        const bool current = laser_chosen && run.result.laser &&
                             std::any_of(run.result.laser->planes.begin(), run.result.laser->planes.end(),
                                         [&](const auto& p) { return laser_plane_file(p.z_m) == file; });
        if (!current) stale.push_back(entry.path());
    }
    for (const auto& path : stale) std::filesystem::remove(path);
    checkpoint();
    write_file_atomically(dir / "summary.json", summary_json(run.result).dump(2) + "\n");
}

bool run_directory_complete(const std::filesystem::path& dir, const model::Case& c) {
    std::ifstream toml_file(dir / "case.toml");
    if (!toml_file || !std::filesystem::exists(dir / "summary.json")) return false;
    for (const std::string& name : c.observe.outputs)
        for (const std::string& file : output_files(name))
            if (!std::filesystem::exists(dir / file)) return false;
    std::stringstream text;
    text << toml_file.rdbuf();
    if (text.str() != case_to_toml(c)) return false;
    std::ifstream summary(dir / "summary.json");
    try {
        return nlohmann::json::parse(summary).value("results_revision", 0) == results_revision;
    } catch (const std::exception&) {
        return false;
    }
}

}  // namespace dedstream::io
