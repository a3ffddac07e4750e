#include "io/atomic_file.hpp"

#include "io/output_folder.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <system_error>
#include <unistd.h>
#include <utility>

namespace io {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what, int error) {
    throw WriteError(path + ": " + what + ": " + std::strerror(error));
}

void remove_quietly(const std::string& path) {
    std::error_code ignored;
    std::filesystem::remove(path, ignored);
}

// Closes the descriptor once, whatever happens; close() is checked by hand
// where its status matters (NFS reports a full disk there).
class Descriptor {
public:
    explicit Descriptor(int fd) : fd_(fd) {}
    ~Descriptor() {
        if (fd_ >= 0) ::close(fd_);
    }
    Descriptor(const Descriptor&) = delete;
    Descriptor& operator=(const Descriptor&) = delete;
    int get() const { return fd_; }
    int release() { return std::exchange(fd_, -1); }

private:
    int fd_;
};

// Pushes the data to disk before the rename, so that a crash of the machine
// (not only of the process) cannot leave a renamed but empty file.
void sync_fd(int fd, const std::string& path, const std::string& tmp) {
    if (::fsync(fd) != 0 && errno != EINVAL) // EINVAL: a file system without fsync
        fail(path, "cannot fsync " + tmp, errno);
}

void write_all(int fd, const char* bytes, std::size_t size, const std::string& path,
               const std::string& tmp) {
    while (size > 0) {
        const ssize_t written = ::write(fd, bytes, size);
        if (written < 0) {
            if (errno == EINTR) continue;
            fail(path, "cannot write " + tmp, errno);
        }
        if (written == 0) fail(path, "cannot write " + tmp, EIO);
        bytes += written;
        size -= static_cast<std::size_t>(written);
    }
}

void rename_into_place(const std::string& tmp, const std::string& path) {
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) throw WriteError(path + ": cannot rename " + tmp + " to it: " + ec.message());
}

} // namespace

std::string temporary_path_for(const std::string& path) {
    return path + ".tmp." + std::to_string(::getpid());
}

void commit_file(const std::string& tmp, const std::string& path) {
    claim_output(path);
    Descriptor fd(::open(tmp.c_str(), O_RDONLY | O_CLOEXEC));
    if (fd.get() < 0) fail(path, "cannot open " + tmp + " for fsync", errno);
    sync_fd(fd.get(), path, tmp);
    rename_into_place(tmp, path);
}

void write_bytes_atomic(const std::string& path, const void* data, std::size_t size) {
    claim_output(path); // listed in the run's manifest before it exists
    const std::string tmp = temporary_path_for(path);
    try {
        Descriptor fd(::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666));
        if (fd.get() < 0) fail(path, "cannot create " + tmp, errno);
        write_all(fd.get(), static_cast<const char*>(data), size, path, tmp);
        sync_fd(fd.get(), path, tmp);
        if (::close(fd.release()) != 0) fail(path, "cannot close " + tmp, errno);
        rename_into_place(tmp, path);
    } catch (...) {
        remove_quietly(tmp);
        throw;
    }
}

void write_text_atomic(const std::string& path, const std::string& text) {
    try {
        write_bytes_atomic(path, text.data(), text.size());
    } catch (const WriteError& e) {
        throw WriteError(std::string("io::write_text_atomic: ") + e.what());
    }
}

} // namespace io
