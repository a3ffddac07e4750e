// The stability record every run keeps (issue "Hard cases stay numerically
// stable"): the checks the stability suite asserts, measured as the run goes
// and written to summary.json's "stability" entry, plus the guard rail that
// stops a run whose div B error runs away.
//
//   apps::StabilityMonitor<2> monitor(opt.divb_limit);
//   monitor.start(sim);                  // after initialise()
//   monitor.after_step(sim);             // throws engine::NumericalError on a runaway
//   summary["stability"] = monitor.report(sim);
//
// What it records, over the whole run (restarts included, via the checkpoint):
//   energy_drift      max |E(t) - E(0)| / |E(0)| of the "total" diagnostic,
//                     for scenes with no driving and no body force (else absent)
//   divb_error_mean_max, divb_error_max_max
//                     the largest mean and max h|div B|/|B| of any step (MHD)
//   divb_error_weighted_max
//                     the largest |B|^2-weighted mean of h|div B|/|B|,
//                     sum V h|div B||B| / sum V |B|^2 (V = m / rho): the part
//                     of the field that is divergence error. Particles where
//                     the field is nearly zero (a field loop's edge, where
//                     |B| falls from 1e-3 to 0) dominate the plain mean but
//                     carry no weight here, so the guard rail reads this one
//   min_separation    the smallest r_ab / local spacing of any interacting
//                     pair (engine/separation.hpp), with its ids and time,
//                     sampled every 8 steps, at every output and at the end
//   h_bisections      h solves that fell back from Newton-Raphson to bisection
//   h_reruns          steps repeated because h outgrew the neighbour lists
//   finite            false when the run stopped on a NaN or Inf
#pragma once

#include "engine/separation.hpp"
#include "engine/simulation.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <utility>
#include <vector>

namespace apps {

template <int Dim>
class StabilityMonitor {
public:
    // divb_limit: the |B|^2-weighted mean h|div B|/|B| above which after_step
    // stops the run (0: never).
    explicit StabilityMonitor(double divb_limit) : divb_limit_(divb_limit) {}

    // At t = 0, once the simulation is initialised (not on a restart: restore()).
    void start(const engine::Simulation<Dim>& sim);
    // After each step; throws engine::NumericalError naming the step, the time,
    // the value and the limit when the div B error has run away.
    void after_step(const engine::Simulation<Dim>& sim);
    // The closest pair now (the driver calls it at every output; after_step
    // samples it every `separation_every` steps, or with individual
    // timesteps at every cycle's end).
    void sample_separation(const engine::Simulation<Dim>& sim);
    static constexpr std::size_t separation_every = 8;
    nlohmann::json report(const engine::Simulation<Dim>& sim, bool finite) const;

    // For checkpoints: the running extremes as named values.
    std::vector<std::pair<std::string, std::vector<double>>> save() const;
    // An empty list (a checkpoint older than the monitor) restarts the record.
    void restore(const std::vector<std::pair<std::string, std::vector<double>>>& saved,
                 const engine::Simulation<Dim>& sim);

private:
    void sample(const engine::Simulation<Dim>& sim);
    void merge_separation(const engine::ClosestPair& c, double time);

    double divb_limit_;
    bool conservative_ = false; // energy_drift is meaningful
    double energy0_ = 0, energy_drift_ = 0;
    double divb_mean_max_ = 0, divb_max_max_ = 0, divb_weighted_max_ = 0, divb_weighted_ = 0;
    double min_separation_ = -1, min_separation_time_ = 0; // < 0: no pair yet
    double min_separation_ids_[2] = {-1, -1};
    std::size_t separation_sampled_ = 0; // the step of the last sample (individual timesteps)
};

extern template class StabilityMonitor<1>;
extern template class StabilityMonitor<2>;
extern template class StabilityMonitor<3>;

} // namespace apps
