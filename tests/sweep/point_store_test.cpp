#include "dedstream/sweep/point_store.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "dedstream/simulation.hpp"
#include "dedstream/sweep/sweep_runner.hpp"

using namespace dedstream;
using namespace dedstream::sweep;

namespace {
const char* spec_text = R"(
[grid]
"powder.radius_um" = [15, 45]
[set]
"powder.grains" = 20
)";

std::filesystem::path fresh_dir(const std::string& name) {
    const auto d = std::filesystem::temp_directory_path() / ("dedstream_store_" + name + std::to_string(getpid()));
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d / "points");
    return d;
}

nlohmann::json record_of(const SweepPoint& p) {
    return {{"case_toml", p.case_toml},
            {"results_revision", results_revision},
            {"summary", {{"collided_fraction", {}}}}};
}

// The pid of a process that has just ended.
std::int64_t dead_pid() {
    const pid_t child = fork();
    if (child == 0) _exit(0);
    int status = 0;
    waitpid(child, &status, 0);
    return child;
}

void write_claim(const std::filesystem::path& path, const ClaimOwner& owner) {
    std::ofstream(path) << owner.to_json().dump() << "\n";
}
}  // namespace

TEST(PointStore, AClaimIsExclusiveUntilReleasedOrStored) {
    const auto dir = fresh_dir("exclusive");
    const auto points = expand(parse_sweep_text(spec_text, "s.toml", ".", {}));
    PointStore a(dir), b(dir);
    EXPECT_EQ(a.claim(points[0]), PointStore::Claim::ours);
    EXPECT_EQ(b.claim(points[0]), PointStore::Claim::busy);  // a live holder: this very process
    a.release(points[0]);
    EXPECT_EQ(b.claim(points[0]), PointStore::Claim::ours);
    b.store(points[0], record_of(points[0]));
    EXPECT_FALSE(std::filesystem::exists(b.claim_path(points[0])));
    EXPECT_EQ(a.claim(points[0]), PointStore::Claim::done);
    ASSERT_TRUE(a.load(points[0]));
    std::filesystem::remove_all(dir);
}

// A sweep killed with SIGKILL leaves its claims: they must not block the point for ever.
TEST(PointStore, ClaimsOfDeadProcessesAreTakenOver) {
    const auto dir = fresh_dir("stale");
    const auto points = expand(parse_sweep_text(spec_text, "s.toml", ".", {}));
    PointStore store(dir);
    ClaimOwner ghost = ClaimOwner::of_this_process();
    ghost.pid = dead_pid();
    write_claim(store.claim_path(points[0]), ghost);
    EXPECT_TRUE(store.is_stale(ghost));
    EXPECT_EQ(store.claim(points[0]), PointStore::Claim::ours);
    const auto now = ClaimOwner::from_json([&] {
        std::ifstream f(store.claim_path(points[0]));
        return std::string(std::istreambuf_iterator<char>(f), {});
    }());
    ASSERT_TRUE(now);
    EXPECT_EQ(now->pid, getpid());
    // A claim from before this host's last reboot, and one whose pid now belongs to a younger process.
    ClaimOwner rebooted = ClaimOwner::of_this_process();
    rebooted.boot_id = "another-boot";
    EXPECT_TRUE(store.is_stale(rebooted));
    ClaimOwner reused = ClaimOwner::of_this_process();
    reused.start_ticks -= 1;
    EXPECT_TRUE(store.is_stale(reused));
    EXPECT_FALSE(store.is_stale(ClaimOwner::of_this_process()));
    std::filesystem::remove_all(dir);
}

// Another machine's process cannot be probed: its claim holds until it is older than the timeout.
TEST(PointStore, ForeignClaimsExpireAfterTheTimeout) {
    const auto dir = fresh_dir("foreign");
    const auto points = expand(parse_sweep_text(spec_text, "s.toml", ".", {}));
    PointStore store(dir, std::chrono::seconds(3600));
    ClaimOwner remote = ClaimOwner::of_this_process();
    remote.host = "another-host";
    write_claim(store.claim_path(points[1]), remote);
    EXPECT_EQ(store.claim(points[1]), PointStore::Claim::busy);
    remote.claimed_unix_s -= 7200;
    write_claim(store.claim_path(points[1]), remote);
    EXPECT_EQ(store.claim(points[1]), PointStore::Claim::ours);
    std::filesystem::remove_all(dir);
}

// A worker killed while writing leaves files under temporary names; the next
// sweep removes them once they are older than a live writer could be
// writing them, and never a record, a claim or a fresh temporary file.
TEST(PointStore, AbandonedTemporaryFilesAreRemovedOnceAMinuteOld) {
    const auto dir = fresh_dir("abandoned");
    const auto touch = [&](const std::filesystem::path& name, std::chrono::seconds age) {
        std::ofstream(dir / name) << "x";
        std::filesystem::last_write_time(dir / name, std::filesystem::file_time_type::clock::now() - age);
    };
    const std::chrono::seconds old(120), fresh(5);
    const std::vector<std::filesystem::path> abandoned = {"points/1a2b.json.partial.4242.0",
                                                          "points/1a2b.claim.new.4242.1",
                                                          "points/3c4d.claim.stale.4242.2",
                                                          "results.csv.partial.4242.3",
                                                          "results.manifest.partial.4242.4"};
    const std::vector<std::filesystem::path> kept = {
        "points/1a2b.json", "points/3c4d.claim", "points/5e6f.json.partial.77.0", "points/5e6f.claim.new.77.1",
        "results.csv",      "notes.partial.1.2", "points/x.partial.txt",          "points/1a2b.json.partial.12"};
    for (const auto& f : abandoned) touch(f, old);
    for (const auto& f : kept) touch(f, f.string().find("77") != std::string::npos ? fresh : old);
    std::filesystem::create_directories(dir / "points" / "sub.partial.1.2");  // not a file: left

    EXPECT_EQ(PointStore(dir).remove_abandoned_temporaries(), abandoned.size());
    for (const auto& f : abandoned) EXPECT_FALSE(std::filesystem::exists(dir / f)) << f;
    for (const auto& f : kept) EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
    EXPECT_TRUE(std::filesystem::exists(dir / "points" / "sub.partial.1.2"));
    EXPECT_EQ(PointStore(dir).remove_abandoned_temporaries(), 0u);  // nothing left to remove

    // A sweep starting in the directory does it.
    touch("points/1a2b.json.partial.4242.9", old);
    const auto points = expand(parse_sweep_text(spec_text, "s.toml", ".", {}));
    prepare_sweep_directory(points, dir);
    EXPECT_FALSE(std::filesystem::exists(dir / "points/1a2b.json.partial.4242.9"));
    std::filesystem::remove_all(dir);
}

// Live processes racing for every point: each point is claimed by exactly one.
// (They stay alive until all have tried: a claim of an ended process is stale
// and rightly taken over.)
TEST(PointStore, ConcurrentProcessesClaimEachPointOnce) {
    const auto dir = fresh_dir("race");
    const auto points = expand(parse_sweep_text(R"(
[grid]
"powder.radius_um" = [15, 20, 25, 30, 35, 40, 45, 50]
"run.seed" = [1, 2, 3, 4]
[set]
"powder.grains" = 20
)",
                                                "s.toml", ".", {}));
    int gate[2];
    ASSERT_EQ(pipe(gate), 0);
    std::vector<pid_t> children;
    for (int c = 0; c < 3; ++c) {
        const pid_t pid = fork();
        if (pid == 0) {
            close(gate[1]);
            PointStore store(dir);
            int mine = 0;
            for (const auto& p : points)
                if (store.claim(p) == PointStore::Claim::ours) {
                    std::ofstream(dir / (p.id + ".owner." + std::to_string(getpid()))) << "x";
                    ++mine;
                }
            std::ofstream(dir / ("tried." + std::to_string(getpid()))) << "x";
            char c = 0;
            [[maybe_unused]] const auto n = read(gate[0], &c, 1);  // returns when the parent closes the gate
            _exit(mine > 255 ? 255 : mine);
        }
        children.push_back(pid);
    }
    close(gate[0]);
    auto tried = [&] {
        int n = 0;
        for (const auto& e : std::filesystem::directory_iterator(dir))
            n += e.path().filename().string().rfind("tried.", 0) == 0;
        return n;
    };
    for (int wait = 0; wait < 6000 && tried() < 3; ++wait) usleep(10000);
    close(gate[1]);
    int claimed = 0;
    for (pid_t c : children) {
        int status = 0;
        waitpid(c, &status, 0);
        ASSERT_TRUE(WIFEXITED(status));
        claimed += WEXITSTATUS(status);
    }
    EXPECT_EQ(claimed, static_cast<int>(points.size()));
    for (const auto& p : points) {
        int owners = 0;
        for (const auto& e : std::filesystem::directory_iterator(dir))
            owners += e.path().filename().string().rfind(p.id + ".owner.", 0) == 0;
        EXPECT_EQ(owners, 1) << p.id;
    }
    std::filesystem::remove_all(dir);
}
