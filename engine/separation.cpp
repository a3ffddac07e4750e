#include "engine/separation.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <cmath>
#include <tuple>

namespace engine {

namespace {
bool before(const ClosestPair& a, const ClosestPair& b) {
    return std::tie(a.ratio, a.id_a, a.id_b) < std::tie(b.ratio, b.id_a, b.id_b);
}
} // namespace

template <int Dim>
ClosestPair closest_pair(const Simulation<Dim>& sim) {
    const auto& p = sim.particles();
    const auto& nm = sim.neighbour_maintenance();
    if (!nm.built()) return {};
    const auto& offset = nm.lists().offset;
    const std::uint32_t* index = nm.interaction_index();
    const std::uint32_t* count = nm.interaction_count();
    const double* h = p.col(Field::smoothing_length);
    std::array<const double*, Dim> x;
    for (int d = 0; d < Dim; ++d)
        x[d] = p.col(Field::position, d);
    const physics::PeriodicWrap<Dim> wrap(sim.scene().box.periods());
    const double hfact = sim.hfact();
    const auto& ids = p.ids();
    return tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, p.size()), ClosestPair{},
        [&](const tbb::blocked_range<std::size_t>& r, ClosestPair best) {
            for (std::size_t i = r.begin(); i < r.end(); ++i) {
                const std::uint32_t* nb = index + offset[i];
                for (std::uint32_t k = 0; k < count[i]; ++k) {
                    const std::uint32_t j = nb[k];
                    if (j <= i) continue; // each pair once
                    double r2 = 0;
                    for (int d = 0; d < Dim; ++d) {
                        const double dx = wrap.apply(x[d][i] - x[d][j], d);
                        r2 += dx * dx;
                    }
                    const double spacing = 0.5 * (h[i] + h[j]) / hfact;
                    ClosestPair c{std::sqrt(r2) / spacing, std::min(ids[i], ids[j]),
                                  std::max(ids[i], ids[j])};
                    if (before(c, best)) best = c;
                }
            }
            return best;
        },
        [](const ClosestPair& a, const ClosestPair& b) { return before(a, b) ? a : b; });
}

template ClosestPair closest_pair<1>(const Simulation<1>&);
template ClosestPair closest_pair<2>(const Simulation<2>&);
template ClosestPair closest_pair<3>(const Simulation<3>&);

} // namespace engine
