// bench_host: what the host lends this machine right now, to read next to any other benchmark's
// figures. On this shared VM the two vCPUs are, by turns, two cores, the two threads of one core,
// or threads whose core runs another guest's work too, and that moves two threads at N = 1000
// between about 1.2x and 1.9x one thread. For each sample, with every
// thread pinned to the first two CPUs the process may use ("cpu0" and "cpu1" below):
//   round_trip_ns   an empty hand-over from one to the other and back (a cache line each way);
//   roots_ms        eight independent chains of square roots, alone on each CPU, then on both at
//                   once (a core's two threads share its root unit: together ~2x alone);
//   stream_ms       a read-modify-write stream over 128 KB (in L2), alone on each, then together;
//   scatter_ms      pairs of indices into 16 KB, each pair's difference added to one value and
//                   taken from the other (the pair loop's force sums in miniature), alone on each;
//   branches_ms     a learned pattern of 4096 branches (the pair loop's test for touching: the
//                   predictor learns the list's outcomes from one step to the next), alone on each.
// Prints CSV, one row per sample:
//   sample,round_trip_ns,roots_alone_ms_cpu0,roots_alone_ms_cpu1,roots_together_ms,stream_alone_ms_cpu0,
//   stream_alone_ms_cpu1,stream_together_ms,together_over_alone,scatter_ms_cpu0,scatter_ms_cpu1,
//   branches_ms_cpu0,branches_ms_cpu1
// (together: the slower CPU's time; together_over_alone: roots together over the slower alone,
// about 1 on two cores, about 2 on one core's two threads). Needs two CPUs.
// Which columns follow the engine: scatter and branches. Timed right after stretches of the
// engine's step, they move with the step (correlations of about 0.7) while the roots, the stream
// and multiply-add chains barely move: the host's other work takes this core's loads, stores and
// branch predictor, not its arithmetic, and it changes within seconds. So read scatter and
// branches for the engine's phase (the lower, the faster), over several samples; the roots
// for the clock; round_trip for two threads' hand-overs.
// Usage: bench_host [--samples 5] [--pause-s 10]
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <thread>
#include <vector>

#include "bench_common.h"
#include "bench_cpus.h"

namespace {

// Eight chains, so that the root unit's throughput, not one root's latency, sets the pace.
double root_chains(long rounds) {
  double a[8];
  for (int k = 0; k < 8; ++k) a[k] = 1.0 + k;
  for (long i = 0; i < rounds; ++i)
    for (double& v : a) v = 0.5 * std::sqrt(v * v + 1.0) + 0.3;
  double sum = 0;
  for (double v : a) sum += v;
  return sum;
}

// A fixed pseudo-random sequence (a linear congruential step), so that every run times the same
// pattern.
std::uint32_t next_random(std::uint32_t& h) { return h = h * 1664525u + 1013904223u; }

// Pairs of random indices into 2048 values (16 KB, in L1): the dependent loads and the two
// read-modify-writes per pair, which the force sums do.
double index_scatter(int rounds) {
  std::vector<double> x(2048, 1.0), f(2048, 0.0);
  std::vector<int> index(8192);
  std::uint32_t h = 12345;
  for (int& k : index) k = int(next_random(h) >> 21);  // 0 .. 2047
  for (int r = 0; r < rounds; ++r)
    for (size_t k = 0; k < index.size(); k += 2) {
      const double d = x[size_t(index[k])] - x[size_t(index[k + 1])];
      f[size_t(index[k])] += d * 1e-9;
      f[size_t(index[k + 1])] -= d * 1e-9;
    }
  return f[5];
}

// A fixed random pattern of 4096 branches, run over and over: the predictor can learn it, if it
// has this core's tables to itself.
double learned_branches(int rounds) {
  std::vector<unsigned char> taken(4096);
  std::uint32_t h = 777;
  for (unsigned char& t : taken) t = next_random(h) >> 31;
  long sum = 0;
  for (int r = 0; r < rounds; ++r)
    for (int k = 0; k < 4096; ++k) {
      if (taken[size_t(k)]) sum += k;
      else sum ^= k;
    }
  return double(sum);
}

double l2_stream(long passes) {
  std::vector<double> v(16384, 1.0);  // 128 KB
  double sum = 0;
  for (long p = 0; p < passes; ++p) {
    for (double& x : v) x = x * 1.0000001 + 0.5;
    sum += v[size_t(p) % v.size()];
  }
  return sum;
}

template <class F>
double ms_on(int cpu, F work) {
  double ms = 0;
  bench::on_cpu(cpu, [&] {
    const auto t0 = std::chrono::steady_clock::now();
    volatile double keep = work();
    (void)keep;
    ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  });
  return ms;
}

// The slower of the two CPUs running `work` at the same time.
template <class F>
double ms_together(int cpu_a, int cpu_b, F work) {
  double other = 0;
  std::thread t([&] { other = ms_on(cpu_b, work); });
  const double mine = ms_on(cpu_a, work);
  t.join();
  return std::max(mine, other);
}

double round_trip_ns(int cpu_a, int cpu_b) {
  alignas(64) static std::atomic<long> ping{0};
  alignas(64) static std::atomic<long> pong{0};
  const long trips = 100000, base = ping.load();
  std::thread t([&] {
    bench::on_cpu(cpu_b, [&] {
      for (long i = base + 1; i <= base + trips; ++i) {
        while (ping.load(std::memory_order_acquire) != i) {
        }
        pong.store(i, std::memory_order_release);
      }
    });
  });
  double ns = 0;
  bench::on_cpu(cpu_a, [&] {
    const auto t0 = std::chrono::steady_clock::now();
    for (long i = base + 1; i <= base + trips; ++i) {
      ping.store(i, std::memory_order_release);
      while (pong.load(std::memory_order_acquire) != i) {
      }
    }
    ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / trips;
  });
  t.join();
  return ns;
}

}  // namespace

int main(int argc, char** argv) {
  bench::check_options(argc, argv, {"--samples", "--pause-s"});
  int samples = 5;
  double pause_s = 10;
  for (int k = 1; k + 1 < argc; k += 2) {
    if (!std::strcmp(argv[k], "--samples")) samples = std::atoi(argv[k + 1]);
    else if (!std::strcmp(argv[k], "--pause-s")) pause_s = std::atof(argv[k + 1]);
  }
  const std::vector<int> cpus = bench::allowed_cpus();
  if (cpus.size() < 2) {
    std::fprintf(stderr, "bench_host: needs two CPUs, this process may use %zu\n", cpus.size());
    return 2;
  }
  const int a = cpus[0], b = cpus[1];
  if (samples < 1 || !(pause_s >= 0)) {
    std::fprintf(stderr, "bench_host: --samples must be at least 1 and --pause-s at least 0\n");
    return 2;
  }
  auto roots = [] { return root_chains(4000000); };
  auto stream = [] { return l2_stream(4000); };
  auto scatter = [] { return index_scatter(6000); };
  auto branches = [] { return learned_branches(8000); };
  std::printf("sample,round_trip_ns,roots_alone_ms_cpu0,roots_alone_ms_cpu1,roots_together_ms,"
              "stream_alone_ms_cpu0,stream_alone_ms_cpu1,stream_together_ms,together_over_alone,"
              "scatter_ms_cpu0,scatter_ms_cpu1,branches_ms_cpu0,branches_ms_cpu1\n");
  for (int s = 1; s <= samples; ++s) {
    const double trip = round_trip_ns(a, b);
    const double r0 = ms_on(a, roots), r1 = ms_on(b, roots), r2 = ms_together(a, b, roots);
    const double m0 = ms_on(a, stream), m1 = ms_on(b, stream), m2 = ms_together(a, b, stream);
    const double s0 = ms_on(a, scatter), s1 = ms_on(b, scatter);
    const double b0 = ms_on(a, branches), b1 = ms_on(b, branches);
    std::printf("%d,%.1f,%.1f,%.1f,%.1f,%.1f,%.1f,%.1f,%.2f,%.1f,%.1f,%.1f,%.1f\n", s, trip, r0, r1, r2, m0, m1, m2,
                r2 / std::max(r0, r1), s0, s1, b0, b1);
    std::fflush(stdout);
    if (s < samples) std::this_thread::sleep_for(std::chrono::duration<double>(pause_s));
  }
}
