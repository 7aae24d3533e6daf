// Grain-substrate friction with the sticking rule (model.md §3), applied to the summed contact
// forces, then the second half kick of velocity Verlet and the first-order rotation update.
#include <cmath>

#include "world_impl.h"

namespace pillar {

void World::Impl::substrate_and_kick() {
  const double dt = params.dt_s, half_dt = 0.5 * dt;
  const double g_mu = params.gravity_m_per_s2 * params.mu_substrate;
  const bool friction = g_mu > 0.0;
  const double xi_v = g_mu * dt;  // the speed friction removes in one step
  double* __restrict vx = g.vx.data();
  double* __restrict vy = g.vy.data();
  double* __restrict om = g.omega.data();
  double* __restrict fx = g.fx.data();
  double* __restrict fy = g.fy.data();
  double* __restrict tq = g.torque.data();
  const double* __restrict f_static_of = g.friction_force.data();
  const double* __restrict t_max_of = g.friction_torque.data();
  const double* __restrict xi_w_of = g.stick_omega.data();
  const double* __restrict inv_m = g.inv_mass.data();
  const double* __restrict inv_i = g.inv_inertia.data();
  auto finish = [&](int i) {
    if (friction) {
      // Translation. The velocity tested is the half-step one of velocity Verlet.
      const double f_static = f_static_of[i];
      const double v2 = vx[i] * vx[i] + vy[i] * vy[i];
      const double f2 = fx[i] * fx[i] + fy[i] * fy[i];
      if (v2 < xi_v * xi_v && f2 <= f_static * f_static) {
        vx[i] = vy[i] = 0.0;  // sticks
        fx[i] = fy[i] = 0.0;
      } else if (v2 >= xi_v * xi_v) {  // kinetic friction against the motion
        const double k = f_static / std::sqrt(v2);
        fx[i] -= k * vx[i];
        fy[i] -= k * vy[i];
      } else {  // slow but pushed past the static limit (our choice): against the push
        const double k = f_static / std::sqrt(f2);
        fx[i] -= k * fx[i];
        fy[i] -= k * fy[i];
      }
      // Rotation: T_max = (2/3) m g mu R, xi_omega = 4 g mu dt / (3 R).
      const double t_max = t_max_of[i], xi_w = xi_w_of[i];
      const double w_abs = std::abs(om[i]), t_abs = std::abs(tq[i]);
      if (w_abs < xi_w && t_abs <= t_max) {
        om[i] = 0.0;
        tq[i] = 0.0;
      } else if (w_abs >= xi_w) {
        tq[i] -= std::copysign(t_max, om[i]);
      } else {
        tq[i] -= std::copysign(t_max, tq[i]);
      }
    }
    vx[i] += half_dt * fx[i] * inv_m[i];
    vy[i] += half_dt * fy[i] * inv_m[i];
    om[i] += dt * tq[i] * inv_i[i];
  };
  if (any_asleep) {  // sleepers stick again (sleep.cpp): back to the zero force of sticking
    for (int a : awake) finish(a);
    const unsigned char* sleeper = asleep.data();
    for (int i = 0; i < g.size(); ++i) {
      if (sleeper[i]) fx[i] = fy[i] = tq[i] = 0.0;
    }
    return;
  }
  for_grain_slices([&](int i0, int i1, int) {
    for (int i = i0; i < i1; ++i) finish(i);
  });
}

}  // namespace pillar
