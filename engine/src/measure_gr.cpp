// Radial distribution function around small and around large grains (docs/model.md §4).
#include <cmath>

#include "pair_search.h"
#include "pillar/measure.h"

namespace pillar::measure {

RadialDistribution radial_distribution(const std::vector<double>& x, const std::vector<double>& y,
                                       const std::vector<Species>& species, double d_large_m,
                                       double r_max_D, double bin_D, double box_x, double box_y) {
  const int n = int(x.size());
  const int bins = std::max(1, int(std::round(r_max_D / bin_D)));
  const double r_max = r_max_D * d_large_m, bin = r_max / bins;
  const bool periodic = box_x > 0 && box_y > 0;
  const BoundingBox box = bounding_box(x.data(), y.data(), n);
  const double xmin = box.xmin, xmax = box.xmax, ymin = box.ymin, ymax = box.ymax;
  const double area = periodic ? box_x * box_y : (xmax - xmin) * (ymax - ymin);
  std::vector<char> central(n, 1);
  if (!periodic)
    for (int i = 0; i < n; ++i)
      central[i] = x[i] - xmin > r_max && xmax - x[i] > r_max && y[i] - ymin > r_max && ymax - y[i] > r_max;
  std::vector<double> hs(bins, 0.0), hl(bins, 0.0);
  auto add = [&](int i, double r) {
    if (!central[i]) return;
    const int b = int(r / bin);
    if (b < bins) (species[i] == Species::Small ? hs : hl)[b] += 1;
  };
  if (periodic) {
    // Images near the edges: shift copies of the points, pairs counted through the same search.
    std::vector<double> px, py;
    std::vector<int> owner;
    for (int i = 0; i < n; ++i)
      for (int sx = -1; sx <= 1; ++sx)
        for (int sy = -1; sy <= 1; ++sy) {
          const double xi = x[i] + sx * box_x, yi = y[i] + sy * box_y;
          if (xi < -r_max || xi > box_x + r_max || yi < -r_max || yi > box_y + r_max) continue;
          px.push_back(xi);
          py.push_back(yi);
          owner.push_back((sx == 0 && sy == 0) ? i : -1 - i);
        }
    for_each_pair_within(px, py, r_max, [&](int a, int b, double, double, double r2) {
      const int ia = owner[a], ib = owner[b];
      const double r = std::sqrt(r2);
      if (ia >= 0) add(ia, r);  // each original sees every neighbour (original or image) once
      if (ib >= 0) add(ib, r);
    });
  } else {
    for_each_pair_within(x, y, r_max, [&](int i, int j, double, double, double r2) {
      const double r = std::sqrt(r2);
      add(i, r);
      add(j, r);
    });
  }
  RadialDistribution g;
  for (int i = 0; i < n; ++i)
    if (central[i]) (species[i] == Species::Small ? g.central_small : g.central_large)++;
  const double density = area > 0 ? n / area : 0;
  for (int b = 0; b < bins; ++b) {
    const double r0 = b * bin, r1 = r0 + bin;
    const double shell = M_PI * (r1 * r1 - r0 * r0) * density;
    g.r_D.push_back((r0 + 0.5 * bin) / d_large_m);
    g.g_small.push_back(g.central_small ? hs[b] / (g.central_small * shell) : NAN);
    g.g_large.push_back(g.central_large ? hl[b] / (g.central_large * shell) : NAN);
  }
  return g;
}

}  // namespace pillar::measure
