// The World's private data, shared by the files that implement its stages.
#pragma once
#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <memory>

#include "grain_state.h"
#include "incidence.h"
#include "pair_list.h"
#include "step_choice.h"
#include "tail_room.h"
#include "thread_pool.h"
#include "thread_split.h"
#include "pillar/params.h"
#include "pillar/world.h"

namespace pillar {

// The force of one grain-grain contact on its first grain i, and the torques it takes from i and j.
struct PairForce {
  double fx, fy, torque_i, torque_j;
};

// The largest overlap each slice of a threaded step met (m), each on its own cache line: the
// slices write theirs at the same time.
class SliceOverlaps {
 public:
  static constexpr int kSlices = 64;
  double& operator[](int slice) { return entries_[size_t(slice)].overlap; }
  void clear(int slices) {  // before a step (or run) of `slices` slices
    used_ = slices;
    for (int s = 0; s < slices; ++s) entries_[size_t(s)].overlap = 0;
  }
  double largest() const {
    double m = 0;
    for (int s = 0; s < used_; ++s) m = std::max(m, entries_[size_t(s)].overlap);
    return m;
  }

 private:
  struct alignas(64) Entry {
    double overlap = 0;
  };
  std::array<Entry, kSlices> entries_{};
  int used_ = kSlices;
};

// Scratch of the blocked force sum (contact_forces.cpp).
struct BlockedScratch {
  // A block's pairs may reach grains of this many blocks after its own (its spill covers them).
  static constexpr int kMaxReachBlocks = 8;
  std::vector<int> pair_start;  // (blocks + 1) first pair of each block
  bool reach_ok = true;         // no pair reaches past kMaxReachBlocks blocks
  // One past the last grain after its own that a pair of block b reaches: the spill of block b
  // holds the forces and torques (3 per grain) for the grains from its end up to there, at
  // spill_offset[b] in `spill`. In the spatial order these are the next rows.
  std::vector<int> spill_end;
  std::vector<std::size_t> spill_offset;  // (blocks + 1)
  std::vector<double> spill;
  SliceOverlaps slice_overlap;  // of the pairs
};

// Whether this CPU has AVX2 (substrate.cpp); the build itself assumes SSE2 only.
bool cpu_has_avx2();

class RunGaps;  // run_gaps.h

struct World::Impl {
  Params params;
  // Four-lane AVX2 loops where the CPU has them (set_wide_simd); the bits are the same.
  bool wide_simd = true;
  // From this many listed pairs on, the pair loop takes the shear's sign by a select instead of
  // a branch (contact_forces.cpp, PairLoopCode; set_sign_by_select_from): the N = 1000 pillar
  // lists about 2400, N = 4000 about 9700. The bits are the same.
  std::int64_t sign_by_select_min_pairs = 8192;
  // From this many listed pairs on (per thread of the step without AVX2), the pair loop also
  // finds each run's touching pairs first, without a branch (contact_forces.cpp, ListForm;
  // set_touching_first_from): N = 64000 lists about 157000, N = 32000 about 78000. The bits
  // are the same.
  std::int64_t touching_first_min_pairs = 100000;
  GrainState g;
  PairList pairs;
  // Threads (set_threads). From blocked_min_grains on, the force sum is blocked for every
  // thread count, so that the bits do not depend on it; below, the step is one plain loop.
  int blocked_min_grains = 1000;
  // Grains per block of the force sum: fixed for a World (part of the result), set by
  // set_threads or else by N (force_block_for).
  int force_block_asked = 0;  // 0: by N
  int force_block = 512;
  // N / 8 up to a power of two, from 64 to 512: at N = 1000 eight blocks (128), so that the
  // split between threads can follow the work (thread_split.h; with two blocks of 512 the
  // creeping top was all in one thread's), and from N = 4000 on 512, where a block's pairs
  // reach about one block ahead (the rows are longer) and more blocks would add spills.
  static int force_block_for(int n) { return std::clamp(int(std::bit_ceil(unsigned(std::max(1, n / 8)))), 64, 512); }
  void choose_force_block() { force_block = force_block_asked > 0 ? force_block_asked : force_block_for(g.size()); }
  int threaded_min_awake = 512;
  ThreadPool* pool = nullptr;
  bool blocks_valid = false;
  BlockedScratch blocked;
  bool blocked_step() const { return g.size() >= blocked_min_grains; }
  // Whether this step's force sum runs in blocks (also readying the block ranges after a
  // rebuild): blocked_step(), and no pair reaches beyond BlockedScratch::kMaxReachBlocks.
  bool blocked_order();
  // Threads need two blocks at least: with one, only the per-grain stages would split. Nor do
  // they serve a step whose awake grains are fewer than threaded_min_awake: a mostly sleeping
  // pillar steps in microseconds, and waking a worker costs more than it saves. Nor a chunk of
  // steps that the thread choice gives to one thread (pool_allowed). The blocks, and so the
  // bits, are the same either way.
  bool pool_can_serve() const { return blocked_step() && g.size() > force_block && pool && pool->size() > 1; }
  bool threaded_step() const {
    return pool_can_serve() && pool_allowed && g.size() - asleep_count >= threaded_min_awake;
  }
  // Chunks of steps on the pool or on one thread, with or without sleepers, by the clock
  // (step_choice.h); off, the pool serves every step it can and sleeping is on whenever it is
  // set (benchmarks of a fixed setting).
  bool adaptive_step = true;
  bool pool_allowed = true;
  bool sleep_allowed = true;
  StepChoice step_choice;
  std::int64_t pooled_steps = 0;  // steps whose force sum ran on more than one thread
  struct ChunkClock {
    std::int64_t steps_done = 0;
    int option = 0;
    double seconds = 0;
  } chunk;  // the chunk of steps World::advance is timing
  unsigned step_options() const;  // the StepChoice options this World offers now
  // The runs of blocks each thread takes in a threaded step (thread_split.h), readied for the
  // current grain count and pool.
  ThreadSplit split;
  int force_blocks() const { return (g.size() + force_block - 1) / force_block; }
  ThreadSplit& thread_split() {
    split.prepare(force_blocks(), pool ? pool->size() : 1);
    return split;
  }
  // f(slice, first_block, end_block) on each slice's thread, timed for the split.
  template <class F>
  void for_block_slices(F f) {
    ThreadSplit& s = thread_split();
    pool->run([&](int t) {
      if (t < s.slices()) s.timed(t, [&] { f(t, s.first_block(t), s.end_block(t)); });
    });
  }
  // The pair loop of a threaded step's blocked force sum, left by contact_forces() for the
  // substrate stage's pool job to run first (for_grain_slices): each thread sums its blocks,
  // passes pairs_passed, and goes on with its grains, so that the step ends one pool job and
  // starts the next once instead of twice. A thread's pairs read and write only its own grains
  // and later ones (j > i), so it must wait only for the threads before it: their pairs write
  // spills into its grains' sums and read its grains' x and v, which its own stage then changes.
  // The first thread never waits (with a barrier it waited whenever its pairs ended first).
  using PairBlocks = void (*)(World::Impl&, int slice, int first_block, int end_block);
  PairBlocks deferred_pairs = nullptr;
  PairBlocks pair_blocks_awake() const;  // the blocked pair loop of this World, no sleepers
  OrderedGate pairs_passed;
  // f(begin, end, slice) over slices of the grains: when the step is threaded, each thread's
  // grains are those of its blocks of the force sum (after its deferred pairs, if any).
  template <class F>
  void for_grain_slices(F f) {
    const int n = g.size();
    if (!threaded_step()) {
      if (deferred_pairs) {  // not expected (the step's threading does not change), but safe
        deferred_pairs(*this, 0, 0, force_blocks());
        deferred_pairs = nullptr;
      }
      f(0, n, 0);
      return;
    }
    if (!deferred_pairs) {
      for_block_slices([&](int s, int b0, int b1) { f(b0 * force_block, std::min(n, b1 * force_block), s); });
      return;
    }
    ThreadSplit& split = thread_split();
    pairs_passed.open();
    pool->run([&](int s) {
      if (s >= split.slices()) return;
      const int b0 = split.first_block(s), b1 = split.end_block(s);
      split.timed(s, [&] { deferred_pairs(*this, s, b0, b1); });
      pairs_passed.pass(s);
      split.timed(s, [&] { f(b0 * force_block, std::min(n, b1 * force_block), s); });
    });
    deferred_pairs = nullptr;
  }
  // Sleeping grains (docs/model.md §5, exact; sleep.cpp). `forces_trusted`: the force arrays hold
  // the engine's own post-substrate sums of the last step (false for a fresh state or after an
  // edit), which is what lets a zero force and velocity mean "stuck". While any grain sleeps the
  // step skips the pairs of two sleepers; `moving` (did not stick last step: may wake a
  // stuck neighbour) and `awake` are kept for the choice of the next sleepers.
  bool sleeping = true;
  // Whether grains can stick at all: sleeping on, with substrate friction and gravity.
  bool sleeping_can_happen() const { return sleeping && params.mu_substrate > 0 && params.gravity_m_per_s2 > 0; }
  bool forces_trusted = false;
  bool any_asleep = false;    // this step skips sleepers (and pairs of two sleepers)
  bool moving_valid = false;  // `moving` and `stuck` describe the last step's result
  int asleep_count = 0;         // grains skipped in this step
  // Grains that could sleep (stuck, touching only stuck grains), also while the clock or the
  // threshold keeps them awake: refreshed whenever the sleepers are chosen, and at the start of
  // each chunk the clock runs without sleeping (sample_sleepers), for the asleep-fraction plot.
  int sleepable_count = 0;
  bool sample_sleepers = false;
  std::int64_t sleepable_grain_steps = 0;  // the sum of sleepable_count over the steps
  int sleep_pause_steps = 0;    // steps on every grain before sleepers are looked for again
  std::int64_t asleep_grain_steps = 0;  // sum of asleep_count over the steps of this World
  std::vector<unsigned char> stuck, asleep;
  std::vector<int> moving, awake;
  Incidence incidence;  // each grain's pairs, built on demand after a rebuild
  bool incidence_valid = false;

  std::vector<int> near_top, near_bottom;  // grains within reach of each bar at the last rebuild
  std::vector<double> x_ref, y_ref;        // positions at the last rebuild
  double bar_top_at_rebuild = 0;
  bool bars_active = true;

  double width0 = 0, height0 = 0, bar_bottom_y = 0, bar_top_y0 = 0;
  std::int64_t step = 0;
  double bar_top_y = 0;
  double bar_force = 0;   // F_bar of the last step (N)
  double bar_work = 0;    // J
  double max_overlap = 0; // largest overlap since the last watchdog check (m)

  // Watchdog reference.
  double watch_energy = -1, watch_work = 0;
  StepProfile profile;

  void init_from(const WorldState& s);
  double skin_m() const { return params.skin_over_D * params.diameter_large_m; }
  double bar_top_y_at(std::int64_t at_step) const {
    return bar_top_y0 - params.bar_velocity_m_per_s() * params.dt_s * double(at_step);
  }
  void update_bar_position() { bar_top_y = bar_top_y_at(step); }
  void rebuild();
  bool needs_rebuild(double max_disp2) const { return needs_rebuild_at(max_disp2, bar_top_y); }
  bool needs_rebuild_at(double max_disp2, double bar_y) const;
  // A run of up to max_steps threaded steps in one pool job (pooled_run.cpp), each kicking
  // ahead; returns how many it took (0: this state cannot start one).
  std::int64_t pooled_run(std::int64_t max_steps);
  bool pooled_runs = true;  // set_step_runs
  std::int64_t steps_in_runs = 0;
  // A free block of slots between the threads' grains during a run (run_gaps.h; set_run_gaps),
  // up to this many grains: at N = 2000 and 4000 (flows at S = 1000, whose rebuilds end the runs
  // early) the copies in and out cost as much as they save or more (`bench_threads --n 2000`).
  bool run_gaps_on = true;
  int run_gaps_max_grains = 1500;
  std::unique_ptr<RunGaps> run_gaps;  // its spare arrays, kept from run to run
  std::int64_t steps_in_gapped_runs = 0;
  bool pooled_run_possible() const;
  StepBarrier steps_met;          // the threads' meeting at the end of each step of a run
  std::uint64_t steps_met_round = 0;
  // The top bar's place in this step, and where its grains' normal forces go: bar_top_y and
  // bar_fn_top, except in a run of steps (pooled_run.cpp), which sets bar_top_y only after the
  // run and whose thread 0 sums one step's forces while the others write the next's.
  struct StepPlace {
    double bar_top_y;
    double* bar_fn_top;
  };
  StepPlace this_step_place() { return {bar_top_y, bar_fn_top.data()}; }
  // Stages of one step, in order (world_step.cpp).
  double kick_and_drift();       // returns the largest squared displacement since rebuild
  double kick_drift_range_max(int i0, int i1);  // grains [i0, i1) only, on this thread
  // Set by World::advance when another step follows at once: substrate_and_kick then also
  // kicks and drifts every grain for the next step, whose kick_and_drift takes its result.
  bool kick_next_in_substrate = false;
  bool kick_done_ahead = false;
  double kick_ahead_max_disp2 = 0;
  void choose_sleepers();        // sleep.cpp: after the drift and any rebuild
  void note_stuck_after_step();  // sleep.cpp: after the substrate stage of an awake-only step
  void contact_forces();         // contact_forces.cpp: the grain-grain pairs
  void substrate_and_kick();     // substrate.cpp: sticking rule, second half kick, rotation
  double substrate_slice(int i0, int i1, int slice, bool ahead, const StepPlace& place);  // on one slice
  // contact_forces() leaves each grain's sum of its grain-grain pairs; the substrate stage then
  // adds, on the thread that owns the grains [i0, i1) (whole blocks, all grains, or in a run of
  // steps a part of a slice), the blocked sum's spills, the bars' forces and the external ones
  // (finish_force_sums), and after all slices sums F_bar and the largest overlap
  // (force_sums_finished). So no thread touches another's grains between the stages.
  void finish_force_sums(int i0, int i1, int slice, const StepPlace& place);
  void force_sums_finished();
  // F_bar from the top bar's grains' normal forces, summed in the order of near_top (the same
  // bits on any thread count: force_sums_finished, and a run's steps in pooled_run.cpp).
  static double sum_bar_forces(const std::vector<double>& fn_top) {
    double total = 0;
    for (double fn : fn_top) total += fn;
    return total;
  }
  void add_spills(int i0, int i1);  // if the blocked sum left spills
  bool spills_pending = false;
  std::vector<double> bar_fn_top;            // normal force of each near_top grain on the bar (N)
  std::vector<double> bar_fn_top_odd;        // the same for the odd steps of a run
  SliceOverlaps finish_overlap;              // largest bar overlap of each slice
};

}  // namespace pillar
