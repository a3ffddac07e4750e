#include "apps/common/run_folder.hpp"

#include "io/atomic_file.hpp"
#include "io/output_folder.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <stdexcept>

namespace apps {
namespace fs = std::filesystem;

namespace {

bool is_snapshot_name(const std::string& name) {
    const std::string prefix = "snapshot_", suffix = ".hdf5";
    if (name.size() <= prefix.size() + suffix.size() || !name.starts_with(prefix) ||
        !name.ends_with(suffix))
        return false;
    const std::string digits =
        name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
    return std::all_of(digits.begin(), digits.end(),
                       [](unsigned char c) { return std::isdigit(c); });
}

// The names a run writes whatever the app: what a folder from before
// manifests is taken to hold of a run's.
bool is_run_file_name(const std::string& name) {
    return name == "config.toml" || name == "summary.json" || name == "energy.csv" ||
           name == "checkpoint.hdf5" || is_snapshot_name(name);
}

// The inputs of this run that lie in `folder` and are among its run files.
// The inputs this run must never remove or replace: all of them, except a
// checkpoint continued in place, which the run replaces as it goes on.
std::vector<std::string> protected_inputs(const CommonOptions& opt, bool continuing) {
    std::vector<std::string> kept;
    for (const std::string& input : opt.inputs)
        if (!(continuing && input == opt.restart)) kept.push_back(input);
    return kept;
}

std::vector<std::string> inputs_among(const CommonOptions& opt, const FolderContents& contents,
                                      bool continuing) {
    std::vector<std::string> hit;
    for (const std::string& input : protected_inputs(opt, continuing)) {
        if (!io::same_path(io::folder_of(input), opt.out)) continue;
        const std::string name = fs::path(input).filename().string();
        if (std::find(contents.run_files.begin(), contents.run_files.end(), name) !=
            contents.run_files.end())
            hit.push_back(input);
    }
    return hit;
}

void refuse_locked(const std::string& out, const io::LockHolder& holder) {
    throw std::invalid_argument(
        "--out " + out + " is in use by another run (" + holder.description +
        (holder.description.find("pid") == std::string::npos ? " pid " + std::to_string(holder.pid)
                                                             : "") +
        "): wait for it to end or choose another --out (a run locks its folder while it runs; "
        "--overwrite never touches a folder in use)");
}

void check_contents(const CommonOptions& opt, const FolderContents& contents, bool continuing) {
    if (continuing && opt.overwrite)
        throw std::invalid_argument("--overwrite would remove the checkpoint that --restart " +
                                    opt.restart + " continues from");
    if (opt.overwrite)
        if (const auto inputs = inputs_among(opt, contents, continuing); !inputs.empty())
            throw std::invalid_argument(
                "--overwrite would remove " + inputs.front() +
                ", which this run reads (a file named by --ics, --config or --restart is never "
                "removed): copy it out of " +
                opt.out + " first, or choose another --out");
    if (contents.run_files.empty() || opt.overwrite || continuing) return;
    const bool has_checkpoint = std::find(contents.run_files.begin(), contents.run_files.end(),
                                          "checkpoint.hdf5") != contents.run_files.end();
    const std::size_t n = contents.run_files.size();
    std::string kept;
    if (!contents.other_files.empty())
        kept = " and leave the other " + std::to_string(contents.other_files.size()) +
               (contents.other_files.size() == 1 ? " file" : " files") + " there (" +
               describe_files(contents.other_files) + ") alone";
    throw std::invalid_argument(
        "--out " + opt.out + " holds another run's files (" + describe_files(contents.run_files) +
        "); --overwrite would remove exactly these " + std::to_string(n) +
        (n == 1 ? " file" : " files") +
        (contents.has_manifest
             ? " (those its manifest " + std::string(io::manifest_name) + " lists)"
             : " (a run's names; the folder has no manifest)") +
        kept + ". Pass --overwrite to replace them" +
        (has_checkpoint ? ", --restart " + (fs::path(opt.out) / "checkpoint.hdf5").string() +
                              " to continue that run"
                        : "") +
        ", or choose another --out");
}

} // namespace

std::string describe_files(const std::vector<std::string>& names) {
    std::vector<std::string> snapshots, text;
    for (const auto& name : names)
        (is_snapshot_name(name) ? snapshots : text).push_back(name);
    std::sort(snapshots.begin(), snapshots.end());
    constexpr std::size_t shown = 12;
    std::string out;
    for (std::size_t k = 0; k < text.size() && k < shown; ++k)
        out += (k ? ", " : "") + text[k];
    if (text.size() > shown) out += " and " + std::to_string(text.size() - shown) + " more";
    if (!snapshots.empty()) {
        out += out.empty() ? "" : ", ";
        out += snapshots.size() == 1 ? snapshots.front()
                                     : std::to_string(snapshots.size()) + " snapshots (" +
                                           snapshots.front() + " to " + snapshots.back() + ")";
    }
    return out;
}

FolderContents inspect_run_folder(const std::string& folder) {
    FolderContents contents;
    std::error_code ec;
    if (!fs::is_directory(folder, ec)) return contents;
    const auto manifest = io::read_manifest(folder);
    contents.has_manifest = manifest.has_value();
    for (const auto& entry : fs::directory_iterator(folder, ec)) {
        const std::string name = entry.path().filename().string();
        if (io::is_bookkeeping(name) || !entry.is_regular_file(ec)) continue;
        const bool listed =
            manifest ? std::find(manifest->begin(), manifest->end(), name) != manifest->end()
                     : is_run_file_name(name);
        (listed ? contents.run_files : contents.other_files).push_back(name);
    }
    std::sort(contents.run_files.begin(), contents.run_files.end());
    std::sort(contents.other_files.begin(), contents.other_files.end());
    return contents;
}

bool continues_in_place(const CommonOptions& opt) {
    return !opt.restart.empty() && io::same_path(io::folder_of(opt.restart), opt.out);
}

void check_run_folder(const CommonOptions& opt) {
    if (opt.describe) return; // writes nothing
    if (const auto holder = io::lock_holder(opt.out)) refuse_locked(opt.out, *holder);
    check_contents(opt, inspect_run_folder(opt.out), continues_in_place(opt));
}

void take_run_folder(const CommonOptions& opt, const std::string& app) {
    io::release_current(); // one folder per process: a second open would share the lock
    std::unique_ptr<io::OutputFolder> folder;
    try {
        folder = io::OutputFolder::open(opt.out, app);
    } catch (const io::FolderLocked& e) {
        refuse_locked(opt.out, e.holder);
    }
    // Under the lock: what app_main saw may have changed since.
    const bool continuing = continues_in_place(opt);
    const FolderContents contents = inspect_run_folder(opt.out);
    check_contents(opt, contents, continuing);
    // A folder from before manifests: its run files by name are the run's.
    if (!contents.has_manifest && (opt.overwrite || continuing))
        for (const auto& name : contents.run_files)
            folder->claim((fs::path(opt.out) / name).string());
    folder->protect(protected_inputs(opt, continuing));
    folder->remove_stale_temporaries();
    if (opt.overwrite) folder->remove_listed();
    // A user's file with the name of an output is never replaced (a folder
    // from before manifests excepted: its old products were never listed).
    folder->refuse_unlisted(contents.has_manifest || contents.run_files.empty());
    io::make_current(std::move(folder));
}

} // namespace apps
