// bench_layout: what each data-layout and neighbour-list choice of the step is worth, as a
// ratio against the step as built, measured in one run. The state is bench_engine's (plastic
// flow at the study's dt with the bar at S = 1000, or --timed-speedup; one thread, no
// sleeping). Variants:
//   built          grains in the packing's serpentine rows (spatial order), skin 0.1 D
//   shuffled       the same state with the grains in random order: what spatial sorting buys
//   skin=<s>       another Verlet skin (in D): rebuilds against list length
//   blocked        the blocked force sum (the threaded path) on one thread, at any N
//   bands<h>       the grains in bands of h rows (one D each), each band column by column
//                  (columns one D wide, up one column and down the next, and the bands left to
//                  right and back in turn): a grain's neighbours are within about 2 h places of
//                  it, not a row of the pillar (about sqrt(N/2) places) as in the rows
//   tiled<K>       K copies of the state side by side, 5 D apart (K N grains, copy after
//                  copy; --tiles, default 16): the same physics in K times the memory. Against
//                  the real K N pillar it separates what cache size costs from what the bigger
//                  pillar's state costs (more contacts, more of them sliding) in "cost linear
//                  in N".
// Every variant gives the same trajectory statistics; skin and blocked give the same bits
// (tst_determinism). Rounds visit every variant in turn, and a row gives the fastest round.
// Prints CSV: n,variant,ns_per_grain_step,ratio_to_built,listed_pairs_per_grain,rebuilds
// Usage: bench_layout [--n 1000,16000] [--steps 3000] [--repeat 5] [--packings DIR] [--tiles 16,64]
//                     [--bands 4,8] [--timed-speedup S]
#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "bench_common.h"

namespace {

// The state with its grains renumbered: new grain k is old grain order[k].
pillar::WorldState renumbered(const pillar::WorldState& s, const std::vector<int>& order) {
  pillar::WorldState out = s;
  const int n = int(order.size());
  std::vector<int> new_index(n);
  for (int k = 0; k < n; ++k) new_index[order[k]] = k;
  auto permute = [&](auto& dst, const auto& src) {
    for (int k = 0; k < n; ++k) dst[k] = src[order[k]];
  };
  permute(out.x_m, s.x_m);
  permute(out.y_m, s.y_m);
  permute(out.vx_m_per_s, s.vx_m_per_s);
  permute(out.vy_m_per_s, s.vy_m_per_s);
  permute(out.omega_rad_per_s, s.omega_rad_per_s);
  permute(out.fx_N, s.fx_N);
  permute(out.fy_N, s.fy_N);
  permute(out.torque_N_m, s.torque_N_m);
  permute(out.radius_m, s.radius_m);
  permute(out.species, s.species);
  permute(out.id, s.id);
  permute(out.ut_top_m, s.ut_top_m);
  permute(out.ut_bottom_m, s.ut_bottom_m);
  for (pillar::ContactRecord& c : out.contacts) {
    c.i = new_index[c.i];
    c.j = new_index[c.j];
    if (c.i > c.j) {  // the pair seen from its other grain: u changes sign
      std::swap(c.i, c.j);
      c.ut_x = -c.ut_x;
      c.ut_y = -c.ut_y;
    }
    c.ut_signed_m = NAN;  // derived again from u and the positions
  }
  return out;
}

// `copies` copies of the state side by side, `gap_m` apart, numbered copy after copy.
pillar::WorldState tiled(const pillar::WorldState& s, int copies, double gap_m) {
  pillar::WorldState out = s;
  const int n = int(s.x_m.size());
  const double xmin = *std::min_element(s.x_m.begin(), s.x_m.end());
  const double xmax = *std::max_element(s.x_m.begin(), s.x_m.end());
  const double shift = xmax - xmin + 2 * *std::max_element(s.radius_m.begin(), s.radius_m.end()) + gap_m;
  out.params.n_grains = copies * n;
  out.contacts.clear();
  for (int k = 1; k <= copies; ++k) {
    auto append = [&](auto& dst, const auto& src) {
      if (k > 1) dst.insert(dst.end(), src.begin(), src.end());
    };
    if (k > 1) {
      for (double x : s.x_m) out.x_m.push_back(x + (k - 1) * shift);
      for (int id : s.id) out.id.push_back(id + (k - 1) * n);
    }
    append(out.y_m, s.y_m);
    append(out.vx_m_per_s, s.vx_m_per_s);
    append(out.vy_m_per_s, s.vy_m_per_s);
    append(out.omega_rad_per_s, s.omega_rad_per_s);
    append(out.fx_N, s.fx_N);
    append(out.fy_N, s.fy_N);
    append(out.torque_N_m, s.torque_N_m);
    append(out.radius_m, s.radius_m);
    append(out.species, s.species);
    append(out.ut_top_m, s.ut_top_m);
    append(out.ut_bottom_m, s.ut_bottom_m);
    for (pillar::ContactRecord c : s.contacts) {
      c.i += (k - 1) * n;
      c.j += (k - 1) * n;
      out.contacts.push_back(c);
    }
  }
  out.bar_force_N = copies * s.bar_force_N;
  out.bar_work_J = copies * s.bar_work_J;
  return out;
}

struct Variant {
  std::string name;
  pillar::WorldState state;
  bool blocked = false;
};

}  // namespace

// The order of bands of `rows` rows (y in D), each band column by column with serpentine turns.
std::vector<int> band_order(const pillar::WorldState& s, int rows) {
  const int n = int(s.x_m.size());
  const double d = s.params.diameter_large_m;
  auto band = [&](int i) { return long(std::floor(s.y_m[i] / d / rows)); };
  auto column = [&](int i) {
    const long c = long(std::floor(s.x_m[i] / d));
    return band(i) % 2 == 0 ? c : -c;
  };
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    if (band(a) != band(b)) return band(a) < band(b);
    if (column(a) != column(b)) return column(a) < column(b);
    return (column(a) % 2 == 0) ? s.y_m[a] < s.y_m[b] : s.y_m[a] > s.y_m[b];
  });
  return order;
}

int main(int argc, char** argv) {
  bench::check_options(argc, argv, {"--n", "--steps", "--repeat", "--packings", "--tiles", "--bands", "--timed-speedup"});
  std::vector<int> sizes{1000, 16000};
  long timed_steps = 3000;
  int repeat = 5;
  std::string dir = "bench-packings";
  std::vector<int> tiles{16};
  std::vector<int> bands{4, 8};
  double timed_speedup = 1000;
  for (int k = 1; k + 1 < argc; k += 2) {
    if (!std::strcmp(argv[k], "--n")) sizes = bench::int_list(argv[k + 1]);
    else if (!std::strcmp(argv[k], "--steps")) timed_steps = std::atol(argv[k + 1]);
    else if (!std::strcmp(argv[k], "--repeat")) repeat = std::max(1, std::atoi(argv[k + 1]));
    else if (!std::strcmp(argv[k], "--packings")) dir = argv[k + 1];
    else if (!std::strcmp(argv[k], "--tiles")) tiles = bench::int_list(argv[k + 1]);
    else if (!std::strcmp(argv[k], "--bands")) bands = bench::int_list(argv[k + 1]);
    else if (!std::strcmp(argv[k], "--timed-speedup")) timed_speedup = std::atof(argv[k + 1]);
  }
  std::printf("n,variant,ns_per_grain_step,ratio_to_built,listed_pairs_per_grain,rebuilds\n");
  for (int n : sizes) {
    pillar::Params p;
    p.n_grains = n;
    const pillar::WorldState built =
        bench::at_bar_speedup(bench::plastic_flow_state(bench::cached_packing(n, 1, dir), p), timed_speedup);
    std::vector<Variant> variants;
    variants.push_back({"built", built});
    std::vector<int> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), std::mt19937_64(1));
    variants.push_back({"shuffled", renumbered(built, order)});
    for (double skin : {0.05, 0.2, 0.4}) {
      Variant v{"skin=" + std::to_string(skin).substr(0, 4), built};
      v.state.params.skin_over_D = skin;
      variants.push_back(v);
    }
    variants.push_back({"blocked", built, true});
    for (int rows : bands) variants.push_back({"bands" + std::to_string(rows), renumbered(built, band_order(built, rows))});
    for (int copies : tiles)
      if (copies > 1) variants.push_back({"tiled" + std::to_string(copies), tiled(built, copies, 5 * p.diameter_large_m)});
    std::vector<std::vector<double>> ns(variants.size());
    std::vector<double> pairs_per_grain(variants.size());
    std::vector<long> rebuilds(variants.size());
    for (int round = 0; round < repeat; ++round) {
      for (size_t v = 0; v < variants.size(); ++v) {
        pillar::World flow(variants[v].state);
        const int grains = int(variants[v].state.x_m.size());
        // The blocked sum from N = 0 on, in blocks of 1/4 of the grains (as at N = 16000).
        if (variants[v].blocked) flow.set_threads(1, 0, std::max(16, n / 4));
        else flow.set_threads(1);
        flow.set_sleeping(false);
        flow.advance(200);  // warm-up
        const auto t0 = std::chrono::steady_clock::now();
        flow.advance(timed_steps);
        ns[v].push_back(1e9 * bench::seconds_since(t0) / (double(timed_steps) * grains));
        pairs_per_grain[v] = double(flow.pair_list_size()) / grains;
        rebuilds[v] = flow.profile().rebuilds;
      }
    }
    const double built_fastest = *std::min_element(ns[0].begin(), ns[0].end());
    for (size_t v = 0; v < variants.size(); ++v) {
      const double fastest = *std::min_element(ns[v].begin(), ns[v].end());
      std::printf("%d,%s,%.2f,%.3f,%.2f,%ld\n", n, variants[v].name.c_str(), fastest,
                  fastest / built_fastest, pairs_per_grain[v], rebuilds[v]);
    }
    std::fflush(stdout);
  }
  return 0;
}
