// A run of threaded steps in one pool job. A threaded step otherwise costs the threads three
// hand-overs one after the other: the pool's start of the job, the ordered gate after the pairs
// (thread s waits for threads 0 .. s-1), and the end of the job, after which the caller does the
// step's serial part before starting the next job. In a run, the threads meet once at the end
// of each step (StepBarrier) and go on by themselves: one meeting, whose two directions overlap,
// instead of the end of one job and the start of the next. Each thread computes the run's
// shared decisions (the largest displacement, whether a rebuild is due, whether a step is
// sampled for the split) from the same numbers, so they agree without telling each other, and
// the serial part that is left (F_bar in the order of near_top and its work) is thread 0's,
// summed into locals that no other thread reads (each thread computes the bar's place for its
// own substrate stage; the step count and the bar are set after the run). When one thread's
// grains hold all of near_top (the top rows, on the last thread), that thread sums F_bar itself,
// in the same order, and hands thread 0 the one number beside its displacement: thread 0 reading
// those forces would pull lines that the other thread writes again in the next step. A later thread does
// the substrate stage of the grains no earlier thread's pairs reach before it waits at the gate
// for those pairs, and the rest after.
//
// The operations on each grain and each pair are those of World::step, in the same order, so
// the bits are the same (tst_determinism runs with and without runs).
#include <algorithm>
#include <chrono>
#include <cstdint>

#include "run_gaps.h"
#include "world_impl.h"

namespace pillar {

namespace {
// The grains [i0, i1) that an earlier thread's pairs have just read: their lines are in that
// thread's cache, and the substrate stage writes them next (the spills' sums, the rule and the
// kicks, the drift). A write to a line another core holds waits for that core to give it up,
// and one write after another would wait in turn. So every such line is asked for at once, for
// writing (PREFETCHW; a hint, which changes no result, and a no-op on CPUs without it), as soon
// as the gate says the earlier pairs are done with them. `bench_threads --state run.h5` measures
// two threads on the study's frames (docs/benchmarks.md).
void claim_for_writing(const GrainState& g, int i0, int i1) {
#if defined(__x86_64__)
  constexpr std::size_t kLine = 64;
  auto claim = [](const void* first, const void* end) {
    // From the line holding `first` to the one holding the last byte before `end`.
    auto p = reinterpret_cast<std::uintptr_t>(first) & ~std::uintptr_t(kLine - 1);
    for (; p < reinterpret_cast<std::uintptr_t>(end); p += kLine)
      asm volatile("prefetchw %0" : : "m"(*reinterpret_cast<const char*>(p)));
  };
  for (const std::vector<double>* a : {&g.x, &g.y, &g.vx, &g.vy, &g.omega, &g.fx, &g.fy, &g.torque})
    claim(a->data() + i0, a->data() + i1);
  claim(g.at_rest.data() + i0, g.at_rest.data() + i1);
#else
  (void)g, (void)i0, (void)i1;
#endif
}

// The slice whose grains [i0, i1) = slice_grains(t) hold every near_top grain (ascending), which
// then sums F_bar itself, or -1 if near_top spans slices (thread 0 sums it after the meeting).
template <class SliceGrains>
int slice_holding_all(const std::vector<int>& near_top, int slices, SliceGrains slice_grains) {
  if (near_top.empty()) return 0;
  for (int t = 0; t < slices; ++t) {
    const auto [i0, i1] = slice_grains(t);
    if (near_top.front() >= i0 && near_top.back() < i1) return t;
  }
  return -1;
}

}  // namespace

bool World::Impl::pooled_run_possible() const {
  if (!pooled_runs || !kick_done_ahead || any_asleep || !threaded_step() || !blocks_valid || !blocked.reach_ok)
    return false;
  // choose_sleepers() must have nothing to do in the run's steps: no count of the sleepable
  // grains due, and (pooled_run) no choice acting before the run ends.
  const bool possible = sleeping_can_happen() && forces_trusted;
  return !(possible && sample_sleepers);
}

std::int64_t World::Impl::pooled_run(std::int64_t max_steps) {
  if (max_steps < 2 || !pooled_run_possible()) return 0;
  // The sleepers' choice acts again once its pause is over: the run ends before.
  if (sleeping_can_happen() && forces_trusted && sleep_allowed) max_steps = std::min<std::int64_t>(max_steps, sleep_pause_steps);
  ThreadSplit& s = thread_split();
  max_steps = std::min<std::int64_t>(max_steps, s.steps_to_redraw());
  if (max_steps < 2) return 0;
  const std::int64_t first_step = step + 1;
  if (needs_rebuild_at(kick_ahead_max_disp2, bar_top_y_at(first_step))) return 0;  // step() rebuilds first

  // The state each step of World::step would leave before its pairs (contact_forces): the
  // slices' largest overlaps are kept as running maxima over the run, folded in at its end.
  kick_done_ahead = false;
  const int slices = s.slices();
  blocked.slice_overlap.clear(slices);
  finish_overlap.clear(slices);
  for (std::vector<double>* fn : {&bar_fn_top, &bar_fn_top_odd}) resize_with_tail_room(*fn, near_top.size());
  spills_pending = true;
  // The free blocks between the threads' grains (run_gaps.h): from here to the run's end every
  // grain index is a slot, and slice t's blocks start blocks_before(t) later.
  if (!run_gaps) run_gaps = std::make_unique<RunGaps>();
  RunGaps& gaps = *run_gaps;
  struct LeaveGaps {
    World::Impl& w;
    RunGaps& gaps;
    ~LeaveGaps() { gaps.leave(w); }
  } leave_gaps{*this, gaps};
  if (run_gaps_on && g.size() <= run_gaps_max_grains) gaps.enter(*this, s);
  const PairBlocks pairs_of = pair_blocks_awake();
  const std::uint64_t gate_round = pairs_passed.round(), meet_round = steps_met_round;
  const int n = g.size();
  // Slice t's blocks and grains in this run's layout.
  auto slice_blocks = [&](int t) {
    return std::pair{s.first_block(t) + gaps.blocks_before(t), s.end_block(t) + gaps.blocks_before(t)};
  };
  auto slice_grains = [&](int t) {
    const auto [b0, b1] = slice_blocks(t);
    return std::pair{b0 * force_block, std::min(n, b1 * force_block)};
  };
  const int bar_summer = bars_active ? slice_holding_all(near_top, slices, slice_grains) : -1;
  struct alignas(64) Reach {  // by the step's parity: a thread reads the others' after meeting
    double disp2[2] = {0, 0};
    double bar_fn[2] = {0, 0};  // F_bar, from the thread that summed it
  };
  Reach reach[OrderedGate::kMaxThreads];
  std::int64_t steps_done = 0;
  double last_disp2 = 0;
  // The profile's split of the run's time between the pairs and the rest, timed by thread 0 in
  // every kProfileEvery-th step only: a clock read costs about 30 ns here, and three per step were
  // 0.5-1 % of a step at N = 1000. The run's whole time is read once and split in that ratio.
  using Clock = std::chrono::steady_clock;
  constexpr std::int64_t kProfileEvery = 8;
  double pairs_s = 0, rest_s = 0, run_s = 0;
  // Thread 0's running sums, written back after the run: members next to ones the other threads
  // read in every step (near_top, x_ref, the bars) would move their cache line between the
  // cores each time.
  double work_J = bar_work;

  pool->run([&](int t) {
    if (t >= slices) return;
    const auto [b0, b1] = slice_blocks(t);
    const auto [i0, i1] = slice_grains(t);
    // The slice's grains that the pairs of earlier slices reach ([i0, reached)) need their
    // spills and must keep x and v until those pairs are done; the others do not wait.
    int reached = i0;
    for (int b = 0; b < b0; ++b) reached = std::max(reached, blocked.spill_end[size_t(b)]);
    reached = std::min(reached, i1);
    const Clock::time_point run_start = t == 0 ? Clock::now() : Clock::time_point{};
    for (std::int64_t k = 1; k <= max_steps; ++k) {
      const bool sample = s.samples_step(k);
      const bool profiled = t == 0 && (k % kProfileEvery) == 1;
      Clock::time_point t0, t1;
      if (profiled) t0 = Clock::now();
      s.timed_if(sample, t, [&] { pairs_of(*this, t, b0, b1); });
      if (profiled) t1 = Clock::now();
      // The bar's place in this step (bar_top_y is set after the run), and its grains' forces
      // into this step's array of the two.
      std::vector<double>& fn_top = (k & 1) ? bar_fn_top_odd : bar_fn_top;
      const StepPlace place{bar_top_y_at(first_step + k - 1), fn_top.data()};
      pairs_passed.arrive(t, gate_round + std::uint64_t(k));
      double disp2 = 0;
      if (reached < i1) s.timed_if(sample, t, [&] { disp2 = substrate_slice(reached, i1, t, true, place); });
      pairs_passed.wait_for_earlier(t, gate_round + std::uint64_t(k));
      if (reached > i0) {
        claim_for_writing(g, i0, reached);
        s.timed_if(sample, t, [&] { disp2 = std::max(disp2, substrate_slice(i0, reached, t, true, place)); });
      }
      reach[t].disp2[k & 1] = disp2;
      if (t == bar_summer) reach[t].bar_fn[k & 1] = sum_bar_forces(fn_top);  // bars_active
      steps_met.arrive_and_wait(t, slices, meet_round + std::uint64_t(k));
      double largest = 0;
      for (int other = 0; other < slices; ++other) largest = std::max(largest, reach[other].disp2[k & 1]);
      if (t == 0) {  // World::step's end: F_bar in the order of near_top, and its work
        const double total = !bars_active ? 0.0 : bar_summer >= 0 ? reach[bar_summer].bar_fn[k & 1] : sum_bar_forces(fn_top);
        work_J += total * params.bar_velocity_m_per_s() * params.dt_s;  // as World::step
        if (profiled) {
          const Clock::time_point t2 = Clock::now();
          pairs_s += std::chrono::duration<double>(t1 - t0).count();
          rest_s += std::chrono::duration<double>(t2 - t1).count();
        }
      }
      // The next step would rebuild first: the run ends, the same way on every thread.
      if (k == max_steps || needs_rebuild_at(largest, bar_top_y_at(first_step + k))) {
        if (t == 0) {
          steps_done = k;
          last_disp2 = largest;
          run_s = std::chrono::duration<double>(Clock::now() - run_start).count();
        }
        return;
      }
    }
  });

  if (gaps.active()) steps_in_gapped_runs += steps_done;
  gaps.leave(*this);

  // The end of the run's last step, as World::step leaves it.
  step += steps_done;
  update_bar_position();
  pooled_steps += steps_done;
  sleepable_grain_steps += sleepable_count * steps_done;
  bar_work = work_J;
  if (steps_done & 1) bar_fn_top.swap(bar_fn_top_odd);  // the last step's forces
  force_sums_finished();  // the last F_bar again, and the run's largest overlaps
  kick_done_ahead = true;
  kick_ahead_max_disp2 = last_disp2;
  forces_trusted = true;
  moving_valid = false;
  sleep_pause_steps = int(std::max<std::int64_t>(0, sleep_pause_steps - steps_done));
  pairs_passed.skip_to(gate_round + std::uint64_t(steps_done));
  steps_met_round = meet_round + std::uint64_t(steps_done);
  s.finish_steps(steps_done);
  steps_in_runs += steps_done;
  const double pairs_share = pairs_s + rest_s > 0 ? pairs_s / (pairs_s + rest_s) : 0.0;
  profile.contacts_s += run_s * pairs_share;
  profile.substrate_s += run_s * (1.0 - pairs_share);
  return steps_done;
}

}  // namespace pillar
