// Bar position, time intervals, mean speed, flow stress, and kappa (docs/model.md §4).
#include <cmath>

#include "pillar/measure.h"

namespace pillar::measure {

double bar_top_y_m(const WorldState& s) {
  return s.bar_top_y0_m - s.params.bar_velocity_m_per_s() * s.params.dt_s * double(s.step);
}

double interval_s(const Params& p, double tau) {
  const double R = 0.5 * p.diameter_large_m;
  return tau * R / p.bar_velocity_m_per_s();
}

std::vector<double> mean_speed_m_per_s(const WorldState& a, const WorldState& b) {
  const double dt = double(b.step - a.step) * a.params.dt_s;
  std::vector<double> v(a.x_m.size(), NAN);
  if (dt <= 0 || b.x_m.size() != a.x_m.size()) return v;
  for (size_t i = 0; i < v.size(); ++i) v[i] = std::hypot(b.x_m[i] - a.x_m[i], b.y_m[i] - a.y_m[i]) / dt;
  return v;
}

double average_flow_stress_N_per_m(const std::vector<Observables>& samples, double lo, double hi) {
  double sum = 0;
  int count = 0;
  for (const Observables& o : samples)
    if (o.strain >= lo && o.strain <= hi) {
      sum += o.stress_N_per_m;
      ++count;
    }
  return count ? sum / count : NAN;
}

double substrate_dissipation_fraction(const WorldState& a, const WorldState& b) {
  const Params& p = a.params;
  const std::vector<double> v = mean_speed_m_per_s(a, b);
  double p_gs = 0;
  for (size_t i = 0; i < v.size(); ++i) {
    const double m = a.species[i] == Species::Large ? p.mass_large_kg : p.mass_small_kg;
    p_gs += m * p.gravity_m_per_s2 * p.mu_substrate * v[i];
  }
  const double p_in = 0.5 * (a.bar_force_N + b.bar_force_N) * p.bar_velocity_m_per_s();
  return p_in > 0 ? p_gs / p_in : NAN;
}

}  // namespace pillar::measure
