#include "apps/common/app_main.hpp"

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
Parameters resolved_parameters(const CLI::App& app) {
    Parameters params;
    for (const CLI::Option* o : app.get_options()) {
        if (o->get_name() == "--help" || o->get_name() == "--config") continue;
        std::string value;
        const auto& res = o->results();
        if (res.empty()) value = o->get_default_str();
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

std::string shell_quote(const std::string& s) {
    std::string q = "'";
    for (char c : s)
        q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}
} // namespace

int app_main(CLI::App& app, int argc, char** argv, const CommonOptions& opt,
             const std::function<int(const Parameters&)>& body) {
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int code = app.exit(e);
        return code == 0 ? 0 : exit_bad_input;
    }
    try {
        std::unique_ptr<tbb::global_control> threads;
        if (opt.threads > 0)
            threads =
                std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                      static_cast<std::size_t>(opt.threads));
        std::filesystem::create_directories(opt.out);
        prepare_outputs(opt);
        io::write_text_atomic(opt.out + "/config.toml", app.config_to_str(true, true));
        return body(resolved_parameters(app));
    } catch (const Described& d) {
        return d.exit_code;
    } catch (const std::invalid_argument& e) {
        std::cerr << "error: " << e.what() << "\n";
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
