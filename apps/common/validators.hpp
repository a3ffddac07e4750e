// CLI11 validators that refuse NaN and Inf, say "not an integer" for an
// integer flag given text, and print their bounds as plain short numbers
// ("--t-end: 0 is not > 0", "--courant: 2 is not in [1e-6, 1]").
//
//   app.add_option("--t-end", t_end)->check(apps::finite_range(0, apps::no_limit, apps::open_low));
//   app.add_option("--n", n)->check(apps::int_range(1, 1000000000));
#pragma once

#include <CLI/CLI.hpp>

#include <limits>
#include <string>

namespace apps {

inline constexpr double no_limit = std::numeric_limits<double>::infinity();

enum Bounds { closed = 0, open_low = 1, open_high = 2, open_both = 3 };

// A finite number in [lo, hi] (or the open interval the bounds say);
// lo = -no_limit or hi = no_limit leave that side unbounded.
CLI::Validator finite_range(double lo, double hi, Bounds bounds = closed,
                            const std::string& why = "");
// Any finite number (B_x, a body force, ...).
CLI::Validator finite_number();
// A whole number (written as digits, no fraction, no exponent) in [lo, hi].
CLI::Validator int_range(long long lo, long long hi);

// %g with a short exponent: 1e-6, 1e308, 0.25.
std::string short_number(double x);

} // namespace apps
