// The watchdog (issue: blow-up detection): stops a run with a clear message instead of letting
// it write garbage. Checks non-finite state, overlaps beyond a fraction of the smaller radius,
// and total energy rising far beyond the work the bar has done.
#include <cmath>
#include <sstream>

#include "pillar/errors.h"
#include "world_impl.h"

namespace pillar {

void World::check_health() {
  Impl& w = *impl_;
  const GrainState& g = w.g;
  std::ostringstream why;
  why.precision(4);
  for (int i = 0; i < g.size(); ++i) {
    if (!std::isfinite(g.x[i]) || !std::isfinite(g.y[i]) || !std::isfinite(g.vx[i]) ||
        !std::isfinite(g.vy[i]) || !std::isfinite(g.omega[i])) {
      why << "grain " << g.id[i] << " has a non-finite position or velocity at step " << w.step;
      break;
    }
  }
  double r_small = INFINITY;
  for (double r : g.radius) r_small = std::min(r_small, r);
  if (why.str().empty() && w.max_overlap > overlap_limit_over_radius * r_small) {
    why << "an overlap of " << w.max_overlap / r_small << " small radii (limit "
        << overlap_limit_over_radius << ") appeared by step " << w.step;
  }
  w.max_overlap = 0;
  if (why.str().empty()) {
    const double e = energies().total();
    if (!std::isfinite(e)) {
      why << "the total energy is not finite at step " << w.step;
    } else if (w.watch_energy >= 0) {
      const double allowed = w.watch_energy + (w.bar_work - w.watch_work);
      // Friction only removes energy; Verlet's O(dt^2) error is far below this margin, while a
      // numerical instability grows exponentially and crosses it within a few checks.
      const double margin = 10.0 * std::abs(allowed) + 1e-12 * g.size();
      if (e > allowed + margin)
        why << "the total energy jumped from " << w.watch_energy << " J to " << e
            << " J with only " << (w.bar_work - w.watch_work) << " J of bar work, by step "
            << w.step;
    }
    w.watch_energy = e;
    w.watch_work = w.bar_work;
  }
  if (!why.str().empty()) {
    throw BlowUpError("the simulation became unstable: " + why.str() + ". Time step dt = " +
                      std::to_string(w.params.dt_s) + " s; single-contact stability limit " +
                      std::to_string(w.params.dt_stability_limit_s()) +
                      " s. Lower dt, or k_n, or the bar speed-up.");
  }
}

}  // namespace pillar
