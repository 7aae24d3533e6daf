// g(r), the crossover fit and the shear-line width on synthetic data with known answers.
#include <QtTest>

#include <cmath>

#include "pillar/measure.h"
#include "pillar/random.h"
#include "test_random.h"


class TstMeasureStats : public QObject {
  Q_OBJECT
 private slots:
  void idealGasIsOne() {
    pillar::Random rng(3);
    const double L = 100;  // box of 100 x 100 D, 20000 points: density 2 per D^2
    std::vector<double> x, y;
    std::vector<pillar::Species> sp;
    for (int i = 0; i < 20000; ++i) {
      x.push_back(rng.uniform() * L);
      y.push_back(rng.uniform() * L);
      sp.push_back(i % 2 ? pillar::Species::Small : pillar::Species::Large);
    }
    const auto g = pillar::measure::radial_distribution(x, y, sp, 1.0, 5.0, 0.1, L, L);
    double sum = 0;
    int count = 0;
    for (size_t b = 5; b < g.r_D.size(); ++b) {
      // Poisson error of a bin: 1/sqrt(expected count).
      const double expected = g.central_small * M_PI * 2 * g.r_D[b] * 0.1 * 2.0;
      QVERIFY2(std::abs(g.g_small[b] - 1) < 5 / std::sqrt(expected), qPrintable(QString::number(g.g_small[b])));
      sum += g.g_large[b];
      ++count;
    }
    QVERIFY(std::abs(sum / count - 1) < 0.01);
    // Non-periodic: the same within noise, central grains only.
    const auto open = pillar::measure::radial_distribution(x, y, sp, 1.0, 5.0, 0.1);
    QVERIFY(open.central_large < g.central_large);
    QVERIFY(std::abs(open.g_large[40] - 1) < 0.1);
  }

  void triangularLatticePeaksAtSpacing() {
    std::vector<double> x, y;
    std::vector<pillar::Species> sp;
    const double a = 1.11;  // not on a bin edge
    for (int r = 0; r < 60; ++r)
      for (int c = 0; c < 60; ++c) {
        x.push_back(a * (c + 0.5 * (r % 2)));
        y.push_back(a * r * std::sqrt(3.0) / 2);
        sp.push_back(pillar::Species::Large);
      }
    const auto g = pillar::measure::radial_distribution(x, y, sp, 1.0, 3.0, 0.02);
    size_t peak = 0;
    for (size_t b = 0; b < g.r_D.size(); ++b)
      if (g.g_large[b] > g.g_large[peak]) peak = b;
    QVERIFY2(std::abs(g.r_D[peak] - a) <= 0.02, qPrintable(QString::number(g.r_D[peak])));
    QVERIFY(g.central_small == 0 && std::isnan(g.g_small[0]));
  }

  void crossoverFitRecoversParameters() {
    pillar::Random rng(5);
    const double theta = 0.35, eta_c = 0.012;
    std::vector<double> eta, d2;
    for (int i = 0; i < 20000; ++i) {
      const double e = std::pow(10.0, -4 + 4 * rng.uniform());  // 1e-4 .. 1
      const double noise = std::exp(0.5 * scenes::gaussian(rng) - 0.125);  // lognormal, mean 1
      eta.push_back(e);
      d2.push_back(pillar::measure::crossover_model(e, theta, eta_c) * noise);
    }
    const auto fit = pillar::measure::fit_crossover(eta, d2);
    qInfo("Theta %.4f +- %.4f, eta_c %.5f +- %.5f (%d bins)", fit.theta, fit.theta_error, fit.eta_c,
          fit.eta_c_error, fit.bins);
    QVERIFY(fit.converged);
    QVERIFY(fit.theta_error > 0 && fit.theta_error < 0.1 * theta);
    QVERIFY(std::abs(fit.theta - theta) < 3 * fit.theta_error);
    QVERIFY(std::abs(fit.eta_c - eta_c) < 3 * fit.eta_c_error);
  }

  void shearLineWidthOfAGaussianBand() {
    std::vector<double> x, y, j2;
    const double D = 1.0, w = 1.5;  // Gaussian sigma: FWHM = 2.3548 w
    for (int r = 0; r < 120; ++r)
      for (int c = 0; c < 60; ++c) {
        const double xi = c + 0.5 * (r % 2), yi = r * std::sqrt(3.0) / 2;
        x.push_back(xi);
        y.push_back(yi);
      }
    double cx = 0, cy = 0;
    for (size_t i = 0; i < x.size(); ++i) {
      cx += x[i] / x.size();
      cy += y[i] / y.size();
    }
    const double th = 45 * M_PI / 180;  // a line at 45 degrees through the centre, offset 3 D
    for (size_t i = 0; i < x.size(); ++i) {
      const double s = -(x[i] - cx) * std::sin(th) + (y[i] - cy) * std::cos(th) - 3.0;
      j2.push_back(0.1 + 2.0 * std::exp(-s * s / (2 * w * w)));
    }
    const auto line = pillar::measure::shear_line_width(x, y, j2, D);
    qInfo("angle %.0f deg, offset %.2f D, width %.3f D", line.angle_deg, line.offset_m, line.width_D);
    QVERIFY(std::abs(line.angle_deg - 45) <= 2);
    QVERIFY(std::abs(line.offset_m - 3.0) <= 0.6);
    QVERIFY(std::abs(line.width_D - 2.3548 * w) < 0.3);
    QVERIFY(std::abs(line.peak_j2_per_s - 2.0) < 0.3);
  }
};

QTEST_APPLESS_MAIN(TstMeasureStats)
#include "tst_measure_stats.moc"
