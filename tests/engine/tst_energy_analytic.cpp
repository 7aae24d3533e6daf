// Energy checks (docs/model.md §6): with mu = mu_g = 0 the total energy is conserved with an error
// falling as dt^2; with friction on, the energy never rises above what the bar has put in.
#include <QtTest>

#include <cmath>

#include "pillar/world.h"
#include "test_scenes.h"

namespace {
// Two grains (large and small) meeting obliquely at the moment of touching, frictionless: the
// whole contact is smooth (no onset inside a step), so the Verlet energy error is clean.
// Returns the largest relative energy error during the contact.
double max_energy_error(double dt) {
  pillar::Params p = scenes::frictionless(2);
  p.dt_s = dt;
  const double reach = 0.5 * (p.diameter_large_m + p.diameter_small_m);
  pillar::World w = scenes::free_grains(p, {{0, 0}, {reach * 0.8, reach * 0.6}}, {false, true});
  w.set_velocity(0, 0.3, 0.1, 0);
  w.set_velocity(1, -0.2, -0.05, 0);
  const double e0 = w.energies().total();
  double worst = 0;
  for (long s = 0; s < 100000000; ++s) {
    w.step();
    const double dx = w.x()[0] - w.x()[1], dy = w.y()[0] - w.y()[1];
    if (std::hypot(dx, dy) >= reach) break;  // separated: the contact is over
    worst = std::max(worst, std::abs(w.energies().total() - e0) / e0);
  }
  return worst;
}
}  // namespace

class TstEnergyAnalytic : public QObject {
  Q_OBJECT
 private slots:
  void conservedWithSecondOrderError() {
    const double e1 = max_energy_error(4e-6);
    const double e2 = max_energy_error(2e-6);
    const double e3 = max_energy_error(1e-6);
    const double order12 = std::log2(e1 / e2), order23 = std::log2(e2 / e3);
    qInfo("energy error %.3g, %.3g, %.3g; measured orders %.3f, %.3f", e1, e2, e3, order12, order23);
    QVERIFY(e1 < 1e-2);
    QVERIFY2(std::abs(order12 - 2.0) < 0.2 && std::abs(order23 - 2.0) < 0.2,
             "the energy error does not fall as dt^2");
  }

  void frictionNeverCreatesEnergy() {
    const pillar::Packing& pk = scenes::pillar_packing(200, 3);
    pillar::Params p = scenes::fast_compression(200, 300);
    pillar::World w(p, pk);
    const double e0 = w.energies().total();
    double worst = -INFINITY;
    for (int k = 0; k < 200; ++k) {
      w.advance(100);
      const double excess = w.energies().total() - e0 - w.state().bar_work_J;
      worst = std::max(worst, excess);
    }
    qInfo("bar work %.3g J; largest excess of energy over work %.3g J", w.state().bar_work_J, worst);
    QVERIFY(w.state().bar_work_J > 0);
    // Verlet's bounded error allows a tiny excess; friction makes the balance strongly negative.
    QVERIFY2(worst <= 1e-3 * w.state().bar_work_J, "energy rose above the work of the bar");
  }
};

QTEST_APPLESS_MAIN(TstEnergyAnalytic)
#include "tst_energy_analytic.moc"
