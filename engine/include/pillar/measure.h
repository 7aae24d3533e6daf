// The measurements of the study (docs/model.md §4). Each takes frames (WorldState: every trajectory
// frame is one) and returns plain arrays; SI inside, with the unit in every name. Grains for
// which a quantity is undefined get NaN. One implementation file per measurement.
#pragma once
#include <cstdint>
#include <vector>

#include "pillar/observables.h"
#include "pillar/world_state.h"

namespace pillar::measure {

// Position of the top bar in a frame (m).
double bar_top_y_m(const WorldState& s);
// The study's time interval tau (in R/v_c) as seconds of this run: the time the bar needs to
// travel tau R. With a bar speed-up S it is S times shorter (time-based outputs rescaled, §5).
double interval_s(const Params& p, double tau_R_over_vc);

// Mean speed over an interval: |r_i(b) - r_i(a)| / (t_b - t_a), (N) in m/s.
std::vector<double> mean_speed_m_per_s(const WorldState& a, const WorldState& b);

// Falk-Langer affine fit around every grain (neighbours within cutoff at frame a).
struct AffineFit {
  std::vector<double> J;            // (N x 4) J_xx, J_xy, J_yx, J_yy
  std::vector<double> eta_s;        // (N) deviatoric Lagrangian strain invariant
  std::vector<double> eta_m;        // (N) hydrostatic Lagrangian strain Tr(eta)/2
  std::vector<double> j2_per_s;     // (N) eta_s / dt (1/s; in v_c/R: times R/v_c)
  std::vector<double> d2min_m2;     // (N) D2min (m^2; in R^2: over R^2)
  std::vector<int> neighbours;      // (N) neighbour count N_i
};
// Grains with fewer than 3 neighbours or collinear ones get NaN (our choice, docs/model.md §4).
AffineFit affine_fit(const std::vector<double>& x0, const std::vector<double>& y0,
                     const std::vector<double>& x1, const std::vector<double>& y1,
                     double cutoff_m, double dt_s);
AffineFit affine_fit(const WorldState& a, const WorldState& b, double cutoff_m);

// Contact forces per grain, recomputed from positions and shear history.
struct ContactSegment {
  int i, j;
  double fn_N;
};
struct GrainForces {
  std::vector<double> fn_sum_N, fn_max_N, ft_sum_N;  // (N) grain-grain normal / tangential
  std::vector<double> substrate_N;                   // (N) |substrate friction|
  std::vector<ContactSegment> chains;                // grain-grain contacts (force chains)
  std::vector<double> top_bar_fn_N;                  // (N) normal force on the top bar
};
GrainForces grain_forces(const WorldState& s);

// Every contact of one grain, for the inspector. partner: the other grain, or kTopBar/kBottomBar.
inline constexpr int kTopBar = -1, kBottomBar = -2;
struct GrainContact {
  int partner;
  double fn_N;       // normal force on the grain (>= 0)
  double ft_N;       // tangential force on the grain, along t = z x n (n from partner to grain)
  bool sliding;      // |F_t| at the Coulomb limit mu_g F_n
};
struct GrainContacts {
  std::vector<GrainContact> contacts;
  double contact_fx_N = 0, contact_fy_N = 0;      // their sum
  double substrate_fx_N = 0, substrate_fy_N = 0;  // total force minus contact force
  bool stuck = false;                             // v = 0 and F = 0 after the sticking rule
};
GrainContacts grain_contacts(const WorldState& s, int grain);

// g(r) around small or large grains, r in bins of D. Non-periodic frames use central grains at
// least r_max from the bounding box of all centres, density N / box area; with a periodic box
// (box_x_m > 0) every grain is central and distances use the minimum image.
struct RadialDistribution {
  std::vector<double> r_D;        // bin centres (D)
  std::vector<double> g_small, g_large;
  int central_small = 0, central_large = 0;
};
RadialDistribution radial_distribution(const std::vector<double>& x, const std::vector<double>& y,
                                       const std::vector<Species>& species, double d_large_m,
                                       double r_max_D = 5.0, double bin_D = 0.02,
                                       double box_x_m = 0, double box_y_m = 0);

// The pillar outline: per slab of height one D, the leftmost and rightmost grain edge, rescaled
// by W0 and centred on the starting pillar (x - W0/2)/W0, (y - y_bottom)/W0.
struct Boundary {
  std::vector<double> y_over_W0, left_over_W0, right_over_W0;
};
Boundary boundary(const WorldState& s);

// Contact pressure along the top bar: force per length in bins of x/W across the width W.
struct PressureProfile {
  std::vector<double> x_over_W;     // bin centres in [-0.5, 0.5]
  std::vector<double> p_N_per_m;    // force per bar length in each bin
  double width_m = 0;
};
PressureProfile top_bar_pressure(const WorldState& s, int bins = 20);

// kappa = P_gs / P_in between two frames: P_gs = sum m_i g mu v_i with v_i the mean speed,
// P_in = <F_bar> v_bar with <F_bar> the mean of the two frames' bar force.
double substrate_dissipation_fraction(const WorldState& a, const WorldState& b);

// Mean sigma over samples with lo <= strain <= hi; NaN if none.
double average_flow_stress_N_per_m(const std::vector<Observables>& samples, double lo = 0.05,
                                   double hi = 0.2);

// Width of the strongest shear line (see measure_shear_width.cpp for the method).
struct ShearLine {
  double angle_deg = 0;     // from the horizontal; near +-45 deg to the compression axis
  double offset_m = 0;      // signed distance of the line from the pillar centre
  double width_D = 0;       // full width at half maximum of the J2 profile across it
  double peak_j2_per_s = 0; // peak of the profile above its baseline
  std::vector<double> profile_s_D, profile_j2_per_s;  // the profile across the line
};
ShearLine shear_line_width(const std::vector<double>& x, const std::vector<double>& y,
                           const std::vector<double>& j2_per_s, double d_large_m);

// The ballistic-to-diffusive crossover fit D2min/R^2 = 4 Theta eta_s - 4 Theta eta_c
// (1 - exp(-eta_s/eta_c)) on log-spaced bins of eta_s (Levenberg-Marquardt, Eigen).
struct CrossoverFit {
  double theta = 0, theta_error = 0;
  double eta_c = 0, eta_c_error = 0;
  int points = 0, bins = 0;
  bool converged = false;
  std::vector<double> bin_eta_s, bin_d2min_R2, bin_sem;
};
double crossover_model(double eta_s, double theta, double eta_c);
// The cloud over frames spaced `frame_interval_tau` R/v_c apart: start times every
// `start_frames` frames (at most 8 per interval), intervals of `lag` frames for each lag given.
// Appends (eta_s, D2min/R^2) of every grain with a value.
void crossover_cloud(const std::vector<const WorldState*>& frames, int start_frames,
                     const std::vector<int>& lags, std::vector<double>& eta_s, std::vector<double>& d2min_R2);
CrossoverFit fit_crossover(const std::vector<double>& eta_s, const std::vector<double>& d2min_R2);

}  // namespace pillar::measure
