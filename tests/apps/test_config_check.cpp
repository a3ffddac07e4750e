// The config-file pre-scan and the validators behind the strict app input.
#include "apps/common/config_check.hpp"
#include "apps/common/validators.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace {

const std::vector<std::string> keys{"t-end", "dt-out", "kernel", "viscosity-switch", "body-force"};

std::string error_of(const std::string& text) {
    try {
        apps::check_config_text(text, "c.toml", keys);
    } catch (const apps::ConfigFileError& e) {
        return e.what();
    }
    return "";
}

TEST(ConfigCheck, NearestKeyByEditDistance) {
    EXPECT_EQ(apps::edit_distance("viscosity-swich", "viscosity-switch"), 1u);
    EXPECT_EQ(apps::nearest_key("viscosity-swich", keys), "viscosity-switch");
    EXPECT_EQ(apps::nearest_key("tend", keys), "t-end");
    EXPECT_EQ(apps::nearest_key("frobnicate", keys), "");
}

TEST(ConfigCheck, AcceptsWhatCLI11Writes) {
    EXPECT_EQ(error_of("# sph-sod\n\n# end time\nt-end=0.2\nkernel=\"cubic\"\n"
                       "body-force=\"[0,0,0]\"\nviscosity-switch = 'cd10' # comment\n"
                       "dt-out = 1e-3\n"),
              "");
    EXPECT_EQ(error_of("[default]\nbody-force=[0, 0, 0]\n"), "");
}

TEST(ConfigCheck, RefusesWithFileLineAndKey) {
    EXPECT_NE(error_of("t-end = 1\nviscosity-swich = \"cd10\"\n")
                  .find("c.toml:2: unknown key 'viscosity-swich'; did you mean 'viscosity-switch'"),
              std::string::npos);
    EXPECT_NE(error_of("[physics]\n").find("unknown section [physics]"), std::string::npos);
    EXPECT_NE(error_of("t-end = 1\nt-end = 2\n").find("'t-end' is given twice (first on line 1)"),
              std::string::npos);
    EXPECT_NE(error_of("hello world\n").find("not a 'key = value' line"), std::string::npos);
    EXPECT_NE(error_of(std::string("t-end = 1\n\0\x01", 12)).find("not a text config file"),
              std::string::npos);
    EXPECT_NE(error_of("t-end = 0.01kernel = \"cubic\"\n").find("'t-end' is malformed"),
              std::string::npos);
    EXPECT_NE(error_of("kernel = \"cubic\n").find("unclosed quote"), std::string::npos);
    EXPECT_NE(error_of("t-end =\n").find("no value"), std::string::npos);
}

TEST(Validators, RefuseNaNInfAndPrintShortBounds) {
    auto check = [](CLI::Validator v, std::string s) { return v(s); };
    const auto pos = apps::finite_range(0, apps::no_limit, apps::open_low);
    EXPECT_EQ(check(pos, "0.5"), "");
    EXPECT_EQ(check(pos, "nan"), "nan is not a finite number");
    EXPECT_EQ(check(pos, "inf"), "inf is not a finite number");
    EXPECT_EQ(check(pos, "1e400"), "1e400 is not a finite number");
    EXPECT_EQ(check(pos, "0"), "0 is not > 0");
    EXPECT_EQ(check(pos, "abc"), "abc is not a number");
    EXPECT_EQ(check(apps::finite_range(1e-6, 1), "2"), "2 is not in [1e-6, 1]");
    EXPECT_EQ(check(apps::int_range(1, 1000000000), "abc"), "abc is not an integer");
    EXPECT_EQ(check(apps::int_range(1, 1000000000), "2.5"), "2.5 is not an integer");
    EXPECT_EQ(check(apps::int_range(0, 10), "-1"), "-1 is not in [0, 10]");
    EXPECT_EQ(apps::short_number(1e308), "1e308");
    EXPECT_EQ(apps::short_number(0.25), "0.25");
}

} // namespace
