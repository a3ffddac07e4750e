#include "apps/common/config_check.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

namespace apps {

std::vector<std::string> config_paths(int argc, char** argv, const std::string& flag) {
    std::vector<std::string> paths;
    for (int k = 1; k < argc; ++k) {
        const std::string a = argv[k];
        if (a == "--") break;
        if (a == flag && k + 1 < argc)
            paths.emplace_back(argv[++k]);
        else if (a.rfind(flag + "=", 0) == 0)
            paths.push_back(a.substr(flag.size() + 1));
    }
    return paths;
}

std::vector<std::string> config_keys(const CLI::App& app) {
    std::vector<std::string> keys;
    for (const CLI::Option* o : app.get_options()) {
        if (!o->get_configurable()) continue;
        for (const auto& name : o->get_lnames())
            keys.push_back(name);
    }
    return keys;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j)
        row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diag = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t up = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] != b[j - 1])});
            diag = up;
        }
    }
    return row[b.size()];
}

std::string nearest_key(const std::string& word, const std::vector<std::string>& candidates) {
    std::string best;
    std::size_t best_d = std::max<std::size_t>(3, word.size() / 3) + 1;
    for (const auto& c : candidates) {
        const std::size_t d = edit_distance(word, c);
        if (d < best_d) best_d = d, best = c;
    }
    return best;
}

namespace {

std::string trim(const std::string& s) {
    const auto b = s.find_first_not_of(" \t\r");
    if (b == std::string::npos) return {};
    const auto e = s.find_last_not_of(" \t\r");
    return s.substr(b, e - b + 1);
}

// A key or value without its surrounding quotes, if it has them.
std::string unquoted(const std::string& s) {
    if (s.size() > 1 && (s.front() == '"' || s.front() == '\'') && s.back() == s.front())
        return s.substr(1, s.size() - 2);
    return s;
}

bool key_char(char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.';
}

// Empty when `value` is one bare word, one quoted string or one [array] of
// those, with at most a trailing # comment; otherwise what is wrong.
std::string value_problem(const std::string& value) {
    if (value.empty()) return "has no value";
    const char q = value.front();
    std::string rest;
    if (q == '"' || q == '\'') {
        const auto close = value.find(q, 1);
        if (close == std::string::npos) return "has an unclosed quote";
        rest = trim(value.substr(close + 1));
    } else if (q == '[') {
        const auto close = value.find(']');
        if (close == std::string::npos) return "has an unclosed [array]";
        const std::string inner = value.substr(1, close - 1);
        if (inner.find_first_of("=[") != std::string::npos) return "is a malformed array";
        rest = trim(value.substr(close + 1));
    } else {
        const auto end = value.find_first_of(" \t#");
        const std::string word = value.substr(0, end);
        if (word.find_first_of("=\"'[]") != std::string::npos)
            return "is malformed (one number, word, \"quoted string\" or [array] per line)";
        rest = end == std::string::npos ? "" : trim(value.substr(end));
    }
    if (!rest.empty() && rest.front() != '#')
        return "is malformed: '" + rest +
               "' follows the value (one key = value per line; # starts a comment)";
    return {};
}

} // namespace

void check_config_text(const std::string& text, const std::string& path,
                       const std::vector<std::string>& keys) {
    // Binary content: NUL or other control bytes, which no config file holds.
    for (std::size_t k = 0; k < text.size(); ++k) {
        const auto c = static_cast<unsigned char>(text[k]);
        if (c == 0 || (c < 0x20 && c != '\n' && c != '\r' && c != '\t') || c == 0x7f)
            throw ConfigFileError(path + ": not a text config file (control byte 0x" +
                                  [c] {
                                      char b[8];
                                      std::snprintf(b, sizeof b, "%02x", c);
                                      return std::string(b);
                                  }() +
                                  " at byte " + std::to_string(k) +
                                  "); expected TOML lines key = value");
    }
    std::istringstream in(text);
    std::string raw;
    std::map<std::string, int> seen; // key -> line
    int line_no = 0, entries = 0;
    while (std::getline(in, raw)) {
        ++line_no;
        const std::string line = trim(raw);
        const std::string where = path + ":" + std::to_string(line_no) + ": ";
        if (line.empty() || line.front() == '#' || line.front() == ';') continue;
        if (line.front() == '[') {
            const std::string name = trim(line.substr(1, line.find(']') - 1));
            if (name == "default" || name == "[default]") continue; // CLI11's top level
            throw ConfigFileError(where + "unknown section [" + name +
                                  "]; this app takes no sections, every key is top-level");
        }
        const auto eq = line.find('=');
        const std::string key = unquoted(trim(line.substr(0, eq)));
        if (eq == std::string::npos) {
            if (std::find(keys.begin(), keys.end(), key) != keys.end())
                throw ConfigFileError(where + "'" + key + "' has no value; write '" + key +
                                      " = true'");
            throw ConfigFileError(where + "'" +
                                  (line.size() > 60 ? line.substr(0, 60) + "..." : line) +
                                  "' is not a 'key = value' line");
        }
        if (key.empty() || !std::all_of(key.begin(), key.end(), key_char))
            throw ConfigFileError(where + "'" + key + "' is not a valid key");
        if (std::find(keys.begin(), keys.end(), key) == keys.end()) {
            const std::string near = nearest_key(key, keys);
            throw ConfigFileError(where + "unknown key '" + key + "'" +
                                  (near.empty() ? std::string(" (see --help for the keys)")
                                                : "; did you mean '" + near + "'?"));
        }
        if (const auto it = seen.find(key); it != seen.end())
            throw ConfigFileError(where + "key '" + key + "' is given twice (first on line " +
                                  std::to_string(it->second) + ")");
        seen[key] = line_no;
        const std::string problem = value_problem(trim(line.substr(eq + 1)));
        if (!problem.empty())
            throw ConfigFileError(where + "the value of '" + key + "' " + problem);
        ++entries;
    }
    (void)entries;
}

void check_config_file(const std::string& path, const std::vector<std::string>& keys) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return; // CLI11 reports a missing file
    std::ostringstream os;
    os << in.rdbuf();
    check_config_text(os.str(), path, keys);
}

std::optional<std::string> config_value(const std::string& path, const std::string& key) {
    std::ifstream in(path);
    for (std::string line; std::getline(in, line);) {
        const auto eq = line.find('=');
        if (eq != std::string::npos && unquoted(trim(line.substr(0, eq))) == key)
            return unquoted(trim(line.substr(eq + 1)));
    }
    return std::nullopt;
}

} // namespace apps
