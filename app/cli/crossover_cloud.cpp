#include "crossover_cloud.h"

#include <cmath>
#include <sstream>

#include "pillar/errors.h"
#include "pillar/measure.h"

namespace cli {

CrossoverCloud collect_crossover_cloud(TrajectoryIndex& index) {
  CrossoverCloud cloud;
  const double D = index.params().diameter_large_m, R = 0.5 * D;
  const std::int64_t spacing = index.frames_apart(2.0 / 3, "the crossover start times");
  for (int k = 1; k <= 64; k *= 2) {
    const double tau = 2.0 * k / 15;
    const std::string name = std::to_string(2 * k) + "/15";
    std::int64_t m = 0;
    try {
      m = index.frames_apart(tau, "the crossover");
    } catch (const pillar::ParamError&) {
      cloud.missing.push_back(name + " (frames too sparse)");
      continue;
    }
    int starts = 0;
    for (std::int64_t a = 0; a + m < index.frame_count() && starts < 8; a += spacing, ++starts) {
      const auto fit = pillar::measure::affine_fit(index.frame(a), index.frame(a + m), 1.25 * D);
      for (size_t i = 0; i < fit.eta_s.size(); ++i)
        if (std::isfinite(fit.d2min_m2[i])) {
          cloud.dt_R_over_vc.push_back(tau);
          cloud.eta_s.push_back(fit.eta_s[i]);
          cloud.d2min_R2.push_back(fit.d2min_m2[i] / (R * R));
        }
    }
    if (starts < 8) cloud.missing.push_back(name + " (" + std::to_string(starts) + " of 8 start times)");
  }
  if (!cloud.missing.empty()) {
    std::ostringstream s;
    s << "the full protocol needs a run to " << 13.2 * R / index.height0_m()
      << " strain (13.2 R of bar travel) with frames at least every " << (2.0 / 15) * R / index.height0_m()
      << " strain ((2/15) R/v_c)";
    cloud.advice = s.str();
  }
  return cloud;
}

}  // namespace cli
