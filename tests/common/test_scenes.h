// Scenes shared by tests and benchmarks: free grains for analytic checks, and small pillars.
#pragma once
#include <map>
#include <utility>
#include <vector>

#include "pillar/packing.h"
#include "pillar/params.h"
#include "pillar/world.h"

namespace scenes {

// Parameters for free grains on a frictionless plane without grain friction.
inline pillar::Params frictionless(int n) {
  pillar::Params p;
  p.n_grains = n;
  p.mu_substrate = 0.0;
  p.mu_grain = 0.0;
  return p;
}

// Grains at the given centres, all large unless `small` says otherwise; bars removed.
inline pillar::World free_grains(const pillar::Params& p, const std::vector<std::pair<double, double>>& centres,
                                 const std::vector<bool>& small = {}) {
  std::vector<double> x, y, r;
  std::vector<pillar::Species> sp;
  for (size_t k = 0; k < centres.size(); ++k) {
    const bool s = k < small.size() && small[k];
    x.push_back(centres[k].first);
    y.push_back(centres[k].second);
    r.push_back(0.5 * (s ? p.diameter_small_m : p.diameter_large_m));
    sp.push_back(s ? pillar::Species::Small : pillar::Species::Large);
  }
  pillar::World w(p, pillar::packing_from_grains(x, y, r, sp));
  w.remove_bars();
  return w;
}

// A generated pillar of n grains, cached per (n, seed) for the life of the test process.
inline const pillar::Packing& pillar_packing(int n, std::uint64_t seed) {
  static std::map<std::pair<int, std::uint64_t>, pillar::Packing> cache;
  auto key = std::make_pair(n, seed);
  auto it = cache.find(key);
  if (it == cache.end()) {
    pillar::PackingOptions opt;
    opt.n = n;
    opt.seed = seed;
    it = cache.emplace(key, pillar::generate_packing(opt, pillar::Params{}.diameter_large_m)).first;
  }
  return it->second;
}

// The study's parameters with a bar speed-up, so a test compresses in seconds.
inline pillar::Params fast_compression(int n, double speedup = 200) {
  pillar::Params p;
  p.n_grains = n;
  p.bar_speedup = speedup;
  return p;
}

}  // namespace scenes
