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

void check_common(const CLI::App& app, const CommonOptions& opt) {
    const bool visc_const = opt.viscosity_switch == "const";
    const bool cond_const = opt.conductivity_switch == "const";
    if (visc_const) {
        for (const char* f : {"--alpha-min", "--alpha-max"})
            refuse_if_set(app, f,
                          "with --viscosity-switch const (it clips the evolved switches mm97, "
                          "cd10 and tp; the constant switch takes --alpha)");
    } else {
        refuse_if_set(app, "--alpha",
                      "with --viscosity-switch " + opt.viscosity_switch +
                          " (--alpha is the constant switch's value; the evolved switch moves "
                          "between --alpha-min and --alpha-max)");
        const double lo = opt.alpha_min >= 0               ? opt.alpha_min
                          : opt.viscosity_switch == "mm97" ? 0.1
                                                           : 0.0;
        if (lo > opt.alpha_max)
            throw std::invalid_argument(
                "--alpha-min (" + short_number(lo) +
                (opt.alpha_min < 0 ? ", the default of " + opt.viscosity_switch : std::string()) +
                ") must not exceed --alpha-max (" + short_number(opt.alpha_max) + ")");
    }
    if (cond_const) {
        for (const char* f : {"--alpha-u-min", "--alpha-u-max"})
            refuse_if_set(app, f,
                          "with --conductivity-switch const (it clips the evolved switches "
                          "price08 and tp; the constant switch takes --alpha-u)");
    } else {
        refuse_if_set(app, "--alpha-u",
                      "with --conductivity-switch " + opt.conductivity_switch +
                          " (--alpha-u is the constant switch's value)");
        if (opt.alpha_u_min > opt.alpha_u_max)
            throw std::invalid_argument("--alpha-u-min (" + short_number(opt.alpha_u_min) +
                                        ") must not exceed --alpha-u-max (" +
                                        short_number(opt.alpha_u_max) + ")");
    }
    if (visc_const && cond_const)
        refuse_if_set(app, "--decay-sigma",
                      "with --viscosity-switch const and --conductivity-switch const (it is the "
                      "decay rate of the evolved switches)");
    check_snapshot_count(opt);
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

void check_mhd(const CLI::App& app, const MhdOptions& m) {
    if (m.resistivity_switch == "const") {
        for (const char* f : {"--alpha-b-min", "--alpha-b-max"})
            refuse_if_set(app, f,
                          "with --resistivity-switch const (it clips the evolved switches pm05 "
                          "and tp13; the constant switch takes --alpha-b)");
    } else {
        refuse_if_set(app, "--alpha-b",
                      "with --resistivity-switch " + m.resistivity_switch +
                          " (--alpha-b is the constant switch's value)");
        if (m.alpha_b_min > m.alpha_b_max)
            throw std::invalid_argument("--alpha-b-min (" + short_number(m.alpha_b_min) +
                                        ") must not exceed --alpha-b-max (" +
                                        short_number(m.alpha_b_max) + ")");
    }
    if (m.no_cleaning)
        for (const char* f : {"--sigma", "--clean-factor"})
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
    const auto kernel = physics::kernel_from_name(opt.kernel);
    const double hfact = opt.hfact > 0 ? opt.hfact : physics::kernel_default_hfact(kernel);
    const double R = physics::kernel_radius(kernel) * hfact;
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
