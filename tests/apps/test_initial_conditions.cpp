// sph-run's reader (apps/run/initial_conditions.hpp) and the io functions it
// adds: dataset shapes, attribute arrays, duplicate positions by sorting.
#include "apps/run/initial_conditions.hpp"
#include "io/snapshot.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace {

using engine::Field;

std::string temp_file(const std::string& name) {
    const auto dir = std::filesystem::temp_directory_path() / "spmhd_test_initial_conditions";
    std::filesystem::create_directories(dir);
    return (dir / name).string();
}

// A 2D periodic box of 4 x 4 particles, as apps::write_snapshot lays it out.
std::string write_lattice(const std::string& name, bool with_h = true) {
    io::SnapshotData snap;
    snap.dimension = 2;
    snap.box_size = {2.0, 1.0, 1.0};
    snap.periodic = {true, true, false};
    snap.kernel_gamma = 1.778002; // the 2D cubic spline's H / (2 sigma) (Dehnen & Aly 2012)
    const std::size_t n = 16;
    std::vector<double> x(3 * n, 0.0), v(3 * n, 0.0), m(n, 0.125), h(n, 0.3), u(n, 1.5);
    for (std::size_t i = 0; i < n; ++i) {
        x[3 * i] = 0.5 * static_cast<double>(i % 4) + 0.25;
        x[3 * i + 1] = 0.25 * static_cast<double>(i / 4) + 0.125;
        v[3 * i] = 0.01 * static_cast<double>(i);
    }
    snap.add("Coordinates", 3, x);
    snap.add("Velocities", 3, v);
    snap.add("Masses", 1, m);
    if (with_h) snap.add("SmoothingLengths", 1, h);
    snap.add("InternalEnergies", 1, u);
    std::vector<std::int64_t> ids(n);
    for (std::size_t i = 0; i < n; ++i)
        ids[i] = static_cast<std::int64_t>(100 + i);
    snap.add_ids("ParticleIDs", ids);
    const std::string path = temp_file(name);
    io::write_snapshot(path, snap);
    return path;
}

TEST(SnapshotReading, ShapesAndAttributeArrays) {
    const std::string path = write_lattice("shapes.hdf5");
    EXPECT_TRUE(io::is_hdf5_file(path));
    EXPECT_FALSE(io::is_hdf5_file(path + ".missing"));
    EXPECT_EQ(io::read_dataset_shape(path, "Coordinates"), (std::vector<std::size_t>{16, 3}));
    EXPECT_EQ(io::read_dataset_shape(path, "Masses"), (std::vector<std::size_t>{16}));
    EXPECT_FALSE(io::read_dataset_shape(path, "MagneticFluxDensities").has_value());
    EXPECT_EQ(io::read_attribute(path, "Header", "BoxSize"), (std::vector<double>{2.0, 1.0, 1.0}));
    EXPECT_EQ(io::read_attribute(path, "RuntimePars", "PeriodicBoundariesOn"),
              (std::vector<double>{1.0}));
    EXPECT_FALSE(io::read_attribute(path, "Header", "NoSuchAttribute").has_value());
    EXPECT_FALSE(io::read_attribute(path, "NoSuchGroup", "BoxSize").has_value());
    EXPECT_THROW(io::read_dataset_shape(path + ".missing", "Masses"), std::runtime_error);
}

TEST(InitialConditions, ReadsASnapshotIntoTheEngineStore) {
    const std::string path = write_lattice("lattice.hdf5");
    const auto header = apps::run::read_ics_header(path, {});
    EXPECT_EQ(header.dimension, 2);
    EXPECT_EQ(header.particles, 16u);
    EXPECT_TRUE(header.periodic);
    EXPECT_TRUE(header.has_smoothing_lengths);
    const auto ics = apps::run::read_initial_conditions<2>(header, {}, 1.2);
    EXPECT_EQ(ics.box.lo[0], 0.0);
    EXPECT_EQ(ics.box.hi[0], 2.0);
    EXPECT_EQ(ics.box.hi[1], 1.0);
    EXPECT_TRUE(ics.box.periodic[1]);
    const auto& p = ics.particles;
    ASSERT_EQ(p.size(), 16u);
    EXPECT_EQ(p.velocity_components(), 2);
    EXPECT_DOUBLE_EQ(p.col(Field::position, 0)[5], 0.75);
    EXPECT_DOUBLE_EQ(p.col(Field::position, 1)[5], 0.375);
    EXPECT_DOUBLE_EQ(p.col(Field::velocity, 0)[5], 0.05);
    // SWIFT's h = H / gamma_K in the file; the engine's cubic h = H / 2.
    EXPECT_NEAR(p.col(Field::smoothing_length)[5], 0.3 * 1.778002 / 2, 1e-6);
    EXPECT_DOUBLE_EQ(p.col(Field::internal_energy)[5], 1.5);
    EXPECT_EQ(p.ids()[5], 105);
    EXPECT_TRUE(ics.smoothing_lengths_from_file);
}

TEST(InitialConditions, GuessesSmoothingLengthsFromTheLocalDensity) {
    const std::string path = write_lattice("no_h.hdf5", false);
    const auto header = apps::run::read_ics_header(path, {});
    EXPECT_FALSE(header.has_smoothing_lengths);
    const auto ics = apps::run::read_initial_conditions<2>(header, {}, 1.2);
    EXPECT_FALSE(ics.smoothing_lengths_from_file);
    // A uniform lattice: rho_guess = 1 (2 x 1 cells of 8 particles), m / rho = 1/8.
    EXPECT_DOUBLE_EQ(ics.particles.col(Field::smoothing_length)[0], 1.2 * std::sqrt(0.125));
}

TEST(InitialConditions, RefusesWhatTheSceneNeedsAndTheFileLacks) {
    const std::string path = write_lattice("hydro.hdf5");
    const auto header = apps::run::read_ics_header(path, {});
    apps::run::IcsRequest mhd;
    mhd.mhd = true;
    try {
        (void)apps::run::read_initial_conditions<2>(header, mhd, 1.2);
        FAIL() << "no MagneticFluxDensities accepted for MHD";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("PartType0/MagneticFluxDensities is missing"),
                  std::string::npos)
            << e.what();
        EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
    EXPECT_THROW(apps::run::read_ics_header(path + ".missing", {}), std::invalid_argument);
}

TEST(InitialConditions, FirstDuplicatePositionBySorting) {
    // Rows 1 and 4 coincide, as do 2 and 3; the pair with the lower first index wins.
    const std::vector<double> x{0, 0, 0, 1, 2, 0, 3, 3, 0, 3, 3, 0, 1, 2, 0};
    const auto dup = apps::run::first_duplicate_position(x, 3);
    ASSERT_TRUE(dup.has_value());
    EXPECT_EQ(dup->first, 1u);
    EXPECT_EQ(dup->second, 4u);
    EXPECT_FALSE(apps::run::first_duplicate_position({0, 0, 0, 0, 0, 1}, 3).has_value());
    EXPECT_FALSE(apps::run::first_duplicate_position({}, 3).has_value());
}

} // namespace
