#include "apps/common/checks.hpp"

#include "apps/common/validators.hpp"
#include "physics/kernels.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace apps {

namespace {

bool parse_numbers(const std::string& s, std::vector<double>& out) {
    std::string t = s;
    for (char& c : t)
        if (c == '[' || c == ']' || c == ',') c = ' ';
    std::istringstream in(t);
    std::string word;
    while (in >> word) {
        char* end = nullptr;
        const double x = std::strtod(word.c_str(), &end);
        if (end != word.c_str() + word.size()) return false;
        out.push_back(x);
    }
    return true;
}

std::string value_of(const CLI::App& app, const std::string& flag) {
    const auto res = app.get_option(flag)->reduced_results();
    std::string v;
    for (std::size_t k = 0; k < res.size(); ++k)
        v += (k ? " " : "") + res[k];
    return v;
}

} // namespace

bool set_off_default(const CLI::App& app, const std::string& flag) {
    const CLI::Option* o = app.get_option(flag);
    if (o->count() == 0) return false;
    if (o->get_expected_min() == 0) return o->as<bool>(); // a flag: off by default
    const std::string given = value_of(app, flag), def = o->get_default_str();
    std::vector<double> a, b;
    if (parse_numbers(given, a) && parse_numbers(def, b) && !a.empty()) return a != b;
    return given != def;
}

void refuse_if_set(const CLI::App& app, const std::string& flag, const std::string& because) {
    if (!set_off_default(app, flag)) return;
    const CLI::Option* o = app.get_option(flag);
    const std::string v = o->get_expected_min() == 0 ? "" : " " + value_of(app, flag);
    throw std::invalid_argument(flag + v + " has no effect " + because);
}

namespace {

// One dissipation switch's flags: the constant switch takes `value_flag`, the
// evolved ones move between `min_flag` and `max_flag`.
struct SwitchFlags {
    std::string switch_flag, choice, value_flag, min_flag, max_flag;
    std::string evolved;    // "mm97, cd10 and tp"
    std::string moves_note; // added to the refusal of value_flag
    double min, max;
    std::string min_note; // says where a defaulted min came from
};

// Refuses the flags the chosen switch ignores, and min above max.
void check_switch(const CLI::App& app, const SwitchFlags& f) {
    if (f.choice == "const") {
        for (const auto& flag : {f.min_flag, f.max_flag})
            refuse_if_set(app, flag,
                          "with " + f.switch_flag + " const (it clips the evolved switches " +
                              f.evolved + "; the constant switch takes " + f.value_flag + ")");
        return;
    }
    refuse_if_set(app, f.value_flag,
                  "with " + f.switch_flag + " " + f.choice + " (" + f.value_flag +
                      " is the constant switch's value" + f.moves_note + ")");
    if (f.min > f.max)
        throw std::invalid_argument(f.min_flag + " (" + short_number(f.min) + f.min_note +
                                    ") must not exceed " + f.max_flag + " (" + short_number(f.max) +
                                    ")");
}

} // namespace

void check_common(const CLI::App& app, const CommonOptions& opt) {
    const bool visc_const = opt.viscosity_switch == "const";
    const bool cond_const = opt.conductivity_switch == "const";
    const bool visc_min_default = opt.alpha_min < 0;
    check_switch(
        app, {"--viscosity-switch", opt.viscosity_switch, "--alpha", "--alpha-min", "--alpha-max",
              "mm97, cd10 and tp", "; the evolved switch moves between --alpha-min and --alpha-max",
              visc_min_default ? (opt.viscosity_switch == "mm97" ? 0.1 : 0.0) : opt.alpha_min,
              opt.alpha_max, visc_min_default ? ", the default of " + opt.viscosity_switch : ""});
    check_switch(app,
                 {"--conductivity-switch", opt.conductivity_switch, "--alpha-u", "--alpha-u-min",
                  "--alpha-u-max", "price08 and tp", "", opt.alpha_u_min, opt.alpha_u_max, ""});
    if (visc_const && cond_const)
        refuse_if_set(app, "--decay-sigma",
                      "with --viscosity-switch const and --conductivity-switch const (it is the "
                      "decay rate of the evolved switches)");
    check_snapshot_count(opt);
    check_timesteps(app, opt);
}

void check_timesteps(const CLI::App& app, const CommonOptions& opt) {
    const CLI::Option* subcycles = app.get_option_no_throw("--clean-subcycles");
    if (opt.timesteps != "individual" || !subcycles || subcycles->count() == 0 ||
        subcycles->as<int>() == 0)
        return;
    const bool chosen = app.get_option("--timesteps")->count() > 0;
    throw std::invalid_argument(
        "--clean-subcycles " + value_of(app, "--clean-subcycles") + " needs --timesteps global" +
        (chosen ? " (not individual)" : " (individual is this app's default)") +
        ": the cleaning subcycles walk every particle at once, and individual timesteps update "
        "only the particles whose step ends");
}

void check_snapshot_count(const CommonOptions& opt) {
    const double count = std::floor(opt.t_end / opt.dt_out * (1 + 1e-12)) + 1;
    if (count > static_cast<double>(opt.max_snapshots))
        throw std::invalid_argument("--dt-out " + short_number(opt.dt_out) + " with --t-end " +
                                    short_number(opt.t_end) + " writes " + short_number(count) +
                                    " snapshots, more than --max-snapshots " +
                                    std::to_string(opt.max_snapshots) +
                                    "; give a larger --dt-out or raise --max-snapshots");
}

void check_mhd_variant(const CLI::App& app, const MhdOptions& mopt, bool mhd,
                       const std::string& field_flag) {
    if (mhd) {
        check_mhd(app, mopt);
        return;
    }
    const std::string why = "without --mhd (the run is not magnetised)";
    refuse_if_set(app, field_flag, why);
    for (const auto& f : mhd_flags())
        refuse_if_set(app, f, why);
}

void check_mhd(const CLI::App& app, const MhdOptions& m) {
    check_switch(app, {"--resistivity-switch", m.resistivity_switch, "--alpha-b", "--alpha-b-min",
                       "--alpha-b-max", "pm05 and tp13", "", m.alpha_b_min, m.alpha_b_max, ""});
    if (m.no_cleaning)
        for (const char* f : {"--sigma", "--clean-factor", "--clean-subcycles"})
            refuse_if_set(app, f, "with --no-cleaning (it sets the divergence cleaning)");
}

void record_default(CLI::App& app, const std::string& flag, double value) {
    // The shortest form that reads back as the same double (0.03, not
    // 0.029999999999999999).
    char buf[40];
    for (int digits = 6; digits <= 17; ++digits) {
        std::snprintf(buf, sizeof buf, "%.*g", digits, value);
        if (std::strtod(buf, nullptr) == value) break;
    }
    app.get_option(flag)->default_str(buf);
}

std::uint64_t memory_available() {
    std::ifstream in("/proc/meminfo");
    std::string key;
    std::uint64_t kb = 0;
    std::string unit;
    while (in >> key >> kb >> unit)
        if (key == "MemAvailable:") return kb * 1024;
    return 0;
}

double estimated_bytes(double particles, int dim, const CommonOptions& opt) {
    // Neighbours within the kernel support (radius R h, R = 2 for the cubic,
    // 3 for the quintic), h = hfact times the spacing: the d-ball's volume in
    // spacings, about twice that in the cached pair lists.
    const double R =
        physics::kernel_radius(physics::kernel_from_name(opt.kernel)) * hfact_from(opt);
    const double ball = dim == 1   ? 2 * R
                        : dim == 2 ? std::numbers::pi * R * R
                                   : 4.0 / 3.0 * std::numbers::pi * R * R * R;
    const double per_particle =
        1000.0 + 2.0 * ball * 8.0;          // measured: 480 B 1D, 850 B 2D MHD, 1.6 kB 3D
    return particles * per_particle + 64e6; // plus the binary, TBB and HDF5
}

void check_memory(double particles, int dim, const CommonOptions& opt) {
    const double bytes = estimated_bytes(particles, dim, opt);
    const double avail = static_cast<double>(memory_available());
    auto gb = [](double b) { return short_number(std::round(b / 1e7) / 100) + " GB"; };
    if (avail > 0 && bytes > avail)
        throw std::invalid_argument("--n " + std::to_string(opt.n) + ": " +
                                    short_number(particles) + " particles need about " + gb(bytes) +
                                    " of memory, more than the " + gb(avail) +
                                    " available (MemAvailable); give a smaller --n");
    if (bytes > 1e9)
        std::cerr << "note: " << short_number(particles) << " particles, estimated memory "
                  << gb(bytes) << " (" << gb(avail) << " available)\n";
}

} // namespace apps
