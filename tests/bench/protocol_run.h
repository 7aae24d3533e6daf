// One compression of the pillar to a target strain, with the statistics the work-precision
// benchmark compares (docs/model.md §4-5): the stress-strain curve, the average flow stress, the
// boundary shape at the end and the mean D2min over windows in the flow.
#pragma once
#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "pillar/errors.h"
#include "pillar/measure.h"
#include "pillar/packing.h"
#include "pillar/random.h"
#include "pillar/run_plan.h"
#include "pillar/units.h"
#include "pillar/world.h"

namespace bench {

struct ProtocolResult {
  bool stable = true;              // false: the watchdog stopped it (message in `failure`)
  std::string failure;
  double wall_s = 0;
  std::vector<double> stress_bins;  // mean sigma per strain bin (m g mu / D)
  double flow_stress = 0;           // mean sigma over the last three quarters of the strain
  pillar::measure::Boundary boundary;  // at the end
  double mean_d2min_R2 = 0;         // mean D2min over the windows (R^2)
};

// Moves every grain by 1e-9 D in a random direction (replica k > 0); k = 0 leaves it as it is.
inline pillar::Packing perturbed(const pillar::Packing& p, int replica, double d_large_m) {
  pillar::Packing out = p;
  if (replica == 0) return out;
  pillar::Random rng(0x5eedULL + std::uint64_t(replica));
  for (int i = 0; i < out.n; ++i) {
    const double angle = 2 * M_PI * rng.uniform();
    out.x_m[i] += 1e-9 * d_large_m * std::cos(angle);
    out.y_m[i] += 1e-9 * d_large_m * std::sin(angle);
  }
  return out;
}

inline ProtocolResult run_protocol(const pillar::Params& p, const pillar::Packing& packing, double strain_end,
                                   int stress_bins, int threads) {
  ProtocolResult r;
  const auto t0 = std::chrono::steady_clock::now();
  pillar::World w(p, packing);
  w.set_threads(threads);
  const pillar::StudyUnits units(p);
  const double h0 = w.height0_m();
  auto step_at = [&](double strain) { return pillar::RunPlan::steps_for_strain(p, h0, strain); };
  // D2min windows of the study's interval (8/15) R/v_c, ending at 5/8, 6/8, 7/8 and 8/8 of the run.
  const double window_strain = pillar::measure::interval_s(p, 8.0 / 15.0) * p.bar_velocity_m_per_s() / h0;
  std::vector<std::int64_t> window_start, window_end;
  for (int k = 5; k <= 8; ++k) {
    window_end.push_back(step_at(strain_end * k / 8.0));
    window_start.push_back(std::max<std::int64_t>(0, window_end.back() - std::max<std::int64_t>(1, step_at(window_strain))));
  }
  const std::int64_t end = step_at(strain_end);
  const int samples = 10 * stress_bins;
  std::vector<double> bin_sum(size_t(stress_bins), 0.0), bin_count(size_t(stress_bins), 0.0);
  double flow_sum = 0;
  int flow_count = 0;
  std::vector<double> x0, y0;
  double d2min_sum = 0;
  int d2min_windows = 0;
  const double radius = 0.5 * p.diameter_large_m;
  try {
    std::vector<std::int64_t> sample_stops;
    for (int k = 1; k <= samples; ++k) sample_stops.push_back(end * k / samples);
    std::vector<std::int64_t> stops = sample_stops;
    stops.insert(stops.end(), window_start.begin(), window_start.end());
    stops.insert(stops.end(), window_end.begin(), window_end.end());
    std::sort(stops.begin(), stops.end());
    stops.erase(std::unique(stops.begin(), stops.end()), stops.end());
    for (std::int64_t stop : stops) {
      w.advance(stop - w.step_count());
      w.check_health();  // also for runs shorter than the watchdog's interval
      for (size_t k = 0; k < window_start.size(); ++k) {
        if (stop == window_start[k]) {
          x0 = w.x();
          y0 = w.y();
        }
        if (stop == window_end[k] && !x0.empty()) {
          const auto fit = pillar::measure::affine_fit(x0, y0, w.x(), w.y(), 1.25 * p.diameter_large_m, 1.0);
          double sum = 0;
          int count = 0;
          for (double v : fit.d2min_m2) {
            if (!std::isfinite(v)) continue;
            sum += v / (radius * radius);
            ++count;
          }
          if (count > 0) {
            d2min_sum += sum / count;
            ++d2min_windows;
          }
        }
      }
      if (!std::binary_search(sample_stops.begin(), sample_stops.end(), stop)) continue;
      const pillar::Observables o = w.observe();
      const double sigma = o.stress_N_per_m / units.stress_N_per_m;
      const int bin = std::clamp(int(o.strain / strain_end * stress_bins), 0, stress_bins - 1);
      bin_sum[size_t(bin)] += sigma;
      bin_count[size_t(bin)] += 1;
      if (o.strain >= 0.25 * strain_end) {
        flow_sum += sigma;
        ++flow_count;
      }
    }
  } catch (const pillar::BlowUpError& e) {
    r.stable = false;
    r.failure = e.what();
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!r.stable) return r;
  for (int b = 0; b < stress_bins; ++b)
    r.stress_bins.push_back(bin_count[size_t(b)] > 0 ? bin_sum[size_t(b)] / bin_count[size_t(b)] : NAN);
  r.flow_stress = flow_count > 0 ? flow_sum / flow_count : NAN;
  r.boundary = pillar::measure::boundary(w.state());
  r.mean_d2min_R2 = d2min_windows > 0 ? d2min_sum / d2min_windows : NAN;
  return r;
}

}  // namespace bench
