// What the engine thread hands to the GUI: a header and float arrays sized once (docs/architecture.md).
// Only what the current view needs is filled: the field on screen, force chains only in force
// views, the earlier positions only while the inspector or a J2/D2min view wants them.
#pragma once
#include <cstdint>
#include <vector>

#include "scene_builder.h"

namespace sim {

// The inspector's grain: its contacts and forces in the study's units (m g mu, v_c, R).
struct InspectedGrain {
  struct Contact {
    int partner;  // grain index, or pillar::measure::kTopBar / kBottomBar
    double fn_mgmu, ft_mgmu;
    bool sliding;
  };
  int grain = -1;  // -1: none
  std::vector<Contact> contacts;
  double contact_fx_mgmu = 0, contact_fy_mgmu = 0;
  double substrate_fx_mgmu = 0, substrate_fy_mgmu = 0;
  bool stuck = false;
  double speed_vc = 0, omega_vc_per_R = 0;
};

struct Snapshot {
  std::uint64_t sequence = 0;  // 0: nothing yet
  std::int64_t step = 0;
  double time_s = 0, strain = 0;
  double stress_mgmu_per_D = 0, bar_force_mgmu = 0;
  render::Field field = render::Field::Speed;
  render::Scene scene;              // positions and radii in D, value, bars, chains
  std::vector<float> xy_before;     // (N x 2) positions one interval earlier (D), or empty
  double interval_R_over_vc = 0;    // the interval of xy_before and of J2 / D2min / mean speed
  InspectedGrain inspected;         // filled only while a grain is selected
  bool running = false;
  double steps_per_second = 0;
};

}  // namespace sim
