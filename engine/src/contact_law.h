// The contact law of one grain pair (docs/model.md §3): linear normal spring, Cundall-Strack
// tangential spring with Coulomb cap, torques with a consistent lever arm. Only the pair loop
// (contact_forces.cpp) includes it.
#pragma once
#include <algorithm>
#include <cmath>

#include "world_impl.h"

namespace pillar::contact_law {

// One Cundall-Strack step for a contact; returns F_t along the tangent t = z x n = (-ny, nx).
// u: elastic shear displacement (in/out), us its signed length along t (in/out). The model: w =
// u + v_t dt, then u = w rotated into the tangent line with its length kept, then capped at
// mu_g F_n / k_t. In 2D that is u = +-|w| t, signed by the side of the tangent line w lies on.
// Written on d = r n (t_d = z x d = r t): v_t is normal to n and v_t . t = v_rel . t, so
// a = r (w . t) = u . t_d + dt v_rel . t_d and b = r (w . n) = u . d, and |w| = sqrt(a^2 + b^2) / r.
// So neither v_t nor 1/r^2 is formed: the root waits only for the loads, and the core's one
// divider has one division per contact less to do. One root serves the rotation and the
// Coulomb test (|F_t| = k_t |u|), with no branch on sliding.
// kSignBySelect: the sign of u taken by copysign (a select, and a branch on a = 0 that is never
// taken) instead of a branch on the sign of a; the same bits. Which is faster depends on the
// list's length (PairLoopCode in contact_forces.cpp), not on the physics alone.
template <bool kSignBySelect>
[[gnu::always_inline]] inline double shear_update(double& ux, double& uy, double& us, double v_rel_td, double dx,
                                                double dy, double nx, double ny, double inv_r, double dt,
                                                double kt, double cap_over_kt) {
  const double a = (dx * uy - dy * ux) + dt * v_rel_td;
  const double b = dx * ux + dy * uy;
  const double length = std::min(std::sqrt(a * a + b * b) * inv_r, cap_over_kt);
  double signed_u;
  if constexpr (kSignBySelect) signed_u = a != 0.0 ? std::copysign(length, a) : 0.0;
  else signed_u = a > 0.0 ? length : (a < 0.0 ? -length : 0.0);
  ux = -signed_u * ny;
  uy = signed_u * nx;
  us = signed_u;
  return -kt * signed_u;
}

// The same step for a contact of two grains at rest (v = 0 and omega = 0 for both): no slip,
// and no grain moved since the last step, so n is unchanged and u is already along t;
// re-projecting it would only move |u| by an ulp. Keeping us makes a resting contact repeat its
// force bit for bit, which is what lets sleeping grains (sleep.cpp) skip it with no difference
// at all. Only a smaller Coulomb cap (a smaller overlap) can change u.
[[gnu::always_inline]] inline double shear_at_rest(double& ux, double& uy, double& us, double nx, double ny,
                                                 double kt, double cap_over_kt) {
  const double capped = std::min(std::abs(us), cap_over_kt);
  if (capped != std::abs(us)) {
    us = std::copysign(capped, us);
    ux = -us * ny;
    uy = us * nx;
  }
  return -kt * us;
}

// The contact law of one pair (docs/model.md §3), with its shear history in the pair. Returns false
// (and drops the history) when the pair is not in contact; otherwise its PairForce.
struct ContactLaw {
  double kn, kt, mu_over_kt, dt, gamma;
  const double* __restrict x;
  const double* __restrict y;
  const double* __restrict vx;
  const double* __restrict vy;
  const double* __restrict om;
  const double* __restrict rad;
  const unsigned char* __restrict at_rest;

  explicit ContactLaw(const World::Impl& w)
      : kn(w.params.k_n_N_per_m), kt(w.params.k_t_N_per_m()), mu_over_kt(w.params.mu_grain / kt),
        dt(w.params.dt_s), gamma(w.params.normal_damping_N_s_per_m), x(w.g.x.data()), y(w.g.y.data()),
        vx(w.g.vx.data()), vy(w.g.vy.data()), om(w.g.omega.data()), rad(w.g.radius.data()),
        at_rest(w.g.at_rest.data()) {}

  // A pair's separation d = x_i - x_j and its radii's sum.
  struct Geometry {
    double dx, dy, r2, rsum;
    bool apart() const { return r2 >= rsum * rsum; }  // no contact (a NaN counts as one)
  };
  [[gnu::always_inline]] inline Geometry geometry(const Pair& c) const {
    const double dx = x[c.i] - x[c.j], dy = y[c.i] - y[c.j];
    return {dx, dy, dx * dx + dy * dy, rad[c.i] + rad[c.j]};
  }
  // A pair out of contact: its history dies with the contact.
  [[gnu::always_inline]] static inline void forget(Pair& c) {
    c.ut_x = 0.0;
    c.ut_y = 0.0;
    c.ut_signed = 0.0;
  }

  // The pairs [k0, k1) sorted into touching and apart, in order, with no branch: every index is
  // written and kept by advancing its list's count. kSleep: pairs of two sleepers go to
  // neither list.
  template <bool kSleep>
  [[gnu::always_inline]] inline void sort_touching(const Pair* pairs, int k0, int k1, const unsigned char* asleep,
                                                   int* touching, int& touching_n, int* apart, int& apart_n) const {
    int near_n = touching_n, far_n = apart_n;  // locals: the stores through the lists might alias the references
    for (int k = k0; k < k1; ++k) {
      const Pair& c = pairs[k];
      const bool skip = kSleep && (asleep[c.i] & asleep[c.j]);
      const bool far = geometry(c).apart();
      touching[near_n] = k;
      near_n += int(!skip & !far);
      apart[far_n] = k;
      far_n += int(!skip & far);
    }
    touching_n = near_n;
    apart_n = far_n;
  }

  // Returns false (and drops the history) when the pair is not in contact; otherwise its force.
  template <bool kRadiusLever, bool kDamping, bool kSignBySelect>
  [[gnu::always_inline]] inline bool apply(Pair& c, double& max_overlap, PairForce& out) const {
    const Geometry gm = geometry(c);
    if (gm.apart()) {
      forget(c);
      return false;
    }
    out = in_contact<kRadiusLever, kDamping, kSignBySelect>(c, gm, max_overlap);
    return true;
  }

  // The force of a pair in contact.
  template <bool kRadiusLever, bool kDamping, bool kSignBySelect>
  [[gnu::always_inline]] inline PairForce in_contact(Pair& c, const Geometry& gm, double& max_overlap) const {
    const int i = c.i, j = c.j;
    const double dx = gm.dx, dy = gm.dy, r2 = gm.r2, rsum = gm.rsum;
    const double r = std::sqrt(r2), inv_r = 1.0 / r;
    const double nx = dx * inv_r, ny = dy * inv_r;
    const double delta = rsum - r;
    max_overlap = std::max(max_overlap, delta);
    // Lever arms from each centre to the contact point.
    const double li = kRadiusLever ? rad[i] : 0.5 * r;
    const double lj = kRadiusLever ? rad[j] : 0.5 * r;
    double fn = kn * delta, ft;
    // Tested on the grains' flags (GrainState::at_rest), not on v_rel: in the study's flow about
    // half of the contacts are at rest, in no predictable order, and a mispredicted branch that
    // resolves right after two byte loads costs far less than one at the end of the chain of
    // roots; a resting contact loads no velocity at all.
    if (at_rest[i] & at_rest[j]) {  // v_rel = 0, so no damping either
      ft = shear_at_rest(c.ut_x, c.ut_y, c.ut_signed, nx, ny, kt, mu_over_kt * fn);
    } else {
      // v_rel = dv - (l_i w_i + l_j w_j) t, so v_rel . d = dv . d and v_rel . t_d =
      // dv x d - (l_i w_i + l_j w_j) r; for the study's l = r/2 the last term is
      // (w_i + w_j)/2 r^2, which need not wait for the root.
      const double dvx = vx[i] - vx[j], dvy = vy[i] - vy[j];
      if constexpr (kDamping) fn = std::max(0.0, fn - gamma * (dvx * dx + dvy * dy) * inv_r);
      const double spin_r = kRadiusLever ? (li * om[i] + lj * om[j]) * r : 0.5 * (om[i] + om[j]) * r2;
      const double v_rel_td = (dvy * dx - dvx * dy) - spin_r;
      ft = shear_update<kSignBySelect>(c.ut_x, c.ut_y, c.ut_signed, v_rel_td, dx, dy, nx, ny, inv_r, dt, kt, mu_over_kt * fn);
    }
    // F on i = F_n n + F_t t, with t = (-ny, nx). Torque on i: (-l_i n) x (F_t t) = -l_i F_t;
    // on j: (l_j n) x (-F_t t) = -l_j F_t. Equal for the study's lever arm.
    return {fn * nx - ft * ny, fn * ny + ft * nx, li * ft, lj * ft};
  }
};

}  // namespace pillar::contact_law
