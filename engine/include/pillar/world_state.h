// Everything needed to continue a run bit for bit: written into each trajectory frame and read
// back by `resume`. SI throughout; arrays are (N) unless noted.
#pragma once
#include <cstdint>
#include <vector>

#include "pillar/packing.h"
#include "pillar/params.h"

namespace pillar {

struct ContactRecord {
  int i, j;            // grain indices, i < j
  double ut_x, ut_y;   // Cundall-Strack elastic shear displacement (m)
  // Its signed length along the tangent t = z x n (m), as the contact law last computed it (so
  // that a contact at rest repeats its force bit for bit after a restart). NaN: not known (a
  // file from before it was stored); then it is derived from ut and the positions on restart.
  double ut_signed_m = 0;
};

struct WorldState {
  Params params;
  // Geometry fixed at the start of the run.
  double width0_m = 0, height0_m = 0, bar_bottom_y_m = 0, bar_top_y0_m = 0;
  std::int64_t step = 0;
  double bar_work_J = 0;       // work done by the top bar on the grains so far
  double bar_force_N = 0;      // F_bar of the last step
  std::vector<double> x_m, y_m, vx_m_per_s, vy_m_per_s, omega_rad_per_s;
  std::vector<double> fx_N, fy_N, torque_N_m;  // total forces of the last step (after substrate)
  std::vector<double> radius_m;
  std::vector<Species> species;
  std::vector<int> id;          // grain id: index in the generated packing
  std::vector<double> ut_top_m, ut_bottom_m;  // shear history of grain-bar contacts (m)
  std::vector<ContactRecord> contacts;        // (n_contacts) grain-grain pairs with history
};

}  // namespace pillar
