// Sleeping grains (docs/model.md §5): the exact saving. A grain that stuck to the substrate last step
// (v = 0, omega = 0 and, after the sticking rule, F = 0 and T = 0) does not move in this step's
// drift. If every grain it touches now or touched before this drift stuck too, and it does not
// touch the top bar (which moves every step), each of its contacts sees the same overlap and
// zero slip, and none has ended, so its summed force is the one that made it stick: it sticks
// again. Such a grain is asleep for this step: pairs of two sleepers are skipped, and its sums
// are reset to the zero force of sticking. (The per-grain stages still run over every grain, in
// lanes: the same bits for a stuck grain, and faster than lists.)
//
// The choice depends on the state only (positions, velocities, forces), never on the pair list
// or its skin, so that a resumed run, or one with another skin or thread count, sleeps the same
// grains. And skipping changes nothing at all, bit for bit: a contact with no slip repeats its
// force exactly (shear_update keeps the signed shear length instead of re-projecting it), and a
// sleeper's awake neighbours add its pairs in the same order as without sleeping.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "world_impl.h"

namespace pillar {

namespace {

// Measured with bench_sleep (N = 1000): below about this fraction asleep, the plain step is faster.
constexpr double kWorthwhileAsleepFraction = 0.3;
constexpr int kPauseSteps = 200;

// After a step: the sticking rule held the grain (v = 0, omega = 0, F = 0, T = 0).
bool stuck_after_step(const GrainState& g, int i) {
  return g.vx[i] == 0.0 && g.vy[i] == 0.0 && g.omega[i] == 0.0 && g.fx[i] == 0.0 && g.fy[i] == 0.0 &&
         g.torque[i] == 0.0;
}

// Whether a stuck grain's pair with a grain m that moved in this step's drift touches now, or
// may have touched before the drift: m moved by dt |v_m| (v still holds the drift's velocity),
// so a pair that touched then is now closer than R_i + R_j + dt |v_m|. A contact that just
// ended changes the stuck grain's force as surely as one that goes on: a sleeper woken only by
// the contacts touching now would keep a push it no longer has
// (tst_sleeping::aContactThatEndsWakesItsStuckGrain). The relative margin covers the rounding
// of the drift; waking a grain that could have slept only costs time.
bool touches_or_touched(const GrainState& g, const Pair& c, int m, double dt) {
  const double dx = g.x[c.i] - g.x[c.j], dy = g.y[c.i] - g.y[c.j];
  const double moved = dt * std::sqrt(g.vx[m] * g.vx[m] + g.vy[m] * g.vy[m]);
  const double reach = (g.radius[c.i] + g.radius[c.j] + moved) * (1.0 + 1e-12);
  return dx * dx + dy * dy < reach * reach;
}

}  // namespace

void World::Impl::choose_sleepers() {
  const int n = g.size();
  const bool possible = sleeping_can_happen() && forces_trusted;
  asleep_count = 0;
  any_asleep = false;
  if (!possible) sleepable_count = 0;
  // Acting: skipping sleepers in this step. Otherwise the choice may still be made, only to
  // count them (sample_sleepers), and then dropped.
  const bool acting = possible && sleep_allowed && sleep_pause_steps == 0;
  if (!acting && !(possible && sample_sleepers)) {
    sleep_pause_steps = std::max(0, sleep_pause_steps - 1);
    moving_valid = false;
    return;
  }
  sample_sleepers = false;
  if (!moving_valid) {  // after a step on every grain: read its result
    resize_with_tail_room(stuck, size_t(n));
    moving.clear();
    for (int i = 0; i < n; ++i) {
      const bool s = stuck_after_step(g, i);
      stuck[size_t(i)] = s;
      if (!s) moving.push_back(i);
    }
  }
  const std::vector<Pair>& list = pairs.pairs();
  if (!incidence_valid) {
    incidence.build(n, list.size(), [&](size_t k, int& i, int& j) { i = list[k].i; j = list[k].j; });
    incidence_valid = true;
  }
  resize_with_tail_room(asleep, size_t(n));
  std::memcpy(asleep.data(), stuck.data(), size_t(n));
  awake.assign(moving.begin(), moving.end());
  // A stuck grain that touches, or touched before this drift, one that moved wakes. Pairs
  // within the skin but apart before and after do not count: they exert no force in either
  // step, whatever the list holds.
  for (int m : moving) {
    for (int e = incidence.start[m]; e < incidence.start[m + 1]; ++e) {
      const Pair& c = list[size_t(incidence.entries[e] >> 1)];
      const int other = (incidence.entries[e] & 1) ? c.i : c.j;
      if (asleep[size_t(other)] && touches_or_touched(g, c, m, params.dt_s)) {
        asleep[size_t(other)] = 0;
        awake.push_back(other);
      }
    }
  }
  if (bars_active) {
    for (int i : near_top) {
      if (asleep[size_t(i)] && g.y[i] + g.radius[i] > bar_top_y) {
        asleep[size_t(i)] = 0;
        awake.push_back(i);
      }
    }
  }
  sleepable_count = n - int(awake.size());
  if (!acting) {
    moving_valid = false;
    return;
  }
  asleep_count = sleepable_count;
  any_asleep = asleep_count > 0;
  // With few sleepers the lists cost more than they save: step every grain for a while. Both
  // ways give the same bits, so when to look again is only a matter of speed.
  if (asleep_count < kWorthwhileAsleepFraction * n) {
    asleep_count = 0;
    any_asleep = false;
    moving_valid = false;
    sleep_pause_steps = kPauseSteps;
  }
}

void World::Impl::note_stuck_after_step() {
  moving.clear();
  for (int a : awake) {
    const bool s = stuck_after_step(g, a);
    stuck[size_t(a)] = s;
    if (!s) moving.push_back(a);
  }
  moving_valid = true;
}

}  // namespace pillar
