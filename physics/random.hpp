// A seeded random-number generator whose whole state is four 64-bit words, so
// that it can be checkpointed exactly and gives the same sequence on every
// platform (std::normal_distribution's algorithm is implementation-defined).
//
//   physics::Random rng(42);
//   auto [g1, g2] = rng.gaussian_pair(); // two independent N(0, 1) samples
//
// xoshiro256** (Blackman & Vigna 2018), seeded by splitmix64; Gaussians by the
// Box-Muller transform, both values of each pair used so that no spare sample
// sits outside the saved state.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <utility>

namespace physics {

class Random {
public:
    using State = std::array<std::uint64_t, 4>;

    explicit Random(std::uint64_t seed = 1) {
        std::uint64_t z = seed;
        for (auto& w : s_)
            w = splitmix64(z);
    }

    std::uint64_t next() {
        const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
        const std::uint64_t t = s_[1] << 17;
        s_[2] ^= s_[0];
        s_[3] ^= s_[1];
        s_[1] ^= s_[2];
        s_[0] ^= s_[3];
        s_[2] ^= t;
        s_[3] = rotl(s_[3], 45);
        return result;
    }

    // Uniform in (0, 1]: never 0, so that log(u) is finite.
    double uniform_open_zero() { return (static_cast<double>(next() >> 11) + 1.0) * 0x1.0p-53; }

    std::pair<double, double> gaussian_pair() {
        const double radius = std::sqrt(-2.0 * std::log(uniform_open_zero()));
        const double angle = 2.0 * std::numbers::pi * uniform_open_zero();
        return {radius * std::cos(angle), radius * std::sin(angle)};
    }

    const State& state() const { return s_; }
    void set_state(const State& s) { s_ = s; }

private:
    static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
    static std::uint64_t splitmix64(std::uint64_t& z) {
        std::uint64_t r = (z += 0x9e3779b97f4a7c15ULL);
        r = (r ^ (r >> 30)) * 0xbf58476d1ce4e5b9ULL;
        r = (r ^ (r >> 27)) * 0x94d049bb133111ebULL;
        return r ^ (r >> 31);
    }

    State s_{};
};

} // namespace physics
