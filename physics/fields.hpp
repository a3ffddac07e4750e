// The per-particle fields a scene can carry, and sets of them.
//
// Effects (physics/effect.hpp) declare which fields they own, read (own
// particle / halo) and write; the engine allocates only owned fields and
// derives the step graph's edges from those declarations.
#pragma once

#include <array>
#include <bitset>
#include <cstddef>
#include <initializer_list>
#include <optional>
#include <string_view>

namespace physics {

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
    alpha_visc,
    alpha_cond,
    vsig_max, // max signal speed over neighbours (Courant condition)
    // Per-particle factors of the force walk, set with rho: read at every
    // neighbour, so computed once per particle instead of once per pair.
    inv_h,          // 1 / h
    inv_omega_rho2, // 1 / (Omega rho^2)
    // MHD (allocated only by magnetic scenes)
    B_over_rho, // evolved B/rho at the full step
    B_over_rho_half,
    B_over_rho_pred,
    dBrho_dt,
    B,            // B = rho (B/rho)_pred, set by the density stage
    signal_speed, // sqrt(c_s^2 + B^2 / rho), set with B
    psi_ch,       // evolved psi / c_h
    psi_ch_half,
    psi_ch_pred,
    dpsi_dt,
    psi_subcycle, // pseudo-time psi of the cleaning subcycles (zero at each step's start)
    div_B,        // difference form (cleaning, diagnostics)
    ohmic_rate,   // the explicit Ohmic term's relaxation rate lambda (its timestep limit)
    pm05_source,  // max(|div B|, |curl B|) for the Price & Monaghan switch
    grad_B_norm,  // Frobenius norm of dB^i/dx^j
    alpha_B,
    alpha_B_old, // start-of-step value for evolved switches
    // Switch inputs and start-of-step copies (allocated only by the switches that use them)
    alpha_visc_old,
    alpha_cond_old,
    acceleration_old, // last force evaluation's acceleration (Cullen & Dehnen)
    div_v_corrected,  // matrix-corrected div v (Cullen & Dehnen)
    ddivv_dt,
    shear2, // S:S of the trace-free symmetric velocity gradient
    grad_u_norm,
    laplacian_u,
    drive_acceleration, // turbulence driving at the predicted positions, mean removed
    // Individual timesteps (engine/timestep_hierarchy.hpp): the tick its step
    // began at and its length in ticks, exact integers held as doubles.
    step_begin,
    step_ticks,
    count
};

// vector: Dim components; velocity: Dim in hydro, 3 in MHD (1.5D/2.5D);
// triple: always 3.
enum class Shape { scalar, vector, velocity, triple };

struct FieldInfo {
    std::string_view name;
    Shape shape;
    // Recomputed from other fields before every read: not checkpointed.
    bool derived = false;
};

inline constexpr std::array<FieldInfo, static_cast<std::size_t>(Field::count)> field_info{{
    {"position", Shape::vector},
    {"velocity", Shape::velocity},
    {"velocity_half", Shape::velocity},
    {"velocity_pred", Shape::velocity},
    {"acceleration", Shape::velocity},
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
    {"alpha_visc", Shape::scalar},
    {"alpha_cond", Shape::scalar},
    {"vsig_max", Shape::scalar},
    {"inv_h", Shape::scalar, true},
    {"inv_omega_rho2", Shape::scalar, true},
    {"B_over_rho", Shape::triple},
    {"B_over_rho_half", Shape::triple},
    {"B_over_rho_pred", Shape::triple},
    {"dBrho_dt", Shape::triple},
    {"B", Shape::triple},
    {"signal_speed", Shape::scalar, true},
    {"psi_ch", Shape::scalar},
    {"psi_ch_half", Shape::scalar},
    {"psi_ch_pred", Shape::scalar},
    {"dpsi_dt", Shape::scalar},
    {"psi_subcycle", Shape::scalar},
    {"div_B", Shape::scalar},
    {"ohmic_rate", Shape::scalar, true},
    {"pm05_source", Shape::scalar},
    {"grad_B_norm", Shape::scalar},
    {"alpha_B", Shape::scalar},
    {"alpha_B_old", Shape::scalar},
    {"alpha_visc_old", Shape::scalar},
    {"alpha_cond_old", Shape::scalar},
    {"acceleration_old", Shape::velocity},
    {"div_v_corrected", Shape::scalar},
    {"ddivv_dt", Shape::scalar},
    {"shear2", Shape::scalar},
    {"grad_u_norm", Shape::scalar},
    {"laplacian_u", Shape::scalar},
    {"drive_acceleration", Shape::velocity},
    {"step_begin", Shape::scalar},
    {"step_ticks", Shape::scalar},
}};

constexpr std::string_view field_name(Field f) {
    return field_info[static_cast<std::size_t>(f)].name;
}

constexpr bool is_derived(Field f) {
    return field_info[static_cast<std::size_t>(f)].derived;
}

// The field a name belongs to (checkpoints store columns by name).
constexpr std::optional<Field> field_from_name(std::string_view name) {
    for (std::size_t k = 0; k < field_info.size(); ++k)
        if (field_info[k].name == name) return static_cast<Field>(k);
    return std::nullopt;
}

// Components of a field; velocity-shaped fields have `velocity_components`.
template <int Dim>
constexpr int component_count(Field f, int velocity_components = Dim) {
    switch (field_info[static_cast<std::size_t>(f)].shape) {
    case Shape::scalar:
        return 1;
    case Shape::vector:
        return Dim;
    case Shape::velocity:
        return velocity_components;
    case Shape::triple:
        return 3;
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
    std::size_t size() const { return bits_.count(); }
    bool operator==(const FieldSet& o) const { return bits_ == o.bits_; }
    FieldSet operator&(const FieldSet& o) const {
        FieldSet r;
        r.bits_ = bits_ & o.bits_;
        return r;
    }
    FieldSet without(const FieldSet& o) const {
        FieldSet r;
        r.bits_ = bits_ & ~o.bits_;
        return r;
    }
    FieldSet& operator|=(const FieldSet& o) {
        bits_ |= o.bits_;
        return *this;
    }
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

} // namespace physics
