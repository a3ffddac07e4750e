// sph-brio-wu: the Brio & Wu (1988) MHD shock tube in 1D.
//
//   sph-brio-wu --n 800 --resistivity-switch tp13 --out out/brio-wu
#include "apps/brio_wu/brio_wu.hpp"
#include "apps/common/app_main.hpp"
#include "apps/common/checks.hpp"
#include "apps/common/mhd_options.hpp"
#include "io/atomic_file.hpp"

#include <cstdio>

int main(int argc, char** argv) {
    CLI::App app{"sph-brio-wu: Brio & Wu (1988) MHD shock tube, gamma = 2, t = 0.1"};
    apps::CommonOptions opt;
    opt.n = 800;
    opt.t_end = 0.1;
    opt.dt_out = 0.025;
    opt.out = "out/brio-wu";
    apps::add_common_options(app, opt,
                             "particles per unit length in the left (dense) state; the left half "
                             "[-0.5, 0] holds n/2 of them");
    apps::MhdOptions mopt;
    apps::add_mhd_options(app, mopt);
    app.callback([&] {
        apps::check_mhd(app, mopt);
        const auto tube = apps::brio_wu::config();
        apps::check_tube_n(tube, opt.n);
        apps::check_memory(opt.n * (1 + tube.right.rho / tube.left.rho) * tube.half_length, 1, opt);
    });
    return apps::app_main(app, argc, argv, opt, [&](const apps::Parameters& params) {
        const auto tube = apps::brio_wu::config();
        auto scene = apps::adiabatic_scene<1>(opt, apps::tube_box_1d(), tube.gamma);
        scene.mhd = apps::mhd_config_from(mopt);
        const double hfact = apps::hfact_from(opt);
        engine::Simulation<1> sim(scene, apps::make_tube_1d(tube, opt.n, hfact, true));
        apps::Run<1> driver(opt, "sph-brio-wu", params);
        const auto result = driver.execute(sim, [&](const auto& s, nlohmann::json& diag) {
            diag["plateaus"] = apps::brio_wu::measure_plateaus(s.particles());
            std::printf("Brio-Wu plateaus at t = %.4g (measured / reference):\n", s.time());
            for (const auto& p : diag["plateaus"])
                std::printf("  %-28s %9.4f / %9.4f  (%.1f %%)\n",
                            p["name"].get<std::string>().c_str(), p["measured"].get<double>(),
                            p["reference"].get<double>(), 100 * p["relative_error"].get<double>());
            using engine::Field;
            apps::write_tube_csv(opt.out + "/profiles.csv", s.particles(),
                                 {{"rho", {Field::density, 0}},
                                  {"P", {Field::pressure, 0}},
                                  {"vx", {Field::velocity, 0}},
                                  {"vy", {Field::velocity, 1}},
                                  {"By", {Field::B, 1}},
                                  {"alpha_B", {Field::alpha_B, 0}}});
            nlohmann::json refs = nlohmann::json::object();
            for (const auto& c : apps::brio_wu::plateau_checks()) {
                const std::string col = c.field == Field::density    ? "rho"
                                        : c.field == Field::pressure ? "P"
                                        : c.component == 0           ? "vx"
                                                                     : "vy";
                refs[col].push_back({c.x0, c.x1, c.expected});
            }
            io::write_text_atomic(opt.out + "/references.json", refs.dump(1));
            if (!opt.no_plot)
                apps::plot({"plot_tube.py", "--csv", opt.out + "/profiles.csv", "--refs",
                            opt.out + "/references.json", "--out", opt.out + "/brio-wu.png",
                            "--columns", "rho,vx,vy,By,P,alpha_B", "--title",
                            "Brio-Wu shock tube, t = " + apps::title_number(s.time()) + ", " +
                                std::to_string(opt.n / 2) + " particles in the left half, " +
                                mopt.resistivity_switch});
        });
        return result.exit_code;
    });
}
