// The per-particle fields the engine can store, and sets of them.
//
// A scene allocates only the fields it needs (DESIGN section 6); stages
// declare which fields they read (own particle / halo) and write, and the step
// graph derives its edges from those declarations.
#pragma once

#include <array>
#include <bitset>
#include <cstddef>
#include <initializer_list>
#include <string_view>

namespace engine {

enum class Field : int {
    position,
    velocity,      // full-step velocity v^{n}
    velocity_half, // v^{n+1/2} after the opening kick
    velocity_pred, // predicted v^{n+1}, read by the derivative stages
    acceleration,
    mass,
    smoothing_length,
    density,
    omega, // grad-h term
    pressure,
    sound_speed,
    internal_energy, // full-step u^{n}
    internal_energy_half,
    internal_energy_pred,
    dudt,
    div_v,
    curl_v,
    alpha_visc,
    alpha_cond,
    vsig_max, // max signal speed over neighbours (Courant condition)
    count
};

enum class Shape { scalar, vector, curl }; // curl: 1 component in 2D, 3 in 3D, 0 in 1D

struct FieldInfo {
    std::string_view name;
    Shape shape;
};

inline constexpr std::array<FieldInfo, static_cast<std::size_t>(Field::count)> field_info{{
    {"position", Shape::vector},
    {"velocity", Shape::vector},
    {"velocity_half", Shape::vector},
    {"velocity_pred", Shape::vector},
    {"acceleration", Shape::vector},
    {"mass", Shape::scalar},
    {"smoothing_length", Shape::scalar},
    {"density", Shape::scalar},
    {"omega", Shape::scalar},
    {"pressure", Shape::scalar},
    {"sound_speed", Shape::scalar},
    {"internal_energy", Shape::scalar},
    {"internal_energy_half", Shape::scalar},
    {"internal_energy_pred", Shape::scalar},
    {"dudt", Shape::scalar},
    {"div_v", Shape::scalar},
    {"curl_v", Shape::curl},
    {"alpha_visc", Shape::scalar},
    {"alpha_cond", Shape::scalar},
    {"vsig_max", Shape::scalar},
}};

constexpr std::string_view field_name(Field f) {
    return field_info[static_cast<std::size_t>(f)].name;
}

template <int Dim>
constexpr int component_count(Field f) {
    switch (field_info[static_cast<std::size_t>(f)].shape) {
    case Shape::scalar:
        return 1;
    case Shape::vector:
        return Dim;
    case Shape::curl:
        return Dim == 1 ? 0 : Dim == 2 ? 1 : 3;
    }
    return 1;
}

class FieldSet {
public:
    FieldSet() = default;
    FieldSet(std::initializer_list<Field> fields) {
        for (Field f : fields)
            set(f);
    }
    void set(Field f) { bits_.set(static_cast<std::size_t>(f)); }
    bool has(Field f) const { return bits_.test(static_cast<std::size_t>(f)); }
    bool intersects(const FieldSet& o) const { return (bits_ & o.bits_).any(); }
    bool empty() const { return bits_.none(); }
    FieldSet operator|(const FieldSet& o) const {
        FieldSet r;
        r.bits_ = bits_ | o.bits_;
        return r;
    }
    template <class Fn>
    void for_each(Fn&& fn) const {
        for (std::size_t i = 0; i < bits_.size(); ++i)
            if (bits_.test(i)) fn(static_cast<Field>(i));
    }

private:
    std::bitset<static_cast<std::size_t>(Field::count)> bits_;
};

} // namespace engine
