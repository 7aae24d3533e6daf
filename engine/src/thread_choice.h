// Which chunks of steps the thread pool serves, decided by the clock. The trajectory is the same
// bits on one thread or on the pool (the force sum runs in the same blocks either way), so this
// choice is only about speed, and on a VM it cannot be made once: the host lends the second vCPU
// when it is idle and takes it back when it is not. In session 7, two threads at N = 1000 were
// 1.75x faster than one in one round and 1.5x slower half an hour later. So World::advance
// times each chunk, keeps a smoothed cost per step of each option, runs the cheaper one, and now
// and then runs the other once to see whether that has changed: after 16 chunks, and after
// twice as many each time the probe confirms the choice, up to 256 (a losing probe of a pool
// 1.8x slower then costs 0.3 %); a probe that wins moves the choice and starts again at 16.
// The option in use is re-timed every chunk, so a pool that turns slow is left at once.
#pragma once
#include <algorithm>
#include <cstdint>

namespace pillar {

class ThreadChoice {
 public:
  static constexpr std::int64_t kChunkSteps = 1000;  // N = 1000: about 15 ms of steps
  static constexpr int kFirstProbeAfter = 16, kLongestProbeInterval = 256;  // chunks

  // Whether the next chunk should run on the pool.
  bool pool_next() {
    ++chunks_;
    if (cost_s_[1] == 0) return true;  // each option is measured once before any choice
    if (cost_s_[0] == 0) return false;
    const bool pool_is_cheaper = cost_s_[1] < cost_s_[0];
    probing_ = chunks_ >= next_probe_;
    return probing_ ? !pool_is_cheaper : pool_is_cheaper;
  }
  // The chunk just run: on the pool or not (by what its steps really did), and its seconds per
  // step. A probe's figure replaces the old one, which is many chunks stale; the option in use
  // is smoothed, so that one chunk the host disturbed does not flip the choice.
  void record(bool pooled, double seconds_per_step) {
    const bool pool_was_cheaper = cost_s_[1] < cost_s_[0];
    double& cost = cost_s_[pooled ? 1 : 0];
    cost = (cost == 0 || probing_) ? seconds_per_step : 0.5 * (cost + seconds_per_step);
    if (cost_s_[0] > 0 && cost_s_[1] > 0) {
      if (next_probe_ == 0) {  // both just measured
        next_probe_ = chunks_ + interval_;
      } else if ((cost_s_[1] < cost_s_[0]) != pool_was_cheaper) {  // the choice moved
        interval_ = kFirstProbeAfter;
        next_probe_ = chunks_ + interval_;
      } else if (probing_) {  // confirmed: look again later
        interval_ = std::min(2 * interval_, std::int64_t(kLongestProbeInterval));
        next_probe_ = chunks_ + interval_;
      }
    }
    probing_ = false;
  }
  // Smoothed seconds per step on one thread and on the pool (0: not measured yet).
  double one_thread_s() const { return cost_s_[0]; }
  double pool_s() const { return cost_s_[1]; }

 private:
  double cost_s_[2] = {0, 0};
  std::int64_t chunks_ = 0;
  std::int64_t interval_ = kFirstProbeAfter;  // chunks from one probe to the next
  std::int64_t next_probe_ = 0;               // the chunk of the next probe (0: not planned yet)
  bool probing_ = false;
};

}  // namespace pillar
