// Verlet pair list with skin, holding the Cundall-Strack history of every contact.
// Pairs are (i < j) sorted by i then j; a rebuild merges the old history into the new list, so
// contacts keep their shear displacement across rebuilds. The force sum visits pairs in this
// sorted order and skips pairs out of contact, so when a rebuild happens never changes results.
#pragma once
#include <vector>

#include "cell_grid.h"
#include "pillar/world_state.h"

namespace pillar {

struct Pair {
  int i, j;
  double ut_x, ut_y;  // elastic shear displacement (m); 0 while not in contact
  double ut_signed;   // u = ut_signed t after each update (m); see shear_update
};

class PairList {
 public:
  // Rebuilds from positions with cutoff R_i + R_j + skin; keeps history of surviving pairs.
  void rebuild(const std::vector<double>& x, const std::vector<double>& y,
               const std::vector<double>& radius, double skin_m);
  std::vector<Pair>& pairs() { return pairs_; }
  const std::vector<Pair>& pairs() const { return pairs_; }
  // History of pairs with nonzero shear displacement, for the state of a run.
  std::vector<ContactRecord> records() const;
  // Restores history from records (after rebuild()): pairs not in the list are dropped; that
  // only happens for pairs out of contact, whose history is zero anyway.
  void restore(const std::vector<ContactRecord>& records);
  std::size_t memory_bytes() const {
    return (pairs_.capacity() + scratch_.capacity()) * sizeof(Pair) +
           (row_start_.capacity() + candidates_.capacity()) * sizeof(int) + grid_.memory_bytes();
  }

 private:
  std::vector<Pair> pairs_;
  std::vector<Pair> scratch_;
  std::vector<int> row_start_;  // (N+1) index of the first pair of grain i
  std::vector<int> candidates_;
  CellGrid grid_;
};

}  // namespace pillar
