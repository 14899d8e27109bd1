#include "dedstream/sweep/point_store.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "dedstream/io/results.hpp"
#include "dedstream/simulation.hpp"

namespace dedstream::sweep {

namespace {

std::string slurp(const std::filesystem::path& p) {
    std::ifstream f(p, std::ios::binary);
    if (!f) return {};
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}

std::string trimmed(std::string s) {
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
    return s;
}

std::string host_name() {
    char name[256] = {};
    if (gethostname(name, sizeof name - 1) != 0) return "unknown";
    return name;
}

// Field 22 of /proc/PID/stat: the process's start, in clock ticks after boot.
// The command name (field 2) may hold spaces and parentheses: count from the last ')'.
std::int64_t start_ticks_of(std::int64_t pid) {
    const std::string stat = slurp(fmt::format("/proc/{}/stat", pid));
    const auto close = stat.rfind(')');
    if (close == std::string::npos) return -1;
    std::istringstream fields(stat.substr(close + 1));
    std::string field;
    for (int k = 3; k <= 22; ++k)
        if (!(fields >> field)) return -1;
    try {
        return std::stoll(field);
    } catch (const std::exception&) {
        return -1;
    }
}

bool process_alive(std::int64_t pid, std::int64_t start_ticks) {
    if (pid <= 0) return false;
    const std::int64_t now = start_ticks_of(pid);
    if (now >= 0) return start_ticks < 0 || now == start_ticks;    // a reused pid started later
    if (std::filesystem::exists("/proc/self/stat")) return false;  // /proc works: no such process
    return kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

// A name no other writer uses, for moving a stale claim aside.
std::string unique_suffix() {
    static std::atomic<std::uint64_t> counter{0};
    return fmt::format("{}.{}", getpid(), counter.fetch_add(1));
}

// An unreadable claim (its writer died between creating and filling it) is
// stale once it has been empty this long.
constexpr auto unfinished_claim_age = std::chrono::seconds(60);

bool older_than(const std::filesystem::path& p, std::chrono::seconds age) {
    std::error_code ec;
    const auto written = std::filesystem::last_write_time(p, ec);
    if (ec) return false;
    return std::filesystem::file_time_type::clock::now() - written > age;
}

}  // namespace

ClaimOwner ClaimOwner::of_this_process() {
    ClaimOwner o;
    o.pid = getpid();
    o.host = host_name();
    o.boot_id = trimmed(slurp("/proc/sys/kernel/random/boot_id"));
    o.start_ticks = start_ticks_of(o.pid);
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
    const bool same_host = owner.host == me_.host;
    if (same_host && !owner.boot_id.empty() && !me_.boot_id.empty() && owner.boot_id != me_.boot_id)
        return true;  // claimed before this host's last reboot
    if (same_host) return !process_alive(owner.pid, owner.start_ticks);
    const std::int64_t now =
        std::chrono::duration_cast<std::chrono::seconds>(std::chrono::system_clock::now().time_since_epoch()).count();
    return now - owner.claimed_unix_s > foreign_claim_timeout_.count();
}

// Moves a stale claim aside under a name only we use, then checks that what
// we moved is the stale claim we read (and not a fresh one that replaced it
// in between, which is put back). True if the claim is gone: try again.
bool PointStore::take_over_if_stale(const std::filesystem::path& claim) {
    const std::string seen = slurp(claim);
    const std::optional<ClaimOwner> owner = ClaimOwner::from_json(seen);
    if (owner ? !is_stale(*owner) : !older_than(claim, unfinished_claim_age)) return false;
    const std::filesystem::path aside = claim.string() + ".stale." + unique_suffix();
    if (std::rename(claim.c_str(), aside.c_str()) != 0) return errno == ENOENT;  // someone else took it
    const bool was_stale = slurp(aside) == seen;
    // A fresh claim slipped in: put it back (if a third worker claimed meanwhile, two run the point).
    if (!was_stale) [[maybe_unused]]
        const int ignored = link(aside.c_str(), claim.c_str());
    std::filesystem::remove(aside);
    return was_stale;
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

// The claim is written whole under a name only we use and linked into place
// (link fails if the claim exists: the exclusive create, atomic on NFS too),
// so that it is never seen empty: a worker killed between creating a claim
// and filling it would otherwise leave one that looks busy for a minute.
bool PointStore::create_claim(const std::filesystem::path& path) const {
    ClaimOwner mine = me_;
    mine.claimed_unix_s = ClaimOwner::of_this_process().claimed_unix_s;
    const std::string text = mine.to_json().dump() + "\n";
    const std::filesystem::path mine_path = path.string() + ".new." + unique_suffix();
    const int fd = ::open(mine_path.c_str(), O_CREAT | O_EXCL | O_WRONLY | O_CLOEXEC, 0644);
    if (fd < 0)
        throw std::runtime_error(fmt::format("cannot create the claim {}: {}", path.string(), std::strerror(errno)));
    const bool written = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
    const int write_errno = errno;
    ::close(fd);
    if (!written) {
        std::filesystem::remove(mine_path);
        throw std::runtime_error(
            fmt::format("cannot write the claim {}: {}", path.string(), std::strerror(write_errno)));
    }
    const bool linked = ::link(mine_path.c_str(), path.c_str()) == 0;
    const int link_errno = errno;
    std::filesystem::remove(mine_path);
    if (!linked && link_errno != EEXIST)
        throw std::runtime_error(
            fmt::format("cannot create the claim {}: {}", path.string(), std::strerror(link_errno)));
    return linked;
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
            if (abandoned(f, in_points) && it->is_regular_file(ignored) && older_than(f, unfinished_claim_age) &&
                std::filesystem::remove(f, ignored))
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
    const std::optional<ClaimOwner> owner = ClaimOwner::from_json(slurp(path));
    if (owner && owner->pid == me_.pid && owner->host == me_.host) std::filesystem::remove(path, ignored);
}

}  // namespace dedstream::sweep
