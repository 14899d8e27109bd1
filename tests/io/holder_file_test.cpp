// The files that name their holder (a run directory's lock, a sweep point's claim): created whole and once, taken
// over only from a holder that is gone, and never from under a fresh holder.
#include "dedstream/io/holder_file.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace fs = std::filesystem;
using namespace dedstream::io;

namespace {

fs::path fresh_dir(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / ("dedstream_holder_" + name + "_" + std::to_string(getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

// The pid of a process that has ended (a child, reaped).
pid_t ended_pid() {
    const pid_t child = fork();
    if (child == 0) _exit(0);
    int status = 0;
    waitpid(child, &status, 0);
    return child;
}

}  // namespace

TEST(HolderFile, IsCreatedWholeOnceAndNotOverwritten) {
    const fs::path dir = fresh_dir("create");
    const fs::path file = dir / "x.claim";
    EXPECT_TRUE(create_file_exclusively(file, "first\n", "claim"));
    EXPECT_FALSE(create_file_exclusively(file, "second\n", "claim"));
    EXPECT_EQ(read_whole_file(file), "first\n");
    // No temporary file is left beside it.
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
    fs::remove_all(dir);
}

TEST(HolderFile, AFailedCreateSaysWhatAndWhy) {
    try {
        create_file_exclusively("/nonexistent-dir-of-dedstream/x.lock", "text", "lock");
        FAIL() << "no error";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("cannot create the lock /nonexistent-dir-of-dedstream/x.lock"),
                  std::string::npos)
            << e.what();
    }
}

TEST(HolderFile, IsRemovedOnlyWhileItHoldsWhatWasSeen) {
    const fs::path dir = fresh_dir("remove");
    const fs::path file = dir / "x.lock";
    ASSERT_TRUE(create_file_exclusively(file, "stale\n", "lock"));
    // A fresh holder replaced what we saw: it is put back, untouched.
    EXPECT_FALSE(remove_if_unchanged(file, "something else\n"));
    EXPECT_EQ(read_whole_file(file), "stale\n");
    // What we saw is still there: removed.
    EXPECT_TRUE(remove_if_unchanged(file, "stale\n"));
    EXPECT_FALSE(fs::exists(file));
    // Gone already (someone else took it over): the caller may try again.
    EXPECT_TRUE(remove_if_unchanged(file, "stale\n"));
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 0);
    fs::remove_all(dir);
}

TEST(HolderFile, AProcessHasEndedOnlyWhenItsHostKnowsSo) {
    const ProcessIdentity me = ProcessIdentity::of_this_process();
    EXPECT_EQ(me.pid, getpid());
    ASSERT_TRUE(me.ended().has_value());
    EXPECT_FALSE(*me.ended());

    ProcessIdentity gone = me;
    gone.pid = ended_pid();
    gone.start_ticks = -1;
    EXPECT_EQ(gone.ended(), std::optional<bool>(true));

    ProcessIdentity reused = me;  // our pid, but a process that started earlier
    reused.start_ticks = me.start_ticks - 1;
    EXPECT_EQ(reused.ended(), std::optional<bool>(true));

    ProcessIdentity before_reboot = me;
    before_reboot.boot_id = "not-this-boot";
    EXPECT_EQ(before_reboot.ended(), std::optional<bool>(true));

    ProcessIdentity damaged = me;
    damaged.pid = 0;
    EXPECT_EQ(damaged.ended(), std::optional<bool>(true));

    ProcessIdentity elsewhere = me;
    elsewhere.host = me.host + "-another-host";
    EXPECT_EQ(elsewhere.ended(), std::nullopt);
}

TEST(HolderFile, TheAgeOfAnUnreadableFileIsItsLastWrite) {
    const fs::path dir = fresh_dir("age");
    const fs::path file = dir / "x.claim";
    std::ofstream(file) << "";
    EXPECT_FALSE(written_before(file, unreadable_holder_file_age));
    fs::last_write_time(file, fs::file_time_type::clock::now() - unreadable_holder_file_age - std::chrono::seconds(5));
    EXPECT_TRUE(written_before(file, unreadable_holder_file_age));
    EXPECT_FALSE(written_before(dir / "missing", unreadable_holder_file_age));
    fs::remove_all(dir);
}
