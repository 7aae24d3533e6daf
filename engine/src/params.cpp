#include <cmath>
#include <sstream>

#include "pillar/errors.h"
#include "pillar/param_info.h"
#include "pillar/params.h"

namespace pillar {

double Params::dt_stability_limit_s() const {
  const double omega_max = std::sqrt(2.0 * k_n_N_per_m / mass_small_kg);
  return 2.0 / omega_max;
}

double Params::quasistatic_ratio() const {
  const double static_friction_N = mass_small_kg * gravity_m_per_s2 * mu_substrate;
  if (static_friction_N <= 0.0) return INFINITY;
  return 2.0 * k_n_N_per_m * bar_velocity_m_per_s() * dt_s / static_friction_N;
}

namespace {
std::string fmt(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}
}  // namespace

void validate(const Params& p) {
  for (const ParamInfo& info : param_table()) {
    const double v = info.get(p);
    if (!std::isfinite(v) || v < info.min_value || v > info.max_value) {
      throw ParamError(info.name + " (--" + info.key + ") = " + fmt(v) + " " + info.unit +
                       " is out of range; allowed: " + fmt(info.min_value) + " to " +
                       fmt(info.max_value) + " " + info.unit);
    }
    if (info.integer && v != std::floor(v)) {
      throw ParamError(info.name + " (--" + info.key + ") = " + fmt(v) + " must be a whole number");
    }
  }
  if (p.diameter_small_m >= p.diameter_large_m) {
    throw ParamError("small diameter d = " + fmt(p.diameter_small_m) +
                     " m must be below the large diameter D = " + fmt(p.diameter_large_m) + " m");
  }
  if (p.lever_arm != LeverArm::HalfDistance && p.lever_arm != LeverArm::Radius) {
    throw ParamError("lever arm must be 'half' (the study's r_ij/2) or 'radius' (LAMMPS's)");
  }
  const double limit = p.dt_stability_limit_s();
  if (p.dt_s >= limit) {
    throw ParamError("time step dt (--dt) = " + fmt(p.dt_s) +
                     " s is beyond the stability limit of the stiffest contact, " + fmt(limit) +
                     " s = 2 sqrt(m_small / (2 k_n)); allowed: dt < " + fmt(limit) +
                     " s (the study uses 1e-5 s at k_n = 10 N/mm)");
  }
}

std::vector<std::string> warnings(const Params& p) {
  std::vector<std::string> out;
  const double q = p.quasistatic_ratio();
  if (q > Params::kQuasistaticLimit) {
    out.push_back("quasistatic bound 2 k_n v dt / (m g mu) = " + fmt(q) + " is above " +
                  fmt(Params::kQuasistaticLimit) + ": the bar's force step per time step is not small against "
                  "static friction (lower dt or the bar speed-up)");
  }
  if (p.dt_s > 0.2 * p.dt_stability_limit_s()) {
    out.push_back("dt = " + fmt(p.dt_s) + " s is above 1/5 of the single-contact stability limit " +
                  fmt(p.dt_stability_limit_s()) +
                  " s; grains with many contacts are stiffer and may blow up (the watchdog stops "
                  "the run if so)");
  }
  return out;
}

}  // namespace pillar
