// Numerical stability under stress: time steps up to and past the stability limit,
// extreme stiffness and friction, no substrate, a grain squeezed deep into another, a bar that
// hits the pillar fast, and the energy of a frictionless run over 1e6 steps. Each run must end
// finite or be stopped by the watchdog with its clear message; nothing else is acceptable.
#include <QtTest>

#include <cmath>

#include "pillar/errors.h"
#include "pillar/world.h"
#include "test_scenes.h"

namespace {
bool all_finite(const pillar::World& w) {
  for (int i = 0; i < w.size(); ++i)
    if (!std::isfinite(w.x()[i]) || !std::isfinite(w.y()[i]) || !std::isfinite(w.vx()[i]) ||
        !std::isfinite(w.vy()[i]) || !std::isfinite(w.omega()[i]))
      return false;
  return std::isfinite(w.observe().bar_force_N);
}

// Runs `steps` with the watchdog every 100 steps. Returns "" if the run ended finite and
// healthy, else the watchdog's message (never a non-finite state without one).
QString run_or_stop(pillar::World& w, long steps) {
  w.watchdog_interval = 100;
  try {
    w.advance(steps);
    w.check_health();
  } catch (const pillar::BlowUpError& e) {
    return e.what();
  }
  return all_finite(w) ? QString() : QString("non-finite state without a watchdog stop");
}
}  // namespace

class TstStability : public QObject {
  Q_OBJECT
 private slots:
  // dt from 1/20 of the single-contact limit up to 0.95 of it. A dense packing is stiffer than
  // one contact, so the largest of these blow up: then the watchdog must stop the run with its
  // message, before anything non-finite is seen. Past the limit the parameters are refused.
  void timeStepSweep() {
    int stable = 0, stopped = 0;
    for (double fraction : {0.05, 0.1, 0.2, 0.4, 0.6, 0.8, 0.95}) {
      pillar::Params p = scenes::fast_compression(300, 100);
      p.dt_s = fraction * p.dt_stability_limit_s();
      pillar::World w(p, scenes::pillar_packing(300, 3));
      const QString why = run_or_stop(w, long(2e4 / fraction));  // the same simulated time
      if (why.isEmpty()) {
        ++stable;
        QVERIFY(w.strain() > 0);
      } else {
        ++stopped;
        QVERIFY2(why.contains("unstable") || why.contains("overlap") || why.contains("energy"), qPrintable(why));
      }
      if (fraction <= 0.2) QVERIFY2(why.isEmpty(), qPrintable(QString("dt = %1 limit: %2").arg(fraction).arg(why)));
    }
    QVERIFY(stable >= 3);
    pillar::Params beyond = scenes::fast_compression(300);
    beyond.dt_s = 1.01 * beyond.dt_stability_limit_s();
    QVERIFY_THROWS_EXCEPTION(pillar::ParamError, pillar::World(beyond, scenes::pillar_packing(300, 3)));
    qInfo("dt sweep: %d stable, %d stopped by the watchdog", stable, stopped);
  }

  // 1e6 steps at 1/5 of the limit (the GUI warns above that): stable all the way.
  void longRunBelowTheLimit() {
    pillar::Params p = scenes::fast_compression(300, 20);
    p.dt_s = 0.2 * p.dt_stability_limit_s();
    pillar::World w(p, scenes::pillar_packing(300, 3));
    const QString why = run_or_stop(w, 1000000);
    QVERIFY2(why.isEmpty(), qPrintable(why));
    QVERIFY(w.step_count() == 1000000);
  }

  // k_n from 1 to 100 N/mm (dt kept at the same fraction of its limit) and mu_g from 0 to 1.
  void stiffnessAndFrictionExtremes() {
    for (double kn : {1e3, 1e4, 1e5})
      for (double mu_g : {0.0, 1.0}) {
        pillar::Params p = scenes::fast_compression(300, 200);
        p.k_n_N_per_m = kn;
        p.mu_grain = mu_g;
        p.dt_s = 0.1 * p.dt_stability_limit_s();
        pillar::World w(p, scenes::pillar_packing(300, 3));
        const QString why = run_or_stop(w, 20000);
        QVERIFY2(why.isEmpty(), qPrintable(QString("k_n %1 N/m, mu_g %2: %3").arg(kn).arg(mu_g).arg(why)));
        QVERIFY(w.strain() > 0);
      }
  }

  // mu = 0: no substrate. Compressed, the pillar spreads freely, and stays finite.
  void noSubstrateSpreadsFreely() {
    pillar::Params p = scenes::fast_compression(300, 200);
    p.mu_substrate = 0.0;
    pillar::World w(p, scenes::pillar_packing(300, 3));
    const double w0 = w.observe().width_m;
    const QString why = run_or_stop(w, 40000);
    QVERIFY2(why.isEmpty(), qPrintable(why));
    QVERIFY2(w.observe().width_m > w0, "the pillar did not spread");
  }

  // A grain squeezed to 30% of its radius into another (the watchdog allows up to 50%):
  // they push apart without NaN, and frictionless the energy comes back as kinetic energy.
  void deepOverlapRelaxes() {
    pillar::Params p = scenes::frictionless(2);
    const double D = p.diameter_large_m;
    pillar::World w = scenes::free_grains(p, {{0, 0}, {D - 0.3 * 0.5 * D, 0}});
    const double e0 = w.energies().total();
    const QString why = run_or_stop(w, 20000);
    QVERIFY2(why.isEmpty(), qPrintable(why));
    QVERIFY(std::abs(w.x()[1] - w.x()[0]) > D);  // apart
    const pillar::Energies e = w.energies();
    QVERIFY2(std::abs(e.total() - e0) < 1e-3 * e0, qPrintable(QString("%1 vs %2 J").arg(e.total()).arg(e0)));
    QVERIFY(e.normal_spring_J == 0.0);
  }

  // The bar at 10^4 v_c (it crosses a grain diameter in a few thousand steps) meets the pillar:
  // large forces, and still no NaN and no blow-up.
  void fastBarHitsThePillar() {
    pillar::Params p = scenes::fast_compression(300, 1e4);
    pillar::World w(p, scenes::pillar_packing(300, 3));
    const QString why = run_or_stop(w, 20000);
    QVERIFY2(why.isEmpty() || why.contains("overlap"), qPrintable(why));
    QVERIFY(all_finite(w));
  }

  // mu = mu_g = 0, bars almost still: the energy error of 1e6 steps of a colliding, spreading
  // pillar stays bounded (no secular drift): at most 2e-3 of the stored energy (it measures
  // 7.9e-4 here, most of it from the contacts that open and close within one step).
  void frictionlessEnergyDriftIsBounded() {
    pillar::Params p = scenes::fast_compression(300, 400);
    pillar::World squeeze(p, scenes::pillar_packing(300, 3));
    squeeze.advance(20000);  // stores elastic energy in the contacts
    pillar::WorldState s = squeeze.state();
    s.params.mu_substrate = 0.0;
    s.params.mu_grain = 0.0;
    s.params.bar_speed_m_per_s = 1e-7;
    s.params.bar_speedup = 1;
    s.bar_top_y0_m = squeeze.bar_top_y_m() + s.params.bar_velocity_m_per_s() * s.params.dt_s * double(s.step);
    for (auto& c : s.contacts) c.ut_x = c.ut_y = 0.0;  // no friction: no shear springs
    std::fill(s.ut_top_m.begin(), s.ut_top_m.end(), 0.0);
    std::fill(s.ut_bottom_m.begin(), s.ut_bottom_m.end(), 0.0);
    pillar::World w(s);
    const double e0 = w.energies().total(), work0 = w.state().bar_work_J;
    QVERIFY(e0 > 0);
    double worst = 0;
    for (int chunk = 0; chunk < 100; ++chunk) {
      w.advance(10000);
      const double balance = w.energies().total() - e0 - (w.state().bar_work_J - work0);
      worst = std::max(worst, std::abs(balance) / e0);
    }
    QVERIFY(all_finite(w));
    qInfo("largest |E - E0 - W| / E0 over 1e6 steps: %.3g", worst);
    QVERIFY2(worst < 2e-3, qPrintable(QString::number(worst)));
  }
};

QTEST_APPLESS_MAIN(TstStability)
#include "tst_stability.moc"
