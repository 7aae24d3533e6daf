// Grain-grain and grain-bar contact forces (model.md §3): linear normal spring, Cundall-Strack
// tangential spring with Coulomb cap, torques with a consistent lever arm.
#include <algorithm>
#include <cmath>
#include <type_traits>

#include "contact_law.h"
#include "world_impl.h"

namespace pillar {

namespace {

// Computes the force of each pair of [k0, k1) in contact and calls scatter(pair, force) for
// them in list order; drops the history of the others. Two passes over chunks of pairs: the
// first collects the touching pairs without a branch (two thirds of the listed pairs are
// within the skin but apart, in no order a branch predictor could learn), the second computes
// them two at a time (ContactLaw::apply_two). kSleep: pairs of two sleepers are left alone (no
// force, history kept).
template <bool kRadiusLever, bool kDamping, bool kSleep, class Scatter>
inline void touching_pair_forces(std::vector<Pair>& pairs, int k0, int k1, const ContactLaw& law,
                                 const unsigned char* asleep, double& max_overlap, Scatter scatter) {
  constexpr int kChunk = 256;
  int touching[kChunk];
  Lanes lane_overlap{max_overlap, max_overlap};
  PairForce fa, fb;
  for (int c0 = k0; c0 < k1; c0 += kChunk) {
    const int c1 = std::min(k1, c0 + kChunk);
    int count = 0;
    for (int k = c0; k < c1; ++k) {
      Pair& c = pairs[k];
      const bool skip = kSleep && (asleep[c.i] & asleep[c.j]);
      const bool in_contact = !skip & law.touching(c);
      touching[count] = k;
      count += in_contact;
      // Apart, with history left: the contact just ended, and its history dies with it (rare,
      // so this branch is predicted well). u = ut_signed t always, so ut_signed tells.
      if (!in_contact & !skip & (c.ut_signed != 0.0)) c.ut_x = c.ut_y = c.ut_signed = 0.0;
    }
    int q = 0;
    for (; q + 1 < count; q += 2) {
      Pair& a = pairs[touching[q]];
      Pair& b = pairs[touching[q + 1]];
      law.apply_two<kRadiusLever, kDamping>(a, b, lane_overlap, fa, fb);
      scatter(a, fa);
      scatter(b, fb);
    }
    if (q < count) {
      Pair& a = pairs[touching[q]];
      law.apply<kRadiusLever, kDamping>(a, max_overlap, fa);
      scatter(a, fa);
    }
  }
  max_overlap = std::max({max_overlap, lane_overlap[0], lane_overlap[1]});
}

// One thread: the pairs in list order, each force scattered to its two grains at once.
// kSleep: pairs of two sleepers (sleep.cpp) are skipped; the sums of sleepers are then partial,
// and the substrate stage resets them to the zero force of their sticking. An awake grain's sum
// is untouched by the skip, so it is the same to the last bit.
template <bool kRadiusLever, bool kDamping, bool kSleep>
void grain_grain(World::Impl& w) {
  GrainState& g = w.g;
  const ContactLaw law(w);
  double* __restrict fx = g.fx.data();
  double* __restrict fy = g.fy.data();
  double* __restrict tq = g.torque.data();
  double max_overlap = w.max_overlap;
  std::vector<Pair>& pairs = w.pairs.pairs();
  touching_pair_forces<kRadiusLever, kDamping, kSleep>(
      pairs, 0, int(pairs.size()), law, w.asleep.data(), max_overlap, [&](const Pair& c, const PairForce& f) {
    fx[c.i] += f.fx;
    fy[c.i] += f.fy;
    fx[c.j] -= f.fx;
    fy[c.j] -= f.fy;
    tq[c.i] -= f.torque_i;
    tq[c.j] -= f.torque_j;
  });
  w.max_overlap = max_overlap;
}

// From threaded_min_grains on, for any thread count (so that the bits do not depend on it):
// grains are cut into blocks of `force_block` (fixed, not per thread), and the pairs of a block
// are those whose i lies in it (a contiguous range, the list being sorted by i). Each block
// scatters its pairs in list order into its own grains, and into a spill buffer for grains of
// the next block. Threads take whole blocks. Then each grain adds the spill of the block before
// its own. Returns false (nothing done) if a pair reaches beyond the next block.
template <bool kRadiusLever, bool kDamping, bool kSleep>
bool grain_grain_blocked(World::Impl& w) {
  GrainState& g = w.g;
  const ContactLaw law(w);
  std::vector<Pair>& pairs = w.pairs.pairs();
  BlockedScratch& t = w.blocked;
  const int n = g.size(), block = w.force_block;
  const int blocks = (n + block - 1) / block;
  if (!w.blocked_order()) return false;
  t.spill.resize(size_t(blocks) * size_t(block) * 3);
  const int slices = std::min(w.pool ? w.pool->size() : 1, blocks);
  t.slice_overlap.assign(size_t(slices), w.max_overlap);
  double* __restrict fx = g.fx.data();
  double* __restrict fy = g.fy.data();
  double* __restrict tq = g.torque.data();
  const unsigned char* asleep = w.asleep.data();
  auto scatter_blocks = [&](int s) {
    const int b0 = int(std::int64_t(blocks) * s / slices), b1 = int(std::int64_t(blocks) * (s + 1) / slices);
    double max_overlap = t.slice_overlap[s];
    for (int b = b0; b < b1; ++b) {
      const int own_end = std::min(n, (b + 1) * block);
      std::fill(fx + b * block, fx + own_end, 0.0);
      std::fill(fy + b * block, fy + own_end, 0.0);
      std::fill(tq + b * block, tq + own_end, 0.0);
      double* spill = t.spill.data() + size_t(b) * size_t(block) * 3;  // for grains of block b+1
      std::fill(spill, spill + size_t(block) * 3, 0.0);
      touching_pair_forces<kRadiusLever, kDamping, kSleep>(
          pairs, t.pair_start[b], t.pair_start[b + 1], law, asleep, max_overlap, [&](const Pair& c, const PairForce& f) {
        fx[c.i] += f.fx;
        fy[c.i] += f.fy;
        tq[c.i] -= f.torque_i;
        if (c.j < own_end) {
          fx[c.j] -= f.fx;
          fy[c.j] -= f.fy;
          tq[c.j] -= f.torque_j;
        } else {
          double* sj = spill + size_t(c.j - own_end) * 3;
          sj[0] -= f.fx;
          sj[1] -= f.fy;
          sj[2] -= f.torque_j;
        }
      });
    }
    t.slice_overlap[s] = max_overlap;
  };
  auto add_spills = [&](int s) {
    const int b0 = int(std::int64_t(blocks) * s / slices), b1 = int(std::int64_t(blocks) * (s + 1) / slices);
    for (int b = std::max(b0, 1); b < b1; ++b) {
      const double* spill = t.spill.data() + size_t(b - 1) * size_t(block) * 3;
      for (int i = b * block; i < std::min(n, (b + 1) * block); ++i, spill += 3) {
        fx[i] += spill[0];
        fy[i] += spill[1];
        tq[i] += spill[2];
      }
    }
  };
  if (slices > 1) {
    w.pool->run([&](int s) { if (s < slices) scatter_blocks(s); });
    w.pool->run([&](int s) { if (s < slices) add_spills(s); });
  } else {
    scatter_blocks(0);
    add_spills(0);
  }
  for (double m : t.slice_overlap) w.max_overlap = std::max(w.max_overlap, m);
  return true;
}

// A bar is a grain of infinite radius (doubled stiffness); side = +1 for the top bar (above the
// grains, normal force pushes down), -1 for the bottom bar. Returns the total normal force.
// Sleepers (asleep non-null) are skipped: none touches the top bar, and a stuck grain's contact
// with the fixed bottom bar would repeat itself exactly.
double grain_bar(World::Impl& w, const std::vector<int>& near, double bar_y, int side,
                 std::vector<double>& history, const unsigned char* asleep) {
  GrainState& g = w.g;
  const Params& p = w.params;
  const double kn = 2 * p.k_n_N_per_m, kt = 2 * p.k_t_N_per_m(), mu = p.mu_grain, dt = p.dt_s;
  const double gamma = p.normal_damping_N_s_per_m;
  const double bar_vy = side > 0 ? -p.bar_velocity_m_per_s() : 0.0;
  double total = 0;
  for (int i : near) {
    if (asleep && asleep[i]) continue;
    const double gap = side > 0 ? bar_y - g.y[i] : g.y[i] - bar_y;  // centre to bar plane
    const double delta = g.radius[i] - gap;
    if (delta <= 0.0) {
      history[i] = 0.0;
      continue;
    }
    w.max_overlap = std::max(w.max_overlap, delta);
    // Contact point at R_i toward the bar: offset (0, side R); its velocity along x is
    // v_x + omega * (-side R). The bars do not move along x.
    const double vt = g.vx[i] - side * g.omega[i] * g.radius[i];
    double fn = kn * delta;
    if (gamma > 0) fn = std::max(0.0, fn + gamma * side * (g.vy[i] - bar_vy));  // + gamma d(delta)/dt
    double& u = history[i];
    u += vt * dt;
    double ft = -kt * u;
    if (std::abs(ft) > mu * fn) {
      ft = std::copysign(mu * fn, ft);
      u = -ft / kt;
    }
    g.fx[i] += ft;
    g.fy[i] -= side * fn;
    g.torque[i] += -side * g.radius[i] * ft;  // (0, side R) x (ft, 0)
    total += fn;
  }
  return total;
}

// Calls f with the three switches of the pair loop as compile-time constants.
template <class F>
void with_switches(bool radius_lever, bool damping, bool sleep, F f) {
  auto sleep_too = [&](auto lever, auto damp) {
    if (sleep) f(lever, damp, std::true_type{});
    else f(lever, damp, std::false_type{});
  };
  auto damping_too = [&](auto lever) {
    if (damping) sleep_too(lever, std::true_type{});
    else sleep_too(lever, std::false_type{});
  };
  if (radius_lever) damping_too(std::true_type{});
  else damping_too(std::false_type{});
}

}  // namespace

bool World::Impl::blocked_order() {
  if (!blocked_step()) return false;
  BlockedScratch& t = blocked;
  if (!blocks_valid) {  // after each rebuild: the pair range of each block, and the reach
    const std::vector<Pair>& list = pairs.pairs();
    const int blocks = (g.size() + force_block - 1) / force_block;
    t.pair_start.assign(size_t(blocks) + 1, int(list.size()));
    t.reach_ok = true;
    int b = 0;
    for (size_t k = 0; k < list.size(); ++k) {
      while (b <= list[k].i / force_block) t.pair_start[b++] = int(k);
      if (list[k].j / force_block > list[k].i / force_block + 1) t.reach_ok = false;
    }
    while (b < blocks) t.pair_start[b++] = int(list.size());
    t.pair_start[blocks] = int(list.size());
    blocks_valid = true;
  }
  return t.reach_ok;
}

void World::Impl::contact_forces() {
  with_switches(params.lever_arm == LeverArm::Radius, params.normal_damping_N_s_per_m > 0, any_asleep,
                [&](auto lever, auto damp, auto sleep) {
                  // The blocked sum zeroes and writes every grain's sums itself.
                  if (blocked_step() && grain_grain_blocked<lever(), damp(), sleep()>(*this)) return;
                  std::fill(g.fx.begin(), g.fx.end(), 0.0);
                  std::fill(g.fy.begin(), g.fy.end(), 0.0);
                  std::fill(g.torque.begin(), g.torque.end(), 0.0);
                  grain_grain<lever(), damp(), sleep()>(*this);
                });
  const unsigned char* sleepers = any_asleep ? asleep.data() : nullptr;
  if (bars_active) {
    bar_force = grain_bar(*this, near_top, bar_top_y, +1, g.ut_top, sleepers);
    grain_bar(*this, near_bottom, bar_bottom_y, -1, g.ut_bottom, sleepers);
  } else {
    bar_force = 0;
  }
  if (g.has_external) {
    for (int i = 0; i < g.size(); ++i) {
      if (sleepers && sleepers[i]) continue;
      g.fx[i] += g.ext_fx[i];
      g.fy[i] += g.ext_fy[i];
      g.torque[i] += g.ext_torque[i];
    }
  }
}

}  // namespace pillar
