// Structure-of-arrays particle store holding only the fields a scene allocates.
//
//   engine::Particles<3> p(n, {Field::position, Field::velocity, Field::mass});
//   double* vx = p.col(Field::velocity, 0);
//   p.has(Field::density);   // false: a hydro scene never pays for MHD arrays
#pragma once

#include "engine/fields.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace engine {

// Particle ids are unsigned 64-bit labels, as SWIFT writes ParticleIDs.
using ParticleId = std::uint64_t;

template <int Dim>
class Particles {
public:
    Particles() = default;
    Particles(std::size_t n, FieldSet fields) { resize(n, fields); }

    void resize(std::size_t n, FieldSet fields) {
        n_ = n;
        ids_.assign(n, 0);
        for (std::size_t i = 0; i < n; ++i)
            ids_[i] = i;
        fields.for_each([&](Field f) { allocate(f); });
    }
    void allocate(Field f) {
        auto& cols = columns_[index(f)];
        if (allocated_.has(f)) return;
        cols.assign(static_cast<std::size_t>(components(f)), std::vector<double>(n_, 0.0));
        allocated_.set(f);
    }
    int components(Field f) const { return component_count<Dim>(f, velocity_components_); }
    int velocity_components() const { return velocity_components_; }
    // MHD scenes carry 3 velocity components in any dimension; widening keeps
    // the existing components and zero-fills the new ones.
    void set_velocity_components(int n) {
        velocity_components_ = n;
        allocated_.for_each([&](Field f) {
            columns_[index(f)].resize(static_cast<std::size_t>(components(f)),
                                      std::vector<double>(n_, 0.0));
        });
    }

    // Frees a field the scene does not use (e.g. u handed to an isothermal scene).
    void release(Field f) {
        columns_[index(f)].clear();
        columns_[index(f)].shrink_to_fit();
        FieldSet kept;
        allocated_.for_each([&](Field g) {
            if (g != f) kept.set(g);
        });
        allocated_ = kept;
    }

    std::size_t size() const { return n_; }
    bool has(Field f) const { return allocated_.has(f); }
    FieldSet allocated() const { return allocated_; }

    double* col(Field f, int c = 0) { return checked(f, c).data(); }
    const double* col(Field f, int c = 0) const {
        return const_cast<Particles*>(this)->checked(f, c).data();
    }
    // Every component's column (nullptr past the last), fetched once per loop
    // rather than once per particle.
    std::array<const double*, 3> columns(Field f) const {
        std::array<const double*, 3> c{};
        for (int k = 0; k < components(f); ++k)
            c[k] = col(f, k);
        return c;
    }
    // nullptr when the field is not allocated (optional inputs of a stage).
    const double* col_or_null(Field f, int c = 0) const { return has(f) ? col(f, c) : nullptr; }
    std::vector<ParticleId>& ids() { return ids_; }
    const std::vector<ParticleId>& ids() const { return ids_; }

    // Reorders every allocated column: new particle i is old particle order[i].
    // The scratch column is kept, so repeated sorts fault in no fresh pages.
    void permute(const std::vector<std::uint32_t>& order) {
        std::vector<double>& tmp = permute_scratch_;
        tmp.resize(n_);
        for (auto& cols : columns_)
            for (auto& c : cols) {
                tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n_, 4096), [&](const auto& r) {
                    for (std::size_t i = r.begin(); i != r.end(); ++i)
                        tmp[i] = c[order[i]];
                });
                c.swap(tmp);
            }
        std::vector<ParticleId> idtmp(n_);
        for (std::size_t i = 0; i < n_; ++i)
            idtmp[i] = ids_[order[i]];
        ids_.swap(idtmp);
    }

private:
    static std::size_t index(Field f) { return static_cast<std::size_t>(f); }
    std::vector<double>& checked(Field f, int c) {
        auto& cols = columns_[index(f)];
        if (c < 0 || static_cast<std::size_t>(c) >= cols.size())
            throw std::logic_error("particle field '" + std::string(field_name(f)) +
                                   "' component " + std::to_string(c) + " is not allocated");
        return cols[static_cast<std::size_t>(c)];
    }

    std::size_t n_ = 0;
    int velocity_components_ = Dim;
    FieldSet allocated_;
    std::vector<ParticleId> ids_;
    std::array<std::vector<std::vector<double>>, static_cast<std::size_t>(Field::count)> columns_;
    std::vector<double> permute_scratch_;
};

} // namespace engine
