// Checks of the parsed flags that no single flag's validator can make:
// flags that have no effect with the others given (named both), min above
// max, too many snapshots, and a run too large for the machine's memory.
// Each throws std::invalid_argument naming the flags; app_main turns that into
// exit code 2.
//
//   apps::check_common(app, opt);                   // app_main does this after parsing
//   apps::check_memory(1.125 * opt.n, 1, opt);      // before building the particles
#pragma once

#include "apps/common/mhd_options.hpp"
#include "apps/common/options.hpp"

#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace apps {

// True when `flag` was given (command line or config file) with a value other
// than its default, so that a config.toml the app wrote, which lists every
// default, never trips the "has no effect" checks.
bool set_off_default(const CLI::App& app, const std::string& flag);

// Throws naming `flag` and `because` when `flag` is set off its default.
void refuse_if_set(const CLI::App& app, const std::string& flag, const std::string& because);

// The common flags: switch parameters that the chosen switch ignores,
// min > max, and more snapshots than --max-snapshots.
void check_common(const CLI::App& app, const CommonOptions& opt);
void check_snapshot_count(const CommonOptions& opt);
// --timesteps individual with --clean-subcycles: refused, naming both.
void check_timesteps(const CLI::App& app, const CommonOptions& opt);
// The MHD flags, the same way.
void check_mhd(const CLI::App& app, const MhdOptions& mopt);
// An app whose MHD is a variant behind --mhd: with it, check_mhd; without it,
// refuse `field_flag` (the field's own flag, such as --bx) and every MHD flag.
void check_mhd_variant(const CLI::App& app, const MhdOptions& mopt, bool mhd,
                       const std::string& field_flag);

// Records a value an app resolved after parsing (a case's t-end) as the
// option's default, so that config.toml, summary.json and the snapshots carry
// what ran, exactly (the shortest %g that reads back the same double).
void record_default(CLI::App& app, const std::string& flag, double value);

// MemAvailable from /proc/meminfo in bytes (0 when unknown).
std::uint64_t memory_available();
// A rough upper estimate of a run's memory: particle store, neighbour lists
// and the step graph.
double estimated_bytes(double particles, int dim, const CommonOptions& opt);
// Refuses a run whose estimate exceeds MemAvailable (with the numbers) and
// prints the estimate of a run above 1 GB.
void check_memory(double particles, int dim, const CommonOptions& opt);

} // namespace apps
