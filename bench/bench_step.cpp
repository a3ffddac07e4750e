// Whole-step benchmark: a 3D periodic box of adiabatic gas on a lattice with
// random velocity perturbations, timed per step and per stage, for each case,
// size, thread count and schedule. Prints a table and writes CSV.
//   hydro: constant alpha, no conduction, subsonic stirring (lists reused);
//   mhd:   Cullen-Dehnen viscosity, Tricco-Price resistivity, cleaning, a
//          uniform field (beta about 1) and Mach 10 stirring, so that the
//          lists are rebuilt often (the turbulence regime: about every
//          third step at the default skin 0.3; bench_step prints the rate).
// Each thread count runs in its own tbb::task_arena in this one process,
// after an untimed run of the same case, size and threads: the first
// simulations in a process pay for fresh memory (page faults) that later ones
// reuse (--no-warm-up skips it). One warm-up is not enough (the second
// simulation still faulted 8,000 pages at 32^3, the third 600), so each
// schedule runs --rounds times, the order reversed every other round, and
// the fastest run of each is reported (--schedules sets them and their order).
// --weak: each size is per thread, n x n x (n threads) particles in a
// 1 x 1 x threads box (same spacing, same neighbours).
// From the node timings of every graph run: the work (thread-seconds in
// nodes), the graph-mode span (critical path) and the barrier-mode span (the
// stages' longest nodes summed); work / span bounds the graph part's speedup
// at any thread count. Drift and the neighbour rebuild run outside the graph
// and are reported apart.
//
//   bench_step --cases hydro,mhd --sizes 32,64 --threads 1,2 --steps 10 --csv bench/step.csv
//   bench_step --weak --sizes 32 --threads all
#include "engine/simulation.hpp"
#include "io/atomic_file.hpp"

#include <CLI/CLI.hpp>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <optional>
#include <random>
#include <sstream>

namespace {

using engine::Field;

// nx x ny x nz sites of spacing 1/nx in the box [0,1] x [0,ny/nx] x [0,nz/nx].
engine::Particles<3> stirred_lattice(const std::array<int, 3>& n, double mach, double bz) {
    const std::size_t N = static_cast<std::size_t>(n[0]) * n[1] * n[2];
    engine::FieldSet fields{Field::position, Field::velocity, Field::mass, Field::smoothing_length,
                            Field::internal_energy};
    if (bz != 0) fields.set(Field::B);
    engine::Particles<3> p(N, fields);
    const double dx = 1.0 / n[0], cs = 1.0, gamma = 5.0 / 3.0;
    std::mt19937_64 rng(1234);
    std::uniform_real_distribution<double> jitter(-mach * cs, mach * cs);
    std::size_t i = 0;
    for (int a = 0; a < n[0]; ++a)
        for (int b = 0; b < n[1]; ++b)
            for (int c = 0; c < n[2]; ++c, ++i) {
                const int ijk[3] = {a, b, c};
                for (int d = 0; d < 3; ++d) {
                    p.col(Field::position, d)[i] = (ijk[d] + 0.5) * dx;
                    p.col(Field::velocity, d)[i] = jitter(rng);
                }
                p.col(Field::mass)[i] = dx * dx * dx;
                p.col(Field::smoothing_length)[i] = 1.2 * dx;
                p.col(Field::internal_energy)[i] = cs * cs / (gamma * (gamma - 1.0));
                if (bz != 0) p.col(Field::B, 2)[i] = bz;
            }
    return p;
}

engine::Scene<3> box_scene(bool mhd, double length_z, std::size_t block_size) {
    engine::Scene<3> scene;
    scene.numerics.block_size = block_size;
    scene.box = {{0, 0, 0}, {1, 1, length_z}, {true, true, true}};
    scene.eos = engine::Adiabatic{5.0 / 3.0};
    if (mhd) {
        scene.viscosity = engine::ViscosityCD10{};
        scene.mhd = engine::MhdConfig{}; // tp13, cleaning
    }
    return scene;
}

struct Run {
    std::string case_name;
    int n;       // lattice side (per thread's share along z with --weak)
    int threads; // requested; the arena's concurrency
    engine::Schedule schedule;
    bool weak;
    std::size_t block_size; // particles per graph block; 0: the engine's choice
};

struct Result {
    Run run;
    int threads_seen; // engine::active_threads() inside the arena
    std::size_t particles;
    double us_step;                                     // per particle per step, wall
    std::vector<std::pair<std::string, double>> stages; // per particle per step, busy / threads
    double rebuilds_per_step, density_evals;
    std::size_t nodes, edges, wired_edges; // the step graph at the end of the run
    // Seconds per step: the graph runs' wall, their work and spans, and the
    // phases outside the graph (drift, neighbour rebuild).
    double graph_wall, outside_graph;
    engine::WorkSpan per_step;
    // The graph runs replayed on kReplayWorkers simulated threads, per step.
    std::vector<engine::ReplayedSpan> replay_per_step;
    // Wall us per particle per rebuild of each rebuild phase (sort, permute,
    // tree, query, halos, graph), over the timed steps' rebuilds.
    std::array<double, 6> rebuild_phases;
    const char* schedule() const { return engine::schedule_name(run.schedule); }
    double bound_graph() const { return per_step.work / per_step.graph_span; }
    double bound_barrier() const { return per_step.work / per_step.barrier_span; }
};

// Thread counts the schedule is replayed on (engine/critical_path.hpp): what
// the node durations measured here would give on a larger machine.
const std::vector<int> kReplayWorkers = {1, 2, 4, 8, 16, 32, 64};

constexpr std::array<const char*, 6> kRebuildPhases = {"sort",  "permute", "tree",
                                                       "query", "halos",   "graph"};

// Steps an initialised simulation; fills the per-step fields of `r`.
void time_steps(engine::Simulation<3>& sim, int steps, Result& r) {
    sim.step(1.0); // warm up: first steps settle h and the lists
    const engine::StageTimers before = sim.timers();
    const engine::StepStats stats0 = sim.stats();
    const auto rebuilds0 = stats0.rebuilds;
    const auto evals0 = stats0.density_evaluations;
    const auto t0 = std::chrono::steady_clock::now();
    for (int s = 0; s < steps; ++s)
        sim.step(1.0);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto& after = sim.timers();
    const double n = static_cast<double>(sim.particles().size());
    const double per = 1e6 / (n * steps);
    r.particles = sim.particles().size();
    r.us_step = wall * per;
    for (const auto& name : after.order())
        r.stages.emplace_back(name, (after.wall_seconds(name, r.threads_seen) -
                                     before.wall_seconds(name, r.threads_seen)) *
                                        per);
    r.rebuilds_per_step = double(sim.stats().rebuilds - rebuilds0) / steps;
    r.density_evals = double(sim.stats().density_evaluations - evals0) / (n * steps);
    r.graph_wall = (after.wall() - before.wall()) / steps;
    r.outside_graph = (after.total_phase_wall() - before.total_phase_wall()) / steps;
    const engine::WorkSpan ws = after.work_span() - before.work_span();
    r.per_step = {ws.work / steps, ws.graph_span / steps, ws.barrier_span / steps};
    r.replay_per_step.clear();
    for (std::size_t k = 0; k < after.replayed().size(); ++k)
        r.replay_per_step.push_back(
            {(after.replayed()[k].graph - before.replayed()[k].graph) / steps,
             (after.replayed()[k].barrier - before.replayed()[k].barrier) / steps});
    const engine::StepStats& st = sim.stats();
    const double rebuilds = static_cast<double>(st.rebuilds - rebuilds0);
    const double per_rebuild = rebuilds > 0 ? 1e6 / (n * rebuilds) : 0.0;
    r.rebuild_phases = {
        (st.sort - stats0.sort) * per_rebuild,   (st.permute - stats0.permute) * per_rebuild,
        (st.tree - stats0.tree) * per_rebuild,   (st.query - stats0.query) * per_rebuild,
        (st.halos - stats0.halos) * per_rebuild, (st.graph - stats0.graph) * per_rebuild};
}

Result measure(const Run& run, int steps) {
    // The arena sets the concurrency; global_control lets the worker pool
    // grow past the core count when a larger count is asked for (it would
    // otherwise stop at the cores, whatever the arena says).
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                              static_cast<std::size_t>(run.threads));
    tbb::task_arena arena(run.threads);
    Result r{};
    r.run = run;
    arena.execute([&] {
        r.threads_seen = engine::active_threads();
        const bool mhd = run.case_name == "mhd";
        const int layers = run.weak ? run.threads : 1;
        engine::Simulation<3> sim(
            box_scene(mhd, layers, run.block_size),
            stirred_lattice({run.n, run.n, run.n * layers}, mhd ? 10.0 : 0.1, mhd ? 1.0 : 0.0));
        sim.set_schedule(run.schedule);
        sim.replay_schedule_on(kReplayWorkers);
        sim.initialise();
        time_steps(sim, steps, r);
        const auto& g = sim.graph();
        r.nodes = g.stage_count() * g.block_count();
        r.edges = g.edge_count();
        r.wired_edges = g.wired_edge_count();
    });
    return r;
}

// "all": 1, 2, 4, ... up to the cores this process may use, and that count.
std::vector<int> thread_counts(const std::vector<std::string>& spec) {
    std::vector<int> out;
    for (const auto& s : spec) {
        if (s != "all") {
            out.push_back(std::stoi(s));
            continue;
        }
        const int cores = tbb::info::default_concurrency();
        for (int t = 1; t < cores; t *= 2)
            out.push_back(t);
        out.push_back(cores);
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
}

void print_run(const Result& r) {
    std::printf("%-5s n=%3d^3%s threads=%d %-8s %7.3f us/particle/step  (%.2f rebuilds/step, %.2f "
                "density evaluations/particle; work/span %.1f graph, %.1f barrier; %zu nodes, "
                "%zu of %zu edges wired)\n",
                r.run.case_name.c_str(), r.run.n, r.run.weak ? "/thread" : "", r.threads_seen,
                r.schedule(), r.us_step, r.rebuilds_per_step, r.density_evals, r.bound_graph(),
                r.bound_barrier(), r.nodes, r.wired_edges, r.edges);
    std::fflush(stdout);
}

double stage_value(const Result& r, const std::string& name) {
    for (const auto& [n, v] : r.stages)
        if (n == name) return v;
    return 0.0;
}

// Wall us per particle of one rebuild: the neighbours phase over the rebuilds.
double rebuild_us(const Result& r) {
    return r.rebuilds_per_step > 0 ? stage_value(r, "neighbours") / r.rebuilds_per_step : 0.0;
}

// One column per stage any run has, in step order (0 where a case has no such stage).
std::vector<std::string> stage_columns(const std::vector<Result>& results) {
    std::vector<std::string> columns = {"drift",   "neighbours",   "external",  "external reduce",
                                        "density", "interactions", "gradients", "switches",
                                        "forces",  "reduce",       "integrate", "diagnostics"};
    for (const auto& r : results)
        for (const auto& [name, v] : r.stages)
            if (std::find(columns.begin(), columns.end(), name) == columns.end())
                columns.push_back(name);
    std::erase_if(columns, [&](const std::string& name) {
        return std::none_of(results.begin(), results.end(), [&](const Result& r) {
            return std::any_of(r.stages.begin(), r.stages.end(),
                               [&](const auto& st) { return st.first == name; });
        });
    });
    return columns;
}

std::string csv_text(const std::vector<Result>& results, const std::vector<std::string>& columns) {
    std::ostringstream out;
    out.precision(12); // the checks compare columns (Graham's bound) to far below 6 digits
    out << "case,n,threads,schedule,us_per_particle_step";
    for (const auto& name : columns)
        out << "," << name;
    out << ",rebuilds_per_step,us_per_particle_rebuild,density_evals_per_particle"
        << ",mode,particles,graph_wall_s,outside_graph_s,work_s,graph_span_s,barrier_span_s"
        << ",bound_graph,bound_barrier";
    for (const char* name : kRebuildPhases)
        out << ",rebuild_" << name;
    for (const int p : kReplayWorkers)
        out << ",replay_graph_" << p << "_s,replay_barrier_" << p << "_s";
    out << "\n";
    for (const auto& r : results) {
        out << r.run.case_name << "," << r.run.n << "," << r.threads_seen << "," << r.schedule()
            << "," << r.us_step;
        for (const auto& name : columns)
            out << "," << stage_value(r, name);
        out << "," << r.rebuilds_per_step << "," << rebuild_us(r) << "," << r.density_evals << ","
            << (r.run.weak ? "weak" : "strong") << "," << r.particles << "," << r.graph_wall << ","
            << r.outside_graph << "," << r.per_step.work << "," << r.per_step.graph_span << ","
            << r.per_step.barrier_span << "," << r.bound_graph() << "," << r.bound_barrier();
        for (double v : r.rebuild_phases)
            out << "," << v;
        for (const auto& rp : r.replay_per_step)
            out << "," << rp.graph << "," << rp.barrier;
        out << "\n";
    }
    return out.str();
}

void print_stage_table(const std::vector<Result>& results,
                       const std::vector<std::string>& columns) {
    std::printf("\n%-5s %-4s %-3s %-8s %8s", "case", "n", "thr", "schedule", "total");
    for (const auto& name : columns)
        std::printf(" %9.9s", name.c_str());
    std::printf(" %9s\n", "rebuild");
    for (const auto& r : results) {
        std::printf("%-5s %-4d %-3d %-8s %8.3f", r.run.case_name.c_str(), r.run.n, r.threads_seen,
                    r.schedule(), r.us_step);
        for (const auto& name : columns)
            std::printf(" %9.3f", stage_value(r, name));
        std::printf(" %9.3f\n", rebuild_us(r));
    }
    std::printf("(wall us per particle per step: graph stages busy / threads, phases outside the\n"
                " graph (drift, neighbours) measured; rebuild: us per particle per rebuild)\n");
}

void print_rebuild_table(const std::vector<Result>& results) {
    std::printf("\n%-5s %-4s %-3s %-8s %9s", "case", "n", "thr", "schedule", "rebuild");
    for (const char* name : kRebuildPhases)
        std::printf(" %8s", name);
    std::printf("\n");
    for (const auto& r : results) {
        if (r.rebuilds_per_step == 0) continue;
        std::printf("%-5s %-4d %-3d %-8s %9.3f", r.run.case_name.c_str(), r.run.n, r.threads_seen,
                    r.schedule(), rebuild_us(r));
        for (double v : r.rebuild_phases)
            std::printf(" %8.3f", v);
        std::printf("\n");
    }
    std::printf("(wall us per particle per rebuild, and its phases; the rest is the test of the\n"
                " old lists and the column pointers' refresh)\n");
}

void print_span_table(const std::vector<Result>& results) {
    std::printf("\n%-5s %-4s %-3s %-8s %10s %10s %10s %10s %10s %8s %8s\n", "case", "n", "thr",
                "schedule", "outside ms", "graph ms", "work ms", "span g ms", "span b ms",
                "bound g", "bound b");
    for (const auto& r : results)
        std::printf("%-5s %-4d %-3d %-8s %10.2f %10.2f %10.2f %10.3f %10.3f %8.1f %8.1f\n",
                    r.run.case_name.c_str(), r.run.n, r.threads_seen, r.schedule(),
                    1e3 * r.outside_graph, 1e3 * r.graph_wall, 1e3 * r.per_step.work,
                    1e3 * r.per_step.graph_span, 1e3 * r.per_step.barrier_span, r.bound_graph(),
                    r.bound_barrier());
    std::printf("(per step: outside the graph (drift, neighbours) and the graph's wall; work: "
                "thread-seconds\n in graph nodes; span: critical path in graph mode, stages' "
                "longest nodes summed in\n barrier mode; bound: work / span, the graph part's "
                "speedup at infinite threads)\n");
}

// The replayed schedule: the check (measured graph wall against the replay
// on the run's own thread count, from its own node durations) and the
// speedup the durations would give on P threads, replay(1) / replay(P).
void print_replay_table(const std::vector<Result>& results) {
    std::printf("\n%-5s %-4s %-3s %-8s %9s", "case", "n", "thr", "schedule", "wall/rep");
    for (const int p : kReplayWorkers)
        if (p > 1) std::printf(" %6s%-3d", "S_g/b ", p);
    std::printf("\n");
    for (const auto& r : results) {
        const auto own = std::find(kReplayWorkers.begin(), kReplayWorkers.end(), r.threads_seen);
        const std::size_t k = static_cast<std::size_t>(own - kReplayWorkers.begin());
        const auto& rep = r.replay_per_step;
        if (rep.empty()) continue;
        const double mode_replay = own == kReplayWorkers.end()                 ? 0.0
                                   : r.run.schedule == engine::Schedule::graph ? rep[k].graph
                                                                               : rep[k].barrier;
        std::printf("%-5s %-4d %-3d %-8s %9.3f", r.run.case_name.c_str(), r.run.n, r.threads_seen,
                    r.schedule(), mode_replay > 0 ? r.graph_wall / mode_replay : 0.0);
        for (std::size_t q = 1; q < rep.size(); ++q)
            std::printf(" %4.1f/%4.1f", rep[0].graph / rep[q].graph,
                        rep[0].barrier / rep[q].barrier);
        std::printf("\n");
    }
    std::printf("(wall/rep: the graph's measured wall per step over its replay on the run's own "
                "threads\n and schedule, from the same node durations: what scheduling and "
                "waiting cost beyond\n the nodes; S_g/b P: speedup of the graph part on P "
                "threads replayed, graph / barrier\n schedule, if the nodes kept the durations "
                "measured in this run)\n");
}

} // namespace

int main(int argc, char** argv) {
    CLI::App app{"bench_step: microseconds per particle per step of the whole hydro step"};
    std::vector<int> sizes = {32, 64};
    std::vector<std::string> threads_spec = {"all"};
    std::vector<std::string> cases = {"hydro", "mhd"};
    app.add_option("--cases", cases, "hydro, mhd")
        ->delimiter(',')
        ->check(CLI::IsMember({"hydro", "mhd"}));
    int steps = 10;
    bool weak = false;
    std::string csv = "bench_step.csv";
    app.add_option("--sizes", sizes, "lattice sizes n (n^3 particles; per thread with --weak)")
        ->delimiter(',')
        ->check(CLI::PositiveNumber);
    app.add_option("--threads", threads_spec,
                   "thread counts, or all: 1, 2, 4, ... up to the cores (default)")
        ->delimiter(',')
        ->check(CLI::PositiveNumber | CLI::IsMember({"all"}));
    app.add_option("--steps", steps, "timed steps per case")->check(CLI::PositiveNumber);
    app.add_flag("--weak", weak,
                 "weak scaling: n x n x (n threads) particles in a 1 x 1 x threads box");
    app.add_option("--csv", csv, "CSV output");
    std::vector<std::string> schedules = {"graph", "barrier"};
    app.add_option("--schedules", schedules,
                   "schedules, run in this order for each case, size and thread count")
        ->delimiter(',')
        ->check(CLI::IsMember({"graph", "barrier"}));
    int rounds = 2;
    app.add_option("--rounds", rounds,
                   "timed runs of each schedule, the order reversed every other round; the "
                   "fastest of each is reported")
        ->check(CLI::PositiveNumber);
    std::size_t block_size = 0;
    app.add_option("--block-size", block_size,
                   "particles per block of the step graph (0: the engine's choice, N / 128 "
                   "within 64-2048)");
    bool warm_up = true;
    app.add_flag("!--no-warm-up", warm_up,
                 "skip the untimed run that warms the process's memory before each case, size and "
                 "thread count");
    CLI11_PARSE(app, argc, argv);

    std::vector<Result> results;
    for (const auto& c : cases)
        for (int n : sizes)
            for (int t : thread_counts(threads_spec)) {
                // Untimed (see the file's header): else whichever schedule ran first was slower.
                if (warm_up) measure({c, n, t, engine::Schedule::barrier, weak, block_size}, steps);
                std::vector<std::optional<Result>> fastest(schedules.size());
                for (int round = 0; round < rounds; ++round)
                    for (std::size_t k = 0; k < schedules.size(); ++k) {
                        const std::size_t s = round % 2 ? schedules.size() - 1 - k : k;
                        Result r = measure(
                            {c, n, t, engine::schedule_named(schedules[s]), weak, block_size},
                            steps);
                        print_run(r);
                        if (!fastest[s] || r.us_step < fastest[s]->us_step) fastest[s] = r;
                    }
                for (auto& r : fastest)
                    results.push_back(*r);
            }
    const auto columns = stage_columns(results);
    print_stage_table(results, columns);
    print_rebuild_table(results);
    print_span_table(results);
    print_replay_table(results);
    io::write_text_atomic(csv, csv_text(results, columns));
    std::printf("wrote %s\n", csv.c_str());
    return 0;
}
