// The combinations of pair terms the engine builds a force walk for, and the
// lookup that matches a scene's pair terms to one (engine/force_walk.hpp).
// Each combination is compiled for every kernel and dimension, so the list
// holds what the scenes use; a scene whose terms are not listed is refused
// when it is built, with the terms named. A new pair term adds the lines for
// the combinations it joins.
//
//   auto walk = engine::find_force_walk<3>(declarations, kernel);
//   walk.run(ctx, geometry_view, store_view, term_views, own_terms);
#pragma once

#include "engine/force_walk.hpp"
#include "physics/hydro.hpp"
#include "physics/kernels.hpp"
#include "physics/mhd.hpp"
#include "physics/physical_dissipation.hpp"

#include <functional>
#include <tuple>
#include <vector>

namespace engine {

template <class... Terms>
struct PairTermList {};

namespace built {
using P = physics::PressureForce;
using W = physics::PdVWork;
using V = physics::ArtificialViscosity;
using C = physics::ArtificialConductivity;
using M = physics::MagneticForce;
using R = physics::ArtificialResistivity;
using Cl = physics::CleaningForce;
using Nu = physics::PhysicalViscosity;
using Eta = physics::OhmicResistivity;
} // namespace built

// The order within a list is the order the terms are summed in. The Maxwell
// stress comes before the viscosity: its magnetic pressure at a, like the gas
// pressure, is the same for every pair, and summed first the two form a
// constant the compiler adds once per particle, not once per pair (the
// turbulence walk 2 % faster).
using BuiltForceWalks = std::tuple<
    // hydrodynamics: isothermal, adiabatic, adiabatic with conductivity
    PairTermList<built::P, built::V>, PairTermList<built::P, built::W, built::V>,
    PairTermList<built::P, built::W, built::V, built::C>,
    // MHD without and with cleaning, for each of the three above
    PairTermList<built::P, built::M, built::V, built::R>,
    PairTermList<built::P, built::W, built::M, built::V, built::R>,
    PairTermList<built::P, built::W, built::M, built::V, built::C, built::R>,
    PairTermList<built::P, built::M, built::V, built::R, built::Cl>,
    PairTermList<built::P, built::W, built::M, built::V, built::R, built::Cl>,
    PairTermList<built::P, built::W, built::M, built::V, built::C, built::R, built::Cl>,
    // physical viscosity in each hydrodynamic set; physical viscosity and Ohmic
    // resistivity, each or both, in MHD with cleaning: isothermal (turbulence),
    // adiabatic, adiabatic with conductivity (Orszag-Tang, Alfven waves)
    PairTermList<built::P, built::V, built::Nu>,
    PairTermList<built::P, built::W, built::V, built::Nu>,
    PairTermList<built::P, built::W, built::V, built::C, built::Nu>,
    PairTermList<built::P, built::M, built::V, built::R, built::Cl, built::Nu>,
    PairTermList<built::P, built::M, built::V, built::R, built::Cl, built::Eta>,
    PairTermList<built::P, built::M, built::V, built::R, built::Cl, built::Nu, built::Eta>,
    PairTermList<built::P, built::W, built::M, built::V, built::R, built::Cl, built::Nu>,
    PairTermList<built::P, built::W, built::M, built::V, built::R, built::Cl, built::Eta>,
    PairTermList<built::P, built::W, built::M, built::V, built::R, built::Cl, built::Nu,
                 built::Eta>,
    PairTermList<built::P, built::W, built::M, built::V, built::C, built::R, built::Cl, built::Nu>,
    PairTermList<built::P, built::W, built::M, built::V, built::C, built::R, built::Cl, built::Eta>,
    PairTermList<built::P, built::W, built::M, built::V, built::C, built::R, built::Cl, built::Nu,
                 built::Eta>>;

// A matched walk: what it stores and its per-block body. term_views are in
// the order of the declarations given to find_force_walk.
template <int Dim>
struct ForceWalkRunner {
    physics::Access geometry; // what the shared pair geometry reads
    physics::Access store;    // what the walk itself stores
    std::function<void(const physics::BlockContext<Dim>&, const physics::FieldView& geometry,
                       const physics::FieldView& store,
                       const std::vector<physics::FieldView>& term_views,
                       const std::vector<passes::BoundForceTerm<Dim>>& own_terms)>
        run;
};

// The built walk whose terms are exactly those declared (in any order), for
// the kernel; throws std::invalid_argument naming the terms when none is built.
// The declarations must outlive the runner.
template <int Dim>
ForceWalkRunner<Dim>
find_force_walk(const std::vector<const physics::PairTermDeclaration*>& declarations,
                const physics::AnyKernel& kernel);

extern template ForceWalkRunner<1>
find_force_walk<1>(const std::vector<const physics::PairTermDeclaration*>&,
                   const physics::AnyKernel&);
extern template ForceWalkRunner<2>
find_force_walk<2>(const std::vector<const physics::PairTermDeclaration*>&,
                   const physics::AnyKernel&);
extern template ForceWalkRunner<3>
find_force_walk<3>(const std::vector<const physics::PairTermDeclaration*>&,
                   const physics::AnyKernel&);

} // namespace engine
