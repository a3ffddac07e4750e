// The common main() of every app: parse flags (and --config), fix the thread
// count, write the resolved configuration next to the output, and turn bad
// input into a clear message and a non-zero exit.
//
//   int main(int argc, char** argv) {
//       CLI::App app{"sph-sod"};  apps::CommonOptions opt;
//       apps::add_common_options(app, opt, "...");
//       return apps::app_main(app, argc, argv, opt, [&](const auto& params) { ... });
//   }
#pragma once

#include "apps/common/driver.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace apps {

using Parameters = std::map<std::string, std::string>;

// With --restart FILE, the configuration recorded in the checkpoint is read
// first and the command line overrides it (run controls only). Before the body
// runs, an --out folder holding another run's files is refused unless
// --overwrite; the folder itself is only touched once the run has started.
int app_main(CLI::App& app, int argc, char** argv, CommonOptions& opt,
             const std::function<int(const Parameters&)>& body);

// Runs /usr/bin/python3 scripts/<args[0]> args[1...]; warns (does not fail)
// when plotting is unavailable.
void plot(const std::vector<std::string>& args);

// A number for a plot title: 0.2, not std::to_string's 0.200000.
inline std::string title_number(double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", x);
    return buf;
}

} // namespace apps
