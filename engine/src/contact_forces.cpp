// Grain-grain and grain-bar contact forces (docs/model.md §3): the pair loop over the list, the
// blocked sum of a threaded step, the bars. The law of one pair is in contact_law.h.
#include <algorithm>
#include <cmath>
#include <type_traits>

#include "contact_law.h"
#include "contact_law_lanes.h"
#include "world_impl.h"

namespace pillar {

namespace {

using contact_law::ContactLaw;
#if defined(__x86_64__)
using contact_law::LaneResults;
using contact_law::law_in_lanes;
#endif

// Where the forces of a run of pairs go: the sums of grains below own_end, and for grains from
// own_end on (the next block's, see grain_grain_blocked) a spill of 3 per grain.
struct ForceSums {
  double* __restrict fx;
  double* __restrict fy;
  double* __restrict tq;
  int own_end;
  double* __restrict spill;
};

// How the pair loop is compiled for a list of its length (PairLoopCode, below). The branch
// predictor learns a short list's outcomes from one step to the next (the list changes little
// between steps), not a long one's:
//   kShortList     branches on the shear's sign and on touching;
//   kLongList      the sign by a select (shear_update);
//   kVeryLongList  also, for each run of 256 pairs, the touching ones found first without a
//                  branch, then the law on them in list order (the sums' order unchanged);
//                  with AVX2 (kLanes) runs of 128, and the law of four touching pairs at a
//                  time in lanes (contact_law_lanes.h), with no branch on "both at rest"
//                  either, then their history and forces written in list order.
enum ListForm : int { kShortList, kLongList, kVeryLongList };

// The pairs [k0, k1) in list order, each force scattered to its two grains at once.
// kSleep: pairs of two sleepers (sleep.cpp) are skipped; the sums of sleepers are then partial,
// and the substrate stage resets them to the zero force of their sticking. An awake grain's sum
// is untouched by the skip, so it is the same to the last bit.
template <bool kRadiusLever, bool kDamping, bool kSleep, int kForm, bool kLanes = false>
[[gnu::always_inline]] inline void scatter_pairs(const ContactLaw& law, Pair* pairs, int k0, int k1,
                                                 const unsigned char* asleep, const ForceSums& out,
                                                 double& max_overlap) {
  constexpr bool kSignBySelect = kForm != kShortList;
  double* __restrict fx = out.fx;
  double* __restrict fy = out.fy;
  double* __restrict tq = out.tq;
  double largest = max_overlap;  // a local, not a reference the history stores might alias
  auto add = [&](const Pair& c, const PairForce& f) {
    fx[c.i] += f.fx;
    fy[c.i] += f.fy;
    tq[c.i] -= f.torque_i;
    if (c.j < out.own_end) {
      fx[c.j] -= f.fx;
      fy[c.j] -= f.fy;
      tq[c.j] -= f.torque_j;
    } else {
      double* sj = out.spill + size_t(c.j - out.own_end) * 3;
      sj[0] -= f.fx;
      sj[1] -= f.fy;
      sj[2] -= f.torque_j;
    }
  };
  if constexpr (kForm != kVeryLongList) {
    PairForce f;
    for (int k = k0; k < k1; ++k) {
      Pair& c = pairs[k];
      if (kSleep && (asleep[c.i] & asleep[c.j])) continue;
      if (law.apply<kRadiusLever, kDamping, kSignBySelect>(c, largest, f)) add(c, f);
    }
  } else {
    constexpr int kRun = kLanes ? 128 : 256;  // the lanes' results of a run stay in L1
    int touching[kRun + 3], apart[kRun + 3];
    for (int r0 = k0; r0 < k1; r0 += kRun) {
      const int r1 = std::min(k1, r0 + kRun);
      int touching_n = 0, apart_n = 0;
#if defined(__x86_64__)
      if constexpr (kLanes && !kSleep)
        contact_law::sort_touching_in_lanes(law, pairs, r0, r1, touching, touching_n, apart, apart_n);
      else
#endif
        law.sort_touching<kSleep>(pairs, r0, r1, asleep, touching, touching_n, apart, apart_n);
      for (int a = 0; a < apart_n; ++a) ContactLaw::forget(pairs[apart[a]]);
#if defined(__x86_64__)
      if constexpr (kLanes) {  // instead of the scalar law below
        static_assert(kRun <= LaneResults::kCap);
        LaneResults lanes;
        if (touching_n > 0) law_in_lanes<kRadiusLever, kDamping>(law, pairs, touching, touching_n, lanes, largest);
        for (int t = 0; t < touching_n; ++t) {
          Pair& c = pairs[touching[t]];
          c.ut_x = lanes.ut_x[t];
          c.ut_y = lanes.ut_y[t];
          c.ut_signed = lanes.ut_signed[t];
          add(c, PairForce{lanes.fx[t], lanes.fy[t], lanes.torque_i[t], lanes.torque_j[t]});
        }
        continue;
      }
#endif
      for (int t = 0; t < touching_n; ++t) {  // the geometry again: its loads are in L1 now
        Pair& c = pairs[touching[t]];
        add(c, law.in_contact<kRadiusLever, kDamping, kSignBySelect>(c, law.geometry(c), largest));
      }
    }
  }
  max_overlap = largest;
}

// scatter_pairs as the build compiles it (SSE2), and with AVX2 where the CPU has it: the same
// scalar operations (no fused multiply-add), so the same bits, in fewer instructions (three-
// operand forms need no register copies). The pair loop is a chain of roots and divisions, and
// the fewer instructions between them, the further the core looks ahead to the next pair.
// The AVX2 build of kVeryLongList also takes the law into lanes (kLanes).
template <bool kRadiusLever, bool kDamping, bool kSleep, int kForm>
void scatter_pairs_narrow(const ContactLaw& law, Pair* pairs, int k0, int k1, const unsigned char* asleep,
                          const ForceSums& out, double& max_overlap) {
  scatter_pairs<kRadiusLever, kDamping, kSleep, kForm>(law, pairs, k0, k1, asleep, out, max_overlap);
}
#if defined(__x86_64__)
template <bool kRadiusLever, bool kDamping, bool kSleep, int kForm>
__attribute__((target("avx2"))) void scatter_pairs_wide(const ContactLaw& law, Pair* pairs, int k0, int k1,
                                                       const unsigned char* asleep, const ForceSums& out,
                                                       double& max_overlap) {
  scatter_pairs<kRadiusLever, kDamping, kSleep, kForm, true>(law, pairs, k0, k1, asleep, out, max_overlap);
}
#endif

// Which compiled pair loop serves this World's step: AVX2 or not, and its ListForm by the
// list's length. The branch predictor learns a short list's shear signs from one step to the
// next and cannot hold a long list's, so the sign by a select pays from 8192 pairs on (about
// N = 3500); the touching pairs found first, in AVX2 lanes, pay from 100000 pairs on (about
// N = 40000), and in scalar code by the pairs per core (each core has its own predictor).
// `bench_threads --state flow_<n>.h5` and `bench_engine --n 1000,16000,64000 --states DIR`
// re-measure the thresholds (World::set_sign_by_select_from, set_touching_first_from). All
// forms give the same bits (tst_determinism::pairLoopFormsKeepTheBits).
struct PairLoopCode {
  bool wide;
  ListForm form;
  explicit PairLoopCode(const World::Impl& w) : wide(w.wide_simd && cpu_has_avx2()), form(kShortList) {
    const std::int64_t listed = std::int64_t(w.pairs.pairs().size());
    const int cores = wide || !w.threaded_step() ? 1 : w.pool->size();  // scalar: by the pairs per core
    if (listed / cores >= w.touching_first_min_pairs) form = kVeryLongList;
    else if (listed >= w.sign_by_select_min_pairs) form = kLongList;
  }
};

template <bool kRadiusLever, bool kDamping, bool kSleep>
void scatter_pairs_on_cpu(PairLoopCode code, const ContactLaw& law, Pair* pairs, int k0, int k1,
                          const unsigned char* asleep, const ForceSums& out, double& max_overlap) {
  auto run = [&](auto form) {
#if defined(__x86_64__)
    if (code.wide) {
      scatter_pairs_wide<kRadiusLever, kDamping, kSleep, form()>(law, pairs, k0, k1, asleep, out, max_overlap);
      return;
    }
#endif
    scatter_pairs_narrow<kRadiusLever, kDamping, kSleep, form()>(law, pairs, k0, k1, asleep, out, max_overlap);
  };
  switch (code.form) {
    case kShortList: run(std::integral_constant<int, kShortList>{}); break;
    case kLongList: run(std::integral_constant<int, kLongList>{}); break;
    case kVeryLongList: run(std::integral_constant<int, kVeryLongList>{}); break;
  }
}

// One thread: the whole list in order into the grains' sums.
template <bool kRadiusLever, bool kDamping, bool kSleep>
void grain_grain(World::Impl& w) {
  GrainState& g = w.g;
  const ContactLaw law(w);
  std::vector<Pair>& pairs = w.pairs.pairs();
  const ForceSums sums{g.fx.data(), g.fy.data(), g.torque.data(), g.size(), nullptr};
  scatter_pairs_on_cpu<kRadiusLever, kDamping, kSleep>(PairLoopCode(w), law, pairs.data(), 0,
                                                        int(pairs.size()), w.asleep.data(), sums, w.max_overlap);
}

// The pairs of blocks [b0, b1) of the blocked sum (below), by slice s (one thread).
template <bool kRadiusLever, bool kDamping, bool kSleep>
void scatter_blocks(World::Impl& w, int s, int b0, int b1) {
  GrainState& g = w.g;
  const ContactLaw law(w);
  Pair* pairs = w.pairs.pairs().data();
  BlockedScratch& t = w.blocked;
  const int n = g.size(), block = w.force_block;
  double* __restrict fx = g.fx.data();
  double* __restrict fy = g.fy.data();
  double* __restrict tq = g.torque.data();
  const unsigned char* asleep = w.asleep.data();
  const PairLoopCode code(w);
  double max_overlap = t.slice_overlap[s];
  for (int b = b0; b < b1; ++b) {
    const int own_end = std::min(n, (b + 1) * block);
    std::fill(fx + b * block, fx + own_end, 0.0);
    std::fill(fy + b * block, fy + own_end, 0.0);
    std::fill(tq + b * block, tq + own_end, 0.0);
    double* spill = t.spill.data() + t.spill_offset[b];  // for grains from own_end on
    std::fill(spill, t.spill.data() + t.spill_offset[b + 1], 0.0);
    const ForceSums sums{fx, fy, tq, own_end, spill};
    scatter_pairs_on_cpu<kRadiusLever, kDamping, kSleep>(code, law, pairs, t.pair_start[b], t.pair_start[b + 1],
                                                          asleep, sums, max_overlap);
  }
  t.slice_overlap[s] = max_overlap;
}

// From blocked_min_grains on, for any thread count (so that the bits do not depend on it):
// grains are cut into blocks of `force_block` (fixed, not per thread), and the pairs of a block
// are those whose i lies in it (a contiguous range, the list being sorted by i). Each block
// scatters its pairs in list order into its own grains, and into its spill buffer for grains
// of the blocks after it. Threads take whole blocks. Then, at the start of the substrate stage
// and on the thread that owns the grain (World::Impl::finish_force_sums), each grain adds the
// spills of the blocks before its own that reach it, the nearest last, and then the bars' and
// external forces. In a threaded step the pair loop itself runs inside the substrate stage's
// pool job, each thread waiting for the spills of the threads before it (World::Impl::
// deferred_pairs): the step hands work to the threads once for both. Returns false (nothing
// done) if a pair reaches beyond BlockedScratch::kMaxReachBlocks blocks.
template <bool kRadiusLever, bool kDamping, bool kSleep>
bool grain_grain_blocked(World::Impl& w) {
  if (!w.blocked_order()) return false;
  const bool threaded = w.threaded_step();
  w.blocked.slice_overlap.clear(threaded ? w.thread_split().slices() : 1);
  w.spills_pending = true;  // added by the substrate stage, on the thread of each block
  if (threaded) {  // run by the substrate stage's pool job, before its own work
    ++w.pooled_steps;
    w.deferred_pairs = &scatter_blocks<kRadiusLever, kDamping, kSleep>;
  } else {
    scatter_blocks<kRadiusLever, kDamping, kSleep>(w, 0, 0, w.force_blocks());
  }
  return true;
}

// A bar is a grain of infinite radius (doubled stiffness); side = +1 for the top bar (above the
// grains, normal force pushes down), -1 for the bottom bar. The grains near[k0, k1); each one's
// normal force goes to fn_out[k] (0 without contact; fn_out may be null).
// Sleepers (asleep non-null) are skipped: none touches the top bar, and a stuck grain's contact
// with the fixed bottom bar would repeat itself exactly.
void grain_bar(World::Impl& w, const std::vector<int>& near, int k0, int k1, double bar_y, int side,
               std::vector<double>& history, const unsigned char* asleep, double* fn_out, double& max_overlap) {
  GrainState& g = w.g;
  const Params& p = w.params;
  const double kn = 2 * p.k_n_N_per_m, kt = 2 * p.k_t_N_per_m(), mu = p.mu_grain, dt = p.dt_s;
  const double gamma = p.normal_damping_N_s_per_m;
  const double bar_vy = side > 0 ? -p.bar_velocity_m_per_s() : 0.0;
  double largest = max_overlap;  // a local, not a store through the reference at every contact
  for (int k = k0; k < k1; ++k) {
    const int i = near[size_t(k)];
    if (fn_out) fn_out[k] = 0.0;
    if (asleep && asleep[i]) continue;
    const double gap = side > 0 ? bar_y - g.y[i] : g.y[i] - bar_y;  // centre to bar plane
    const double delta = g.radius[i] - gap;
    if (delta <= 0.0) {
      history[i] = 0.0;
      continue;
    }
    largest = std::max(largest, delta);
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
    if (fn_out) fn_out[k] = fn;
  }
  max_overlap = largest;
}

// The entries of an ascending list of grains that lie in [i0, i1).
std::pair<int, int> entries_within(const std::vector<int>& near, int i0, int i1) {
  const auto first = std::lower_bound(near.begin(), near.end(), i0);
  const auto last = std::lower_bound(first, near.end(), i1);
  return {int(first - near.begin()), int(last - near.begin())};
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

World::Impl::PairBlocks World::Impl::pair_blocks_awake() const {
  PairBlocks blocks = nullptr;
  with_switches(params.lever_arm == LeverArm::Radius, params.normal_damping_N_s_per_m > 0, false,
                [&](auto lever, auto damp, auto sleep) { blocks = &scatter_blocks<lever(), damp(), sleep()>; });
  return blocks;
}

bool World::Impl::blocked_order() {
  if (!blocked_step()) return false;
  BlockedScratch& t = blocked;
  if (!blocks_valid) {  // after each rebuild: the pair range of each block, and the reach
    const std::vector<Pair>& list = pairs.pairs();
    const int blocks = (g.size() + force_block - 1) / force_block;
    t.pair_start.assign(size_t(blocks) + 1, int(list.size()));
    t.spill_end.resize(size_t(blocks));
    for (int b = 0; b < blocks; ++b) t.spill_end[b] = std::min(g.size(), (b + 1) * force_block);
    t.reach_ok = true;
    // The list is sorted by i, so i's block only moves forward: no division per pair
    // (force_block is not a constant, and each run of steps redoes this in its slots).
    int b = 0;           // blocks whose pairs have started
    int block_of_i = -1;  // the block of the current i, [block_end - force_block, block_end)
    int block_end = 0;
    for (size_t k = 0; k < list.size(); ++k) {
      const int i = list[k].i, j = list[k].j;
      while (i >= block_end) {
        ++block_of_i;
        block_end += force_block;
      }
      while (b <= block_of_i) t.pair_start[b++] = int(k);
      // j's block beyond block_of_i + kMaxReachBlocks: j at or past the end of that block.
      if (j >= block_end + BlockedScratch::kMaxReachBlocks * force_block) t.reach_ok = false;
      t.spill_end[block_of_i] = std::max(t.spill_end[block_of_i], j + 1);
    }
    while (b < blocks) t.pair_start[b++] = int(list.size());
    t.pair_start[blocks] = int(list.size());
    t.spill_offset.assign(size_t(blocks) + 1, 0);
    for (int a = 0; a < blocks; ++a) {
      const int own_end = std::min(g.size(), (a + 1) * force_block);
      t.spill_offset[a + 1] = t.spill_offset[a] + size_t(t.spill_end[a] - own_end) * 3;
    }
    resize_with_tail_room(t.spill, t.spill_offset[blocks]);
    blocks_valid = true;
  }
  return t.reach_ok;
}

void World::Impl::add_spills(int i0, int i1) {
  if (!spills_pending) return;
  const BlockedScratch& t = blocked;
  const int n = g.size(), block = force_block;
  double* __restrict fx = g.fx.data();
  double* __restrict fy = g.fy.data();
  double* __restrict tq = g.torque.data();
  for (int b = i0 / block; b * block < i1; ++b) {
    // The grains of block b within [i0, i1) (a run of steps splits a block, pooled_run.cpp).
    const int first = std::max(i0, b * block), own_end = std::min({n, (b + 1) * block, i1});
    for (int a = std::max(0, b - BlockedScratch::kMaxReachBlocks); a < b; ++a) {
      const int end = std::min(own_end, t.spill_end[a]);
      if (end <= first) continue;
      // Block a's spill starts at the grain after its own, (a + 1) * block.
      const double* spill = t.spill.data() + t.spill_offset[a] + size_t(first - (a + 1) * block) * 3;
      for (int i = first; i < end; ++i, spill += 3) {
        fx[i] += spill[0];
        fy[i] += spill[1];
        tq[i] += spill[2];
      }
    }
  }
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
  resize_with_tail_room(bar_fn_top, near_top.size());
  finish_overlap.clear(pool ? pool->size() : 1);
}

void World::Impl::finish_force_sums(int i0, int i1, int slice, const StepPlace& place) {
  add_spills(i0, i1);
  const unsigned char* sleepers = any_asleep ? asleep.data() : nullptr;
  if (bars_active) {
    double& overlap = finish_overlap[slice];
    const auto [t0, t1] = entries_within(near_top, i0, i1);
    grain_bar(*this, near_top, t0, t1, place.bar_top_y, +1, g.ut_top, sleepers, place.bar_fn_top, overlap);
    const auto [b0, b1] = entries_within(near_bottom, i0, i1);
    grain_bar(*this, near_bottom, b0, b1, bar_bottom_y, -1, g.ut_bottom, sleepers, nullptr, overlap);
  }
  if (g.has_external) {
    for (int i = i0; i < i1; ++i) {
      if (sleepers && sleepers[i]) continue;
      g.fx[i] += g.ext_fx[i];
      g.fy[i] += g.ext_fy[i];
      g.torque[i] += g.ext_torque[i];
    }
  }
}

void World::Impl::force_sums_finished() {
  bar_force = bars_active ? sum_bar_forces(bar_fn_top) : 0.0;
  max_overlap = std::max(max_overlap, finish_overlap.largest());
  if (spills_pending)  // the blocked sum ran: its slices' largest overlaps too
    max_overlap = std::max(max_overlap, blocked.slice_overlap.largest());
  spills_pending = false;
}

}  // namespace pillar
