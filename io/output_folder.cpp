#include "io/output_folder.hpp"

#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace io {
namespace fs = std::filesystem;

namespace {

std::string lock_path(const std::string& folder) {
    return (fs::path(folder) / lock_name).string();
}

std::string manifest_path(const std::string& folder) {
    return (fs::path(folder) / manifest_name).string();
}

// F_GETLK: the pid of a process whose lock would block ours, or 0.
long blocking_pid(int fd) {
    struct flock probe {};
    probe.l_type = F_WRLCK;
    probe.l_whence = SEEK_SET;
    if (::fcntl(fd, F_GETLK, &probe) != 0 || probe.l_type == F_UNLCK) return 0;
    return static_cast<long>(probe.l_pid);
}

std::string read_text(const std::string& path) {
    std::ifstream in(path);
    std::ostringstream os;
    os << in.rdbuf();
    std::string text = os.str();
    while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back())))
        text.pop_back();
    return text;
}

std::string holder_text(const LockHolder& holder) {
    return holder.description.empty() ? "process " + std::to_string(holder.pid)
                                      : holder.description;
}

// The folders this process holds. A POSIX record lock is released when the
// process closes any descriptor of the file, so the lock file of a folder we
// hold must never be opened (and closed) again here.
// Entries carry their process: a forked child inherits the list, not the locks.
std::mutex held_mutex;
std::vector<std::pair<long, std::string>> held_folders; // (pid, canonical path)

std::string canonical(const std::string& folder) {
    std::error_code ec;
    const fs::path p = fs::weakly_canonical(fs::absolute(folder), ec);
    return ec ? folder : p.string();
}

bool held_here(const std::string& folder) {
    std::lock_guard guard(held_mutex);
    const std::pair<long, std::string> entry{static_cast<long>(::getpid()), canonical(folder)};
    return std::find(held_folders.begin(), held_folders.end(), entry) != held_folders.end();
}

} // namespace

FolderLocked::FolderLocked(const std::string& folder, LockHolder holder_)
    : std::runtime_error(folder + " is in use by another run (" + holder_text(holder_) + ")"),
      holder(std::move(holder_)) {}

bool is_bookkeeping(const std::string& name) {
    return name == manifest_name || name == lock_name;
}

std::string folder_of(const std::string& path) {
    const fs::path parent = fs::path(path).parent_path();
    return parent.empty() ? "." : parent.string();
}

std::optional<LockHolder> lock_holder(const std::string& folder) {
    if (held_here(folder)) return std::nullopt;
    const std::string path = lock_path(folder);
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return std::nullopt;
    // A read-only descriptor can still ask: F_GETLK needs no write access.
    const long pid = blocking_pid(fd);
    ::close(fd);
    if (pid == 0 || pid == static_cast<long>(::getpid())) return std::nullopt;
    return LockHolder{pid, read_text(path)};
}

std::optional<std::vector<std::string>> read_manifest(const std::string& folder) {
    std::ifstream in(manifest_path(folder));
    if (!in) return std::nullopt;
    std::vector<std::string> names;
    for (std::string line; std::getline(in, line);)
        if (!line.empty() && line.front() != '#') names.push_back(line);
    return names;
}

bool same_path(const std::string& a, const std::string& b) {
    std::error_code ec;
    return fs::equivalent(a, b, ec) || canonical(a) == canonical(b);
}

std::unique_ptr<OutputFolder> OutputFolder::open(const std::string& folder,
                                                 const std::string& owner) {
    if (held_here(folder))
        throw std::logic_error(folder + ": the output folder is already open in this process");
    std::error_code ec;
    fs::create_directories(folder, ec);
    if (ec) throw WriteError(folder + ": cannot create the output folder: " + ec.message());
    const std::string path = lock_path(folder);
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0)
        throw WriteError(path + ": cannot create the folder's lock file: " + std::strerror(errno));
    struct flock lock {};
    lock.l_type = F_WRLCK;
    lock.l_whence = SEEK_SET;
    if (::fcntl(fd, F_SETLK, &lock) != 0) {
        const int error = errno;
        const long pid = blocking_pid(fd);
        ::close(fd);
        if (error == EACCES || error == EAGAIN) throw FolderLocked(folder, {pid, read_text(path)});
        throw WriteError(path + ": cannot lock the output folder: " + std::strerror(error));
    }
    // For whoever is refused: which run holds the folder.
    const std::string text = owner + ", pid " + std::to_string(::getpid()) + "\n";
    if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, text.data(), text.size(), 0) < 0) {
        const int error = errno;
        ::close(fd);
        throw WriteError(path + ": cannot write the folder's lock file: " + std::strerror(error));
    }
    auto listed = read_manifest(folder).value_or(std::vector<std::string>{});
    {
        std::lock_guard guard(held_mutex);
        held_folders.emplace_back(static_cast<long>(::getpid()), canonical(folder));
    }
    return std::unique_ptr<OutputFolder>(new OutputFolder(folder, fd, std::move(listed)));
}

OutputFolder::OutputFolder(std::string path, int lock_fd, std::vector<std::string> listed)
    : path_(std::move(path)), lock_fd_(lock_fd), listed_(std::move(listed)) {}

OutputFolder::~OutputFolder() {
    if (lock_fd_ >= 0) ::close(lock_fd_); // releases the lock
    std::lock_guard guard(held_mutex);
    const std::pair<long, std::string> entry{static_cast<long>(::getpid()), canonical(path_)};
    const auto it = std::find(held_folders.begin(), held_folders.end(), entry);
    if (it != held_folders.end()) held_folders.erase(it);
}

std::vector<std::string> OutputFolder::listed() const {
    std::lock_guard guard(mutex_);
    return listed_;
}

void OutputFolder::protect(const std::vector<std::string>& paths) {
    std::lock_guard guard(mutex_);
    protected_.insert(protected_.end(), paths.begin(), paths.end());
}

bool OutputFolder::is_protected(const std::string& path) const {
    return std::any_of(protected_.begin(), protected_.end(),
                       [&](const std::string& p) { return same_path(p, path); });
}

std::vector<std::string> OutputFolder::remove_listed() {
    std::lock_guard guard(mutex_);
    std::vector<std::string> removed, kept;
    for (const std::string& name : listed_) {
        const std::string file = (fs::path(path_) / name).string();
        if (is_protected(file)) {
            kept.push_back(name);
            continue;
        }
        std::error_code ec;
        if (fs::remove(file, ec)) removed.push_back(name);
        if (ec) throw WriteError(file + ": cannot remove it (--overwrite): " + ec.message());
    }
    listed_ = std::move(kept);
    write_manifest_locked();
    return removed;
}

bool OutputFolder::is_listed_locked(const std::string& name) const {
    return std::find(listed_.begin(), listed_.end(), name) != listed_.end();
}

void OutputFolder::list_locked(const std::string& name) {
    listed_.push_back(name);
    write_manifest_locked();
}

void OutputFolder::claim(const std::string& path) {
    const std::string name = fs::path(path).filename().string();
    if (is_bookkeeping(name)) return;
    std::lock_guard guard(mutex_);
    if (!same_path(folder_of(path), path_)) return;
    if (is_protected(path))
        throw WriteError(path + ": not written: it is an input of this run (--ics, --config or "
                                "--restart), which a run never replaces");
    if (is_listed_locked(name)) return;
    std::error_code ec;
    if (refuse_unlisted_ && fs::exists(path, ec))
        throw WriteError(path +
                         ": not written: the file is already there and no run wrote it (it "
                         "is not in " +
                         std::string(manifest_name) +
                         "), so it is taken to be yours; move it or choose another --out");
    list_locked(name);
}

void OutputFolder::adopt(const std::string& path) {
    const std::string name = fs::path(path).filename().string();
    std::lock_guard guard(mutex_);
    if (is_bookkeeping(name) || is_protected(path) || is_listed_locked(name)) return;
    list_locked(name);
}

void OutputFolder::write_manifest_locked() {
    std::string text = "# The files the runs in this folder wrote (spmhd). --overwrite removes "
                       "exactly these;\n# any other file here is left alone.\n";
    for (const std::string& name : listed_)
        text += name + "\n";
    write_text_atomic(manifest_path(path_), text);
}

void OutputFolder::remove_stale_temporaries() {
    std::lock_guard guard(mutex_);
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(path_, ec)) {
        const std::string name = entry.path().filename().string();
        const auto at = name.rfind(".tmp.");
        if (at == std::string::npos) continue;
        const std::string base = name.substr(0, at), digits = name.substr(at + 5);
        const bool ours = base == manifest_name || is_listed_locked(base);
        if (!ours || digits.empty() ||
            !std::all_of(digits.begin(), digits.end(),
                         [](unsigned char c) { return std::isdigit(c); }))
            continue;
        const long pid = std::strtol(digits.c_str(), nullptr, 10);
        if (pid != ::getpid() && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH)
            fs::remove(entry.path(), ec);
    }
}

namespace {
std::mutex current_mutex;
std::unique_ptr<OutputFolder> current;
} // namespace

void make_current(std::unique_ptr<OutputFolder> folder) {
    std::lock_guard guard(current_mutex);
    current = std::move(folder);
}

OutputFolder* current_folder() {
    std::lock_guard guard(current_mutex);
    return current.get();
}

void release_current() {
    make_current(nullptr);
}

void claim_output(const std::string& path) {
    if (OutputFolder* folder = current_folder()) folder->claim(path);
}

} // namespace io
