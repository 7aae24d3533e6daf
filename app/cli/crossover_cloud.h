// The (eta_s, D2min/R^2) cloud of the crossover analysis (docs/model.md §4): at least 8 start times
// spaced by (2/3) R/v_c, intervals {2, 4, ..., 128}/15 R/v_c, as far as the file allows.
#pragma once
#include <string>
#include <vector>

#include "trajectory_index.h"

namespace cli {

struct CrossoverCloud {
  std::vector<double> dt_R_over_vc, eta_s, d2min_R2;
  std::vector<std::string> missing;  // intervals not (fully) available, with why
  std::string advice;                // what run would give the full protocol
};

CrossoverCloud collect_crossover_cloud(TrajectoryIndex& index);

}  // namespace cli
