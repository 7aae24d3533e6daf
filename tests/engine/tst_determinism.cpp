// The same seed and parameters give the same trajectory bit for bit; a restart from a saved
// state continues exactly as the uninterrupted run.
#include <QtTest>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "pillar/errors.h"
#include "pillar/world.h"
#include "test_scenes.h"

namespace {
bool same_state(const pillar::WorldState& a, const pillar::WorldState& b) {
  return a.step == b.step && a.x_m == b.x_m && a.y_m == b.y_m && a.vx_m_per_s == b.vx_m_per_s &&
         a.vy_m_per_s == b.vy_m_per_s && a.omega_rad_per_s == b.omega_rad_per_s && a.fx_N == b.fx_N &&
         a.bar_work_J == b.bar_work_J && a.ut_top_m == b.ut_top_m;
}
}  // namespace

class TstDeterminism : public QObject {
  Q_OBJECT
 private slots:
  void sameSeedSameTrajectory() {
    const pillar::Params p = scenes::fast_compression(300);
    pillar::World a(p, scenes::pillar_packing(300, 5));
    pillar::World b(p, scenes::pillar_packing(300, 5));
    a.advance(20000);
    b.advance(20000);
    QVERIFY(a.strain() > 0.002);
    QVERIFY(same_state(a.state(), b.state()));
  }

  // Threads split the force loop into fixed blocks, summed in one order for any thread count:
  // 1, 2 and 3 threads give the same trajectory bit for bit (memcmp, so even zeros' signs agree).
  void threadCountDoesNotChangeResults() {
    const pillar::Params p = scenes::fast_compression(300);
    std::vector<pillar::WorldState> ends;
    for (int threads : {1, 2, 3}) {
      pillar::World w(p, scenes::pillar_packing(300, 5));
      w.set_threads(threads, 0, 128, 0);  // blocked and threaded even at N = 300: 3 blocks
      w.set_adaptive_step(false);        // the pool serves every step
      QCOMPARE(w.threads(), threads);
      w.advance(3000);
      QVERIFY(w.force_sum_blocked());
      QCOMPARE(w.pooled_step_count(), threads > 1 ? std::int64_t(3000) : std::int64_t(0));
      ends.push_back(w.state());
    }
    QVERIFY(ends[0].x_m.size() == 300 && ends[0].step == 3000);
    QVERIFY(ends[0].contacts.size() > 100);  // the threaded pairs carry shear history
    for (size_t k = 1; k < ends.size(); ++k) {
      QVERIFY(same_state(ends[0], ends[k]));
      QVERIFY(std::memcmp(ends[0].x_m.data(), ends[k].x_m.data(), 300 * sizeof(double)) == 0);
      QVERIFY(std::memcmp(ends[0].torque_N_m.data(), ends[k].torque_N_m.data(), 300 * sizeof(double)) == 0);
      QVERIFY(ends[0].contacts.size() == ends[k].contacts.size());
    }
  }

  // Blocks of 16 grains at N = 300: a block's pairs reach several blocks ahead (the rows of the
  // pillar are longer than a block), so each grain adds the spills of several blocks before
  // its own. The forces equal the plain loop's to rounding (a lost or doubled spill would be off
  // by whole contact forces), and 1, 2 and 3 threads, with the split moved by the clock, give the
  // same bits.
  void spillsReachingSeveralBlocksAhead() {
    const pillar::Params p = scenes::fast_compression(300);
    pillar::World plain(p, scenes::pillar_packing(300, 5));
    plain.advance(2000);
    const pillar::WorldState start = plain.state();
    plain.set_threads(1, 1000000);  // never blocked: one loop over the list
    plain.advance(1);
    QVERIFY(!plain.force_sum_blocked());
    double largest = 0, worst = 0;
    std::vector<pillar::WorldState> ends;
    for (int threads : {1, 2, 3}) {
      pillar::World w(start);
      w.set_threads(threads, 0, 16, 0);
      w.set_adaptive_step(false);
      w.advance(1);
      QVERIFY(w.force_sum_blocked());
      if (threads == 1) {
        for (int i = 0; i < 300; ++i) {
          largest = std::max({largest, std::abs(plain.fx()[i]), std::abs(plain.fy()[i])});
          worst = std::max({worst, std::abs(plain.fx()[i] - w.fx()[i]), std::abs(plain.fy()[i] - w.fy()[i])});
        }
      }
      w.advance(3000);
      ends.push_back(w.state());
    }
    QVERIFY(largest > 0);
    QVERIFY2(worst <= 1e-12 * largest, qPrintable(QString("%1 of %2 N").arg(worst).arg(largest)));
    for (size_t k = 1; k < ends.size(); ++k) {
      QVERIFY(same_state(ends[0], ends[k]));
      QVERIFY(std::memcmp(ends[0].fx_N.data(), ends[k].fx_N.data(), 300 * sizeof(double)) == 0);
    }
  }

  // Inside advance() each step's substrate stage also kicks and drifts for the next step (one
  // hand-over of the threads fewer); step() by step() does each kick in its own step. Both
  // give the same bits, on one thread and on two, with sleepers and without.
  void kickAheadInAdvanceChangesNothing() {
    const pillar::Params p = scenes::fast_compression(300);
    for (int threads : {1, 2}) {
      for (bool sleeping : {false, true}) {
        pillar::World stepped(p, scenes::pillar_packing(300, 5)), advanced(p, scenes::pillar_packing(300, 5));
        for (pillar::World* w : {&stepped, &advanced}) {
          w->set_threads(threads, 0, 64, 0);
          w->set_adaptive_step(false);
          w->set_sleeping(sleeping);
        }
        for (int k = 0; k < 3000; ++k) stepped.step();
        for (int k = 0; k < 3000; k += 700) advanced.advance(std::min(700, 3000 - k));
        QVERIFY(same_state(stepped.state(), advanced.state()));
        QVERIFY(std::memcmp(stepped.state().x_m.data(), advanced.state().x_m.data(), 300 * sizeof(double)) == 0);
        QVERIFY(std::memcmp(stepped.state().vx_m_per_s.data(), advanced.state().vx_m_per_s.data(),
                            300 * sizeof(double)) == 0);
      }
    }
  }

  // Within advance() threaded steps go in runs of one pool job each (pooled_run.cpp): the
  // threads meet once per step and each decides from the same numbers when the run ends (a
  // rebuild due, the split's redraw, a watchdog check, the last step). With runs and without,
  // on two threads and on three, the trajectory is the same bit for bit, also F_bar and the
  // bar's work, which thread 0 sums inside the run; and the runs did serve most steps.
  void stepRunsChangeNothing() {
    const pillar::Params p = scenes::fast_compression(300);
    for (int threads : {2, 3}) {
      std::vector<pillar::WorldState> ends;
      std::vector<std::int64_t> in_runs;
      std::vector<long> rebuilds;  // the same steps rebuild: a run ends when one is due
      for (bool runs : {false, true}) {
        pillar::World w(p, scenes::pillar_packing(300, 5));
        w.set_threads(threads, 0, 32, 0);
        w.set_adaptive_step(false);
        w.set_sleeping(false);
        w.set_step_runs(runs);
        for (int k = 0; k < 6000; k += 1300) w.advance(std::min(1300, 6000 - k));
        QCOMPARE(w.pooled_step_count(), std::int64_t(6000));
        in_runs.push_back(w.steps_in_runs());
        rebuilds.push_back(w.profile().rebuilds);
        ends.push_back(w.state());
      }
      QCOMPARE(in_runs[0], std::int64_t(0));
      QVERIFY2(in_runs[1] > 4000, qPrintable(QString::number(in_runs[1])));
      QVERIFY2(rebuilds[0] >= 5, qPrintable(QString::number(rebuilds[0])));
      QCOMPARE(rebuilds[1], rebuilds[0]);
      QVERIFY(same_state(ends[0], ends[1]));
      QCOMPARE(ends[0].bar_force_N, ends[1].bar_force_N);
      QVERIFY(std::memcmp(&ends[0].bar_work_J, &ends[1].bar_work_J, sizeof(double)) == 0);
      QVERIFY(std::memcmp(ends[0].x_m.data(), ends[1].x_m.data(), 300 * sizeof(double)) == 0);
      QVERIFY(std::memcmp(ends[0].omega_rad_per_s.data(), ends[1].omega_rad_per_s.data(), 300 * sizeof(double)) == 0);
      QVERIFY(std::memcmp(ends[0].torque_N_m.data(), ends[1].torque_N_m.data(), 300 * sizeof(double)) == 0);
      QCOMPARE(ends[0].contacts.size(), ends[1].contacts.size());
    }
  }

  // In a run of steps the threads' grains lie with a free block of slots between them
  // (run_gaps.h): every index of the run moves, and is moved back after it. With the gaps and
  // without, on two and three threads (one and two boundaries), with the split moved by the
  // clock and across rebuilds, the trajectory is the same bit for bit, the shear histories and
  // the bars' too; and most steps did run with the gaps.
  void runGapsChangeNothing() {
    const pillar::Params p = scenes::fast_compression(300);
    for (int threads : {2, 3}) {
      std::vector<pillar::WorldState> ends;
      std::vector<std::int64_t> gapped;
      for (bool gaps : {false, true}) {
        pillar::World w(p, scenes::pillar_packing(300, 5));
        w.set_threads(threads, 0, 32, 0);
        w.set_adaptive_step(false);
        w.set_sleeping(false);
        w.set_run_gaps(gaps, 1000000);
        for (int k = 0; k < 6000; k += 1300) w.advance(std::min(1300, 6000 - k));
        QVERIFY(w.profile().rebuilds >= 5);
        gapped.push_back(w.steps_in_gapped_runs());
        ends.push_back(w.state());
      }
      QCOMPARE(gapped[0], std::int64_t(0));
      QVERIFY2(gapped[1] > 4000, qPrintable(QString::number(gapped[1])));
      QVERIFY(same_state(ends[0], ends[1]));
      QCOMPARE(ends[0].bar_force_N, ends[1].bar_force_N);
      QVERIFY(std::memcmp(&ends[0].bar_work_J, &ends[1].bar_work_J, sizeof(double)) == 0);
      for (auto member : {&pillar::WorldState::x_m, &pillar::WorldState::vy_m_per_s, &pillar::WorldState::omega_rad_per_s,
                          &pillar::WorldState::torque_N_m, &pillar::WorldState::ut_top_m, &pillar::WorldState::ut_bottom_m})
        QVERIFY(std::memcmp((ends[0].*member).data(), (ends[1].*member).data(), 300 * sizeof(double)) == 0);
      QCOMPARE(ends[0].contacts.size(), ends[1].contacts.size());
      for (size_t c = 0; c < ends[0].contacts.size(); ++c) {
        const pillar::ContactRecord &a = ends[0].contacts[c], &b = ends[1].contacts[c];
        QVERIFY(a.i == b.i && a.j == b.j);
        QVERIFY(std::memcmp(&a.ut_x, &b.ut_x, sizeof(double)) == 0 && std::memcmp(&a.ut_signed_m, &b.ut_signed_m, sizeof(double)) == 0);
      }
    }
  }

  // The default thread choice (World::set_adaptive_step): advance() gives chunks of 1000
  // steps to the pool or to one thread by the clock. The first chunk always runs on the pool and
  // the second on one thread (each option is measured before any choice), so a run of 5000
  // steps has between 1000 and 4000 pooled steps, and the bits of one thread, whatever the clock
  // says. The run advances in pieces of 300 steps, as the CLI and the GUI do, so chunks span calls.
  void adaptiveThreadsKeepTheBits() {
    const pillar::Params p = scenes::fast_compression(300);
    pillar::World one(p, scenes::pillar_packing(300, 5));
    one.set_threads(1, 0, 128, 0);
    one.advance(5000);
    pillar::World chosen(p, scenes::pillar_packing(300, 5));
    chosen.set_threads(2, 0, 128, 0);
    for (int k = 0; k < 5000; k += 300) chosen.advance(std::min(300, 5000 - k));
    QCOMPARE(chosen.step_count(), std::int64_t(5000));
    QVERIFY2(chosen.pooled_step_count() >= 1000 && chosen.pooled_step_count() <= 4000,
             qPrintable(QString::number(chosen.pooled_step_count())));
    QCOMPARE(one.pooled_step_count(), std::int64_t(0));
    QVERIFY(same_state(one.state(), chosen.state()));
    QVERIFY(std::memcmp(one.state().x_m.data(), chosen.state().x_m.data(), 300 * sizeof(double)) == 0);
  }

  // The AVX2 code where the CPU has it (the substrate stage four grains at a time, the kick and
  // drift four wide, the pair loop in AVX encoding) gives the bits of the SSE2 build: every
  // grain array equal under memcmp, on one thread and on two (slices of 150 grains: four-lane
  // groups and a two-lane tail; the blocked pair loop). On a CPU without AVX2 both runs take the
  // SSE2 path, and the test still checks that the switch changes nothing.
  void wideSimdDoesNotChangeResults() {
    const pillar::Params p = scenes::fast_compression(300);
    const bool cpu_has_avx2 = pillar::World(p, scenes::pillar_packing(300, 5)).wide_simd();
    qInfo("AVX2 lanes %s on this CPU", cpu_has_avx2 ? "run" : "are not available");
    bool switch_obeyed = true;
    auto run = [&](bool wide, int threads) {
      pillar::World w(p, scenes::pillar_packing(300, 5));
      w.set_sleeping(false);  // every grain through the lanes, every step
      w.set_threads(threads, 0, 128, 0);
      w.set_adaptive_step(false);
      w.set_wide_simd(wide);
      switch_obeyed = switch_obeyed && w.wide_simd() == (wide && cpu_has_avx2);
      w.advance(4000);
      return w.state();
    };
    const pillar::WorldState narrow = run(false, 1);
    QVERIFY(narrow.contacts.size() > 100);
    for (int threads : {1, 2}) {
      const pillar::WorldState wide = run(true, threads);
      QVERIFY(switch_obeyed);
      auto same = [](const std::vector<double>& a, const std::vector<double>& b) {
        return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
      };
      QVERIFY(same(narrow.x_m, wide.x_m) && same(narrow.y_m, wide.y_m));
      QVERIFY(same(narrow.vx_m_per_s, wide.vx_m_per_s) && same(narrow.vy_m_per_s, wide.vy_m_per_s));
      QVERIFY(same(narrow.omega_rad_per_s, wide.omega_rad_per_s));
      QVERIFY(same(narrow.fx_N, wide.fx_N) && same(narrow.fy_N, wide.fy_N) && same(narrow.torque_N_m, wide.torque_N_m));
    }
  }

  // The pair loop's forms by the list's length (contact_forces.cpp, ListForm) give the same bits:
  // the shear's sign by a select (long lists), and also the touching pairs found first (very
  // long lists), against the branches of short lists. Every grain array and every contact's
  // history equal under memcmp, in the SSE2 and the AVX2 code, on one thread and on two (the
  // blocked loop), with sleepers too (pairs of two sleepers are skipped in every form).
  void pairLoopFormsKeepTheBits_data() {
    QTest::addColumn<bool>("radius_lever");
    QTest::addColumn<double>("damping_N_s_per_m");
    QTest::newRow("study's law") << false << 0.0;
    QTest::newRow("lever arm R, damped") << true << 1.0;  // each switch of the law, as the AVX2 lanes compile it
  }
  void pairLoopFormsKeepTheBits() {
    QFETCH(bool, radius_lever);
    QFETCH(double, damping_N_s_per_m);
    pillar::Params p = scenes::fast_compression(300);
    if (radius_lever) p.lever_arm = pillar::LeverArm::Radius;
    p.normal_damping_N_s_per_m = damping_N_s_per_m;
    constexpr std::int64_t never = std::numeric_limits<std::int64_t>::max();
    auto run = [&](int form, bool wide, int threads, bool sleeping) {
      pillar::World w(p, scenes::pillar_packing(300, 5));
      w.set_sleeping(sleeping);
      w.set_threads(threads, 0, 128, 0);
      w.set_adaptive_step(false);
      w.set_wide_simd(wide);
      w.set_sign_by_select_from(form >= 1 ? 0 : never);
      w.set_touching_first_from(form >= 2 ? 0 : never);
      w.advance(4000);
      return w.state();
    };
    auto same = [](const auto& a, const auto& b) {
      return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])) == 0;
    };
    for (bool wide : {false, true})
      for (int threads : {1, 2})
        for (int form : {1, 2}) {
          const bool sleeping = threads == 1 && form == 2;
          const pillar::WorldState branch = run(0, wide, threads, sleeping);
          const pillar::WorldState other = run(form, wide, threads, sleeping);
          QVERIFY(branch.contacts.size() > 100);
          QVERIFY(same(branch.x_m, other.x_m) && same(branch.y_m, other.y_m));
          QVERIFY(same(branch.vx_m_per_s, other.vx_m_per_s) && same(branch.omega_rad_per_s, other.omega_rad_per_s));
          QVERIFY(same(branch.fx_N, other.fx_N) && same(branch.torque_N_m, other.torque_N_m));
          QCOMPARE(branch.contacts.size(), other.contacts.size());
          for (size_t k = 0; k < branch.contacts.size(); ++k) {
            const pillar::ContactRecord &b = branch.contacts[k], &o = other.contacts[k];
            QVERIFY(b.i == o.i && b.j == o.j);
            QVERIFY(std::memcmp(&b.ut_x, &o.ut_x, sizeof b.ut_x) == 0 &&
                    std::memcmp(&b.ut_signed_m, &o.ut_signed_m, sizeof b.ut_signed_m) == 0);
          }
        }
    // The largest overlap, which only the watchdog reads: with a low limit every form raises the
    // same alarm (its overlap in the message) at the same step.
    auto first_alarm = [&](int form, bool wide, int threads) {
      pillar::World w(p, scenes::pillar_packing(300, 5));
      w.set_threads(threads, 0, 128, 0);
      w.set_adaptive_step(false);
      w.set_wide_simd(wide);
      w.set_sign_by_select_from(form >= 1 ? 0 : never);
      w.set_touching_first_from(form >= 2 ? 0 : never);
      w.watchdog_interval = 50;
      w.overlap_limit_over_radius = 1e-3;
      try {
        w.advance(4000);
      } catch (const pillar::BlowUpError& e) {
        return std::string(e.what());
      }
      return std::string();
    };
    for (bool wide : {false, true})
      for (int threads : {1, 2}) {
        const std::string alarm = first_alarm(0, wide, threads);
        QVERIFY2(alarm.find("overlap") != std::string::npos, alarm.c_str());
        for (int form : {1, 2}) QCOMPARE(first_alarm(form, wide, threads), alarm);
      }
  }

  void differentSeedDifferentTrajectory() {
    const pillar::Params p = scenes::fast_compression(300);
    pillar::World a(p, scenes::pillar_packing(300, 5));
    pillar::World b(p, scenes::pillar_packing(300, 6));
    a.advance(1000);
    b.advance(1000);
    QVERIFY(a.state().x_m != b.state().x_m);
  }

  // Restart from a state (as resume does) = never stopped, also for the shear history.
  void restartFromStateIsExact() {
    const pillar::Params p = scenes::fast_compression(300);
    pillar::World whole(p, scenes::pillar_packing(300, 5));
    pillar::World first(p, scenes::pillar_packing(300, 5));
    first.advance(12345);
    const pillar::WorldState saved = first.state();
    QVERIFY(!saved.contacts.empty());
    pillar::World second(saved);
    second.advance(7655);
    whole.advance(20000);
    QVERIFY(same_state(whole.state(), second.state()));
    QCOMPARE(whole.contact_count(), second.contact_count());
  }

  // Neighbour rebuild timing must not change results: a different skin gives the same run.
  void skinDoesNotChangeResults() {
    pillar::Params p = scenes::fast_compression(300);
    pillar::World a(p, scenes::pillar_packing(300, 5));
    p.skin_over_D = 0.37;
    pillar::World b(p, scenes::pillar_packing(300, 5));
    a.advance(15000);
    b.advance(15000);
    QVERIFY(a.profile().rebuilds != b.profile().rebuilds);
    QVERIFY(a.state().x_m == b.state().x_m);
    QVERIFY(a.state().vx_m_per_s == b.state().vx_m_per_s);
  }
};

QTEST_APPLESS_MAIN(TstDeterminism)
#include "tst_determinism.moc"
