// Stochastic turbulence forcing (Federrath et al. 2010, A&A 512, A81; docs/design.md
// section 4): one Ornstein-Uhlenbeck process per Fourier mode with
// k_min <= |k| L / 2 pi <= k_max in a periodic cube of side L, a parabolic
// amplitude peaking between the two, and the projection
// P^zeta = zeta P_perp + (1 - zeta) P_par, normalised by 1/sqrt(1 - 2 zeta + 3 zeta^2)
// so that the rms force does not depend on the solenoidal weight zeta.
//
//   physics::ForcingConfig cfg{.box_length = 1, .correlation_time = 0.05,
//                              .rms_acceleration = 200, .update_interval = 0.0025};
//   physics::ForcingPattern pattern(cfg);
//   pattern.advance_to(t);                       // once per step, serially
//   auto a = pattern.acceleration({x, y, z});    // per particle, any thread
//
// The force field is F(x) = sum over modes of 2 Re[c_k exp(i k.x)], one mode per
// +-k pair (F is real). Its pattern changes every update_interval: update j is
// in use for j dt_u <= t < (j + 1) dt_u. The whole state (the OU values, the
// generator, the update count) is save()d as doubles, so a restarted run
// continues bitwise.
#pragma once

#include "physics/random.hpp"

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace physics {

struct ForcingConfig {
    double box_length = 1.0;
    double correlation_time = 0.05;  // T: Federrath's L / (2 M c_s)
    double rms_acceleration = 1.0;   // stationary rms of |F| over the box and over time
    double solenoidal_weight = 1.0;  // zeta: 1 solenoidal, 0 compressive
    double k_min = 1.0, k_max = 3.0; // |k| L / 2 pi
    double update_interval = 0.0025; // the pattern's lifetime
    std::uint64_t seed = 1;
};

// One +-k pair: integer wave numbers n (k = 2 pi n / L) with the first
// non-zero component positive.
struct ForcingMode {
    std::array<int, 3> n{};
    std::array<double, 3> k{};
    double amplitude = 0;
};

// Federrath's parabola: 1 at the middle of [k_min, k_max], 0 at both ends.
inline double parabolic_amplitude(double k, double k_min, double k_max) {
    const double centre = 0.5 * (k_min + k_max), half_width = 0.5 * (k_max - k_min);
    const double x = (k - centre) / half_width;
    return std::max(0.0, 1.0 - x * x);
}

// Every +-k pair in the shell, including the ones the parabola gives zero
// weight (the shell's edges): 61 pairs, 122 wave vectors, for [1, 3].
inline std::vector<ForcingMode> forcing_modes(double k_min, double k_max, double box_length) {
    std::vector<ForcingMode> modes;
    const int n_max = static_cast<int>(std::floor(k_max));
    const double two_pi_over_l = 2.0 * std::numbers::pi / box_length;
    for (int nx = -n_max; nx <= n_max; ++nx)
        for (int ny = -n_max; ny <= n_max; ++ny)
            for (int nz = -n_max; nz <= n_max; ++nz) {
                const bool first_of_pair = nx > 0 || (nx == 0 && (ny > 0 || (ny == 0 && nz > 0)));
                if (!first_of_pair) continue;
                const double k = std::sqrt(double(nx * nx + ny * ny + nz * nz));
                // Integer shells: compare |n|^2 exactly, not |n| after a sqrt.
                const int n2 = nx * nx + ny * ny + nz * nz;
                if (n2 < k_min * k_min - 1e-9 || n2 > k_max * k_max + 1e-9) continue;
                modes.push_back({{nx, ny, nz},
                                 {two_pi_over_l * nx, two_pi_over_l * ny, two_pi_over_l * nz},
                                 parabolic_amplitude(k, k_min, k_max)});
            }
    return modes;
}

// 1/sqrt(1 - 2 zeta + 3 zeta^2): an isotropic random vector's projection by
// P^zeta keeps 2 zeta^2 + (1 - zeta)^2 of its variance in 3D.
inline double solenoidal_normalisation(double zeta) {
    return 1.0 / std::sqrt(1.0 - 2.0 * zeta + 3.0 * zeta * zeta);
}

class ForcingPattern {
public:
    static constexpr int max_wave_number = 8; // |n_d| L / 2 pi per axis
    explicit ForcingPattern(const ForcingConfig& cfg)
        : cfg_(cfg), modes_(forcing_modes(cfg.k_min, cfg.k_max, cfg.box_length)), rng_(cfg.seed) {
        if (!(cfg.correlation_time > 0) || !(cfg.update_interval > 0) || !(cfg.box_length > 0))
            throw std::invalid_argument("forcing: correlation time, update interval and box "
                                        "length must be positive");
        if (cfg.solenoidal_weight < 0 || cfg.solenoidal_weight > 1)
            throw std::invalid_argument("forcing: solenoidal weight " +
                                        std::to_string(cfg.solenoidal_weight) +
                                        " is outside [0, 1]");
        // Drop the modes of zero weight from the sums; count() still reports all.
        std::erase_if(modes_, [](const ForcingMode& m) { return m.amplitude <= 0; });
        if (modes_.empty()) throw std::invalid_argument("forcing: no mode has a non-zero weight");
        double sum_a2 = 0;
        for (const auto& m : modes_)
            sum_a2 += m.amplitude * m.amplitude;
        // <|F|^2> = sum over pairs of 2 (|a'|^2 + |b'|^2) = 4 sigma^2 sum amp^2.
        sigma_ = cfg.rms_acceleration / (2.0 * std::sqrt(sum_a2));
        n_max_ = 0;
        for (const auto& m : modes_)
            for (int d = 0; d < 3; ++d)
                n_max_ = std::max(n_max_, std::abs(m.n[static_cast<std::size_t>(d)]));
        if (n_max_ > max_wave_number)
            throw std::invalid_argument("forcing: k_max " + std::to_string(cfg.k_max) +
                                        " is above the largest supported " +
                                        std::to_string(max_wave_number));
        ou_.resize(6 * modes_.size());
        for (std::size_t i = 0; i < ou_.size(); i += 2) { // stationary from the start
            const auto [g1, g2] = rng_.gaussian_pair();
            ou_[i] = sigma_ * g1;
            ou_[i + 1] = sigma_ * g2;
        }
        project();
    }

    // Moves to the pattern in use at time t (never backwards).
    void advance_to(double t) {
        const auto target =
            static_cast<std::uint64_t>(std::max(0.0, std::floor(t / cfg_.update_interval)));
        while (updates_ < target)
            step();
    }

    // F at x (measured from the box's lower corner).
    std::array<double, 3> acceleration(const std::array<double, 3>& x) const {
        // exp(i 2 pi n x_d / L) for n = 0..n_max, per axis; negative n by conjugation.
        double re[3][max_wave_number + 1], im[3][max_wave_number + 1];
        const double two_pi_over_l = 2.0 * std::numbers::pi / cfg_.box_length;
        for (int d = 0; d < 3; ++d) {
            const double theta = two_pi_over_l * x[static_cast<std::size_t>(d)];
            re[d][0] = 1;
            im[d][0] = 0;
            re[d][1] = std::cos(theta);
            im[d][1] = std::sin(theta);
            for (int n = 2; n <= n_max_; ++n) {
                re[d][n] = re[d][n - 1] * re[d][1] - im[d][n - 1] * im[d][1];
                im[d][n] = re[d][n - 1] * im[d][1] + im[d][n - 1] * re[d][1];
            }
        }
        std::array<double, 3> f{0, 0, 0};
        for (std::size_t m = 0; m < modes_.size(); ++m) {
            double pr = 1, pi = 0; // exp(i k.x), axis by axis
            for (int d = 0; d < 3; ++d) {
                const int n = modes_[m].n[static_cast<std::size_t>(d)];
                const double r = re[d][std::abs(n)], s = n < 0 ? -im[d][-n] : im[d][n];
                const double t = pr * r - pi * s;
                pi = pr * s + pi * r;
                pr = t;
            }
            const double* c = &coeff_[6 * m]; // a' (real part), b' (imaginary part)
            for (int d = 0; d < 3; ++d)
                f[static_cast<std::size_t>(d)] += 2.0 * (c[d] * pr - c[3 + d] * pi);
        }
        return f;
    }

    // The modes that carry weight, and their projected coefficients
    // (6 per mode: the real then the imaginary part of c_k).
    const std::vector<ForcingMode>& modes() const { return modes_; }
    const std::vector<double>& coefficients() const { return coeff_; }
    // The OU values before projection (6 per mode) and their stationary sigma.
    const std::vector<double>& ou_values() const { return ou_; }
    double ou_sigma() const { return sigma_; }
    std::uint64_t updates() const { return updates_; }
    const ForcingConfig& config() const { return cfg_; }

    std::vector<double> save() const {
        std::vector<double> s{std::bit_cast<double>(updates_)};
        for (const std::uint64_t w : rng_.state())
            s.push_back(std::bit_cast<double>(w));
        s.insert(s.end(), ou_.begin(), ou_.end());
        return s;
    }
    void restore(const std::vector<double>& s) {
        if (s.size() != 5 + ou_.size())
            throw std::invalid_argument("forcing state holds " + std::to_string(s.size()) +
                                        " values, expected " + std::to_string(5 + ou_.size()) +
                                        " (a different mode set?)");
        updates_ = std::bit_cast<std::uint64_t>(s[0]);
        Random::State st;
        for (std::size_t w = 0; w < 4; ++w)
            st[w] = std::bit_cast<std::uint64_t>(s[1 + w]);
        rng_.set_state(st);
        std::copy(s.begin() + 5, s.end(), ou_.begin());
        project();
    }

private:
    // One exact OU update over the interval: x <- f x + sigma sqrt(1 - f^2) xi.
    void step() {
        const double f = std::exp(-cfg_.update_interval / cfg_.correlation_time);
        const double kick = sigma_ * std::sqrt(1.0 - f * f);
        for (std::size_t i = 0; i < ou_.size(); i += 2) {
            const auto [g1, g2] = rng_.gaussian_pair();
            ou_[i] = f * ou_[i] + kick * g1;
            ou_[i + 1] = f * ou_[i + 1] + kick * g2;
        }
        ++updates_;
        project();
    }

    // c' = amplitude N_zeta (zeta c + (1 - 2 zeta) k (k.c) / k^2), real and imaginary parts.
    void project() {
        coeff_.resize(ou_.size());
        const double zeta = cfg_.solenoidal_weight;
        const double norm = solenoidal_normalisation(zeta);
        for (std::size_t m = 0; m < modes_.size(); ++m) {
            const auto& k = modes_[m].k;
            const double k2 = k[0] * k[0] + k[1] * k[1] + k[2] * k[2];
            for (int part = 0; part < 2; ++part) {
                const double* c = &ou_[6 * m + 3 * static_cast<std::size_t>(part)];
                double* out = &coeff_[6 * m + 3 * static_cast<std::size_t>(part)];
                const double kc = (k[0] * c[0] + k[1] * c[1] + k[2] * c[2]) / k2;
                for (std::size_t d = 0; d < 3; ++d)
                    out[d] =
                        modes_[m].amplitude * norm * (zeta * c[d] + (1.0 - 2.0 * zeta) * k[d] * kc);
            }
        }
    }

    ForcingConfig cfg_;
    std::vector<ForcingMode> modes_;
    Random rng_;
    double sigma_ = 0;
    int n_max_ = 0;
    std::uint64_t updates_ = 0;
    std::vector<double> ou_, coeff_;
};

} // namespace physics
