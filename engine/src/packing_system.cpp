#include "packing_system.h"

#include "parallel.h"
#include "pillar/errors.h"

#include <algorithm>
#include <cmath>

namespace pillar {

PackingSystem::PackingSystem(std::vector<double> x, std::vector<double> y,
                             std::vector<double> radius, double box_x, double box_y, int threads)
    : x_(std::move(x)), y_(std::move(y)), r_(std::move(radius)), box_x_(box_x), box_y_(box_y),
      pool_(&shared_pool(threads)) {
  original_.resize(x_.size());
  for (int i = 0; i < size(); ++i) original_[i] = i;
  vx_.assign(x_.size(), 0.0);
  vy_.assign(x_.size(), 0.0);
  for (int i = 0; i < size(); ++i) wrap(i);
  build_neighbours();
}

void PackingSystem::sort_by_cells() {
  const int n = size();
  auto permute = [&](auto& v) {
    std::remove_reference_t<decltype(v)> out(v.size());
    for (int k = 0; k < n; ++k) out[k] = v[grid_.order[k]];
    v.swap(out);
  };
  permute(x_);
  permute(y_);
  permute(r_);
  permute(original_);
  permute(vx_);
  permute(vy_);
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
    build_incidence();
    return;
  }
  grid_.build(x_.data(), y_.data(), n, 0, box_x_, 0, box_y_, reach, true);
  sort_by_cells();
  grid_.build(x_.data(), y_.data(), n, 0, box_x_, 0, box_y_, reach, true);
  x_ref_ = x_;
  y_ref_ = y_;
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
  build_incidence();
}

void PackingSystem::build_incidence() {
  incidence_.build(size(), pair_i_.size(), [&](size_t k, int& i, int& j) {
    i = pair_i_[k];
    j = pair_j_[k];
  });
}

bool PackingSystem::pair_term(size_t k, double hx, double hy, PairTerm& t) const {
  const int i = pair_i_[k], j = pair_j_[k];
  double dx = x_[i] - x_[j], dy = y_[i] - y_[j];
  // Minimum image; |dx| < 1.5 box holds since positions drift at most skin/2 between wraps.
  if (dx > hx) dx -= box_x_; else if (dx < -hx) dx += box_x_;
  if (dy > hy) dy -= box_y_; else if (dy < -hy) dy += box_y_;
  const double s = r_[i] + r_[j];
  const double r2 = dx * dx + dy * dy;
  if (r2 >= s * s) return false;
  const double q2 = s * s / r2, q6 = q2 * q2 * q2, q12 = q6 * q6;
  t.energy = q12 - 2 * q6 + 1;
  // -dU/dr * r = 12 (q12 - q6); force on i = -dU/dr * (dx,dy)/r
  t.virial = 12.0 * (q12 - q6);
  const double f_over_r = t.virial / r2;
  t.fx = f_over_r * dx;
  t.fy = f_over_r * dy;
  return true;
}

double PackingSystem::compute(std::vector<double>& fx, std::vector<double>& fy) {
  if (needs_rebuild()) build_neighbours();
  const int n = size();
  const double hx = 0.5 * box_x_, hy = 0.5 * box_y_;
  const long np = long(pair_i_.size());
  if (pool_->size() == 1) return compute_one_thread(fx, fy);
  pair_fx_.resize(np);
  pair_fy_.resize(np);
  pair_energy_.resize(np);
  pair_virial_.resize(np);
  // Pass 1, over pairs: the force of each pair on its i.
  parallel_for(*pool_, size_t(np), [&](size_t k0, size_t k1) {
    PairTerm t;
    for (size_t k = k0; k < k1; ++k) {
      if (!pair_term(k, hx, hy, t)) t = PairTerm{};
      pair_fx_[k] = t.fx;
      pair_fy_[k] = t.fy;
      pair_energy_[k] = t.energy;
      pair_virial_[k] = t.virial;
    }
  });
  // Pass 2, over grains: each grain adds its pair forces in pair order.
  fx.resize(n);
  fy.resize(n);
  parallel_for(*pool_, size_t(n), [&](size_t i0, size_t i1) {
  for (size_t i = i0; i < i1; ++i) {
    double sx = 0, sy = 0;
    for (int a = incidence_.start[i]; a < incidence_.start[i + 1]; ++a) {
      const int code = incidence_.entries[a], k = code >> 1;
      if (code & 1) {
        sx -= pair_fx_[k];
        sy -= pair_fy_[k];
      } else {
        sx += pair_fx_[k];
        sy += pair_fy_[k];
      }
    }
    fx[i] = sx;
    fy[i] = sy;
  }
  });
  const auto sums = deterministic_sums<2>(*pool_, size_t(np), [&](size_t k, std::array<double, 2>& acc) {
    acc[0] += pair_energy_[k];
    acc[1] += pair_virial_[k];
  });
  virial_ = sums[1];
  return sums[0];
}

// The same sums as compute() on several threads, in one pass: each grain's force gets its pairs'
// contributions in pair order (as the per-grain gather adds them), and the energy and virial are
// summed in the same blocks of pairs. About 1.3x faster than the two passes on one core.
double PackingSystem::compute_one_thread(std::vector<double>& fx, std::vector<double>& fy) {
  const int n = size();
  const double hx = 0.5 * box_x_, hy = 0.5 * box_y_;
  const size_t np = pair_i_.size();
  fx.assign(n, 0.0);
  fy.assign(n, 0.0);
  double energy = 0, virial = 0;
  for (size_t b0 = 0; b0 < np; b0 += kReductionBlock) {
    double block_energy = 0, block_virial = 0;
    PairTerm t;
    for (size_t k = b0; k < std::min(np, b0 + kReductionBlock); ++k) {
      if (!pair_term(k, hx, hy, t)) continue;
      block_energy += t.energy;
      block_virial += t.virial;
      fx[pair_i_[k]] += t.fx;
      fy[pair_i_[k]] += t.fy;
      fx[pair_j_[k]] -= t.fx;
      fy[pair_j_[k]] -= t.fy;
    }
    energy += block_energy;
    virial += block_virial;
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

long PackingSystem::minimise(double energy_tolerance, const std::function<bool()>& cancelled,
                             long max_iterations) {
  const int n = size();
  // FIRE parameters (Bitzek et al. 2006); unit masses; dt in units of sqrt(m D^2/eps).
  const double dt_max = 0.05, f_inc = 1.1, f_dec = 0.5, alpha0 = 0.1, f_alpha = 0.99;
  const int n_min = 5;
  const double max_step = 0.05;  // D per iteration: tames the huge forces of random overlaps
  double dt = 0.005, alpha = alpha0;
  int since_negative = 0;
  std::fill(vx_.begin(), vx_.end(), 0.0);
  std::fill(vy_.begin(), vy_.end(), 0.0);
  std::vector<double>& vx = vx_;
  std::vector<double>& vy = vy_;
  std::vector<double> fx, fy;
  double e_prev = compute(fx, fy);
  long it = 0;
  int calm_iterations = 0;
  for (; it < max_iterations; ++it) {
    if (cancelled && it % kCancelCheckIterations == 0 && cancelled()) throw Cancelled("the packing was cancelled");
    const auto norms = deterministic_sums<3>(*pool_, size_t(n), [&](size_t i, std::array<double, 3>& acc) {
      acc[0] += fx[i] * vx[i] + fy[i] * vy[i];
      acc[1] += vx[i] * vx[i] + vy[i] * vy[i];
      acc[2] += fx[i] * fx[i] + fy[i] * fy[i];
    });
    const double power = norms[0], vnorm2 = norms[1], fnorm2 = norms[2];
    double keep = 1.0, mix = 0.0;  // v <- keep v + mix F
    if (power > 0) {
      keep = 1 - alpha;
      mix = fnorm2 > 0 ? alpha * std::sqrt(vnorm2 / fnorm2) : 0.0;
      if (++since_negative > n_min) {
        dt = std::min(dt * f_inc, dt_max);
        alpha *= f_alpha;
      }
    } else {
      keep = 0.0;
      dt *= f_dec;
      alpha = alpha0;
      since_negative = 0;
    }
    parallel_for(*pool_, size_t(n), [&](size_t i0, size_t i1) {
    for (size_t i = i0; i < i1; ++i) {
      if (keep == 0.0) {
        vx[i] = vy[i] = 0.0;
      } else {
        vx[i] = keep * vx[i] + mix * fx[i];
        vy[i] = keep * vy[i] + mix * fy[i];
      }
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
      move(int(i), sx, sy);
    }
    });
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
