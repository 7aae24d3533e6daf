#include "affine_local.h"

#include <cmath>

#include "pillar/measure.h"

namespace ui {

LocalFit local_affine_fit(const sim::Snapshot& s, int grain) {
  LocalFit out;
  const int n = s.scene.size();
  const bool have_before = s.xy_before.size() == s.scene.xy.size();
  const std::vector<float>& x0 = have_before ? s.xy_before : s.scene.xy;
  for (int j = 0; j < n; ++j) {
    if (j == grain) continue;
    const double dx = x0[2 * j] - x0[2 * grain], dy = x0[2 * j + 1] - x0[2 * grain + 1];
    if (dx * dx + dy * dy < 1.25 * 1.25) out.neighbours.push_back(j);
  }
  if (!have_before) return out;
  // Positions in D relative to the grain: the engine's fit with a cutoff of 1.25 D (in D units),
  // time in units of the interval. D2min comes out in D^2; in R^2 it is 4 times that.
  std::vector<double> ax{0.0}, ay{0.0}, bx{0.0}, by{0.0};
  for (int j : out.neighbours) {
    ax.push_back(x0[2 * j] - x0[2 * grain]);
    ay.push_back(x0[2 * j + 1] - x0[2 * grain + 1]);
    bx.push_back(s.scene.xy[2 * j] - s.scene.xy[2 * grain]);
    by.push_back(s.scene.xy[2 * j + 1] - s.scene.xy[2 * grain + 1]);
  }
  const auto fit = pillar::measure::affine_fit(ax, ay, bx, by, 1.25 + 1e-9, 1.0);
  if (!std::isfinite(fit.d2min_m2[0])) return out;
  out.valid = true;
  for (int k = 0; k < 4; ++k) out.J[k] = fit.J[k];
  out.eta_s = fit.eta_s[0];
  out.d2min_R2 = 4 * fit.d2min_m2[0];
  const double moved = std::hypot(s.scene.xy[2 * grain] - x0[2 * grain], s.scene.xy[2 * grain + 1] - x0[2 * grain + 1]);
  // |dr| / dt in v_c: dr in D = 2 R, dt = interval R/v_c.
  out.speed_vc = 2 * moved / s.interval_R_over_vc;
  return out;
}

}  // namespace ui
