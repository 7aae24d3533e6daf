// The ballistic-to-diffusive crossover fit (docs/model.md §4). The (eta_s, D2min/R^2) cloud spans
// decades and is heavy-tailed, so (our choice) it is reduced to log-spaced bins of eta_s
// (6 per decade, at least 5 points each): mean eta_s, mean D2min and the standard error of that
// mean. The model is fitted to the bin means with residuals divided by their standard errors,
// by Levenberg-Marquardt (Eigen's unsupported NonLinearOptimization, MINPACK's lmder), in
// log-parameters so Theta and eta_c stay positive. Standard errors: s^2 (J^T J)^-1 with
// s^2 = chi^2 / (bins - 2), mapped back from the log-parameters. Grains with eta_s below 1e-8
// (stuck grains, whose fitted strain is round-off, ~1e-19) carry no signal and are left out.
#include <Eigen/Dense>
#include <unsupported/Eigen/NonLinearOptimization>

#include <cmath>

#include "pillar/measure.h"

namespace pillar::measure {

double crossover_model(double eta, double theta, double eta_c) {
  return 4 * theta * eta - 4 * theta * eta_c * (-std::expm1(-eta / eta_c));
}

namespace {
struct Residuals {
  using Scalar = double;
  const std::vector<double>& eta;
  const std::vector<double>& y;
  const std::vector<double>& sem;
  int inputs() const { return 2; }
  int values() const { return int(eta.size()); }
  int operator()(const Eigen::VectorXd& p, Eigen::VectorXd& r) const {
    const double theta = std::exp(p[0]), eta_c = std::exp(p[1]);
    for (int k = 0; k < values(); ++k) r[k] = (crossover_model(eta[k], theta, eta_c) - y[k]) / sem[k];
    return 0;
  }
  int df(const Eigen::VectorXd& p, Eigen::MatrixXd& jac) const {
    const double theta = std::exp(p[0]), eta_c = std::exp(p[1]);
    for (int k = 0; k < values(); ++k) {
      const double u = eta[k] / eta_c, e = std::exp(-u);
      jac(k, 0) = crossover_model(eta[k], theta, eta_c) / sem[k];  // d/d ln(theta)
      jac(k, 1) = eta_c * (-4 * theta * (1 - e) + 4 * theta * u * e) / sem[k];  // d/d ln(eta_c)
    }
    return 0;
  }
};
}  // namespace

void crossover_cloud(const std::vector<const WorldState*>& frames, int start_frames, const std::vector<int>& lags,
                     std::vector<double>& eta, std::vector<double>& d2) {
  if (frames.empty()) return;
  const double D = frames.front()->params.diameter_large_m, R2 = 0.25 * D * D;
  for (int lag : lags) {
    int starts = 0;
    for (int a = 0; a + lag < int(frames.size()) && starts < 8; a += std::max(1, start_frames), ++starts) {
      const AffineFit fit = affine_fit(*frames[a], *frames[a + lag], 1.25 * D);
      for (size_t i = 0; i < fit.eta_s.size(); ++i)
        if (std::isfinite(fit.d2min_m2[i])) {
          eta.push_back(fit.eta_s[i]);
          d2.push_back(fit.d2min_m2[i] / R2);
        }
    }
  }
}

CrossoverFit fit_crossover(const std::vector<double>& eta_s, const std::vector<double>& d2) {
  CrossoverFit fit;
  const double eta_floor = 1e-8;
  double lo = INFINITY, hi = -INFINITY;
  for (size_t i = 0; i < eta_s.size(); ++i)
    if (eta_s[i] > eta_floor && std::isfinite(d2[i]) && std::isfinite(eta_s[i])) {
      lo = std::min(lo, eta_s[i]);
      hi = std::max(hi, eta_s[i]);
      ++fit.points;
    }
  if (fit.points < 20 || !(hi > lo)) return fit;
  const double per_decade = 6;
  const int bins = std::max(1, int(std::ceil(std::log10(hi / lo) * per_decade)));
  std::vector<double> se(bins, 0), sy(bins, 0), syy(bins, 0), cnt(bins, 0);
  for (size_t i = 0; i < eta_s.size(); ++i) {
    if (!(eta_s[i] > eta_floor && std::isfinite(d2[i]) && std::isfinite(eta_s[i]))) continue;
    const int b = std::min(bins - 1, int(std::log10(eta_s[i] / lo) * per_decade));
    se[b] += eta_s[i];
    sy[b] += d2[i];
    syy[b] += d2[i] * d2[i];
    cnt[b] += 1;
  }
  for (int b = 0; b < bins; ++b) {
    if (cnt[b] < 5) continue;
    const double mean = sy[b] / cnt[b];
    const double var = std::max(0.0, (syy[b] - cnt[b] * mean * mean) / (cnt[b] - 1));
    const double sem = std::sqrt(var / cnt[b]);
    if (!(sem > 0)) continue;
    fit.bin_eta_s.push_back(se[b] / cnt[b]);
    fit.bin_d2min_R2.push_back(mean);
    fit.bin_sem.push_back(sem);
  }
  fit.bins = int(fit.bin_eta_s.size());
  if (fit.bins < 3) return fit;
  // Start: Theta from the largest-strain bin (diffusive: D2 ~ 4 Theta eta), eta_c mid-range.
  Eigen::VectorXd p(2);
  p[0] = std::log(std::max(1e-12, fit.bin_d2min_R2.back() / (4 * fit.bin_eta_s.back())));
  p[1] = std::log(std::sqrt(fit.bin_eta_s.front() * fit.bin_eta_s.back()));
  Residuals f{fit.bin_eta_s, fit.bin_d2min_R2, fit.bin_sem};
  Eigen::LevenbergMarquardt<Residuals> lm(f);
  lm.parameters.maxfev = 2000;
  const auto status = lm.minimize(p);
  fit.converged = status >= Eigen::LevenbergMarquardtSpace::RelativeReductionTooSmall &&
                  status <= Eigen::LevenbergMarquardtSpace::CosinusTooSmall;
  Eigen::VectorXd r(fit.bins);
  Eigen::MatrixXd jac(fit.bins, 2);
  f(p, r);
  f.df(p, jac);
  const double s2 = fit.bins > 2 ? r.squaredNorm() / (fit.bins - 2) : 1.0;
  const Eigen::Matrix2d normal = jac.transpose() * jac;
  const Eigen::Matrix2d cov = s2 * normal.inverse();
  fit.theta = std::exp(p[0]);
  fit.eta_c = std::exp(p[1]);
  fit.theta_error = fit.theta * std::sqrt(cov(0, 0));
  fit.eta_c_error = fit.eta_c * std::sqrt(cov(1, 1));
  return fit;
}

}  // namespace pillar::measure
