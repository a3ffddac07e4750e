// How a physics effect is declared: the fields it owns, its share of each
// shared stage of the step, its evolved variables, diagnostics, snapshot
// fields and timestep limits (docs/design.md section 6). The engine derives
// allocation, graph nodes and edges, NaN checks, the integrator's variable
// list, energy.csv columns and snapshot export from these declarations alone.
//
//   physics::Effect<3> gravity{.name = "uniform gravity"};
//   gravity.force_terms.push_back({{.own = {}, .writes = {Field::acceleration}},
//       [g](const FieldView& v) {
//           double* az = v.write(Field::acceleration, 2);
//           return [=](std::size_t i, const HydroForce<3>&) { az[i] -= g; };
//       }});
//
// Stage bodies reach columns only through a FieldView built from their own
// declaration: touching an undeclared field throws std::logic_error naming the
// effect, the stage and the field, so a forgotten halo read cannot become a
// silent data race in the task graph.
#pragma once

#include "physics/field_view.hpp"
#include "physics/pair_term.hpp"
#include "physics/periodic.hpp"

#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace physics {

// The shared stages of a step, in graph order (docs/design.md section 3).
enum class Stage : int {
    prepare,         // once per step, serially, before the graph: effect state (a driving pattern)
    external,        // per block, needing only positions and time: runs beside the density solve
    external_reduce, // global (one node, particle order) after `external`; its results must
                     // be in the fields it declares (later nodes wait only when they conflict)
    density,         // after the density and grad-h solve: equation of state, B from B/rho
    gradients,       // one neighbour walk that sums every gradient an effect asks for
    switches,        // per-particle switch updates
    forces,          // own-particle terms after the shared force walk
    reduce,          // global reductions between forces and the kick (one node, block order)
    integrate,       // before the closing kick
    start,           // once, after the first density solve and before the first step
    count
};
constexpr const char* stage_name(Stage s) {
    constexpr const char* names[] = {"prepare",   "external", "external reduce", "density",
                                     "gradients", "switches", "forces",          "reduce",
                                     "integrate", "start"};
    return names[static_cast<int>(s)];
}

// One block's share of a stage: the particles to update and their neighbours.
template <int Dim>
struct BlockContext {
    std::size_t block = 0;
    std::span<const std::uint32_t> active; // particles of the block to update
    const std::uint64_t* offset = nullptr; // CSR candidate lists (sorted, self excluded)
    const std::uint32_t* index = nullptr;
    // Interaction lists: the candidates with r < R max(h_a, h_b), same
    // offsets; null before the density solve (then neighbours = candidates).
    const std::uint32_t* pair_index = nullptr;
    const std::uint32_t* pair_count = nullptr;
    double dt = 0;   // the step being taken (global steps; NaN with individual ones)
    double time = 0; // the time the stage's values are for: the end of the step
    // With individual timesteps, each particle's own step (null: dt for all).
    const double* step = nullptr;
    double dt_of(std::size_t i) const { return step ? step[i] : dt; }
    PeriodicWrap<Dim> wrap;
    // Every b that may interact with i this step (walks after the density solve).
    std::span<const std::uint32_t> neighbours(std::size_t i) const {
        if (pair_count) return {pair_index + offset[i], pair_count[i]};
        return candidates(i);
    }
    // Every b within i's search radius (the density solve, while h moves).
    std::span<const std::uint32_t> candidates(std::size_t i) const {
        return {index + offset[i], index + offset[i + 1]};
    }
};

// Particle i's neighbours inside its own kernel support R h_i, with the kernel
// gradient: grad_i W_ij(h_i) = dx[.][k] * dw[k] (dx = x_i - x_j, minimum image).
// Built once per particle by the gradient walk and shared by every term.
template <int Dim>
struct KernelPairs {
    std::size_t i = 0;
    std::size_t count = 0;
    std::vector<std::uint32_t> j;
    std::array<std::vector<double>, Dim> dx;
    std::vector<double> dw; // F(r, h_i) / r, F = dW/dr <= 0
    void resize(std::size_t n) {
        j.resize(n);
        for (auto& c : dx)
            c.resize(n);
        dw.resize(n);
    }
};

template <int Dim>
using BlockBody = std::function<void(const BlockContext<Dim>&, const FieldView&)>;

// A per-block body at one stage.
template <int Dim>
struct Hook {
    Stage stage;
    Access access;
    BlockBody<Dim> run;
};

// A term of the shared gradient walk: bound to its columns once per block,
// then called for each particle with that particle's kernel pairs.
template <int Dim>
struct GradientTerm {
    Access access;
    std::function<std::function<void(const KernelPairs<Dim>&)>(const FieldView&)> bind;
};

// An own-particle term after the shared force walk, adding into the shared
// derivatives (acceleration, du/dt, d(B/rho)/dt) or reading its by-products
// (div v, the difference and symmetric div B).
template <int Dim>
struct ForceTerm {
    Access access;
    std::function<std::function<void(std::size_t, const HydroForce<Dim>&)>(const FieldView&)> bind;
};

// y evolved by kick-drift-kick: y_half = y + dt/2 rate, y_pred = y_half + dt/2 rate
// (read by the derivative stages), closing kick y = y_half + dt/2 rate.
struct Evolved {
    Field value, half, pred, rate;
};

// A start-of-step copy, so that a repeated step reads the same values.
struct Keep {
    Field from, to;
};

// State an effect keeps outside the particle store (a random-number
// generator, mode amplitudes), saved in checkpoints so that a restarted run is
// bitwise the same as one never stopped. The values are doubles; pack integers
// losslessly (a 64-bit generator state fits exactly in std::bit_cast<double>).
struct SavedState {
    std::string name;
    std::function<std::vector<double>()> save;
    std::function<void(const std::vector<double>&)> restore;
};

enum class Reduce { sum, max, mean };

// One energy.csv column: a per-block partial (sum or max), combined in block order.
template <int Dim>
struct Diagnostic {
    std::string name;
    Reduce op = Reduce::sum;
    bool energy = false; // counts towards the total energy column
    Access access;       // own reads only
    std::function<double(const BlockContext<Dim>&, const FieldView&)> partial;
};

// A quantity's dimensions as powers of mass, length and time, for the unit
// attributes snapshots carry. Code units are one unit of each; B is in the
// units where the magnetic pressure is B^2 / 2, dimensionally M^1/2 L^-1/2 t^-1
// (Gaussian B / sqrt(4 pi)).
struct Dimensions {
    double mass = 0, length = 0, time = 0;
};
namespace dimensions {
inline constexpr Dimensions none{};
inline constexpr Dimensions length{0, 1, 0};
inline constexpr Dimensions velocity{0, 1, -1};
inline constexpr Dimensions mass{1, 0, 0};
inline constexpr Dimensions density{1, -3, 0};
inline constexpr Dimensions specific_energy{0, 2, -2};
inline constexpr Dimensions pressure{1, -1, -2};
inline constexpr Dimensions magnetic_field{0.5, -0.5, -1};
inline constexpr Dimensions magnetic_divergence{0.5, -1.5, -1};
} // namespace dimensions

// A snapshot dataset: a field, optionally multiplied by another (B = rho (B/rho)),
// with its dimensions and a line saying what it holds.
struct Output {
    std::string dataset;
    Field field;
    Dimensions dimensions;
    std::string description;
    Field times = Field::count; // count: none
};

// A timestep condition: lower(ctx, view, dt) lowers dt[i] to the largest
// step the condition allows particle i, for each active i of the block (dt
// is indexed like the particle store and starts at infinity). Per particle,
// not per block: the timestep bins (engine/timestep_bins.hpp) need each one's.
template <int Dim>
struct TimestepLimit {
    std::string name;
    Access access;
    std::function<void(const BlockContext<Dim>&, const FieldView&, double* dt)> lower;
};

// A neighbour walk of its own, for work that must see every neighbour's result
// of the walk before it (the cleaning subcycles).
template <int Dim>
struct Walk {
    std::string name;
    Access access;
    BlockBody<Dim> run;
};

// Walks repeated after the closing kick, on the step's final positions and
// smoothing lengths: `setup` once with every particle active, then `rounds`
// times each walk in order, each one finished on every block before the next
// starts. The engine runs them as one global node between the kick and the
// diagnostics, so a step with subcycles costs about two walks more per round.
template <int Dim>
struct Subcycles {
    std::string name;
    int rounds = 0;
    Walk<Dim> setup;
    std::vector<Walk<Dim>> walks;
};

template <int Dim>
struct Effect {
    std::string name;
    FieldSet requires_input; // must come with the initial conditions
    FieldSet owns;           // allocated only when the scene has this effect
    std::vector<std::pair<Field, double>> initial_values;
    std::vector<Hook<Dim>> hooks;
    std::vector<GradientTerm<Dim>> gradient_terms;
    std::vector<PairTermDeclaration> pair_terms; // its terms of the shared force walk
    std::vector<ForceTerm<Dim>> force_terms;
    std::vector<Evolved> evolved;
    std::vector<Keep> keep;
    std::vector<Diagnostic<Dim>> diagnostics;
    std::vector<Output> outputs;
    std::vector<TimestepLimit<Dim>> timestep_limits;
    std::vector<Subcycles<Dim>> subcycles;
    std::vector<std::pair<std::string, std::string>> scheme; // snapshot HydroScheme attributes
    std::vector<SavedState> state;                           // checkpointed besides the fields
};

// Per-block sum and maximum helpers for diagnostics.
template <int Dim, class Fn>
double block_sum(const BlockContext<Dim>& ctx, Fn&& value) {
    double s = 0;
    for (const std::uint32_t i : ctx.active)
        s += value(i);
    return s;
}
// The maximum over nothing is -inf, so that negative values reduce correctly.
template <int Dim, class Fn>
double block_max(const BlockContext<Dim>& ctx, Fn&& value) {
    double s = -std::numeric_limits<double>::infinity();
    for (const std::uint32_t i : ctx.active)
        s = std::max(s, value(i));
    return s;
}

// "<prefix>_mean" and "<prefix>_max" of a per-particle field (a switch's alpha).
template <int Dim>
void add_mean_and_max(std::vector<Diagnostic<Dim>>& out, const std::string& prefix, Field f) {
    const Access reads{{f}, {}, {}};
    out.push_back({prefix + "_mean", Reduce::mean, false, reads,
                   [f](const BlockContext<Dim>& ctx, const FieldView& v) {
                       const double* a = v.own(f);
                       return block_sum(ctx, [&](std::size_t i) { return a[i]; });
                   }});
    out.push_back({prefix + "_max", Reduce::max, false, reads,
                   [f](const BlockContext<Dim>& ctx, const FieldView& v) {
                       const double* a = v.own(f);
                       return block_max(ctx, [&](std::size_t i) { return a[i]; });
                   }});
}

} // namespace physics
