#include "io/snapshot.hpp"

#include "io/atomic_file.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <utility>

#if defined(__SANITIZE_ADDRESS__)
// HDF5 1.10 leaks some of its own metadata-cache allocations when it reads a
// file whose metadata fails its checksum (a refused corrupt checkpoint, as
// tests/apps/test_checkpoint_integrity.py does by design), and cannot free
// them at exit either. They are HDF5's, not ours, so LeakSanitizer ignores
// leaks allocated inside libhdf5; our handles are closed by RAII (Handle).
// Defined here, in a file every HDF5 user links, so that the linker keeps it.
extern "C" const char* __lsan_default_suppressions() {
    return "leak:libhdf5\n";
}
#endif

namespace io {

std::size_t SnapshotData::particle_count() const {
    if (datasets.empty()) return 0;
    const Dataset& first = datasets.front();
    if (first.is_integer()) return first.ids.size();
    return first.columns > 0 ? first.values.size() / static_cast<std::size_t>(first.columns) : 0;
}

const Dataset* Group::find(const std::string& dataset) const {
    for (const Dataset& d : datasets)
        if (d.name == dataset) return &d;
    return nullptr;
}

void SnapshotData::add(std::string name, int columns, std::vector<double> values,
                       std::optional<Units> units) {
    datasets.emplace_back(std::move(name), columns, std::move(values), std::vector<std::int64_t>{},
                          std::move(units));
}

void SnapshotData::add_ids(std::string name, std::vector<std::int64_t> ids) {
    datasets.emplace_back(std::move(name), 1, std::vector<double>{}, std::move(ids));
}

Dataset Dataset::unsigned_integers(std::string name, const std::vector<std::uint64_t>& values) {
    Dataset d(std::move(name), 1, {}, std::vector<std::int64_t>(values.size()));
    d.unsigned_ids = true;
    if (!values.empty()) // bit patterns: written back as uint64, exactly
        std::memcpy(d.ids.data(), values.data(), values.size() * sizeof(std::uint64_t));
    return d;
}

std::vector<std::uint64_t> Dataset::as_unsigned() const {
    std::vector<std::uint64_t> out(ids.size());
    if (!ids.empty()) std::memcpy(out.data(), ids.data(), ids.size() * sizeof(std::uint64_t));
    return out;
}

void SnapshotData::add_particle_ids(std::string name, const std::vector<std::uint64_t>& ids) {
    Dataset d = Dataset::unsigned_integers(std::move(name), ids);
    d.units = Units{.description = "Unique IDs of the particles"};
    datasets.push_back(std::move(d));
}

CorruptFile::CorruptFile(const std::string& path, std::string object_name,
                         const std::string& reason)
    : std::runtime_error(path + ": " + object_name + " fails its checksum: the file is corrupt (" +
                         reason + ")"),
      object(std::move(object_name)),
      problem(object + " fails its checksum: the file is corrupt (" + reason + ")") {}

namespace {

// HDF5 1.10 cannot shut down cleanly once it has read corrupt metadata: its
// exit handler prints "infinite loop closing library" after a refused
// restart. Nothing of ours needs that handler (files are built in memory and
// written with POSIX calls, readers close what they open), so it is never
// registered; this runs before main, ahead of any HDF5 call.
[[maybe_unused]] const bool hdf5_without_exit_handler = H5dont_atexit() >= 0;

// ---- HDF5 plumbing -------------------------------------------------------

// H5Ewalk2 callback. Walking downward the last entry is where the error was
// first detected, which is the most useful part of the message.
herr_t keep_innermost(unsigned, const H5E_error2_t* error, void* out) {
    if (error->desc != nullptr) *static_cast<std::string*>(out) = error->desc;
    return 0;
}

// The innermost message on HDF5's error stack, which is then cleared.
std::string innermost_error() {
    std::string reason;
    H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, keep_innermost, &reason);
    H5Eclear2(H5E_DEFAULT);
    return reason;
}

[[noreturn]] void hdf5_fail(const std::string& what) {
    const std::string reason = innermost_error();
    throw std::runtime_error(reason.empty() ? what : what + " (HDF5: " + reason + ")");
}

void check(herr_t status, const std::string& what) {
    if (status < 0) hdf5_fail(what);
}

// Failures are reported by exceptions, so HDF5's own printing of its error
// stack to stderr is switched off for the scope and restored afterwards.
class QuietErrors {
public:
    QuietErrors() {
        H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
        H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    }
    ~QuietErrors() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }
    QuietErrors(const QuietErrors&) = delete;
    QuietErrors& operator=(const QuietErrors&) = delete;

private:
    H5E_auto2_t func_ = nullptr;
    void* data_ = nullptr;
};

// Owns one HDF5 identifier; a negative id (failed call) throws at once.
class Handle {
public:
    using Closer = herr_t (*)(hid_t);
    Handle(hid_t id, Closer closer, const std::string& what) : id_(id), closer_(closer) {
        if (id_ < 0) hdf5_fail(what);
    }
    ~Handle() {
        if (id_ >= 0) closer_(id_);
    }
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;
    Handle(Handle&& other) noexcept
        : id_(std::exchange(other.id_, H5I_INVALID_HID)), closer_(other.closer_) {}

    hid_t get() const { return id_; }

    // Closing a file is where buffered data reaches the disk, so its status
    // matters and is checked, unlike in the destructor.
    void close(const std::string& what) {
        const hid_t id = std::exchange(id_, H5I_INVALID_HID);
        check(closer_(id), what);
    }

private:
    hid_t id_;
    Closer closer_;
};

template <typename T>
struct Hdf5Type;
template <>
struct Hdf5Type<double> {
    static hid_t file() { return H5T_IEEE_F64LE; }
    static hid_t memory() { return H5T_NATIVE_DOUBLE; }
};
template <>
struct Hdf5Type<int> {
    static hid_t file() { return H5T_STD_I32LE; }
    static hid_t memory() { return H5T_NATIVE_INT; }
};
template <>
struct Hdf5Type<std::int64_t> {
    static hid_t file() { return H5T_STD_I64LE; }
    static hid_t memory() { return H5T_NATIVE_INT64; }
};
template <>
struct Hdf5Type<std::uint64_t> {
    static hid_t file() { return H5T_STD_U64LE; }
    static hid_t memory() { return H5T_NATIVE_UINT64; }
};
template <>
struct Hdf5Type<float> {
    static hid_t file() { return H5T_IEEE_F32LE; }
    static hid_t memory() { return H5T_NATIVE_FLOAT; }
};

// ---- writing ---------------------------------------------------------------

// Links and attributes stay in their object's header, whose checksum HDF5
// verifies on every read. Past 8 of either, HDF5 would move them to "dense"
// storage, a fractal heap whose blocks carry no checksum by default: a
// flipped byte there is read as a wrong name or value, or crashes HDF5 1.10.
constexpr unsigned max_compact = 65535; // HDF5's limit for both

void keep_compact(hid_t object_creation_list, bool is_group, const std::string& what) {
    check(H5Pset_attr_phase_change(object_creation_list, max_compact, max_compact), what);
    if (is_group)
        check(H5Pset_link_phase_change(object_creation_list, max_compact, max_compact), what);
}

Handle make_group(hid_t parent, const char* name) {
    const std::string what = std::string("cannot create group ") + name;
    Handle gcpl(H5Pcreate(H5P_GROUP_CREATE), H5Pclose, what);
    keep_compact(gcpl.get(), true, what);
    return Handle(H5Gcreate2(parent, name, H5P_DEFAULT, gcpl.get(), H5P_DEFAULT), H5Gclose, what);
}

// Numbers are n-element arrays, as SWIFT writes them (yt indexes several).
template <typename T, std::size_t N>
void write_attribute(hid_t object, const char* name, const std::array<T, N>& values) {
    const std::string what = std::string("cannot write attribute ") + name;
    const hsize_t n = N;
    Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose, what);
    Handle attribute(
        H5Acreate2(object, name, Hdf5Type<T>::file(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
        H5Aclose, what);
    check(H5Awrite(attribute.get(), Hdf5Type<T>::memory(), values.data()), what);
}

template <typename T>
void write_scalar_attribute(hid_t object, const char* name, T value) {
    write_attribute(object, name, std::array<T, 1>{value});
}

// Strings are fixed-length, scalar and NULLPAD. yt calls .decode() on
// Header/Code, which a one-element array lacks; and h5py drops the last
// character of a NULLTERM string whose size equals its length.
void write_string_attribute(hid_t object, const std::string& name, const std::string& value) {
    const std::string what = "cannot write attribute " + name;
    const std::string bytes = value.empty() ? std::string(1, '\0') : value; // size 0 is invalid
    Handle type(H5Tcopy(H5T_C_S1), H5Tclose, what);
    check(H5Tset_size(type.get(), bytes.size()), what);
    check(H5Tset_strpad(type.get(), H5T_STR_NULLPAD), what);
    Handle space(H5Screate(H5S_SCALAR), H5Sclose, what);
    Handle attribute(
        H5Acreate2(object, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
        H5Aclose, what);
    check(H5Awrite(attribute.get(), type.get(), bytes.data()), what);
}

void write_header(hid_t file, const SnapshotData& data, std::int64_t n) {
    Handle header = make_group(file, "Header");
    const hid_t g = header.get();
    const std::array<std::int64_t, 7> counts{n, 0, 0, 0, 0, 0, 0};
    write_string_attribute(g, "Code", "SWIFT"); // what yt's SWIFT frontend checks
    write_string_attribute(g, "RunName", data.run_name);
    write_attribute(g, "BoxSize", data.box_size);
    write_scalar_attribute(g, "Dimension", data.dimension);
    write_scalar_attribute(g, "Time", data.time);
    write_attribute(g, "NumPart_ThisFile", counts);
    write_attribute(g, "NumPart_Total", counts);
    write_attribute(g, "NumPart_Total_HighWord", std::array<std::int64_t, 7>{});
    write_attribute(g, "MassTable", std::array<double, 7>{});
    write_attribute(g, "InitialMassTable", std::array<double, 7>{});
    write_attribute(g, "Flag_Entropy_ICs", std::array<int, 7>{});
    write_attribute(g, "CanHaveTypes", std::array<int, 7>{1, 0, 0, 0, 0, 0, 0});
    write_scalar_attribute(g, "NumPartTypes", 7);
    write_scalar_attribute(g, "NumFilesPerSnapshot", 1);
    write_scalar_attribute(g, "ThisFile", 0);
    write_scalar_attribute(g, "Virtual", 0);
    write_string_attribute(g, "OutputType", "FullVolume");
    write_scalar_attribute(g, "Redshift", 0.0);
    write_scalar_attribute(g, "Scale-factor", 1.0);
}

void write_string_group(hid_t file, const char* name,
                        const std::map<std::string, std::string>& entries) {
    Handle group = make_group(file, name);
    for (const auto& [key, value] : entries)
        write_string_attribute(group.get(), key, value);
}

// The groups yt's SWIFT frontend reads besides Header; it assumes code units
// of 1 cgs unit each.
void write_metadata(hid_t file, const SnapshotData& data) {
    write_string_group(file, "Code", {{"Code", "spmhd"}, {"Version", data.code_version}});
    // Exactly SWIFT's five attributes (swiftsimio refuses any other in Units).
    for (const char* group : {"Units", "InternalCodeUnits"}) {
        Handle units = make_group(file, group);
        for (const char* name :
             {"Unit mass in cgs (U_M)", "Unit length in cgs (U_L)", "Unit time in cgs (U_t)",
              "Unit current in cgs (U_I)", "Unit temperature in cgs (U_T)"})
            write_scalar_attribute(units.get(), name, 1.0);
    }
    write_scalar_attribute(make_group(file, "Policy").get(), "cosmological integration", 0);
    write_scalar_attribute(make_group(file, "Cosmology").get(), "Cosmological run", 0);
    write_string_group(file, "Parameters", data.parameters);
    {
        Handle scheme = make_group(file, "HydroScheme");
        for (const auto& [key, value] : data.hydro_scheme)
            write_string_attribute(scheme.get(), key, value);
        // SWIFT's name for H / h: a reader multiplies SmoothingLengths by it.
        if (data.kernel_gamma > 0 && !data.hydro_scheme.contains("Kernel gamma"))
            write_scalar_attribute(scheme.get(), "Kernel gamma", data.kernel_gamma);
    }
    make_group(file, "SubgridScheme");
    const bool periodic = std::ranges::any_of(data.periodic, [](bool p) { return p; });
    write_scalar_attribute(make_group(file, "RuntimePars").get(), "PeriodicBoundariesOn",
                           periodic ? 1 : 0);
}

// Chunked (chunks of at most 64 MiB, the whole dataset when smaller) with
// the Fletcher-32 filter, which HDF5 checks on every read. An empty dataset
// has no chunks and nothing to check.
Handle checksummed_layout(int rank, const hsize_t* dims, std::size_t row_bytes,
                          const std::string& what) {
    Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, what);
    keep_compact(dcpl.get(), false, what);
    if (dims[0] == 0) return dcpl;
    constexpr std::size_t max_chunk_bytes = std::size_t{64} << 20;
    std::array<hsize_t, 2> chunk{
        std::min<hsize_t>(dims[0], std::max<std::size_t>(1, max_chunk_bytes / row_bytes)),
        rank == 2 ? dims[1] : 1};
    check(H5Pset_chunk(dcpl.get(), rank, chunk.data()), what);
    check(H5Pset_fletcher32(dcpl.get()), what);
    return dcpl;
}

// "U_L U_t^-1  [ cm s^-1 ]", as SWIFT spells a dataset's cgs expression.
std::string cgs_expression(const Units& u) {
    const std::array<std::pair<double, const char*>, 5> base{
        {{u.mass, "M"}, {u.length, "L"}, {u.time, "t"}, {u.current, "I"}, {u.temperature, "T"}}};
    const std::array<const char*, 5> cgs{"g", "cm", "s", "A", "K"};
    std::string code, units;
    for (std::size_t k = 0; k < base.size(); ++k) {
        const double e = base[k].first;
        if (e == 0) continue;
        char power[32] = "";
        if (e != 1) std::snprintf(power, sizeof power, "^%g", e);
        code += std::string(code.empty() ? "" : " ") + "U_" + base[k].second + power;
        units += std::string(units.empty() ? "" : " ") + cgs[k] + power;
    }
    return code.empty() ? "[ - ] " : code + "  [ " + units + " ]";
}

// SWIFT's per-dataset unit attributes (swiftsimio builds a field's units from
// the five exponents); a and h exponents are 0: the values are physical.
void write_units(hid_t set, const Units& u) {
    const std::pair<const char*, double> exponents[] = {
        {"U_M exponent", u.mass},    {"U_L exponent", u.length},      {"U_t exponent", u.time},
        {"U_I exponent", u.current}, {"U_T exponent", u.temperature}, {"a-scale exponent", 0.0},
        {"h-scale exponent", 0.0}};
    for (const auto& [name, value] : exponents)
        write_scalar_attribute(set, name, static_cast<float>(value));
    write_scalar_attribute(set, "Conversion factor to CGS (not including cosmological corrections)",
                           1.0);
    write_scalar_attribute(set,
                           "Conversion factor to physical CGS (including cosmological "
                           "corrections)",
                           1.0);
    write_scalar_attribute(set, "Value stored as physical", 1);
    write_scalar_attribute(set, "Property can be converted to comoving", 0);
    write_string_attribute(set, "Expression for physical CGS units", cgs_expression(u));
    write_string_attribute(set, "Lossy compression filter", "None");
    write_string_attribute(set, "Description", u.description);
}

void write_dataset(hid_t group, const std::string& group_name, const Dataset& dataset,
                   hsize_t rows) {
    const std::string what = "cannot write dataset " + group_name + "/" + dataset.name;
    const bool integer = dataset.is_integer();
    const std::array<hsize_t, 2> dims{rows, static_cast<hsize_t>(dataset.columns)};
    const int rank = dataset.columns == 1 ? 1 : 2;
    Handle space(H5Screate_simple(rank, dims.data(), nullptr), H5Sclose, what);
    const hid_t file_type = !integer               ? Hdf5Type<double>::file()
                            : dataset.unsigned_ids ? Hdf5Type<std::uint64_t>::file()
                                                   : Hdf5Type<std::int64_t>::file();
    Handle dcpl = checksummed_layout(rank, dims.data(), 8 * dims[1], what);
    Handle set(H5Dcreate2(group, dataset.name.c_str(), file_type, space.get(), H5P_DEFAULT,
                          dcpl.get(), H5P_DEFAULT),
               H5Dclose, what);
    if (dataset.units) write_units(set.get(), *dataset.units);
    if (rows == 0) return; // nothing to write, and data() may be null
    if (integer)
        check(H5Dwrite(set.get(),
                       dataset.unsigned_ids ? Hdf5Type<std::uint64_t>::memory()
                                            : Hdf5Type<std::int64_t>::memory(),
                       H5S_ALL, H5S_ALL, H5P_DEFAULT, dataset.ids.data()),
              what);
    else
        check(H5Dwrite(set.get(), Hdf5Type<double>::memory(), H5S_ALL, H5S_ALL, H5P_DEFAULT,
                       dataset.values.data()),
              what);
}

bool has_dataset(const SnapshotData& data, const std::string& name) {
    return std::ranges::any_of(data.datasets, [&](const Dataset& d) { return d.name == name; });
}

// yt 4.1 reads the singular names older SWIFT versions wrote; hard links give
// both names to one copy of the data. SmoothingLength is not one of them: it
// holds a different number (see support_radii).
void link_singular_names(hid_t group, const SnapshotData& data) {
    const std::pair<const char*, const char*> aliases[] = {{"Density", "Densities"},
                                                           {"InternalEnergy", "InternalEnergies"}};
    for (const auto& [singular, plural] : aliases) {
        if (!has_dataset(data, plural) || has_dataset(data, singular)) continue;
        check(H5Lcreate_hard(group, plural, group, singular, H5P_DEFAULT, H5P_DEFAULT),
              std::string("cannot link PartType0/") + singular + " to " + plural);
    }
}

const Dataset* find_dataset(const SnapshotData& data, const std::string& name) {
    const auto it =
        std::ranges::find_if(data.datasets, [&](const Dataset& d) { return d.name == name; });
    return it == data.datasets.end() ? nullptr : &*it;
}

// yt 4.1 reads PartType0/SmoothingLength as its kernel's support radius H,
// SWIFT's SmoothingLengths hold h = H / gamma_K: the singular name gets H.
void write_support_radii(hid_t group, const SnapshotData& data, hsize_t rows) {
    const Dataset* h = find_dataset(data, "SmoothingLengths");
    if (h == nullptr || has_dataset(data, "SmoothingLength")) return;
    Dataset support("SmoothingLength", 1, h->values, {}, h->units);
    if (support.units)
        support.units->description = "Kernel support radii H = Kernel gamma x SmoothingLengths "
                                     "(the name and convention yt reads)";
    for (double& x : support.values)
        x *= data.kernel_gamma;
    write_dataset(group, "PartType0", support, rows);
}

void write_particles(hid_t file, const SnapshotData& data, hsize_t rows) {
    Handle group = make_group(file, "PartType0");
    for (const Dataset& dataset : data.datasets)
        write_dataset(group.get(), "PartType0", dataset, rows);
    link_singular_names(group.get(), data);
    write_support_radii(group.get(), data, rows);
}

void write_text_dataset(hid_t group, const std::string& name, const std::string& text) {
    const std::string what = "cannot write text " + name;
    const std::string bytes = text.empty() ? std::string(1, '\0') : text;
    Handle type(H5Tcopy(H5T_C_S1), H5Tclose, what);
    check(H5Tset_size(type.get(), bytes.size()), what);
    check(H5Tset_strpad(type.get(), H5T_STR_NULLPAD), what);
    // One element, not a scalar dataspace: a scalar cannot be chunked, so it
    // could not carry a checksum.
    const hsize_t one = 1;
    Handle space(H5Screate_simple(1, &one, nullptr), H5Sclose, what);
    Handle dcpl = checksummed_layout(1, &one, bytes.size(), what);
    Handle set(H5Dcreate2(group, name.c_str(), type.get(), space.get(), H5P_DEFAULT, dcpl.get(),
                          H5P_DEFAULT),
               H5Dclose, what);
    check(H5Dwrite(set.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data()), what);
}

void write_groups(hid_t file, const SnapshotData& data) {
    for (const Group& g : data.groups) {
        Handle group = make_group(file, g.name.c_str());
        for (const Dataset& d : g.datasets) {
            const std::size_t size = d.is_integer() ? d.ids.size() : d.values.size();
            write_dataset(group.get(), g.name, d,
                          size / static_cast<std::size_t>(std::max(d.columns, 1)));
        }
        for (const auto& [name, text] : g.texts)
            write_text_dataset(group.get(), name, text);
    }
}

// Before HDF5 2.0, H5Fget_file_image clears the superblock's "open for
// writing" flags in the image without updating the superblock's checksum
// (HDF5 issue 1915), so the image of a version 2 or 3 superblock would not
// open. Recomputing it is a no-op where HDF5 already got it right.
void repair_superblock_checksum(std::vector<unsigned char>& image) {
    constexpr std::size_t signature = 8;
    if (image.size() < signature + 4 || image[signature] < 2) return; // v0/v1: no checksum
    const std::size_t offsets = image[signature + 1];
    const std::size_t covered = signature + 4 + 4 * offsets; // fixed fields and four addresses
    if (image.size() < covered + 4) return;
    const std::uint32_t sum = hdf5_metadata_checksum(image.data(), covered);
    for (int k = 0; k < 4; ++k)
        image[covered + static_cast<std::size_t>(k)] = static_cast<unsigned char>(sum >> (8 * k));
}

// The bytes of the whole file, built by HDF5's core driver without a backing
// store: HDF5 never writes to disk, so its close cannot fail half-way.
// `name` only labels the file in HDF5's messages.
std::vector<unsigned char> file_image(const std::string& name, const SnapshotData& data) {
    std::size_t bytes = 0;
    for (const Dataset& d : data.datasets)
        bytes += 8 * (d.is_integer() ? d.ids.size() : d.values.size());
    for (const Group& g : data.groups) {
        for (const Dataset& d : g.datasets)
            bytes += 8 * (d.is_integer() ? d.ids.size() : d.values.size());
        for (const auto& entry : g.texts)
            bytes += entry.second.size();
    }
    Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "cannot create a file access list");
    // One allocation for the data, the metadata and the SmoothingLength copy.
    const std::size_t increment = bytes + bytes / 8 + (std::size_t{1} << 20);
    check(H5Pset_fapl_core(fapl.get(), increment, false), "cannot select the core driver");
    // Closing the file closes whatever is still open in it.
    check(H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG), "cannot set the close degree");
    // The 1.10 format: checksums on the superblock, object headers (and so
    // every attribute) and chunk indexes, not only on the data.
    check(H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V110, H5F_LIBVER_V110),
          "cannot select the HDF5 1.10 file format");
    Handle fcpl(H5Pcreate(H5P_FILE_CREATE), H5Pclose, "cannot create a file creation list");
    keep_compact(fcpl.get(), true, "cannot keep the root group compact");
    Handle file(H5Fcreate(name.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get()), H5Fclose,
                "cannot create file");
    const std::size_t n = data.particle_count();
    write_header(file.get(), data, static_cast<std::int64_t>(n));
    write_metadata(file.get(), data);
    write_particles(file.get(), data, n);
    write_groups(file.get(), data);
    check(H5Fflush(file.get(), H5F_SCOPE_GLOBAL), "cannot flush the file image");
    const ssize_t size = H5Fget_file_image(file.get(), nullptr, 0);
    if (size < 0) hdf5_fail("cannot size the file image");
    std::vector<unsigned char> image(static_cast<std::size_t>(size));
    if (H5Fget_file_image(file.get(), image.data(), image.size()) != size)
        hdf5_fail("cannot copy the file image");
    file.close("cannot close the in-memory file");
    repair_superblock_checksum(image);
    return image;
}

// Catches caller mistakes before any file is created.
void validate(const SnapshotData& data) {
    if (data.dimension < 1 || data.dimension > 3)
        throw std::runtime_error("dimension must be 1, 2 or 3, not " +
                                 std::to_string(data.dimension));
    const std::size_t n = data.particle_count();
    for (const Dataset& d : data.datasets) {
        const std::string name = "dataset '" + d.name + "'";
        if (d.name.empty()) throw std::runtime_error("a dataset has no name");
        if (d.columns < 1) throw std::runtime_error(name + " has columns < 1");
        if (d.is_integer() && (d.columns != 1 || !d.values.empty()))
            throw std::runtime_error(name + ": integer datasets have one column and no values");
        const std::size_t have = d.is_integer() ? d.ids.size() : d.values.size();
        const std::size_t want = n * static_cast<std::size_t>(d.columns);
        if (have != want)
            throw std::runtime_error(name + " has " + std::to_string(have) + " values, expected " +
                                     std::to_string(want) + " (" + std::to_string(n) +
                                     " particles x " + std::to_string(d.columns) + ")");
    }
    if (has_dataset(data, "SmoothingLengths") && !has_dataset(data, "SmoothingLength") &&
        !(data.kernel_gamma > 0))
        throw std::runtime_error("SmoothingLengths needs kernel_gamma > 0 (the kernel's H / h) to "
                                 "write yt's SmoothingLength");
}

// ---- reading ---------------------------------------------------------------

Handle open_for_reading(const std::string& path) {
    return Handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "cannot open file");
}

H5T_class_t type_class(hid_t type_id, const std::string& what) {
    Handle type(type_id, H5Tclose, what);
    const H5T_class_t cls = H5Tget_class(type.get());
    if (cls == H5T_NO_CLASS) hdf5_fail(what);
    return cls;
}

std::size_t element_count(hid_t space_id, const std::string& what) {
    Handle space(space_id, H5Sclose, what);
    const hssize_t count = H5Sget_simple_extent_npoints(space.get());
    if (count < 0) hdf5_fail(what);
    return static_cast<std::size_t>(count);
}

// Reads PartType0/<name> whole, converted by HDF5 to double.
std::vector<double> read_numeric_field(const std::string& path, const std::string& name) {
    QuietErrors quiet;
    Handle file = open_for_reading(path);
    Handle set(H5Dopen2(file.get(), ("PartType0/" + name).c_str(), H5P_DEFAULT), H5Dclose,
               "cannot open dataset");
    const H5T_class_t cls = type_class(H5Dget_type(set.get()), "cannot get type");
    if (cls != H5T_INTEGER && cls != H5T_FLOAT) throw std::runtime_error("not a numeric dataset");
    std::vector<double> values(element_count(H5Dget_space(set.get()), "cannot get size"));
    if (!values.empty())
        check(H5Dread(set.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
              "cannot read");
    return values;
}

// Particle ids: unsigned types read as uint64; signed ones as int64, refusing
// negative ids (SWIFT's are unsigned, and the engine keeps them as uint64).
std::vector<std::uint64_t> read_particle_ids(const std::string& path, const std::string& name) {
    QuietErrors quiet;
    Handle file = open_for_reading(path);
    Handle set(H5Dopen2(file.get(), ("PartType0/" + name).c_str(), H5P_DEFAULT), H5Dclose,
               "cannot open dataset");
    Handle type(H5Dget_type(set.get()), H5Tclose, "cannot get type");
    if (H5Tget_class(type.get()) != H5T_INTEGER) throw std::runtime_error("not an integer dataset");
    const bool is_unsigned = H5Tget_sign(type.get()) == H5T_SGN_NONE;
    std::vector<std::uint64_t> ids(element_count(H5Dget_space(set.get()), "cannot get size"));
    if (ids.empty()) return ids;
    if (is_unsigned) {
        check(H5Dread(set.get(), H5T_NATIVE_UINT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, ids.data()),
              "cannot read");
        return ids;
    }
    std::vector<std::int64_t> signed_ids(ids.size());
    check(H5Dread(set.get(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, signed_ids.data()),
          "cannot read");
    for (std::size_t k = 0; k < ids.size(); ++k) {
        if (signed_ids[k] < 0)
            throw std::runtime_error("particle " + std::to_string(k) + " has the negative id " +
                                     std::to_string(signed_ids[k]) + " (ids are unsigned)");
        ids[k] = static_cast<std::uint64_t>(signed_ids[k]);
    }
    return ids;
}

// Runs `read` (of PartType0/<name>), naming the caller, file and dataset on failure.
template <class Read>
auto named_read(const char* caller, const std::string& path, const std::string& name, Read read) {
    try {
        return read(path, name);
    } catch (const std::exception& e) {
        throw std::runtime_error(std::string(caller) + ": " + path + ": dataset PartType0/" + name +
                                 ": " + e.what());
    }
}

double read_first_header_value(const std::string& path, const std::string& attribute) {
    QuietErrors quiet;
    Handle file = open_for_reading(path);
    Handle attr(H5Aopen_by_name(file.get(), "Header", attribute.c_str(), H5P_DEFAULT, H5P_DEFAULT),
                H5Aclose, "cannot open attribute");
    const H5T_class_t cls = type_class(H5Aget_type(attr.get()), "cannot get type");
    if (cls != H5T_INTEGER && cls != H5T_FLOAT) throw std::runtime_error("not numeric");
    std::vector<double> values(element_count(H5Aget_space(attr.get()), "cannot get size"));
    if (values.empty()) throw std::runtime_error("attribute is empty");
    check(H5Aread(attr.get(), H5T_NATIVE_DOUBLE, values.data()), "cannot read");
    return values.front();
}

herr_t collect_name(hid_t, const char* name, const H5L_info_t*, void* out) {
    static_cast<std::vector<std::string>*>(out)->emplace_back(name);
    return 0;
}

Group read_whole_group(const std::string& path, const std::string& name) {
    QuietErrors quiet;
    Handle file = open_for_reading(path);
    Handle group(H5Gopen2(file.get(), name.c_str(), H5P_DEFAULT), H5Gclose, "cannot open group");
    std::vector<std::string> names;
    check(H5Literate(group.get(), H5_INDEX_NAME, H5_ITER_INC, nullptr, collect_name, &names),
          "cannot list group");
    Group out;
    out.name = name;
    for (const std::string& entry : names) {
        const std::string what = "dataset " + name + "/" + entry;
        Handle set(H5Dopen2(group.get(), entry.c_str(), H5P_DEFAULT), H5Dclose,
                   "cannot open " + what);
        Handle type(H5Dget_type(set.get()), H5Tclose, "cannot get type of " + what);
        const H5T_class_t cls = H5Tget_class(type.get());
        if (cls == H5T_STRING) {
            std::string text(H5Tget_size(type.get()), '\0');
            check(H5Dread(set.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, text.data()),
                  "cannot read " + what);
            text.erase(std::find(text.begin(), text.end(), '\0'), text.end());
            out.texts[entry] = text;
            continue;
        }
        Handle space(H5Dget_space(set.get()), H5Sclose, "cannot get shape of " + what);
        std::array<hsize_t, 2> dims{0, 1};
        const int rank = H5Sget_simple_extent_ndims(space.get());
        if (rank < 0 || rank > 2)
            throw std::runtime_error(what + " has rank " + std::to_string(rank));
        H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
        Dataset d;
        d.name = entry;
        d.columns = rank == 2 ? static_cast<int>(dims[1]) : 1;
        const std::size_t count =
            rank == 0 ? 1 : static_cast<std::size_t>(dims[0]) * (rank == 2 ? dims[1] : 1);
        if (cls == H5T_INTEGER) {
            d.ids.resize(count);
            d.unsigned_ids = H5Tget_sign(type.get()) == H5T_SGN_NONE;
            if (count)
                check(H5Dread(set.get(),
                              d.unsigned_ids ? Hdf5Type<std::uint64_t>::memory()
                                             : Hdf5Type<std::int64_t>::memory(),
                              H5S_ALL, H5S_ALL, H5P_DEFAULT, d.ids.data()),
                      "cannot read " + what);
        } else if (cls == H5T_FLOAT) {
            d.values.resize(count);
            if (count)
                check(H5Dread(set.get(), Hdf5Type<double>::memory(), H5S_ALL, H5S_ALL, H5P_DEFAULT,
                              d.values.data()),
                      "cannot read " + what);
        } else {
            throw std::runtime_error(what + " is neither numbers nor text");
        }
        out.datasets.push_back(std::move(d));
    }
    return out;
}

// ---- reading: shapes and attribute arrays (for checking input files) -------

// True when `name` (a path inside the file, e.g. "PartType0/Masses") exists;
// H5Lexists is asked one path component at a time, as it requires.
bool path_exists(hid_t file, const std::string& name) {
    std::size_t end = 0;
    while (end != std::string::npos) {
        end = name.find('/', end + 1);
        const std::string prefix = name.substr(0, end);
        const htri_t exists = H5Lexists(file, prefix.c_str(), H5P_DEFAULT);
        if (exists < 0) hdf5_fail("cannot look up " + prefix);
        if (exists == 0) return false;
    }
    return true;
}

std::optional<std::vector<std::size_t>> dataset_shape(const std::string& path,
                                                      const std::string& name) {
    QuietErrors quiet;
    Handle file = open_for_reading(path);
    const std::string full = "PartType0/" + name;
    if (!path_exists(file.get(), full)) return std::nullopt;
    Handle set(H5Dopen2(file.get(), full.c_str(), H5P_DEFAULT), H5Dclose, "cannot open dataset");
    Handle space(H5Dget_space(set.get()), H5Sclose, "cannot get size");
    const int rank = H5Sget_simple_extent_ndims(space.get());
    if (rank < 0) hdf5_fail("cannot get rank");
    std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
    if (rank > 0 && H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr) < 0)
        hdf5_fail("cannot get shape");
    return std::vector<std::size_t>(dims.begin(), dims.end());
}

std::optional<std::vector<double>>
attribute_values(const std::string& path, const std::string& object, const std::string& attribute) {
    QuietErrors quiet;
    Handle file = open_for_reading(path);
    if (!path_exists(file.get(), object)) return std::nullopt;
    const htri_t exists =
        H5Aexists_by_name(file.get(), object.c_str(), attribute.c_str(), H5P_DEFAULT);
    if (exists < 0) hdf5_fail("cannot look up attribute");
    if (exists == 0) return std::nullopt;
    Handle attr(
        H5Aopen_by_name(file.get(), object.c_str(), attribute.c_str(), H5P_DEFAULT, H5P_DEFAULT),
        H5Aclose, "cannot open attribute");
    const H5T_class_t cls = type_class(H5Aget_type(attr.get()), "cannot get type");
    if (cls != H5T_INTEGER && cls != H5T_FLOAT) throw std::runtime_error("not numeric");
    std::vector<double> values(element_count(H5Aget_space(attr.get()), "cannot get size"));
    if (!values.empty())
        check(H5Aread(attr.get(), H5T_NATIVE_DOUBLE, values.data()), "cannot read");
    return values;
}

// ---- verifying checksums ------------------------------------------------------

// HDF5's reason for a failure, for the corruption report.
std::string hdf5_reason() {
    const std::string reason = innermost_error();
    return reason.empty() ? "HDF5 could not read it" : "HDF5: " + reason;
}

// An identifier opened while verifying: a failure is corruption of `object`.
Handle opened(hid_t id, Handle::Closer closer, const std::string& path, const std::string& object) {
    if (id < 0) throw CorruptFile(path, object, hdf5_reason());
    return Handle(id, closer, "");
}

bool has_fletcher32(hid_t set) {
    Handle dcpl(H5Dget_create_plist(set), H5Pclose, "cannot get the creation list");
    unsigned flags = 0;
    std::size_t count = 0;
    unsigned config = 0;
    const herr_t found = H5Pget_filter_by_id2(dcpl.get(), H5Z_FILTER_FLETCHER32, &flags, &count,
                                              nullptr, 0, nullptr, &config);
    H5Eclear2(H5E_DEFAULT); // "not found" leaves an error on the stack
    return found >= 0;
}

// Reads one dataset whole in its own file type (no conversion), which runs
// the filter pipeline and so the checksum; an empty one has nothing to check.
void verify_dataset(const std::string& path, hid_t file, const std::string& name,
                    ChecksumReport& report) {
    const std::string object = "dataset " + name;
    const Handle set = opened(H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose, path, object);
    const Handle type = opened(H5Dget_type(set.get()), H5Tclose, path, object);
    const Handle space = opened(H5Dget_space(set.get()), H5Sclose, path, object);
    const hssize_t points = H5Sget_simple_extent_npoints(space.get());
    if (points <= 0) return;
    if (!has_fletcher32(set.get())) {
        report.unprotected.push_back(name);
        return;
    }
    std::vector<unsigned char> buffer(static_cast<std::size_t>(points) * H5Tget_size(type.get()));
    if (H5Dread(set.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer.data()) < 0)
        throw CorruptFile(path, object, hdf5_reason());
    ++report.verified;
}

} // namespace

ChecksumReport verify_checksums(const std::string& path) {
    QuietErrors quiet;
    const Handle file = opened(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, path,
                               "the file's metadata");
    std::vector<std::string> links;
    if (H5Lvisit(file.get(), H5_INDEX_NAME, H5_ITER_INC, collect_name, &links) < 0)
        throw CorruptFile(path, "the file's metadata (its groups)", hdf5_reason());
    ChecksumReport report;
    for (const std::string& name : links) {
        const Handle object = opened(H5Oopen(file.get(), name.c_str(), H5P_DEFAULT), H5Oclose, path,
                                     "object " + name);
        if (H5Iget_type(object.get()) == H5I_DATASET)
            verify_dataset(path, file.get(), name, report);
    }
    return report;
}

std::uint32_t hdf5_metadata_checksum(const void* bytes, std::size_t size) {
    // lookup3's mixing of three 32-bit words (Jenkins 2006, public domain).
    auto rot = [](std::uint32_t x, int k) { return (x << k) | (x >> (32 - k)); };
    const auto* k = static_cast<const unsigned char*>(bytes);
    std::uint32_t a = 0xdeadbeefu + static_cast<std::uint32_t>(size);
    std::uint32_t b = a, c = a;
    auto word = [&](std::size_t at, std::size_t count) {
        std::uint32_t w = 0;
        for (std::size_t j = 0; j < count; ++j)
            w += static_cast<std::uint32_t>(k[at + j]) << (8 * j);
        return w;
    };
    while (size > 12) {
        a += word(0, 4);
        b += word(4, 4);
        c += word(8, 4);
        a -= c, a ^= rot(c, 4), c += b;
        b -= a, b ^= rot(a, 6), a += c;
        c -= b, c ^= rot(b, 8), b += a;
        a -= c, a ^= rot(c, 16), c += b;
        b -= a, b ^= rot(a, 19), a += c;
        c -= b, c ^= rot(b, 4), b += a;
        size -= 12;
        k += 12;
    }
    if (size == 0) return c;
    a += word(0, std::min<std::size_t>(size, 4));
    if (size > 4) b += word(4, std::min<std::size_t>(size - 4, 4));
    if (size > 8) c += word(8, size - 8);
    c ^= b, c -= rot(b, 14);
    a ^= c, a -= rot(c, 11);
    b ^= a, b -= rot(a, 25);
    c ^= b, c -= rot(b, 16);
    a ^= c, a -= rot(c, 4);
    b ^= a, b -= rot(a, 14);
    c ^= b, c -= rot(b, 24);
    return c;
}

void write_snapshot(const std::string& path, const SnapshotData& data) {
    try {
        std::vector<unsigned char> image;
        {
            validate(data);
            QuietErrors quiet;
            image = file_image(path, data);
        }
        write_bytes_atomic(path, image.data(), image.size());
    } catch (const WriteError& e) { // names the path already
        throw WriteError(std::string("io::write_snapshot: ") + e.what());
    } catch (const std::exception& e) {
        throw WriteError("io::write_snapshot: " + path + ": " + e.what());
    }
}

std::vector<double> read_dataset(const std::string& path, const std::string& name) {
    return named_read("io::read_dataset", path, name, read_numeric_field);
}

std::vector<std::uint64_t> read_ids(const std::string& path, const std::string& name) {
    return named_read("io::read_ids", path, name, read_particle_ids);
}

double read_header_double(const std::string& path, const std::string& attribute) {
    try {
        return read_first_header_value(path, attribute);
    } catch (const std::exception& e) {
        throw std::runtime_error("io::read_header_double: " + path + ": Header attribute " +
                                 attribute + ": " + e.what());
    }
}

Group read_group(const std::string& path, const std::string& name) {
    try {
        return read_whole_group(path, name);
    } catch (const std::exception& e) {
        throw std::runtime_error("io::read_group: " + path + ": group " + name + ": " + e.what());
    }
}

bool is_hdf5_file(const std::string& path) {
    QuietErrors quiet;
#if H5_VERSION_GE(1, 12, 0)
    return H5Fis_accessible(path.c_str(), H5P_DEFAULT) > 0;
#else
    return H5Fis_hdf5(path.c_str()) > 0;
#endif
}

std::optional<std::vector<std::size_t>> read_dataset_shape(const std::string& path,
                                                           const std::string& name) {
    try {
        return dataset_shape(path, name);
    } catch (const std::exception& e) {
        throw std::runtime_error("io::read_dataset_shape: " + path + ": dataset PartType0/" + name +
                                 ": " + e.what());
    }
}

std::optional<std::vector<double>>
read_attribute(const std::string& path, const std::string& object, const std::string& attribute) {
    try {
        return attribute_values(path, object, attribute);
    } catch (const std::exception& e) {
        throw std::runtime_error("io::read_attribute: " + path + ": " + object + " attribute " +
                                 attribute + ": " + e.what());
    }
}

} // namespace io
