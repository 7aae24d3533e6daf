// bench_threads: for each block size of the force sum, one thread, two threads on every step
// with the even split of blocks, two threads with the split moved by the clock (thread_split.h,
// the default), the same without runs of steps in one pool job (World::set_step_runs: each
// step its own job), the same without the free block between the threads' grains in a run
// (World::set_run_gaps; the engine uses it up to 1500 grains), and two threads chosen chunk by
// chunk by the clock
// (World::set_adaptive_step, the default), and one thread pinned to each CPU of the process
// (one_thread_on_cpu<c>), from the same state in interleaved rounds, so that all see the same
// load on this shared machine. The pinned rows matter on a VM: its vCPUs need not be equally
// fast (one may run the engine over 1.3x slower than the other), and two threads can at
// best add the two rates, which stderr prints as the ideal two-thread figure. The
// trajectories of one block size must be the same bits: max_dx_D is each variant's largest
// position difference from that block's one thread, in D (0 when they agree). Another block
// size sums in another order, so another trajectory.
// Prints CSV, one row per variant:
//   variant,block,n,steps,fastest_ns,median_ns,ratio_to_one_thread,ratio_to_first,
//   pooled_fraction,blocked,blocks_per_thread,max_dx_D
// ratio_to_one_thread compares the fastest rounds with one thread of the same block size,
// ratio_to_first with one thread of the first; blocked: the force sum ran in blocks (no pair
// reached beyond its spills); blocks_per_thread: the split at the end of the last round
// ("6/2": six blocks on the first thread, two on the second; "-" if no step was threaded). On
// stderr every round.
// Usage: bench_threads [--state run.h5] [--n 1000] [--steps 20000] [--rounds 5] [--packings DIR]
//                      [--blocks 0,512] (the default; 0 is the engine's choice by N) [--sleeping 0|1] (default 1, as the CLI
//                      and the app run)
// --state: start from the last frame of a trajectory (e.g. the study's protocol, sleeping on as
// there); without it, the N pillar compressed with S = 1000 to strain 0.02, timed at S = 1000.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "bench_common.h"
#include "bench_cpus.h"
#include "pillar/trajectory.h"
#include "pillar/world.h"

namespace {

struct Variant {
  const char* name = "";
  int block = 0;  // grains per block of the force sum (part of the result: one_thread of each block is its reference)
  int threads = 1;
  bool adaptive = false;
  bool balancing = true;  // the runs of blocks moved by the clock (World::set_thread_balancing)
  bool step_runs = true;  // World::set_step_runs
  bool run_gaps = true;   // World::set_run_gaps (as the engine chooses by N)
  int cpu = -1;           // pinned to this CPU (one thread), -1: where the scheduler puts it
  size_t one = 0;         // index of this block size's one_thread, the reference of its bits
  std::vector<double> ns;
  double pooled_fraction = 0, max_dx_D = 0;
  bool blocked = false;
  std::vector<double> x;  // final positions (one_thread only)
  std::string split;      // blocks per thread at the end of the last round, e.g. "6/2"
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  bench::check_options(argc, argv, {"--state", "--n", "--steps", "--rounds", "--packings", "--blocks", "--sleeping"});
  std::string state_file, dir = "bench-packings";
  int n = 1000, rounds = 5;
  std::vector<int> blocks{0, 512};  // 0: by N, the default
  long steps = 20000;
  bool sleeping = true;
  for (int k = 1; k + 1 < argc; k += 2) {
    if (!std::strcmp(argv[k], "--state")) state_file = argv[k + 1];
    else if (!std::strcmp(argv[k], "--n")) n = std::atoi(argv[k + 1]);
    else if (!std::strcmp(argv[k], "--steps")) steps = std::atol(argv[k + 1]);
    else if (!std::strcmp(argv[k], "--rounds")) rounds = std::atoi(argv[k + 1]);
    else if (!std::strcmp(argv[k], "--packings")) dir = argv[k + 1];
    else if (!std::strcmp(argv[k], "--blocks")) blocks = bench::int_list(argv[k + 1]);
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
  // The pool's workers start now, before any pinning, which they would otherwise inherit.
  pillar::World(start).set_threads(2);
  const std::vector<int> cpus = bench::allowed_cpus();
  std::vector<std::string> pinned_names;
  for (int c : cpus) pinned_names.push_back("one_thread_on_cpu" + std::to_string(c));
  std::vector<Variant> variants;
  for (int block : blocks) {
    const size_t one = variants.size();
    auto variant = [&](const char* name, int threads, bool adaptive, bool balancing, bool step_runs = true,
                       int cpu = -1, bool run_gaps = true) {
      Variant v;
      v.step_runs = step_runs;
      v.run_gaps = run_gaps;
      v.cpu = cpu;
      v.one = one;
      v.name = name;
      v.block = block;
      v.threads = threads;
      v.adaptive = adaptive;
      v.balancing = balancing;
      variants.push_back(v);
    };
    variant("one_thread", 1, false, true);
    variant("two_threads_even_split", 2, false, false);
    variant("two_threads", 2, false, true);
    variant("two_threads_no_runs", 2, false, true, false);
    variant("two_threads_no_gaps", 2, false, true, true, -1, false);
    variant("two_threads_by_clock", 2, true, true);
    for (size_t c = 0; c < cpus.size() && cpus.size() > 1; ++c)
      variant(pinned_names[c].c_str(), 1, false, true, true, cpus[c]);
  }
  for (int r = 0; r < rounds; ++r) {
    for (Variant& v : variants) {
      pillar::World w(start);
      w.set_threads(v.threads, 1000, v.block);
      w.set_adaptive_step(v.adaptive);
      w.set_thread_balancing(v.balancing);
      w.set_step_runs(v.step_runs);
      if (!v.run_gaps) w.set_run_gaps(false);
      w.set_sleeping(sleeping);
      double ns = 0;
      bench::on_cpu(v.cpu, [&] {
        const auto t0 = std::chrono::steady_clock::now();
        w.advance(steps);
        ns = 1e9 * bench::seconds_since(t0) / double(steps) / double(n);
      });
      v.ns.push_back(ns);
      v.pooled_fraction = double(w.pooled_step_count()) / double(steps);
      v.blocked = w.force_sum_blocked();
      v.split.clear();
      for (int b : w.blocks_per_thread()) {
        if (!v.split.empty()) v.split += '/';
        v.split += std::to_string(b);
      }
      Variant& one = variants[v.one];
      if (one.x.empty()) one.x = w.x();
      for (int i = 0; i < n; ++i)
        v.max_dx_D = std::max(v.max_dx_D, std::abs(w.x()[i] - one.x[i]) / start.params.diameter_large_m);
      std::fprintf(stderr, "round %d %s, blocks of %d: %.2f ns per grain-step, %.0f %% of steps pooled\n", r + 1,
                   v.name, v.block, ns, 100 * v.pooled_fraction);
    }
  }
  std::printf("variant,block,n,steps,fastest_ns,median_ns,ratio_to_one_thread,ratio_to_first,pooled_fraction,"
              "blocked,blocks_per_thread,max_dx_D\n");
  auto fastest_of = [](const Variant& v) { return *std::min_element(v.ns.begin(), v.ns.end()); };
  const double first = fastest_of(variants[0]);
  for (const Variant& v : variants) {
    const double fastest = fastest_of(v), one_fastest = fastest_of(variants[v.one]);
    std::printf("%s,%d,%d,%ld,%.2f,%.2f,%.3f,%.3f,%.3f,%d,%s,%.3g\n", v.name, v.block, n, steps, fastest,
                median(v.ns), one_fastest / fastest, first / fastest, v.pooled_fraction, int(v.blocked),
                v.split.empty() ? "-" : v.split.c_str(), v.max_dx_D);
  }
  // Two threads can at best run at the sum of the CPUs' rates, each alone.
  for (const Variant& one : variants) {
    if (&one != &variants[one.one]) continue;  // once per block size
    double rate = 0;  // grain-steps per ns
    const Variant* two = nullptr;
    for (const Variant& v : variants) {
      if (v.one != one.one) continue;
      if (v.cpu >= 0) rate += 1.0 / fastest_of(v);
      if (!std::strcmp(v.name, "two_threads")) two = &v;
    }
    if (rate > 0 && two)
      std::fprintf(stderr, "blocks of %d: the CPUs alone add up to %.2f ns per grain-step; two_threads %.2f (%.0f %% of that)\n",
                   one.block, 1.0 / rate, fastest_of(*two), 100 / (rate * fastest_of(*two)));
  }
  return 0;
}
