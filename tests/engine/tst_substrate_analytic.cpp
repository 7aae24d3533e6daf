// Analytic checks of the substrate friction and its sticking rule (docs/model.md §3 and §6).
#include <QtTest>

#include <cmath>

#include "pillar/world.h"
#include "test_scenes.h"

namespace {
pillar::Params substrate_only() {
  pillar::Params p = scenes::frictionless(1);
  p.mu_substrate = 0.23;
  return p;
}
}  // namespace

class TstSubstrateAnalytic : public QObject {
  Q_OBJECT
 private slots:
  // A grain sliding from v0 stops after v0/(g mu) seconds and v0^2/(2 g mu) metres (to O(dt)),
  // its speed never changes sign on the way, and then it stays exactly at rest: the sticking
  // rule removes the oscillation around zero that a finite step would otherwise produce.
  void slidingGrainStopsAndStays() {
    const pillar::Params p = substrate_only();
    pillar::World w = scenes::free_grains(p, {{0.0, 0.0}});
    const double v0 = 0.01, gmu = p.gravity_m_per_s2 * p.mu_substrate;
    w.set_velocity(0, v0, 0, 0);
    long stop = -1;
    for (long s = 1; s <= 2000 && stop < 0; ++s) {
      w.step();
      QVERIFY2(w.vx()[0] >= 0.0, "velocity changed sign while sliding");
      if (w.vx()[0] == 0.0) stop = s;
    }
    QVERIFY(stop > 0);
    const double t_stop = stop * p.dt_s, expected_t = v0 / gmu;
    QVERIFY2(std::abs(t_stop - expected_t) <= 2 * p.dt_s,
             qPrintable(QString("stopped after %1 s, expected %2 s").arg(t_stop).arg(expected_t)));
    const double distance = w.x()[0], expected_d = v0 * v0 / (2 * gmu);
    QVERIFY2(std::abs(distance - expected_d) <= 2 * v0 * p.dt_s,
             qPrintable(QString("slid %1 m, expected %2 m").arg(distance).arg(expected_d)));
    const double x_rest = w.x()[0];
    for (int s = 0; s < 20000; ++s) {
      w.step();
      QCOMPARE(w.x()[0], x_rest);  // exactly, not approximately
      QCOMPARE(w.vx()[0], 0.0);
      QCOMPARE(w.vy()[0], 0.0);
    }
  }

  void spinningGrainStops() {
    const pillar::Params p = substrate_only();
    pillar::World w = scenes::free_grains(p, {{0.0, 0.0}});
    const double R = 0.5 * p.diameter_large_m, gmu = p.gravity_m_per_s2 * p.mu_substrate;
    const double w0 = 5.0, alpha = 4 * gmu / (3 * R);  // T_max / I
    w.set_velocity(0, 0, 0, w0);
    long stop = -1;
    for (long s = 1; s <= 100000 && stop < 0; ++s) {
      w.step();
      QVERIFY(w.omega()[0] >= 0.0);
      if (w.omega()[0] == 0.0) stop = s;
    }
    QVERIFY(std::abs(stop * p.dt_s - w0 / alpha) <= 2 * p.dt_s);
    for (int s = 0; s < 1000; ++s) {
      w.step();
      QCOMPARE(w.omega()[0], 0.0);
    }
  }

  // A resting grain pushed by a constant force below m g mu never moves; above it, it
  // accelerates at (F - m g mu)/m.
  void pushBelowAndAboveStaticFriction() {
    const pillar::Params p = substrate_only();
    const double m = p.mass_large_kg, f_static = m * p.gravity_m_per_s2 * p.mu_substrate;
    {
      pillar::World w = scenes::free_grains(p, {{0.0, 0.0}});
      w.set_external_force(0, 0.6 * f_static, 0.7 * f_static, 0);  // |F| = 0.92 m g mu
      for (int s = 0; s < 10000; ++s) w.step();
      QCOMPARE(w.x()[0], 0.0);
      QCOMPARE(w.y()[0], 0.0);
    }
    {
      pillar::World w = scenes::free_grains(p, {{0.0, 0.0}});
      const double F = 2.5 * f_static, a = (F - f_static) / m;
      w.set_external_force(0, 0.6 * F, 0.8 * F, 0);
      const int steps = 5000;
      for (int s = 0; s < 100; ++s) w.step();
      const double v1 = std::hypot(w.vx()[0], w.vy()[0]);
      for (int s = 100; s < steps; ++s) w.step();
      const double v = std::hypot(w.vx()[0], w.vy()[0]), t = steps * p.dt_s;
      // Acceleration between two moments (the start-up half step of Verlet is O(dt) in v).
      const double measured = (v - v1) / ((steps - 100) * p.dt_s);
      QVERIFY2(std::abs(measured - a) <= 1e-9 * a, qPrintable(QString("a %1, expected %2").arg(measured).arg(a)));
      QVERIFY(std::abs(v - a * t) <= a * p.dt_s);
      QVERIFY(std::abs(w.vy()[0] / w.vx()[0] - 0.8 / 0.6) < 1e-12);  // along the push
      const double x = std::hypot(w.x()[0], w.y()[0]);
      QVERIFY(std::abs(x - 0.5 * a * t * t) <= 2 * a * t * p.dt_s);
    }
  }

  // The same for torques, with T_max = (2/3) m g mu R and I = m R^2 / 2.
  void torqueBelowAndAboveStaticLimit() {
    const pillar::Params p = substrate_only();
    const double m = p.mass_large_kg, R = 0.5 * p.diameter_large_m;
    const double t_max = 2.0 / 3.0 * m * p.gravity_m_per_s2 * p.mu_substrate * R, inertia = 0.5 * m * R * R;
    {
      pillar::World w = scenes::free_grains(p, {{0.0, 0.0}});
      w.set_external_force(0, 0, 0, 0.95 * t_max);
      for (int s = 0; s < 10000; ++s) w.step();
      QCOMPARE(w.omega()[0], 0.0);
    }
    {
      pillar::World w = scenes::free_grains(p, {{0.0, 0.0}});
      const double T = 3.0 * t_max, alpha = (T - t_max) / inertia;
      w.set_external_force(0, 0, 0, -T);
      w.step();
      const double w1 = w.omega()[0];
      const int steps = 3000;
      for (int s = 1; s < steps; ++s) w.step();
      const double measured = -(w.omega()[0] - w1) / ((steps - 1) * p.dt_s);
      QVERIFY2(std::abs(measured - alpha) <= 1e-9 * alpha, qPrintable(QString("alpha %1, expected %2").arg(measured).arg(alpha)));
      QCOMPARE(w.x()[0], 0.0);  // a torque alone does not translate it
    }
  }
};

QTEST_APPLESS_MAIN(TstSubstrateAnalytic)
#include "tst_substrate_analytic.moc"
