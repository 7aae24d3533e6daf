// Helpers shared by the benchmark programs: packings cached on disk, peak memory, timing.
#pragma once
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "pillar/packing.h"
#include "pillar/params.h"
#include "pillar/trajectory.h"

namespace bench {

// Generates the pillar of (n, seed) once and keeps it in `dir` for later runs.
inline pillar::Packing cached_packing(int n, std::uint64_t seed, const std::string& dir) {
  std::filesystem::create_directories(dir);
  const std::string file = dir + "/packing_" + std::to_string(n) + "_" + std::to_string(seed) + ".h5";
  if (std::filesystem::exists(file)) return pillar::read_packing(file);
  pillar::PackingOptions opt;
  opt.n = n;
  opt.seed = seed;
  std::fprintf(stderr, "generating the N = %d packing (cached in %s)...\n", n, file.c_str());
  pillar::Packing p = pillar::generate_packing(opt, pillar::Params{}.diameter_large_m);
  pillar::write_packing(file, p);
  return p;
}

// Peak resident memory of this process so far (MiB), from /proc.
inline double peak_rss_mb() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == "VmHWM:") {
      double kb = 0;
      status >> kb;
      return kb / 1024.0;
    }
  }
  return -1;
}

// "1000,4000,16000" -> {1000, 4000, 16000}: the list options of the benchmarks.
inline std::vector<int> int_list(const char* text) {
  std::vector<int> out;
  std::stringstream s(text);
  for (std::string item; std::getline(s, item, ',');) out.push_back(std::atoi(item.c_str()));
  return out;
}

// "1e-5,2e-5" -> {1e-5, 2e-5}.
inline std::vector<double> double_list(const char* text) {
  std::vector<double> out;
  std::stringstream s(text);
  for (std::string item; std::getline(s, item, ',');) out.push_back(std::atof(item.c_str()));
  return out;
}

inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace bench
