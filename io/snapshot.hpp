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
// Every dataset is written chunked with HDF5's Fletcher-32 checksum filter,
// in the HDF5 1.10 file format, whose metadata (superblock, object headers,
// attributes, chunk indexes) carries checksums of its own: a flipped byte
// anywhere in what a reader uses fails the read, and verify_checksums reads
// every dataset once to find it before a restart does any work.
//
// PartType0 datasets carry SWIFT's unit attributes (the "U_M exponent" and
// the rest, from Dataset::units), so that swiftsimio reads them with units.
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
#include <utility>
#include <vector>

namespace io {

// A dataset's physical dimensions as powers of SWIFT's base units (mass,
// length, time, current, temperature) and what it holds, written as SWIFT's
// per-dataset attributes. Code units are 1 cgs unit each (the Units group),
// and the values are physical, not comoving.
struct Units {
    double mass = 0, length = 0, time = 0, current = 0, temperature = 0;
    std::string description;
};

struct Dataset {
    Dataset() = default;
    Dataset(std::string name_, int columns_, std::vector<double> values_,
            std::vector<std::int64_t> ids_ = {}, std::optional<Units> units_ = std::nullopt)
        : name(std::move(name_)), columns(columns_), values(std::move(values_)),
          ids(std::move(ids_)), units(std::move(units_)) {}

    std::string name;
    int columns = 1;               // 1 for scalars, 3 for vectors
    std::vector<double> values;    // row-major, size = rows * columns
    std::vector<std::int64_t> ids; // used instead of values for integer data
    // The ids are uint64 bit patterns, written as uint64 (SWIFT's ParticleIDs type).
    bool unsigned_ids = false;
    std::optional<Units> units; // PartType0 datasets: SWIFT's unit attributes
    bool is_integer() const { return !ids.empty(); }

    // A dataset of unsigned 64-bit integers, and its values read back.
    static Dataset unsigned_integers(std::string name, const std::vector<std::uint64_t>& values);
    std::vector<std::uint64_t> as_unsigned() const;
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
    void add(std::string name, int columns, std::vector<double> values,
             std::optional<Units> units = std::nullopt);
    void add_ids(std::string name, std::vector<std::int64_t> ids);
    // Particle ids as SWIFT writes them: uint64, dimensionless.
    void add_particle_ids(std::string name, const std::vector<std::uint64_t>& ids);
};

// Writes atomically: a temporary file in the same folder, then rename.
// Throws io::WriteError (a std::runtime_error) naming the file and the reason
// on any failure (bad data, HDF5, disk full, permissions); no temporary file
// is left behind.
void write_snapshot(const std::string& path, const SnapshotData& data);

// Reading back, for restarts and tests.
std::vector<double> read_dataset(const std::string& path, const std::string& name);
// Particle ids of any integer type; negative ids are refused (std::runtime_error
// naming the particle), as SWIFT's ids are unsigned.
std::vector<std::uint64_t> read_ids(const std::string& path, const std::string& name);
double read_header_double(const std::string& path, const std::string& attribute);
// Every dataset and text of a top-level group; throws std::runtime_error
// naming the file and group when it is missing or unreadable.
Group read_group(const std::string& path, const std::string& name);

// A file whose bytes are not what was written: `object` names the dataset
// (or "the file's metadata") whose checksum failed.
struct CorruptFile : std::runtime_error {
    CorruptFile(const std::string& path, std::string object, const std::string& reason);
    std::string object;  // "dataset PartType0/Masses"
    std::string problem; // what() without the path
};

struct ChecksumReport {
    std::size_t verified = 0;             // datasets whose checksum was read and matched
    std::vector<std::string> unprotected; // non-empty datasets written without one
};

// Reads every dataset of the file in full, so that HDF5 checks each one's
// Fletcher-32 checksum and the metadata's checksums on the way. Throws
// CorruptFile naming the first dataset that fails; a file written without
// checksums (older versions, other codes) lists its datasets as unprotected.
ChecksumReport verify_checksums(const std::string& path);

// HDF5's metadata checksum (Bob Jenkins' lookup3 hash, byte by byte, initial
// value 0), which the superblock and object headers of the 1.10 format carry.
std::uint32_t hdf5_metadata_checksum(const void* bytes, std::size_t size);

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
