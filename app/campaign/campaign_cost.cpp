#include "campaign_cost.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "pillar/run_plan.h"

namespace cli {

namespace {

// The calibration (docs/benchmarks/*.csv; `tests/bench/run_all.sh engine threads_1000
// threads_16000 packing protocol` re-measures it):
// - one thread: 13.6 ns per grain-step at N = 1000, 1.14x that at 64000 (bench_engine), so
//   +2.3 % per doubling of N;
constexpr double kNsPerGrainStep1000 = 13.6;
constexpr double kGrowthPerDoubling = 0.023;
// - two threads: 1.35x one thread at N = 1000 (the study's protocol), 1.8x from N = 16000
//   (bench_threads), in between by log N;
constexpr double kTwoThreadsAt1000 = 1.35, kTwoThreadsFrom16000 = 1.8;
// - the packing: 0.4 s at N = 1000, growing as N^1.35 (bench_packing: 2.4 s at 4000, 17 s at 16000);
constexpr double kPackingS1000 = 0.4, kPackingExponent = 1.35;
// - memory: the process's base plus the engine, the writer's buffers and the packing per grain;
constexpr double kBaseMb = 100, kKbPerGrain = 1.5;
// - disk: a compressed frame holds about 62 bytes per grain (contacts included), a table row 150.
constexpr double kFrameBytesPerGrain = 62, kTableRowBytes = 150;
constexpr double kPackingFraction = 0.844;  // the jammed packing's area fraction (docs/model.md §2)

double two_thread_speedup(int n) {
  const double x = std::clamp(std::log2(n / 1000.0) / 4.0, 0.0, 1.0);  // 0 at 1000, 1 at 16000
  return kTwoThreadsAt1000 + x * (kTwoThreadsFrom16000 - kTwoThreadsAt1000);
}

}  // namespace

RunCost estimate_cost(const CampaignRun& run, int threads) {
  const pillar::Params& p = run.params;
  const int n = p.n_grains;
  RunCost c;
  // The pillar is the packing's Lambda x 2 Lambda box: 2 Lambda^2 phi = the grains' area.
  const double rl = p.diameter_large_m / 2, rs = p.diameter_small_m / 2;
  const double grain_area = 0.5 * n * M_PI * (rl * rl + rs * rs);
  c.height0_m = 2 * std::sqrt(grain_area / (2 * kPackingFraction));
  c.steps = double(pillar::RunPlan::steps_for_strain(p, c.height0_m, run.strain));
  const double ns1 = kNsPerGrainStep1000 * (1 + kGrowthPerDoubling * std::max(0.0, std::log2(n / 1000.0)));
  const double speedup = threads > 1 && n >= 1000 ? two_thread_speedup(n) : 1.0;
  c.wall_s = kPackingS1000 * std::pow(n / 1000.0, kPackingExponent) + c.steps * n * ns1 * 1e-9 / speedup;
  c.memory_mb = kBaseMb + kKbPerGrain * n / 1024;
  const double frames = std::floor(run.strain / run.every) + 1;
  c.disk_mb = (frames * n * kFrameBytesPerGrain + frames * run.samples_per_frame * kTableRowBytes) / 1e6;
  return c;
}

double campaign_wall_s(const std::vector<RunCost>& costs, int jobs) {
  std::vector<double> walls;
  for (const RunCost& c : costs) walls.push_back(c.wall_s);
  std::sort(walls.begin(), walls.end(), std::greater<>());
  std::vector<double> slots(size_t(std::max(1, jobs)), 0.0);
  for (double w : walls) *std::min_element(slots.begin(), slots.end()) += w;
  return *std::max_element(slots.begin(), slots.end());
}

}  // namespace cli
