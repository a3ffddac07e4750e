#include "apps/common/app_main.hpp"

#include "apps/common/checkpoint.hpp"
#include "apps/common/checks.hpp"
#include "apps/common/config_check.hpp"
#include "apps/common/run_folder.hpp"
#include "io/atomic_file.hpp"
#include "io/output_folder.hpp"

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>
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
        const std::string& flag = o->get_name();
        if (flag.empty() || flag == "--help" || flag == "--config" || flag == "--restart" ||
            flag == "--overwrite")
            continue; // how the run was launched (or hidden: the --app that wrote a config)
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

namespace {

// The value of --flag VALUE or --flag=VALUE on the command line ("" if absent).
std::string flag_value(const std::vector<std::string>& args, const std::string& flag) {
    for (std::size_t k = 0; k < args.size(); ++k) {
        if (args[k] == flag && k + 1 < args.size()) return args[k + 1];
        if (args[k].rfind(flag + "=", 0) == 0) return args[k].substr(flag.size() + 1);
    }
    return "";
}

std::vector<std::string> given_flags(const std::vector<std::string>& args) {
    std::vector<std::string> flags;
    for (const auto& a : args)
        if (a.rfind("--", 0) == 0 && a.size() > 2) flags.push_back(a.substr(0, a.find('=')));
    return flags;
}

// What a restart may change: how the run is driven and recorded, never its
// physics (the timestep scheme only where every particle is at one time:
// Simulation::restore_state refuses the rest).
bool is_run_control(const std::string& flag) {
    static const std::vector<std::string> allowed{"--restart",
                                                  "--out",
                                                  "--threads",
                                                  "--t-end",
                                                  "--dt-out",
                                                  "--quiet",
                                                  "--no-plot",
                                                  "--no-snapshots",
                                                  "--trace",
                                                  "--graph-json",
                                                  "--schedule",
                                                  "--max-steps",
                                                  "--checkpoint-every",
                                                  "--checkpoint-dt",
                                                  "--overwrite",
                                                  "--max-snapshots",
                                                  "--divb-limit",
                                                  "--timestep-bins",
                                                  "--timesteps",
                                                  "--timestep-levels",
                                                  "--help"};
    return std::find(allowed.begin(), allowed.end(), flag) != allowed.end();
}

// config.toml records what ran; how it was started (a restart, an overwrite)
// is not part of that, so rerunning it reproduces the run from t = 0.
std::string recorded_config(const CLI::App& app) {
    std::istringstream in(app.config_to_str(true, true));
    std::string line, out, comment, app_line;
    while (std::getline(in, line)) {
        if (!line.empty() && line.front() == '#') {
            comment += line + "\n";
            continue;
        }
        const bool launch_only = line.rfind("restart=", 0) == 0 || line.rfind("overwrite=", 0) == 0;
        if (line.rfind("app=", 0) == 0)
            app_line = "# The app that wrote this file: another app refuses it.\n" + line + "\n";
        else if (!launch_only)
            out += comment + line + "\n";
        comment.clear();
    }
    return app_line + out + comment;
}

// A config file records the app that wrote it (a hidden --app option, so that
// the strict parse accepts the key); another app's file is refused before its
// values are parsed (they may not even be valid for this app).
void check_recorded_app(const std::string& self, const std::vector<std::string>& configs) {
    for (const auto& path : configs) {
        const auto recorded = config_value(path, "app");
        if (!recorded || *recorded == self) continue;
        throw std::invalid_argument("--config " + path + " was written by " + *recorded + ", not " +
                                    self + ": run it with " + *recorded +
                                    " (an app's config.toml holds that app's options)");
    }
}

} // namespace

int app_main(CLI::App& app, int argc, char** argv, CommonOptions& opt,
             const std::function<int(const Parameters&)>& body) {
    std::vector<std::string> args(argv + 1, argv + argc);
    const std::string self = std::filesystem::path(argv[0]).filename().string();
    const std::vector<std::string> user_configs = config_paths(argc, argv);
    std::string restart_config; // the checkpoint's configuration, read under --restart
    if (const std::string restart = flag_value(args, "--restart"); !restart.empty()) {
        const auto flags = given_flags(args);
        for (const auto& f : flags)
            if (!is_run_control(f)) {
                std::cerr << "error: " << f
                          << " cannot change on --restart: a restart continues the run recorded in "
                          << restart
                          << " with its configuration (only run controls such as --t-end, --out, "
                             "--threads, --max-steps may change; to change the physics, start a "
                             "new run)\n";
                return exit_bad_input;
            }
        try {
            verify_checkpoint(restart); // every dataset's checksum, before any of it is used
            const auto origin = checkpoint_origin(restart);
            if (origin.app != self)
                throw std::invalid_argument("--restart: " + restart + " is a checkpoint of " +
                                            origin.app + ", not of " + self);
            restart_config = origin.config;
        } catch (const std::exception& e) {
            std::cerr << "error: " << e.what() << "\n";
            return exit_bad_input;
        }
        // A restart continues in the folder that holds the checkpoint now, not
        // the one the run was started in (it may have been moved or copied).
        if (std::find(flags.begin(), flags.end(), "--out") == flags.end())
            args.insert(args.end(), {"--out", io::folder_of(restart)});
    }
    std::string recorded_app = self;
    app.add_option("--app", recorded_app, "the app that wrote a config file")
        ->group("") // hidden: config.toml records it, a user never gives it
        ->capture_default_str();
    std::string config_file;
    if (!restart_config.empty()) { // parsed as a config file; the command line wins
        config_file = (std::filesystem::temp_directory_path() /
                       ("spmhd-restart-" + std::to_string(::getpid()) + ".toml"))
                          .string();
        io::write_text_atomic(config_file, restart_config);
        args.insert(args.begin(), {"--config", config_file});
    }
    try {
        check_recorded_app(self, user_configs);
    } catch (const std::invalid_argument& e) {
        std::cerr << "error: " << e.what() << "\n";
        return exit_bad_input;
    }
    std::vector<char*> argv2{argv[0]};
    for (auto& a : args)
        argv2.push_back(a.data());
    const int parsed = parse_strict(app, static_cast<int>(argv2.size()), argv2.data(), opt);
    if (!config_file.empty()) std::filesystem::remove(config_file);
    if (parsed >= 0) return parsed;
    try {
        if (recorded_app != self) // given on the command line: the hidden flag is no flag
            throw std::invalid_argument("--app " + recorded_app + ": unknown flag");
        if (opt.out.empty())
            throw std::invalid_argument("--out: the output folder must not be empty (give a "
                                        "folder name, such as out/run)");
        opt.inputs.insert(opt.inputs.end(), user_configs.begin(), user_configs.end());
        if (!opt.restart.empty()) opt.inputs.push_back(opt.restart);
        std::unique_ptr<tbb::global_control> threads;
        if (opt.threads > 0)
            threads =
                std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                      static_cast<std::size_t>(opt.threads));
        check_run_folder(opt);
        prepare_outputs(opt);
        opt.config_text = recorded_config(app);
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

namespace {
std::set<std::string> names_in(const std::string& folder) {
    std::set<std::string> names;
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(folder, ec))
        names.insert(entry.path().filename().string());
    return names;
}
} // namespace

void plot(const std::vector<std::string>& args) {
    if (args.empty()) return;
    // What a plotting script writes into the run's folder is the run's too:
    // its --out file is listed before it runs, anything else new after.
    io::OutputFolder* folder = io::current_folder();
    const std::set<std::string> before =
        folder ? names_in(folder->path()) : std::set<std::string>{};
    try {
        for (std::size_t k = 1; k < args.size(); ++k)
            if (args[k - 1] == "--out") io::claim_output(args[k]);
    } catch (const io::WriteError& e) { // a user's file of that name: not replaced
        std::cerr << "warning: plot skipped: " << e.what() << "\n";
        return;
    }
    std::string cmd =
        "/usr/bin/python3 " + shell_quote(std::string(SPMHD_SCRIPTS_DIR) + "/" + args[0]);
    for (std::size_t k = 1; k < args.size(); ++k)
        cmd += " " + shell_quote(args[k]);
    if (std::system(cmd.c_str()) != 0)
        std::cerr << "warning: plotting failed (" << cmd << "); the data files are written\n";
    if (!folder) return;
    for (const std::string& name : names_in(folder->path()))
        if (!before.contains(name) && name.find(".tmp.") == std::string::npos)
            folder->adopt((std::filesystem::path(folder->path()) / name).string()); // new: ours
}

} // namespace apps
