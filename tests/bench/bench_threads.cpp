// bench_threads: one thread, two threads on every step, and two threads chosen chunk by chunk by
// the clock (World::set_adaptive_step, the default), from the same state in interleaved
// rounds, so that all three see the same load on this shared machine. The trajectories must be
// the same bits: max_dx_D is each variant's largest position difference from one thread's, in D
// (0 when they agree).
// Prints CSV, one row per variant:
//   variant,n,steps,fastest_ns,median_ns,ratio_to_one_thread,pooled_fraction,max_dx_D
// ratio_to_one_thread compares the fastest rounds; on stderr every round.
// Usage: bench_threads [--state run.h5] [--n 1000] [--steps 20000] [--rounds 5] [--packings DIR]
//                      [--sleeping 0|1] (default 1, as the CLI and the app run)
// --state: start from the last frame of a trajectory (e.g. the study's protocol, sleeping on as
// there); without it, the N pillar compressed with S = 1000 to strain 0.02, timed at S = 1000.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "bench_common.h"
#include "pillar/trajectory.h"
#include "pillar/world.h"

namespace {

struct Variant {
  const char* name;
  int threads;
  bool adaptive;
  std::vector<double> ns;
  double pooled_fraction = 0, max_dx_D = 0;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  std::string state_file, dir = "bench-packings";
  int n = 1000, rounds = 5;
  long steps = 20000;
  bool sleeping = true;
  for (int k = 1; k + 1 < argc; k += 2) {
    if (!std::strcmp(argv[k], "--state")) state_file = argv[k + 1];
    else if (!std::strcmp(argv[k], "--n")) n = std::atoi(argv[k + 1]);
    else if (!std::strcmp(argv[k], "--steps")) steps = std::atol(argv[k + 1]);
    else if (!std::strcmp(argv[k], "--rounds")) rounds = std::atoi(argv[k + 1]);
    else if (!std::strcmp(argv[k], "--packings")) dir = argv[k + 1];
    else if (!std::strcmp(argv[k], "--sleeping")) sleeping = std::atoi(argv[k + 1]) != 0;
  }
  pillar::WorldState start;
  if (!state_file.empty()) {
    pillar::TrajectoryReader in(state_file);
    start = in.state(in.frame_count() - 1);
  } else {
    pillar::Params p;
    p.n_grains = n;
    start = bench::at_bar_speedup(bench::plastic_flow_state(bench::cached_packing(n, 1, dir), p), 1000);
  }
  n = int(start.x_m.size());
  std::vector<Variant> variants{{"one_thread", 1, false, {}}, {"two_threads", 2, false, {}},
                                {"two_threads_by_clock", 2, true, {}}};
  std::vector<double> reference_x;
  for (int r = 0; r < rounds; ++r) {
    for (Variant& v : variants) {
      pillar::World w(start);
      w.set_threads(v.threads);
      w.set_adaptive_step(v.adaptive);
      w.set_sleeping(sleeping);
      const auto t0 = std::chrono::steady_clock::now();
      w.advance(steps);
      const double ns = 1e9 * bench::seconds_since(t0) / double(steps) / double(n);
      v.ns.push_back(ns);
      v.pooled_fraction = double(w.pooled_step_count()) / double(steps);
      if (reference_x.empty()) reference_x = w.x();
      for (int i = 0; i < n; ++i)
        v.max_dx_D = std::max(v.max_dx_D, std::abs(w.x()[i] - reference_x[i]) / start.params.diameter_large_m);
      std::fprintf(stderr, "round %d %s: %.2f ns per grain-step, %.0f %% of steps pooled\n", r + 1, v.name, ns,
                   100 * v.pooled_fraction);
    }
  }
  std::printf("variant,n,steps,fastest_ns,median_ns,ratio_to_one_thread,pooled_fraction,max_dx_D\n");
  const double one = *std::min_element(variants[0].ns.begin(), variants[0].ns.end());
  for (const Variant& v : variants) {
    const double fastest = *std::min_element(v.ns.begin(), v.ns.end());
    std::printf("%s,%d,%ld,%.2f,%.2f,%.3f,%.3f,%.3g\n", v.name, n, steps, fastest, median(v.ns), one / fastest,
                v.pooled_fraction, v.max_dx_D);
  }
  return 0;
}
