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
  size_t old = 0;
  for (int i = 0; i < n; ++i) {
    candidates_.clear();
    const int cx = grid_.clamp_x(x[i]), cy = grid_.clamp_y(y[i]);
    for (int yy = std::max(cy - 1, 0); yy <= std::min(cy + 1, grid_.ny - 1); ++yy)
      for (int xx = std::max(cx - 1, 0); xx <= std::min(cx + 1, grid_.nx - 1); ++xx) {
        const int c = yy * grid_.nx + xx;
        for (int a = grid_.cell_start[c]; a < grid_.cell_start[c + 1]; ++a) {
          const int j = grid_.order[a];
          if (j <= i) continue;
          const double dx = x[i] - x[j], dy = y[i] - y[j], cut = radius[i] + radius[j] + skin_m;
          if (dx * dx + dy * dy < cut * cut) candidates_.push_back(j);
        }
      }
    std::sort(candidates_.begin(), candidates_.end());
    // Merge with the old pairs of grain i (both sorted by j) to carry the history over.
    while (old < scratch_.size() && scratch_[old].i < i) ++old;
    for (int j : candidates_) {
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
