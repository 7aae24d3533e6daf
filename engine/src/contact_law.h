// The grain-grain contact law of model.md §3 (linear normal spring, Cundall-Strack tangential
// spring with Coulomb cap, torques with a consistent lever arm), for one pair or two at a time.
#pragma once
#include <algorithm>
#include <cmath>

#include "lanes.h"
#include "world_impl.h"

namespace pillar {

// One Cundall-Strack step for a contact; returns F_t along the tangent t = z x n = (-ny, nx).
// u: elastic shear displacement (in/out), us its signed length along t (in/out); (vtx, vty):
// tangential slip velocity; (nx, ny): normal. In 2D "remove the normal part of u and restore its
// length" means: u becomes |u| t, signed by the side of the tangent line u lies on. So one square
// root serves the rotation and the Coulomb test (|F_t| = k_t |u|), with no division and no
// branch on sliding.
inline double shear_update(double& ux, double& uy, double& us, double vtx, double vty, double nx,
                           double ny, double dt, double kt, double cap_over_kt) {
  if (vtx == 0.0 && vty == 0.0) {
    // No slip (two grains at rest, for one): u is already along t, and re-projecting it would
    // only move |u| by an ulp. Keeping us makes a resting contact repeat its force bit for bit,
    // which is what lets sleeping grains (sleep.cpp) skip it with no difference at all.
    const double capped = std::min(std::abs(us), cap_over_kt);
    if (capped != std::abs(us)) {
      us = std::copysign(capped, us);
      ux = -us * ny;
      uy = us * nx;
    }
    return -kt * us;
  }
  ux += vtx * dt;
  uy += vty * dt;
  const double along_t = ny * -ux + nx * uy;  // u . t
  // Coulomb slip: keep |F_t| = mu_g |F_n|, that is |u| <= mu_g F_n / k_t.
  const double length = std::min(std::sqrt(ux * ux + uy * uy), cap_over_kt);
  const double signed_u = along_t > 0.0 ? length : (along_t < 0.0 ? -length : 0.0);
  ux = -signed_u * ny;
  uy = signed_u * nx;
  us = signed_u;
  return -kt * signed_u;
}

// The contact law (model.md §3) with each pair's shear history kept in the pair: apply() for one
// pair, apply_two() for two at once in SIMD lanes (see there).
struct ContactLaw {
  double kn, kt, mu_over_kt, dt, gamma;
  const double* __restrict x;
  const double* __restrict y;
  const double* __restrict vx;
  const double* __restrict vy;
  const double* __restrict om;
  const double* __restrict rad;

  explicit ContactLaw(const World::Impl& w)
      : kn(w.params.k_n_N_per_m), kt(w.params.k_t_N_per_m()), mu_over_kt(w.params.mu_grain / kt),
        dt(w.params.dt_s), gamma(w.params.normal_damping_N_s_per_m), x(w.g.x.data()), y(w.g.y.data()),
        vx(w.g.vx.data()), vy(w.g.vy.data()), om(w.g.omega.data()), rad(w.g.radius.data()) {}

  inline bool touching(const Pair& c) const {
    const int i = c.i, j = c.j;
    const double dx = x[i] - x[j], dy = y[i] - y[j];
    const double rsum = rad[i] + rad[j];
    return dx * dx + dy * dy < rsum * rsum;
  }

  // The force of a pair that is touching().
  template <bool kRadiusLever, bool kDamping>
  inline void apply(Pair& c, double& max_overlap, PairForce& out) const {
    const int i = c.i, j = c.j;
    const double dx = x[i] - x[j], dy = y[i] - y[j];
    const double rsum = rad[i] + rad[j];
    const double r2 = dx * dx + dy * dy;
    const double r = std::sqrt(r2), inv_r = 1.0 / r;
    const double nx = dx * inv_r, ny = dy * inv_r;
    const double delta = rsum - r;
    max_overlap = std::max(max_overlap, delta);
    // Lever arms from each centre to the contact point.
    const double li = kRadiusLever ? rad[i] : 0.5 * r;
    const double lj = kRadiusLever ? rad[j] : 0.5 * r;
    // v_rel = v_i - v_j - (l_i w_i + l_j w_j) z x n, with z x n = (-ny, nx).
    const double spin = li * om[i] + lj * om[j];
    const double vrx = vx[i] - vx[j] + spin * ny;
    const double vry = vy[i] - vy[j] - spin * nx;
    const double vn = vrx * nx + vry * ny;
    double fn = kn * delta;
    if constexpr (kDamping) fn = std::max(0.0, fn - gamma * vn);
    const double vtx = vrx - vn * nx, vty = vry - vn * ny;
    const double ft = shear_update(c.ut_x, c.ut_y, c.ut_signed, vtx, vty, nx, ny, dt, kt, mu_over_kt * fn);
    // F on i = F_n n + F_t t, with t = (-ny, nx). Torque on i: (-l_i n) x (F_t t) = -l_i F_t;
    // on j: (l_j n) x (-F_t t) = -l_j F_t. Equal for the study's lever arm.
    out = {fn * nx - ft * ny, fn * ny + ft * nx, li * ft, lj * ft};
  }

  // apply() for two touching pairs at once, one per SIMD lane. Every lane does the same IEEE
  // operations in the same order as apply(), both branches of shear_update being computed and
  // one selected, so the results are the same bits. Why: the law is a long chain of dependent
  // operations (two square roots and a division), and one pair at a time leaves the core
  // waiting on it; two lanes halve the instructions and the waits.
  // max_overlap: a running maximum per lane.
  template <bool kRadiusLever, bool kDamping>
  inline void apply_two(Pair& a, Pair& b, Lanes& max_overlap, PairForce& out_a, PairForce& out_b) const {
    using lanes::copy_sign, lanes::magnitude, lanes::square_root;
    const int ia = a.i, ja = a.j, ib = b.i, jb = b.j;
    const Lanes dx = Lanes{x[ia], x[ib]} - Lanes{x[ja], x[jb]};
    const Lanes dy = Lanes{y[ia], y[ib]} - Lanes{y[ja], y[jb]};
    const Lanes rad_i{rad[ia], rad[ib]}, rad_j{rad[ja], rad[jb]};
    const Lanes rsum = rad_i + rad_j;
    const Lanes r = square_root(dx * dx + dy * dy), inv_r = 1.0 / r;
    const Lanes nx = dx * inv_r, ny = dy * inv_r;
    const Lanes delta = rsum - r;
    max_overlap = max_overlap < delta ? delta : max_overlap;  // std::max(max_overlap, delta)
    const Lanes li = kRadiusLever ? rad_i : 0.5 * r;
    const Lanes lj = kRadiusLever ? rad_j : 0.5 * r;
    const Lanes spin = li * Lanes{om[ia], om[ib]} + lj * Lanes{om[ja], om[jb]};
    const Lanes vrx = (Lanes{vx[ia], vx[ib]} - Lanes{vx[ja], vx[jb]}) + spin * ny;
    const Lanes vry = (Lanes{vy[ia], vy[ib]} - Lanes{vy[ja], vy[jb]}) - spin * nx;
    const Lanes vn = vrx * nx + vry * ny;
    const Lanes zero{0.0, 0.0};
    Lanes fn = kn * delta;
    if constexpr (kDamping) {
      const Lanes damped = fn - gamma * vn;
      fn = zero < damped ? damped : zero;  // std::max(0.0, damped)
    }
    const Lanes vtx = vrx - vn * nx, vty = vry - vn * ny;
    const Lanes cap = mu_over_kt * fn;
    // shear_update, its no-slip branch: keep u unless the cap shortens it.
    const Lanes ux{a.ut_x, b.ut_x}, uy{a.ut_y, b.ut_y}, us{a.ut_signed, b.ut_signed};
    const Lanes us_abs = magnitude(us);
    const Lanes capped = cap < us_abs ? cap : us_abs;  // std::min(|us|, cap)
    const LaneMask shortened = capped != us_abs;
    const Lanes us_rest = shortened ? copy_sign(capped, us) : us;
    const Lanes ux_rest = shortened ? -us_rest * ny : ux;
    const Lanes uy_rest = shortened ? us_rest * nx : uy;
    // Its slip branch: advance u, rotate it onto t and cap its length.
    const Lanes ux_slip = ux + vtx * dt, uy_slip = uy + vty * dt;
    const Lanes along_t = ny * -ux_slip + nx * uy_slip;
    const Lanes length_raw = square_root(ux_slip * ux_slip + uy_slip * uy_slip);
    const Lanes length = cap < length_raw ? cap : length_raw;  // std::min(length_raw, cap)
    const Lanes us_slip = along_t > zero ? length : (along_t < zero ? -length : zero);
    const LaneMask at_rest = (vtx == zero) & (vty == zero);
    const Lanes us_new = at_rest ? us_rest : us_slip;
    const Lanes ux_new = at_rest ? ux_rest : -us_slip * ny;
    const Lanes uy_new = at_rest ? uy_rest : us_slip * nx;
    a.ut_x = ux_new[0], a.ut_y = uy_new[0], a.ut_signed = us_new[0];
    b.ut_x = ux_new[1], b.ut_y = uy_new[1], b.ut_signed = us_new[1];
    const Lanes ft = -kt * us_new;
    const Lanes fx = fn * nx - ft * ny, fy = fn * ny + ft * nx, ti = li * ft, tj = lj * ft;
    out_a = {fx[0], fy[0], ti[0], tj[0]};
    out_b = {fx[1], fy[1], ti[1], tj[1]};
  }
};


}  // namespace pillar
