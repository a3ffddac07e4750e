#include "engine/separation.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <tuple>
#include <vector>

namespace engine {

namespace {
bool before(const ClosestPair& a, const ClosestPair& b) {
    return std::tie(a.ratio, a.id_a, a.id_b) < std::tie(b.ratio, b.id_a, b.id_b);
}
} // namespace

namespace {
// Calls visit(i, j, r_ab / s_ab) for every interacting pair, each once (j > i).
template <int Dim, class Visit>
void for_each_pair_ratio(const Simulation<Dim>& sim, std::size_t first, std::size_t last,
                         Visit&& visit) {
    const auto& p = sim.particles();
    const auto& nm = sim.neighbour_maintenance();
    const auto& offset = nm.lists().offset;
    const std::uint32_t* index = nm.interaction_index();
    const std::uint32_t* count = nm.interaction_count();
    const double* h = p.col(Field::smoothing_length);
    std::array<const double*, Dim> x;
    for (int d = 0; d < Dim; ++d)
        x[d] = p.col(Field::position, d);
    const physics::PeriodicWrap<Dim> wrap(sim.scene().box.periods());
    const double hfact = sim.hfact();
    for (std::size_t i = first; i < last; ++i) {
        const std::uint32_t* nb = index + offset[i];
        for (std::uint32_t k = 0; k < count[i]; ++k) {
            const std::uint32_t j = nb[k];
            if (j <= i) continue;
            double r2 = 0;
            for (int d = 0; d < Dim; ++d) {
                const double dx = wrap.apply(x[d][i] - x[d][j], d);
                r2 += dx * dx;
            }
            visit(i, j, std::sqrt(r2) / (0.5 * (h[i] + h[j]) / hfact));
        }
    }
}
} // namespace

template <int Dim>
ClosestPair closest_pair(const Simulation<Dim>& sim) {
    if (!sim.neighbour_maintenance().built()) return {};
    const auto& ids = sim.particles().ids();
    return tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, sim.particles().size()), ClosestPair{},
        [&](const tbb::blocked_range<std::size_t>& r, ClosestPair best) {
            for_each_pair_ratio(
                sim, r.begin(), r.end(), [&](std::size_t i, std::size_t j, double ratio) {
                    const ClosestPair c{ratio, std::min(ids[i], ids[j]), std::max(ids[i], ids[j])};
                    if (before(c, best)) best = c;
                });
            return best;
        },
        [](const ClosestPair& a, const ClosestPair& b) { return before(a, b) ? a : b; });
}

template <int Dim>
double paired_fraction(const Simulation<Dim>& sim, double threshold) {
    const std::size_t n = sim.particles().size();
    if (!sim.neighbour_maintenance().built() || n == 0) return 0;
    std::vector<char> paired(n, 0);
    for_each_pair_ratio(sim, 0, n, [&](std::size_t i, std::size_t j, double ratio) {
        if (ratio < threshold) paired[i] = paired[j] = 1;
    });
    return static_cast<double>(std::count(paired.begin(), paired.end(), 1)) /
           static_cast<double>(n);
}

template double paired_fraction<1>(const Simulation<1>&, double);
template double paired_fraction<2>(const Simulation<2>&, double);
template double paired_fraction<3>(const Simulation<3>&, double);
template ClosestPair closest_pair<1>(const Simulation<1>&);
template ClosestPair closest_pair<2>(const Simulation<2>&);
template ClosestPair closest_pair<3>(const Simulation<3>&);

} // namespace engine
