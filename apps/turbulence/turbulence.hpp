// Driven isothermal turbulence in a periodic unit cube (Price & Federrath
// 2010; Tricco, Price & Federrath 2016; docs/references.md): rho0 = 1, c_s = 1,
// stochastic solenoidal driving at 1 <= |k| L / 2 pi <= 3 with correlation
// time T = L / (2 M c_s), and in the magnetised runs a uniform seed field B_z.
//
//   auto cfg = apps::turbulence::forcing_for(10.0, 1.0);   // Mach 10, c_s = 1
//   auto particles = apps::turbulence::make_lattice(32, 1.2, 1.4142e-5);
#pragma once

#include "engine/simulation.hpp"

#include <optional>
#include <utility>
#include <vector>

namespace apps::turbulence {

constexpr double box_length = 1.0;
constexpr double rho0 = 1.0;

// c_h = 10 sqrt(c_s^2 + v_A^2): at Mach 10 with a weak field the fast speed is
// c_s, ten times below the flow speed, and cleaning at c_s cannot keep up with
// the divergence the flow makes. Measured at 32^3, 2 T (tp13): mean
// h|div B|/|B| 0.158 with factor 1, 0.069 with 10, for 2.6 % more steps.
constexpr double default_clean_factor = 10.0;

engine::Box<3> box();

// T = L / (2 M c_s): Federrath's turnover time, the driving's correlation time.
double turnover_time(double mach, double sound_speed);

// The rms driving acceleration that saturates the rms Mach number near `mach`,
// drive_coefficient M^2 c_s^2 / L (the turbulent acceleration v^2 / l at the
// driving scale l = L/2 is 2 M^2 c_s^2 / L; the coefficient is measured: see
// the comment at its definition).
double default_rms_acceleration(double mach, double sound_speed);

// The forcing of the standard set-up: solenoidal, T from the Mach number, the
// pattern updated every T / 20.
physics::ForcingConfig forcing_for(double mach, double sound_speed);

// n^3 particles on a cubic lattice, at rest, equal masses, rho = rho0; B = (0, 0, b0)
// when b0 is given (the seed field).
engine::Particles<3> make_lattice(int n, double hfact, std::optional<double> b0);

// Flow statistics of the particles.
struct FlowStatistics {
    double mach_rms_mass = 0;   // sqrt(sum m v^2 / sum m) / c_s
    double mach_rms_volume = 0; // the same with weights m / rho (volume)
    double density_max = 0;
    double momentum = 0; // |sum m v|
};
FlowStatistics flow_statistics(const engine::Particles<3>& p, double sound_speed);

// Mean alpha_B of the densest `fraction` of the particles: the switch's value
// in the shocks (isothermal shocks are the densest gas).
double mean_alpha_b_in_densest(const engine::Particles<3>& p, double fraction);

// Exponential growth of E_mag / E_kin: ln(ratio) = log_amplitude + rate * t / T,
// fitted by least squares to the samples with t_start <= t/T <= t_end.
struct GrowthFit {
    double rate = 0; // per turnover time
    double log_amplitude = 0;
    double t_start = 0, t_end = 0; // in T
    std::size_t samples = 0;
};
// Fits from t_start (in T) to the first sample whose ratio exceeds `saturation`
// or a tenth of the peak ratio after t_start, whichever is lower (or to the last
// sample); empty when fewer than 3 samples qualify.
std::optional<GrowthFit> fit_growth(const std::vector<std::pair<double, double>>& ratio_of_time,
                                    double turnover, double t_start, double saturation);

} // namespace apps::turbulence
