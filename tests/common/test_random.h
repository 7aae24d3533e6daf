// Random helpers for tests: standard normal deviates from pillar::Random (Box-Muller).
#pragma once
#include <cmath>

#include "pillar/random.h"

namespace scenes {

inline double gaussian(pillar::Random& rng) {
  const double u = 1 - rng.uniform(), v = rng.uniform();
  return std::sqrt(-2 * std::log(u)) * std::cos(2 * M_PI * v);
}

}  // namespace scenes
