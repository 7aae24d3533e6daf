// Uniform cell binning of 2D points, used by both neighbour searches (packing and pillar).
// Cells are stored in counting-sort order: cell_start[c] .. cell_start[c+1] index `order`.
#pragma once
#include <algorithm>
#include <cmath>
#include <vector>

namespace pillar {

struct BoundingBox {
  double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
};

// The smallest box holding n points.
inline BoundingBox bounding_box(const double* x, const double* y, int n) {
  BoundingBox b;
  for (int i = 0; i < n; ++i) {
    b.xmin = std::min(b.xmin, x[i]);
    b.xmax = std::max(b.xmax, x[i]);
    b.ymin = std::min(b.ymin, y[i]);
    b.ymax = std::max(b.ymax, y[i]);
  }
  return b;
}

struct CellGrid {
  double x0 = 0, y0 = 0, cell_x = 1, cell_y = 1;
  int nx = 1, ny = 1;
  std::vector<int> cell_start;  // (nx*ny + 1)
  std::vector<int> order;       // (N) grain indices grouped by cell
  std::vector<int> cell_of;     // (N)
  std::size_t memory_bytes() const {
    return (cell_start.capacity() + order.capacity() + cell_of.capacity()) * sizeof(int);
  }

  int clamp_x(double x) const { return std::clamp(int(std::floor((x - x0) / cell_x)), 0, nx - 1); }
  int clamp_y(double y) const { return std::clamp(int(std::floor((y - y0) / cell_y)), 0, ny - 1); }

  // Bins n points into cells of side >= min_cell covering [xmin,xmax] x [ymin,ymax].
  // With exact_cells the cell count is floor(extent/min_cell) so cells tile a periodic box.
  void build(const double* x, const double* y, int n, double xmin, double xmax, double ymin,
             double ymax, double min_cell, bool exact_cells) {
    x0 = xmin;
    y0 = ymin;
    const double wx = std::max(xmax - xmin, min_cell), wy = std::max(ymax - ymin, min_cell);
    nx = std::max(1, int(std::floor(wx / min_cell)));
    ny = std::max(1, int(std::floor(wy / min_cell)));
    // Bound memory for widely scattered grains: at most ~4 cells per grain.
    while (!exact_cells && double(nx) * ny > 4.0 * n + 16) {
      nx = std::max(1, nx / 2);
      ny = std::max(1, ny / 2);
    }
    cell_x = wx / nx;
    cell_y = wy / ny;
    cell_start.assign(size_t(nx) * ny + 1, 0);
    cell_of.resize(n);
    for (int i = 0; i < n; ++i) {
      const int cx = clamp_x(x[i]);
      cell_of[i] = clamp_y(y[i]) * nx + cx;
      ++cell_start[cell_of[i] + 1];
    }
    for (size_t c = 0; c + 1 < cell_start.size(); ++c) cell_start[c + 1] += cell_start[c];
    order.resize(n);
    std::vector<int> fill(cell_start.begin(), cell_start.end() - 1);
    for (int i = 0; i < n; ++i) order[fill[cell_of[i]]++] = i;
  }
};

}  // namespace pillar
