// Whole-step benchmark: a 3D periodic box of adiabatic gas on a lattice with
// random velocity perturbations, timed per step and per stage, for each size,
// thread count and schedule. Prints a table and writes CSV.
//
//   bench_step --sizes 32,64 --threads 1,2 --steps 10 --csv bench/step.csv
#include "engine/simulation.hpp"
#include "io/atomic_file.hpp"

#include <CLI/CLI.hpp>
#include <tbb/global_control.h>

#include <chrono>
#include <cstdio>
#include <random>
#include <sstream>

namespace {

using engine::Field;

engine::Particles<3> stirred_lattice(int n, double mach) {
    const std::size_t N = static_cast<std::size_t>(n) * n * n;
    engine::Particles<3> p(N, {Field::position, Field::velocity, Field::mass,
                               Field::smoothing_length, Field::internal_energy});
    const double dx = 1.0 / n, cs = 1.0, gamma = 5.0 / 3.0;
    std::mt19937_64 rng(1234);
    std::uniform_real_distribution<double> jitter(-mach * cs, mach * cs);
    std::size_t i = 0;
    for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b)
            for (int c = 0; c < n; ++c, ++i) {
                const int ijk[3] = {a, b, c};
                for (int d = 0; d < 3; ++d) {
                    p.col(Field::position, d)[i] = (ijk[d] + 0.5) * dx;
                    p.col(Field::velocity, d)[i] = jitter(rng);
                }
                p.col(Field::mass)[i] = dx * dx * dx;
                p.col(Field::smoothing_length)[i] = 1.2 * dx;
                p.col(Field::internal_energy)[i] = cs * cs / (gamma * (gamma - 1.0));
            }
    return p;
}

struct Result {
    int n, threads;
    std::string schedule;
    double us_step;                                     // per particle per step, wall
    std::vector<std::pair<std::string, double>> stages; // per particle per step, busy / threads
    double rebuilds_per_step, density_evals;
};

Result measure(int n, int threads, engine::Schedule schedule, int steps) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                              static_cast<std::size_t>(threads));
    engine::Scene<3> scene;
    scene.box = {{0, 0, 0}, {1, 1, 1}, {true, true, true}};
    scene.eos = engine::Adiabatic{5.0 / 3.0};
    engine::Simulation<3> sim(scene, stirred_lattice(n, 0.1));
    sim.set_schedule(schedule);
    sim.initialise();
    sim.step(1.0); // warm up: first steps settle h and the lists
    const engine::StageTimers before = sim.timers();
    const auto rebuilds0 = sim.stats().rebuilds;
    const auto evals0 = sim.stats().density_evaluations;
    const auto t0 = std::chrono::steady_clock::now();
    for (int s = 0; s < steps; ++s)
        sim.step(1.0);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double per = 1e6 / (static_cast<double>(sim.particles().size()) * steps);
    Result r{n, threads, schedule == engine::Schedule::graph ? "graph" : "barrier", wall * per, {},
             0, 0};
    for (const auto& name : sim.timers().order())
        r.stages.emplace_back(name, (sim.timers().busy(name) - before.busy(name)) / threads * per);
    r.rebuilds_per_step = double(sim.stats().rebuilds - rebuilds0) / steps;
    r.density_evals =
        double(sim.stats().density_evaluations - evals0) / (double(sim.particles().size()) * steps);
    return r;
}

} // namespace

int main(int argc, char** argv) {
    CLI::App app{"bench_step: microseconds per particle per step of the whole hydro step"};
    std::vector<int> sizes = {32, 64}, thread_counts = {1, 2};
    int steps = 10;
    std::string csv = "bench_step.csv";
    app.add_option("--sizes", sizes, "lattice sizes n (n^3 particles)")->delimiter(',');
    app.add_option("--threads", thread_counts, "thread counts")->delimiter(',');
    app.add_option("--steps", steps, "timed steps per case")->check(CLI::PositiveNumber);
    app.add_option("--csv", csv, "CSV output");
    CLI11_PARSE(app, argc, argv);

    std::vector<Result> results;
    for (int n : sizes)
        for (int t : thread_counts)
            for (auto s : {engine::Schedule::graph, engine::Schedule::barrier}) {
                results.push_back(measure(n, t, s, steps));
                const auto& r = results.back();
                std::printf("n=%3d^3 threads=%d %-8s %7.3f us/particle/step  (%.2f rebuilds/step, "
                            "%.2f density evaluations/particle)\n",
                            r.n, r.threads, r.schedule.c_str(), r.us_step, r.rebuilds_per_step,
                            r.density_evals);
                std::fflush(stdout);
            }

    // Table: one row per case, one column per stage.
    std::ostringstream out;
    out << "n,threads,schedule,us_per_particle_step";
    for (const auto& [name, v] : results.front().stages)
        out << "," << name;
    out << ",rebuilds_per_step,density_evals_per_particle\n";
    std::printf("\n%-6s %-3s %-8s %8s", "n", "thr", "schedule", "total");
    for (const auto& [name, v] : results.front().stages)
        std::printf(" %10.10s", name.c_str());
    std::printf("\n");
    for (const auto& r : results) {
        out << r.n << "," << r.threads << "," << r.schedule << "," << r.us_step;
        std::printf("%-6d %-3d %-8s %8.3f", r.n, r.threads, r.schedule.c_str(), r.us_step);
        for (const auto& [name, v] : r.stages) {
            out << "," << v;
            std::printf(" %10.3f", v);
        }
        out << "," << r.rebuilds_per_step << "," << r.density_evals << "\n";
        std::printf("\n");
    }
    io::write_text_atomic(csv, out.str());
    std::printf("(us per particle per step; stage columns are busy time / threads)\nwrote %s\n",
                csv.c_str());
    return 0;
}
