#include "apps/common/dissipation_options.hpp"

#include "apps/common/app_main.hpp"
#include "apps/common/checks.hpp"

namespace apps {

void add_dissipation_options(CLI::App& app, DissipationOptions& opt) {
    add_bounded(app, "--nu", opt.nu,
                "physical shear viscosity: constant kinematic nu (0: none); the SPH "
                "second-derivative form, with its timestep dt < C h^2 / nu",
                0.0, 1e6);
    add_bounded(app, "--zeta", opt.zeta,
                "physical bulk viscosity: constant kinematic zeta (0: none)", 0.0, 1e6);
    add_bounded(app, "--eta", opt.eta,
                "Ohmic resistivity: constant magnetic diffusivity eta (0: none; MHD runs only), "
                "with its timestep dt < C h^2 / eta",
                0.0, 1e6);
    add_bounded(app, "--diffusion-factor", opt.diffusion_factor,
                "C of the diffusion timesteps dt < C h^2 / D for --nu, --zeta and --eta", 1e-6,
                1.0);
}

void check_dissipation(const CLI::App& app, bool mhd) {
    if (!mhd) refuse_if_set(app, "--eta", "without a magnetic field (the run is not magnetised)");
}

std::string dissipation_title(const DissipationOptions& opt) {
    std::string t;
    for (const auto& [name, value] :
         {std::pair{"nu", opt.nu}, {"zeta", opt.zeta}, {"eta", opt.eta}})
        if (value > 0) t += std::string(", ") + name + " " + title_number(value);
    return t;
}

} // namespace apps
