// The jammed initial packing and the pillar cut from it (docs/model.md §2).
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace pillar {

enum class Species : std::uint8_t { Large = 0, Small = 1 };

// A pillar ready to compress: grain centres and radii in SI, bars tangent to it.
struct Packing {
  int n = 0;
  std::uint64_t seed = 0;
  std::vector<double> x_m, y_m, radius_m;  // (N)
  std::vector<Species> species;            // (N)
  double width0_m = 0;     // W0 = Lambda, the periodic box width
  double height0_m = 0;    // H0 = top bar - bottom bar at the start (our choice, see README)
  double bar_bottom_y_m = 0;
  double bar_top_y_m = 0;
  // Statistics of the generator's end state, in the packing's own units (eps, D).
  double area_fraction = 0;
  double pressure_eps_per_D2 = 0;
  double box_expansion_resolution = 0;  // relative box step at the end of the search
  int minimisations = 0;
  // The last jammed state of the search, 1e-5 below the packing's box: its pressure at the
  // search tolerance, and, with PackingOptions::certify_jammed_neighbour, at energy_tolerance.
  double jammed_neighbour_pressure_eps_per_D2 = 0;
  bool jammed_neighbour_certified = false;
};

// The generator's range of N (a World also runs a given packing of fewer grains).
inline constexpr int kPackingMinGrains = 50;
inline constexpr int kPackingMaxGrains = 200000;
// Throws ParamError naming N (--n) and this range when a new packing of `n` grains cannot be made.
void check_packing_size(long long n);  // wide: a typed-in N is checked before it is narrowed

struct PackingOptions {
  int n = 1000;
  std::uint64_t seed = 1;
  double small_over_large = 0.75;       // d/D
  double initial_area_fraction = 0.90;  // docs/model.md §2.1
  double pressure_target = 1e-10;       // eps/D^2, docs/model.md §2.5
  double expansion_resolution = 1e-5;   // docs/model.md §2.5
  double energy_tolerance = 1e-12;      // relative change of energy per particle, §2.3
  int threads = 1;                      // 0: all cores; the packing does not depend on it
  // Also minimise the last jammed state to energy_tolerance and confirm that it stays jammed
  // (if it does not, the search goes on below it). Off by default: it changes nothing in the
  // packing and is the slowest minimisation of all (at N = 16000, 110 s on top of 23 s).
  bool certify_jammed_neighbour = false;
};

struct Params;
// The generator's options for a run's parameters (N, seed, d/D). d/D comes from two SI lengths
// and is the study's 3/4 only up to rounding (4.7625e-3 / 6.35e-3 = 0.7500000000000001); the
// packing follows the radii's last bit, so the ratio is rounded to 12 digits. The CLI, the app
// and the benchmarks (which use the default 0.75) then build the same packing from (N, seed).
PackingOptions packing_options_for(const Params& p);

// Progress callback: fraction in [0,1] (an estimate) and a short status line.
using ProgressFn = std::function<void(double fraction, const std::string& status)>;

// Asked often during the packing (every few dozen FIRE iterations, well under a second apart at
// N = 64000): true stops it with pillar::Cancelled. The progress callback alone comes only
// between minimisations, which at large N can be tens of seconds apart.
using CancelFn = std::function<bool()>;

// Generates the jammed packing in units of D (large diameter 1) and returns the pillar in SI
// (scaled by diameter_large_m). Deterministic in (options, diameter_large_m), and the same for
// every thread count.
Packing generate_packing(const PackingOptions& options, double diameter_large_m,
                         const ProgressFn& progress = {}, const CancelFn& cancelled = {});

}  // namespace pillar
