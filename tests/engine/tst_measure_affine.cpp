// The Falk-Langer affine fit (docs/model.md §4 and §6): an imposed affine map is recovered exactly,
// a rotation gives zero strain, simple and pure shear give the analytic eta_s, and noise of known
// variance gives the expected D2min within its statistical error.
#include <QtTest>

#include <Eigen/Dense>
#include <cmath>

#include "pillar/measure.h"
#include "pillar/random.h"
#include "test_random.h"

namespace {
struct Points {
  std::vector<double> x, y;
};
// A jittered triangular lattice of spacing 1 (about 6 neighbours within 1.25).
Points lattice(int rows, int cols, double jitter, std::uint64_t seed) {
  pillar::Random rng(seed);
  Points p;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      p.x.push_back(c + 0.5 * (r % 2) + jitter * (rng.uniform() - 0.5));
      p.y.push_back(r * std::sqrt(3.0) / 2 + jitter * (rng.uniform() - 0.5));
    }
  return p;
}
Points map(const Points& p, double a, double b, double c, double d, double tx, double ty) {
  Points q;
  for (size_t i = 0; i < p.x.size(); ++i) {
    q.x.push_back(a * p.x[i] + b * p.y[i] + tx);
    q.y.push_back(c * p.x[i] + d * p.y[i] + ty);
  }
  return q;
}
}  // namespace

class TstMeasureAffine : public QObject {
  Q_OBJECT
 private slots:
  void affineMapIsRecoveredExactly() {
    const Points a = lattice(20, 20, 0.2, 1);
    const Points b = map(a, 1.03, 0.02, -0.05, 0.97, 3.0, -1.0);
    const auto fit = pillar::measure::affine_fit(a.x, a.y, b.x, b.y, 1.25, 2.0);
    int fitted = 0;
    for (size_t i = 0; i < a.x.size(); ++i) {
      if (!std::isfinite(fit.d2min_m2[i])) continue;
      ++fitted;
      QVERIFY(fit.d2min_m2[i] < 1e-24);
      QVERIFY(std::abs(fit.J[4 * i] - 1.03) < 1e-12 && std::abs(fit.J[4 * i + 1] - 0.02) < 1e-12);
      QVERIFY(std::abs(fit.J[4 * i + 2] + 0.05) < 1e-12 && std::abs(fit.J[4 * i + 3] - 0.97) < 1e-12);
    }
    QVERIFY(fitted > 350);
  }

  void rotationGivesNoStrain() {
    const Points a = lattice(15, 15, 0.2, 2);
    const double t = 0.7;
    const Points b = map(a, std::cos(t), -std::sin(t), std::sin(t), std::cos(t), 0.5, 0.5);
    const auto fit = pillar::measure::affine_fit(a.x, a.y, b.x, b.y, 1.25, 1.0);
    for (size_t i = 0; i < a.x.size(); ++i) {
      if (!std::isfinite(fit.eta_s[i])) continue;
      QVERIFY(std::abs(fit.eta_s[i]) < 1e-12);
      QVERIFY(std::abs(fit.eta_m[i]) < 1e-12);
    }
  }

  void simpleAndPureShear() {
    const Points a = lattice(15, 15, 0.2, 3);
    const double g = 0.1;  // simple shear: eta_s = (g/2) sqrt(1 + g^2/4)
    auto fit = pillar::measure::affine_fit(a.x, a.y, map(a, 1, g, 0, 1, 0, 0).x, map(a, 1, g, 0, 1, 0, 0).y, 1.25, 0.5);
    const double expected_simple = 0.5 * g * std::sqrt(1 + g * g / 4);
    const double e = 0.04;  // pure shear diag(1+e, 1-e): eta_s = e, eta_m = e^2/2
    const Points b = map(a, 1 + e, 0, 0, 1 - e, 0, 0);
    auto pure = pillar::measure::affine_fit(a.x, a.y, b.x, b.y, 1.25, 0.5);
    for (size_t i = 0; i < a.x.size(); ++i) {
      if (!std::isfinite(fit.eta_s[i])) continue;
      QVERIFY(std::abs(fit.eta_s[i] - expected_simple) < 1e-12);
      QVERIFY(std::abs(fit.j2_per_s[i] - expected_simple / 0.5) < 1e-11);
      QVERIFY(std::abs(pure.eta_s[i] - e) < 1e-12);
      QVERIFY(std::abs(pure.eta_m[i] - e * e / 2) < 1e-12);
    }
  }

  void tooFewNeighboursGetNoValue() {
    const std::vector<double> x{0, 1, 10, 10.5, 30}, y{0, 0, 0, 0.1, 0};
    auto fit = pillar::measure::affine_fit(x, y, x, y, 1.25, 1.0);
    for (double v : fit.d2min_m2) QVERIFY(std::isnan(v));
  }

  // Independent Gaussian noise of variance s^2 per coordinate on the later frame. For grain i
  // with neighbour matrix M (N_i x 2, rows d_j) and P = M (M^T M)^-1 M^T, the residual noise
  // e_j = n_j - n_i has covariance s^2 (I + 1 1^T) per component, so
  // E[D2min_i] = (2 s^2 / N_i) [ (N_i - 2) + (N_i - 1^T P 1) ].
  void noiseGivesExpectedD2min() {
    const Points a = lattice(40, 40, 0.3, 4);
    const double s = 0.01;
    pillar::Random rng(9);
    double measured = 0, expected = 0, measured2 = 0;
    int samples = 0;
    for (int trial = 0; trial < 5; ++trial) {
      Points b = a;
      for (size_t i = 0; i < b.x.size(); ++i) {
        b.x[i] += s * scenes::gaussian(rng);
        b.y[i] += s * scenes::gaussian(rng);
      }
      const auto fit = pillar::measure::affine_fit(a.x, a.y, b.x, b.y, 1.25, 1.0);
      for (size_t i = 0; i < a.x.size(); ++i) {
        if (!std::isfinite(fit.d2min_m2[i])) continue;
        std::vector<std::pair<double, double>> d;
        for (size_t j = 0; j < a.x.size(); ++j)
          if (j != i && std::hypot(a.x[j] - a.x[i], a.y[j] - a.y[i]) < 1.25)
            d.push_back({a.x[j] - a.x[i], a.y[j] - a.y[i]});
        const int n = int(d.size());
        Eigen::MatrixXd M(n, 2);
        for (int k = 0; k < n; ++k) M.row(k) << d[k].first, d[k].second;
        const Eigen::MatrixXd P = M * (M.transpose() * M).inverse() * M.transpose();
        const double one_p_one = P.sum();
        expected += 2 * s * s / n * ((n - 2) + (n - one_p_one));
        measured += fit.d2min_m2[i];
        measured2 += fit.d2min_m2[i] * fit.d2min_m2[i];
        ++samples;
      }
    }
    const double mean = measured / samples, mean_expected = expected / samples;
    const double sem = std::sqrt((measured2 / samples - mean * mean) / samples);
    qInfo("mean D2min %.6g, expected %.6g, standard error %.3g", mean, mean_expected, sem);
    QVERIFY(std::abs(mean - mean_expected) < 4 * sem);
  }
};

QTEST_APPLESS_MAIN(TstMeasureAffine)
#include "tst_measure_affine.moc"
