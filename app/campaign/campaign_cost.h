// What a campaign's run will cost: steps, wall time, memory and disk, from a model calibrated on
// the benchmark figures of docs/benchmarks.md (bench_engine, bench_threads, bench_packing).
#pragma once
#include <vector>

#include "campaign_file.h"

namespace cli {

struct RunCost {
  double height0_m = 0;  // the pillar's starting height (from N and the grain sizes)
  double steps = 0;
  double wall_s = 0;      // packing and compression, on `threads` threads
  double memory_mb = 0;   // the process's peak
  double disk_mb = 0;     // trajectory and table
};

RunCost estimate_cost(const CampaignRun& run, int threads);

// The campaign's wall time with `jobs` runs at a time, longest first (as `campaign run` starts them).
double campaign_wall_s(const std::vector<RunCost>& costs, int jobs);

}  // namespace cli
