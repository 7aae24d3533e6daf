#include "packing_system.h"

#include <algorithm>
#include <cmath>

namespace pillar {

PackingSystem::PackingSystem(std::vector<double> x, std::vector<double> y,
                             std::vector<double> radius, double box_x, double box_y)
    : x_(std::move(x)), y_(std::move(y)), r_(std::move(radius)), box_x_(box_x), box_y_(box_y) {
  for (int i = 0; i < size(); ++i) wrap(i);
  build_neighbours();
}

void PackingSystem::wrap(int i) {
  x_[i] -= box_x_ * std::floor(x_[i] / box_x_);
  y_[i] -= box_y_ * std::floor(y_[i] / box_y_);
  if (x_[i] >= box_x_) x_[i] = 0;  // rounding of -tiny + box
  if (y_[i] >= box_y_) y_[i] = 0;
}

void PackingSystem::move(int i, double dx, double dy) {
  x_[i] += dx;
  y_[i] += dy;
}

void PackingSystem::scale_box(double factor) {
  box_x_ *= factor;
  box_y_ *= factor;
  for (int i = 0; i < size(); ++i) {
    x_[i] *= factor;
    y_[i] *= factor;
  }
  build_neighbours();
}

bool PackingSystem::needs_rebuild() const {
  // Positions are not wrapped between rebuilds, so plain differences are displacements.
  const double limit2 = 0.25 * skin_ * skin_;
  const int n = size();
  const double* x = x_.data();
  const double* y = y_.data();
  const double* xr = x_ref_.data();
  const double* yr = y_ref_.data();
  double worst = 0;
  for (int i = 0; i < n; ++i) {
    const double dx = x[i] - xr[i], dy = y[i] - yr[i];
    worst = std::max(worst, dx * dx + dy * dy);
  }
  return worst > limit2;
}

void PackingSystem::build_neighbours() {
  const int n = size();
  for (int i = 0; i < n; ++i) wrap(i);
  x_ref_ = x_;
  y_ref_ = y_;
  pair_i_.clear();
  pair_j_.clear();
  const double rmax = n ? *std::max_element(r_.begin(), r_.end()) : 0.5;
  const double reach = 2 * rmax + skin_;
  auto consider = [&](int i, int j) {
    double dx = x_[i] - x_[j], dy = y_[i] - y_[j];
    dx -= box_x_ * std::round(dx / box_x_);
    dy -= box_y_ * std::round(dy / box_y_);
    const double cut = r_[i] + r_[j] + skin_;
    if (dx * dx + dy * dy < cut * cut) {
      pair_i_.push_back(i);
      pair_j_.push_back(j);
    }
  };
  all_pairs_ = box_x_ < 3 * reach || box_y_ < 3 * reach;
  if (all_pairs_) {
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) consider(i, j);
    return;
  }
  grid_.build(x_.data(), y_.data(), n, 0, box_x_, 0, box_y_, reach, true);
  for (int cy = 0; cy < grid_.ny; ++cy)
    for (int cx = 0; cx < grid_.nx; ++cx) {
      const int c = cy * grid_.nx + cx;
      for (int a = grid_.cell_start[c]; a < grid_.cell_start[c + 1]; ++a) {
        const int i = grid_.order[a];
        // Half stencil: own cell (j after i) and 4 forward neighbours, periodic.
        for (int b = a + 1; b < grid_.cell_start[c + 1]; ++b) consider(i, grid_.order[b]);
        static const int off[4][2] = {{1, 0}, {-1, 1}, {0, 1}, {1, 1}};
        for (const auto& o : off) {
          const int nxc = (cx + o[0] + grid_.nx) % grid_.nx, nyc = (cy + o[1]) % grid_.ny;
          const int d = nyc * grid_.nx + nxc;
          for (int b = grid_.cell_start[d]; b < grid_.cell_start[d + 1]; ++b)
            consider(i, grid_.order[b]);
        }
      }
    }
}

double PackingSystem::compute(std::vector<double>& fx, std::vector<double>& fy) {
  if (needs_rebuild()) build_neighbours();
  const int n = size();
  fx.assign(n, 0.0);
  fy.assign(n, 0.0);
  double energy = 0, virial = 0;
  const double hx = 0.5 * box_x_, hy = 0.5 * box_y_;
  const size_t np = pair_i_.size();
  for (size_t k = 0; k < np; ++k) {
    const int i = pair_i_[k], j = pair_j_[k];
    double dx = x_[i] - x_[j], dy = y_[i] - y_[j];
    // Minimum image; |dx| < 1.5 box holds since positions drift at most skin/2 between wraps.
    if (dx > hx) dx -= box_x_; else if (dx < -hx) dx += box_x_;
    if (dy > hy) dy -= box_y_; else if (dy < -hy) dy += box_y_;
    const double s = r_[i] + r_[j];
    const double r2 = dx * dx + dy * dy;
    if (r2 >= s * s) continue;
    const double q2 = s * s / r2, q6 = q2 * q2 * q2, q12 = q6 * q6;
    energy += q12 - 2 * q6 + 1;
    // -dU/dr * r = 12 (q12 - q6); force on i = -dU/dr * (dx,dy)/r
    const double minus_dudr_r = 12.0 * (q12 - q6);
    virial += minus_dudr_r;
    const double f_over_r = minus_dudr_r / r2;
    fx[i] += f_over_r * dx;
    fy[i] += f_over_r * dy;
    fx[j] -= f_over_r * dx;
    fy[j] -= f_over_r * dy;
  }
  virial_ = virial;
  return energy;
}

double PackingSystem::max_overlap() const {
  double worst = 0;
  for (size_t k = 0; k < pair_i_.size(); ++k) {
    const int i = pair_i_[k], j = pair_j_[k];
    double dx = x_[i] - x_[j], dy = y_[i] - y_[j];
    dx -= box_x_ * std::round(dx / box_x_);
    dy -= box_y_ * std::round(dy / box_y_);
    worst = std::max(worst, r_[i] + r_[j] - std::sqrt(dx * dx + dy * dy));
  }
  return worst;
}

double PackingSystem::area_fraction() const {
  double a = 0;
  for (double r : r_) a += M_PI * r * r;
  return a / (box_x_ * box_y_);
}

long PackingSystem::minimise(double energy_tolerance, long max_iterations) {
  const int n = size();
  // FIRE parameters (Bitzek et al. 2006); unit masses; dt in units of sqrt(m D^2/eps).
  const double dt_max = 0.05, f_inc = 1.1, f_dec = 0.5, alpha0 = 0.1, f_alpha = 0.99;
  const int n_min = 5;
  const double max_step = 0.05;  // D per iteration: tames the huge forces of random overlaps
  double dt = 0.005, alpha = alpha0;
  int since_negative = 0;
  std::vector<double> vx(n, 0.0), vy(n, 0.0), fx, fy;
  double e_prev = compute(fx, fy);
  long it = 0;
  int calm_iterations = 0;
  for (; it < max_iterations; ++it) {
    double power = 0, vnorm2 = 0, fnorm2 = 0;
    for (int i = 0; i < n; ++i) {
      power += fx[i] * vx[i] + fy[i] * vy[i];
      vnorm2 += vx[i] * vx[i] + vy[i] * vy[i];
      fnorm2 += fx[i] * fx[i] + fy[i] * fy[i];
    }
    if (power > 0) {
      const double mix = fnorm2 > 0 ? alpha * std::sqrt(vnorm2 / fnorm2) : 0.0;
      for (int i = 0; i < n; ++i) {
        vx[i] = (1 - alpha) * vx[i] + mix * fx[i];
        vy[i] = (1 - alpha) * vy[i] + mix * fy[i];
      }
      if (++since_negative > n_min) {
        dt = std::min(dt * f_inc, dt_max);
        alpha *= f_alpha;
      }
    } else {
      std::fill(vx.begin(), vx.end(), 0.0);
      std::fill(vy.begin(), vy.end(), 0.0);
      dt *= f_dec;
      alpha = alpha0;
      since_negative = 0;
    }
    for (int i = 0; i < n; ++i) {
      vx[i] += dt * fx[i];
      vy[i] += dt * fy[i];
      double sx = dt * vx[i], sy = dt * vy[i];
      const double s2 = sx * sx + sy * sy;
      if (s2 > max_step * max_step) {
        const double k = max_step / std::sqrt(s2);
        sx *= k;
        sy *= k;
        vx[i] *= k;
        vy[i] *= k;
      }
      move(i, sx, sy);
    }
    const double e = compute(fx, fy);
    // Energy per particle 1e-26 eps means overlaps below ~1e-13 D: nothing left to relax.
    if (e / n < 1e-26) {
      ++it;
      break;
    }
    // The study's criterion, demanded on 3 consecutive downhill iterations so that a FIRE
    // restart (velocities zeroed, tiny step) is not mistaken for convergence. (Asking for 10
    // gave the same packings for seeds 1-3 at N = 1000 but took 1.7-4x longer.)
    const double rel = std::abs(e - e_prev) / e;
    calm_iterations = (rel < energy_tolerance && power > 0) ? calm_iterations + 1 : 0;
    e_prev = e;
    if (calm_iterations >= 3) {
      ++it;
      break;
    }
  }
  for (int i = 0; i < n; ++i) wrap(i);
  return it;
}

}  // namespace pillar
