#include "engine/scene_effects.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace engine {

template <int Dim>
std::vector<physics::Effect<Dim>> effects_of(const Scene<Dim>& scene) {
    const auto& num = scene.numerics;
    std::vector<physics::Effect<Dim>> e;
    e.push_back(physics::hydro_core<Dim>({num.courant, num.force_factor}));
    if (const auto* gas = std::get_if<Adiabatic>(&scene.eos))
        e.push_back(physics::adiabatic_gas<Dim>(*gas));
    else
        e.push_back(physics::isothermal_gas<Dim>(std::get<Isothermal>(scene.eos)));
    // No viscosity switch still keeps the beta term, as alpha = 0.
    e.push_back(physics::viscosity<Dim>(scene.viscosity.value_or(ViscosityConst{0.0}), num.kernel,
                                        num.beta, scene.mhd.has_value()));
    if (scene.conductivity) {
        if (!scene.adiabatic())
            throw std::invalid_argument("conductivity needs an adiabatic equation of state");
        e.push_back(physics::conduction<Dim>(*scene.conductivity));
    }
    if (const auto& mhd = scene.mhd) {
        e.push_back(physics::ideal_mhd<Dim>());
        e.push_back(physics::resistivity<Dim>(mhd->resistivity, mhd->signal));
        if (mhd->tensile_correction) e.push_back(physics::tensile_correction<Dim>());
        if (mhd->cleaning) {
            const double sigma =
                mhd->sigma >= 0 ? mhd->sigma : physics::default_cleaning_sigma(Dim);
            e.push_back(physics::divergence_cleaning<Dim>(sigma, mhd->clean_factor, num.courant));
            if (mhd->clean_subcycles > 0)
                e.push_back(physics::cleaning_subcycles<Dim>(mhd->clean_subcycles, sigma,
                                                             num.courant, num.kernel));
        }
    }
    if (const auto& visc = scene.physical_viscosity) {
        if (!(visc->nu >= 0) || !(visc->zeta >= 0))
            throw std::invalid_argument("physical viscosity: nu (" + std::to_string(visc->nu) +
                                        ") and zeta (" + std::to_string(visc->zeta) +
                                        ") must be >= 0");
        e.push_back(physics::physical_viscosity<Dim>(*visc, num.diffusion_factor));
    }
    if (const auto& ohm = scene.ohmic_resistivity) {
        if (!scene.mhd)
            throw std::invalid_argument("Ohmic resistivity needs a magnetic field (MHD)");
        if (!(ohm->eta >= 0))
            throw std::invalid_argument("Ohmic resistivity: eta (" + std::to_string(ohm->eta) +
                                        ") must be >= 0");
        e.push_back(physics::ohmic_resistivity<Dim>(*ohm, num.diffusion_factor));
    }
    if (const auto& g = scene.body_force) {
        const int components = scene.mhd ? 3 : Dim;
        for (int d = components; d < 3; ++d)
            if (g->g[d] != 0)
                throw std::invalid_argument("body force: component " + std::to_string(d) +
                                            " is non-zero but this scene has " +
                                            std::to_string(components) + " velocity components");
        e.push_back(physics::body_force<Dim>(*g));
    }
    if (const auto& drive = scene.driving) {
        for (int d = 0; d < Dim; ++d)
            if (!scene.box.periodic[d] ||
                std::abs(scene.box.length(d) - drive->box_length) > 1e-12 * drive->box_length)
                throw std::invalid_argument("turbulence driving needs a periodic cube of side " +
                                            std::to_string(drive->box_length) + "; axis " +
                                            std::to_string(d) + " is " +
                                            (scene.box.periodic[d] ? "" : "not periodic, ") +
                                            "of length " + std::to_string(scene.box.length(d)));
        e.push_back(physics::turbulence_driving<Dim>(*drive, scene.box.lo));
    }
    return e;
}

template std::vector<physics::Effect<1>> effects_of(const Scene<1>&);
template std::vector<physics::Effect<2>> effects_of(const Scene<2>&);
template std::vector<physics::Effect<3>> effects_of(const Scene<3>&);

} // namespace engine
