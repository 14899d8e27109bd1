#pragma once
// A run directory: case.toml, the files of the run's outputs, and
// summary.json, written last, so that a directory with a summary.json is
// complete and all of one run. The one route from a run to its files, for
// `run --out`, sweeps and `reproduce` alike.
#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dedstream/inflow/inflow_source.hpp"
#include "dedstream/io/outputs.hpp"
#include "dedstream/simulation.hpp"

namespace dedstream::io {

// The run writing a directory holds DIR/.dedstream-run.lock (created
// atomically, as sweeps claim points: pid, host, boot id and start time), from
// before its work until its files are written; a second run into the same
// directory meanwhile is refused (CaseError naming the holder) instead of
// mixing its files with the first's. A lock whose process is gone (killed,
// crashed, before a reboot) is taken over; one of another host is held until
// removed (its processes cannot be asked).
class RunDirectoryLock {
public:
    static constexpr const char* lock_name = ".dedstream-run.lock";
    explicit RunDirectoryLock(const std::filesystem::path& dir);  // dir must exist
    ~RunDirectoryLock();
    RunDirectoryLock(const RunDirectoryLock&) = delete;
    RunDirectoryLock& operator=(const RunDirectoryLock&) = delete;

private:
    std::optional<std::string> live_holder(const std::string& seen) const;
    std::filesystem::path path_;
    std::string text_;
};

// Runs the case with its outputs (observe.outputs) attached and writes the
// directory, holding its lock. `options` may add observers, a supply and a progress sink; the
// contact log is kept exactly when an output writes it. `replayed_inflow`:
// the grains of options.supply, when it replays a recorded inflow.
RunResult run_to_directory(const model::Case& c, const std::filesystem::path& dir, RunOptions options = {},
                           const std::vector<inflow::InflowGrain>* replayed_inflow = nullptr);

// Writes the directory of a finished run: case.toml, each output's files, and
// summary.json last; removes files of outputs this run does not have (an
// older run's file would not be this run's). Every file goes through a
// temporary name. Before each file it reports progress (1.0) to `stop`, if
// given: a sink that throws there (a Ctrl-C, checked as during the run) ends
// the writing, and the files this call wrote are removed before the exception
// leaves. run_to_directory passes its options' progress sink.
void write_run_directory(const std::filesystem::path& dir, const FinishedRun& run,
                         const std::vector<std::unique_ptr<Output>>& outputs, engines::ProgressSink* stop = nullptr);

// Removes the temporary files (NAME.partial.PID.N, write_file_atomically's)
// of a run directory's files, and of vtk/'s, that a killed writer left: those
// whose process is gone, or a minute old. Returns how many. write_run_directory
// calls it first.
std::size_t remove_abandoned_partials(const std::filesystem::path& dir);

// What a run's finished slabs (run.slab_grains, DIR/slabs) belong to: the
// case's text and the results revision.
std::string slab_store_key(const model::Case& c);

// True when `dir` holds a complete run of exactly this case, computed by the
// current results revision (so that an interrupted campaign can resume).
bool run_directory_complete(const std::filesystem::path& dir, const model::Case& c);

}  // namespace dedstream::io
