// The World's private data, shared by the files that implement its stages.
#pragma once
#include <cstdint>

#include "grain_state.h"
#include "pair_list.h"
#include "pillar/params.h"
#include "pillar/world.h"

namespace pillar {

struct World::Impl {
  Params params;
  GrainState g;
  PairList pairs;
  std::vector<int> near_top, near_bottom;  // grains within reach of each bar at the last rebuild
  std::vector<double> x_ref, y_ref;        // positions at the last rebuild
  double bar_top_at_rebuild = 0;
  bool bars_active = true;

  double width0 = 0, height0 = 0, bar_bottom_y = 0, bar_top_y0 = 0;
  std::int64_t step = 0;
  double bar_top_y = 0;
  double bar_force = 0;   // F_bar of the last step (N)
  double bar_work = 0;    // J
  double max_overlap = 0; // largest overlap since the last watchdog check (m)

  // Watchdog reference.
  double watch_energy = -1, watch_work = 0;
  StepProfile profile;

  void init_from(const WorldState& s);
  double skin_m() const { return params.skin_over_D * params.diameter_large_m; }
  void update_bar_position() {
    bar_top_y = bar_top_y0 - params.bar_velocity_m_per_s() * params.dt_s * double(step);
  }
  void rebuild();
  bool needs_rebuild(double max_disp2) const;
  // Stages of one step, in order (world_step.cpp).
  double kick_and_drift();       // returns the largest squared displacement since rebuild
  void contact_forces();         // contact_forces.cpp: grain-grain and grain-bar
  void substrate_and_kick();     // substrate.cpp: sticking rule, second half kick, rotation
};

}  // namespace pillar
