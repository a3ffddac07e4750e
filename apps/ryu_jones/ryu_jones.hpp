// Ryu & Jones (1995, ApJ 442, 228) MHD shock tubes 1a, 1b, 2a, 2b, gamma = 5/3,
// fields in units with B^2/2 the magnetic pressure (the paper's B/sqrt(4 pi)).
#pragma once

#include "apps/common/tube.hpp"

#include <string>

namespace apps::ryu_jones {

struct Case {
    std::string name;
    TubeConfig tube;
    double t_end;
    std::string waves; // what the plot should show
};

// Throws std::invalid_argument naming --case and the allowed values.
Case make_case(const std::string& name);

} // namespace apps::ryu_jones
