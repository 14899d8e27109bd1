#include "dedstream/io/holder_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

namespace dedstream::io {

namespace {

std::string this_host() {
    char name[256] = {};
    return gethostname(name, sizeof name - 1) == 0 ? std::string(name) : std::string("unknown");
}

std::string this_boot() {
    std::string id = read_whole_file("/proc/sys/kernel/random/boot_id");
    while (!id.empty() && std::isspace(static_cast<unsigned char>(id.back()))) id.pop_back();
    return id;
}

// The process's start in clock ticks after boot (field 22 of /proc/PID/stat; the command name, field 2, may
// hold spaces and parentheses: counted from the last ')'), or -1.
std::int64_t start_ticks_of(std::int64_t pid) {
    const std::string stat = read_whole_file(fmt::format("/proc/{}/stat", pid));
    const std::size_t close = stat.rfind(')');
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

// Whether a process with this pid (and, when known, this start) runs on this host.
bool process_alive(std::int64_t pid, std::int64_t start_ticks) {
    if (pid <= 0) return false;  // no process of ours (a damaged or foreign file)
    const std::int64_t now = start_ticks_of(pid);
    if (now >= 0) return start_ticks < 0 || now == start_ticks;    // a reused pid started later
    if (std::filesystem::exists("/proc/self/stat")) return false;  // /proc works: no such process
    return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

}  // namespace

ProcessIdentity ProcessIdentity::of_this_process() {
    ProcessIdentity me;
    me.pid = getpid();
    me.host = this_host();
    me.boot_id = this_boot();
    me.start_ticks = start_ticks_of(me.pid);
    return me;
}

std::optional<bool> ProcessIdentity::ended() const {
    if (host != this_host()) return std::nullopt;
    const std::string now_boot = this_boot();
    if (!boot_id.empty() && !now_boot.empty() && boot_id != now_boot) return true;  // started before a reboot
    return !process_alive(pid, start_ticks);
}

std::string read_whole_file(const std::filesystem::path& p) {
    std::ifstream f(p, std::ios::binary);
    if (!f) return {};
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}

bool written_before(const std::filesystem::path& p, std::chrono::seconds age) {
    std::error_code ec;
    const auto written = std::filesystem::last_write_time(p, ec);
    return !ec && std::filesystem::file_time_type::clock::now() - written > age;
}

std::string unique_name_suffix() {
    static std::atomic<std::uint64_t> counter{0};
    return fmt::format("{}.{}", getpid(), counter.fetch_add(1));
}

bool create_file_exclusively(const std::filesystem::path& path, const std::string& text, const char* what) {
    const std::filesystem::path mine = path.string() + ".new." + unique_name_suffix();
    const int fd = ::open(mine.c_str(), O_CREAT | O_EXCL | O_WRONLY | O_CLOEXEC, 0644);
    if (fd < 0)
        throw std::runtime_error(fmt::format("cannot create the {} {}: {}", what, path.string(), std::strerror(errno)));
    const bool written = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
    const int write_errno = errno;
    ::close(fd);
    if (!written) {
        std::filesystem::remove(mine);
        throw std::runtime_error(
            fmt::format("cannot write the {} {}: {}", what, path.string(), std::strerror(write_errno)));
    }
    const bool linked = ::link(mine.c_str(), path.c_str()) == 0;
    const int link_errno = errno;
    std::filesystem::remove(mine);
    if (!linked && link_errno != EEXIST)
        throw std::runtime_error(
            fmt::format("cannot create the {} {}: {}", what, path.string(), std::strerror(link_errno)));
    return linked;
}

bool remove_if_unchanged(const std::filesystem::path& path, const std::string& seen) {
    const std::filesystem::path aside = path.string() + ".stale." + unique_name_suffix();
    if (std::rename(path.c_str(), aside.c_str()) != 0) return errno == ENOENT;  // someone else took it
    const bool unchanged = read_whole_file(aside) == seen;
    // A fresh file slipped in: put it back (should yet another have been created meanwhile, the link fails and
    // two writers believe they hold it: the rare race both users accept, see their headers).
    if (!unchanged) [[maybe_unused]]
        const int ignored = ::link(aside.c_str(), path.c_str());
    std::error_code ignored;
    std::filesystem::remove(aside, ignored);
    return unchanged;
}

}  // namespace dedstream::io
