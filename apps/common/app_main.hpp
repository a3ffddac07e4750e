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

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace apps {

using Parameters = std::map<std::string, std::string>;

int app_main(CLI::App& app, int argc, char** argv, const CommonOptions& opt,
             const std::function<int(const Parameters&)>& body);

// Runs /usr/bin/python3 scripts/<args[0]> args[1...]; warns (does not fail)
// when plotting is unavailable.
void plot(const std::vector<std::string>& args);

} // namespace apps
