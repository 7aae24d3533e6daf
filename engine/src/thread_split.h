// How a threaded step deals its work to the threads: each thread (a slice) takes one contiguous
// run of the force sum's blocks, and the per-grain stages split at the same grains, so that a
// grain's data stays in one core's cache from stage to stage. Which thread adds a block changes
// no bit (each block is summed in its own fixed order), so the runs may be moved freely, and
// they are, by the clock: in the study's creeping pillar the work is not where the grains are
// (the moving top costs more per grain than the resting bottom, and the grains are sorted in
// rows, so an even split gives one thread the whole top).
// Every kSampleEvery-th step each slice times its jobs; every kLookEvery sampled steps the runs
// are redrawn so that each gets an equal share of the measured time, taking the cost per block
// as even within each slice.
#pragma once
#include <algorithm>
#include <chrono>
#include <vector>

namespace pillar {

class ThreadSplit {
 public:
  static constexpr int kSampleEvery = 8;  // steps
  // Sampled steps from one redraw to the next: 1024 steps. A run of steps in one pool job
  // (pooled_run.cpp) ends at each redraw, and setting up a run (the free blocks of run_gaps.h)
  // costs tens of microseconds at N = 1000, a few per cent of a run of 128 steps.
  static constexpr int kLookEvery = 128;

  // An even split of `blocks` between `slices`; keeps the current runs if nothing changed.
  void prepare(int blocks, int slices) {
    slices = std::max(1, std::min(slices, blocks));
    if (blocks == blocks_ && slices == int(first_.size()) - 1) return;
    blocks_ = blocks;
    first_.resize(size_t(slices) + 1);
    for (int s = 0; s <= slices; ++s) first_[s] = int(std::int64_t(blocks) * s / slices);
    busy_.assign(size_t(slices), Busy{});
    sampled_ = 0;
  }
  int slices() const { return int(first_.size()) - 1; }
  // Off: the even split stays (benchmarks compare the two).
  void set_balancing(bool on) {
    balancing_ = on;
    blocks_ = 0;  // the next prepare() starts from the even split
  }
  int first_block(int slice) const { return first_[size_t(slice)]; }
  int end_block(int slice) const { return first_[size_t(slice) + 1]; }

  // Whether this step's jobs are timed (set by begin_step, read by the jobs).
  bool sampling() const { return sampling_; }
  void begin_step() { sampling_ = balancing_ && (++step_ % kSampleEvery) == 0 && slices() > 1; }
  // For a run of steps in one pool job (pooled_run.cpp), where no thread may write the split:
  // whether the k-th step from now (k = 1: the next) is sampled; the k of the next step whose
  // end_step() may redraw the runs (a run of steps ends with it at the latest); and
  // afterwards, by the caller alone, the bookkeeping of the run's steps.
  bool samples_step(long k) const { return balancing_ && slices() > 1 && (step_ + k) % kSampleEvery == 0; }
  long steps_to_redraw() const {
    if (!balancing_ || slices() <= 1) return 1L << 40;
    const long first_sampled = kSampleEvery - step_ % kSampleEvery;
    return first_sampled + long(kLookEvery - 1 - sampled_) * kSampleEvery;
  }
  void finish_steps(long steps) {
    for (long k = 0; k < steps; ++k) {
      begin_step();
      end_step();
    }
  }
  // Times a job of slice s if `sample`.
  template <class F>
  void timed_if(bool sample, int slice, F f) {
    if (!sample) {
      f();
      return;
    }
    const auto t0 = std::chrono::steady_clock::now();
    f();
    add_busy(slice, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }

  // A slice's job took `seconds` (called by that slice's thread only; each has its own line).
  void add_busy(int slice, double seconds) { busy_[size_t(slice)].seconds += seconds; }
  // After a sampled step: now and then, redraw the runs.
  void end_step();

  // Times a job of slice s if this step is sampled.
  template <class F>
  void timed(int slice, F f) {
    timed_if(sampling_, slice, f);
  }

 private:
  struct alignas(64) Busy {
    double seconds = 0;
  };
  int blocks_ = 0;
  std::vector<int> first_;  // slices + 1 block indices
  std::vector<Busy> busy_;
  long step_ = 0;
  int sampled_ = 0;
  bool sampling_ = false;
  bool balancing_ = true;
};

}  // namespace pillar
