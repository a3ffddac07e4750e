// Checkpoints: a snapshot (so yt still opens it) plus a "Checkpoint" group
// with the engine's whole state and the run loop's own, so that a restarted
// run is bitwise the same as one never stopped.
//
//   apps::RunState run{...};
//   apps::write_checkpoint("out/checkpoint.hdf5", sim, parameters, run);   // atomic
//   auto cp = apps::read_checkpoint("out/checkpoint.hdf5");
//   sim.restore_state(cp.engine);
#pragma once

#include "engine/engine_state.hpp"
#include "engine/simulation.hpp"
#include "io/snapshot.hpp"

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace apps {

// What the run loop itself must remember across a restart.
struct RunState {
    std::string app;               // refuses a checkpoint of another app
    std::string config;            // the resolved config.toml of the run
    int snapshot_index = 0;        // the next snapshot's number
    double next_output = 0;        // the next snapshot's time, exactly
    std::uint64_t energy_rows = 0; // energy.csv rows written up to this state
    std::string outputs;           // summary.json's "outputs" so far (JSON text)
    // App columns of energy.csv per step: (times, values), exact.
    std::vector<std::pair<std::string, std::vector<double>>> columns;
    std::vector<double> column_times;
    // The stability monitor's running extremes (apps/common/stability.hpp).
    std::vector<std::pair<std::string, std::vector<double>>> stability;
};

struct Checkpoint {
    engine::EngineState engine;
    RunState run;
};

// The particle store as a SWIFT-layout snapshot (what every snapshot holds).
template <int Dim>
io::SnapshotData snapshot_data(const engine::Simulation<Dim>& sim,
                               const std::map<std::string, std::string>& parameters);

template <int Dim>
void write_checkpoint(const std::string& path, const engine::Simulation<Dim>& sim,
                      const std::map<std::string, std::string>& parameters, const RunState& run);

// Reads every dataset of the file and checks its checksum (io::verify_checksums)
// before any of it is used: throws std::invalid_argument naming the file and
// the dataset that fails. A checkpoint written before checksums existed is
// let through with a note on stderr.
void verify_checkpoint(const std::string& path);

// Throws std::invalid_argument naming the file when it is not a checkpoint.
Checkpoint read_checkpoint(const std::string& path);
// The app and the resolved configuration recorded in a checkpoint (for --restart).
struct CheckpointOrigin {
    std::string app, config;
};
CheckpointOrigin checkpoint_origin(const std::string& path);

} // namespace apps
