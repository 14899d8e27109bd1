#pragma once
// Files that say "this process holds it": a run directory's lock (io/run_directory.hpp) and a sweep point's
// claim (sweep/point_store.hpp). Both are created whole and exclusively (written under a name only the writer
// uses and linked into place: link fails if the name exists, atomically on NFS too, and the file is never seen
// empty), name their holder (pid, host, boot id, the process's start time), and are taken over when that holder
// is gone. What each file holds besides, and how long another host's holder is believed, is each user's own.
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace dedstream::io {

// A process, as a file names it for others to check.
struct ProcessIdentity {
    std::int64_t pid = 0;
    std::string host;
    std::string boot_id;            // /proc/sys/kernel/random/boot_id: pids restart at a reboot
    std::int64_t start_ticks = -1;  // the process's start (/proc/PID/stat): pids are reused; -1 unknown

    static ProcessIdentity of_this_process();
    // Whether the process has ended, known on its own host only (nullopt on another host, whose processes cannot
    // be asked): this host rebooted since, or no process with that pid and start time runs.
    std::optional<bool> ended() const;
};

// The whole file; empty when it cannot be read.
std::string read_whole_file(const std::filesystem::path& p);

// How long a file that cannot be read as a holder's (its writer died between creating and filling it, or it is
// foreign) counts as held; also how long a killed writer's temporary files are left.
inline constexpr std::chrono::seconds unreadable_holder_file_age{60};

// Whether the file was last written more than `age` ago (false when it cannot be read).
bool written_before(const std::filesystem::path& p, std::chrono::seconds age);

// "<pid>.<count>": a name part no other writer (process or thread) uses.
std::string unique_name_suffix();

// Creates `path` holding `text` if no file has that name; false if one has. `what` names the file in errors
// ("lock", "claim"); any other failure throws std::runtime_error saying why.
bool create_file_exclusively(const std::filesystem::path& path, const std::string& text, const char* what);

// Removes the file at `path` if it still holds `seen` (a holder found gone): moved aside under a name only we
// use, compared, and put back if a fresh file had replaced it in between. True if it is gone (removed now, or
// by someone else meanwhile): the caller may try to create it again.
bool remove_if_unchanged(const std::filesystem::path& path, const std::string& seen);

}  // namespace dedstream::io
