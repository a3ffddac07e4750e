// Exact Riemann solver for the 1D Euler equations of an ideal gas (Toro,
// "Riemann Solvers and Numerical Methods for Fluid Dynamics", ch. 4): the
// star pressure is the root of f(p) = f_L(p) + f_R(p) + (u_R - u_L), found by
// a bracketed Newton iteration, and the self-similar solution is sampled in
// xi = (x - x0)/t.
//
//   physics::exact::RiemannSolver sod({1.0, 0.0, 1.0}, {0.125, 0.0, 0.1}, 1.4);
//   physics::exact::GasState w = sod.at(x, 0.2);
#pragma once

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace physics::exact {

// Primitive state: density, velocity, pressure.
struct GasState {
    double rho, u, p;
};

// Star region between the two nonlinear waves. For a shock the speed is the
// shock speed; for a rarefaction it is the tail speed (the edge next to the
// star region).
struct StarState {
    double p, u, rho_left, rho_right;
    double shock_or_tail_speed_left, shock_or_tail_speed_right;
};

enum class WaveType { Shock, Rarefaction };

// One nonlinear wave. `head` is the edge that meets the undisturbed gas and
// `tail` the edge next to the star region; for a shock both equal its speed.
struct Wave {
    WaveType type;
    double head, tail;
    bool is_shock() const { return type == WaveType::Shock; }
};

class RiemannSolver {
public:
    RiemannSolver(GasState left, GasState right, double gamma)
        : left_(left), right_(right), gamma_(gamma) {
        validate();
        c_left_ = sound_speed(left_);
        c_right_ = sound_speed(right_);
        check_no_vacuum();
        solve();
    }

    const StarState& star() const { return star_; }
    const Wave& left_wave() const { return wave_left_; }
    const Wave& right_wave() const { return wave_right_; }
    const GasState& left() const { return left_; }
    const GasState& right() const { return right_; }
    double gamma() const { return gamma_; }
    // Number of iterations the star-pressure root finder took (diagnostic).
    int iterations() const { return iterations_; }

    // Full self-similar solution at xi = (x - x0)/t. On the contact itself
    // (xi == u*) the left star state is returned.
    GasState sample(double xi) const {
        if (xi <= star_.u) return sample_left(xi);
        return sample_right(xi);
    }

    // Solution at position x and time t for a discontinuity initially at x0.
    // At t == 0 the initial data are returned (left state for x < x0, right
    // state for x >= x0).
    GasState at(double x, double t, double x0 = 0.0) const {
        if (!(t >= 0.0)) throw std::invalid_argument("RiemannSolver::at: t must be >= 0");
        if (t == 0.0) return x < x0 ? left_ : right_;
        return sample((x - x0) / t);
    }

private:
    GasState left_, right_;
    double gamma_;
    double c_left_ = 0.0, c_right_ = 0.0;
    StarState star_{};
    Wave wave_left_{WaveType::Rarefaction, 0.0, 0.0};
    Wave wave_right_{WaveType::Rarefaction, 0.0, 0.0};
    int iterations_ = 0;

    double sound_speed(const GasState& w) const { return std::sqrt(gamma_ * w.p / w.rho); }

    void validate() const {
        if (!std::isfinite(gamma_) || gamma_ <= 1.0)
            throw std::invalid_argument("RiemannSolver: gamma must be > 1");
        auto check = [](const GasState& w, const char* side) {
            if (!std::isfinite(w.rho) || !std::isfinite(w.u) || !std::isfinite(w.p))
                throw std::invalid_argument(std::string("RiemannSolver: non-finite ") + side +
                                            " state");
            if (w.rho <= 0.0)
                throw std::invalid_argument(std::string("RiemannSolver: ") + side +
                                            " density must be > 0");
            if (w.p < 0.0)
                throw std::invalid_argument(std::string("RiemannSolver: ") + side +
                                            " pressure must be >= 0");
        };
        check(left_, "left");
        check(right_, "right");
    }

    // Pressure positivity condition (Toro ch. 4): if the two rarefactions
    // could separate the gas faster than it can follow, a vacuum opens, which
    // this solver does not represent. Cold gas at rest (both p = 0, du = 0) is
    // a plain contact with p* = 0 and is allowed.
    void check_no_vacuum() const {
        const double du = right_.u - left_.u;
        const double limit = 2.0 / (gamma_ - 1.0) * (c_left_ + c_right_);
        const bool cold = (c_left_ + c_right_) == 0.0;
        if ((cold && du > 0.0) || (!cold && du >= limit))
            throw std::invalid_argument("RiemannSolver: initial data generate a vacuum");
    }

    // f_K(p) and its derivative: Rankine-Hugoniot for a shock (p > p_K),
    // isentropic relations for a rarefaction. The shock branch is written
    // without dividing by p_K so that a cold state (p_K = 0) works.
    struct FK {
        double f, df;
    };
    FK pressure_function(double p, const GasState& w, double c) const {
        const double g = gamma_;
        if (p > w.p) {
            const double a = 2.0 / ((g + 1.0) * w.rho);
            const double b = (g - 1.0) / (g + 1.0) * w.p;
            const double q = std::sqrt(a / (p + b));
            return {(p - w.p) * q, q * (1.0 - 0.5 * (p - w.p) / (p + b))};
        }
        // Rarefaction (p <= p_K, so p_K > 0 here unless p = p_K = 0).
        if (w.p == 0.0) return {0.0, std::numeric_limits<double>::infinity()};
        const double ratio = p / w.p;
        const double f = 2.0 * c / (g - 1.0) * (std::pow(ratio, (g - 1.0) / (2.0 * g)) - 1.0);
        const double df = p > 0.0 ? std::pow(ratio, -(g + 1.0) / (2.0 * g)) / (w.rho * c)
                                  : std::numeric_limits<double>::infinity();
        return {f, df};
    }

    double f_total(double p, double* df) const {
        const FK l = pressure_function(p, left_, c_left_);
        const FK r = pressure_function(p, right_, c_right_);
        if (df) *df = l.df + r.df;
        return l.f + r.f + (right_.u - left_.u);
    }

    // Initial guess (Toro's adaptive choice among the PVRS, two-rarefaction
    // and two-shock approximations, ch. 9). Only a starting point: the iteration is bracketed, so a
    // poor guess costs iterations, not correctness.
    double initial_guess() const {
        const double g = gamma_;
        const double du = right_.u - left_.u;
        const double pmin = std::fmin(left_.p, right_.p);
        const double pmax = std::fmax(left_.p, right_.p);
        const double ppv = 0.5 * (left_.p + right_.p) -
                           0.125 * du * (left_.rho + right_.rho) * (c_left_ + c_right_);
        double guess;
        if (pmax / pmin < 2.0 && pmin <= ppv && ppv <= pmax) {
            guess = ppv;
        } else if (ppv < pmin && pmin > 0.0) {
            // Two rarefactions: exact when both waves are rarefactions.
            const double z = (g - 1.0) / (2.0 * g);
            const double num = c_left_ + c_right_ - 0.5 * (g - 1.0) * du;
            const double den = c_left_ / std::pow(left_.p, z) + c_right_ / std::pow(right_.p, z);
            guess = std::pow(num / den, 1.0 / z);
        } else {
            // Two shocks, linearised about the PVRS pressure.
            const double p0 = std::fmax(0.0, ppv);
            auto gk = [&](const GasState& w) {
                const double a = 2.0 / ((g + 1.0) * w.rho);
                const double b = (g - 1.0) / (g + 1.0) * w.p;
                return std::sqrt(a / (p0 + b));
            };
            const double gl = gk(left_), gr = gk(right_);
            guess = (gl * left_.p + gr * right_.p - du) / (gl + gr);
        }
        if (!std::isfinite(guess) || guess <= 0.0) {
            // Cold or strongly colliding gas: fall back on a ram-pressure scale.
            guess = std::fmax(pmax, 0.25 * (left_.rho + right_.rho) * du * du);
        }
        return guess;
    }

    // Root of the increasing, concave f(p) on (0, inf). f(0) < 0 whenever no
    // vacuum forms, so [0, hi] with f(hi) > 0 brackets the root. Newton steps
    // that leave the bracket (from the right they can overshoot to p < 0) are
    // replaced by a bisection in log p, since near-vacuum roots can sit many
    // decades below the guess (p* ~ 1e-50 happens for gamma near 1).
    double solve_star_pressure() {
        const double du = right_.u - left_.u;
        if (c_left_ + c_right_ == 0.0 && du == 0.0) return 0.0; // cold contact
        double lo = 0.0, hi = std::numeric_limits<double>::infinity();
        double p = initial_guess();
        double df = 0.0;
        double f = f_total(p, &df);
        if (f == 0.0) return p;
        if (f < 0.0) {
            // Grow the probe by squaring factors: a root far above the guess
            // is bracketed in O(log log) evaluations.
            lo = p;
            double factor = 2.0;
            for (int k = 0; k < 64 && !std::isfinite(hi); ++k) {
                const double probe = lo * factor;
                double dprobe = 0.0;
                const double fp = f_total(probe, &dprobe);
                if (!std::isfinite(probe) || !std::isfinite(fp)) break;
                if (fp >= 0.0) {
                    hi = probe;
                } else {
                    lo = probe;
                    p = probe;
                    f = fp;
                    df = dprobe;
                    factor *= factor;
                }
            }
            if (!std::isfinite(hi)) throw std::runtime_error("RiemannSolver: no bracket for p*");
        } else {
            hi = p;
        }
        constexpr double rel_tol = 1e-15;
        double shrink = 0.5; // used while lo == 0, squared after each use
        for (iterations_ = 1; iterations_ <= 200; ++iterations_) {
            // Newton converges quadratically, so a step below the tolerance
            // means p is already that close (this also catches steps lost to
            // rounding, which would otherwise look like leaving the bracket).
            const double step = f / df;
            if (std::fabs(step) <= rel_tol * p) return std::fmin(std::fmax(p - step, lo), hi);
            double next = p - step;
            if (!(next > lo && next < hi)) {
                if (lo > 0.0) {
                    next = hi > 4.0 * lo ? std::sqrt(lo) * std::sqrt(hi) : 0.5 * (lo + hi);
                } else {
                    next = hi * shrink;
                    shrink *= shrink;
                    if (!(next > 0.0)) return hi; // root below the smallest double
                }
            }
            p = next;
            f = f_total(p, &df);
            if (f == 0.0) return p;
            if (f < 0.0)
                lo = p;
            else
                hi = p;
            if (hi - lo <= 4.0 * std::numeric_limits<double>::epsilon() * hi) return p;
        }
        return p; // not reached in practice; p is then within the final bracket
    }

    void solve() {
        const double g = gamma_;
        const double ps = solve_star_pressure();
        const FK fl = pressure_function(ps, left_, c_left_);
        const FK fr = pressure_function(ps, right_, c_right_);
        const double us = 0.5 * (left_.u + right_.u) + 0.5 * (fr.f - fl.f);
        star_.p = ps;
        star_.u = us;
        const double gm = (g - 1.0) / (g + 1.0);

        if (ps > left_.p) {
            // Shock, in forms that allow p_L = 0.
            star_.rho_left = left_.rho * (ps + gm * left_.p) / (gm * ps + left_.p);
            const double s =
                left_.u - std::sqrt(g / left_.rho *
                                    ((g + 1.0) / (2.0 * g) * ps + (g - 1.0) / (2.0 * g) * left_.p));
            wave_left_ = {WaveType::Shock, s, s};
        } else {
            // Rarefaction: isentropic, with u + 2c/(g-1) constant.
            star_.rho_left =
                left_.p > 0.0 ? left_.rho * std::pow(ps / left_.p, 1.0 / g) : left_.rho;
            const double c_star =
                c_left_ * (left_.p > 0.0 ? std::pow(ps / left_.p, (g - 1.0) / (2.0 * g)) : 1.0);
            wave_left_ = {WaveType::Rarefaction, left_.u - c_left_, us - c_star};
        }

        if (ps > right_.p) {
            star_.rho_right = right_.rho * (ps + gm * right_.p) / (gm * ps + right_.p);
            const double s =
                right_.u +
                std::sqrt(g / right_.rho *
                          ((g + 1.0) / (2.0 * g) * ps + (g - 1.0) / (2.0 * g) * right_.p));
            wave_right_ = {WaveType::Shock, s, s};
        } else {
            star_.rho_right =
                right_.p > 0.0 ? right_.rho * std::pow(ps / right_.p, 1.0 / g) : right_.rho;
            const double c_star =
                c_right_ * (right_.p > 0.0 ? std::pow(ps / right_.p, (g - 1.0) / (2.0 * g)) : 1.0);
            wave_right_ = {WaveType::Rarefaction, right_.u + c_right_, us + c_star};
        }
        star_.shock_or_tail_speed_left = wave_left_.tail;
        star_.shock_or_tail_speed_right = wave_right_.tail;
    }

    GasState sample_left(double xi) const {
        const GasState star{star_.rho_left, star_.u, star_.p};
        if (wave_left_.is_shock()) return xi <= wave_left_.head ? left_ : star;
        if (xi <= wave_left_.head) return left_;
        if (xi >= wave_left_.tail) return star;
        // Inside the fan the C- characteristics give xi = u - c.
        const double g = gamma_;
        const double base = 2.0 / (g + 1.0) + (g - 1.0) / ((g + 1.0) * c_left_) * (left_.u - xi);
        return {left_.rho * std::pow(base, 2.0 / (g - 1.0)),
                2.0 / (g + 1.0) * (c_left_ + 0.5 * (g - 1.0) * left_.u + xi),
                left_.p * std::pow(base, 2.0 * g / (g - 1.0))};
    }

    GasState sample_right(double xi) const {
        const GasState star{star_.rho_right, star_.u, star_.p};
        if (wave_right_.is_shock()) return xi >= wave_right_.head ? right_ : star;
        if (xi >= wave_right_.head) return right_;
        if (xi <= wave_right_.tail) return star;
        // Inside the fan the C+ characteristics give xi = u + c.
        const double g = gamma_;
        const double base = 2.0 / (g + 1.0) - (g - 1.0) / ((g + 1.0) * c_right_) * (right_.u - xi);
        return {right_.rho * std::pow(base, 2.0 / (g - 1.0)),
                2.0 / (g + 1.0) * (-c_right_ + 0.5 * (g - 1.0) * right_.u + xi),
                right_.p * std::pow(base, 2.0 * g / (g - 1.0))};
    }
};

} // namespace physics::exact
