// bench_packing: wall time of the jammed-packing generator (model.md §2) for each N, with the
// trace of its minimisations on stderr. Prints CSV:
//   n,seed,threads,wall_s,minimisations,area_fraction,pressure_eps_per_D2,peak_mb
// Usage: bench_packing [--n 1000,4000,16000,64000] [--seed 1] [--threads T] [--save DIR]
// With --save the packings are written as DIR/packing_<n>_<seed>.h5, the cache bench_engine reads.
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <vector>

#include "bench_common.h"
#include "pillar/packing.h"

int main(int argc, char** argv) {
  std::vector<int> sizes{1000, 4000, 16000, 64000};
  std::uint64_t seed = 1;
  int threads = 1;  // 0: all cores
  std::string save_dir;
  for (int k = 1; k + 1 < argc; k += 2) {
    if (!std::strcmp(argv[k], "--n")) {
      sizes = bench::int_list(argv[k + 1]);
    } else if (!std::strcmp(argv[k], "--seed")) {
      seed = std::strtoull(argv[k + 1], nullptr, 10);
    } else if (!std::strcmp(argv[k], "--save")) {
      save_dir = argv[k + 1];
    } else if (!std::strcmp(argv[k], "--threads")) {
      threads = std::atoi(argv[k + 1]);
    }
  }
  std::printf("n,seed,threads,wall_s,minimisations,area_fraction,pressure_eps_per_D2,peak_mb\n");
  for (int n : sizes) {
    pillar::PackingOptions opt;
    opt.n = n;
    opt.seed = seed;
    opt.threads = threads;
    const auto t0 = std::chrono::steady_clock::now();
    const pillar::Packing p = pillar::generate_packing(
        opt, pillar::Params{}.diameter_large_m, [&](double, const std::string& msg) {
          std::fprintf(stderr, "N = %d, %7.1f s: %s\n", n, bench::seconds_since(t0), msg.c_str());
        });
    const double wall = bench::seconds_since(t0);
    std::printf("%d,%llu,%d,%.1f,%d,%.6f,%.2e,%.1f\n", n, (unsigned long long)seed, threads, wall,
                p.minimisations, p.area_fraction, p.pressure_eps_per_D2, bench::peak_rss_mb());
    std::fflush(stdout);
    if (!save_dir.empty()) {
      std::filesystem::create_directories(save_dir);
      pillar::write_packing(save_dir + "/packing_" + std::to_string(n) + "_" + std::to_string(seed) + ".h5", p);
    }
  }
  return 0;
}
