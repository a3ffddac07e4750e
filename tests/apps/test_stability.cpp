// The stability suite (issue "Hard cases stay numerically stable"): each hard
// case at its CI size, with the checks every case shares (finite, h solves
// converge, energy, pairing) and the case's own accuracy figure. Every bound
// says where it comes from; a failed check names itself and the value.
#include "apps/common/stability.hpp"
#include "apps/dense_sphere/dense_sphere.hpp"
#include "apps/field_decades/field_decades.hpp"
#include "apps/field_loop/field_loop.hpp"
#include "apps/gresho/gresho.hpp"
#include "apps/mhd_blast/mhd_blast.hpp"
#include "apps/noh/noh.hpp"
#include "apps/pairing/pairing.hpp"
#include "apps/sedov/sedov.hpp"
#include "apps/shock_tube/shock_tube.hpp"
#include "engine/separation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

namespace {

using engine::Field;

template <int Dim>
nlohmann::json run_to(engine::Simulation<Dim>& sim, double t_end, double divb_limit = 1.0) {
    apps::StabilityMonitor<Dim> monitor(divb_limit);
    sim.initialise();
    monitor.start(sim);
    while (sim.time() < t_end * (1 - 1e-12)) {
        sim.step(t_end - sim.time());
        monitor.after_step(sim);
    }
    return monitor.report(sim, true);
}

// The checks every case shares, with the bounds the issue asks for.
void expect_common_checks(const nlohmann::json& r, double energy_bound, const std::string& name) {
    std::printf("%s: %s\n", name.c_str(), r.dump().c_str());
    // The h iteration converged every step (a failure stops the run), and no
    // h outgrew the lists so often that the step had to be rerun each time.
    EXPECT_LT(r["h_reruns"].get<double>(), 0.05 * r["steps"].get<double>() + 1)
        << name << ": h outgrew the neighbour lists in too many steps";
    if (r.contains("energy_drift")) {
        EXPECT_LT(r["energy_drift"].get<double>(), energy_bound)
            << name << ": total energy drifted by " << r["energy_drift"];
    }
    // Pairing: particles closer than a third of their local spacing have
    // clumped (a lattice gives 1; shocks compress the spacing, and h with it).
    EXPECT_GT(r["min_separation"]["over_local_spacing"].get<double>(), 1.0 / 3.0)
        << name << ": particles " << r["min_separation"]["ids"]
        << " pair at t = " << r["min_separation"]["time"];
}

engine::Scene<3> sedov_scene() {
    engine::Scene<3> scene;
    scene.box = apps::sedov::box();
    scene.eos = engine::Adiabatic{apps::sedov::gamma};
    scene.viscosity = engine::ViscosityCD10{{0.0, 1.0, 0.1}};
    return scene;
}

apps::sedov::BlastFigures sedov_run(int n, nlohmann::json* report) {
    apps::sedov::SedovConfig cfg;
    cfg.n = n;
    engine::Simulation<3> sim(sedov_scene(), apps::sedov::make_blast(cfg, 1.2));
    *report = run_to(sim, 0.05);
    return apps::sedov::measure(sim.particles(), sim.time(), cfg);
}

// Sedov-Taylor at 16^3 and 24^3 to t = 0.05 (R = 0.347: 5.5 and 8 spacings).
TEST(StabilitySuite, SedovBlastFollowsTheSimilaritySolution) {
    nlohmann::json r16, r24;
    const auto f16 = sedov_run(16, &r16);
    const auto f24 = sedov_run(24, &r24);
    // Energy: the KDK scheme conserves E to the timestep error; 1 % over a
    // blast whose dt varies by 10x.
    expect_common_checks(r16, 1e-2, "sedov 16^3");
    expect_common_checks(r24, 1e-2, "sedov 24^3");
    for (const auto& [n, f] : {std::pair{16, f16}, std::pair{24, f24}}) {
        const double h0 = 1.2 / n;
        std::printf("sedov %d^3: R = %.4f (exact %.4f, off %.2f h0), peak rho %.3f\n", n,
                    f.shock_radius, f.shock_radius_exact,
                    std::fabs(f.shock_radius - f.shock_radius_exact) / h0, f.peak_density);
        // The SPH shock is spread over about two smoothing lengths: its peak
        // lies within 2 h0 of the similarity solution's front.
        EXPECT_LT(std::fabs(f.shock_radius - f.shock_radius_exact), 2 * h0) << n << "^3";
        // Above the strong-shock jump 4 (by more than 10 %) the shell rings.
        EXPECT_LT(f.peak_density, 1.1 * apps::sedov::density_jump) << n << "^3";
        EXPECT_GT(f.peak_density, 1.0) << n << "^3: no compression behind the front";
    }
    // The shell is about h thick at these resolutions, so the peak is smoothed
    // well below 4 (1.7 at 24^3, 2.1 at 48^3); it must rise as h shrinks.
    EXPECT_GT(f24.peak_density, f16.peak_density);
    // The whole density profile against the similarity solution
    // (physics/exact/sedov_taylor.hpp). The exact profile convolved with the
    // cubic kernel at h0 already differs from itself by L1 = 0.20 at 16^3 and
    // 0.15 at 24^3 (docs/results/stability.md), and the SPH shock is spread
    // by the viscosity on top of that: 0.3 is 1.5x the 16^3 smoothing floor.
    // A shock at the wrong radius or a wrong inner profile exceeds it.
    for (const auto& [n, f] : {std::pair{16, f16}, std::pair{24, f24}}) {
        std::printf("sedov %d^3: L1(rho) against the similarity profile %.4f\n", n, f.density_l1);
        EXPECT_LT(f.density_l1, 0.3) << n << "^3";
    }
    // ... and it converges.
    EXPECT_LT(f24.density_l1, f16.density_l1);
}

// The blast with individual timesteps against the same blast with global
// ones: the shock radius within 5 % of the global run's, the density
// profile's L1 against the similarity solution no more than 5 % above it,
// the total energy within 1e-3, and at least 2x fewer particle updates (the
// bins promise 3.8x here). The L1 bound was first set two-sided, and the
// individual run came out 5.6 % below the global one (0.209 against 0.221):
// rounding each step down to a power of two gives the shocked particles steps
// up to 2x shorter than the global dt (64 substeps against 39 steps), which
// is more accurate, not less; what the check guards is a loss of accuracy.
TEST(StabilitySuite, SedovBlastWithIndividualTimestepsMatchesGlobalSteps) {
    apps::sedov::SedovConfig cfg;
    cfg.n = 16;
    struct Run {
        apps::sedov::BlastFigures f;
        nlohmann::json report;
        double updates;
        std::size_t steps;
    };
    const auto run = [&](bool individual) {
        auto scene = sedov_scene();
        scene.numerics.individual_timesteps = individual;
        engine::Simulation<3> sim(scene, apps::sedov::make_blast(cfg, 1.2));
        Run r;
        r.report = run_to(sim, 0.05);
        r.f = apps::sedov::measure(sim.particles(), sim.time(), cfg);
        r.updates = sim.stats().particle_updates;
        r.steps = sim.steps();
        return r;
    };
    const Run global = run(false), own = run(true);
    std::printf("sedov 16^3: R %.4f global, %.4f individual; L1 %.4f, %.4f; energy drift %.3g, "
                "%.3g; %zu steps, %zu substeps; %.3gx fewer updates\n",
                global.f.shock_radius, own.f.shock_radius, global.f.density_l1, own.f.density_l1,
                global.report["energy_drift"].get<double>(),
                own.report["energy_drift"].get<double>(), global.steps, own.steps,
                global.updates / own.updates);
    EXPECT_NEAR(own.f.shock_radius, global.f.shock_radius, 0.05 * global.f.shock_radius);
    EXPECT_LT(own.f.density_l1, 1.05 * global.f.density_l1);
    EXPECT_LT(own.report["energy_drift"].get<double>(), 1e-3);
    EXPECT_GT(global.updates / own.updates, 2.0);
}

// The blast is the case individual timesteps exist for: the shocked gas needs
// steps hundreds of times shorter than the cold gas ahead of it (v_sig 2.6
// against c_s 4e-3 at t = 0.05). At t = 0.05 the shock holds 17.5 % of the
// volume, so with every particle outside it at least two levels (a factor 4)
// above, individual steps would take at least 1 / (0.175 + 0.825 / 4) = 2.6x
// fewer updates, and we ask for 2x over the run (the shock is smaller
// earlier). At every step the limiter holds over every neighbour pair.
TEST(StabilitySuite, SedovBlastTimestepBinsSpanTheShockAndHoldTheLimiter) {
    apps::sedov::SedovConfig cfg;
    cfg.n = 16;
    engine::Simulation<3> sim(sedov_scene(), apps::sedov::make_blast(cfg, 1.2));
    sim.track_timestep_bins(true);
    sim.initialise();
    std::size_t worst_violations = 0;
    while (sim.time() < 0.05 - 1e-12) {
        sim.step(0.05 - sim.time());
        const auto& bins = sim.timestep_bins();
        const auto lists = sim.neighbour_maintenance().interactions();
        // Skipping the particles no neighbour can lower changes nothing.
        ASSERT_EQ(engine::timestep_bins(sim.plan().particle_dt(), lists).level, bins.level);
        for (std::size_t i = 0; i < bins.level.size(); ++i)
            for (const std::uint32_t j : lists.of(i))
                if (bins.level[i] > bins.level[j] + engine::TimestepBins::limiter_gap)
                    ++worst_violations;
    }
    const auto histogram = sim.timestep_bins().histogram();
    const double ratio = sim.stats().global_updates / sim.stats().individual_updates;
    std::printf("sedov 16^3 bins at t = 0.05:");
    for (std::size_t L = 0; L < histogram.size(); ++L)
        std::printf(" %zu:%zu", L, histogram[L]);
    std::printf("; %zu steps, updates global / individual %.3f\n", sim.steps(), ratio);
    EXPECT_EQ(worst_violations, 0u);
    EXPECT_GE(histogram.size(), 3u);
    EXPECT_GT(ratio, 2.0);
}

// The weak-field variant: beta = 1e10 (B ~ 4e-8) must not change the blast,
// and the tp13 switch and cleaning must keep the div B error small.
TEST(StabilitySuite, SedovBlastInAWeakFieldStaysCleanAndUnchanged) {
    apps::sedov::SedovConfig cfg;
    cfg.n = 24;
    cfg.bx = std::sqrt(2 * cfg.p0 / 1e10);
    auto scene = sedov_scene();
    scene.mhd = engine::MhdConfig{};
    engine::Simulation<3> sim(scene, apps::sedov::make_blast(cfg, 1.2));
    const auto r = run_to(sim, 0.05);
    expect_common_checks(r, 1e-2, "sedov 24^3 beta 1e10");
    const auto f = apps::sedov::measure(sim.particles(), sim.time(), cfg);
    EXPECT_LT(std::fabs(f.shock_radius - f.shock_radius_exact), 2 * 1.2 / cfg.n);
    // Cleaning keeps h|div B|/|B| at the per-cent level in the MHD tests
    // (Orszag-Tang 128^2: < 1 %); a blast that sweeps the field into a shell
    // is harder: 0.1 on the |B|^2-weighted mean (apps/common/stability.hpp).
    EXPECT_LT(r["divb_error_weighted_max"].get<double>(), 0.1);
}

engine::Scene<2> noh_scene(const apps::noh::NohConfig& cfg) {
    engine::Scene<2> scene;
    scene.box = apps::noh::box(cfg);
    scene.eos = engine::Adiabatic{apps::noh::gamma};
    scene.viscosity = engine::ViscosityCD10{{0.0, 1.0, 0.1}};
    return scene;
}

// Noh in 2D at 40 per unit length to t = 0.6 (R_s = 0.2).
TEST(StabilitySuite, NohImplosionReachesThePostShockDensity) {
    apps::noh::NohConfig cfg;
    cfg.n = 40;
    engine::Simulation<2> sim(noh_scene(cfg), apps::noh::make_disc(cfg, 1.2));
    const auto r = run_to(sim, 0.6);
    expect_common_checks(r, 1e-2, "noh n=40");
    const auto f = apps::noh::measure(sim.particles(), sim.time(), cfg);
    std::printf("noh n=40: rho_post %.3f, R_s %.4f (exact %.4f), pre-shock error %.4f, centre "
                "rho %.2f, dip to r = %.4f\n",
                f.post_shock_density, f.shock_radius, f.shock_radius_exact, f.pre_shock_error,
                f.centre_density, f.dip_width);
    // Behind the shock, away from the wall-heated centre and the smoothed
    // front: 16 within 10 % (SPH codes scatter by several per cent there).
    EXPECT_NEAR(f.post_shock_density, apps::noh::post_shock_density,
                0.1 * apps::noh::post_shock_density);
    // The front, where rho crosses 10, within 10 % of t/3 (about three
    // post-shock smoothing lengths at this resolution).
    EXPECT_NEAR(f.shock_radius, f.shock_radius_exact, 0.1 * f.shock_radius_exact);
    // The infall ahead of the shock compresses as 1 + t/r: within 5 %.
    EXPECT_LT(f.pre_shock_error, 0.05);
    // Wall heating: the centre is under-dense, but not empty.
    EXPECT_LT(f.centre_density, apps::noh::post_shock_density);
    EXPECT_GT(f.centre_density, 0.25 * apps::noh::post_shock_density);
}

double gresho_l1(engine::ViscositySwitch visc, int n, double t_end, nlohmann::json* report) {
    engine::Scene<2> scene;
    scene.box = apps::gresho::box();
    scene.eos = engine::Adiabatic{apps::gresho::gamma};
    scene.viscosity = visc;
    engine::Simulation<2> sim(scene, apps::gresho::make_vortex(n, 1.2));
    *report = run_to(sim, t_end);
    return apps::gresho::l1_vphi(sim.particles());
}

// Gresho-Chan to t = 1 for a constant alpha = 1 and the Cullen-Dehnen switch.
TEST(StabilitySuite, GreshoVortexKeepsItsProfileAndTheSwitchHelps) {
    nlohmann::json r_const, r_cd10, r_cd10_fine;
    const engine::ViscosityCD10 cd10{{0.0, 1.0, 0.1}};
    const double l1_const = gresho_l1(engine::ViscosityConst{1.0}, 32, 1.0, &r_const);
    const double l1_cd10 = gresho_l1(cd10, 32, 1.0, &r_cd10);
    const double l1_cd10_fine = gresho_l1(cd10, 48, 1.0, &r_cd10_fine);
    std::printf("gresho t=1: L1(v_phi) 32^2 const %.4e, cd10 %.4e; 48^2 cd10 %.4e\n", l1_const,
                l1_cd10, l1_cd10_fine);
    // No shocks: viscosity turns kinetic energy into heat and keeps the
    // total, so energy is kept to the integrator's error.
    expect_common_checks(r_const, 1e-3, "gresho 32^2 const");
    expect_common_checks(r_cd10, 1e-3, "gresho 32^2 cd10");
    expect_common_checks(r_cd10_fine, 1e-3, "gresho 48^2 cd10");
    // A constant alpha = 1 is a shear viscosity nu ~ 0.1 alpha v_sig h (124/105)
    // ~ 0.026 at 32^2 (v_sig ~ 2 c_s ~ 5.8): the vortex (L ~ 0.2) decays on
    // L^2 / nu ~ 1.5, so it is expected to lose much of its peak by t = 1.
    // The switch exists to turn that off in shear flows: it must do better by
    // a clear margin (20 %), and converge.
    EXPECT_LT(l1_cd10, 0.8 * l1_const);
    EXPECT_LT(l1_cd10_fine, l1_cd10);
}

double field_loop_kept(physics::ResistivitySwitch resistivity, physics::ResistiveSignal signal,
                       nlohmann::json* report) {
    engine::Scene<2> scene;
    scene.box = apps::field_loop::box();
    scene.eos = engine::Adiabatic{apps::field_loop::gamma};
    engine::MhdConfig mhd;
    mhd.resistivity = resistivity;
    mhd.signal = signal;
    scene.mhd = mhd;
    engine::Simulation<2> sim(scene, apps::field_loop::make_loop(32, 1.2));
    sim.initialise();
    const double e0 = sim.diagnostics()["magnetic"];
    *report = run_to(sim, 2.0);
    return sim.diagnostics()["magnetic"] / e0;
}

// Field-loop advection at 64 x 32 to t = 2 (two crossings): |B| = 1e-3 inside,
// exactly 0 outside. Every switch must survive B = 0; the weak curved field
// shows how much each one dissipates.
TEST(StabilitySuite, FieldLoopSurvivesZeroFieldAndEachSwitchKeepsWhatItShould) {
    using physics::ResistiveSignal;
    nlohmann::json r;
    const double tp13_cross =
        field_loop_kept(engine::ResistivityTP13{0.0, 1.0}, ResistiveSignal::cross_velocity, &r);
    expect_common_checks(r, 1e-2, "field loop tp13 cross");
    EXPECT_LT(r["divb_error_weighted_max"].get<double>(), 0.1);
    // The cross signal speed |v_ab x r_ab| vanishes in a uniform flow, so
    // resistivity does nothing here and SPH's Lagrangian advection carries
    // the loop; only the loop's slight magnetic over-pressure moves particles.
    EXPECT_GT(tp13_cross, 0.95);
    // With the fast speed as the signal the resistivity acts in any flow:
    // alpha_B <= 1 for every switch, so none may lose more than alpha_B = 1.
    nlohmann::json rc, rt, rp;
    const double c =
        field_loop_kept(engine::ResistivityConst{1.0}, ResistiveSignal::fast_speed, &rc);
    const double t =
        field_loop_kept(engine::ResistivityTP13{0.0, 1.0}, ResistiveSignal::fast_speed, &rt);
    const double p =
        field_loop_kept(engine::ResistivityPM05{0.0, 1.0}, ResistiveSignal::fast_speed, &rp);
    std::printf("field loop 64x32 t=2: E_mag kept, cross tp13 %.4f; fast const %.4f, tp13 %.4f, "
                "pm05 %.4f\n",
                tp13_cross, c, t, p);
    for (const auto* rep : {&rc, &rt, &rp})
        expect_common_checks(*rep, 1e-2, "field loop fast");
    EXPECT_GT(t, c);
    EXPECT_GT(p, c);
}

std::vector<apps::field_decades::DecadeError>
field_decades_errors(physics::ResistivitySwitch resistivity, bool cleaning,
                     nlohmann::json* report) {
    namespace fd = apps::field_decades;
    const fd::Setup setup; // 4 x 1 box, 10 decades, b0 = 1e-3, V = 0.1
    const int n = 32;
    engine::Scene<2> scene;
    scene.box = fd::box(setup);
    scene.eos = engine::Adiabatic{fd::gamma};
    scene.viscosity = engine::ViscosityCD10{}; // as the app: alpha = 1 would brake the shear
    engine::MhdConfig mhd;
    mhd.resistivity = resistivity;
    mhd.cleaning = cleaning;
    scene.mhd = mhd;
    engine::Simulation<2> sim(scene, fd::make_particles(setup, n, 1.2));
    *report = run_to(sim, 1.0);
    const double margin = 2 * physics::kernel_radius(scene.numerics.kernel) * 1.2 / n;
    return fd::decade_errors(sim.particles(), setup, n, margin);
}

double median_error(const std::vector<apps::field_decades::DecadeError>& table) {
    double worst = 0;
    for (const auto& d : table)
        worst = std::max(worst, d.median);
    return worst;
}

// A weak field spanning ten decades (1e-3 to 1e-13), wound up by a shear flow,
// 128 x 32 to t = 1. Everything in the induction, the resistivity and tp13's
// alpha_B = h|grad B|/|B| is linear and local, so on the profile's constant
// log slope the relative error must be the same in every decade: a |B|
// floor or threshold anywhere would show as one decade that differs.
TEST(StabilitySuite, FieldOverTenDecadesIsTreatedAlikeInEveryDecade) {
    namespace fd = apps::field_decades;
    nlohmann::json r0, rt, rc, rclean;
    const auto ideal = field_decades_errors(engine::ResistivityConst{0.0}, false, &r0);
    const auto tp13 = field_decades_errors(engine::ResistivityTP13{0.0, 1.0}, false, &rt);
    const auto constant = field_decades_errors(engine::ResistivityConst{1.0}, false, &rc);
    const auto cleaned = field_decades_errors(engine::ResistivityTP13{0.0, 1.0}, true, &rclean);
    for (const auto* rep : {&r0, &rt, &rc, &rclean})
        expect_common_checks(*rep, 1e-2, "field decades");
    std::printf("field decades 128x32 t=1, worst decade median |dB_y|/B_y: ideal %.3e (spread "
                "%.4f), tp13 %.3e (%.4f), const %.3e (%.4f); tp13 + cleaning %.3e (%.1f)\n",
                median_error(ideal), fd::spread(ideal), median_error(tp13), fd::spread(tp13),
                median_error(constant), fd::spread(constant), median_error(cleaned),
                fd::spread(cleaned));
    ASSERT_EQ(ideal.size(), 10U) << "every decade holds particles";
    // Scale free: translation along the constant log slope multiplies B by a
    // constant, so a linear local scheme gives each decade the same error up
    // to where the lattice columns fall in it (bound: 10 %).
    for (const auto* t : {&ideal, &tp13, &constant})
        EXPECT_LT(fd::spread(*t), 1.1) << "a decade's error differs from the others";
    // Ideal MHD keeps B_y to the time-integration error; resistivity smooths
    // the kinked profile, tp13 less than alpha_B = 1 (h|grad B|/|B| = 0.43
    // on the slope), each within a few per cent at this resolution.
    EXPECT_LT(median_error(ideal), 1e-3);
    // tp13 acts: alpha_B = 0.43 is about half of the constant's 1, so its
    // error must stand well clear of the ideal run's (a switch stuck at 0 passes
    // every other bound here).
    EXPECT_GT(median_error(tp13), 10 * median_error(ideal));
    EXPECT_LT(median_error(tp13), median_error(constant));
    EXPECT_LT(median_error(constant), 0.05);
    // Cleaning spreads div B errors by a damped wave, diffusively with
    // D = c_h h / sigma, much further than the field's e-folding length
    // (L / (2 D ln 10) = 0.087): the weak decades take in error from the
    // strong ones (the spread printed above; docs/results/stability.md). The
    // strongest decade stays within a few per cent.
    EXPECT_LT(cleaned.front().median, 0.05);
}

double paired_after(physics::AnyKernel kernel, double hfact, double* closest) {
    engine::Scene<3> scene;
    scene.box = apps::pairing::box();
    scene.eos = engine::Adiabatic{apps::pairing::gamma};
    scene.numerics.kernel = kernel;
    scene.numerics.hfact = hfact;
    engine::Simulation<3> sim(scene, apps::pairing::make_perturbed_lattice(16, hfact, 0.2, 1));
    run_to(sim, 2.0);
    *closest = engine::closest_pair(sim).ratio;
    return engine::paired_fraction(sim, apps::pairing::paired_below);
}

// Pairing at 16^3, hfact 1.5 (about 113 neighbours for both kernels, radius 2),
// t = 2 (about 25 sound-crossing times of h).
TEST(StabilitySuite, CubicSplinePairsAtHighNeighbourNumberAndWendlandDoesNot) {
    double closest_cubic = 0, closest_wendland = 0;
    const double cubic = paired_after(physics::CubicSpline{}, 1.5, &closest_cubic);
    const double wendland = paired_after(physics::WendlandC4{}, 1.5, &closest_wendland);
    std::printf("pairing 16^3 hfact 1.5 t=2: paired cubic %.3f (closest %.3f), wendland-c4 %.3f "
                "(closest %.3f)\n",
                cubic, closest_cubic, wendland, closest_wendland);
    // Dehnen & Aly (2012): beyond ~60 neighbours the cubic spline pairs; a
    // tenth of the particles in pairs is the instability, not noise.
    EXPECT_GT(cubic, 0.1);
    // Wendland kernels are stable to pairing at any neighbour number: no pair
    // closer than half a spacing, the perturbed lattice's order kept.
    EXPECT_EQ(wendland, 0.0);
    EXPECT_GT(closest_wendland, 0.5);
}

struct BlastOutcome {
    nlohmann::json report;
    double paired = 0, asymmetry = 0;
};

BlastOutcome mhd_blast(double beta, double t_end, bool tensile_correction) {
    apps::mhd_blast::BlastConfig cfg;
    cfg.beta = beta;
    engine::Scene<2> scene;
    scene.box = apps::mhd_blast::box();
    scene.eos = engine::Adiabatic{apps::mhd_blast::gamma};
    engine::MhdConfig mhd;
    mhd.tensile_correction = tensile_correction;
    scene.mhd = mhd;
    engine::Simulation<2> sim(scene, apps::mhd_blast::make_blast(cfg, 64, 1.2));
    BlastOutcome out;
    out.report = run_to(sim, t_end);
    out.paired = engine::paired_fraction(sim, 0.5);
    out.asymmetry = apps::mhd_blast::asymmetry(sim.particles());
    return out;
}

// The MHD blast at beta = 2e-4 (B0 = 100), 64^2, to t = 0.002 (the fast
// front at r ~ 0.2): the Borve correction keeps the particles ordered; without
// it the negative stress (B^2/2 > P everywhere) pairs them along the field.
TEST(StabilitySuite, MhdBlastAtLowBetaNeedsTheTensileCorrection) {
    const auto with = mhd_blast(2e-4, 0.002, true);
    const auto without = mhd_blast(2e-4, 0.002, false);
    std::printf("mhd blast beta 2e-4 64^2: with correction paired %.4f, min sep %.4f, asym %.2e; "
                "without paired %.4f, min sep %.4g\n",
                with.paired, with.report["min_separation"]["over_local_spacing"].get<double>(),
                with.asymmetry, without.paired,
                without.report["min_separation"]["over_local_spacing"].get<double>());
    expect_common_checks(with.report, 1e-2, "mhd blast beta 2e-4");
    EXPECT_LT(with.report["divb_error_weighted_max"].get<double>(), 0.1);
    EXPECT_EQ(with.paired, 0.0);
    // The set-up is symmetric under x -> -x and so is every pair force: only
    // round-off may break the symmetry.
    EXPECT_LT(with.asymmetry, 1e-10);
    // The instability the correction exists for (Phillips & Monaghan 1985):
    // particles clump to a tenth of their spacing.
    EXPECT_TRUE(without.report["finite"].get<bool>());
    EXPECT_LT(without.report["min_separation"]["over_local_spacing"].get<double>(), 0.1);
    EXPECT_GT(without.paired, 0.01);
}

// The jump conditions behind sph-shock-tube and the stability map.
TEST(StabilitySuite, ShockJumpConditionsHold) {
    namespace st = apps::shock_tube;
    const double g = st::gamma;
    for (double M : {2.0, 10.0, 100.0}) {
        st::ShockConfig cfg;
        cfg.mach = M;
        const auto j = st::solve_jump(cfg);
        // Rankine-Hugoniot for a hydro shock.
        EXPECT_NEAR(j.compression, (g + 1) * M * M / ((g - 1) * M * M + 2), 1e-10) << M;
        EXPECT_NEAR(j.pressure, (2 * g * M * M - (g - 1)) / (g + 1), 1e-8 * j.pressure) << M;
    }
    // A perpendicular MHD shock: the three fluxes through the shock, evaluated
    // afresh from the solved state, agree (B / rho frozen in).
    for (double beta : {1.0, 1e-3, 1e-6}) {
        st::ShockConfig cfg;
        cfg.mach = 5;
        cfg.beta = beta;
        const auto j = st::solve_jump(cfg);
        const double r = j.compression, u1 = j.shock_speed, u2 = u1 / r;
        const double b1 = j.b_upstream, b2 = j.b_downstream, p2 = j.pressure;
        EXPECT_NEAR(b2, r * b1, 1e-12 * b2);
        EXPECT_GT(r, 1.0);
        EXPECT_LT(r, (g + 1) / (g - 1));
        const double mom1 = 1 + 0.5 * b1 * b1 + u1 * u1, mom2 = p2 + 0.5 * b2 * b2 + r * u2 * u2;
        EXPECT_NEAR(mom1, mom2, 1e-10 * mom1) << beta;
        const double h = g / (g - 1);
        const double e1 = u1 * (0.5 * u1 * u1 + h + b1 * b1);
        const double e2 = r * u2 * (0.5 * u2 * u2 + h * p2 / r + b2 * b2 / r);
        EXPECT_NEAR(e1, e2, 1e-9 * e1) << beta;
    }
    // Weak field: the hydro jump.
    st::ShockConfig weak;
    weak.beta = 1e10;
    st::ShockConfig hydro;
    EXPECT_NEAR(st::solve_jump(weak).compression, st::solve_jump(hydro).compression, 1e-8);
}

// The Mach 50 shock tube in 1D, hydro and with a weak transverse field
// (beta 1e10), n = 200, to t = 0.4 / shock speed.
TEST(StabilitySuite, MachFiftyShockTubeHoldsItsJump) {
    namespace st = apps::shock_tube;
    for (const bool weak_field : {false, true}) {
        st::ShockConfig cfg;
        cfg.mach = 50;
        if (weak_field) cfg.beta = 1e10;
        engine::Scene<1> scene;
        scene.box = st::box<1>(cfg);
        scene.eos = engine::Adiabatic{st::gamma};
        scene.viscosity = engine::ViscosityCD10{{0.0, 1.0, 0.1}};
        if (weak_field) scene.mhd = engine::MhdConfig{};
        engine::Simulation<1> sim(scene, st::make_shock<1>(cfg, 1.2));
        const auto jump = st::solve_jump(cfg);
        const auto r = run_to(sim, 0.4 / jump.shock_speed);
        const std::string name = weak_field ? "mach 50 beta 1e10" : "mach 50";
        expect_common_checks(r, 1e-2, name);
        const auto f = st::measure<1>(sim.particles(), sim.time(), cfg);
        std::printf("%s: L1 %.4f, plateau %.4f, overshoot %.4f\n", name.c_str(), f.l1_density,
                    f.plateau_error, f.overshoot);
        // The post-shock plateau is the exact jump to 5 %; the ringing behind
        // a strong shock stays below a quarter of it; L1 over [-0.5, 0.5]
        // (the front is spread over ~2 h of the 0.4 it has travelled) < 0.1.
        EXPECT_LT(f.plateau_error, 0.05) << name;
        EXPECT_LT(f.overshoot, 0.25) << name;
        EXPECT_LT(f.l1_density, 0.1) << name;
    }
}

// A static 1000:1 sphere in pressure equilibrium, 16^3 background (~21,000
// particles), to t = 0.05 (below the sound-crossing time of one background h,
// 0.06). Before the h solve fell back to bisection where f' >= 0 (a dense
// particle at the sphere's edge, whose density falls as its kernel reaches
// out), this run could not start: "smoothing lengths keep outgrowing the
// neighbour lists".
TEST(StabilitySuite, DenseSphereAtAThousandToOneStartsAndHolds) {
    apps::dense_sphere::SphereConfig cfg;
    engine::Scene<3> scene;
    scene.box = apps::dense_sphere::box();
    scene.eos = engine::Adiabatic{apps::dense_sphere::gamma};
    engine::Simulation<3> sim(scene, apps::dense_sphere::make_sphere(cfg, 1.2));
    const auto r = run_to(sim, 0.05);
    const auto f = apps::dense_sphere::measure(sim, cfg);
    std::printf("dense sphere 1000:1 t=0.05: P off %.3g mean, %.3g max; max |v| %.3g; radius "
                "%.4f; neighbours %zu to %zu\n",
                f.pressure_error_mean, f.pressure_error_max, f.velocity_max, f.radius,
                f.neighbours_min, f.neighbours_max);
    expect_common_checks(r, 1e-2, "dense sphere 1000:1");
    // Nothing should move in less than a sound crossing of h: the sphere
    // keeps its radius to within one background smoothing length.
    EXPECT_NEAR(f.radius, cfg.radius, 1.2 / cfg.n);
    // Every particle has neighbours (no h collapsed onto itself).
    EXPECT_GE(f.neighbours_min, 20u);
}

// With no skin the search radius is R h exactly, so an h that must grow (the
// Noh disc's free edge) is limited by its own list; the rerun must search
// further, or the run stops at start ("keep outgrowing the neighbour lists").
TEST(StabilitySuite, SmoothingLengthsGrowWithNoSkin) {
    apps::noh::NohConfig cfg;
    cfg.n = 20;
    auto scene = noh_scene(cfg);
    scene.numerics.skin = 0;
    engine::Simulation<2> sim(scene, apps::noh::make_disc(cfg, 1.2));
    const auto r = run_to(sim, 0.1);
    EXPECT_TRUE(r["finite"].get<bool>());
    EXPECT_GT(sim.stats().rebuilds, 1u);
}

// The guard rail: a field with div B != 0 and no cleaning runs away past a
// tight limit, and the run stops with a message naming the limit.
TEST(StabilitySuite, DivergenceRunawayStopsTheRunWithAMessage) {
    engine::Scene<2> scene;
    scene.box = apps::gresho::box();
    scene.eos = engine::Adiabatic{apps::gresho::gamma};
    engine::MhdConfig mhd;
    mhd.cleaning = false;
    scene.mhd = mhd;
    auto p = apps::gresho::make_vortex(16, 1.2);
    engine::Particles<2> q(p.size(), p.allocated() | engine::FieldSet{Field::B});
    q.set_velocity_components(3);
    for (std::size_t i = 0; i < p.size(); ++i) {
        for (Field f : {Field::mass, Field::smoothing_length, Field::internal_energy})
            q.col(f)[i] = p.col(f)[i];
        for (int d = 0; d < 2; ++d) {
            q.col(Field::position, d)[i] = p.col(Field::position, d)[i];
            q.col(Field::velocity, d)[i] = p.col(Field::velocity, d)[i];
        }
        q.col(Field::velocity, 2)[i] = 0;
        const double x = p.col(Field::position, 0)[i];
        q.col(Field::B, 0)[i] = 1.0 + 0.5 * std::sin(2 * M_PI * x); // div B = pi cos(2 pi x)
        q.col(Field::B, 1)[i] = 0;
        q.col(Field::B, 2)[i] = 0;
    }
    engine::Simulation<2> sim(scene, std::move(q));
    try {
        run_to(sim, 0.1, 1e-3);
        FAIL() << "a div B error of order h pi / |B| ~ 0.2 passed a limit of 1e-3";
    } catch (const engine::NumericalError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("div B error ran away"), std::string::npos) << what;
        EXPECT_NE(what.find("--divb-limit 0.001"), std::string::npos) << what;
    }
}

} // namespace
