// Flags for explicit physical dissipation, on the apps where a user sets the
// Reynolds numbers (sph-run, sph-turbulence, sph-orszag-tang, sph-alfven-wave,
// sph-kelvin-helmholtz); other apps do not have them, so CLI11 refuses them.
//
//   apps::DissipationOptions dopt;
//   apps::add_dissipation_options(app, dopt);
//   apps::check_dissipation(app, mhd);      // in the parse callback
//   apps::apply_dissipation(scene, dopt);
#pragma once

#include "apps/common/options.hpp"
#include "engine/scene.hpp"

#include <CLI/CLI.hpp>

#include <string>

namespace apps {

struct DissipationOptions {
    double nu = 0, zeta = 0; // kinematic shear and bulk viscosity; 0: none
    double eta = 0;          // Ohmic resistivity (MHD); 0: none
    double diffusion_factor = 0.1;
};

void add_dissipation_options(CLI::App& app, DissipationOptions& opt);
// Refuses --eta on a run without a magnetic field.
void check_dissipation(const CLI::App& app, bool mhd);
// ", nu 0.001, eta 0.001" for a plot title; empty when no term is on.
std::string dissipation_title(const DissipationOptions& opt);

template <int Dim>
void apply_dissipation(engine::Scene<Dim>& scene, const DissipationOptions& opt) {
    if (opt.nu > 0 || opt.zeta > 0)
        scene.physical_viscosity = engine::ExplicitViscosity{opt.nu, opt.zeta};
    if (opt.eta > 0) scene.ohmic_resistivity = engine::ExplicitResistivity{opt.eta};
    scene.numerics.diffusion_factor = opt.diffusion_factor;
}

} // namespace apps
