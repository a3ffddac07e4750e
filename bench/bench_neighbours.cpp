// Neighbour rebuild benchmark: wall time of each phase of a rebuild (Morton
// sort, column permutation, tree, queries, list merge, block halos) per
// particle, on a jittered 3D periodic lattice carrying the columns of the MHD
// turbulence scene, for each size and thread count.
//
// The same lists from the KD-tree search the engine used before (nanoflann,
// periodic images, transposition) are timed beside it, and must be equal.
//
//   bench_neighbours --sizes 32,64 --threads 1,2 --repeats 5
//   bench_neighbours --snapshot out/turbulence/snapshot_0010.hdf5   # a real 3D periodic state
#include "engine/neighbour_maintenance.hpp"
#include "io/snapshot.hpp"
#include "support/reference_neighbours.hpp"

#include <CLI/CLI.hpp>
#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>

namespace {

using engine::Field;

// Roughly the columns a 3D MHD turbulence scene holds (the permutation moves all).
engine::Particles<3> jittered_lattice(int n, double hfact, std::uint64_t seed) {
    const std::size_t N = static_cast<std::size_t>(n) * n * n;
    engine::FieldSet fields;
    for (Field f : {Field::position, Field::velocity, Field::velocity_half, Field::velocity_pred,
                    Field::acceleration, Field::mass, Field::smoothing_length, Field::density,
                    Field::omega, Field::B_over_rho, Field::B_over_rho_half, Field::B_over_rho_pred,
                    Field::dBrho_dt, Field::B, Field::psi_ch, Field::alpha_B, Field::alpha_visc})
        fields.set(f);
    engine::Particles<3> p(N, fields);
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> jitter(-0.4, 0.4);
    const double dx = 1.0 / n;
    std::size_t i = 0;
    for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b)
            for (int c = 0; c < n; ++c, ++i) {
                const int ijk[3] = {a, b, c};
                for (int d = 0; d < 3; ++d)
                    p.col(Field::position, d)[i] = (ijk[d] + 0.5 + jitter(rng)) * dx;
                p.col(Field::smoothing_length)[i] = hfact * dx;
            }
    // Shuffle the store so that the first rebuild sorts from scratch.
    std::vector<std::uint32_t> order(N);
    for (std::size_t k = 0; k < N; ++k)
        order[k] = static_cast<std::uint32_t>(k);
    std::shuffle(order.begin(), order.end(), rng);
    p.permute(order);
    return p;
}

// Positions and h of a 3D snapshot of this engine (cubic kernel: h = H / 2),
// shifted into its periodic box [0, BoxSize).
engine::Particles<3> from_snapshot(const std::string& path) {
    const auto x = io::read_dataset(path, "Coordinates");
    const auto support = io::read_dataset(path, "SmoothingLength");
    const std::size_t n = support.size();
    if (x.size() != 3 * n)
        throw std::runtime_error(path + ": PartType0/Coordinates is not n x 3 for " +
                                 std::to_string(n) + " particles (a 3D snapshot is needed)");
    engine::Particles<3> p(n, {Field::position, Field::velocity, Field::mass,
                               Field::smoothing_length, Field::density, Field::B});
    for (std::size_t i = 0; i < n; ++i) {
        for (int d = 0; d < 3; ++d)
            p.col(Field::position, d)[i] = x[3 * i + static_cast<std::size_t>(d)];
        p.col(Field::smoothing_length)[i] = 0.5 * support[i];
    }
    return p;
}

} // namespace

int main(int argc, char** argv) {
    CLI::App app{
        "bench_neighbours: wall microseconds per particle of each neighbour rebuild phase"};
    std::vector<int> sizes = {32, 64}, thread_counts = {1, 2};
    int repeats = 5;
    double skin = 0.3; // the engine default
    app.add_option("--sizes", sizes, "lattice sizes n (n^3 particles)")->delimiter(',');
    app.add_option("--threads", thread_counts, "thread counts")->delimiter(',');
    app.add_option("--repeats", repeats, "timed rebuilds per case (median reported)")
        ->check(CLI::PositiveNumber);
    app.add_option("--skin", skin, "relative skin of the search radius")
        ->check(CLI::NonNegativeNumber);
    std::string snapshot;
    app.add_option("--snapshot", snapshot,
                   "time a 3D periodic snapshot's particles (box [0, BoxSize)) instead of lattices")
        ->check(CLI::ExistingFile);
    bool no_kdtree = false;
    app.add_flag("--no-kdtree", no_kdtree,
                 "skip the KD-tree reference and its check that the lists agree (for profiling)");
    CLI11_PARSE(app, argc, argv);

    std::printf("%-5s %-3s %-8s %8s %8s %8s %8s %8s %8s %8s %8s  %s\n", "n", "thr", "what", "total",
                "sort", "permute", "tree", "query", "merge", "halos", "other",
                "pairs/particle, particles/leaf");
    if (!snapshot.empty()) sizes = {0}; // one case: the snapshot
    for (int n : sizes)
        for (int threads : thread_counts) {
            tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                                      static_cast<std::size_t>(threads));
            auto p = snapshot.empty() ? jittered_lattice(n, 1.2, 42) : from_snapshot(snapshot);
            const double L = snapshot.empty() ? 1.0 : io::read_header_double(snapshot, "BoxSize");
            const engine::Box<3> box{{0, 0, 0}, {L, L, L}, {true, true, true}};
            engine::NeighbourMaintenance<3> nm(box, 2.0, skin,
                                               std::clamp<std::size_t>(p.size() / 128, 64, 2048));
            nm.rebuild(p); // first sort from a shuffled store is not what a run sees
            std::vector<engine::RebuildProfile> runs;
            std::vector<double> walls;
            for (int r = 0; r < repeats; ++r) {
                const auto t0 = std::chrono::steady_clock::now();
                nm.rebuild(p);
                walls.push_back(
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
                runs.push_back(nm.last_profile());
            }
            // The median rebuild by wall time, with its own phases.
            std::vector<int> idx(runs.size());
            for (std::size_t k = 0; k < idx.size(); ++k)
                idx[k] = static_cast<int>(k);
            std::sort(idx.begin(), idx.end(), [&](int a, int b) { return walls[a] < walls[b]; });
            const int m = idx[idx.size() / 2];
            const auto& q = runs[m];
            const double per = 1e6 / static_cast<double>(p.size());
            // The KD-tree reference on the same sorted positions and radii.
            if (!no_kdtree) {
                std::array<const double*, 3> xb;
                for (int d = 0; d < 3; ++d)
                    xb[d] = nm.build_positions()[d].data();
                std::vector<double> kd_walls;
                engine::SearchProfile kd_phases;
                engine::NeighbourLists kd;
                for (int r = 0; r < repeats; ++r) {
                    const auto t0 = std::chrono::steady_clock::now();
                    engine::SearchProfile ph;
                    kd = testing_support::kdtree_neighbours<3>(box, xb, nm.search_radii().data(),
                                                               p.size(), &ph);
                    kd_walls.push_back(
                        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
                            .count());
                    if (kd_walls.size() == 1 ||
                        kd_walls.back() <= *std::min_element(kd_walls.begin(), kd_walls.end()))
                        kd_phases = ph;
                }
                if (kd.index != nm.lists().index || kd.offset != nm.lists().offset) {
                    std::fprintf(stderr,
                                 "error: the chunk-tree and KD-tree lists differ at n = %d\n", n);
                    return 1;
                }
                std::sort(kd_walls.begin(), kd_walls.end());
                std::printf("%-5d %-3d %-8s %8.3f %8s %8s %8.3f %8.3f %8.3f\n", n, threads,
                            "kdtree", kd_walls[kd_walls.size() / 2] * per, "-", "-",
                            kd_phases.tree * per, kd_phases.query * per, kd_phases.merge * per);
            }
            std::printf(
                "%-5d %-3d %-8s %8.3f %8.3f %8.3f %8.3f %8.3f %8.3f %8.3f %8.3f  %.1f, %.1f\n", n,
                threads, "rebuild", walls[m] * per, q.sort * per, q.permute * per,
                q.search_phases.tree * per, q.search_phases.query * per,
                q.search_phases.merge * per, q.halos * per, (walls[m] - q.total()) * per,
                static_cast<double>(nm.lists().total()) / static_cast<double>(p.size()),
                static_cast<double>(p.size()) / static_cast<double>(q.search_phases.leaves));
            std::fflush(stdout);
        }
    std::printf("(wall microseconds per particle, median of %d; 'rebuild' is the engine's whole\n"
                " rebuild with the chunk tree, 'kdtree' the search alone with the old KD-tree)\n",
                repeats);
    return 0;
}
