// The affine fit around one grain from a snapshot's positions now and one interval earlier, for
// the inspector (the engine's measure::affine_fit does the same for all grains at once).
#pragma once
#include <vector>

#include "snapshot.h"

namespace ui {

struct LocalFit {
  bool valid = false;
  std::vector<int> neighbours;  // within R_c = 1.25 D at the earlier frame
  double J[4] = {1, 0, 0, 1};
  double eta_s = 0, d2min_R2 = 0, speed_vc = 0;
};

LocalFit local_affine_fit(const sim::Snapshot& s, int grain);

}  // namespace ui
