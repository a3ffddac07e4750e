// Radial profiles about the origin for the blast and implosion problems
// (sph-sedov, sph-noh): mass-weighted bin means of a particle quantity, and
// per-particle rows for the plots.
//
//   const auto bins = apps::radial_bins<3>(sim.particles(), 0.5 * dx, 0.5,
//                                          [&](std::size_t i) { return rho[i]; });
//   double r_peak = bins.radius[bins.argmax()];
#pragma once

#include "engine/particles.hpp"

#include <cmath>
#include <cstddef>
#include <vector>

namespace apps {

struct RadialBins {
    std::vector<double> radius; // mass-weighted mean radius of the bin
    std::vector<double> value;  // mass-weighted mean of the quantity
    std::vector<double> mass;   // 0 for an empty bin
    // The non-empty bin with the largest value (the first of equal ones).
    std::size_t argmax() const {
        std::size_t best = 0;
        for (std::size_t k = 0; k < value.size(); ++k)
            if (mass[k] > 0 && (mass[best] == 0 || value[k] > value[best])) best = k;
        return best;
    }
};

template <int Dim>
double radius_of(const engine::Particles<Dim>& p, std::size_t i) {
    double r2 = 0;
    for (int d = 0; d < Dim; ++d) {
        const double x = p.col(engine::Field::position, d)[i];
        r2 += x * x;
    }
    return std::sqrt(r2);
}

// Bins [k w, (k + 1) w) for r < r_max.
template <int Dim, class Quantity>
RadialBins radial_bins(const engine::Particles<Dim>& p, double width, double r_max,
                       Quantity quantity) {
    const auto bins = static_cast<std::size_t>(std::ceil(r_max / width));
    RadialBins out{std::vector<double>(bins, 0.0), std::vector<double>(bins, 0.0),
                   std::vector<double>(bins, 0.0)};
    const double* m = p.col(engine::Field::mass);
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double r = radius_of<Dim>(p, i);
        if (!(r < r_max)) continue;
        const auto k = static_cast<std::size_t>(r / width);
        out.radius[k] += m[i] * r;
        out.value[k] += m[i] * quantity(i);
        out.mass[k] += m[i];
    }
    for (std::size_t k = 0; k < bins; ++k)
        if (out.mass[k] > 0) {
            out.radius[k] /= out.mass[k];
            out.value[k] /= out.mass[k];
        }
    return out;
}

} // namespace apps
