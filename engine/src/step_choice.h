// How the next chunk of steps runs, decided by the clock: on one thread or the pool, with or
// without sleeping grains. Every option gives the same trajectory, bit for bit (the force sum
// runs in the same blocks on any thread count, and sleeping is exact), so the choice is only
// about speed, and it cannot be made once:
// - on a VM the host lends the second vCPU when it is idle and takes it back when it is not, so
//   two threads at N = 1000 may be much faster than one and, minutes later, slower
//   (`bench_host` shows what the host lends at the moment);
// - sleeping pays only when most grains sleep: with about half the grains asleep the step with
//   sleepers can be slower than the plain one (`bench_sleep --state run.h5` measures it), and
//   sleepers can hold the awake grains below the pool's threshold.
// So World::advance times each chunk, keeps a smoothed cost per step of each option, runs the
// cheapest, and now and then runs another once to see whether that has changed: after 16
// chunks, and after twice as many each time the probe confirms the choice, up to 256; a probe
// that wins clearly (by kClearGain) moves the choice and starts again at 16. The probe goes to the
// option measured longest ago. The option in use is re-timed every chunk, so one that turns slow
// is left at once. Two options that cost the same (the pool with and without sleeping while too
// few grains sleep to skip any) still swap places on the noise, but that swap keeps the interval:
// restarting it at 16 each time would bring the probes of a slower option back every 16-32
// chunks (tst_step_choice::tiesDoNotBringTheProbesBack).
#pragma once
#include <algorithm>
#include <array>
#include <cstdint>

namespace pillar {

class StepChoice {
 public:
  // An option is a set of these bits.
  static constexpr int kPool = 1;   // the thread pool may serve the steps
  static constexpr int kSleep = 2;  // sleeping grains are skipped
  static constexpr int kOptions = 4;
  static constexpr std::int64_t kChunkSteps = 1000;  // N = 1000: about 15 ms of steps
  static constexpr int kFirstProbeAfter = 16, kLongestProbeInterval = 256;  // chunks
  static constexpr double kClearGain = 0.97;  // a move restarts the probes if the new cost is below this share

  // The option for the next chunk, among those in `available` (a set of options: bit o stands
  // for option o). Unmeasured options run first, the fullest set first (pool and sleeping, as
  // without the choice).
  int next(unsigned available) {
    available_ = available;
    ++chunks_;
    probing_ = false;
    for (int o = kOptions - 1; o >= 0; --o)
      if (offered(o) && cost_s_[o] == 0) return o;
    const int best = cheapest();
    if (chunks_ < next_probe_ || next_probe_ == 0) return best;
    int stalest = best;
    for (int o = 0; o < kOptions; ++o)
      if (offered(o) && o != best && (stalest == best || measured_at_[o] < measured_at_[stalest])) stalest = o;
    probing_ = stalest != best;
    return stalest;
  }
  // The chunk just run with `option`, and its seconds per step. A probe's figure replaces the
  // old one, which is many chunks stale; the option in use is smoothed, so that one chunk the
  // host disturbed does not flip the choice.
  void record(int option, double seconds_per_step) {
    const int best_before = cheapest();
    double& cost = cost_s_[option];
    cost = (cost == 0 || probing_) ? seconds_per_step : 0.5 * (cost + seconds_per_step);
    measured_at_[option] = chunks_;
    if (all_measured()) {
      if (next_probe_ == 0) {  // every option just measured
        next_probe_ = chunks_ + interval_;
      } else if (cheapest() != best_before && cost_s_[cheapest()] < kClearGain * cost_s_[best_before]) {
        interval_ = kFirstProbeAfter;  // the choice moved: the host changed, look again soon
        next_probe_ = chunks_ + interval_;
      } else if (probing_) {  // confirmed, or a tie: look again later
        interval_ = std::min(2 * interval_, std::int64_t(kLongestProbeInterval));
        next_probe_ = chunks_ + interval_;
      }
    }
    probing_ = false;
  }
  // Smoothed seconds per step of an option (0: not measured yet).
  double cost_s(int option) const { return cost_s_[option]; }

 private:
  bool offered(int o) const { return (available_ >> o) & 1u; }
  bool all_measured() const {
    for (int o = 0; o < kOptions; ++o)
      if (offered(o) && cost_s_[o] == 0) return false;
    return true;
  }
  int cheapest() const {
    int best = -1;
    for (int o = 0; o < kOptions; ++o)
      if (offered(o) && cost_s_[o] > 0 && (best < 0 || cost_s_[o] < cost_s_[best])) best = o;
    return best < 0 ? kOptions - 1 : best;
  }

  std::array<double, kOptions> cost_s_{};
  std::array<std::int64_t, kOptions> measured_at_{};
  unsigned available_ = 0;
  std::int64_t chunks_ = 0;
  std::int64_t interval_ = kFirstProbeAfter;  // chunks from one probe to the next
  std::int64_t next_probe_ = 0;               // the chunk of the next probe (0: not planned yet)
  bool probing_ = false;
};

}  // namespace pillar
