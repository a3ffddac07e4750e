// HDF5 snapshots in the SWIFT layout, so that yt's SWIFT frontend opens them.
//
//   io::SnapshotData snap;
//   snap.dimension = 3; snap.box_size = {1, 1, 1}; snap.time = 0.1;
//   snap.add("Coordinates", 3, xyz);          // N x 3, row-major
//   snap.add("Densities", 1, rho);
//   snap.add("SmoothingLengths", 1, h_swift);  // SWIFT's h = H / gamma_K
//   snap.kernel_gamma = 1.825742;             // physics::kernel_gamma(kernel, 3)
//   io::write_snapshot("out/snapshot_0001.hdf5", snap);   // atomic
//
// Smoothing lengths (README, "Snapshot conventions"): PartType0/SmoothingLengths
// is SWIFT's h = H / gamma_K (Dehnen & Aly 2012; H the kernel's support
// radius), which swiftsimio reads; PartType0/SmoothingLength, the name yt 4.1
// reads, is written as the support radius H = gamma_K * SmoothingLengths,
// because yt's kernels have support hsml.
//
// The file is built in memory (HDF5's core driver) and written with POSIX
// calls, so a full disk or a file-size limit is a clean WriteError naming the
// path and strerror(errno): HDF5 itself never sees a failed write (a failed
// H5Fclose leaves HDF5 1.10 unable to shut down). The price is one in-memory
// copy of the file while it is written.
//
// The writer knows nothing about the engine: the run driver copies the
// particle store into a SnapshotData.
#pragma once

#include "io/atomic_file.hpp"

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace io {

struct Dataset {
    std::string name;
    int columns = 1;               // 1 for scalars, 3 for vectors
    std::vector<double> values;    // row-major, size = rows * columns
    std::vector<std::int64_t> ids; // used instead of values for integer data
    bool is_integer() const { return !ids.empty(); }
};

// A top-level group beside PartType0 (a checkpoint's engine state): datasets
// of any length, and text entries stored as scalar string datasets (attributes
// are limited to 64 KiB).
struct Group {
    std::string name;
    std::vector<Dataset> datasets; // values.size() / columns rows each
    std::map<std::string, std::string> texts;

    const Dataset* find(const std::string& dataset) const;
};

struct SnapshotData {
    int dimension = 3;
    std::array<double, 3> box_size{1, 1, 1};
    std::array<bool, 3> periodic{false, false, false};
    double time = 0;
    std::string run_name = "spmhd";
    std::string code_version;
    std::map<std::string, std::string> parameters;   // resolved configuration
    std::map<std::string, std::string> hydro_scheme; // kernel, hfact, switches
    std::vector<Dataset> datasets;                   // PartType0 fields
    std::vector<Group> groups;                       // extra groups (checkpoints)
    // gamma_K = H / h of the kernel in this dimension; needed (> 0) when
    // SmoothingLengths is written, to derive yt's SmoothingLength = H.
    double kernel_gamma = 0;

    std::size_t particle_count() const;
    void add(std::string name, int columns, std::vector<double> values);
    void add_ids(std::string name, std::vector<std::int64_t> ids);
};

// Writes atomically: a temporary file in the same folder, then rename.
// Throws io::WriteError (a std::runtime_error) naming the file and the reason
// on any failure (bad data, HDF5, disk full, permissions); no temporary file
// is left behind.
void write_snapshot(const std::string& path, const SnapshotData& data);

// Reading back, for restarts and tests.
std::vector<double> read_dataset(const std::string& path, const std::string& name);
std::vector<std::int64_t> read_ids(const std::string& path, const std::string& name);
double read_header_double(const std::string& path, const std::string& attribute);
// Every dataset and text of a top-level group; throws std::runtime_error
// naming the file and group when it is missing or unreadable.
Group read_group(const std::string& path, const std::string& name);

// Checking an input file before reading it (sph-run's --ics).
// True when `path` exists and is an HDF5 file.
bool is_hdf5_file(const std::string& path);
// The dimensions of PartType0/<name> ({} for a scalar dataset); nullopt when
// there is no such dataset. Throws std::runtime_error when the file cannot be read.
std::optional<std::vector<std::size_t>> read_dataset_shape(const std::string& path,
                                                           const std::string& name);
// Every value of the numeric attribute `attribute` of the group `object`
// (e.g. "Header", "BoxSize"), converted to double; nullopt when the group or
// the attribute is absent.
std::optional<std::vector<double>>
read_attribute(const std::string& path, const std::string& object, const std::string& attribute);

} // namespace io
