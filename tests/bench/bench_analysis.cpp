// bench_analysis: wall time of each measurement at N = 1000, 16000 and 64000 grains, on one
// core. Frames are synthetic (a jittered triangular lattice at the jammed density, with random
// displacements for the later frame) so that no packing has to be generated. Prints CSV:
//   measure,n,ms     (the best of 5 repetitions)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>

#include "bench_common.h"
#include "pillar/measure.h"
#include "pillar/random.h"

namespace {
pillar::WorldState synthetic_frame(int n, std::uint64_t seed, const pillar::WorldState* before) {
  pillar::Random rng(seed);
  pillar::WorldState s;
  s.params.n_grains = n;
  const double D = s.params.diameter_large_m;
  const int cols = int(std::sqrt(n / 2.0)), rows = (n + cols - 1) / cols;
  const double a = 0.88 * D;  // spacing: neighbours at contact distance on average
  for (int k = 0; k < n; ++k) {
    const int r = k / cols, c = k % cols;
    const bool small = rng.uniform() < 0.5;
    double x = a * (c + 0.5 * (r % 2)), y = a * r * std::sqrt(3.0) / 2;
    if (before) {
      x = before->x_m[k] + 0.01 * D * (rng.uniform() - 0.5);
      y = before->y_m[k] + 0.01 * D * (rng.uniform() - 0.5) - 1e-4 * y;
    }
    s.x_m.push_back(x);
    s.y_m.push_back(y);
    s.radius_m.push_back(small ? 0.375 * D : 0.5 * D);
    s.species.push_back(small ? pillar::Species::Small : pillar::Species::Large);
  }
  for (auto* v : {&s.vx_m_per_s, &s.vy_m_per_s, &s.omega_rad_per_s, &s.fx_N, &s.fy_N, &s.torque_N_m,
                  &s.ut_top_m, &s.ut_bottom_m})
    v->assign(n, 0.0);
  s.width0_m = a * cols;
  s.bar_bottom_y_m = -0.5 * D;
  s.bar_top_y0_m = a * rows * std::sqrt(3.0) / 2;
  s.height0_m = s.bar_top_y0_m - s.bar_bottom_y_m;
  s.step = before ? before->step + 10000 : 0;
  s.bar_force_N = 1.0;
  return s;
}

double best_ms(const std::function<void()>& f) {
  double best = INFINITY;
  for (int k = 0; k < 5; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    best = std::min(best, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}
}  // namespace

int main(int argc, char** argv) {
  bench::check_options(argc, argv, {});
  std::printf("measure,n,ms\n");
  for (int n : {1000, 16000, 64000}) {
    const pillar::WorldState a = synthetic_frame(n, 1, nullptr);
    const pillar::WorldState b = synthetic_frame(n, 2, &a);
    const double D = a.params.diameter_large_m;
    volatile double sink = 0;
    pillar::measure::AffineFit fit;
    auto row = [&](const char* name, const std::function<void()>& f) {
      std::printf("%s,%d,%.3f\n", name, n, best_ms(f));
      std::fflush(stdout);
    };
    row("affine_fit", [&] { fit = pillar::measure::affine_fit(a, b, 1.25 * D); });
    row("mean_speed", [&] { sink = sink + pillar::measure::mean_speed_m_per_s(a, b)[0]; });
    row("grain_forces", [&] { sink = sink + pillar::measure::grain_forces(b).fn_sum_N[0]; });
    row("radial_distribution", [&] {
      sink = sink + pillar::measure::radial_distribution(a.x_m, a.y_m, a.species, D).g_large[50];
    });
    row("boundary", [&] { sink = sink + double(pillar::measure::boundary(b).y_over_W0.size()); });
    row("top_bar_pressure", [&] { sink = sink + pillar::measure::top_bar_pressure(b).width_m; });
    row("substrate_dissipation", [&] { sink = sink + pillar::measure::substrate_dissipation_fraction(a, b); });
    row("shear_line_width", [&] { sink = sink + pillar::measure::shear_line_width(a.x_m, a.y_m, fit.j2_per_s, D).width_D; });
    row("crossover_fit", [&] { sink = sink + pillar::measure::fit_crossover(fit.eta_s, fit.d2min_m2).theta; });
  }
  return 0;
}
