// Dissipation switches: per-particle rules that set the artificial viscosity
// alpha and conductivity alpha_u from the gradient stage's estimates
// (docs/design.md section 4, switch table). Each rule is a pure function of one
// particle's values; the engine's switch stage loops over particles.
//
//   double a = physics::mm97_alpha(a_old, dt, h, div_v, v_sig, {0.1, 1.0, 0.1});
//
// The evolved switches integrate their decay implicitly over the step, so a
// large dt never overshoots alpha_min; every result is clipped to
// [alpha_min, alpha_max].
#pragma once

#include <algorithm>
#include <cmath>

namespace physics {

struct SwitchLimits {
    double alpha_min = 0.0;
    double alpha_max = 1.0;
    double decay_sigma = 0.1; // decay time tau = h / (decay_sigma v_sig)
    double clip(double a) const { return std::fmin(std::fmax(a, alpha_min), alpha_max); }
    double inv_tau(double h, double v_sig) const { return decay_sigma * v_sig / h; }
};

// Morris & Monaghan (1997): d alpha/dt = max(-div v, 0) - (alpha - alpha_min)/tau.
inline double mm97_alpha(double alpha_old, double dt, double h, double div_v, double v_sig,
                         const SwitchLimits& lim) {
    const double source = std::fmax(-div_v, 0.0);
    const double k = lim.inv_tau(h, v_sig);
    return lim.clip((alpha_old + dt * (source + k * lim.alpha_min)) / (1.0 + dt * k));
}

// Exponential relaxation of alpha_old towards `floor` over dt.
inline double decay_towards(double alpha_old, double floor, double dt, double inv_tau) {
    return floor + (alpha_old - floor) * std::exp(-dt * inv_tau);
}

// The seed's gradient form: alpha_loc = -h div v / v_sig; alpha = alpha_loc when
// that is larger than the (decaying) current value, otherwise d alpha/dt = -(alpha -
// alpha_min)/tau. v_sig is the sound speed in hydro and the fast speed in MHD.
inline double gradient_alpha(double alpha_old, double dt, double h, double div_v, double v_sig,
                             const SwitchLimits& lim) {
    const double local = v_sig > 0 ? -h * div_v / v_sig : 0.0;
    const double decayed = decay_towards(alpha_old, lim.alpha_min, dt, lim.inv_tau(h, v_sig));
    return lim.clip(std::fmax(local, decayed));
}

// Cullen & Dehnen (2010), eq. 13-16, with their full limiter (not Phantom's
// |div v|^2 / (|div v|^2 + |curl v|^2)). Where this differs from the paper:
// v_sig is the particle's sound (or fast) speed, not the maximum signal speed
// over neighbours (as in Phantom), and in 2.5D MHD only the in-plane block of
// grad v enters S. d(div v)/dt uses the previous step's acceleration, as the
// paper does.
// The limiter xi = |2 (1-R)^4 div v|^2 / (|2 (1-R)^4 div v|^2 + S:S), with S the
// trace-free symmetric part of grad v and R = (1/rho) sum_b sign(div v_b) m_b W_ab
// (R = -1 where every neighbour is compressed, as in a shock).
inline double cd10_limiter(double div_v, double R, double shear2) {
    const double q = 2.0 * std::pow(1.0 - R, 4) * div_v;
    const double q2 = q * q;
    return q2 > 0 ? q2 / (q2 + shear2) : 0.0;
}

// A = xi max(-d(div v)/dt, 0); alpha_loc = alpha_max H^2 A / (v_sig^2 + H^2 A), with H
// the kernel's support radius (CD10's "h"; 2h for the cubic spline).
inline double cd10_alpha_loc(double h, double ddivv_dt, double xi, double v_sig, double alpha_max) {
    const double h2A = h * h * xi * std::fmax(-ddivv_dt, 0.0);
    return h2A > 0 ? alpha_max * h2A / (v_sig * v_sig + h2A) : 0.0;
}

// Instantaneous rise to alpha_loc; otherwise decay towards max(alpha_loc, alpha_min)
// with tau = h / (decay_sigma v_sig) (CD10 use l = 0.05 in tau = h / (2 l v_sig)).
inline double cd10_alpha(double alpha_old, double dt, double h, double alpha_loc, double v_sig,
                         const SwitchLimits& lim) {
    const double floor = std::fmax(alpha_loc, lim.alpha_min);
    if (alpha_old <= floor) return lim.clip(floor);
    return lim.clip(decay_towards(alpha_old, floor, dt, lim.inv_tau(h, v_sig)));
}

// Price (2008): d alpha_u/dt = h |lap u| / sqrt(u) - (alpha_u - alpha_min)/tau.
inline double price08_alpha_u(double alpha_old, double dt, double h, double laplacian_u, double u,
                              double v_sig, const SwitchLimits& lim) {
    const double source = u > 0 ? h * std::fabs(laplacian_u) / std::sqrt(u) : 0.0;
    const double k = lim.inv_tau(h, v_sig);
    return lim.clip((alpha_old + dt * (source + k * lim.alpha_min)) / (1.0 + dt * k));
}

// The seed's conduction switch: alpha_u = h |grad u| / |u|, set directly; scale free
// like Tricco & Price's alpha_B (u = 0 exactly gives alpha_min).
inline double gradient_alpha_u(double h, double grad_u_norm, double u, const SwitchLimits& lim) {
    if (!(std::fabs(u) > 0)) return lim.alpha_min;
    return lim.clip(h * grad_u_norm / std::fabs(u));
}

} // namespace physics
