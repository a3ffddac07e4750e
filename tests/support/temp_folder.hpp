// A folder of the current test's own under the system's temporary folder,
// named after the test and the process, removed when the test ends.
//
//   testing_support::TempFolder dir_{"spmhd_io"};          // created empty
//   std::string f = dir_.file("snap.hdf5");
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace testing_support {

class TempFolder {
public:
    // `create`: false leaves the folder to be made by the code under test.
    explicit TempFolder(const std::string& prefix, bool create = true) {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        path_ = std::filesystem::temp_directory_path() /
                (prefix + "_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
        std::filesystem::remove_all(path_);
        if (create) std::filesystem::create_directories(path_);
    }
    ~TempFolder() {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }
    TempFolder(const TempFolder&) = delete;
    TempFolder& operator=(const TempFolder&) = delete;

    const std::filesystem::path& path() const { return path_; }
    std::string file(const std::string& name) const { return (path_ / name).string(); }

private:
    std::filesystem::path path_;
};

} // namespace testing_support
