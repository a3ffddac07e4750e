#include "apps/common/validators.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace apps {

std::string short_number(double x) {
    if (std::isnan(x)) return "nan";
    if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", x);
    std::string s = buf;
    // 1e+308 -> 1e308, 1e-06 -> 1e-6
    const auto e = s.find('e');
    if (e != std::string::npos) {
        std::string mant = s.substr(0, e), exp = s.substr(e + 1);
        std::string sign;
        if (!exp.empty() && (exp[0] == '+' || exp[0] == '-')) {
            if (exp[0] == '-') sign = "-";
            exp.erase(0, 1);
        }
        while (exp.size() > 1 && exp[0] == '0')
            exp.erase(0, 1);
        s = mant + "e" + sign + exp;
    }
    return s;
}

namespace {

// The value as the user wrote it, quoted when it has spaces or is empty.
std::string shown(const std::string& s) {
    if (s.empty() || s.find_first_of(" \t") != std::string::npos) return "'" + s + "'";
    return s;
}

// Parses the whole string as a double; false for text, trailing garbage or
// an empty string.
bool parse_double(const std::string& s, double& x) {
    if (s.empty() || std::isspace(static_cast<unsigned char>(s.front()))) return false;
    char* end = nullptr;
    errno = 0;
    x = std::strtod(s.c_str(), &end);
    return end == s.c_str() + s.size();
}

std::string interval(double lo, double hi, Bounds b) {
    const bool ol = b & open_low, oh = b & open_high;
    if (std::isinf(hi) && std::isinf(lo)) return "a finite number";
    if (std::isinf(hi)) return std::string(ol ? "> " : ">= ") + short_number(lo);
    if (std::isinf(lo)) return std::string(oh ? "< " : "<= ") + short_number(hi);
    return std::string(ol ? "(" : "[") + short_number(lo) + ", " + short_number(hi) +
           (oh ? ")" : "]");
}

} // namespace

CLI::Validator finite_range(double lo, double hi, Bounds bounds, const std::string& why) {
    const std::string desc = interval(lo, hi, bounds);
    return CLI::Validator(
        [lo, hi, bounds, desc, why](std::string& s) -> std::string {
            double x = 0;
            if (!parse_double(s, x)) return shown(s) + " is not a number";
            if (!std::isfinite(x)) return shown(s) + " is not a finite number";
            const bool ok_lo = (bounds & open_low) ? x > lo : x >= lo;
            const bool ok_hi = (bounds & open_high) ? x < hi : x <= hi;
            if (!ok_lo || !ok_hi) {
                if (std::isinf(hi) || std::isinf(lo)) return shown(s) + " is not " + desc + why;
                return shown(s) + " is not in " + desc + why;
            }
            return {};
        },
        std::isinf(lo) && std::isinf(hi) ? "FINITE" : "NUMBER " + desc);
}

CLI::Validator finite_number() {
    return finite_range(-no_limit, no_limit);
}

CLI::Validator int_range(long long lo, long long hi) {
    const std::string desc = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    return CLI::Validator(
        [lo, hi, desc](std::string& s) -> std::string {
            std::size_t k = 0;
            if (k < s.size() && (s[k] == '-' || s[k] == '+')) ++k;
            bool digits = k < s.size();
            for (std::size_t j = k; j < s.size(); ++j)
                digits = digits && std::isdigit(static_cast<unsigned char>(s[j]));
            if (!digits) return shown(s) + " is not an integer";
            errno = 0;
            const long long v = std::strtoll(s.c_str(), nullptr, 10);
            if (errno == ERANGE || v < lo || v > hi) return s + " is not in " + desc;
            return {};
        },
        "INT in " + desc);
}

} // namespace apps
