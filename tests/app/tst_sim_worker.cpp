// The engine thread: commands reach the engine in order and none is lost; invalid parameters are
// refused with the reason; play, pause, step and reset; 1000 rapid play/pause/reset commands with
// no deadlock or crash.
#include <QSignalSpy>
#include <QtTest>

#include "sim_worker.h"

namespace {
bool wait_for(const std::function<bool()>& done, int ms = 60000) {
  QElapsedTimer t;
  t.start();
  while (!done()) {
    if (t.elapsed() > ms) return false;
    QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
    QThread::msleep(2);
  }
  return true;
}
pillar::Params small() {
  pillar::Params p;
  p.n_grains = 200;
  p.bar_speedup = 100;
  return p;
}
// The newest snapshot's step (the GUI side of the hand-off).
std::int64_t latest_step(sim::SimWorker& w) {
  static std::int64_t last = -1;
  if (w.snapshots().take()) last = w.snapshots().front().step;
  return last;
}
}  // namespace

class TstSimWorker : public QObject {
  Q_OBJECT
 private slots:
  void parameterEditReachesTheEngine() {
    sim::SimWorker w;
    w.start();
    pillar::Params p = small();
    w.post(sim::SetParams{p});
    p.mu_grain = 0.05;
    p.k_n_N_per_m = 2e4;
    w.post(sim::SetParams{p});
    QVERIFY(wait_for([&] { return w.commands_applied() == 2; }));
    QCOMPARE(w.params().mu_grain, 0.05);
    QCOMPARE(w.params().k_n_N_per_m, 2e4);
  }

  void invalidParametersAreRefusedWithTheReason() {
    sim::SimWorker w;
    QSignalSpy messages(&w, &sim::SimWorker::message);
    w.start();
    w.post(sim::SetParams{small()});
    pillar::Params bad = small();
    bad.dt_s = 1e-3;  // beyond the stability limit
    w.post(sim::SetParams{bad});
    QVERIFY(wait_for([&] { return w.commands_applied() == 2; }));
    QVERIFY(wait_for([&] {
      for (const auto& m : messages)
        if (m.at(0).toString().contains("stability limit")) return true;
      return false;
    }));
    QCOMPARE(w.params().dt_s, 1e-5);  // the run goes on with what it had
  }

  void playPauseStepReset() {
    sim::SimWorker w;
    w.start();
    w.post(sim::SetParams{small()});
    w.post(sim::StepOnce{250});
    QVERIFY(wait_for([&] { return latest_step(w) == 250; }));
    w.set_playing(true);
    QVERIFY(wait_for([&] { return latest_step(w) > 2000; }));
    w.set_playing(false);
    QThread::msleep(100);
    const std::int64_t paused = latest_step(w);
    QThread::msleep(300);
    QCOMPARE(latest_step(w), paused);  // paused means paused
    w.post(sim::Reset{});
    QVERIFY(wait_for([&] { return latest_step(w) == 0; }));
  }

  void thousandRapidCommandsNoDeadlock() {
    sim::SimWorker w;
    w.start();
    w.post(sim::SetParams{small()});
    for (int k = 0; k < 1000; ++k) {
      w.set_playing(k % 2 == 0);
      w.post(k % 3 == 0 ? sim::Command(sim::Reset{}) : sim::Command(sim::StepOnce{5}));
      if (k % 7 == 0) w.post(sim::SetField{render::Field(k % 7), k % 2 == 0});
    }
    const std::uint64_t expected = 1 + 1000 + (1000 + 6) / 7;
    QVERIFY2(wait_for([&] { return w.commands_applied() == expected; }, 120000), "commands were lost or the worker hung");
    w.set_playing(false);
    w.request_stop();
    QVERIFY(w.wait(10000));  // stops promptly
  }
};

QTEST_GUILESS_MAIN(TstSimWorker)
#include "tst_sim_worker.moc"
