// Helpers shared by the benchmark programs: packings cached on disk, peak memory, timing.
#pragma once
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <initializer_list>
#include <string_view>
#include <filesystem>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "pillar/packing.h"
#include "pillar/params.h"
#include "pillar/run_plan.h"
#include "pillar/trajectory.h"
#include "pillar/world.h"

namespace bench {

// The command line of a benchmark program, checked before anything runs: without it a
// misspelt option, or --help, was ignored and the default benchmark ran for minutes (the
// study's protocol, in bench_work_precision's case). --help or -h prints the options and exits
// 0; an option not among them, or one of `with_value` without its value, says what is wrong,
// prints them, and exits 2. What each option does is told at the top of the program's source.
inline void check_options(int argc, char** argv, std::initializer_list<std::string_view> with_value,
                          std::initializer_list<std::string_view> flags = {}) {
  const std::string name = std::filesystem::path(argv[0]).filename().string();
  auto usage = [&](std::FILE* to) {
    if (with_value.size() == 0 && flags.size() == 0) {
      std::fprintf(to, "usage: %s (no options; what it measures is told at the top of tests/bench/%s.cpp)\n",
                   name.c_str(), name.c_str());
      return;
    }
    std::fprintf(to, "usage: %s [option value]...", name.c_str());
    for (std::string_view f : flags) std::fprintf(to, " [%.*s]", int(f.size()), f.data());
    std::fprintf(to, "\noptions with a value:");
    for (std::string_view o : with_value) std::fprintf(to, " %.*s", int(o.size()), o.data());
    std::fprintf(to, "\n(each is described at the top of tests/bench/%s.cpp)\n", name.c_str());
  };
  auto listed = [](std::initializer_list<std::string_view> list, std::string_view a) {
    return std::find(list.begin(), list.end(), a) != list.end();
  };
  for (int k = 1; k < argc; ++k) {
    const std::string_view a = argv[k];
    if (a == "--help" || a == "-h") {
      usage(stdout);
      std::exit(0);
    }
    if (listed(flags, a)) continue;
    if (listed(with_value, a) && k + 1 < argc) {
      ++k;
      continue;
    }
    std::fprintf(stderr, listed(with_value, a) ? "%s: %s needs a value\n" : "%s: unknown option %s\n",
                 name.c_str(), argv[k]);
    usage(stderr);
    std::exit(2);
  }
}

// Generates the pillar of (n, seed) once and keeps it in `dir` for later runs. quick: stop the
// search at p = 1e-4 eps/D^2 with looser minimisations (resolution 1e-3, tolerance 1e-7): a
// pillar barely above jamming instead of at it, a faster stand-in for timing the largest sizes
// (the full protocol takes minutes at N = 64000); files are named packing_quick_*.
inline pillar::Packing cached_packing(int n, std::uint64_t seed, const std::string& dir, bool quick = false) {
  std::filesystem::create_directories(dir);
  const std::string file = dir + (quick ? "/packing_quick_" : "/packing_") + std::to_string(n) + "_" +
                           std::to_string(seed) + ".h5";
  if (std::filesystem::exists(file)) return pillar::read_packing(file);
  pillar::PackingOptions opt;
  opt.n = n;
  opt.seed = seed;
  if (quick) {
    opt.pressure_target = 1e-4;
    opt.expansion_resolution = 1e-3;
    opt.energy_tolerance = 1e-7;
  }
  std::fprintf(stderr, "generating the N = %d packing (cached in %s)...\n", n, file.c_str());
  pillar::Packing p = pillar::generate_packing(opt, pillar::Params{}.diameter_large_m);
  pillar::write_packing(file, p);
  return p;
}

// A memory figure of this process (MiB) from /proc/self/status, e.g. "VmHWM:", the peak
// resident memory so far.
inline double proc_status_mb(const std::string& field) {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == field) {
      double kb = 0;
      status >> kb;
      return kb / 1024.0;
    }
  }
  return -1;
}
inline double peak_rss_mb() { return proc_status_mb("VmHWM:"); }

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

// The state s with the bar at speed-up S from now on, the bar where it is: the bar's position is
// computed from the step count and its speed, so its start moves with the speed.
inline pillar::WorldState at_bar_speedup(pillar::WorldState s, double speedup) {
  const double travelled_m = s.params.bar_velocity_m_per_s() * s.params.dt_s * double(s.step);
  s.params.bar_speedup = speedup;
  s.bar_top_y0_m += s.params.bar_velocity_m_per_s() * s.params.dt_s * double(s.step) - travelled_m;
  return s;
}

// The state the engine benchmarks time: the pillar compressed past yield (strain 0.02) with a
// bar speed-up of 1000, then set to the study's bar speed (S = 1) with the bar where it is.
// p: the model parameters (N, skin, lever arm); its speed-up is overridden.
inline pillar::WorldState plastic_flow_state(const pillar::Packing& packing, pillar::Params p) {
  p.bar_speedup = 1000;
  pillar::World world(p, packing);
  const auto t0 = std::chrono::steady_clock::now();
  world.advance(pillar::RunPlan::steps_for_strain(p, world.height0_m(), 0.02));
  std::fprintf(stderr, "N = %d: compressed to strain %.4f in %.1f s\n", p.n_grains, world.strain(),
               seconds_since(t0));
  return at_bar_speedup(world.state(), 1);
}

// Of the grain-grain pairs in touch in s, the fraction whose two grains are both at rest (v = 0
// and omega = 0): such a contact costs the law far less than a sliding one, so this fraction says
// how much of a timed window was flow.
inline double touching_pairs_at_rest(const pillar::WorldState& s) {
  auto at_rest = [&](int i) {
    return s.vx_m_per_s[i] == 0.0 && s.vy_m_per_s[i] == 0.0 && s.omega_rad_per_s[i] == 0.0;
  };
  long touching = 0, resting = 0;
  for (const pillar::ContactRecord& c : s.contacts) {
    const double dx = s.x_m[c.i] - s.x_m[c.j], dy = s.y_m[c.i] - s.y_m[c.j];
    const double reach = s.radius_m[c.i] + s.radius_m[c.j];
    if (dx * dx + dy * dy >= reach * reach) continue;
    ++touching;
    resting += at_rest(c.i) && at_rest(c.j);
  }
  return touching ? double(resting) / double(touching) : 0.0;
}

}  // namespace bench
