// The watchdog stops a broken run with a clear BlowUpError instead of letting it go on.
#include <QtTest>

#include <cmath>

#include "pillar/errors.h"
#include "pillar/world.h"
#include "test_scenes.h"

class TstWatchdog : public QObject {
  Q_OBJECT
 private slots:
  void nonFiniteVelocity() {
    pillar::World w = scenes::free_grains(scenes::frictionless(2), {{0, 0}, {0.01, 0}});
    w.set_velocity(1, NAN, 0, 0);
    w.step();
    try {
      w.check_health();
      QFAIL("NaN went unnoticed");
    } catch (const pillar::BlowUpError& e) {
      QVERIFY2(QString(e.what()).contains("non-finite"), e.what());
    }
  }

  void hugeOverlap() {
    pillar::Params p = scenes::frictionless(2);
    const double D = p.diameter_large_m;
    pillar::World w = scenes::free_grains(p, {{0, 0}, {0.3 * D, 0}});  // overlap 0.7 D
    w.step();
    QVERIFY_THROWS_EXCEPTION(pillar::BlowUpError, w.check_health());
  }

  // A time step just below the single-contact limit is unstable in a dense packing (grains
  // with several contacts are stiffer): the watchdog must stop it during advance().
  void unstableTimeStepIsStopped() {
    pillar::Params p = scenes::fast_compression(200, 50);
    p.dt_s = 0.95 * p.dt_stability_limit_s();
    pillar::World w(p, scenes::pillar_packing(200, 1));
    w.watchdog_interval = 100;
    try {
      w.advance(200000);
      QFAIL("no instability detected");
    } catch (const pillar::BlowUpError& e) {
      QVERIFY2(QString(e.what()).contains("unstable"), e.what());
    }
  }

  void healthyRunPasses() {
    pillar::World w(scenes::fast_compression(200), scenes::pillar_packing(200, 1));
    w.watchdog_interval = 50;
    w.advance(5000);
    w.check_health();
  }
};

QTEST_APPLESS_MAIN(TstWatchdog)
#include "tst_watchdog.moc"
