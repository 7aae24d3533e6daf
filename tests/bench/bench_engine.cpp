// bench_engine: cost of the plain engine step (one thread, no sleeping) in plastic flow.
// For each N it loads or generates the pillar, compresses it past yield (strain 0.02) with a
// bar speed-up of 1000, then times steps at the study's dt with the bar still at S = 1000, so
// that every size is in plastic flow while it is timed. Prints CSV:
//   n,ns_per_grain_step,contacts_per_grain,peak_mb
// peak_mb is the process's peak resident memory after that N (packing generation included).
// Usage: bench_engine [--n 1000,4000,16000] [--steps 3000] [--packings DIR] [--skin D] [--threads 1,2]
//                     [--lever radius] [--lammps-data DIR] [--quick-packing-from N] [--clock cpu] [--states DIR]
//                     [--simd sse2] [--timed-speedup S]
// --timed-speedup S: the bar's speed-up while timing (default 1000, the compression's). At the
// study's v_c (S = 1) the small pillars stop: the bar at v_c falls behind the grains' relaxation,
// and at N = 1000 every contact is at rest in the timed window, which is cheap, while the tall
// ones still flow. stderr reports the fraction of touching pairs at rest after the window.
// --quick-packing-from N: from N grains on, time a pillar stopped just above jamming (see
// bench::cached_packing), a faster stand-in for the full packing at the largest sizes.
// --lever radius uses LAMMPS's lever arm (gran/hooke/history); --lammps-data writes the state the
// timing starts from as DIR/pillar_<n>.data for LAMMPS (tests/bench/lammps/in.pillar), so that
// tests/bench/lammps/compare.sh times both codes on the same pillar in one run.
// --repeat K: time every (N, threads) K times, in rounds that visit each N in turn so that all
// sizes see the same load on this shared machine; a row gives the fastest round (the least
// disturbed) and adds the columns median_ns and ratio_to_first_n (fastest over the first N's
// fastest, the figure for "cost linear in N").
// --states DIR: keep each compressed pillar as DIR/flow_<n>.h5 and time from it when it is there,
// so that two builds are timed on the same state (a change of rounding makes the compression
// end elsewhere) and the compression runs once.
// --simd sse2: keep the step to its SSE2 lanes on a CPU with AVX2 (same bits), to measure them.
// --clock cpu: time by the thread's CPU time instead of the wall clock, so that a host busy with
// other work (time slices lost to it) does not count; one thread only.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <time.h>
#include <vector>

#include "bench_common.h"
#include "lammps_data.h"

int main(int argc, char** argv) {
  bench::check_options(argc, argv, {"--n", "--steps", "--packings", "--threads", "--skin", "--lever", "--quick-packing-from",
                                    "--repeat", "--simd", "--timed-speedup", "--states", "--clock", "--lammps-data"});
  std::vector<int> sizes{1000, 4000, 16000};
  long timed_steps = 3000;
  std::string dir = "bench-packings";
  double skin_D = pillar::Params{}.skin_over_D;
  std::vector<int> thread_counts{1};
  bool radius_lever = false;
  std::string lammps_dir;
  int quick_from = 1 << 30;
  int repeat = 1;
  bool cpu_clock = false;
  std::string states_dir;
  bool wide_simd = true;
  double timed_speedup = 1000;
  for (int k = 1; k + 1 < argc; k += 2) {
    if (!std::strcmp(argv[k], "--n")) {
      sizes = bench::int_list(argv[k + 1]);
    } else if (!std::strcmp(argv[k], "--steps")) {
      timed_steps = std::atol(argv[k + 1]);
    } else if (!std::strcmp(argv[k], "--packings")) {
      dir = argv[k + 1];
    } else if (!std::strcmp(argv[k], "--threads")) {
      thread_counts = bench::int_list(argv[k + 1]);
    } else if (!std::strcmp(argv[k], "--skin")) {
      skin_D = std::atof(argv[k + 1]);
    } else if (!std::strcmp(argv[k], "--lever")) {
      radius_lever = !std::strcmp(argv[k + 1], "radius");
    } else if (!std::strcmp(argv[k], "--quick-packing-from")) {
      quick_from = std::atoi(argv[k + 1]);
    } else if (!std::strcmp(argv[k], "--repeat")) {
      repeat = std::max(1, std::atoi(argv[k + 1]));
    } else if (!std::strcmp(argv[k], "--simd")) {
      wide_simd = std::strcmp(argv[k + 1], "sse2") != 0;
    } else if (!std::strcmp(argv[k], "--timed-speedup")) {
      timed_speedup = std::atof(argv[k + 1]);
    } else if (!std::strcmp(argv[k], "--states")) {
      states_dir = argv[k + 1];
    } else if (!std::strcmp(argv[k], "--clock")) {
      cpu_clock = !std::strcmp(argv[k + 1], "cpu");
    } else if (!std::strcmp(argv[k], "--lammps-data")) {
      lammps_dir = argv[k + 1];
    }
  }
  if (cpu_clock && (thread_counts.size() > 1 || thread_counts[0] != 1)) {
    std::fprintf(stderr, "--clock cpu times one thread: it cannot be used with --threads\n");
    return 2;
  }
  auto now_s = [cpu_clock] {
    timespec ts;
    clock_gettime(cpu_clock ? CLOCK_THREAD_CPUTIME_ID : CLOCK_MONOTONIC, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
  };
  // With --threads the rows also give the thread count and the largest difference in x (in D)
  // from the first count's run after the same steps: threads must not change the trajectory.
  const bool with_threads_column = thread_counts.size() > 1 || thread_counts[0] != 1;
  std::printf("n,ns_per_grain_step,contacts_per_grain,peak_mb%s%s\n",
              with_threads_column ? ",threads,max_dx_vs_first_D" : "",
              repeat > 1 ? ",median_ns,ratio_to_first_n" : "");
  // Every pillar is compressed first, then timed (in rounds when --repeat).
  std::vector<pillar::WorldState> flows;
  std::vector<double> peak_after_setup;
  for (int n : sizes) {
    const bool quick = n >= quick_from;
    if (quick) std::fprintf(stderr, "N = %d: a quick packing (p = 1e-4 eps/D^2, just above jamming)\n", n);
    const pillar::Packing packing = bench::cached_packing(n, 1, dir, quick);
    pillar::Params p;
    p.n_grains = n;
    p.skin_over_D = skin_D;
    if (radius_lever) p.lever_arm = pillar::LeverArm::Radius;
    const std::string kept = states_dir.empty() ? "" : states_dir + "/flow_" + std::to_string(n) + ".h5";
    pillar::WorldState s;
    if (!kept.empty() && std::filesystem::exists(kept)) {
      pillar::TrajectoryReader in(kept);
      s = in.state(in.frame_count() - 1);
      s.params.skin_over_D = skin_D;  // the state's own skin otherwise: --skin applies to kept states too
      std::fprintf(stderr, "N = %d: the compressed pillar from %s\n", n, kept.c_str());
    } else {
      s = bench::plastic_flow_state(packing, p);
      if (!kept.empty()) {
        std::filesystem::create_directories(states_dir);
        const pillar::World w(s);
        pillar::TrajectoryWriter out(kept, w);
        out.write_frame(w);
      }
    }
    if (!lammps_dir.empty()) bench::write_lammps_data(lammps_dir + "/pillar_" + std::to_string(n) + ".data", s);
    flows.push_back(bench::at_bar_speedup(std::move(s), timed_speedup));
    peak_after_setup.push_back(bench::peak_rss_mb());
  }
  struct Timing {
    std::vector<double> ns;  // one per round
    double contacts_per_grain = 0, max_dx_D = 0;
    int threads = 1;
  };
  std::vector<std::vector<Timing>> timings(sizes.size(), std::vector<Timing>(thread_counts.size()));
  for (int round = 0; round < repeat; ++round) {
    for (size_t a = 0; a < sizes.size(); ++a) {
      const int n = sizes[a];
      std::vector<double> x_reference;  // final positions of the first thread count
      for (size_t b = 0; b < thread_counts.size(); ++b) {
        pillar::World flow(flows[a]);
        flow.set_threads(thread_counts[b]);
        flow.set_adaptive_step(false);  // the count asked for serves every step (bench_threads: by the clock)
        flow.set_sleeping(false);  // the plain step: every grain every step
        flow.set_wide_simd(wide_simd);
        flow.advance(200);  // warm-up
        const double t0 = now_s();
        flow.advance(timed_steps);
        const double seconds = now_s() - t0;
        Timing& t = timings[a][b];
        t.ns.push_back(1e9 * seconds / (double(timed_steps) * n));
        t.contacts_per_grain = double(flow.contact_count()) / n;
        t.threads = flow.threads();
        if (round > 0) continue;
        // The engine's own memory: the capacities of its arrays (grains, pair list, scratch).
        std::fprintf(stderr, "N = %d: the engine holds %.0f bytes per grain\n", n,
                     double(flow.memory_bytes()) / n);
        const pillar::StepProfile& pr = flow.profile();
        const double per = 1e9 / (double(timed_steps + 200) * n);
        std::fprintf(stderr, "N = %d, %d thread(s), stages (ns/grain-step): contacts %.2f, kick+drift %.2f, substrate+kick %.2f, neighbours %.2f (%ld rebuilds), %.2f listed pairs per grain\n",
                     n, flow.threads(), pr.contacts_s * per, pr.integrate_s * per, pr.substrate_s * per, pr.neighbour_s * per,
                     pr.rebuilds, double(flow.pair_list_size()) / n);
        std::fprintf(stderr, "N = %d: bar at S = %g, after the timed steps %.3f of the touching pairs are at rest\n", n,
                     timed_speedup, bench::touching_pairs_at_rest(flow.state()));
        // The accuracy cost of threads: none, if the positions equal the first count's bit for bit.
        if (x_reference.empty()) x_reference = flow.x();
        for (int i = 0; i < n; ++i) t.max_dx_D = std::max(t.max_dx_D, std::abs(flow.x()[i] - x_reference[i]));
        t.max_dx_D /= flows[a].params.diameter_large_m;
      }
    }
    if (repeat > 1) std::fprintf(stderr, "round %d of %d done\n", round + 1, repeat);
  }
  const double first_fastest = *std::min_element(timings[0][0].ns.begin(), timings[0][0].ns.end());
  for (size_t a = 0; a < sizes.size(); ++a) {
    for (size_t b = 0; b < thread_counts.size(); ++b) {
      Timing& t = timings[a][b];
      std::vector<double> sorted = t.ns;
      std::sort(sorted.begin(), sorted.end());
      std::printf("%d,%.2f,%.3f,%.1f", sizes[a], sorted.front(), t.contacts_per_grain, peak_after_setup[a]);
      if (with_threads_column) std::printf(",%d,%.3g", t.threads, t.max_dx_D);
      if (repeat > 1) std::printf(",%.2f,%.3f", sorted[sorted.size() / 2], sorted.front() / first_fastest);
      std::printf("\n");
    }
  }
  return 0;
}
