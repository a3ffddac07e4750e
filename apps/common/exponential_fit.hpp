// Least-squares fit of ln q = log_amplitude + rate * t to samples (t, q > 0),
// with the standard error of the rate from the residuals.
//
//   const auto fit = apps::fit_exponential(driver.history("B_perp_amplitude"));
//   if (fit) decay_rate = -fit->rate;
#pragma once

#include <cmath>
#include <optional>
#include <utility>
#include <vector>

namespace apps {

struct ExponentialFit {
    double rate = 0, rate_error = 0, log_amplitude = 0;
    std::size_t samples = 0;
};

// Empty when fewer than 3 samples have q > 0 or all share one time.
inline std::optional<ExponentialFit>
fit_exponential(const std::vector<std::pair<double, double>>& samples) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
    ExponentialFit fit;
    for (const auto& [t, q] : samples) {
        if (!(q > 0)) continue;
        const double y = std::log(q);
        sx += t;
        sy += y;
        sxx += t * t;
        sxy += t * y;
        syy += y * y;
        ++fit.samples;
    }
    const double n = static_cast<double>(fit.samples);
    const double sxx_c = sxx - sx * sx / n, sxy_c = sxy - sx * sy / n, syy_c = syy - sy * sy / n;
    if (fit.samples < 3 || !(sxx_c > 0)) return std::nullopt;
    fit.rate = sxy_c / sxx_c;
    fit.log_amplitude = (sy - fit.rate * sx) / n;
    const double residual = std::max(0.0, syy_c - fit.rate * sxy_c);
    fit.rate_error = std::sqrt(residual / (n - 2) / sxx_c);
    return fit;
}

} // namespace apps
