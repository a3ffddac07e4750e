#include "io/atomic_file.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <system_error>
#include <unistd.h>

namespace io {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) {
    throw std::runtime_error("io: " + path + ": " + what);
}

void remove_quietly(const std::string& path) {
    std::error_code ignored;
    std::filesystem::remove(path, ignored);
}

// Pushes the data to disk before the rename, so that a crash of the machine
// (not only of the process) cannot leave a renamed but empty file.
void sync_to_disk(const std::string& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) fail(path, std::string("cannot open for fsync: ") + std::strerror(errno));
    const bool synced = ::fsync(fd) == 0 || errno == EINVAL; // EINVAL: fs without fsync
    const int saved = errno;
    ::close(fd);
    if (!synced) fail(path, std::string("fsync failed: ") + std::strerror(saved));
}

} // namespace

std::string temporary_path_for(const std::string& path) {
    return path + ".tmp." + std::to_string(::getpid());
}

void commit_file(const std::string& tmp, const std::string& path) {
    sync_to_disk(tmp);
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) fail(path, "cannot rename " + tmp + " to it: " + ec.message());
}

void write_text_atomic(const std::string& path, const std::string& text) {
    const std::string tmp = temporary_path_for(path);
    try {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out) fail(tmp, "cannot open for writing");
        out.write(text.data(), static_cast<std::streamsize>(text.size()));
        out.flush();
        if (!out) fail(tmp, "write failed");
        out.close();
        if (!out) fail(tmp, "close failed");
        commit_file(tmp, path);
    } catch (...) {
        remove_quietly(tmp);
        throw;
    }
}

} // namespace io
