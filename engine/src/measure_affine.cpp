// Falk-Langer local affine fit (Falk & Langer 1998; Shimizu, Ogata & Li 2007), docs/model.md §4:
// J = Y X^-1 with X = sum d d^T, Y = sum d' d^T over neighbours within R_c at the earlier frame;
// D2min = (1/N_i) sum |d' - J d|^2; eta = (J^T J - I)/2, eta_s = sqrt(Tr[(eta - eta_m I)^2]/2).
#include <cmath>

#include "pair_search.h"
#include "pillar/measure.h"

namespace pillar::measure {

AffineFit affine_fit(const std::vector<double>& x0, const std::vector<double>& y0,
                     const std::vector<double>& x1, const std::vector<double>& y1, double cutoff,
                     double dt_s) {
  const int n = int(x0.size());
  // Neighbour lists (CSR) at the earlier frame.
  std::vector<int> count(n + 1, 0), start, nb;
  std::vector<std::pair<int, int>> pairs;
  pairs.reserve(size_t(n) * 4);
  for_each_pair_within(x0, y0, cutoff, [&](int i, int j, double, double, double) {
    pairs.emplace_back(i, j);
    ++count[i];
    ++count[j];
  });
  start.assign(n + 1, 0);
  for (int i = 0; i < n; ++i) start[i + 1] = start[i] + count[i];
  nb.resize(start[n]);
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (auto [i, j] : pairs) {
    nb[fill[i]++] = j;
    nb[fill[j]++] = i;
  }
  AffineFit out;
  out.J.assign(size_t(n) * 4, NAN);
  out.eta_s.assign(n, NAN);
  out.eta_m.assign(n, NAN);
  out.j2_per_s.assign(n, NAN);
  out.d2min_m2.assign(n, NAN);
  out.neighbours.assign(n, 0);
  for (int i = 0; i < n; ++i) {
    const int ni = start[i + 1] - start[i];
    out.neighbours[i] = ni;
    if (ni < 3) continue;
    double xxx = 0, xxy = 0, xyy = 0, yxx = 0, yxy = 0, yyx = 0, yyy = 0;
    for (int k = start[i]; k < start[i + 1]; ++k) {
      const int j = nb[k];
      const double dx = x0[j] - x0[i], dy = y0[j] - y0[i];
      const double ex = x1[j] - x1[i], ey = y1[j] - y1[i];
      xxx += dx * dx;
      xxy += dx * dy;
      xyy += dy * dy;
      yxx += ex * dx;
      yxy += ex * dy;
      yyx += ey * dx;
      yyy += ey * dy;
    }
    const double det = xxx * xyy - xxy * xxy;
    if (!(det > 1e-10 * (xxx + xyy) * (xxx + xyy))) continue;  // collinear neighbours
    const double ixx = xyy / det, ixy = -xxy / det, iyy = xxx / det;  // X^-1 (symmetric)
    const double jxx = yxx * ixx + yxy * ixy, jxy = yxx * ixy + yxy * iyy;
    const double jyx = yyx * ixx + yyy * ixy, jyy = yyx * ixy + yyy * iyy;
    double d2 = 0;
    for (int k = start[i]; k < start[i + 1]; ++k) {
      const int j = nb[k];
      const double dx = x0[j] - x0[i], dy = y0[j] - y0[i];
      const double rx = x1[j] - x1[i] - (jxx * dx + jxy * dy);
      const double ry = y1[j] - y1[i] - (jyx * dx + jyy * dy);
      d2 += rx * rx + ry * ry;
    }
    // eta = (J^T J - I)/2
    const double exx = 0.5 * (jxx * jxx + jyx * jyx - 1), eyy = 0.5 * (jxy * jxy + jyy * jyy - 1);
    const double exy = 0.5 * (jxx * jxy + jyx * jyy);
    const double em = 0.5 * (exx + eyy);
    const double dxx = exx - em, dyy = eyy - em;
    const double es = std::sqrt(0.5 * (dxx * dxx + dyy * dyy + 2 * exy * exy));
    double* J = &out.J[size_t(i) * 4];
    J[0] = jxx;
    J[1] = jxy;
    J[2] = jyx;
    J[3] = jyy;
    out.eta_s[i] = es;
    out.eta_m[i] = em;
    out.j2_per_s[i] = dt_s > 0 ? es / dt_s : NAN;
    out.d2min_m2[i] = d2 / ni;
  }
  return out;
}

AffineFit affine_fit(const WorldState& a, const WorldState& b, double cutoff_m) {
  return affine_fit(a.x_m, a.y_m, b.x_m, b.y_m, cutoff_m, double(b.step - a.step) * a.params.dt_s);
}

}  // namespace pillar::measure
