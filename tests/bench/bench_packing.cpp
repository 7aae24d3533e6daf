// bench_packing: wall time of the jammed-packing generator (docs/model.md §2) for each N, with the
// trace of its minimisations on stderr. Prints CSV:
//   n,seed,threads,wall_s,minimisations,area_fraction,pressure_eps_per_D2,peak_mb,
//   packing_s,neighbour_p_eps_per_D2,neighbour_certified
// (packing_s: until the packing is known; wall_s adds the certification, if any.)
// Usage: bench_packing [--n 1000,4000,16000,64000] [--seed 1] [--threads T] [--save DIR] [--certify]
// --certify: also minimise the last jammed state to 1e-12 and check that it stays jammed.
// With --save the packings are written as DIR/packing_<n>_<seed>.h5, the cache bench_engine reads.
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <vector>

#include "bench_common.h"
#include "pillar/packing.h"

int main(int argc, char** argv) {
  bench::check_options(argc, argv, {"--n", "--seed", "--threads", "--save"}, {"--certify"});
  std::vector<int> sizes{1000, 4000, 16000, 64000};
  std::uint64_t seed = 1;
  int threads = 1;  // 0: all cores
  std::string save_dir;
  bool certify = false;
  for (int k = 1; k < argc; ++k) {
    if (!std::strcmp(argv[k], "--certify")) certify = true;
  }
  for (int k = 1; k + 1 < argc; k += 2) {
    if (!std::strcmp(argv[k], "--certify")) {
      --k;
      continue;
    }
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
  std::printf("n,seed,threads,wall_s,minimisations,area_fraction,pressure_eps_per_D2,peak_mb,"
              "packing_s,neighbour_p_eps_per_D2,neighbour_certified\n");
  for (int n : sizes) {
    pillar::PackingOptions opt;
    opt.n = n;
    opt.seed = seed;
    opt.threads = threads;
    opt.certify_jammed_neighbour = certify;
    const auto t0 = std::chrono::steady_clock::now();
    double packing_s = -1;
    const pillar::Packing p = pillar::generate_packing(
        opt, pillar::Params{}.diameter_large_m, [&](double f, const std::string& msg) {
          if (f > 0.955 && packing_s < 0) packing_s = bench::seconds_since(t0);
          std::fprintf(stderr, "N = %d, %7.1f s: %s\n", n, bench::seconds_since(t0), msg.c_str());
        });
    const double wall = bench::seconds_since(t0);
    std::printf("%d,%llu,%d,%.1f,%d,%.6f,%.2e,%.1f,%.1f,%.3e,%d\n", n, (unsigned long long)seed, threads, wall,
                p.minimisations, p.area_fraction, p.pressure_eps_per_D2, bench::peak_rss_mb(),
                packing_s < 0 ? wall : packing_s, p.jammed_neighbour_pressure_eps_per_D2,
                int(p.jammed_neighbour_certified));
    std::fflush(stdout);
    if (!save_dir.empty()) {
      std::filesystem::create_directories(save_dir);
      pillar::write_packing(save_dir + "/packing_" + std::to_string(n) + "_" + std::to_string(seed) + ".h5", p);
    }
  }
  return 0;
}
