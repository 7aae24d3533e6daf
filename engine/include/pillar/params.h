// Every model parameter, in SI, with the study's defaults (docs/model.md §1 and §3).
// One value type for engine, CLI and GUI; validate() refuses anything out of range.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace pillar {

// Where the tangential force acts (docs/model.md §3).
enum class LeverArm : int {
  HalfDistance = 0,  // the study's: contact point at r_ij/2 from both centres (default)
  Radius = 1,        // LAMMPS gran/hooke/history: at R_i n from i and R_j n from j
};

struct Params {
  // Grains (docs/model.md §1).
  int n_grains = 1000;
  std::uint64_t seed = 1;
  double diameter_large_m = 6.35e-3;    // D = 1/4 inch
  double diameter_small_m = 4.7625e-3;  // d = 3/16 inch
  double grain_height_m = 1.905e-2;     // 3/4 inch; only enters k_n via Hertz
  double mass_large_kg = 0.80e-3;
  double mass_small_kg = 0.45e-3;

  // Contacts (docs/model.md §3).
  double k_n_N_per_m = 1.0e4;        // 10 N/mm
  double k_t_over_k_n = 2.0 / 7.0;   // k_t = (2/7) k_n
  double mu_grain = 0.2;             // grain-grain (and grain-bar) Coulomb coefficient mu_g
  double mu_substrate = 0.23;        // grain-substrate mu
  double gravity_m_per_s2 = 9.81;
  double normal_damping_N_s_per_m = 0.0;  // our choice: optional, off by default
  LeverArm lever_arm = LeverArm::HalfDistance;

  // Driving and integration.
  double bar_speed_m_per_s = 0.0254 / 300.0;  // v_c = 1/300 inch/s
  double bar_speedup = 1.0;                   // S: the bar moves at S v_c
  double dt_s = 1e-5;

  // Neighbour search (numerical only: results do not depend on it).
  double skin_over_D = 0.1;

  // Derived quantities.
  double k_t_N_per_m() const { return k_t_over_k_n * k_n_N_per_m; }
  double bar_velocity_m_per_s() const { return bar_speed_m_per_s * bar_speedup; }
  // Verlet stability limit 2/omega of the stiffest single contact: small-small grains
  // (m_eff = m_s/2, k_n) and small grain-bar (m_s, 2 k_n) both give omega^2 = 2 k_n / m_s;
  // tangential modes are softer (omega^2 <= 12/7 k_n / m_s).
  double dt_stability_limit_s() const;
  // Quasistatic bound 2 k_n v dt / (m g mu) with the lighter grain's mass (the stricter); above
  // kQuasistaticLimit the run is warned about (warnings()), and the app says so too.
  double quasistatic_ratio() const;
  static constexpr double kQuasistaticLimit = 0.05;
};

// Throws ParamError naming the first bad parameter, its value and the allowed range.
void validate(const Params& p);
// Warnings that do not stop a run (quasistatic bound above kQuasistaticLimit, ...).
std::vector<std::string> warnings(const Params& p);

}  // namespace pillar
