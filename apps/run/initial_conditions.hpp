// Initial conditions for sph-run: an HDF5 file in the snapshot layout this
// engine writes (io/snapshot.hpp, SWIFT's layout), so that any app's snapshot
// is a valid input.
//
//   const auto header = apps::run::read_ics_header("ics.hdf5", {});
//   auto ics = apps::run::read_initial_conditions<2>("ics.hdf5", header, request, hfact);
//   engine::Simulation<2> sim(scene_with(ics.box), std::move(ics.particles));
//
// Everything is checked before anything runs: every problem throws
// std::invalid_argument (exit code 2 in app_main) naming the file, the dataset
// and the first bad particle index.
//
// What is read:
//   Header/Dimension                 1, 2 or 3
//   Header/BoxSize                   3 lengths; the box is [0, BoxSize) since
//                                    Coordinates are relative to the box corner
//   RuntimePars/PeriodicBoundariesOn 0 or 1 (all axes), unless --periodic says
//   PartType0/Coordinates            N x 3 (the axes past Dimension must be 0)
//   PartType0/Velocities             N x 3 (past Dimension 0, unless MHD)
//   PartType0/Masses                 N, positive
//   PartType0/SmoothingLengths       N, positive; optional (guessed if absent)
//   PartType0/InternalEnergies       N, positive; adiabatic scenes only
//   PartType0/MagneticFluxDensities  N x 3; MHD scenes only
//   PartType0/ParticleIDs            N integers, distinct; optional
#pragma once

#include "engine/neighbours.hpp"
#include "engine/particles.hpp"
#include "physics/kernels.hpp"

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace apps::run {

// What the scene needs from the file.
struct IcsRequest {
    bool adiabatic = true;          // InternalEnergies required
    bool mhd = false;               // MagneticFluxDensities required
    std::optional<bool> periodic{}; // overrides RuntimePars/PeriodicBoundariesOn
    physics::AnyKernel kernel = physics::kernel_from_name("cubic"); // the run's kernel
};

struct IcsHeader {
    std::string path;
    int dimension = 3;
    std::array<double, 3> box_size{};
    bool periodic = false;
    std::size_t particles = 0;
    bool has_smoothing_lengths = false;
    bool has_magnetic_field = false;
};

// Checks that the file exists and is HDF5, and reads the header and the
// particle count (rows of Coordinates).
IcsHeader read_ics_header(const std::string& path, const IcsRequest& request);

template <int Dim>
struct InitialConditions {
    engine::Box<Dim> box;
    engine::Particles<Dim> particles;
    bool smoothing_lengths_from_file = false;
};

// Reads and checks every dataset; particles without SmoothingLengths get the
// guess h = hfact (V / N)^(1/d), which the engine's density iteration corrects.
template <int Dim>
InitialConditions<Dim> read_initial_conditions(const IcsHeader& header, const IcsRequest& request,
                                               double hfact);

// The one place a file's smoothing length becomes the engine's h. Files hold
// SWIFT's SmoothingLengths, h_SWIFT = 2 sigma = H / gamma_K (what this
// engine's snapshots write too, README "Snapshot conventions"): the same
// resolution in the run's kernel is H = gamma_K h_SWIFT, and the engine's h
// is H / kernel_radius.
inline double engine_h_from_file(double h_file, const physics::AnyKernel& kernel, int dim) {
    return h_file * physics::kernel_gamma(kernel, dim) / physics::kernel_radius(kernel);
}

// The first two particles (lower index first) at exactly the same position,
// found by sorting: x holds n rows of `columns` coordinates.
std::optional<std::pair<std::size_t, std::size_t>>
first_duplicate_position(const std::vector<double>& x, std::size_t columns);

} // namespace apps::run
