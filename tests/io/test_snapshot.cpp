#include "io/atomic_file.hpp"
#include "io/snapshot.hpp"
#include "support/temp_folder.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {

// A fresh, empty folder per test, removed afterwards.
class SnapshotTest : public ::testing::Test {
protected:
    std::string file(const std::string& name) const { return folder_.file(name); }
    std::size_t entries() const {
        return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir_), {}));
    }

    testing_support::TempFolder folder_{"spmhd_io"};
    const fs::path& dir_ = folder_.path();
};

// Four particles in a 3D box, with every field the driver writes.
io::SnapshotData small_snapshot() {
    io::SnapshotData snap;
    snap.box_size = {1.0, 2.0, 3.0};
    snap.periodic = {true, false, false};
    snap.time = 0.125;
    snap.code_version = "test";
    snap.parameters = {{"Hydro:gamma", "1.4"}};
    snap.hydro_scheme = {{"Kernel function", "quintic"}};
    snap.add("Coordinates", 3, {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.15, 0.25, 0.35});
    snap.add("SmoothingLengths", 1, {0.11, 0.12, 0.13, 0.14});
    snap.add("Densities", 1, {1.0, 2.0, 3.0, 4.0});
    snap.add("InternalEnergies", 1, {2.5, 2.5, 2.5, 2.5});
    snap.add_ids("ParticleIDs", {10, 20, 30, 40});
    snap.kernel_gamma = 2.0;
    return snap;
}

// Enough particles that the snapshot is several hundred kilobytes.
io::SnapshotData large_snapshot() {
    auto snap = small_snapshot();
    const std::size_t n = 20000;
    for (io::Dataset& d : snap.datasets) {
        if (d.is_integer())
            d.ids.assign(n, 7);
        else
            d.values.assign(n * static_cast<std::size_t>(d.columns), 0.5);
    }
    return snap;
}

std::string read_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream out;
    out << in.rdbuf();
    return out.str();
}

// Reads a fixed-length string attribute with the C API, as yt's h5py does.
std::string read_string_attribute(const std::string& path, const char* group, const char* name) {
    const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    const hid_t a = H5Aopen_by_name(f, group, name, H5P_DEFAULT, H5P_DEFAULT);
    const hid_t t = H5Aget_type(a);
    const hid_t s = H5Aget_space(a);
    std::string value(H5Tget_size(t), '\0');
    const bool ok = H5Tget_class(t) == H5T_STRING && H5Tis_variable_str(t) == 0 &&
                    H5Sget_simple_extent_type(s) == H5S_SCALAR && H5Aread(a, t, value.data()) >= 0;
    H5Sclose(s);
    H5Tclose(t);
    H5Aclose(a);
    H5Fclose(f);
    return ok ? value : "<unreadable>";
}

bool is_hard_link(const std::string& path, const char* name) {
    const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    H5L_info_t info{};
    const bool hard = H5Lget_info(f, name, &info, H5P_DEFAULT) >= 0 && info.type == H5L_TYPE_HARD;
    H5Fclose(f);
    return hard;
}

template <typename F>
std::string error_of(F&& f) {
    try {
        f();
    } catch (const std::runtime_error& e) {
        return e.what();
    }
    return "";
}

} // namespace

TEST(SnapshotData, ParticleCount) {
    io::SnapshotData snap;
    EXPECT_EQ(snap.particle_count(), 0u);
    snap.add("Coordinates", 3, std::vector<double>(15, 0.0));
    EXPECT_EQ(snap.particle_count(), 5u);
    io::SnapshotData ids_first;
    ids_first.add_ids("ParticleIDs", {1, 2});
    EXPECT_EQ(ids_first.particle_count(), 2u);
}

TEST_F(SnapshotTest, RoundTrip) {
    const auto snap = small_snapshot();
    const std::string path = file("snap.hdf5");
    io::write_snapshot(path, snap);

    EXPECT_EQ(io::read_dataset(path, "Coordinates"), snap.datasets[0].values);
    EXPECT_EQ(io::read_dataset(path, "Densities"), snap.datasets[2].values);
    EXPECT_EQ(io::read_ids(path, "ParticleIDs"), (std::vector<std::uint64_t>{10, 20, 30, 40}));
    EXPECT_DOUBLE_EQ(io::read_header_double(path, "Time"), 0.125);
    EXPECT_DOUBLE_EQ(io::read_header_double(path, "BoxSize"), 1.0);
    EXPECT_DOUBLE_EQ(io::read_header_double(path, "NumPart_Total"), 4.0);
    EXPECT_DOUBLE_EQ(io::read_header_double(path, "Dimension"), 3.0);
    EXPECT_EQ(entries(), 1u); // no temporary left beside it
}

TEST_F(SnapshotTest, StringsAreFixedLengthScalars) {
    const std::string path = file("snap.hdf5");
    io::write_snapshot(path, small_snapshot());
    EXPECT_EQ(read_string_attribute(path, "Header", "Code"), "SWIFT");
    EXPECT_EQ(read_string_attribute(path, "Code", "Code"), "spmhd");
    EXPECT_EQ(read_string_attribute(path, "Code", "Version"), "test");
    EXPECT_EQ(read_string_attribute(path, "Parameters", "Hydro:gamma"), "1.4");
    EXPECT_EQ(read_string_attribute(path, "HydroScheme", "Kernel function"), "quintic");
    EXPECT_DOUBLE_EQ(io::read_header_double(path, "Scale-factor"), 1.0);
}

TEST_F(SnapshotTest, SingularNamesAreHardLinks) {
    const std::string path = file("snap.hdf5");
    io::write_snapshot(path, small_snapshot());
    for (const auto& [singular, plural] :
         {std::pair{"Density", "Densities"}, std::pair{"InternalEnergy", "InternalEnergies"}}) {
        EXPECT_TRUE(is_hard_link(path, (std::string("PartType0/") + singular).c_str()));
        EXPECT_EQ(io::read_dataset(path, singular), io::read_dataset(path, plural)) << singular;
    }
}

// SmoothingLengths is SWIFT's h = H / gamma_K; SmoothingLength, which yt reads,
// is the support radius H, and HydroScheme carries gamma_K.
TEST_F(SnapshotTest, SmoothingLengthIsSupportRadius) {
    const std::string path = file("snap.hdf5");
    io::write_snapshot(path, small_snapshot()); // kernel_gamma = 2
    EXPECT_EQ(io::read_dataset(path, "SmoothingLengths"),
              (std::vector<double>{0.11, 0.12, 0.13, 0.14}));
    EXPECT_EQ(io::read_dataset(path, "SmoothingLength"),
              (std::vector<double>{0.22, 0.24, 0.26, 0.28}));
    const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    const hid_t a = H5Aopen_by_name(f, "HydroScheme", "Kernel gamma", H5P_DEFAULT, H5P_DEFAULT);
    double gamma = 0;
    EXPECT_GE(H5Aread(a, H5T_NATIVE_DOUBLE, &gamma), 0);
    H5Aclose(a);
    H5Fclose(f);
    EXPECT_EQ(gamma, 2.0);
}

TEST_F(SnapshotTest, SmoothingLengthsWithoutKernelGammaThrow) {
    auto snap = small_snapshot();
    snap.kernel_gamma = 0;
    const std::string path = file("snap.hdf5");
    const std::string message = error_of([&] { io::write_snapshot(path, snap); });
    EXPECT_NE(message.find("kernel_gamma"), std::string::npos) << message;
    EXPECT_EQ(entries(), 0u);
}

TEST_F(SnapshotTest, NoLinkWithoutPluralDataset) {
    io::SnapshotData snap;
    snap.add("Coordinates", 3, {0, 0, 0});
    const std::string path = file("snap.hdf5");
    io::write_snapshot(path, snap);
    EXPECT_THROW(io::read_dataset(path, "Density"), std::runtime_error);
}

TEST_F(SnapshotTest, MismatchedSizeThrowsAndLeavesNoFile) {
    auto snap = small_snapshot();
    snap.add("Pressures", 1, {1.0, 2.0, 3.0}); // one short
    const std::string path = file("snap.hdf5");
    const std::string message = error_of([&] { io::write_snapshot(path, snap); });
    EXPECT_NE(message.find("Pressures"), std::string::npos) << message;
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_FALSE(fs::exists(path));
    EXPECT_EQ(entries(), 0u);
}

TEST_F(SnapshotTest, HdfFailureThrowsAndLeavesNoFile) {
    auto snap = small_snapshot();
    snap.add("Densities", 1, {1.0, 2.0, 3.0, 4.0}); // duplicate name: H5Dcreate fails
    const std::string path = file("snap.hdf5");
    const std::string message = error_of([&] { io::write_snapshot(path, snap); });
    EXPECT_NE(message.find("PartType0/Densities"), std::string::npos) << message;
    EXPECT_EQ(entries(), 0u);
}

TEST_F(SnapshotTest, MissingFolderThrowsNamingFile) {
    const std::string path = file("no/such/folder/snap.hdf5");
    const std::string message = error_of([&] { io::write_snapshot(path, small_snapshot()); });
    EXPECT_NE(message.find(path), std::string::npos) << message;
}

TEST_F(SnapshotTest, OverwritesExistingSnapshot) {
    const std::string path = file("snap.hdf5");
    io::write_snapshot(path, small_snapshot());
    auto later = small_snapshot();
    later.time = 0.5;
    io::write_snapshot(path, later);
    EXPECT_DOUBLE_EQ(io::read_header_double(path, "Time"), 0.5);
    EXPECT_EQ(entries(), 1u);
}

TEST_F(SnapshotTest, ReadErrorsNameFileAndDataset) {
    const std::string path = file("snap.hdf5");
    io::write_snapshot(path, small_snapshot());
    std::string message = error_of([&] { io::read_dataset(path, "Nope"); });
    EXPECT_NE(message.find("PartType0/Nope"), std::string::npos) << message;
    EXPECT_NE(message.find(path), std::string::npos) << message;
    message = error_of([&] { io::read_ids(path, "Densities"); });
    EXPECT_NE(message.find("Densities"), std::string::npos) << message;
    message = error_of([&] { io::read_header_double(path, "Code"); });
    EXPECT_NE(message.find("Code"), std::string::npos) << message;
    message = error_of([&] { io::read_dataset(file("absent.hdf5"), "Densities"); });
    EXPECT_NE(message.find("absent.hdf5"), std::string::npos) << message;
}

TEST_F(SnapshotTest, WriteTextAtomicReplaces) {
    const std::string path = file("summary.json");
    io::write_text_atomic(path, "first, and longer\n");
    EXPECT_EQ(read_text(path), "first, and longer\n");
    io::write_text_atomic(path, "second\n");
    EXPECT_EQ(read_text(path), "second\n");
    EXPECT_EQ(entries(), 1u);
}

TEST_F(SnapshotTest, WriteTextAtomicThrowsNamingPath) {
    const std::string path = file("missing/summary.json");
    const std::string message = error_of([&] { io::write_text_atomic(path, "x"); });
    EXPECT_NE(message.find("missing/summary.json"), std::string::npos) << message;
}

// A forked child with a 64 KiB file-size limit (RLIMIT_FSIZE, SIGXFSZ ignored)
// writes a large snapshot and a large text file: each write fails with EFBIG,
// which must come back as an io::WriteError naming the path and the reason,
// with no temporary left; and HDF5 must still work afterwards, and shut down
// at exit without crashing. The child reports by its exit status.
TEST_F(SnapshotTest, FileSizeLimitThrowsCleanly) {
    const std::string snap_path = file("snap.hdf5");
    const std::string text_path = file("big.txt");
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        std::signal(SIGXFSZ, SIG_IGN);
        rlimit limit{};
        ::getrlimit(RLIMIT_FSIZE, &limit);
        const rlim_t hard = limit.rlim_cur;
        limit.rlim_cur = 64 * 1024;
        if (::setrlimit(RLIMIT_FSIZE, &limit) != 0) ::_exit(10);
        const std::string reason = std::strerror(EFBIG);
        auto fails_cleanly = [&](const std::string& message, const std::string& path) {
            return message.find(path) != std::string::npos &&
                   message.find(reason) != std::string::npos;
        };
        std::string message = error_of([&] { io::write_snapshot(snap_path, large_snapshot()); });
        if (!fails_cleanly(message, snap_path)) {
            std::fprintf(stderr, "snapshot: '%s'\n", message.c_str());
            ::_exit(11);
        }
        message = error_of([&] { io::write_text_atomic(text_path, std::string(200000, 'x')); });
        if (!fails_cleanly(message, text_path)) {
            std::fprintf(stderr, "text: '%s'\n", message.c_str());
            ::_exit(12);
        }
        if (fs::exists(snap_path) || fs::exists(text_path) ||
            fs::exists(io::temporary_path_for(snap_path)) ||
            fs::exists(io::temporary_path_for(text_path)))
            ::_exit(13);
        limit.rlim_cur = hard;
        if (::setrlimit(RLIMIT_FSIZE, &limit) != 0) ::_exit(14);
        io::write_snapshot(snap_path, large_snapshot()); // HDF5 is still usable
        if (io::read_ids(snap_path, "ParticleIDs").size() != 20000) ::_exit(15);
        std::exit(0); // runs HDF5's exit clean-up, where a half-closed file crashes
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFEXITED(status)) << "child killed by signal " << WTERMSIG(status);
    EXPECT_EQ(WEXITSTATUS(status), 0);
    EXPECT_EQ(entries(), 1u); // the snapshot written after the limit was lifted
}

// Permissions do not stop root, so this checks nothing there.
TEST_F(SnapshotTest, ReadOnlyFolderThrowsNamingPath) {
    if (::geteuid() == 0) GTEST_SKIP() << "root ignores folder permissions";
    const fs::path folder = dir_ / "read-only";
    fs::create_directories(folder);
    fs::permissions(folder, fs::perms::owner_read | fs::perms::owner_exec);
    const std::string path = (folder / "snap.hdf5").string();
    std::string message = error_of([&] { io::write_snapshot(path, small_snapshot()); });
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find(std::strerror(EACCES)), std::string::npos) << message;
    message = error_of([&] { io::write_text_atomic((folder / "a.txt").string(), "x"); });
    EXPECT_NE(message.find(std::strerror(EACCES)), std::string::npos) << message;
    fs::permissions(folder, fs::perms::owner_all);
}

TEST(AtomicFile, TemporaryPathIsInSameFolder) {
    const std::string tmp = io::temporary_path_for("/a/b/c.hdf5");
    EXPECT_EQ(fs::path(tmp).parent_path(), fs::path("/a/b"));
    EXPECT_NE(tmp, "/a/b/c.hdf5");
}

// ---- checksums (issue 28) ----------------------------------------------------

namespace {
// The byte offset of a dataset's (single) chunk, from HDF5 itself.
haddr_t chunk_offset(const std::string& path, const std::string& dataset) {
    const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    const hid_t set = H5Dopen2(file, dataset.c_str(), H5P_DEFAULT);
    const hid_t space = H5Dget_space(set);
    hsize_t offset[2] = {0, 0};
    unsigned mask = 0;
    haddr_t address = HADDR_UNDEF;
    hsize_t size = 0;
    H5Dget_chunk_info(set, space, 0, offset, &mask, &address, &size);
    H5Sclose(space);
    H5Dclose(set);
    H5Fclose(file);
    return address;
}

void flip_byte(const std::string& path, std::size_t offset) {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekg(static_cast<std::streamoff>(offset));
    char c = 0;
    f.get(c);
    f.seekp(static_cast<std::streamoff>(offset));
    f.put(static_cast<char>(c ^ 0x04));
}
} // namespace

TEST_F(SnapshotTest, EveryDatasetCarriesAChecksumThatVerifies) {
    auto snap = small_snapshot();
    io::Group g;
    g.name = "Checkpoint";
    g.datasets.push_back({"time", 1, {0.5}});
    g.texts["config"] = "n = 4";
    snap.groups.push_back(g);
    const std::string path = file("snap.hdf5");
    io::write_snapshot(path, snap);
    const auto report = io::verify_checksums(path);
    // 5 particle datasets + yt's SmoothingLength + 2 in the group (hard links are one object,
    // visited under each name).
    EXPECT_GE(report.verified, 8u);
    EXPECT_TRUE(report.unprotected.empty());
}

TEST_F(SnapshotTest, AFlippedByteInADatasetIsFoundAndNamed) {
    for (const std::string dataset :
         {"PartType0/Coordinates", "PartType0/ParticleIDs", "Checkpoint/config"}) {
        auto snap = small_snapshot();
        io::Group g;
        g.name = "Checkpoint";
        g.texts["config"] = "n = 4";
        snap.groups.push_back(g);
        const std::string path = file("flip.hdf5");
        io::write_snapshot(path, snap);
        flip_byte(path, chunk_offset(path, dataset) + 2);
        try {
            io::verify_checksums(path);
            ADD_FAILURE() << "a flipped byte in " << dataset << " was not found";
        } catch (const io::CorruptFile& e) {
            EXPECT_EQ(e.object, "dataset " + dataset);
            EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
        }
    }
}

TEST_F(SnapshotTest, AFlippedByteInMetadataIsFound) {
    const std::string path = file("meta.hdf5");
    io::write_snapshot(path, small_snapshot());
    const auto size = fs::file_size(path);
    // Every byte of the first object header after the superblock (the root group's).
    for (std::size_t offset = 48; offset < 64 && offset < size; ++offset) {
        io::write_snapshot(path, small_snapshot());
        flip_byte(path, offset);
        EXPECT_THROW(io::verify_checksums(path), io::CorruptFile) << "byte " << offset;
    }
    // An attribute's value, where nothing but the object header's checksum
    // would notice: "quintic" read back as "quintac" is still a valid string.
    io::write_snapshot(path, small_snapshot());
    std::ifstream in(path, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), {});
    in.close();
    const auto at = bytes.find("quintic");
    ASSERT_NE(at, std::string::npos);
    flip_byte(path, at + 5);
    EXPECT_THROW(io::verify_checksums(path), io::CorruptFile);
}

TEST_F(SnapshotTest, SuperblockChecksumMatchesHdf5s) {
    // A file HDF5 writes to disk itself carries a correct superblock checksum;
    // ours must reproduce it (it repairs the one H5Fget_file_image leaves stale).
    const std::string path = file("disk.hdf5");
    const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    H5Pset_libver_bounds(fapl, H5F_LIBVER_V110, H5F_LIBVER_V110);
    const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
    H5Gclose(H5Gcreate2(f, "g", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    H5Fclose(f);
    H5Pclose(fapl);
    std::ifstream in(path, std::ios::binary);
    std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), {});
    ASSERT_GE(bytes.size(), 48u);
    ASSERT_EQ(bytes[8], 3); // superblock version 3
    const std::uint32_t stored =
        bytes[44] | bytes[45] << 8 | bytes[46] << 16 | static_cast<std::uint32_t>(bytes[47]) << 24;
    EXPECT_EQ(io::hdf5_metadata_checksum(bytes.data(), 44), stored);
    EXPECT_NE(io::hdf5_metadata_checksum(bytes.data(), 43), stored);
    // And the files we write open in HDF5 (the image's checksum is right).
    const std::string ours = file("ours.hdf5");
    io::write_snapshot(ours, small_snapshot());
    EXPECT_TRUE(io::is_hdf5_file(ours));
    EXPECT_EQ(io::read_dataset(ours, "Densities"), (std::vector<double>{1, 2, 3, 4}));
}

TEST_F(SnapshotTest, ParticleIdsAreUnsignedFromTwoToTheSixtyThreeUp) {
    const std::uint64_t top = std::uint64_t{1} << 63;
    io::SnapshotData snap;
    snap.add("Coordinates", 3, std::vector<double>(6, 0.5));
    snap.add_particle_ids("ParticleIDs", {top, top + 1});
    const std::string path = file("ids.hdf5");
    io::write_snapshot(path, snap);
    EXPECT_EQ(io::read_ids(path, "ParticleIDs"), (std::vector<std::uint64_t>{top, top + 1}));
    // Signed ids read back as they are; negative ones are refused, naming the particle.
    io::SnapshotData signed_ids;
    signed_ids.add("Coordinates", 3, std::vector<double>(6, 0.5));
    signed_ids.add_ids("ParticleIDs", {7, -3});
    io::write_snapshot(path, signed_ids);
    try {
        io::read_ids(path, "ParticleIDs");
        ADD_FAILURE() << "a negative id was read";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("particle 1 has the negative id -3"),
                  std::string::npos)
            << e.what();
    }
}

TEST_F(SnapshotTest, DatasetsCarrySwiftUnitAttributes) {
    io::SnapshotData snap;
    snap.add("Coordinates", 3, std::vector<double>(6, 0.5),
             io::Units{.length = 1, .description = "Positions"});
    snap.add("MagneticFluxDensities", 3, std::vector<double>(6, 0.5),
             io::Units{.mass = 0.5, .length = -0.5, .time = -1, .description = "B"});
    const std::string path = file("units.hdf5");
    io::write_snapshot(path, snap);
    const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    auto exponent = [&](const char* dataset, const char* name) {
        const hid_t a = H5Aopen_by_name(f, dataset, name, H5P_DEFAULT, H5P_DEFAULT);
        float value = -99;
        H5Aread(a, H5T_NATIVE_FLOAT, &value);
        H5Aclose(a);
        return value;
    };
    EXPECT_EQ(exponent("PartType0/Coordinates", "U_L exponent"), 1.0f);
    EXPECT_EQ(exponent("PartType0/Coordinates", "U_t exponent"), 0.0f);
    EXPECT_EQ(exponent("PartType0/MagneticFluxDensities", "U_M exponent"), 0.5f);
    EXPECT_EQ(exponent("PartType0/MagneticFluxDensities", "U_L exponent"), -0.5f);
    EXPECT_EQ(exponent("PartType0/MagneticFluxDensities", "U_t exponent"), -1.0f);
    EXPECT_EQ(exponent("PartType0/MagneticFluxDensities", "U_I exponent"), 0.0f);
    H5Fclose(f);
}
