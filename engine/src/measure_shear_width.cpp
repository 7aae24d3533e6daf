// Width of the strongest shear line in a J2 field (docs/model.md §4, our choice of method):
//  1. Line search: for line angles 25..65 and 115..155 degrees from the horizontal (within 20
//     degrees of +-45 to the vertical compression axis), in 1-degree steps, bin the grains by
//     signed distance s from a line through the pillar centre (bins of D/2) and take the angle
//     and offset whose band |s - offset| < D has the largest mean J2.
//  2. Profile: mean J2 in bins of D/4 across that line, within 6 D of it.
//  3. Baseline: the median of the profile beyond 3 D; width: the full width at half of the peak
//     above the baseline, with linear interpolation, in units of D.
#include <algorithm>
#include <cmath>

#include "pillar/measure.h"

namespace pillar::measure {

ShearLine shear_line_width(const std::vector<double>& x, const std::vector<double>& y,
                           const std::vector<double>& j2, double D) {
  ShearLine best;
  double cx = 0, cy = 0;
  int n = 0;
  for (size_t i = 0; i < x.size(); ++i)
    if (std::isfinite(j2[i])) {
      cx += x[i];
      cy += y[i];
      ++n;
    }
  if (n < 10) return best;
  cx /= n;
  cy /= n;
  double best_score = -INFINITY;
  const double bin = 0.5 * D;
  for (int a = 25; a <= 155; ++a) {
    if (a > 65 && a < 115) continue;
    const double th = a * M_PI / 180, nx = -std::sin(th), ny = std::cos(th);
    double smin = INFINITY, smax = -INFINITY;
    for (size_t i = 0; i < x.size(); ++i) {
      const double s = (x[i] - cx) * nx + (y[i] - cy) * ny;
      smin = std::min(smin, s);
      smax = std::max(smax, s);
    }
    const int bins = int((smax - smin) / bin) + 1;
    std::vector<double> sum(bins, 0.0), cnt(bins, 0.0);
    for (size_t i = 0; i < x.size(); ++i) {
      if (!std::isfinite(j2[i])) continue;
      const int b = int(((x[i] - cx) * nx + (y[i] - cy) * ny - smin) / bin);
      sum[b] += j2[i];
      cnt[b] += 1;
    }
    // Bands of 4 bins (2 D wide), ignoring the outermost 2 D where the band is short.
    for (int b = 4; b + 8 <= bins; ++b) {
      double s4 = 0, c4 = 0;
      for (int k = 0; k < 4; ++k) {
        s4 += sum[b + k];
        c4 += cnt[b + k];
      }
      if (c4 < 8) continue;
      const double score = s4 / c4;
      if (score > best_score) {
        best_score = score;
        best.angle_deg = a;
        best.offset_m = smin + (b + 2) * bin;
      }
    }
  }
  if (!std::isfinite(best_score)) return best;
  // Profile across the chosen line.
  const double th = best.angle_deg * M_PI / 180, nx = -std::sin(th), ny = std::cos(th);
  const double pbin = 0.25 * D, reach = 6 * D;
  const int pbins = int(2 * reach / pbin);
  std::vector<double> sum(pbins, 0.0), cnt(pbins, 0.0);
  for (size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(j2[i])) continue;
    const double s = (x[i] - cx) * nx + (y[i] - cy) * ny - best.offset_m;
    if (std::abs(s) >= reach) continue;
    const int b = std::clamp(int((s + reach) / pbin), 0, pbins - 1);
    sum[b] += j2[i];
    cnt[b] += 1;
  }
  std::vector<double> outer;
  for (int b = 0; b < pbins; ++b) {
    const double s = -reach + (b + 0.5) * pbin;
    const double v = cnt[b] > 0 ? sum[b] / cnt[b] : NAN;
    best.profile_s_D.push_back(s / D);
    best.profile_j2_per_s.push_back(v);
    if (std::abs(s) > 3 * D && std::isfinite(v)) outer.push_back(v);
  }
  if (outer.empty()) return best;
  std::nth_element(outer.begin(), outer.begin() + outer.size() / 2, outer.end());
  const double base = outer[outer.size() / 2];
  int peak = -1;
  for (int b = 0; b < pbins; ++b)
    if (std::isfinite(best.profile_j2_per_s[b]) && (peak < 0 || best.profile_j2_per_s[b] > best.profile_j2_per_s[peak]))
      peak = b;
  best.peak_j2_per_s = best.profile_j2_per_s[peak] - base;
  const double half = base + 0.5 * best.peak_j2_per_s;
  // Walks from the peak to the first bin at or below half height (empty bins are skipped) and
  // interpolates between it and the last bin above.
  auto crossing = [&](int dir) {
    int above = peak;
    for (int b = peak + dir; b >= 0 && b < pbins; b += dir) {
      const double v = best.profile_j2_per_s[b];
      if (!std::isfinite(v)) continue;
      if (v <= half) {
        const double v0 = best.profile_j2_per_s[above];
        const double f = (v0 - half) / (v0 - v);
        return best.profile_s_D[above] + f * (best.profile_s_D[b] - best.profile_s_D[above]);
      }
      above = b;
    }
    return best.profile_s_D[dir > 0 ? pbins - 1 : 0];
  };
  best.width_D = crossing(+1) - crossing(-1);
  return best;
}

}  // namespace pillar::measure
