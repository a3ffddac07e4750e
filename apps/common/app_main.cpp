#include "apps/common/app_main.hpp"

#include "apps/common/checks.hpp"
#include "apps/common/config_check.hpp"

#include "io/atomic_file.hpp"

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>

#ifndef SPMHD_SCRIPTS_DIR
#define SPMHD_SCRIPTS_DIR "scripts"
#endif

namespace apps {

namespace {
// CLI11 shows a vector's default as "[0,0,0]" and records given values as
// "0 0 0": record the default the way a given value reads, so that a rerun
// from config.toml records the same parameters.
std::string list_as_given(std::string s) {
    if (s.size() < 2 || s.front() != '[' || s.back() != ']') return s;
    s = s.substr(1, s.size() - 2);
    for (char& c : s)
        if (c == ',') c = ' ';
    return s;
}

Parameters resolved_parameters(const CLI::App& app) {
    Parameters params;
    for (const CLI::Option* o : app.get_options()) {
        if (o->get_name() == "--help" || o->get_name() == "--config") continue;
        std::string value;
        const auto& res = o->results();
        if (res.empty()) value = list_as_given(o->get_default_str());
        for (std::size_t k = 0; k < res.size(); ++k)
            value += (k ? " " : "") + res[k];
        if (!o->get_expected_min() && value.empty()) value = o->count() ? "true" : "false";
        std::string name = o->get_name();
        while (!name.empty() && name.front() == '-')
            name.erase(name.begin());
        params[name] = value;
    }
    return params;
}

// Parses argv strictly: the --config files are scanned first (unknown keys
// and sections, duplicates, garbage), CLI11 then parses with no config extras
// allowed (the apps' own post-parse callbacks run inside), and the common
// cross-flag checks follow. Returns -1 to go on, or the exit code.
int parse_strict(CLI::App& app, int argc, char** argv, const CommonOptions& opt) {
    app.allow_config_extras(CLI::config_extras_mode::error);
    try {
        const auto keys = config_keys(app);
        for (const auto& path : config_paths(argc, argv))
            check_config_file(path, keys);
        app.parse(argc, argv);
        check_common(app, opt);
    } catch (const CLI::ParseError& e) {
        const int code = app.exit(e);
        return code == 0 ? 0 : exit_bad_input;
    } catch (const std::invalid_argument& e) {
        std::cerr << "error: " << e.what() << "\n";
        return exit_bad_input;
    }
    return -1;
}

std::string shell_quote(const std::string& s) {
    std::string q = "'";
    for (char c : s)
        q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}
} // namespace

int app_main(CLI::App& app, int argc, char** argv, const CommonOptions& opt,
             const std::function<int(const Parameters&)>& body) {
    if (const int code = parse_strict(app, argc, argv, opt); code >= 0) return code;
    try {
        std::unique_ptr<tbb::global_control> threads;
        if (opt.threads > 0)
            threads =
                std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                      static_cast<std::size_t>(opt.threads));
        std::filesystem::create_directories(opt.out);
        io::write_text_atomic(opt.out + "/config.toml", app.config_to_str(true, true));
        return body(resolved_parameters(app));
    } catch (const Described& d) {
        return d.exit_code;
    } catch (const std::invalid_argument& e) {
        std::cerr << "error: " << e.what() << "\n";
        return exit_bad_input;
    } catch (const std::bad_alloc&) {
        std::cerr << "error: out of memory building or running this problem; give a smaller --n\n";
        return exit_bad_input;
    } catch (const std::exception& e) {
        std::cerr << "error: " << e.what() << "\n";
        return exit_io_error;
    }
}

void plot(const std::vector<std::string>& args) {
    if (args.empty()) return;
    std::string cmd =
        "/usr/bin/python3 " + shell_quote(std::string(SPMHD_SCRIPTS_DIR) + "/" + args[0]);
    for (std::size_t k = 1; k < args.size(); ++k)
        cmd += " " + shell_quote(args[k]);
    if (std::system(cmd.c_str()) != 0)
        std::cerr << "warning: plotting failed (" << cmd << "); the data files are written\n";
}

} // namespace apps
