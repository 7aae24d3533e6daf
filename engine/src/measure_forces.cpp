// Contact forces per grain (docs/model.md §4), recomputed from positions and the shear history of the
// frame with the engine's contact law: F_n = k_n delta, F_t = -k_t u (2 k_n, 2 k_t on bars). The
// substrate friction is the difference between the frame's total force and the contact force.
#include <algorithm>
#include <cmath>
#include <utility>

#include "pair_search.h"
#include "pillar/measure.h"

namespace pillar::measure {

GrainForces grain_forces(const WorldState& s) {
  const Params& p = s.params;
  const int n = int(s.x_m.size());
  GrainForces g;
  g.fn_sum_N.assign(n, 0.0);
  g.fn_max_N.assign(n, 0.0);
  g.ft_sum_N.assign(n, 0.0);
  g.substrate_N.assign(n, 0.0);
  g.top_bar_fn_N.assign(n, 0.0);
  std::vector<double> cx(n, 0.0), cy(n, 0.0);  // contact force vector per grain
  double r_max = 0;
  for (double r : s.radius_m) r_max = std::max(r_max, r);
  // Shear history of each pair, looked up by (i, j) in the sorted contact records.
  size_t k = 0;
  std::vector<std::pair<int, int>> in_contact;
  for_each_pair_within(s.x_m, s.y_m, 2 * r_max, [&](int i, int j, double, double, double) {
    in_contact.emplace_back(i, j);
  });
  std::sort(in_contact.begin(), in_contact.end());
  const double kn = p.k_n_N_per_m, kt = p.k_t_N_per_m();
  for (auto [i, j] : in_contact) {
    const double dx = s.x_m[i] - s.x_m[j], dy = s.y_m[i] - s.y_m[j], r = std::hypot(dx, dy);
    const double delta = s.radius_m[i] + s.radius_m[j] - r;
    if (delta <= 0) continue;
    while (k < s.contacts.size() && std::make_pair(s.contacts[k].i, s.contacts[k].j) < std::make_pair(i, j)) ++k;
    double ux = 0, uy = 0;
    if (k < s.contacts.size() && s.contacts[k].i == i && s.contacts[k].j == j) {
      ux = s.contacts[k].ut_x;
      uy = s.contacts[k].ut_y;
    }
    const double fn = kn * delta, nx = dx / r, ny = dy / r;
    const double ftx = -kt * ux, fty = -kt * uy, ft = std::hypot(ftx, fty);
    for (int a : {i, j}) {
      g.fn_sum_N[a] += fn;
      g.fn_max_N[a] = std::max(g.fn_max_N[a], fn);
      g.ft_sum_N[a] += ft;
    }
    cx[i] += fn * nx + ftx;
    cy[i] += fn * ny + fty;
    cx[j] -= fn * nx + ftx;
    cy[j] -= fn * ny + fty;
    g.chains.push_back({i, j, fn});
  }
  const double top = bar_top_y_m(s), bottom = s.bar_bottom_y_m;
  for (int i = 0; i < n; ++i) {
    const double dt_top = s.radius_m[i] - (top - s.y_m[i]);
    const double dt_bot = s.radius_m[i] - (s.y_m[i] - bottom);
    if (dt_top > 0) {
      g.top_bar_fn_N[i] = 2 * kn * dt_top;
      cy[i] -= 2 * kn * dt_top;
      cx[i] += -2 * kt * s.ut_top_m[i];
    }
    if (dt_bot > 0) {
      cy[i] += 2 * kn * dt_bot;
      cx[i] += -2 * kt * s.ut_bottom_m[i];
    }
    if (!s.fx_N.empty()) g.substrate_N[i] = std::hypot(s.fx_N[i] - cx[i], s.fy_N[i] - cy[i]);
  }
  return g;
}

GrainContacts grain_contacts(const WorldState& s, int i) {
  GrainContacts out;
  const int n = int(s.x_m.size());
  if (i < 0 || i >= n) return out;
  const Params& p = s.params;
  const double kn = p.k_n_N_per_m, kt = p.k_t_N_per_m(), mu = p.mu_grain;
  auto add = [&](int partner, double fn, double ft, double nx, double ny) {
    // At the limit the engine keeps |F_t| = mu F_n up to round-off.
    out.contacts.push_back({partner, fn, ft, std::abs(ft) >= mu * fn * (1 - 1e-9) && fn > 0});
    out.contact_fx_N += fn * nx - ft * ny;
    out.contact_fy_N += fn * ny + ft * nx;
  };
  for (int j = 0; j < n; ++j) {
    if (j == i) continue;
    const double dx = s.x_m[i] - s.x_m[j], dy = s.y_m[i] - s.y_m[j];
    const double reach = s.radius_m[i] + s.radius_m[j];
    if (std::abs(dx) >= reach || std::abs(dy) >= reach) continue;
    const double r = std::hypot(dx, dy), delta = reach - r;
    if (delta <= 0) continue;
    const double nx = dx / r, ny = dy / r;
    // History is stored for (min, max) with n from the larger index to the smaller one's side.
    const int a = std::min(i, j), b = std::max(i, j);
    double ux = 0, uy = 0;  // the records are sorted by (i, j)
    const auto rec = std::lower_bound(s.contacts.begin(), s.contacts.end(), std::make_pair(a, b),
                                      [](const ContactRecord& c, const std::pair<int, int>& key) {
                                        return std::make_pair(c.i, c.j) < key;
                                      });
    if (rec != s.contacts.end() && rec->i == a && rec->j == b) {
      ux = rec->ut_x;
      uy = rec->ut_y;
    }
    // u is the pair's history seen from its i (= a); the force on a is -k_t u, on b +k_t u.
    const double sign = (i == a) ? 1.0 : -1.0;
    const double ftx = -sign * kt * ux, fty = -sign * kt * uy;
    add(j, kn * delta, -ny * ftx + nx * fty, nx, ny);
  }
  const double top = bar_top_y_m(s), bottom = s.bar_bottom_y_m;
  const double d_top = s.radius_m[i] - (top - s.y_m[i]);
  const double d_bottom = s.radius_m[i] - (s.y_m[i] - bottom);
  // Bars: n points from the bar to the grain; t = z x n.
  if (d_top > 0) add(kTopBar, 2 * kn * d_top, -2 * kt * s.ut_top_m[i], 0.0, -1.0);     // t = (1, 0)
  if (d_bottom > 0) add(kBottomBar, 2 * kn * d_bottom, 2 * kt * s.ut_bottom_m[i], 0.0, 1.0);  // t = (-1, 0)
  if (!s.fx_N.empty()) {
    out.substrate_fx_N = s.fx_N[i] - out.contact_fx_N;
    out.substrate_fy_N = s.fy_N[i] - out.contact_fy_N;
    out.stuck = s.vx_m_per_s[i] == 0.0 && s.vy_m_per_s[i] == 0.0 && s.fx_N[i] == 0.0 && s.fy_N[i] == 0.0;
  }
  return out;
}

}  // namespace pillar::measure
