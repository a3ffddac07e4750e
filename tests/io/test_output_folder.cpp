// io::OutputFolder: the folder lock seen from another process, the manifest
// that lists exactly the files a run wrote, and the inputs it never touches.
#include "io/atomic_file.hpp"
#include "io/output_folder.hpp"
#include "support/temp_folder.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

class OutputFolderTest : public ::testing::Test {
protected:
    void TearDown() override { io::release_current(); }
    std::string path(const std::string& name) const { return folder_.file(name); }
    bool listed(const std::string& name) const {
        const auto names = io::read_manifest(dir_.string()).value_or(std::vector<std::string>{});
        return std::find(names.begin(), names.end(), name) != names.end();
    }

    testing_support::TempFolder folder_{"spmhd_folder", false}; // OutputFolder::open creates it
    const fs::path& dir_ = folder_.path();
};

// Runs `child` in a forked process; its return value is the exit status.
template <class Fn>
int in_child(Fn child) {
    const pid_t pid = ::fork();
    if (pid == 0) ::_exit(child());
    int status = 0;
    ::waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 100;
}

// A pid no process has: a child's, after it has exited and been reaped.
long dead_pid() {
    const pid_t pid = ::fork();
    if (pid == 0) ::_exit(0);
    ::waitpid(pid, nullptr, 0);
    return static_cast<long>(pid);
}

} // namespace

TEST_F(OutputFolderTest, AnotherProcessIsRefusedAndToldWhoHoldsTheFolder) {
    auto folder = io::OutputFolder::open(dir_.string(), "sph-test");
    const long parent = static_cast<long>(::getpid());
    EXPECT_FALSE(io::lock_holder(dir_.string())) << "a process is not refused by its own lock";
    const int status = in_child([&] {
        const auto holder = io::lock_holder(dir_.string());
        if (!holder || holder->pid != parent) return 1;
        if (holder->description != "sph-test, pid " + std::to_string(parent)) return 2;
        try {
            io::OutputFolder::open(dir_.string(), "intruder");
        } catch (const io::FolderLocked& e) {
            return e.holder.pid == parent ? 0 : 3;
        }
        return 4;
    });
    EXPECT_EQ(status, 0);
}

TEST_F(OutputFolderTest, TheLockDiesWithItsProcess) {
    const int status = in_child([&] {
        auto folder = io::OutputFolder::open(dir_.string(), "killed");
        ::_exit(0); // no destructor runs: only the system can drop the lock
        return 1;
    });
    ASSERT_EQ(status, 0);
    EXPECT_FALSE(io::lock_holder(dir_.string()));
    EXPECT_NO_THROW(io::OutputFolder::open(dir_.string(), "next"));
}

TEST_F(OutputFolderTest, WritesAreListedAndOverwriteRemovesOnlyThem) {
    io::make_current(io::OutputFolder::open(dir_.string(), "sph-test"));
    io::write_text_atomic(path("summary.json"), "{}");
    std::ofstream(path("mine.csv")) << "the user's own\n"; // not through io: not the run's
    fs::create_directories(dir_ / "sub");
    io::write_text_atomic(path("sub/deeper.txt"), "x"); // not directly in the folder
    EXPECT_TRUE(listed("summary.json"));
    EXPECT_FALSE(listed("mine.csv"));
    EXPECT_FALSE(listed("deeper.txt"));
    EXPECT_FALSE(listed("spmhd-manifest.txt"));
    const auto removed = io::current_folder()->remove_listed();
    EXPECT_EQ(removed, (std::vector<std::string>{"summary.json"}));
    EXPECT_FALSE(fs::exists(path("summary.json")));
    EXPECT_TRUE(fs::exists(path("mine.csv")));
    EXPECT_FALSE(listed("summary.json"));
}

TEST_F(OutputFolderTest, AProtectedInputIsNeitherRemovedNorReplaced) {
    io::make_current(io::OutputFolder::open(dir_.string(), "sph-test"));
    io::write_text_atomic(path("snapshot_0003.hdf5"), "an earlier run's snapshot");
    io::current_folder()->protect({path("snapshot_0003.hdf5")});
    io::current_folder()->remove_listed();
    EXPECT_TRUE(fs::exists(path("snapshot_0003.hdf5")));
    EXPECT_THROW(io::write_text_atomic(path("snapshot_0003.hdf5"), "a new run"), io::WriteError);
    std::ifstream in(path("snapshot_0003.hdf5"));
    std::string text;
    std::getline(in, text);
    EXPECT_EQ(text, "an earlier run's snapshot");
}

TEST_F(OutputFolderTest, StaleTemporariesOfTheRunsFilesGoAndNoOthers) {
    {
        io::make_current(io::OutputFolder::open(dir_.string(), "sph-test"));
        io::write_text_atomic(path("energy.csv"), "time\n");
        io::release_current();
    }
    const std::string dead = std::to_string(dead_pid());
    std::ofstream(path("energy.csv.tmp." + dead)) << "half";
    std::ofstream(path("notes.txt.tmp." + dead)) << "the user's";
    std::ofstream(path("energy.csv.tmp." + std::to_string(::getpid()))) << "a live writer's";
    auto folder = io::OutputFolder::open(dir_.string(), "sph-test");
    folder->remove_stale_temporaries();
    EXPECT_FALSE(fs::exists(path("energy.csv.tmp." + dead)));
    EXPECT_TRUE(fs::exists(path("notes.txt.tmp." + dead)));
    EXPECT_TRUE(fs::exists(path("energy.csv.tmp." + std::to_string(::getpid()))));
}

TEST_F(OutputFolderTest, AUsersFileWithAnOutputsNameIsNotReplaced) {
    fs::create_directories(dir_);
    std::ofstream(path("profiles.csv")) << "the user's own\n";
    io::make_current(io::OutputFolder::open(dir_.string(), "sph-test"));
    io::current_folder()->refuse_unlisted(true);
    EXPECT_THROW(io::write_text_atomic(path("profiles.csv"), "a run's"), io::WriteError);
    std::ifstream in(path("profiles.csv"));
    std::string text;
    std::getline(in, text);
    EXPECT_EQ(text, "the user's own");
    EXPECT_FALSE(listed("profiles.csv"));
    // A file the run itself has written by other means (a plot) is adopted.
    std::ofstream(path("plot.png")) << "png";
    io::current_folder()->adopt(path("plot.png"));
    EXPECT_TRUE(listed("plot.png"));
    // Once listed, the run may write it again.
    io::write_text_atomic(path("summary.json"), "{}");
    EXPECT_NO_THROW(io::write_text_atomic(path("summary.json"), "{\"again\": 1}"));
}
