// The discrete-element pillar (docs/model.md §3): grains, Cundall-Strack contacts, two rigid bars,
// substrate friction, velocity Verlet. SI throughout. Deterministic: the same state and parameters give the
// same trajectory bit for bit, for every thread count.
#pragma once
#include <cstdint>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "pillar/observables.h"
#include "pillar/packing.h"
#include "pillar/params.h"
#include "pillar/world_state.h"

namespace pillar {

struct Energies {
  double kinetic_J = 0;       // translational + rotational
  double normal_spring_J = 0; // grain-grain and grain-bar normal springs
  double shear_spring_J = 0;  // Cundall-Strack springs
  double total() const { return kinetic_J + normal_spring_J + shear_spring_J; }
};

// Wall time spent in each stage of the step (seconds), like Box2D's profile. In a step on
// several threads the pair loop runs in the substrate stage's pool job and counts there, and
// inside World::advance so does the next step's kick and drift.
struct StepProfile {
  double neighbour_s = 0, integrate_s = 0, contacts_s = 0, substrate_s = 0;
  long rebuilds = 0;
};

class World {
 public:
  // Validates the parameters (throws ParamError) and places the packing between the bars.
  World(const Params& params, const Packing& packing);
  explicit World(const WorldState& state);
  ~World();
  World(World&&) noexcept;
  World& operator=(World&&) noexcept;

  // One time step; throws BlowUpError if the watchdog finds the state broken.
  void step();
  // n steps; the watchdog checks every `watchdog_interval` steps.
  void advance(std::int64_t n);

  WorldState state() const;
  // The same into an existing state, reusing its memory (no allocation once sized): for a GUI
  // that publishes many frames a second. Without contacts the shear history is left empty,
  // which is all a view of positions, velocities or total forces needs.
  void copy_state_into(WorldState& out, bool with_contacts) const;
  Observables observe() const;
  Energies energies() const;
  // Runs the watchdog now: non-finite values, overlap beyond the limit, energy jump.
  void check_health();

  const Params& params() const;
  int size() const;
  std::int64_t step_count() const;
  double time_s() const;
  double strain() const;
  double bar_top_y_m() const;
  double bar_bottom_y_m() const;
  double width0_m() const;
  double height0_m() const;
  int contact_count() const;  // grain-grain pairs in contact
  int pair_list_size() const;  // grain-grain pairs in the Verlet list (contact or within the skin)
  // Bytes the engine holds for this world (its arrays' capacities: grains, pair list, scratch).
  std::size_t memory_bytes() const;
  const StepProfile& profile() const;

  // Read access to the grain arrays (N), SI.
  const std::vector<double>& x() const;
  const std::vector<double>& y() const;
  const std::vector<double>& vx() const;
  const std::vector<double>& vy() const;
  const std::vector<double>& omega() const;
  const std::vector<double>& fx() const;
  const std::vector<double>& fy() const;
  const std::vector<double>& radius() const;

  // For analytic tests and scene builders: set a grain's state or an external force (N, N m)
  // that is added to the contact forces every step (before the substrate rule).
  void set_velocity(int i, double vx, double vy, double omega);
  void set_external_force(int i, double fx, double fy, double torque);
  // Moves the bars out of reach (no bar contacts): for tests of free grains.
  void remove_bars();

  // Threads for the step (0 = all cores, at most 64). The trajectory is the same, bit for bit,
  // for every count. From min_grains on the force sum runs in blocks of block_grains grains
  // (fixed, so part of the result; 0: by N, 128 at N = 1000 and 512 from N = 4000 on); below,
  // the step stays one plain loop on one thread. A step with fewer than min_awake grains awake
  // runs on one thread. Tests lower all three.
  void set_threads(int threads, int min_grains = 1000, int block_grains = 0, int min_awake = 512);
  int threads() const;
  // advance() runs each chunk of 1000 steps on the pool or on one thread, with or without
  // sleeping grains, whichever its clock found fastest lately (on by default: a VM's second vCPU
  // comes and goes with the host's load, and sleeping pays only when most grains sleep). Off,
  // the pool serves every step it can and sleeping is as set_sleeping says. The bits are the same.
  void set_adaptive_step(bool on);
  // In a threaded step each thread takes a run of blocks, moved by the clock so that the threads
  // finish together (on by default); off keeps the even split (for benchmarks). Same bits.
  void set_thread_balancing(bool on);
  // Within advance(), threaded steps in runs of one pool job each, the threads meeting once per
  // step instead of handing the step back and forth (on by default; off for benchmarks and
  // tst_determinism). Same bits.
  void set_step_runs(bool on);
  std::int64_t steps_in_runs() const;  // steps of this World that ran in such runs
  // In such a run, up to max_grains grains (1500 by default: the study's N = 1000, where it makes
  // two threads faster; `bench_threads` row two_threads_no_gaps), the threads' grains with a free block of slots between
  // them, so that the prefetchers running past one thread's streams read nothing the next
  // thread writes (on by default; off for benchmarks and tst_determinism). Same bits.
  void set_run_gaps(bool on, int max_grains = 1500);
  std::int64_t steps_in_gapped_runs() const;  // steps of this World that ran so
  // Blocks of the force sum each thread takes now, in order (empty before a threaded step).
  std::vector<int> blocks_per_thread() const;
  std::int64_t pooled_step_count() const;  // steps whose force sum ran on more than one thread
  // Whether the last force sum ran in blocks (false below min_grains, or if some pair reached
  // beyond the next block, when the plain loop serves every thread count alike).
  bool force_sum_blocked() const;

  // AVX2 code on CPUs that have it (on by default; the build assumes SSE2 only): the substrate
  // stage four grains at a time, the kick and drift four wide, the pair loop in AVX encoding.
  // The trajectory is the same, bit for bit, either way (tst_determinism); off is for that test
  // and for benchmarks.
  void set_wide_simd(bool on);
  bool wide_simd() const;  // on, and the CPU has AVX2
  // From this many listed pairs on (8192 by default), the pair loop takes the sign of the
  // tangential spring by a select rather than a branch: the branch predictor learns the signs of
  // a short list from step to step, not those of a long one. The same bits either way
  // (tst_determinism); for that test and for benchmarks.
  void set_sign_by_select_from(std::int64_t listed_pairs);
  // From this many listed pairs on (100000 by default, per thread of the step on CPUs without
  // AVX2; N = 64000 lists about 157000), the pair loop also finds the touching pairs of each run
  // without a branch before it applies the law to them, in AVX2 lanes where the CPU has them. The same bits either way (tst_determinism);
  // for that test and for benchmarks.
  void set_touching_first_from(std::int64_t listed_pairs);

  // Sleeping grains (docs/model.md §5; on by default): a grain stuck to the substrate and touching
  // only stuck grains is skipped until something it touches moves. The trajectory is the same
  // as without it, bit for bit (tst_sleeping, bench_sleep). Edits (set_velocity, external
  // forces, remove_bars, or wake_all) wake everything for one step.
  void set_sleeping(bool on);
  bool sleeping() const;
  int asleep_count() const;  // grains asleep in the last step
  // The sum of asleep_count over every step of this World: differences give the mean asleep
  // fraction over any stretch of steps.
  std::int64_t asleep_grain_steps() const;
  // The same sum of the grains that could sleep (stuck, touching only stuck grains), also in
  // steps that ran them anyway because the clock found that faster (sampled once per chunk) or
  // too few slept to pay: what the asleep-fraction plot shows. 0 while sleeping is off.
  std::int64_t sleepable_grain_steps() const;
  void wake_all();

  std::int64_t watchdog_interval = 1000;
  double overlap_limit_over_radius = 0.5;  // watchdog: overlap / smaller radius

  struct Impl;  // opaque; defined in src/world_impl.h for the stage files

 private:
  std::unique_ptr<Impl> impl_;
};

// The packing a state's run started from, taking positions from that state: its first frame
// is the packing itself.
Packing packing_from_state(const WorldState& s);

// A small hand-built packing (no generator): grains at given places, bars tangent to them.
Packing packing_from_grains(const std::vector<double>& x_m, const std::vector<double>& y_m,
                            const std::vector<double>& radius_m, const std::vector<Species>& species);

}  // namespace pillar
