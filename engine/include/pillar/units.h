// The study's units (docs/model.md §1), for what users read: length D, velocity v_c, time R/v_c,
// force m g mu and stress m g mu / D, with m the large-grain mass.
#pragma once
#include "pillar/params.h"

namespace pillar {

struct StudyUnits {
  double length_m, velocity_m_per_s, time_s, force_N, stress_N_per_m;
  explicit StudyUnits(const Params& p)
      : length_m(p.diameter_large_m),
        velocity_m_per_s(p.bar_speed_m_per_s),
        time_s(0.5 * p.diameter_large_m / p.bar_speed_m_per_s),
        force_N(p.mass_large_kg * p.gravity_m_per_s2 * p.mu_substrate),
        stress_N_per_m(force_N / p.diameter_large_m) {}
};

}  // namespace pillar
