// The O'Hern protocol (docs/model.md §2) with the coarse-to-fine expansion search (our choice,
// allowed by §2.5): expansions guided by the pressure's linear vanishing at jamming, each aiming
// a quarter of the way to it, then bisection of the box size until a jammed state (p > target)
// and an unjammed one (p <= target) are at most `expansion_resolution` apart. The unjammed one,
// minimised to the study's tolerance, is the packing: the first state with p below the target,
// as the 1e-5 stepping would find it.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <sstream>

#include "packing_system.h"
#include "pillar/errors.h"
#include "pillar/packing.h"
#include "pillar/params.h"
#include "pillar/random.h"

namespace pillar {

namespace {

// Each linear-extrapolation step aims at this fraction of the current distance to phi_J.
constexpr double kAimFraction = 0.25;

struct Trial {
  PackingSystem system;
  double pressure;
};

// (our choice, within the coarse-to-fine search of docs/model.md §2.5) The search decides jammed or
// not on states minimised to kSearchTolerance, and only the packing itself (the unjammed end of
// the final bracket) is minimised on to the study's 1e-12. Why: near jamming those last five decades
// of tolerance is nearly all of the cost (at N = 64000, 825000 FIRE iterations for one state at
// p = 7.7e-4) and moves p by a few per cent (N = 4000: 2.838e-4 -> 2.732e-4), while the decisions
// compare p with a target six decades lower. The one decision that matters for the end
// condition, that the state 1e-5 below the packing is jammed, can be certified at 1e-12 with
// PackingOptions::certify_jammed_neighbour (tst_packing does, bench_packing --certify).
constexpr double kSearchTolerance = 1e-7;  // relative energy change per iteration

// Minimises to `tolerance` (continuing from where the state is) and returns the pressure.
double relax(PackingSystem& s, double tolerance, int& count, const CancelFn& cancelled,
             long* iterations = nullptr) {
  std::vector<double> fx, fy;
  const long it = s.minimise(tolerance, cancelled);
  s.compute(fx, fy);
  if (iterations) *iterations = it;
  ++count;
  return s.pressure();
}

// Wraps the periodic configuration into the box, sorts grains along rows of one D for memory
// locality in the engine, scales to SI and places the bars tangent to the pillar (§2.6).
Packing make_pillar(const PackingSystem& s, const std::vector<Species>& species,
                    const PackingOptions& opt, double d_large_m) {
  const int n = s.size();
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  auto row = [&](int i) { return long(std::floor(s.y()[i])); };
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const long ra = row(a), rb = row(b);
    if (ra != rb) return ra < rb;
    // Serpentine rows keep consecutive grains adjacent at row ends as well.
    return (ra % 2 == 0) ? s.x()[a] < s.x()[b] : s.x()[a] > s.x()[b];
  });
  Packing p;
  p.n = n;
  p.seed = opt.seed;
  for (int i : order) {
    p.x_m.push_back(s.x()[i] * d_large_m);
    p.y_m.push_back(s.y()[i] * d_large_m);
    p.radius_m.push_back(s.radius()[i] * d_large_m);
    p.species.push_back(species[s.original_index()[i]]);
  }
  p.width0_m = s.box_x() * d_large_m;
  double lo = INFINITY, hi = -INFINITY;
  for (int i = 0; i < n; ++i) {
    lo = std::min(lo, p.y_m[i] - p.radius_m[i]);
    hi = std::max(hi, p.y_m[i] + p.radius_m[i]);
  }
  p.bar_bottom_y_m = lo;
  p.bar_top_y_m = hi;
  p.height0_m = hi - lo;
  p.area_fraction = s.area_fraction();
  return p;
}

}  // namespace

PackingOptions packing_options_for(const Params& p) {
  PackingOptions opt;
  opt.n = p.n_grains;
  opt.seed = p.seed;
  opt.small_over_large = std::round(p.diameter_small_m / p.diameter_large_m * 1e12) / 1e12;
  return opt;
}

void check_packing_size(long long n) {
  if (n < kPackingMinGrains || n > kPackingMaxGrains)
    throw ParamError("number of grains N (--n) = " + std::to_string(n) + ": a new packing needs " +
                     std::to_string(kPackingMinGrains) + " to " + std::to_string(kPackingMaxGrains) + " grains");
}

Packing generate_packing(const PackingOptions& opt, double d_large_m, const ProgressFn& progress,
                         const CancelFn& cancelled) {
  check_packing_size(opt.n);
  if (!(opt.small_over_large > 0.2 && opt.small_over_large < 1.0))
    throw ParamError("d/D must lie between 0.2 and 1");
  auto report = [&](double f, const std::string& msg) {
    if (progress) progress(f, msg);
  };
  Random rng(opt.seed);
  const int n = opt.n;
  std::vector<Species> species(n);
  std::vector<double> radius(n);
  double grain_area = 0;
  for (int i = 0; i < n; ++i) {
    species[i] = (i < (n + 1) / 2) ? Species::Large : Species::Small;
    radius[i] = species[i] == Species::Large ? 0.5 : 0.5 * opt.small_over_large;
    grain_area += M_PI * radius[i] * radius[i];
  }
  // Box Lambda x 2 Lambda at the initial area fraction (§2.1).
  const double lambda = std::sqrt(grain_area / (2.0 * opt.initial_area_fraction));
  std::vector<double> x(n), y(n);
  for (int i = 0; i < n; ++i) {
    x[i] = rng.uniform() * lambda;
    y[i] = rng.uniform() * 2 * lambda;
  }
  int minimisations = 0;
  report(0.0, "minimising the random start");
  const double search_tolerance = std::max(kSearchTolerance, opt.energy_tolerance);
  PackingSystem jammed(x, y, radius, lambda, 2 * lambda, opt.threads);
  double p_jammed = relax(jammed, search_tolerance, minimisations, cancelled);
  if (p_jammed <= opt.pressure_target)
    throw ParamError("the random start did not jam: raise the initial area fraction");

  const double phi_start = jammed.area_fraction();
  double phi_prev = -1, p_prev = -1;  // previous jammed sample, for the linear estimate
  double unjammed_scale = 0;          // box scale factor (relative to `jammed`) known to unjam
  std::optional<PackingSystem> unjammed;
  // With certify_jammed_neighbour: the jammed state before `jammed`, to fall back on if the
  // certification finds `jammed` unjammed.
  std::optional<PackingSystem> previous_jammed;
  double jammed_over_previous = 1;  // box scale of `jammed` relative to previous_jammed
  double p_previous_jammed = 0;
  bool certified = false;
  double p_neighbour = 0;
  double step = 0.01;                 // relative box expansion of the next trial
  while (true) {
    const double phi = jammed.area_fraction();
    // Linear extrapolation p ~ (phi - phi_J) from the last two jammed samples.
    if (!unjammed && p_prev > 0 && p_prev > p_jammed && phi_prev > phi) {
      const double phi_j = phi - p_jammed * (phi_prev - phi) / (p_prev - p_jammed);
      // Aim at a quarter of the way to phi_J's pressure, not at phi_J itself: a jammed state
      // expanded to just above jamming relaxes by slow avalanches (at N = 4000 one such
      // minimisation took 328000 FIRE iterations, 90 % of the run), while quarter steps keep
      // each minimisation a small perturbation until the last state above jamming, with the
      // same end condition (`bench_packing --n 4000,16000` times the search).
      const double phi_aim = phi_j + kAimFraction * (phi - phi_j);
      if (phi_j > 0 && phi_j < phi) step = std::clamp(std::sqrt(phi / phi_aim) - 1, 1e-5, 0.02);
    }
    if (unjammed && unjammed_scale - 1 <= opt.expansion_resolution * (1 + 1e-9)) {
      // The bracket is closed at the search tolerance: the packing gets the study's tolerance.
      const double p_end = relax(*unjammed, opt.energy_tolerance, minimisations, cancelled);
      if (p_end > opt.pressure_target) {  // jammed after all: the search goes on above it
        phi_prev = jammed.area_fraction();
        p_prev = p_jammed;
        if (opt.certify_jammed_neighbour) {
          previous_jammed = std::move(jammed);
          p_previous_jammed = p_jammed;
          jammed_over_previous = unjammed_scale;
        }
        jammed = std::move(*unjammed);
        p_jammed = p_end;
        unjammed.reset();
        continue;
      }
      p_neighbour = p_jammed;
      if (!opt.certify_jammed_neighbour) break;
      PackingSystem check = jammed;
      report(0.96, "certifying the jammed neighbour at the study's tolerance");
      p_neighbour = relax(check, opt.energy_tolerance, minimisations, cancelled);
      if (p_neighbour > opt.pressure_target) {
        certified = true;
        break;
      }
      if (!previous_jammed)
        throw ParamError("packing search: the first jammed state unjams at the study's tolerance");
      // `jammed` was not jammed: it is the new unjammed end, and the search goes on below it.
      unjammed = std::move(check);
      unjammed_scale = jammed_over_previous;
      jammed = std::move(*previous_jammed);
      previous_jammed.reset();
      phi_prev = p_prev = -1;
      p_jammed = p_previous_jammed;
    }
    if (unjammed) step = std::sqrt(unjammed_scale) - 1;  // bisect in log of the box size
    step = std::max(step, opt.expansion_resolution);
    PackingSystem trial = jammed;
    trial.scale_box(1 + step);
    long iterations = 0;
    const double p = relax(trial, search_tolerance, minimisations, cancelled, &iterations);
    {
      std::ostringstream s;
      s << "phi = " << trial.area_fraction() << ", p = " << p << " eps/D^2 (" << iterations
        << " FIRE iterations)";
      const double done = std::clamp(std::log(phi_start / trial.area_fraction()) /
                                         std::log(phi_start / 0.84), 0.0, 0.95);
      report(done, s.str());
    }
    if (p > opt.pressure_target) {
      phi_prev = jammed.area_fraction();
      p_prev = p_jammed;
      if (opt.certify_jammed_neighbour) {
        previous_jammed = std::move(jammed);
        p_previous_jammed = p_jammed;
        jammed_over_previous = 1 + step;
      }
      jammed = std::move(trial);
      p_jammed = p;
      if (unjammed) unjammed_scale /= (1 + step);
    } else {
      unjammed = std::move(trial);
      unjammed_scale = 1 + step;
    }
    if (minimisations > 2000)
      throw ParamError("packing search did not converge after 2000 minimisations");
  }
  std::vector<double> fx, fy;
  unjammed->compute(fx, fy);
  Packing out = make_pillar(*unjammed, species, opt, d_large_m);
  out.pressure_eps_per_D2 = unjammed->pressure();
  out.box_expansion_resolution = unjammed_scale - 1;
  out.minimisations = minimisations;
  out.jammed_neighbour_pressure_eps_per_D2 = p_neighbour;
  out.jammed_neighbour_certified = certified;
  report(1.0, "packing done");
  return out;
}

}  // namespace pillar
