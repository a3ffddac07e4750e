// find_force_walk's definition, included by one translation unit per
// dimension (engine/force_walks/walks_*d.cpp) so that the walks compile in parallel.
#pragma once

#include "engine/force_walks.hpp"

#include <any>
#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <typeindex>
#include <variant>

namespace engine {
namespace detail {

// The declarations' positions in the list's order, if the list is exactly their terms.
template <class... Terms>
std::optional<std::array<std::size_t, sizeof...(Terms)>>
match(const std::vector<const physics::PairTermDeclaration*>& decls) {
    if (decls.size() != sizeof...(Terms)) return std::nullopt;
    const std::array<std::type_index, sizeof...(Terms)> types{std::type_index(typeid(Terms))...};
    std::array<std::size_t, sizeof...(Terms)> order{};
    for (std::size_t t = 0; t < types.size(); ++t) {
        std::size_t found = decls.size();
        for (std::size_t d = 0; d < decls.size(); ++d)
            if (decls[d]->type == types[t]) found = d;
        if (found == decls.size()) return std::nullopt;
        order[t] = found;
    }
    return order;
}

template <int Dim, class K, class... Terms, std::size_t... I>
ForceWalkRunner<Dim> runner(std::vector<const physics::PairTermDeclaration*> decls,
                            std::array<std::size_t, sizeof...(Terms)> order,
                            std::index_sequence<I...>) {
    using Walk = passes::ForceWalk<Dim, K, Terms...>;
    ForceWalkRunner<Dim> r;
    r.geometry = passes::pair_geometry_access(Walk::mhd);
    r.store = Walk::store_access();
    r.run = [decls, order](const physics::BlockContext<Dim>& ctx,
                           const physics::FieldView& geometry, const physics::FieldView& store,
                           const std::vector<physics::FieldView>& views,
                           const std::vector<passes::BoundForceTerm<Dim>>& own_terms) {
        const typename Walk::Bound bound{
            std::any_cast<const Terms&>(decls[order[I]]->term).bind(views[order[I]])...};
        Walk::block(ctx, geometry, store, bound, own_terms);
    };
    return r;
}

template <int Dim, class K, class... Terms>
bool try_list(PairTermList<Terms...>, const std::vector<const physics::PairTermDeclaration*>& decls,
              std::optional<ForceWalkRunner<Dim>>& out) {
    if (out) return true;
    if (const auto order = match<Terms...>(decls))
        out = runner<Dim, K, Terms...>(decls, *order, std::index_sequence_for<Terms...>{});
    return out.has_value();
}

} // namespace detail

template <int Dim>
ForceWalkRunner<Dim>
find_force_walk(const std::vector<const physics::PairTermDeclaration*>& declarations,
                const physics::AnyKernel& kernel) {
    std::optional<ForceWalkRunner<Dim>> found;
    std::visit(
        [&](auto k) {
            std::apply(
                [&](auto... lists) {
                    (detail::try_list<Dim, decltype(k)>(lists, declarations, found) || ...);
                },
                BuiltForceWalks{});
        },
        kernel);
    if (found) return *found;
    std::string names;
    for (const auto* d : declarations)
        names += (names.empty() ? "" : ", ") + d->name;
    throw std::invalid_argument("no force walk is built for the pair terms {" + names +
                                "} together; the combinations built are listed in "
                                "engine/force_walks.hpp (BuiltForceWalks)");
}

} // namespace engine
