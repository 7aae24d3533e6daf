// Sleeping grains (docs/model.md §5): a stuck grain touching only stuck grains is skipped. It must be
// woken by whatever would change its force, change no result at all (bit for bit), and keep
// every exactness promise of the engine (restart, skin, threads) while grains sleep.
#include <QtTest>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "pillar/world.h"
#include "test_scenes.h"

namespace {

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

bool same_state(const pillar::WorldState& a, const pillar::WorldState& b) {
  bool same_contacts = a.contacts.size() == b.contacts.size();
  for (size_t k = 0; same_contacts && k < a.contacts.size(); ++k) {
    const pillar::ContactRecord &p = a.contacts[k], &q = b.contacts[k];
    same_contacts = p.i == q.i && p.j == q.j && std::memcmp(&p.ut_x, &q.ut_x, sizeof p.ut_x) == 0 &&
                    std::memcmp(&p.ut_y, &q.ut_y, sizeof p.ut_y) == 0 &&
                    std::memcmp(&p.ut_signed_m, &q.ut_signed_m, sizeof p.ut_signed_m) == 0;
  }
  return a.step == b.step && same_bits(a.x_m, b.x_m) && same_bits(a.y_m, b.y_m) &&
         same_bits(a.vx_m_per_s, b.vx_m_per_s) && same_bits(a.vy_m_per_s, b.vy_m_per_s) &&
         same_bits(a.omega_rad_per_s, b.omega_rad_per_s) && same_bits(a.fx_N, b.fx_N) &&
         same_bits(a.fy_N, b.fy_N) && same_bits(a.torque_N_m, b.torque_N_m) &&
         same_bits(a.ut_top_m, b.ut_top_m) && same_bits(a.ut_bottom_m, b.ut_bottom_m) &&
         a.bar_work_J == b.bar_work_J && a.bar_force_N == b.bar_force_N && same_contacts;
}

// Runs `steps` steps and returns the largest asleep count seen.
int advance_counting(pillar::World& w, long steps) {
  int most = 0;
  for (long k = 0; k < steps; ++k) {
    w.step();
    most = std::max(most, w.asleep_count());
  }
  return most;
}

pillar::Params with_grain_friction(int n) {
  pillar::Params p = scenes::frictionless(n);
  p.mu_substrate = 0.23;
  p.mu_grain = 0.2;
  return p;
}

}  // namespace

class TstSleeping : public QObject {
  Q_OBJECT
 private slots:
  // A resting grain sleeps; a grain sliding into it wakes it and pushes it. With nothing stuck
  // touching anything stuck there is no round-off to differ by: the runs agree bit for bit.
  void aSleeperIsWokenByAGrainThatHitsIt() {
    const pillar::Params p = with_grain_friction(2);
    const double D = p.diameter_large_m;
    pillar::World sleepy = scenes::free_grains(p, {{0.0, 0.0}, {2 * D, 0.0}});
    pillar::World plain = scenes::free_grains(p, {{0.0, 0.0}, {2 * D, 0.0}});
    plain.set_sleeping(false);
    for (pillar::World* w : {&sleepy, &plain}) w->set_velocity(1, -0.5, 0.0, 0.0);
    bool slept = false;
    for (int s = 0; s < 60000; ++s) {  // 0.6 s: the hit grain stops within 0.25 s
      sleepy.step();
      plain.step();
      if (s < 10) slept = slept || sleepy.asleep_count() == 1;
      QVERIFY(same_bits(sleepy.x(), plain.x()) && same_bits(sleepy.vx(), plain.vx()));
    }
    QVERIFY2(slept, "the resting grain never slept");
    QVERIFY2(sleepy.x()[0] < -0.1 * D, "the hit grain did not move");
    QCOMPARE(sleepy.asleep_count(), 2);  // both at rest again
  }

  // An edit (here an external force past static friction) wakes a sleeper at once.
  void anExternalForceWakesASleeper() {
    const pillar::Params p = with_grain_friction(1);
    pillar::World w = scenes::free_grains(p, {{0.0, 0.0}});
    w.advance(3);
    QCOMPARE(w.asleep_count(), 1);
    const double f_static = p.mass_large_kg * p.gravity_m_per_s2 * p.mu_substrate;
    w.set_external_force(0, 1.5 * f_static, 0.0, 0.0);
    w.step();
    QCOMPARE(w.asleep_count(), 0);
    w.advance(100);
    QVERIFY(w.x()[0] > 0.0);
  }

  // A compressed pillar: many grains sleep, and the whole state (positions, velocities,
  // forces, shear history) stays equal to the plain run's bit for bit, at every step.
  void sleepingChangesNothingInAPillar() {
    const pillar::Params p = scenes::fast_compression(300, 20);
    pillar::World sleepy(p, scenes::pillar_packing(300, 5)), plain(p, scenes::pillar_packing(300, 5));
    plain.set_sleeping(false);
    double asleep_sum = 0;
    const long steps = 30000;
    for (long k = 1; k <= steps; ++k) {
      sleepy.step();
      plain.step();
      asleep_sum += sleepy.asleep_count();
      if (k % 1000 == 0) QVERIFY2(same_state(sleepy.state(), plain.state()), qPrintable(QString("differs at step %1").arg(k)));
    }
    const double mean_asleep = asleep_sum / (double(steps) * 300);
    qInfo("strain %.4f, mean asleep fraction %.3f", sleepy.strain(), mean_asleep);
    QVERIFY(sleepy.strain() > 0.003);
    QVERIFY2(mean_asleep > 0.2, "too few grains slept for the test to mean anything");
    QCOMPARE(plain.asleep_count(), 0);
  }

  // A faster compression (S = 200), where grains that move leave stuck ones: a contact that
  // ends changes the stuck grain's force as much as one that goes on, so it must wake it. Were
  // only the contacts touching after the drift to wake their grains, this run would leave the
  // plain one at step 1119 (a sleeper keeping a push it no longer has). Also sleeping switched off
  // and on every 1000 steps, as the clock does (World::set_adaptive_step), keeps the bits.
  void aContactThatEndsWakesItsStuckGrain() {
    const pillar::Params p = scenes::fast_compression(300, 200);
    pillar::World sleepy(p, scenes::pillar_packing(300, 5)), plain(p, scenes::pillar_packing(300, 5)),
        switched(p, scenes::pillar_packing(300, 5));
    plain.set_sleeping(false);
    double asleep_sum = 0;
    const long steps = 4000;
    for (long k = 1; k <= steps; ++k) {
      switched.set_sleeping((k / 1000) % 2 == 1);
      sleepy.step();
      plain.step();
      switched.step();
      asleep_sum += sleepy.asleep_count();
      if (k % 100 == 0) {
        QVERIFY2(same_state(sleepy.state(), plain.state()), qPrintable(QString("sleeping differs at step %1").arg(k)));
        QVERIFY2(same_state(switched.state(), plain.state()), qPrintable(QString("switching differs at step %1").arg(k)));
      }
    }
    const double mean_asleep = asleep_sum / (double(steps) * 300);
    qInfo("strain %.4f, mean asleep fraction %.3f", sleepy.strain(), mean_asleep);
    QVERIFY2(mean_asleep > 0.2, "too few grains slept for the test to mean anything");
  }

  // The same with the blocked force sum (three blocks at N = 300; one thread, which sums in the
  // same order as any number of them).
  void sleepingChangesNothingInTheBlockedSum() {
    const pillar::Params p = scenes::fast_compression(300, 20);
    pillar::World sleepy(p, scenes::pillar_packing(300, 5)), plain(p, scenes::pillar_packing(300, 5));
    plain.set_sleeping(false);
    for (pillar::World* w : {&sleepy, &plain}) w->set_threads(1, 0, 128);
    QVERIFY(advance_counting(sleepy, 15000) > 100);
    plain.advance(15000);
    QVERIFY(sleepy.force_sum_blocked());
    QVERIFY(same_state(sleepy.state(), plain.state()));
  }

  // Which grains sleep depends on the state only: a restart from a state in which grains sleep
  // continues bit for bit, and so do runs with another skin or thread count.
  void sleepingKeepsRestartSkinAndThreadsExact() {
    const pillar::Params p = scenes::fast_compression(300, 20);
    pillar::World whole(p, scenes::pillar_packing(300, 5));
    pillar::World first(p, scenes::pillar_packing(300, 5));
    QVERIFY(advance_counting(first, 12345) > 100);
    QVERIFY(first.asleep_count() > 0);
    pillar::World second(first.state());
    second.advance(7655);
    whole.advance(20000);
    QVERIFY(same_state(whole.state(), second.state()));

    pillar::Params q = p;
    q.skin_over_D = 0.37;
    pillar::World other_skin(q, scenes::pillar_packing(300, 5));
    other_skin.advance(20000);
    QVERIFY(other_skin.profile().rebuilds != whole.profile().rebuilds);
    QVERIFY(same_bits(other_skin.x(), whole.x()) && same_bits(other_skin.vx(), whole.vx()));

    // Threads: from the saved state, in which grains sleep, 1 and 2 threads on 3 blocks; and 2
    // threads that serve only steps with at least 100 of the 300 grains awake. Here 88 to 104
    // are awake, so the run switches between one and two threads (about 1800 of its 3000 steps
    // threaded when this was written; the test asks for 300 to 2700).
    std::vector<pillar::WorldState> ends;
    std::vector<std::int64_t> pooled;
    for (auto [threads, min_awake] : {std::pair{1, 0}, std::pair{2, 0}, std::pair{2, 100}}) {
      pillar::World threaded(first.state());
      threaded.set_threads(threads, 0, 128, min_awake);
      threaded.set_adaptive_step(false);
      QVERIFY(advance_counting(threaded, 3000) > 100);
      QVERIFY(threaded.force_sum_blocked());
      ends.push_back(threaded.state());
      pooled.push_back(threaded.pooled_step_count());
    }
    QCOMPARE(pooled[0], std::int64_t(0));
    QCOMPARE(pooled[1], std::int64_t(3000));
    QVERIFY2(pooled[2] > 300 && pooled[2] < 2700, qPrintable(QString::number(pooled[2])));
    QVERIFY(same_state(ends[0], ends[1]));
    QVERIFY(same_state(ends[0], ends[2]));
  }
};

QTEST_APPLESS_MAIN(TstSleeping)
#include "tst_sleeping.moc"
