#include "apps/common/app_main.hpp"

#include "apps/common/checkpoint.hpp"
#include "apps/common/checks.hpp"
#include "apps/common/config_check.hpp"
#include "io/atomic_file.hpp"

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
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
        if (flag == "--help" || flag == "--config" || flag == "--restart" || flag == "--overwrite")
            continue; // how the run was launched, not what it is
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

// What a restart may change: how the run is driven and recorded, never its physics.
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
                                                  "--help"};
    return std::find(allowed.begin(), allowed.end(), flag) != allowed.end();
}

// config.toml records what ran; how it was started (a restart, an overwrite)
// is not part of that, so rerunning it reproduces the run from t = 0.
std::string recorded_config(const CLI::App& app) {
    std::istringstream in(app.config_to_str(true, true));
    std::string line, out, comment;
    while (std::getline(in, line)) {
        if (!line.empty() && line.front() == '#') {
            comment += line + "\n";
            continue;
        }
        const bool launch_only = line.rfind("restart=", 0) == 0 || line.rfind("overwrite=", 0) == 0;
        if (!launch_only) out += comment + line + "\n";
        comment.clear();
    }
    return out + comment;
}

std::string listed(const std::vector<std::string>& files) {
    std::size_t snapshots = 0;
    std::string text;
    for (const auto& f : files) {
        if (f.rfind("snapshot_", 0) == 0) {
            ++snapshots;
            continue;
        }
        text += (text.empty() ? "" : ", ") + f;
    }
    if (snapshots)
        text += (text.empty() ? "" : ", ") + std::to_string(snapshots) +
                (snapshots == 1 ? " snapshot" : " snapshots");
    return text;
}

bool same_folder(const std::string& a, const std::string& b) {
    std::error_code ec;
    const bool same = std::filesystem::equivalent(a.empty() ? "." : a, b.empty() ? "." : b, ec);
    return !ec && same;
}

// Refuses, before any work, an --out that holds another run unless asked.
void check_output_folder(const CommonOptions& opt) {
    if (opt.describe) return; // writes nothing
    const auto files = run_files_in(opt.out);
    const bool continuing =
        !opt.restart.empty() &&
        same_folder(std::filesystem::path(opt.restart).parent_path().string(), opt.out);
    if (continuing && opt.overwrite)
        throw std::invalid_argument("--overwrite would remove the checkpoint that --restart " +
                                    opt.restart + " continues from");
    if (!files.empty() && !opt.overwrite && !continuing)
        throw std::invalid_argument(
            "--out " + opt.out + " holds another run's files (" + listed(files) +
            "); pass --overwrite to replace them, --restart " + opt.out +
            "/checkpoint.hdf5 to continue that run, or choose another --out");
}

} // namespace

int app_main(CLI::App& app, int argc, char** argv, CommonOptions& opt,
             const std::function<int(const Parameters&)>& body) {
    std::vector<std::string> args(argv + 1, argv + argc);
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
            const auto origin = checkpoint_origin(restart);
            const std::string self = std::filesystem::path(argv[0]).filename().string();
            if (origin.app != self)
                throw std::invalid_argument("--restart: " + restart + " is a checkpoint of " +
                                            origin.app + ", not of " + self);
            restart_config = origin.config;
        } catch (const std::exception& e) {
            std::cerr << "error: " << e.what() << "\n";
            return exit_bad_input;
        }
    }
    std::string config_file;
    if (!restart_config.empty()) { // parsed as a config file; the command line wins
        config_file = (std::filesystem::temp_directory_path() /
                       ("spmhd-restart-" + std::to_string(::getpid()) + ".toml"))
                          .string();
        io::write_text_atomic(config_file, restart_config);
        args.insert(args.begin(), {"--config", config_file});
    }
    std::vector<char*> argv2{argv[0]};
    for (auto& a : args)
        argv2.push_back(a.data());
    const int parsed = parse_strict(app, static_cast<int>(argv2.size()), argv2.data(), opt);
    if (!config_file.empty()) std::filesystem::remove(config_file);
    if (parsed >= 0) return parsed;
    try {
        std::unique_ptr<tbb::global_control> threads;
        if (opt.threads > 0)
            threads =
                std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                      static_cast<std::size_t>(opt.threads));
        check_output_folder(opt);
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
