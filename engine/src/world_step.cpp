// The step as a list of named stages (docs/model.md §3), each timed into World::profile():
//   1. first half kick v += F dt / 2m and drift x += v dt (F from the previous step; inside
//      World::advance done by the previous step's stage 4, and timed there);
//   2. move the top bar to its place at the new step; rebuild neighbours if anything moved more
//      than half the skin since the last rebuild;
//   2b. choose the sleeping grains (sleep.cpp): stuck, and touching nothing that moves;
//   3. contact forces at the new positions, with the half-step velocities and omega(t): the
//      grain-grain pairs (the bars' and external forces are added at the start of stage 4, by
//      the thread that owns each grain);
//   4. substrate friction and sticking on the summed forces, second half kick, and the
//      first-order rotation omega += T dt / I (the study's scheme);
//   5. the work of the top bar.
#include <algorithm>
#include <chrono>
#include <cmath>
#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "per_grain_order.h"
#include "world_impl.h"

namespace pillar {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The largest of d[0, n): four running maxima, so that the compares do not wait for each other
// (one chain of them cost 4 % of the study's step).
[[gnu::always_inline]] inline double largest_of(const double* __restrict d, int n) {
  double m0 = 0, m1 = 0, m2 = 0, m3 = 0;
  int k = 0;
  for (; k + 4 <= n; k += 4) {
    m0 = std::max(m0, d[k]);
    m1 = std::max(m1, d[k + 1]);
    m2 = std::max(m2, d[k + 2]);
    m3 = std::max(m3, d[k + 3]);
  }
  for (; k < n; ++k) m0 = std::max(m0, d[k]);
  return std::max(std::max(m0, m1), std::max(m2, m3));
}

// The kick and drift of grains [i0, i1), and whether each is at rest into at_rest; returns the
// largest squared displacement since the rebuild (via disp2, n scratch entries). The loop has
// no control flow, so the compiler vectorizes it.
[[gnu::always_inline]] inline double kick_drift_range(double dt, double* __restrict x, double* __restrict y, double* __restrict vx,
                      double* __restrict vy, const double* __restrict om, const double* __restrict fx,
                      const double* __restrict fy, const double* __restrict inv_m,
                      const double* __restrict xr, const double* __restrict yr, int i0, int i1,
                      double* __restrict disp2, unsigned char* __restrict at_rest) {
  const double half_dt = 0.5 * dt;
  for (int i = i0; i < i1; ++i) {
    vx[i] += half_dt * fx[i] * inv_m[i];
    vy[i] += half_dt * fy[i] * inv_m[i];
    x[i] += dt * vx[i];
    y[i] += dt * vy[i];
    const double dx = x[i] - xr[i], dy = y[i] - yr[i];
    disp2[i - i0] = dx * dx + dy * dy;
    at_rest[i] = (vx[i] == 0.0) & (vy[i] == 0.0) & (om[i] == 0.0);
  }
  return largest_of(disp2, i1 - i0);
}

// The same loop four grains at a time in AVX2 lanes, for CPUs that have them: grains [i0, i1)
// (i1 - i0 a multiple of 4), upward or from the top down (per_grain_order.h). Lane by lane the
// operations of kick_drift_range, with no fused multiply-add, so the same bits; the largest
// displacement is a maximum, exact in any order, and like std::max it passes over a NaN.
#if defined(__x86_64__)
__attribute__((target("avx2"))) double kick_drift_lanes(
    double dt, double* __restrict x, double* __restrict y, double* __restrict vx, double* __restrict vy,
    const double* __restrict om, const double* __restrict fx, const double* __restrict fy,
    const double* __restrict inv_m, const double* __restrict xr, const double* __restrict yr, int i0, int i1,
    bool descending, unsigned char* __restrict at_rest) {
  const __m256d half_dt = _mm256_set1_pd(0.5 * dt), dt4 = _mm256_set1_pd(dt), zero = _mm256_setzero_pd();
  __m256d largest = zero;
  const int step = descending ? -4 : 4;
  for (int k = 0, i = descending ? i1 - 4 : i0; k < i1 - i0; k += 4, i += step) {
    const __m256d im = _mm256_loadu_pd(inv_m + i);
    const __m256d v_x = _mm256_add_pd(_mm256_loadu_pd(vx + i), _mm256_mul_pd(_mm256_mul_pd(half_dt, _mm256_loadu_pd(fx + i)), im));
    const __m256d v_y = _mm256_add_pd(_mm256_loadu_pd(vy + i), _mm256_mul_pd(_mm256_mul_pd(half_dt, _mm256_loadu_pd(fy + i)), im));
    const __m256d p_x = _mm256_add_pd(_mm256_loadu_pd(x + i), _mm256_mul_pd(dt4, v_x));
    const __m256d p_y = _mm256_add_pd(_mm256_loadu_pd(y + i), _mm256_mul_pd(dt4, v_y));
    _mm256_storeu_pd(vx + i, v_x);
    _mm256_storeu_pd(vy + i, v_y);
    _mm256_storeu_pd(x + i, p_x);
    _mm256_storeu_pd(y + i, p_y);
    const __m256d dx = _mm256_sub_pd(p_x, _mm256_loadu_pd(xr + i)), dy = _mm256_sub_pd(p_y, _mm256_loadu_pd(yr + i));
    largest = _mm256_max_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)), largest);
    const __m256d rest = _mm256_and_pd(_mm256_and_pd(_mm256_cmp_pd(v_x, zero, _CMP_EQ_OQ), _mm256_cmp_pd(v_y, zero, _CMP_EQ_OQ)),
                                       _mm256_cmp_pd(_mm256_loadu_pd(om + i), zero, _CMP_EQ_OQ));
    const int bits = _mm256_movemask_pd(rest);
    for (int lane = 0; lane < 4; ++lane) at_rest[i + lane] = (bits >> lane) & 1;
  }
  alignas(32) double lanes[4];
  _mm256_store_pd(lanes, largest);
  return std::max(std::max(lanes[0], lanes[1]), std::max(lanes[2], lanes[3]));
}
#endif
}  // namespace

double World::Impl::kick_drift_range_max(int i0, int i1) {
  const double dt = params.dt_s;
  double* __restrict x = g.x.data();
  double* __restrict y = g.y.data();
  double* __restrict vx = g.vx.data();
  double* __restrict vy = g.vy.data();
  const double* __restrict om = g.omega.data();
  const double* __restrict fx = g.fx.data();
  const double* __restrict fy = g.fy.data();
  unsigned char* __restrict at_rest = g.at_rest.data();
  const double* __restrict inv_m = g.inv_mass.data();
  const double* __restrict xr = x_ref.data();
  const double* __restrict yr = y_ref.data();
  constexpr int kChunk = 256;
  double disp2[kChunk];
  double max_disp2 = 0;
  int first_left = i0;  // [first_left, i1) is left to the loop below
#if defined(__x86_64__)
  if (wide_simd && cpu_has_avx2()) {  // inward (per_grain_order.h), the last few grains below
    first_left = run_inward(i0, i1, [&](int a, int b, bool descending) {
      max_disp2 = std::max(max_disp2, kick_drift_lanes(dt, x, y, vx, vy, om, fx, fy, inv_m, xr, yr, a, b, descending, at_rest));
    });
  }
#endif
  for (int c0 = first_left; c0 < i1; c0 += kChunk) {
    const int c1 = std::min(i1, c0 + kChunk);
    max_disp2 = std::max(max_disp2, kick_drift_range(dt, x, y, vx, vy, om, fx, fy, inv_m, xr, yr, c0, c1, disp2, at_rest));
  }
  return max_disp2;
}

double World::Impl::kick_and_drift() {
  if (kick_done_ahead) {  // by the last step's substrate stage
    kick_done_ahead = false;
    return kick_ahead_max_disp2;
  }
  // Every grain, sleepers too: a stuck grain (v = 0, F = 0) gets v += 0 and x += 0, the same bits
  // as skipping it, and the four-lane loop over all grains is faster than a scalar one over
  // the list of moving grains even with most grains asleep (`bench_sleep`).
  double slice_max[64] = {};
  for_grain_slices([&](int i0, int i1, int slice) { slice_max[slice] = kick_drift_range_max(i0, i1); });
  return *std::max_element(slice_max, slice_max + 64);
}

bool World::Impl::needs_rebuild_at(double max_disp2, double bar_y) const {
  const double half_skin = 0.5 * skin_m();
  return max_disp2 > half_skin * half_skin || std::abs(bar_y - bar_top_at_rebuild) > half_skin;
}

void World::Impl::rebuild() {
  const double skin = skin_m();
  pairs.rebuild(g.x, g.y, g.radius, skin);
  reserve_with_tail_room(x_ref, g.x.size());
  reserve_with_tail_room(y_ref, g.y.size());
  x_ref = g.x;
  y_ref = g.y;
  bar_top_at_rebuild = bar_top_y;
  near_top.clear();
  near_bottom.clear();
  for (int i = 0; i < g.size(); ++i) {
    // Grains that may touch a bar before the next rebuild; outside it their history is zero.
    if (g.y[i] + g.radius[i] > bar_top_y - skin) near_top.push_back(i);
    else g.ut_top[i] = 0.0;
    if (g.y[i] - g.radius[i] < bar_bottom_y + skin) near_bottom.push_back(i);
    else g.ut_bottom[i] = 0.0;
  }
  blocks_valid = false;
  incidence_valid = false;
  ++profile.rebuilds;
}

void World::step() {
  Impl& w = *impl_;
  auto t0 = Clock::now();
  w.split.begin_step();
  const double max_disp2 = w.kick_and_drift();
  ++w.step;
  w.update_bar_position();
  auto t1 = Clock::now();
  w.profile.integrate_s += std::chrono::duration<double>(t1 - t0).count();
  if (w.needs_rebuild(max_disp2)) {
    w.rebuild();
    auto t2 = Clock::now();
    w.profile.neighbour_s += std::chrono::duration<double>(t2 - t1).count();
    t1 = t2;
  }
  w.choose_sleepers();
  w.asleep_grain_steps += w.asleep_count;
  w.sleepable_grain_steps += w.sleepable_count;
  w.contact_forces();
  auto t3 = Clock::now();
  w.profile.contacts_s += std::chrono::duration<double>(t3 - t1).count();
  w.substrate_and_kick();
  if (w.any_asleep) w.note_stuck_after_step();
  else w.moving_valid = false;  // the next choice scans every grain
  w.forces_trusted = true;
  w.bar_work += w.bar_force * w.params.bar_velocity_m_per_s() * w.params.dt_s;
  w.profile.substrate_s += seconds_since(t3);
  w.split.end_step();
}

// The options of the clock's choice: the pool where it can serve (more than one thread, and the
// force sum in blocks, of which there are at least two), sleeping where it is on and can happen.
unsigned World::Impl::step_options() const {
  unsigned options = 0;
  for (int o = 0; o < StepChoice::kOptions; ++o) {
    if ((o & StepChoice::kPool) && !pool_can_serve()) continue;
    if ((o & StepChoice::kSleep) && !sleeping_can_happen()) continue;
    options |= 1u << o;
  }
  return options;
}

void World::advance(std::int64_t n) {
  Impl& w = *impl_;
  // Within a run of steps, each step's substrate stage also does the next step's kick and drift
  // (the same operations on the same grains: the same bits), which saves the threads one
  // hand-over per step. Not before the watchdog looks at the state, nor in the last step.
  auto run = [&](std::int64_t steps) {
    struct NoKickAhead {
      World::Impl& w;
      ~NoKickAhead() { w.kick_next_in_substrate = false; }
    } reset{w};
    for (std::int64_t k = 0; k < steps; ++k) {
      // A run of steps in one pool job, where it can serve (pooled_run.cpp): every step of it
      // kicks ahead, so it leaves the last step to step(), and the step before a watchdog check.
      if (w.kick_done_ahead && steps - k > 2) {
        std::int64_t limit = steps - k - 1;
        if (watchdog_interval > 0) {
          const std::int64_t next_check = (w.step / watchdog_interval + 1) * watchdog_interval;
          limit = std::min(limit, next_check - 2 - w.step);
        }
        const std::int64_t done = w.pooled_run(limit);
        if (done > 0) {
          k += done - 1;
          continue;
        }
      }
      const bool checked = watchdog_interval > 0 && (w.step + 1) % watchdog_interval == 0;
      w.kick_next_in_substrate = k + 1 < steps && !checked;
      step();
      if (watchdog_interval > 0 && w.step % watchdog_interval == 0) check_health();
    }
  };
  const unsigned options = w.step_options();
  if (!w.adaptive_step || options == 1u) {  // no choice: everything this World has set
    w.pool_allowed = w.sleep_allowed = true;
    run(n);
    return;
  }
  // Chunks of StepChoice::kChunkSteps, which may span several calls (the GUI and the CLI
  // advance a few hundred or thousand steps at a time); only time inside advance counts.
  while (n > 0) {
    if (w.chunk.steps_done == 0) {
      w.chunk.option = w.step_choice.next(options);
      w.pool_allowed = (w.chunk.option & StepChoice::kPool) != 0;
      w.sleep_allowed = (w.chunk.option & StepChoice::kSleep) != 0;
      w.sample_sleepers = !w.sleep_allowed;  // keep the asleep-fraction plot true
    }
    const std::int64_t k = std::min(n, StepChoice::kChunkSteps - w.chunk.steps_done);
    const auto t0 = std::chrono::steady_clock::now();
    run(k);
    w.chunk.seconds += seconds_since(t0);
    w.chunk.steps_done += k;
    n -= k;
    if (w.chunk.steps_done == StepChoice::kChunkSteps) {
      w.step_choice.record(w.chunk.option, w.chunk.seconds / double(StepChoice::kChunkSteps));
      w.chunk = {};
    }
  }
}

}  // namespace pillar
