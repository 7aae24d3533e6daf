// Parameter validation: the study's defaults pass; every out-of-range value is refused with a
// message naming the parameter, its value and the allowed range; dt beyond the stability limit
// is refused with the limit; the quasistatic bound is computed and warned about above 0.05.
#include <QtTest>

#include "pillar/errors.h"
#include "pillar/param_info.h"
#include "pillar/params.h"

class TstParams : public QObject {
  Q_OBJECT
 private slots:
  void defaultsAreTheStudys() {
    pillar::Params p;
    pillar::validate(p);
    QCOMPARE(p.k_n_N_per_m, 1.0e4);
    QCOMPARE(p.mu_grain, 0.2);
    QCOMPARE(p.mu_substrate, 0.23);
    QCOMPARE(p.dt_s, 1e-5);
    QVERIFY(std::abs(p.bar_speed_m_per_s - 8.4667e-5) < 1e-9);
    QVERIFY(std::abs(p.k_t_N_per_m() - 1e4 * 2 / 7) < 1e-9);
  }

  void everyParameterRefusesOutOfRange_data() {
    QTest::addColumn<QString>("key");
    QTest::addColumn<double>("bad");
    for (const pillar::ParamInfo& info : pillar::param_table()) {
      QTest::newRow((info.key + " low").c_str()) << QString::fromStdString(info.key)
                                                 << (info.min_value - 1 - std::abs(info.min_value));
      QTest::newRow((info.key + " high").c_str()) << QString::fromStdString(info.key)
                                                  << (info.max_value * 2 + 1);
    }
  }
  void everyParameterRefusesOutOfRange() {
    QFETCH(QString, key);
    QFETCH(double, bad);
    const pillar::ParamInfo* info = pillar::find_param(key.toStdString());
    QVERIFY(info);
    pillar::Params p;
    info->set(p, bad);
    try {
      pillar::validate(p);
      QFAIL("validate accepted an out-of-range value");
    } catch (const pillar::ParamError& e) {
      const QString msg = e.what();
      QVERIFY2(msg.contains("--" + key), qPrintable(msg));
      QVERIFY2(msg.contains("allowed"), qPrintable(msg));
    }
  }

  void nanIsRefused() {
    pillar::Params p;
    p.mu_grain = std::nan("");
    QVERIFY_THROWS_EXCEPTION(pillar::ParamError, pillar::validate(p));
  }

  void smallMustBeSmallerThanLarge() {
    pillar::Params p;
    p.diameter_small_m = p.diameter_large_m;
    QVERIFY_THROWS_EXCEPTION(pillar::ParamError, pillar::validate(p));
  }

  void dtBeyondStabilityIsRefusedWithTheLimit() {
    pillar::Params p;
    const double limit = p.dt_stability_limit_s();
    // 2 sqrt(m_s / (2 k_n)) = sqrt(2 * 0.45e-3 / 1e4) = 3e-4 s.
    QVERIFY(std::abs(limit - 3e-4) < 1e-12);
    p.dt_s = 1.01 * limit;
    try {
      pillar::validate(p);
      QFAIL("dt beyond the limit was accepted");
    } catch (const pillar::ParamError& e) {
      const QString msg = e.what();
      QVERIFY2(msg.contains("stability limit") && msg.contains("0.0003"), qPrintable(msg));
    }
    p.dt_s = 0.99 * limit;
    pillar::validate(p);
    // Stiffer springs lower the limit: k_n = 100 N/mm gives sqrt(10) times less.
    p.k_n_N_per_m = 1e5;
    QVERIFY_THROWS_EXCEPTION(pillar::ParamError, pillar::validate(p));
  }

  void quasistaticBoundAndWarning() {
    pillar::Params p;
    // 2 k_n v_c dt / (m_s g mu) = 2e4 * 8.4667e-5 * 1e-5 / (0.45e-3 * 9.81 * 0.23) = 0.01668
    QVERIFY(std::abs(p.quasistatic_ratio() - 0.016678) < 1e-5);
    QVERIFY(pillar::warnings(p).empty());
    p.bar_speedup = 10;
    const auto w = pillar::warnings(p);
    QCOMPARE(w.size(), size_t(1));
    QVERIFY(QString::fromStdString(w[0]).contains("quasistatic"));
  }
};

QTEST_APPLESS_MAIN(TstParams)
#include "tst_params.moc"
