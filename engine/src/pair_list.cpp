#include "pair_list.h"

#include <algorithm>
#include <cmath>

#include "tail_room.h"

namespace pillar {

void PairList::rebuild(const std::vector<double>& x, const std::vector<double>& y,
                       const std::vector<double>& radius, double skin_m) {
  const int n = int(x.size());
  const BoundingBox box = bounding_box(x.data(), y.data(), n);
  const double rmax = n ? *std::max_element(radius.begin(), radius.end()) : 0.0;
  const double reach = 2 * rmax + skin_m;
  grid_.build(x.data(), y.data(), n, box.xmin, box.xmax, box.ymin, box.ymax, reach, false);

  std::swap(pairs_, scratch_);  // scratch_ now holds the old list, sorted by (i, j)
  pairs_.clear();
  // Room for every grain of the 3 x 3 cells around any grain: the candidates are written
  // unconditionally and kept by advancing the count, with no branch on which are kept (in a
  // packing about half of the grains nearby are below i or beyond the cutoff, in no order a
  // predictor can learn).
  int fullest = 0;
  for (size_t c = 0; c + 1 < grid_.cell_start.size(); ++c)
    fullest = std::max(fullest, grid_.cell_start[c + 1] - grid_.cell_start[c]);
  candidates_.resize(size_t(9) * size_t(fullest));
  int* const kept = candidates_.data();
  size_t old = 0;
  for (int i = 0; i < n; ++i) {
    int count = 0;
    const int cx = grid_.clamp_x(x[i]), cy = grid_.clamp_y(y[i]);
    const int x_lo = std::max(cx - 1, 0), x_hi = std::min(cx + 1, grid_.nx - 1);
    const double xi = x[i], yi = y[i], ri = radius[i];
    for (int yy = std::max(cy - 1, 0); yy <= std::min(cy + 1, grid_.ny - 1); ++yy) {
      // The cells x_lo..x_hi of a row are consecutive in `order`.
      const int a0 = grid_.cell_start[yy * grid_.nx + x_lo], a1 = grid_.cell_start[yy * grid_.nx + x_hi + 1];
      for (int a = a0; a < a1; ++a) {
        const int j = grid_.order[a];
        const double dx = xi - x[j], dy = yi - y[j], cut = ri + radius[j] + skin_m;
        kept[count] = j;
        count += int((j > i) & (dx * dx + dy * dy < cut * cut));
      }
    }
    std::sort(kept, kept + count);
    // Merge with the old pairs of grain i (both sorted by j) to carry the history over.
    while (old < scratch_.size() && scratch_[old].i < i) ++old;
    for (int k = 0; k < count; ++k) {
      const int j = kept[k];
      while (old < scratch_.size() && scratch_[old].i == i && scratch_[old].j < j) ++old;
      Pair p{i, j, 0.0, 0.0, 0.0};
      if (old < scratch_.size() && scratch_[old].i == i && scratch_[old].j == j) p = scratch_[old];
      pairs_.push_back(p);
    }
  }
  // Room after the last pair: the last thread's stream of pairs would read on into the next
  // allocation (tail_room.h). The list is rebuilt rarely, so the copy costs little.
  reserve_with_tail_room(pairs_, pairs_.size());
}

std::vector<ContactRecord> PairList::records() const {
  std::vector<ContactRecord> out;
  for (const Pair& p : pairs_)
    if (p.ut_x != 0.0 || p.ut_y != 0.0) out.push_back({p.i, p.j, p.ut_x, p.ut_y, p.ut_signed});
  return out;
}

void PairList::restore(const std::vector<ContactRecord>& records) {
  size_t k = 0;
  for (const ContactRecord& r : records) {
    while (k < pairs_.size() && (pairs_[k].i < r.i || (pairs_[k].i == r.i && pairs_[k].j < r.j))) ++k;
    if (k < pairs_.size() && pairs_[k].i == r.i && pairs_[k].j == r.j) {
      pairs_[k].ut_x = r.ut_x;
      pairs_[k].ut_y = r.ut_y;
      pairs_[k].ut_signed = r.ut_signed_m;
    }
  }
}

}  // namespace pillar
