#include "dedstream/sweep/point_store.hpp"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <initializer_list>
#include <string_view>
#include <vector>

#include "dedstream/io/holder_file.hpp"
#include "dedstream/io/results.hpp"
#include "dedstream/simulation.hpp"

namespace dedstream::sweep {

ClaimOwner ClaimOwner::of_this_process() {
    ClaimOwner o;
    static_cast<io::ProcessIdentity&>(o) = io::ProcessIdentity::of_this_process();
    o.claimed_unix_s =
        std::chrono::duration_cast<std::chrono::seconds>(std::chrono::system_clock::now().time_since_epoch()).count();
    return o;
}

nlohmann::json ClaimOwner::to_json() const {
    return {{"pid", pid},
            {"host", host},
            {"boot_id", boot_id},
            {"start_ticks", start_ticks},
            {"claimed_unix_s", claimed_unix_s}};
}

std::optional<ClaimOwner> ClaimOwner::from_json(const std::string& text) {
    try {
        const nlohmann::json j = nlohmann::json::parse(text);
        ClaimOwner o;
        o.pid = j.at("pid").get<std::int64_t>();
        o.host = j.at("host").get<std::string>();
        o.boot_id = j.at("boot_id").get<std::string>();
        o.start_ticks = j.at("start_ticks").get<std::int64_t>();
        o.claimed_unix_s = j.at("claimed_unix_s").get<std::int64_t>();
        return o;
    } catch (const std::exception&) {
        return std::nullopt;  // empty (being written) or foreign
    }
}

PointStore::PointStore(std::filesystem::path dir, std::chrono::seconds foreign_claim_timeout)
    : dir_(std::move(dir)), foreign_claim_timeout_(foreign_claim_timeout), me_(ClaimOwner::of_this_process()) {}

std::filesystem::path PointStore::record_path(const SweepPoint& p) const { return dir_ / "points" / (p.id + ".json"); }
std::filesystem::path PointStore::claim_path(const SweepPoint& p) const { return dir_ / "points" / (p.id + ".claim"); }

std::optional<nlohmann::json> PointStore::load(const SweepPoint& point) const {
    std::ifstream f(record_path(point));
    if (!f) return std::nullopt;
    try {
        nlohmann::json j = nlohmann::json::parse(f);
        if (j.at("case_toml").get<std::string>() != point.case_toml) return std::nullopt;
        if (j.value("results_revision", 0) != results_revision) return std::nullopt;  // computed by older code
        j.at("summary").at("collided_fraction");
        return j;
    } catch (const std::exception&) {
        return std::nullopt;  // unreadable or foreign: run the point again
    }
}

bool PointStore::is_stale(const ClaimOwner& owner) const {
    if (const std::optional<bool> ended = owner.ended()) return *ended;
    const std::int64_t now =  // another host's: believed until the timeout
        std::chrono::duration_cast<std::chrono::seconds>(std::chrono::system_clock::now().time_since_epoch()).count();
    return now - owner.claimed_unix_s > foreign_claim_timeout_.count();
}

// A stale claim (or one unreadable for a minute) is removed, unless a fresh one replaced it meanwhile. True if the
// claim is gone: try again.
bool PointStore::take_over_if_stale(const std::filesystem::path& claim) {
    const std::string seen = io::read_whole_file(claim);
    const std::optional<ClaimOwner> owner = ClaimOwner::from_json(seen);
    if (owner ? !is_stale(*owner) : !io::written_before(claim, io::unreadable_holder_file_age)) return false;
    return io::remove_if_unchanged(claim, seen);
}

PointStore::Claim PointStore::claim(const SweepPoint& p) {
    if (load(p)) return Claim::done;
    const std::filesystem::path path = claim_path(p);
    for (int attempt = 0; attempt < 8; ++attempt) {
        if (create_claim(path)) {
            // Stored between our look and our claim (its claim just removed): nothing to do.
            if (load(p)) {
                release(p);
                return Claim::done;
            }
            return Claim::ours;
        }
        if (!take_over_if_stale(path)) return load(p) ? Claim::done : Claim::busy;
    }
    return Claim::busy;
}

// The claim is created whole and exclusively (io/holder_file.hpp), so that it is never seen empty: a worker killed
// between creating a claim and filling it would otherwise leave one that looks busy for a minute.
bool PointStore::create_claim(const std::filesystem::path& path) const {
    ClaimOwner mine = me_;
    mine.claimed_unix_s = ClaimOwner::of_this_process().claimed_unix_s;
    return io::create_file_exclusively(path, mine.to_json().dump() + "\n", "claim");
}

namespace {
// Whether `name` is `stem` + `marker` + "<pid>.<count>" for one of the
// markers (the names write_file_atomically and the claims give their
// temporary files), with `stem` any name when empty.
bool temporary_name(const std::string& name, const std::string& stem, std::initializer_list<std::string_view> markers) {
    for (const std::string_view marker : markers) {
        const std::size_t at = name.find(marker);
        if (at == std::string::npos || at == 0 || (!stem.empty() && name.compare(0, at, stem) != 0)) continue;
        const std::string_view rest = std::string_view(name).substr(at + marker.size());
        const std::size_t dot = rest.find('.');
        auto digits = [](std::string_view d) {
            return !d.empty() && std::all_of(d.begin(), d.end(), [](char c) { return c >= '0' && c <= '9'; });
        };
        if (dot != std::string_view::npos && digits(rest.substr(0, dot)) && digits(rest.substr(dot + 1))) return true;
    }
    return false;
}
}  // namespace

std::size_t PointStore::remove_abandoned_temporaries() const {
    auto abandoned = [](const std::filesystem::path& f, bool in_points) {
        const std::string name = f.filename().string();
        return in_points ? temporary_name(name, "", {".json.partial.", ".claim.new.", ".claim.stale."})
                         : temporary_name(name, "results.csv", {".partial."}) ||
                               temporary_name(name, "results.manifest", {".partial."});
    };
    std::size_t removed = 0;
    for (const bool in_points : {true, false}) {
        std::error_code ec;
        for (auto it = std::filesystem::directory_iterator(in_points ? dir_ / "points" : dir_, ec);
             !ec && it != std::filesystem::directory_iterator(); it.increment(ec)) {
            const std::filesystem::path& f = it->path();
            std::error_code ignored;  // gone meanwhile, or not ours to remove: left
            if (abandoned(f, in_points) && it->is_regular_file(ignored) &&
                io::written_before(f, io::unreadable_holder_file_age) && std::filesystem::remove(f, ignored))
                ++removed;
        }
    }
    return removed;
}

void PointStore::store(const SweepPoint& p, const nlohmann::json& record) {
    io::write_file_atomically(record_path(p), record.dump(1) + "\n");
    release(p);
}

void PointStore::release(const SweepPoint& p) {
    std::error_code ignored;  // a claim taken over meanwhile is someone else's to remove
    const std::filesystem::path path = claim_path(p);
    const std::optional<ClaimOwner> owner = ClaimOwner::from_json(io::read_whole_file(path));
    if (owner && owner->pid == me_.pid && owner->host == me_.host) std::filesystem::remove(path, ignored);
}

}  // namespace dedstream::sweep
