#include "apps/common/checkpoint.hpp"

#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>

namespace apps {

namespace {
io::Units io_units(const physics::Dimensions& d, std::string description) {
    return {
        .mass = d.mass, .length = d.length, .time = d.time, .description = std::move(description)};
}
} // namespace

template <int Dim>
io::SnapshotData snapshot_data(const engine::Simulation<Dim>& sim,
                               const std::map<std::string, std::string>& parameters) {
    using engine::Field;
    const auto& p = sim.particles();
    const std::size_t n = p.size();
    io::SnapshotData snap;
    snap.dimension = Dim;
    const auto& box = sim.scene().box;
    for (int d = 0; d < Dim; ++d) {
        snap.box_size[d] = box.length(d);
        snap.periodic[d] = box.periodic[d];
    }
    snap.time = sim.time();
    snap.run_name = "spmhd";
    snap.code_version = "0.1.0";
    snap.parameters = parameters;
    snap.hydro_scheme = {{"Kernel function", physics::kernel_name(sim.scene().numerics.kernel)},
                         {"hfact", std::to_string(sim.hfact())}};
    // Every other dataset and scheme attribute comes from the effects' declarations.
    std::vector<double> coords(3 * n, 0.0);
    for (int d = 0; d < Dim; ++d) {
        const double* x = p.col(Field::position, d);
        const double length = box.length(d);
        for (std::size_t i = 0; i < n; ++i) { // relative to the box corner, as SWIFT writes them
            double xi = x[i] - box.lo[d];
            // A position just below hi can round to BoxSize here; the box is [0, BoxSize).
            if (box.periodic[d] && xi >= length) xi -= length;
            coords[3 * i + d] = xi;
        }
    }
    snap.add("Coordinates", 3, std::move(coords),
             io_units(physics::dimensions::length, "Positions of the particles"));
    // The engine's h (support radius H = kernel_radius * h) is written in
    // SWIFT's convention, h_swift = H / gamma_K; the io layer adds yt's
    // SmoothingLength = H (README, "Snapshot conventions").
    const auto& kernel = sim.scene().numerics.kernel;
    snap.kernel_gamma = physics::kernel_gamma(kernel, Dim);
    const double h_to_swift = physics::kernel_radius(kernel) / snap.kernel_gamma;
    for (const auto& effect : sim.effects()) {
        for (const auto& [key, value] : effect.scheme)
            snap.hydro_scheme[key] = value;
        for (const auto& out : effect.outputs) {
            const int comps = p.components(out.field);
            // Vectors are N x 3 in every dimension (SWIFT's layout), padded with zeros.
            const bool scalar = physics::field_info[static_cast<std::size_t>(out.field)].shape ==
                                physics::Shape::scalar;
            const int columns = scalar ? 1 : 3;
            std::vector<double> values(static_cast<std::size_t>(columns) * n, 0.0);
            const double* scale = out.times == Field::count ? nullptr : p.col(out.times);
            const double factor = out.field == Field::smoothing_length ? h_to_swift : 1.0;
            for (int c = 0; c < comps; ++c) {
                const double* x = p.col(out.field, c);
                for (std::size_t i = 0; i < n; ++i)
                    values[static_cast<std::size_t>(columns) * i + c] =
                        factor * (scale ? scale[i] * x[i] : x[i]);
            }
            snap.add(out.dataset, columns, std::move(values),
                     io_units(out.dimensions, out.description));
        }
    }
    snap.add_particle_ids("ParticleIDs", p.ids());
    return snap;
}

namespace {

constexpr const char* group_name = "Checkpoint";

void add_number(io::Group& g, const std::string& name, double value) {
    g.datasets.push_back({name, 1, {value}, {}});
}
void add_integer(io::Group& g, const std::string& name, std::int64_t value) {
    g.datasets.push_back({name, 1, {}, {value}});
}
void add_named(io::Group& g, const std::string& prefix, const engine::EngineState::Named& named) {
    for (const auto& [name, values] : named)
        g.datasets.push_back({prefix + name, 1, values, {}});
}

class Reader {
public:
    Reader(std::string path, io::Group g) : path_(std::move(path)), g_(std::move(g)) {}

    const io::Dataset& get(const std::string& name) const {
        const io::Dataset* d = g_.find(name);
        if (!d)
            throw std::invalid_argument(path_ + ": not a checkpoint of this version: dataset " +
                                        std::string(group_name) + "/" + name + " is missing");
        return *d;
    }
    bool has(const std::string& name) const { return g_.find(name) != nullptr; }
    double number(const std::string& name) const {
        const auto& d = get(name);
        if (d.values.size() != 1)
            throw std::invalid_argument(path_ + ": " + name + " is not one number");
        return d.values.front();
    }
    std::int64_t integer(const std::string& name) const {
        const auto& d = get(name);
        if (d.ids.size() != 1)
            throw std::invalid_argument(path_ + ": " + name + " is not one integer");
        return d.ids.front();
    }
    std::string text(const std::string& name) const {
        const auto it = g_.texts.find(name);
        if (it == g_.texts.end())
            throw std::invalid_argument(path_ + ": text " + std::string(group_name) + "/" + name +
                                        " is missing");
        return it->second;
    }
    engine::EngineState::Named named(const std::string& prefix) const {
        engine::EngineState::Named out;
        for (const auto& d : g_.datasets)
            if (d.name.rfind(prefix, 0) == 0)
                out.emplace_back(d.name.substr(prefix.size()), d.values);
        return out;
    }

private:
    std::string path_;
    io::Group g_;
};

void require_hdf5_file(const std::string& path) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
        throw std::invalid_argument("--restart: " + path + ": no such file");
    if (!io::is_hdf5_file(path))
        throw std::invalid_argument("--restart: " + path + " is not an HDF5 file");
}

io::Group read_checkpoint_group(const std::string& path) {
    require_hdf5_file(path);
    try {
        return io::read_group(path, group_name);
    } catch (const std::exception& e) {
        throw std::invalid_argument("--restart: " + path +
                                    " is not a checkpoint this code can read (" + e.what() + ")");
    }
}

} // namespace

template <int Dim>
void write_checkpoint(const std::string& path, const engine::Simulation<Dim>& sim,
                      const std::map<std::string, std::string>& parameters, const RunState& run) {
    io::SnapshotData snap = snapshot_data(sim, parameters);
    const engine::EngineState s = sim.save_state();
    io::Group g;
    g.name = group_name;
    add_number(g, "time", s.time);
    add_number(g, "dt", s.dt);
    add_number(g, "dt_next", s.dt_next);
    add_integer(g, "steps", static_cast<std::int64_t>(s.steps));
    add_integer(g, "rebuilds", static_cast<std::int64_t>(s.rebuilds));
    add_integer(g, "density_evaluations", static_cast<std::int64_t>(s.density_evaluations));
    add_integer(g, "reruns", static_cast<std::int64_t>(s.reruns));
    add_integer(g, "bisections", static_cast<std::int64_t>(s.bisections));
    add_integer(g, "velocity_components", s.velocity_components);
    g.datasets.push_back(io::Dataset::unsigned_integers("ids", s.ids));
    add_named(g, "field.", s.columns);
    add_named(g, "neighbours.", s.neighbour_reference);
    add_named(g, "effect.", s.effects);
    add_named(g, "diagnostic.", s.diagnostics);
    std::string order; // HDF5 lists datasets by name; energy.csv keeps the scene's order
    for (const auto& [name, values] : s.diagnostics)
        order += name + "\n";
    g.texts["diagnostic_order"] = order;
    g.texts["app"] = run.app;
    g.texts["config"] = run.config;
    g.texts["outputs"] = run.outputs;
    add_integer(g, "run.snapshot_index", run.snapshot_index);
    add_integer(g, "run.energy_rows", static_cast<std::int64_t>(run.energy_rows));
    add_number(g, "run.next_output", run.next_output);
    g.datasets.push_back({"run.column_times", 1, run.column_times, {}});
    for (const auto& [name, values] : run.columns)
        g.datasets.push_back({"run.column." + name, 1, values, {}});
    for (const auto& [name, values] : run.stability)
        g.datasets.push_back({"run.stability." + name, 1, values, {}});
    snap.groups.push_back(std::move(g));
    io::write_snapshot(path, snap);
}

void verify_checkpoint(const std::string& path) {
    require_hdf5_file(path);
    try {
        const io::ChecksumReport report = io::verify_checksums(path);
        if (!report.unprotected.empty())
            std::fprintf(stderr,
                         "note: --restart %s: %zu datasets were written without checksums (an "
                         "older version); they are not verified\n",
                         path.c_str(), report.unprotected.size());
    } catch (const io::CorruptFile& e) {
        throw std::invalid_argument("--restart: " + std::string(e.what()) +
                                    "; restart from an intact copy of the checkpoint");
    }
}

Checkpoint read_checkpoint(const std::string& path) {
    const Reader r(path, read_checkpoint_group(path));
    Checkpoint cp;
    auto& s = cp.engine;
    s.time = r.number("time");
    s.dt = r.number("dt");
    s.dt_next = r.number("dt_next");
    s.steps = static_cast<std::uint64_t>(r.integer("steps"));
    s.rebuilds = static_cast<std::uint64_t>(r.integer("rebuilds"));
    s.density_evaluations = static_cast<std::uint64_t>(r.integer("density_evaluations"));
    s.reruns = static_cast<std::uint64_t>(r.integer("reruns"));
    // Checkpoints written before the count existed continue from zero.
    s.bisections = r.has("bisections") ? static_cast<std::uint64_t>(r.integer("bisections")) : 0;
    s.velocity_components = static_cast<int>(r.integer("velocity_components"));
    s.ids = r.get("ids").as_unsigned(); // older checkpoints: int64, never negative
    s.columns = r.named("field.");
    s.neighbour_reference = r.named("neighbours.");
    s.effects = r.named("effect.");
    const auto by_name = r.named("diagnostic.");
    std::istringstream order(r.text("diagnostic_order"));
    for (std::string name; std::getline(order, name);)
        for (const auto& entry : by_name)
            if (entry.first == name) s.diagnostics.push_back(entry);
    auto& run = cp.run;
    run.app = r.text("app");
    run.config = r.text("config");
    run.outputs = r.text("outputs");
    run.snapshot_index = static_cast<int>(r.integer("run.snapshot_index"));
    run.energy_rows = static_cast<std::uint64_t>(r.integer("run.energy_rows"));
    run.next_output = r.number("run.next_output");
    run.column_times = r.get("run.column_times").values;
    run.columns = r.named("run.column.");
    run.stability = r.named("run.stability."); // empty in older checkpoints: starts afresh
    return cp;
}

CheckpointOrigin checkpoint_origin(const std::string& path) {
    const Reader r(path, read_checkpoint_group(path));
    return {r.text("app"), r.text("config")};
}

template io::SnapshotData snapshot_data<1>(const engine::Simulation<1>&,
                                           const std::map<std::string, std::string>&);
template io::SnapshotData snapshot_data<2>(const engine::Simulation<2>&,
                                           const std::map<std::string, std::string>&);
template io::SnapshotData snapshot_data<3>(const engine::Simulation<3>&,
                                           const std::map<std::string, std::string>&);
template void write_checkpoint<1>(const std::string&, const engine::Simulation<1>&,
                                  const std::map<std::string, std::string>&, const RunState&);
template void write_checkpoint<2>(const std::string&, const engine::Simulation<2>&,
                                  const std::map<std::string, std::string>&, const RunState&);
template void write_checkpoint<3>(const std::string&, const engine::Simulation<3>&,
                                  const std::map<std::string, std::string>&, const RunState&);

} // namespace apps
