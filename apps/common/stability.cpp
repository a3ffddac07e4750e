#include "apps/common/stability.hpp"

#include "engine/checks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace apps {

namespace {
// sum V h|div B||B| / sum V |B|^2 over the particles, in index order.
template <int Dim>
double weighted_divb_error(const engine::Particles<Dim>& p) {
    using engine::Field;
    const double *m = p.col(Field::mass), *rho = p.col(Field::density),
                 *h = p.col(Field::smoothing_length), *divb = p.col(Field::div_B);
    const double* brho[3] = {p.col(Field::B_over_rho, 0), p.col(Field::B_over_rho, 1),
                             p.col(Field::B_over_rho, 2)};
    double error = 0, norm = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        double B2 = 0;
        for (int c = 0; c < 3; ++c)
            B2 += rho[i] * brho[c][i] * rho[i] * brho[c][i];
        const double V = m[i] / rho[i];
        error += V * h[i] * std::fabs(divb[i]) * std::sqrt(B2);
        norm += V * B2;
    }
    return norm > 0 ? error / norm : 0.0;
}
} // namespace

template <int Dim>
void StabilityMonitor<Dim>::start(const engine::Simulation<Dim>& sim) {
    // Driving and body forces inject energy the "total" column does not count.
    conservative_ = !sim.scene().driving && !sim.scene().body_force &&
                    sim.diagnostics().has("total") && sim.diagnostics()["total"] != 0;
    energy0_ = conservative_ ? sim.diagnostics()["total"] : 0;
    energy_drift_ = 0;
    divb_mean_max_ = divb_max_max_ = divb_weighted_max_ = divb_weighted_ = 0;
    min_separation_ = -1;
    separation_sampled_ = sim.steps();
    sample(sim);
}

template <int Dim>
void StabilityMonitor<Dim>::sample(const engine::Simulation<Dim>& sim) {
    const auto& d = sim.diagnostics();
    if (conservative_)
        energy_drift_ =
            std::max(energy_drift_, std::fabs(d["total"] - energy0_) / std::fabs(energy0_));
    if (d.has("divb_error_mean")) {
        divb_mean_max_ = std::max(divb_mean_max_, d["divb_error_mean"]);
        divb_max_max_ = std::max(divb_max_max_, d["divb_error_max"]);
        divb_weighted_ = weighted_divb_error(sim.particles());
        divb_weighted_max_ = std::max(divb_weighted_max_, divb_weighted_);
    }
    // The pair walk costs about a tenth of a step (Sedov 32^3: 7 of 55 ms),
    // so it runs every few steps (by step number: a restart samples the same
    // steps), at every output and, for the report, at the end. Individual
    // timesteps: at the first cycle's end (every particle, and its list, at
    // one time) at least that many substeps after the last sample.
    const bool individual = sim.scene().numerics.individual_timesteps;
    if (individual ? sim.steps() >= separation_sampled_ + separation_every
                   : sim.steps() % separation_every == 0) {
        sample_separation(sim);
        separation_sampled_ = sim.steps();
    }
}

template <int Dim>
void StabilityMonitor<Dim>::sample_separation(const engine::Simulation<Dim>& sim) {
    merge_separation(engine::closest_pair(sim), sim.time());
}

template <int Dim>
void StabilityMonitor<Dim>::merge_separation(const engine::ClosestPair& c, double time) {
    if (c.found() && (min_separation_ < 0 || c.ratio < min_separation_)) {
        min_separation_ = c.ratio;
        min_separation_time_ = time;
        min_separation_ids_[0] = static_cast<double>(c.id_a);
        min_separation_ids_[1] = static_cast<double>(c.id_b);
    }
}

template <int Dim>
void StabilityMonitor<Dim>::after_step(const engine::Simulation<Dim>& sim) {
    // Within a cycle of individual timesteps the particles are at different
    // times (and the diagnostics are the cycle start's): nothing to sample.
    if (!sim.synchronised()) return;
    sample(sim);
    const auto& d = sim.diagnostics();
    if (divb_limit_ > 0 && d.has("divb_error_mean") && !(divb_weighted_ <= divb_limit_)) {
        std::ostringstream os;
        os << "the div B error ran away: the |B|^2-weighted mean h|div B|/|B| = " << divb_weighted_
           << " (plain mean " << d["divb_error_mean"] << ", max " << d["divb_error_max"]
           << ") at step " << sim.steps() << " (t = " << sim.time() << ") is above --divb-limit "
           << divb_limit_;
        throw engine::NumericalError(os.str());
    }
}

template <int Dim>
nlohmann::json StabilityMonitor<Dim>::report(const engine::Simulation<Dim>& sim,
                                             bool finite) const {
    const auto& st = sim.stats();
    nlohmann::json r = {{"finite", finite},
                        {"h_bisections", st.bisections},
                        {"h_reruns", st.reruns},
                        {"steps", sim.steps()}};
    if (conservative_) r["energy_drift"] = energy_drift_;
    if (sim.diagnostics().has("divb_error_mean")) {
        r["divb_error_mean_max"] = divb_mean_max_;
        r["divb_error_max_max"] = divb_max_max_;
        r["divb_error_weighted_max"] = divb_weighted_max_;
        r["divb_limit"] = divb_limit_;
    }
    // The last state is sampled for the report only, so that the saved
    // record (the checkpoint's) is the same whether or not the run ends here.
    StabilityMonitor last = *this;
    if (sim.synchronised()) last.sample_separation(sim); // else positions of several times
    if (last.min_separation_ >= 0)
        r["min_separation"] = {{"over_local_spacing", last.min_separation_},
                               {"time", last.min_separation_time_},
                               {"ids",
                                {static_cast<std::uint64_t>(last.min_separation_ids_[0]),
                                 static_cast<std::uint64_t>(last.min_separation_ids_[1])}}};
    return r;
}

template <int Dim>
std::vector<std::pair<std::string, std::vector<double>>> StabilityMonitor<Dim>::save() const {
    return {
        {"conservative", {conservative_ ? 1.0 : 0.0}},
        {"energy", {energy0_, energy_drift_}},
        {"divb", {divb_mean_max_, divb_max_max_, divb_weighted_max_, divb_weighted_}},
        {"separation",
         {min_separation_, min_separation_time_, min_separation_ids_[0], min_separation_ids_[1]}},
        {"separation sampled", {static_cast<double>(separation_sampled_)}}};
}

template <int Dim>
void StabilityMonitor<Dim>::restore(
    const std::vector<std::pair<std::string, std::vector<double>>>& saved,
    const engine::Simulation<Dim>& sim) {
    auto find = [&](const std::string& name, std::size_t size) -> const std::vector<double>* {
        for (const auto& [n, v] : saved)
            if (n == name && v.size() == size) return &v;
        return nullptr;
    };
    const auto *c = find("conservative", 1), *e = find("energy", 2), *d = find("divb", 4),
               *s = find("separation", 4);
    if (!c || !e || !d || !s) { // an older checkpoint: the record starts here
        std::fprintf(stderr, "note: the checkpoint holds no stability record (an older "
                             "version); summary.json's record starts at this restart\n");
        start(sim);
        return;
    }
    conservative_ = (*c)[0] != 0;
    energy0_ = (*e)[0];
    energy_drift_ = (*e)[1];
    divb_mean_max_ = (*d)[0];
    divb_max_max_ = (*d)[1];
    divb_weighted_max_ = (*d)[2];
    divb_weighted_ = (*d)[3];
    min_separation_ = (*s)[0];
    min_separation_time_ = (*s)[1];
    min_separation_ids_[0] = (*s)[2];
    min_separation_ids_[1] = (*s)[3];
    const auto* sampled = find("separation sampled", 1); // none before individual timesteps
    separation_sampled_ = sampled ? static_cast<std::size_t>((*sampled)[0]) : sim.steps();
}

template class StabilityMonitor<1>;
template class StabilityMonitor<2>;
template class StabilityMonitor<3>;

} // namespace apps
