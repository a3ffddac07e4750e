// Whole-step benchmark: a 3D periodic box of adiabatic gas on a lattice with
// random velocity perturbations, timed per step and per stage, for each case,
// size, thread count and schedule. Prints a table and writes CSV.
//   hydro: constant alpha, no conduction, subsonic stirring (lists reused);
//   mhd:   Cullen-Dehnen viscosity, Tricco-Price resistivity, cleaning, a
//          uniform field (beta about 1) and Mach 10 stirring, so that the
//          lists are rebuilt every step (the turbulence regime).
//
//   bench_step --cases hydro,mhd --sizes 32,64 --threads 1,2 --steps 10 --csv bench/step.csv
#include "engine/simulation.hpp"
#include "io/atomic_file.hpp"

#include <CLI/CLI.hpp>
#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <sstream>

namespace {

using engine::Field;

engine::Particles<3> stirred_lattice(int n, double mach, double bz) {
    const std::size_t N = static_cast<std::size_t>(n) * n * n;
    engine::FieldSet fields{Field::position, Field::velocity, Field::mass, Field::smoothing_length,
                            Field::internal_energy};
    if (bz != 0) fields.set(Field::B);
    engine::Particles<3> p(N, fields);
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
                if (bz != 0) p.col(Field::B, 2)[i] = bz;
            }
    return p;
}

struct Result {
    std::string case_name;
    int n, threads;
    std::string schedule;
    double us_step;                                     // per particle per step, wall
    std::vector<std::pair<std::string, double>> stages; // per particle per step, busy / threads
    double rebuilds_per_step, density_evals;
};

Result measure(const std::string& case_name, int n, int threads, engine::Schedule schedule,
               int steps) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                              static_cast<std::size_t>(threads));
    engine::Scene<3> scene;
    scene.box = {{0, 0, 0}, {1, 1, 1}, {true, true, true}};
    scene.eos = engine::Adiabatic{5.0 / 3.0};
    const bool mhd = case_name == "mhd";
    if (mhd) {
        scene.viscosity = engine::ViscosityCD10{};
        scene.mhd = engine::MhdConfig{}; // tp13, cleaning
    }
    engine::Simulation<3> sim(scene,
                              mhd ? stirred_lattice(n, 10.0, 1.0) : stirred_lattice(n, 0.1, 0));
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
    Result r{case_name,  n,  threads, schedule == engine::Schedule::graph ? "graph" : "barrier",
             wall * per, {}, 0,       0};
    for (const auto& name : sim.timers().order())
        r.stages.emplace_back(
            name,
            (sim.timers().wall_seconds(name, threads) - before.wall_seconds(name, threads)) * per);
    r.rebuilds_per_step = double(sim.stats().rebuilds - rebuilds0) / steps;
    r.density_evals =
        double(sim.stats().density_evaluations - evals0) / (double(sim.particles().size()) * steps);
    return r;
}

} // namespace

int main(int argc, char** argv) {
    CLI::App app{"bench_step: microseconds per particle per step of the whole hydro step"};
    std::vector<int> sizes = {32, 64}, thread_counts = {1, 2};
    std::vector<std::string> cases = {"hydro", "mhd"};
    app.add_option("--cases", cases, "hydro, mhd")
        ->delimiter(',')
        ->check(CLI::IsMember({"hydro", "mhd"}));
    int steps = 10;
    std::string csv = "bench_step.csv";
    app.add_option("--sizes", sizes, "lattice sizes n (n^3 particles)")->delimiter(',');
    app.add_option("--threads", thread_counts, "thread counts")->delimiter(',');
    app.add_option("--steps", steps, "timed steps per case")->check(CLI::PositiveNumber);
    app.add_option("--csv", csv, "CSV output");
    CLI11_PARSE(app, argc, argv);

    std::vector<Result> results;
    for (const auto& c : cases)
        for (int n : sizes)
            for (int t : thread_counts)
                for (auto s : {engine::Schedule::graph, engine::Schedule::barrier}) {
                    results.push_back(measure(c, n, t, s, steps));
                    const auto& r = results.back();
                    std::printf("%-5s n=%3d^3 threads=%d %-8s %7.3f us/particle/step  (%.2f "
                                "rebuilds/step, %.2f density evaluations/particle)\n",
                                r.case_name.c_str(), r.n, r.threads, r.schedule.c_str(), r.us_step,
                                r.rebuilds_per_step, r.density_evals);
                    std::fflush(stdout);
                }

    // Table: one row per run, one column per stage (0 where a case has no such stage).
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
    auto value = [](const Result& r, const std::string& name) {
        for (const auto& [n, v] : r.stages)
            if (n == name) return v;
        return 0.0;
    };
    std::ostringstream out;
    out << "case,n,threads,schedule,us_per_particle_step";
    for (const auto& name : columns)
        out << "," << name;
    out << ",rebuilds_per_step,us_per_particle_rebuild,density_evals_per_particle\n";
    std::printf("\n%-5s %-4s %-3s %-8s %8s", "case", "n", "thr", "schedule", "total");
    for (const auto& name : columns)
        std::printf(" %9.9s", name.c_str());
    std::printf(" %9s\n", "rebuild");
    for (const auto& r : results) {
        // Wall time of one rebuild per particle (the neighbours phase over the rebuilds).
        const double rebuild =
            r.rebuilds_per_step > 0 ? value(r, "neighbours") / r.rebuilds_per_step : 0.0;
        out << r.case_name << "," << r.n << "," << r.threads << "," << r.schedule << ","
            << r.us_step;
        std::printf("%-5s %-4d %-3d %-8s %8.3f", r.case_name.c_str(), r.n, r.threads,
                    r.schedule.c_str(), r.us_step);
        for (const auto& name : columns) {
            out << "," << value(r, name);
            std::printf(" %9.3f", value(r, name));
        }
        out << "," << r.rebuilds_per_step << "," << rebuild << "," << r.density_evals << "\n";
        std::printf(" %9.3f\n", rebuild);
    }
    io::write_text_atomic(csv, out.str());
    std::printf("(wall us per particle per step: graph stages busy / threads, phases outside the\n"
                " graph (drift, neighbours) measured; rebuild: us per particle per rebuild)\nwrote "
                "%s\n",
                csv.c_str());
    return 0;
}
