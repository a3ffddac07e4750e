// Writes a small 3D SWIFT-layout snapshot for the yt check:
//   make_test_snapshot OUT.hdf5 N
// N particles on a cubic lattice in the periodic unit box, uniform density 1
// (N a cube: 512, 4096, ...; otherwise the last layer is partly filled).
#include "io/snapshot.hpp"
#include "physics/kernels.hpp"

#include <cmath>
#include <cstdio>
#include <exception>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

io::SnapshotData lattice_snapshot(std::size_t n) {
    const auto side = static_cast<std::size_t>(std::ceil(std::cbrt(static_cast<double>(n))));
    const double dx = 1.0 / static_cast<double>(side);
    // The engine's cubic-spline h = 1.2 dx (support radius H = 2h), written in
    // SWIFT's convention h_swift = H / gamma_K; yt's SmoothingLength gets H.
    const physics::AnyKernel kernel = physics::CubicSpline{};
    const double gamma = physics::kernel_gamma(kernel, 3);
    const double support = physics::kernel_radius(kernel) * 1.2 * dx;
    std::vector<double> xyz, vel, mass(n, 1.0 / static_cast<double>(n)), h(n, support / gamma);
    std::vector<double> rho(n, 1.0), u(n, 1.5), alpha(n, 0.1);
    std::vector<double> pressure(n, (5.0 / 3.0 - 1.0) * 1.0 * 1.5);
    std::vector<std::int64_t> ids;
    for (std::size_t i = 0; i < n; ++i) {
        const std::size_t c[3] = {i % side, (i / side) % side, i / (side * side)};
        for (std::size_t k : c)
            xyz.push_back((static_cast<double>(k) + 0.5) * dx);
        // A gentle shear so that velocities are not all zero.
        vel.insert(vel.end(), {0.1 * std::sin(2 * std::numbers::pi * xyz[3 * i + 1]), 0.0, 0.0});
        ids.push_back(static_cast<std::int64_t>(i) + 1);
    }

    io::SnapshotData snap;
    snap.dimension = 3;
    snap.box_size = {1, 1, 1};
    snap.periodic = {true, true, true};
    snap.time = 0.25;
    snap.run_name = "make_test_snapshot";
    snap.code_version = "test";
    snap.parameters = {{"Hydro:gamma", "1.6666666666666667"}, {"Scene:name", "lattice"}};
    snap.hydro_scheme = {{"Kernel function", "cubic spline"}, {"Kernel eta", "1.2"}};
    snap.add("Coordinates", 3, std::move(xyz));
    snap.add("Velocities", 3, std::move(vel));
    snap.add("Masses", 1, std::move(mass));
    snap.add("SmoothingLengths", 1, std::move(h));
    snap.kernel_gamma = gamma;
    snap.add("Densities", 1, std::move(rho));
    snap.add("InternalEnergies", 1, std::move(u));
    snap.add("Pressures", 1, std::move(pressure));
    snap.add_ids("ParticleIDs", std::move(ids));
    snap.add("ViscosityParameters", 1, std::move(alpha));
    return snap;
}

} // namespace

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: %s OUT.hdf5 N\n", argv[0]);
        return 2;
    }
    try {
        const long n = std::stol(argv[2]);
        if (n < 1) throw std::invalid_argument("N must be positive");
        io::write_snapshot(argv[1], lattice_snapshot(static_cast<std::size_t>(n)));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "make_test_snapshot: %s\n", e.what());
        return 1;
    }
    return 0;
}
