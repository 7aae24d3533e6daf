// Scalar observables of the pillar at one instant (docs/model.md §4), SI.
#pragma once
#include <cstdint>

namespace pillar {

struct Observables {
  std::int64_t step = 0;
  double time_s = 0;
  double strain = 0;           // epsilon = bar travel / H0
  double bar_top_y_m = 0;      // position of the top bar's plane
  double bar_force_N = 0;      // F_bar: total normal force of the grains on the top bar
  double width_m = 0;          // W: pillar width near its top edge (our choice, see README)
  double stress_N_per_m = 0;   // sigma = F_bar / W (a 2D stress: force per length)
  double bar_work_J = 0;       // work of the top bar on the grains
};

}  // namespace pillar
