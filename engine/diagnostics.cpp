#include "engine/diagnostics.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace engine {

double DiagnosticTable::operator[](std::string_view name) const {
    for (std::size_t k = 0; k < names_.size(); ++k)
        if (names_[k] == name) return values_[k];
    std::string known;
    for (const auto& n : names_)
        known += (known.empty() ? "" : ", ") + n;
    throw std::out_of_range("no diagnostic '" + std::string(name) + "' in this scene (it has " +
                            known + ")");
}

bool DiagnosticTable::has(std::string_view name) const {
    return std::find(names_.begin(), names_.end(), name) != names_.end();
}

template <int Dim>
DiagnosticReducer<Dim>::DiagnosticReducer(const std::vector<physics::Effect<Dim>>& effects,
                                          const physics::FieldColumns* columns) {
    for (bool energy : {true, false})
        for (const auto& e : effects)
            for (const auto& d : e.diagnostics)
                if (d.energy == energy) {
                    diagnostics_.push_back(d);
                    views_.emplace_back(columns, d.access, e.name + " diagnostic '" + d.name + "'");
                    if (energy) ++energies_;
                }
}

template <int Dim>
void DiagnosticReducer<Dim>::block(const physics::BlockContext<Dim>& ctx) {
    double* out = partials_.data() + ctx.block * diagnostics_.size();
    for (std::size_t k = 0; k < diagnostics_.size(); ++k)
        out[k] = diagnostics_[k].partial(ctx, views_[k]);
}

template <int Dim>
DiagnosticTable DiagnosticReducer<Dim>::combine(std::size_t particles) const {
    const std::size_t nd = diagnostics_.size();
    const std::size_t blocks = nd ? partials_.size() / nd : 0;
    std::vector<double> value(nd, 0.0);
    for (std::size_t k = 0; k < nd; ++k) // a max starts below any value, negative ones included
        if (diagnostics_[k].op == physics::Reduce::max)
            value[k] = -std::numeric_limits<double>::infinity();
    for (std::size_t b = 0; b < blocks; ++b)
        for (std::size_t k = 0; k < nd; ++k) {
            const double x = partials_[b * nd + k];
            value[k] =
                diagnostics_[k].op == physics::Reduce::max ? std::max(value[k], x) : value[k] + x;
        }
    std::vector<std::string> names;
    std::vector<double> values;
    double total = 0;
    for (std::size_t k = 0; k < nd; ++k) {
        if (diagnostics_[k].op == physics::Reduce::mean && particles)
            value[k] /= static_cast<double>(particles);
        if (k < energies_) total += value[k];
        names.push_back(diagnostics_[k].name);
        values.push_back(value[k]);
        if (k + 1 == energies_) {
            names.emplace_back("total");
            values.push_back(total);
        }
    }
    return {std::move(names), std::move(values)};
}

template <int Dim>
physics::Access DiagnosticReducer<Dim>::access() const {
    physics::Access a;
    for (const auto& d : diagnostics_)
        a |= d.access;
    return a;
}

template class DiagnosticReducer<1>;
template class DiagnosticReducer<2>;
template class DiagnosticReducer<3>;

} // namespace engine
