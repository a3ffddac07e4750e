// A strict pre-scan of --config files before CLI11 reads them. CLI11 alone
// ignores unknown keys and sections, keeps the first of two equal keys, reads
// garbage lines as flags and mangles malformed values; this scan refuses all
// of those with the file, the line and (for a misspelt key) the nearest valid
// key.
//
//   for (const auto& path : apps::config_paths(argc, argv))
//       apps::check_config_file(path, apps::config_keys(app));   // throws ConfigFileError
#pragma once

#include <CLI/CLI.hpp>

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace apps {

struct ConfigFileError : std::invalid_argument {
    using std::invalid_argument::invalid_argument;
};

// The files named by --config FILE or --config=FILE on the command line.
std::vector<std::string> config_paths(int argc, char** argv, const std::string& flag = "--config");

// The keys a config file may set: every configurable option's long name
// without its dashes ("t-end", "viscosity-switch", ...).
std::vector<std::string> config_keys(const CLI::App& app);

// Levenshtein distance, and the candidate nearest to `word` (empty when none
// is within about a third of its length).
std::size_t edit_distance(const std::string& a, const std::string& b);
std::string nearest_key(const std::string& word, const std::vector<std::string>& candidates);

// Checks the text of a config file (what CLI11's TOML/INI reader would take):
// every non-blank, non-comment line is `key = value` with a known key given
// once, a value that is a bare word, one quoted string or one [array]; no
// sections; no binary content. Throws ConfigFileError naming `path`, the line
// and the key. A missing or unreadable file is left to CLI11.
void check_config_text(const std::string& text, const std::string& path,
                       const std::vector<std::string>& keys);
void check_config_file(const std::string& path, const std::vector<std::string>& keys);

// The unquoted value of `key` in a config file; nullopt when the file does
// not set it or cannot be read.
std::optional<std::string> config_value(const std::string& path, const std::string& key);

} // namespace apps
