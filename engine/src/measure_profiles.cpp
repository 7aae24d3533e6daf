// Pillar boundary and the contact pressure along the top bar (docs/model.md §4, size effects).
#include <algorithm>
#include <cmath>

#include "pillar/measure.h"

namespace pillar::measure {

Boundary boundary(const WorldState& s) {
  const double D = s.params.diameter_large_m, W0 = s.width0_m;
  const double bottom = s.bar_bottom_y_m, top = bar_top_y_m(s);
  const int slabs = std::max(1, int(std::ceil((top - bottom) / D)));
  std::vector<double> lo(slabs, INFINITY), hi(slabs, -INFINITY);
  for (size_t i = 0; i < s.x_m.size(); ++i) {
    const int k = std::clamp(int((s.y_m[i] - bottom) / D), 0, slabs - 1);
    lo[k] = std::min(lo[k], s.x_m[i] - s.radius_m[i]);
    hi[k] = std::max(hi[k], s.x_m[i] + s.radius_m[i]);
  }
  Boundary b;
  for (int k = 0; k < slabs; ++k) {
    if (!(hi[k] > lo[k])) continue;  // an empty slab
    b.y_over_W0.push_back((k + 0.5) * D / W0);
    b.left_over_W0.push_back((lo[k] - 0.5 * W0) / W0);
    b.right_over_W0.push_back((hi[k] - 0.5 * W0) / W0);
  }
  return b;
}

PressureProfile top_bar_pressure(const WorldState& s, int bins) {
  const double top = bar_top_y_m(s), D = s.params.diameter_large_m;
  double lo = INFINITY, hi = -INFINITY;  // W: as in World::observe
  for (size_t i = 0; i < s.x_m.size(); ++i) {
    if (s.y_m[i] + s.radius_m[i] < top - D) continue;
    lo = std::min(lo, s.x_m[i] - s.radius_m[i]);
    hi = std::max(hi, s.x_m[i] + s.radius_m[i]);
  }
  PressureProfile p;
  p.width_m = hi > lo ? hi - lo : 0;
  p.x_over_W.resize(bins);
  p.p_N_per_m.assign(bins, 0.0);
  for (int b = 0; b < bins; ++b) p.x_over_W[b] = -0.5 + (b + 0.5) / bins;
  if (p.width_m <= 0) return p;
  const double centre = 0.5 * (lo + hi), bin_width = p.width_m / bins;
  for (size_t i = 0; i < s.x_m.size(); ++i) {
    const double delta = s.radius_m[i] - (top - s.y_m[i]);
    if (delta <= 0) continue;
    const int b = std::clamp(int(((s.x_m[i] - centre) / p.width_m + 0.5) * bins), 0, bins - 1);
    p.p_N_per_m[b] += 2 * s.params.k_n_N_per_m * delta / bin_width;
  }
  return p;
}

}  // namespace pillar::measure
