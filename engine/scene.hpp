// A scene: what a problem needs from the engine (docs/design.md section 6).
//
//   engine::Scene<1> scene;
//   scene.box = {{-0.5}, {1.5}, {true}};
//   scene.eos = engine::Adiabatic{1.4};
//   scene.conductivity = engine::ConductivityConst{1.0};
//
// Each choice names an effect (physics/effects/); effects_of (engine/
// scene_effects.hpp) turns the scene into its list of effect declarations,
// from which the engine allocates fields and builds the step graph.
#pragma once

#include "engine/neighbours.hpp"
#include "physics/effects/body_force.hpp"
#include "physics/effects/conduction.hpp"
#include "physics/effects/driving.hpp"
#include "physics/effects/hydro.hpp"
#include "physics/effects/mhd.hpp"
#include "physics/effects/physical_dissipation.hpp"
#include "physics/effects/viscosity.hpp"
#include "physics/kernels.hpp"

#include <optional>
#include <variant>

namespace engine {

using physics::Adiabatic;
using physics::Isothermal;
using Eos = std::variant<Adiabatic, Isothermal>;

using physics::ViscosityCD10;
using physics::ViscosityConst;
using physics::ViscosityGradient;
using physics::ViscosityMM97;
using physics::ViscositySwitch;

using physics::ConductivityConst;
using physics::ConductivityGradient;
using physics::ConductivityPrice08;
using physics::ConductivitySwitch;

using physics::MhdConfig;
using physics::ResistivityConst;
using physics::ResistivityPM05;
using physics::ResistivitySwitch;
using physics::ResistivityTP13;

using physics::BodyForce;
using physics::ExplicitResistivity;
using physics::ExplicitViscosity;
using physics::ForcingConfig;

struct NumericsConfig {
    physics::AnyKernel kernel = physics::CubicSpline{};
    double hfact = 0; // 0: the kernel's default
    double h_tolerance = 1e-4;
    double courant = 0.3;
    double force_factor = 0.25;
    double beta = 2.0;             // quadratic viscosity term
    double diffusion_factor = 0.1; // dt < C h^2 / D for physical viscosity and resistivity
    double skin = 0.3;             // neighbour search radius = R h (1 + skin); see --skin
    std::size_t block_size = 0;    // 0: chosen from N, never from the thread count
    // Individual timesteps (engine/timestep_hierarchy.hpp): each particle in
    // the longest power-of-two step its limits allow, at most timestep_levels
    // levels (factors of 2) below the longest (1: one global step).
    bool individual_timesteps = false;
    int timestep_levels = 31;
    // With individual timesteps, drift only the blocks a substep reads (the
    // active ones and their halos, engine/lazy_drift.hpp); false: every
    // block at every substep (the same physics to round-off, for benchmarks
    // and tests).
    bool lazy_drift = true;

    // hfact, or the kernel's default when it is 0: the one place the fallback lives.
    double resolved_hfact() const {
        return hfact > 0 ? hfact : physics::kernel_default_hfact(kernel);
    }
};

template <int Dim>
struct Scene {
    Box<Dim> box;
    Eos eos = Adiabatic{};
    std::optional<ViscositySwitch> viscosity = ViscosityConst{};
    std::optional<ConductivitySwitch> conductivity;      // off unless asked for
    std::optional<MhdConfig> mhd;                        // hydro unless asked for
    std::optional<BodyForce> body_force;                 // none unless asked for
    std::optional<ForcingConfig> driving;                // turbulence driving (3D periodic cube)
    std::optional<ExplicitViscosity> physical_viscosity; // constant nu, zeta; none unless asked for
    std::optional<ExplicitResistivity>
        ohmic_resistivity; // constant eta (MHD); none unless asked for
    NumericsConfig numerics;

    bool adiabatic() const { return std::holds_alternative<Adiabatic>(eos); }
    template <class S>
    bool viscosity_is() const {
        return viscosity && std::holds_alternative<S>(*viscosity);
    }
    template <class S>
    bool conductivity_is() const {
        return conductivity && std::holds_alternative<S>(*conductivity);
    }
};

} // namespace engine
