// Grain-substrate friction with the sticking rule (docs/model.md §3), applied to the summed contact
// forces, then the second half kick of velocity Verlet and the first-order rotation update.
#include <algorithm>
#include <cmath>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "per_grain_order.h"
#include "world_impl.h"

namespace pillar {

#if defined(__SSE2__)
namespace {

// The substrate rule and the kicks for two grains at a time in SSE2 lanes, for the step on
// every grain. Each lane computes every outcome (one root and one division serve both moving
// cases) and keeps its own, with masks instead of branches: in plastic flow about half of the
// grains stick, in no predictable order. The operations per lane are those of `finish` in the
// same order, so the results are the same bits (tst_determinism, bench_engine against the
// scalar build).
struct SubstrateLanes {
  double* __restrict vx;
  double* __restrict vy;
  double* __restrict om;
  double* __restrict fx;
  double* __restrict fy;
  double* __restrict tq;
  const double* __restrict f_static;
  const double* __restrict t_max;
  const double* __restrict xi_w;
  const double* __restrict inv_m;
  const double* __restrict inv_i;

  // Grains [i0, i1) with i1 - i0 even.
  void run(double dt, double xi_v, int i0, int i1) const {
    const __m128d half_dt = _mm_set1_pd(0.5 * dt), dt2 = _mm_set1_pd(dt);
    const __m128d xi_v2 = _mm_set1_pd(xi_v * xi_v);
    const __m128d sign = _mm_set1_pd(-0.0);
    auto select = [](__m128d mask, __m128d a, __m128d b) { return _mm_or_pd(_mm_and_pd(mask, a), _mm_andnot_pd(mask, b)); };
    for (int i = i0; i < i1; i += 2) {
      __m128d v_x = _mm_loadu_pd(vx + i), v_y = _mm_loadu_pd(vy + i);
      __m128d f_x = _mm_loadu_pd(fx + i), f_y = _mm_loadu_pd(fy + i);
      const __m128d fs = _mm_loadu_pd(f_static + i);
      const __m128d v2 = _mm_add_pd(_mm_mul_pd(v_x, v_x), _mm_mul_pd(v_y, v_y));
      const __m128d f2 = _mm_add_pd(_mm_mul_pd(f_x, f_x), _mm_mul_pd(f_y, f_y));
      const __m128d sticks = _mm_and_pd(_mm_cmplt_pd(v2, xi_v2), _mm_cmple_pd(f2, _mm_mul_pd(fs, fs)));
      const __m128d moving = _mm_cmpge_pd(v2, xi_v2);
      // Kinetic friction against the motion, or (slow but pushed past the static limit) against
      // the push. A sticking lane may divide by zero here; its result is dropped.
      const __m128d k = _mm_div_pd(fs, _mm_sqrt_pd(select(moving, v2, f2)));
      const __m128d fx_moved = _mm_sub_pd(f_x, _mm_mul_pd(k, select(moving, v_x, f_x)));
      const __m128d fy_moved = _mm_sub_pd(f_y, _mm_mul_pd(k, select(moving, v_y, f_y)));
      f_x = _mm_andnot_pd(sticks, fx_moved);
      f_y = _mm_andnot_pd(sticks, fy_moved);
      v_x = _mm_andnot_pd(sticks, v_x);
      v_y = _mm_andnot_pd(sticks, v_y);
      // Rotation.
      __m128d w = _mm_loadu_pd(om + i), t = _mm_loadu_pd(tq + i);
      const __m128d t_lim = _mm_loadu_pd(t_max + i), xi_lim = _mm_loadu_pd(xi_w + i);
      const __m128d w_abs = _mm_andnot_pd(sign, w), t_abs = _mm_andnot_pd(sign, t);
      const __m128d holds = _mm_and_pd(_mm_cmplt_pd(w_abs, xi_lim), _mm_cmple_pd(t_abs, t_lim));
      const __m128d spinning = _mm_cmpge_pd(w_abs, xi_lim);
      const __m128d against = _mm_or_pd(t_lim, _mm_and_pd(sign, select(spinning, w, t)));  // copysign
      t = _mm_andnot_pd(holds, _mm_sub_pd(t, against));
      w = _mm_andnot_pd(holds, w);
      _mm_storeu_pd(fx + i, f_x);
      _mm_storeu_pd(fy + i, f_y);
      _mm_storeu_pd(tq + i, t);
      const __m128d im = _mm_loadu_pd(inv_m + i);
      _mm_storeu_pd(vx + i, _mm_add_pd(v_x, _mm_mul_pd(_mm_mul_pd(half_dt, f_x), im)));
      _mm_storeu_pd(vy + i, _mm_add_pd(v_y, _mm_mul_pd(_mm_mul_pd(half_dt, f_y), im)));
      _mm_storeu_pd(om + i, _mm_add_pd(w, _mm_mul_pd(_mm_mul_pd(dt2, t), _mm_loadu_pd(inv_i + i))));
    }
  }

#if defined(__x86_64__)
  // run() four grains at a time in AVX lanes, on CPUs that have AVX2 (checked at run time; the
  // build assumes SSE2 only). The same operations per lane, and no fused multiply-add, so the
  // same bits as run() and `finish` (tst_determinism compares the two). Why: the root and the
  // division, computed for every grain, occupy the core's one divider, which serves four
  // lanes in about the time it serves two. Grains [i0, i1), i1 - i0 a multiple of 4, from the
  // top down with `descending` (each grain is on its own, so the order changes no bit).
  __attribute__((target("avx2"))) void run_wide(double dt, double xi_v, int i0, int i1, bool descending) const {
    const __m256d half_dt = _mm256_set1_pd(0.5 * dt), dt2 = _mm256_set1_pd(dt);
    const __m256d xi_v2 = _mm256_set1_pd(xi_v * xi_v);
    const __m256d sign = _mm256_set1_pd(-0.0);
    const int step = descending ? -4 : 4;
    for (int done = 0, i = descending ? i1 - 4 : i0; done < i1 - i0; done += 4, i += step) {
      __m256d v_x = _mm256_loadu_pd(vx + i), v_y = _mm256_loadu_pd(vy + i);
      __m256d f_x = _mm256_loadu_pd(fx + i), f_y = _mm256_loadu_pd(fy + i);
      const __m256d fs = _mm256_loadu_pd(f_static + i);
      const __m256d v2 = _mm256_add_pd(_mm256_mul_pd(v_x, v_x), _mm256_mul_pd(v_y, v_y));
      const __m256d f2 = _mm256_add_pd(_mm256_mul_pd(f_x, f_x), _mm256_mul_pd(f_y, f_y));
      const __m256d sticks = _mm256_and_pd(_mm256_cmp_pd(v2, xi_v2, _CMP_LT_OS),
                                           _mm256_cmp_pd(f2, _mm256_mul_pd(fs, fs), _CMP_LE_OS));
      const __m256d moving = _mm256_cmp_pd(v2, xi_v2, _CMP_GE_OS);
      const __m256d k = _mm256_div_pd(fs, _mm256_sqrt_pd(_mm256_blendv_pd(f2, v2, moving)));
      const __m256d fx_moved = _mm256_sub_pd(f_x, _mm256_mul_pd(k, _mm256_blendv_pd(f_x, v_x, moving)));
      const __m256d fy_moved = _mm256_sub_pd(f_y, _mm256_mul_pd(k, _mm256_blendv_pd(f_y, v_y, moving)));
      f_x = _mm256_andnot_pd(sticks, fx_moved);
      f_y = _mm256_andnot_pd(sticks, fy_moved);
      v_x = _mm256_andnot_pd(sticks, v_x);
      v_y = _mm256_andnot_pd(sticks, v_y);
      __m256d w = _mm256_loadu_pd(om + i), t = _mm256_loadu_pd(tq + i);
      const __m256d t_lim = _mm256_loadu_pd(t_max + i), xi_lim = _mm256_loadu_pd(xi_w + i);
      const __m256d w_abs = _mm256_andnot_pd(sign, w), t_abs = _mm256_andnot_pd(sign, t);
      const __m256d holds = _mm256_and_pd(_mm256_cmp_pd(w_abs, xi_lim, _CMP_LT_OS),
                                          _mm256_cmp_pd(t_abs, t_lim, _CMP_LE_OS));
      const __m256d spinning = _mm256_cmp_pd(w_abs, xi_lim, _CMP_GE_OS);
      const __m256d against = _mm256_or_pd(t_lim, _mm256_and_pd(sign, _mm256_blendv_pd(t, w, spinning)));
      t = _mm256_andnot_pd(holds, _mm256_sub_pd(t, against));
      w = _mm256_andnot_pd(holds, w);
      _mm256_storeu_pd(fx + i, f_x);
      _mm256_storeu_pd(fy + i, f_y);
      _mm256_storeu_pd(tq + i, t);
      const __m256d im = _mm256_loadu_pd(inv_m + i);
      _mm256_storeu_pd(vx + i, _mm256_add_pd(v_x, _mm256_mul_pd(_mm256_mul_pd(half_dt, f_x), im)));
      _mm256_storeu_pd(vy + i, _mm256_add_pd(v_y, _mm256_mul_pd(_mm256_mul_pd(half_dt, f_y), im)));
      _mm256_storeu_pd(om + i, _mm256_add_pd(w, _mm256_mul_pd(_mm256_mul_pd(dt2, t), _mm256_loadu_pd(inv_i + i))));
    }
  }
#endif
};

}  // namespace
#endif

bool cpu_has_avx2() {
#if defined(__x86_64__)
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
#else
  return false;
#endif
}

// The stage on grains [i0, i1) of one slice (or a part of one), on its thread: the spills of the
// blocked force sum, the bars' and the external forces (contact_forces.cpp), the sleepers' sums,
// the substrate rule and the kicks, and with `ahead` the next step's kick and drift. Returns the
// largest squared displacement since the rebuild that drift left (0 without it).
double World::Impl::substrate_slice(int i0, int i1, int slice, bool ahead, const StepPlace& place) {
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
  // Sleepers stick again (sleep.cpp): their sums are partial (pairs of two sleepers were
  // skipped), so they are set to the zero force of sticking; with v = 0 and omega = 0 they take
  // the rule's sticking branch and end as they were, bit for bit. The lanes over all grains beat
  // a scalar pass over the awake list even with most grains asleep (`bench_sleep`).
  finish_force_sums(i0, i1, slice, place);
  if (any_asleep) {
    const unsigned char* sleeper = asleep.data();
    for (int i = i0; i < i1; ++i) {
      const bool zero = sleeper[i] != 0;
      fx[i] = zero ? 0.0 : fx[i];
      fy[i] = zero ? 0.0 : fy[i];
      tq[i] = zero ? 0.0 : tq[i];
    }
  }
  int done = i0;
#if defined(__SSE2__)
  if (friction) {
    const SubstrateLanes lanes{vx, vy, om, fx, fy, tq, f_static_of, t_max_of, xi_w_of, inv_m, inv_i};
#if defined(__x86_64__)
    if (wide_simd && cpu_has_avx2()) {
      done = run_inward(i0, i1, [&](int a, int b, bool descending) { lanes.run_wide(dt, xi_v, a, b, descending); });
    }
#endif
    const int paired_end = done + (i1 - done) / 2 * 2;
    lanes.run(dt, xi_v, done, paired_end);
    done = paired_end;
  }
#endif
  for (int i = done; i < i1; ++i) finish(i);
  return ahead ? kick_drift_range_max(i0, i1) : 0.0;
}

void World::Impl::substrate_and_kick() {
  // The next step's kick and drift on the same grains, when World::advance asks for it.
  const bool ahead = kick_next_in_substrate;
  double slice_max[64] = {};
  const StepPlace place = this_step_place();
  for_grain_slices([&](int i0, int i1, int slice) { slice_max[slice] = substrate_slice(i0, i1, slice, ahead, place); });
  force_sums_finished();
  kick_done_ahead = ahead;
  if (ahead) kick_ahead_max_disp2 = *std::max_element(slice_max, slice_max + 64);
}

}  // namespace pillar
