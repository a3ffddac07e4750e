// What a substep of individual timesteps costs against its share of active
// particles, graph against barrier mode: the 3D Sedov blast (apps/sedov) with
// individual steps, run twice side by side, one step each in turn, once per
// schedule. Both take the same substeps (results are bitwise the same in
// either schedule), so each substep's two wall times compare like for like.
// Prints, per band of active particles, the substeps in it, their median wall
// time in each mode against a global step of every particle (the first
// substep of each cycle, all particles active), and the ratio barrier / graph;
// writes every substep to CSV. Then, from the node times of every graph run
// (engine/critical_path.hpp's replay, with only the waits between nodes that
// ran), the speedup of the graph's stages that P workers would give, for
// these individual steps and for global steps of the same blast.
//
//   bench_substeps --n 32 --t-end 0.05 --threads 2 --csv bench/substeps.csv
#include "apps/sedov/sedov.hpp"
#include "io/atomic_file.hpp"

#include <CLI/CLI.hpp>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <sstream>
#include <string>

namespace {

struct Substep {
    double active_fraction = 0, block_fraction = 0, graph_s = 0, barrier_s = 0;
    // Graph mode's substep by part: outside the graph and the graph's own wall.
    double drift_s = 0, check_s = 0, clock_s = 0, rebuild_s = 0, stages_s = 0;
    double drifted_fraction = 0; // of the blocks
};

struct EagerSubstep {
    double active_fraction = 0, wall_s = 0, drift_s = 0, other_s = 0;
    bool rebuilt = false;
};

// The parts of a substep outside the graph (engine::Simulation's phases).
struct Parts {
    double drift, check, clock, rebuild, stages;
    explicit Parts(const engine::StageTimers& t)
        : drift(t.phase_wall("drift")), check(t.phase_wall("neighbour check")),
          clock(t.phase_wall("timestep clock")), rebuild(t.phase_wall("neighbours")),
          stages(t.wall()) {}
};

engine::Scene<3> blast_scene(bool individual = true, bool lazy = true) {
    engine::Scene<3> scene;
    scene.box = apps::sedov::box();
    scene.eos = engine::Adiabatic{apps::sedov::gamma};
    scene.conductivity = engine::ConductivityConst{1.0}; // as sph-sedov's defaults
    scene.numerics.individual_timesteps = individual;
    scene.numerics.lazy_drift = lazy;
    return scene;
}

double timed_step(engine::Simulation<3>& sim, double t_end) {
    const auto t0 = std::chrono::steady_clock::now();
    sim.step(t_end - sim.time());
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Bands of the share of particles a substep updates: [0, 1 %), ..., [50, 100 %), 100 %.
constexpr double bands[] = {0, 0.01, 0.05, 0.2, 0.5, 1.0, 1.01};
constexpr int band_count = 6;
bool in_band(double active_fraction, int k) {
    return active_fraction >= bands[k] && active_fraction < bands[k + 1];
}
std::string band_label(int k) {
    char band[32];
    if (bands[k] == 1.0)
        std::snprintf(band, sizeof band, "100 %%");
    else
        std::snprintf(band, sizeof band, "%g - %g %%", 100 * bands[k], 100 * bands[k + 1]);
    return band;
}

double median(std::vector<double> v) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

} // namespace

int main(int argc, char** argv) {
    CLI::App app{"bench_substeps: the cost of a substep against its active particles, graph "
                 "against barrier mode (Sedov 3D, individual timesteps)"};
    int n = 32, threads = 2;
    double t_end = 0.05;
    std::string csv;
    app.add_option("--n", n, "particles per side")
        ->check(CLI::Range(8, 256))
        ->capture_default_str();
    app.add_option("--t-end", t_end, "end time")->check(CLI::PositiveNumber)->capture_default_str();
    app.add_option("--threads", threads, "worker threads")
        ->check(CLI::Range(1, 4096))
        ->capture_default_str();
    app.add_option("--csv", csv, "every substep: active fractions and both wall times");
    CLI11_PARSE(app, argc, argv);

    tbb::task_arena arena(threads);
    std::vector<Substep> steps;
    std::vector<double> full_graph, full_barrier;
    std::vector<EagerSubstep> eager_steps;
    const std::vector<int> workers{1, 2, 4, 8, 16, 32, 64};
    std::vector<engine::ReplayedSpan> replay_individual, replay_global;
    arena.execute([&] {
        apps::sedov::SedovConfig cfg;
        cfg.n = n;
        engine::Simulation<3> graph(blast_scene(), apps::sedov::make_blast(cfg, 1.2));
        engine::Simulation<3> barrier(blast_scene(), apps::sedov::make_blast(cfg, 1.2));
        barrier.set_schedule(engine::Schedule::barrier);
        // Every block drifted at every substep: what drifting on demand saves.
        engine::Simulation<3> eager(blast_scene(true, false), apps::sedov::make_blast(cfg, 1.2));
        graph.initialise();
        barrier.initialise();
        eager.initialise();
        const double N = static_cast<double>(graph.particles().size());
        while (graph.time() < t_end - 1e-12) {
            const double before = graph.stats().particle_updates;
            const double drifted_before = graph.stats().blocks_drifted;
            const Parts parts_before(graph.timers());
            Substep s;
            auto eager_step = [&] {
                if (eager.time() >= t_end - 1e-12) return;
                const double eager_before = eager.stats().particle_updates;
                const Parts eager_parts(eager.timers());
                EagerSubstep e;
                e.wall_s = timed_step(eager, t_end);
                e.active_fraction = (eager.stats().particle_updates - eager_before) / N;
                const Parts after(eager.timers());
                e.drift_s = after.drift - eager_parts.drift;
                e.other_s = e.wall_s - e.drift_s - (after.rebuild - eager_parts.rebuild);
                e.rebuilt = after.rebuild > eager_parts.rebuild;
                eager_steps.push_back(e);
            };
            // Rotate which runs first, so that none always finds the caches warm
            // (eager: the same physics to round-off, on its own substeps).
            switch (steps.size() % 3) {
            case 0:
                s.graph_s = timed_step(graph, t_end);
                s.barrier_s = timed_step(barrier, t_end);
                eager_step();
                break;
            case 1:
                s.barrier_s = timed_step(barrier, t_end);
                eager_step();
                s.graph_s = timed_step(graph, t_end);
                break;
            default:
                eager_step();
                s.graph_s = timed_step(graph, t_end);
                s.barrier_s = timed_step(barrier, t_end);
            }
            s.active_fraction = (graph.stats().particle_updates - before) / N;
            const Parts parts_after(graph.timers());
            s.drift_s = parts_after.drift - parts_before.drift;
            s.check_s = parts_after.check - parts_before.check;
            s.clock_s = parts_after.clock - parts_before.clock;
            s.rebuild_s = parts_after.rebuild - parts_before.rebuild;
            s.stages_s = parts_after.stages - parts_before.stages;
            std::size_t active_blocks = 0;
            for (const char a : graph.graph().active())
                active_blocks += a != 0;
            s.block_fraction = static_cast<double>(active_blocks) /
                               static_cast<double>(graph.graph().block_count());
            s.drifted_fraction = (graph.stats().blocks_drifted - drifted_before) /
                                 static_cast<double>(graph.graph().block_count());
            if (s.active_fraction == 1.0) {
                full_graph.push_back(s.graph_s);
                full_barrier.push_back(s.barrier_s);
            }
            steps.push_back(s);
        }
        std::printf("neighbour rebuilds: %zu with drift on demand, %zu drifting every block; "
                    "substeps %zu and %zu\n",
                    graph.stats().rebuilds, eager.stats().rebuilds, graph.steps(), eager.steps());
        if (graph.time() != barrier.time() || graph.steps() != barrier.steps())
            throw std::runtime_error("the two schedules took different substeps");
        // The replays in runs of their own: they take time inside each step.
        auto replayed = [&](bool individual) {
            engine::Simulation<3> sim(blast_scene(individual), apps::sedov::make_blast(cfg, 1.2));
            sim.replay_schedule_on(workers);
            sim.initialise();
            while (sim.time() < t_end - 1e-12)
                sim.step(t_end - sim.time());
            return sim.timers().replayed();
        };
        replay_individual = replayed(true);
        replay_global = replayed(false);
    });
    const double full = median(full_graph), full_b = median(full_barrier);
    std::printf("Sedov %d^3, individual timesteps, %d threads: %zu substeps; a substep with every "
                "particle active: %.2f ms graph, %.2f ms barrier\n",
                n, threads, steps.size(), 1e3 * full, 1e3 * full_b);
    std::printf("%-22s %8s %12s %10s %10s %10s %10s\n", "active particles", "substeps",
                "active blocks", "graph", "barrier", "barrier/", "graph vs");
    std::printf("%-22s %8s %12s %10s %10s %10s %10s\n", "", "", "(median)", "[ms]", "[ms]", "graph",
                "full step");
    for (int k = 0; k < band_count; ++k) {
        std::vector<double> g, b, blocks;
        for (const auto& s : steps)
            if (in_band(s.active_fraction, k)) {
                g.push_back(s.graph_s);
                b.push_back(s.barrier_s);
                blocks.push_back(s.block_fraction);
            }
        if (g.empty()) continue;
        const std::string band = band_label(k);
        std::printf("%-22s %8zu %11.0f%% %10.2f %10.2f %10.2f %9.3fx\n", band.c_str(), g.size(),
                    100 * median(blocks), 1e3 * median(g), 1e3 * median(b), median(b) / median(g),
                    median(g) / full);
    }
    std::printf(
        "\nWhere a graph-mode substep's time goes, median per band over the substeps "
        "without a neighbour rebuild [ms], and the blocks drifted:\n%-22s %8s %10s %10s %10s %10s "
        "%10s %10s\n",
        "active particles", "substeps", "drift", "nb check", "clock", "stages", "other", "drifted");
    for (int k = 0; k < band_count; ++k) {
        std::vector<double> drift, check, clock, stages, other, drifted;
        for (const auto& s : steps)
            if (in_band(s.active_fraction, k) && s.rebuild_s == 0) {
                drift.push_back(s.drift_s);
                check.push_back(s.check_s);
                clock.push_back(s.clock_s);
                stages.push_back(s.stages_s);
                other.push_back(s.graph_s - s.drift_s - s.check_s - s.clock_s - s.stages_s);
                drifted.push_back(s.drifted_fraction);
            }
        if (drift.empty()) continue;
        const std::string band = band_label(k);
        std::printf("%-22s %8zu %10.3f %10.3f %10.3f %10.3f %10.3f %9.0f%%\n", band.c_str(),
                    drift.size(), 1e3 * median(drift), 1e3 * median(check), 1e3 * median(clock),
                    1e3 * median(stages), 1e3 * median(other), 100 * median(drifted));
    }
    std::printf("\nDrift on demand against drifting every block at every substep (graph mode, "
                "each run's own substeps), medians per band over the substeps without a "
                "neighbour rebuild [ms]:\n%-22s %8s %10s %10s %10s %10s %10s\n",
                "active particles", "substeps", "drift", "eager", "substep", "eager", "ratio");
    for (int k = 0; k < band_count; ++k) {
        std::vector<double> lazy_drift, lazy_wall, eager_drift, eager_wall;
        for (const auto& s : steps)
            if (in_band(s.active_fraction, k) && s.rebuild_s == 0) {
                lazy_drift.push_back(s.drift_s);
                lazy_wall.push_back(s.graph_s);
            }
        for (const auto& e : eager_steps)
            if (in_band(e.active_fraction, k) && !e.rebuilt) {
                eager_drift.push_back(e.drift_s);
                eager_wall.push_back(e.wall_s);
            }
        if (lazy_wall.empty() || eager_wall.empty()) continue;
        const std::string band = band_label(k);
        std::printf("%-22s %8zu %10.3f %10.3f %10.3f %10.3f %9.2fx\n", band.c_str(),
                    lazy_wall.size(), 1e3 * median(lazy_drift), 1e3 * median(eager_drift),
                    1e3 * median(lazy_wall), 1e3 * median(eager_wall),
                    median(lazy_wall) / median(eager_wall));
    }
    std::printf("\nSpeedup of the graph's stages on P workers, replayed from this run's node "
                "times (P = 1: their work):\n%-4s %14s %14s %14s %14s\n",
                "P", "global graph", "global barrier", "indiv. graph", "indiv. barrier");
    for (std::size_t k = 0; k < workers.size(); ++k)
        std::printf("%-4d %14.2f %14.2f %14.2f %14.2f\n", workers[k],
                    replay_global[0].graph / replay_global[k].graph,
                    replay_global[0].barrier / replay_global[k].barrier,
                    replay_individual[0].graph / replay_individual[k].graph,
                    replay_individual[0].barrier / replay_individual[k].barrier);
    if (!csv.empty()) {
        std::ostringstream os;
        os.precision(12);
        os << "substep,active_fraction,active_block_fraction,graph_s,barrier_s,drift_s,"
              "neighbour_check_s,clock_s,rebuild_s,stages_s\n";
        for (std::size_t k = 0; k < steps.size(); ++k) {
            const auto& s = steps[k];
            os << k << "," << s.active_fraction << "," << s.block_fraction << "," << s.graph_s
               << "," << s.barrier_s << "," << s.drift_s << "," << s.check_s << "," << s.clock_s
               << "," << s.rebuild_s << "," << s.stages_s << "\n";
        }
        io::write_text_atomic(csv, os.str());
    }
    return 0;
}
