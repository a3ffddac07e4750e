// The --out folder of a run: what is in it, whether this run may write there,
// and taking it (lock, --overwrite, manifest). The rules:
//   - a folder another live run holds is refused (exit 2, naming that run),
//     --overwrite included;
//   - a folder holding another run's files (those its manifest lists, or in a
//     folder from before manifests, the files a run writes by name) is
//     refused unless --overwrite, or --restart continues that run in place;
//   - --overwrite removes exactly the listed files, never a user's own and
//     never a file this run reads (--ics, --config, --restart).
//
//   apps::check_run_folder(opt);            // app_main, before any work
//   apps::take_run_folder(opt, "sph-sod");  // Run::execute, before the first write
#pragma once

#include "apps/common/options.hpp"

#include <string>
#include <vector>

namespace apps {

struct FolderContents {
    bool has_manifest = false;
    std::vector<std::string> run_files;   // earlier runs' files, present now
    std::vector<std::string> other_files; // everything else (the user's), left alone
};
FolderContents inspect_run_folder(const std::string& folder);

// A restart whose checkpoint lies in --out itself: it continues there, keeping the files.
bool continues_in_place(const CommonOptions& opt);

// Throws std::invalid_argument (exit 2) when the run may not write into
// opt.out; creates nothing.
void check_run_folder(const CommonOptions& opt);

// Creates and locks opt.out, checks it again under the lock, applies
// --overwrite and makes it io's current folder, so that every file the run
// writes there is listed in its manifest. Throws std::invalid_argument as
// check_run_folder does; the lock lasts until the process ends.
void take_run_folder(const CommonOptions& opt, const std::string& app);

// "config.toml, energy.csv, 3 snapshots (snapshot_0000.hdf5 to snapshot_0002.hdf5)".
std::string describe_files(const std::vector<std::string>& names);

} // namespace apps
