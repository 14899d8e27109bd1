#pragma once
// The durable store of a sweep's points, DIR/points/, shared safely by the
// threads of one process, by several processes on one --out, and (through a
// shared file system) by shards or MPI ranks on other machines.
//
// A point is done when DIR/points/<id>.json holds its record: written to a
// temporary name unique to the writer and renamed, so it is complete or
// absent, and two writers of one point never disturb each other.
//
// A point is being computed when DIR/points/<id>.claim exists. A worker
// claims a point by creating that file atomically (O_CREAT | O_EXCL: of all
// who try, exactly one succeeds), holding its pid, host, boot id, process
// start time and the time of the claim; it removes the claim after storing
// the record (or on failure). A claim is stale when its process is gone: on
// this host, no process with that pid and start time since this boot (a
// SIGKILL, a crash); from another host, when it is older than
// `foreign_claim_timeout` (another machine's processes cannot be probed).
// Stale claims are taken over. Results are deterministic, so the rare race
// in which two workers run one point wastes time but never changes a result.
//
// Usage, by a thread pool, a second process or a shard:
//   PointStore store(dir);
//   for (const SweepPoint& p : mine)
//       if (store.claim(p) == PointStore::Claim::ours) { auto r = run(p); store.store(p, record(r)); }
//   // then wait until store.load(p) holds for every point (others finish theirs).
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "dedstream/io/holder_file.hpp"
#include "dedstream/sweep/sweep_spec.hpp"

namespace dedstream::sweep {

// Who holds a claim: the process, and when it claimed the point.
struct ClaimOwner : io::ProcessIdentity {
    std::int64_t claimed_unix_s = 0;

    static ClaimOwner of_this_process();
    nlohmann::json to_json() const;
    static std::optional<ClaimOwner> from_json(const std::string& text);
};

class PointStore {
public:
    explicit PointStore(std::filesystem::path dir, std::chrono::seconds foreign_claim_timeout = std::chrono::hours(24));

    const std::filesystem::path& dir() const { return dir_; }
    std::filesystem::path record_path(const SweepPoint& p) const;
    std::filesystem::path claim_path(const SweepPoint& p) const;

    // The stored record of a point, if complete and for exactly this case
    // (and this results revision).
    std::optional<nlohmann::json> load(const SweepPoint& p) const;

    enum class Claim {
        ours,  // run it, then store() or release()
        done,  // a record is stored
        busy,  // another live worker holds it
    };
    Claim claim(const SweepPoint& p);

    // Writes the record atomically, then removes our claim.
    void store(const SweepPoint& p, const nlohmann::json& record);
    // Removes our claim without a record (the run failed or was stopped).
    void release(const SweepPoint& p);

    // Whether a claim's holder is gone (see above).
    bool is_stale(const ClaimOwner& owner) const;

    // Removes what killed writers left behind under temporary names: a
    // record, claim or table half written (`*.partial.*`, `*.claim.new.*`),
    // a stale claim moved aside (`*.claim.stale.*`). Only once a minute old,
    // as for an unfinished claim: a worker on another host may be writing
    // one now. Records and claims themselves are never touched. Returns how
    // many files it removed.
    std::size_t remove_abandoned_temporaries() const;

private:
    bool create_claim(const std::filesystem::path& path) const;  // false: the claim exists
    bool take_over_if_stale(const std::filesystem::path& claim);

    std::filesystem::path dir_;
    std::chrono::seconds foreign_claim_timeout_;
    ClaimOwner me_;
};

}  // namespace dedstream::sweep
