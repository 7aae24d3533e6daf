// Visits every pair (i < j) of points closer than `cutoff`, with a cell list: O(N).
// fn(i, j, dx, dy, r2) with (dx, dy) = r_i - r_j.
#pragma once
#include <algorithm>
#include <cmath>
#include <vector>

#include "cell_grid.h"

namespace pillar {

template <class Fn>
void for_each_pair_within(const std::vector<double>& x, const std::vector<double>& y, double cutoff,
                          Fn&& fn) {
  const int n = int(x.size());
  if (n < 2) return;
  const BoundingBox box = bounding_box(x.data(), y.data(), n);
  CellGrid grid;
  grid.build(x.data(), y.data(), n, box.xmin, box.xmax, box.ymin, box.ymax, cutoff, false);
  const double c2 = cutoff * cutoff;
  for (int cy = 0; cy < grid.ny; ++cy)
    for (int cx = 0; cx < grid.nx; ++cx) {
      const int c = cy * grid.nx + cx;
      for (int a = grid.cell_start[c]; a < grid.cell_start[c + 1]; ++a) {
        const int i = grid.order[a];
        auto visit = [&](int j) {
          const double dx = x[i] - x[j], dy = y[i] - y[j], r2 = dx * dx + dy * dy;
          if (r2 < c2) i < j ? fn(i, j, dx, dy, r2) : fn(j, i, -dx, -dy, r2);
        };
        for (int b = a + 1; b < grid.cell_start[c + 1]; ++b) visit(grid.order[b]);
        static const int off[4][2] = {{1, 0}, {-1, 1}, {0, 1}, {1, 1}};
        for (const auto& o : off) {
          const int nx = cx + o[0], ny = cy + o[1];
          if (nx < 0 || nx >= grid.nx || ny >= grid.ny) continue;
          const int d = ny * grid.nx + nx;
          for (int b = grid.cell_start[d]; b < grid.cell_start[d + 1]; ++b) visit(grid.order[b]);
        }
      }
    }
}

}  // namespace pillar
