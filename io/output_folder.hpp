// A run's output folder: an exclusive lock for as long as the run's process
// lives, and a manifest of every file the run writes there, so that a second
// run into the same folder is refused and --overwrite removes exactly the
// files an earlier run wrote, never a user's own.
//
//   auto folder = io::OutputFolder::open("out/sod");   // creates, locks (FolderLocked if taken)
//   folder->remove_listed({"out/sod/ics.hdf5"});       // --overwrite: the listed files, inputs
//   kept io::make_current(std::move(folder));               // atomic writes into it are listed
//   first io::write_text_atomic("out/sod/summary.json", text); // listed in
//   out/sod/spmhd-manifest.txt
//
// The lock is a POSIX record lock (fcntl) on OUT/.spmhd-lock: the system
// drops it when the process ends, however it ends, so a killed run never
// leaves its folder locked, and F_GETLK names the process that holds it.
// The manifest is rewritten atomically each time a new name is listed, and a
// name is listed before its file is written, so a file of the run is never
// missing from it, whenever the run is stopped.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace io {

inline constexpr const char* manifest_name = "spmhd-manifest.txt";
inline constexpr const char* lock_name = ".spmhd-lock";

// The process holding a folder's lock.
struct LockHolder {
    long pid = 0;
    std::string description; // what the lock file says of it ("sph-gresho, pid 123"), may be empty
};

// Another live process holds the folder's lock.
struct FolderLocked : std::runtime_error {
    FolderLocked(const std::string& folder, LockHolder holder);
    LockHolder holder;
};

// The process holding `folder`'s lock, if any; creates nothing.
std::optional<LockHolder> lock_holder(const std::string& folder);

// The manifest and the lock file: the folder's bookkeeping, not a run's output.
bool is_bookkeeping(const std::string& name);

// The folder that holds `path` ("." for a bare file name).
std::string folder_of(const std::string& path);

// The names listed in `folder`'s manifest; nullopt when it has none.
std::optional<std::vector<std::string>> read_manifest(const std::string& folder);

// True when `a` and `b` name the same file, or would (either may not exist yet).
bool same_path(const std::string& a, const std::string& b);

class OutputFolder {
public:
    // Creates the folder (and its parents) and takes its lock; `owner` is
    // written into the lock file for whoever is refused ("sph-sod"). Throws
    // FolderLocked when another process holds it, WriteError when the folder
    // cannot be created or locked.
    static std::unique_ptr<OutputFolder> open(const std::string& folder, const std::string& owner);
    ~OutputFolder();
    OutputFolder(const OutputFolder&) = delete;
    OutputFolder& operator=(const OutputFolder&) = delete;

    const std::string& path() const { return path_; }
    // The names in the manifest (the folder's earlier runs and this one).
    std::vector<std::string> listed() const;

    // Files that must never be replaced or removed (--ics, --config, --restart).
    void protect(const std::vector<std::string>& paths);

    // From now on, a file that exists but is not listed is a user's own: claim
    // refuses to replace it. (Off for a folder from before manifests, whose
    // earlier run's files were never listed.)
    void refuse_unlisted(bool refuse) { refuse_unlisted_ = refuse; }

    // Removes every listed file except protected ones (which stay listed),
    // then rewrites the manifest; returns the names removed.
    std::vector<std::string> remove_listed();

    // Lists `path` (a file in this folder) before it is written. Throws
    // WriteError when it is a protected input or (refuse_unlisted) a file
    // that exists and is not listed; paths outside the folder are ignored.
    void claim(const std::string& path);
    // Lists a file this run has just written by other means (a plotting
    // script it ran), which exists already and is not a user's.
    void adopt(const std::string& path);

    // Removes "<name>.tmp.<pid>" files of listed names whose writer is gone.
    void remove_stale_temporaries();

private:
    OutputFolder(std::string path, int lock_fd, std::vector<std::string> listed);
    bool is_listed_locked(const std::string& name) const;
    void list_locked(const std::string& name); // adds it and rewrites the manifest
    void write_manifest_locked();
    bool is_protected(const std::string& path) const;

    std::string path_;
    int lock_fd_ = -1;
    mutable std::mutex mutex_;
    std::vector<std::string> listed_;
    std::vector<std::string> protected_;
    bool refuse_unlisted_ = false;
};

// The folder of the run in this process (one at a time): io's atomic writes
// of a file directly inside it list the file first. Replacing it releases the
// previous folder's lock.
void make_current(std::unique_ptr<OutputFolder> folder);
OutputFolder* current_folder();
// Releases the current folder (its lock goes with it).
void release_current();

// Called by the atomic writers before they create `path`.
void claim_output(const std::string& path);

} // namespace io
