// Equations of state: P(rho, u) and the sound speed.
#pragma once

#include <cmath>

namespace physics {

struct AdiabaticEos {
    double gamma;
    double pressure(double rho, double u) const { return (gamma - 1.0) * rho * u; }
    double sound_speed(double rho, double u) const {
        return std::sqrt(gamma * pressure(rho, u) / rho);
    }
};

struct IsothermalEos {
    double cs;
    double pressure(double rho, double /*u*/) const { return cs * cs * rho; }
    double sound_speed(double, double) const { return cs; }
};

} // namespace physics
