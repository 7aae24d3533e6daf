// The engine thread: commands reach the engine in order and none is lost; invalid parameters are
// refused with the reason; play, pause, step and reset; 1000 rapid play/pause/reset commands with
// no deadlock or crash.
#include <QSignalSpy>
#include <QtTest>

#include "pillar/run_plan.h"
#include "pillar/trajectory.h"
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
// Whether the worker's message signal (spied on) has carried `text`.
bool said(const QSignalSpy& messages, const QString& text) {
  for (const auto& m : messages)
    if (m.at(0).toString().contains(text)) return true;
  return false;
}
// The number of recorded frames in the worker's latest timeline_changed (spied on).
int recorded(const QSignalSpy& timeline) {
  return timeline.isEmpty() ? 0 : int(timeline.last().at(0).value<QVector<double>>().size());
}
// Plays until the timeline holds `frames` recorded frames, then pauses.
bool play_until_recorded(sim::SimWorker& w, const QSignalSpy& timeline, int frames) {
  w.set_playing(true);
  const bool reached = wait_for([&] { return recorded(timeline) >= frames; });
  w.set_playing(false);
  return reached;
}
// The newest snapshot's step (the GUI side of the hand-off); -1 before the first one.
std::int64_t latest_step(sim::SimWorker& w) {
  w.snapshots().take();
  const sim::Snapshot& s = w.snapshots().front();
  return s.sequence == 0 ? -1 : s.step;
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
    QVERIFY(wait_for([&] { return said(messages, "stability limit"); }));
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

  // Selecting a grain makes the engine send that grain's contacts, and only while selected.
  void inspectorReceivesTheSelectedGrainsContacts() {
    sim::SimWorker w;
    w.start();
    w.post(sim::SetParams{small()});
    w.post(sim::StepOnce{3000});  // compressed a little: the pillar carries load
    QVERIFY(wait_for([&] { return latest_step(w) == 3000; }));
    // A grain in the middle of the pillar touches others once it is loaded.
    w.post(sim::SetInspector{100});
    w.post(sim::StepOnce{1});
    QVERIFY(wait_for([&] { return latest_step(w) == 3001; }));
    const sim::InspectedGrain& g = w.snapshots().front().inspected;
    QCOMPARE(g.grain, 100);
    QVERIFY(!g.contacts.empty());
    for (const auto& c : g.contacts) {
      QVERIFY(c.fn_mgmu > 0);
      QVERIFY(std::abs(c.ft_mgmu) <= w.params().mu_grain * c.fn_mgmu * (1 + 1e-9));
    }
    w.post(sim::SetInspector{-1});
    w.post(sim::StepOnce{1});
    QVERIFY(wait_for([&] { return latest_step(w) == 3002; }));
    QCOMPARE(w.snapshots().front().inspected.grain, -1);
  }

  void timelineShowSaveOpen() {
    sim::SimWorker w;
    QSignalSpy timeline(&w, &sim::SimWorker::timeline_changed);
    QSignalSpy saved(&w, &sim::SimWorker::saved);
    w.start();
    w.post(sim::SetParams{small()});
    QVERIFY(play_until_recorded(w, timeline, 4));
    const QVector<double> strains = timeline.last().at(0).value<QVector<double>>();
    QVERIFY(strains[1] > strains[0]);
    // Show a recorded frame: the snapshot is that frame, not the live one.
    w.post(sim::ShowFrame{1});
    QVERIFY(wait_for([&] {
      latest_step(w);
      return w.snapshots().front().sequence > 0 && std::abs(w.snapshots().front().strain - strains[1]) < 1e-9;
    }));
    // Save: a trajectory that opens, with every recorded frame, and that can be continued.
    const QString path = QDir::tempPath() + "/pillarlab_timeline_test.h5";
    QSignalSpy file_progress(&w, &sim::SimWorker::file_progress);
    w.post(sim::SaveRun{path.toStdString()});
    QVERIFY(wait_for([&] { return !saved.isEmpty(); }));
    QVERIFY2(saved.last().at(1).toString().isEmpty(), qPrintable(saved.last().at(1).toString()));
    pillar::TrajectoryReader in(path.toStdString());
    QVERIFY(in.frame_count() >= strains.size());
    // Its progress: one report per frame written, rising to 1.
    QCOMPARE(file_progress.size(), int(in.frame_count()));
    for (int k = 1; k < file_progress.size(); ++k)
      QVERIFY(file_progress[k].at(1).toDouble() > file_progress[k - 1].at(1).toDouble());
    QCOMPARE(file_progress.last().at(0).toString(), QString("saving the run"));
    QCOMPARE(file_progress.last().at(1).toDouble(), 1.0);
    pillar::World resumed(in.state(in.frame_count() - 1));
    resumed.advance(100);
    // The crossover from the timeline: a cloud, a fit, and a note of what is not yet available.
    QSignalSpy crossover(&w, &sim::SimWorker::crossover_ready);
    w.post(sim::ComputeCrossover{});
    QVERIFY(wait_for([&] { return !crossover.isEmpty(); }));
    const auto result = crossover.last().at(0).value<sim::CrossoverResult>();
    QVERIFY(result.eta_s.size() > 100);
    QVERIFY(!result.note.isEmpty());  // a short run: the long intervals are missing, and it says so
    // A movie of the timeline, rendered on the engine thread.
    QSignalSpy movie(&w, &sim::SimWorker::movie_done);
    const QString mp4 = QDir::tempPath() + "/pillarlab_timeline_test.mp4";
    w.post(sim::ExportMovie{mp4.toStdString(), 320, 240, 10});
    QVERIFY(wait_for([&] { return !movie.isEmpty(); }));
    QVERIFY2(movie.last().at(1).toString().isEmpty(), qPrintable(movie.last().at(1).toString()));
    QVERIFY(QFileInfo(mp4).size() > 1000);
    // Open it again: playback, no stepping.
    QSignalSpy shown(&w, &sim::SimWorker::shown_frame_changed);
    QSignalSpy samples(&w, &sim::SimWorker::samples_ready);
    file_progress.clear();
    w.post(sim::OpenTrajectory{path.toStdString()});
    QVERIFY(wait_for([&] { return !shown.isEmpty() && shown.last().at(0).toInt() == 0; }));
    QCOMPARE(file_progress.size(), int(in.frame_count()));  // the open's progress too, per frame read
    QCOMPARE(file_progress.last().at(0).toString(), QString("opening pillarlab_timeline_test.h5"));
    QCOMPARE(file_progress.last().at(1).toDouble(), 1.0);
    // kappa is recomputed from the file's frames: one value per later frame. (Not bounded by 1 in a
    // transient: the substrate can dissipate stored elastic energy faster than the bar works.)
    QVERIFY(!samples.isEmpty());
    int kappas = 0;
    for (const sim::Sample& s : samples.last().at(0).value<QVector<sim::Sample>>())
      if (std::isfinite(s.kappa)) {
        QVERIFY2(s.kappa >= 0, qPrintable(QString::number(s.kappa)));
        ++kappas;
      }
    QVERIFY2(kappas >= int(strains.size()) - 1, qPrintable(QString("%1 kappa values").arg(kappas)));
    w.set_playing(true);
    QVERIFY(wait_for([&] { return shown.last().at(0).toInt() >= 2; }));
    // Reset after opening: a live run from the file's first frame.
    w.set_playing(false);
    w.post(sim::Reset{});
    w.post(sim::StepOnce{20});
    QVERIFY(wait_for([&] { return latest_step(w) == 20; }));
    // Undo the reset: back to the opened file's playback, at the frame it showed.
    const int shown_before = shown.last().at(0).toInt(), shown_signals = int(shown.size());
    QSignalSpy swapped(&w, &sim::SimWorker::run_swapped);
    w.post(sim::SwapRuns{});
    QVERIFY(wait_for([&] { return swapped.size() == 1 && int(shown.size()) > shown_signals; }));
    QCOMPARE(shown.last().at(0).toInt(), shown_before);
    QVERIFY(shown_before >= 2);
    const QVector<double> opened = timeline.last().at(0).value<QVector<double>>();  // sent by the swap
    QVERIFY(shown_before < opened.size());
    QVERIFY(wait_for([&] {  // the recorded frame on screen again, not the live run's step 20
      latest_step(w);
      return std::abs(w.snapshots().front().strain - opened[shown_before]) < 1e-9 && w.snapshots().front().step != 20;
    }));
    // Opened playing: it walks every frame, then stops by itself and says so.
    QSignalSpy stopped(&w, &sim::SimWorker::playing_stopped);
    w.post(sim::OpenTrajectory{path.toStdString(), true});
    QVERIFY(wait_for([&] { return stopped.size() == 1; }));
    QCOMPARE(shown.last().at(0).toInt(), int(in.frame_count()) - 1);
    QVERIFY(!w.playing());
  }

  // Cancel during a save: no file is written and an existing one stays byte for byte; during an
  // open: the live run stays. Either way the progress ends at 1 (the bar goes), and the next save
  // is not cancelled by the old request.
  void saveAndOpenCanBeCancelled() {
    sim::SimWorker w;
    QSignalSpy timeline(&w, &sim::SimWorker::timeline_changed);
    QSignalSpy saved(&w, &sim::SimWorker::saved);
    QSignalSpy messages(&w, &sim::SimWorker::message);
    QSignalSpy described(&w, &sim::SimWorker::run_described);
    w.start();
    w.post(sim::SetParams{small()});
    QVERIFY(play_until_recorded(w, timeline, 6));
    const QString path = QDir::tempPath() + "/pillarlab_cancel_test.h5";
    QFile::remove(path);
    w.post(sim::SaveRun{path.toStdString()});
    QVERIFY(wait_for([&] { return saved.size() == 1; }));
    QVERIFY2(saved.last().at(1).toString().isEmpty(), qPrintable(saved.last().at(1).toString()));
    QFile before_file(path);
    QVERIFY(before_file.open(QIODevice::ReadOnly));
    const QByteArray before = before_file.readAll();
    before_file.close();
    QVERIFY(play_until_recorded(w, timeline, 7));  // the timeline grows: the next save would differ

    // Cancelled at its first frame's report (on the worker's thread, as a click lands between two).
    QSignalSpy file_progress(&w, &sim::SimWorker::file_progress);
    auto cancel_at_first = connect(&w, &sim::SimWorker::file_progress, &w, [&w](const QString&, double f) {
      if (f < 1.0) w.cancel_file();
    }, Qt::DirectConnection);
    int progress_reports_at_saved = -1;  // the progress ends before saved() (its end clears the status line)
    auto count_at_saved = connect(&w, &sim::SimWorker::saved, &w, [&] { progress_reports_at_saved = int(file_progress.size()); },
                                  Qt::DirectConnection);
    w.post(sim::SaveRun{path.toStdString()});
    QVERIFY(wait_for([&] { return saved.size() == 2; }));
    disconnect(count_at_saved);
    QCOMPARE(progress_reports_at_saved, 2);
    QCOMPARE(saved.last().at(2).toBool(), true);
    const QString why = saved.last().at(1).toString();
    QVERIFY2(why.contains("cancelled after 1 of") && why.contains("existing file is as it was"), qPrintable(why));
    QFile after_file(path);
    QVERIFY(after_file.open(QIODevice::ReadOnly));
    QVERIFY(after_file.readAll() == before);
    QVERIFY(!QFile::exists(path + ".partial"));
    QCOMPARE(file_progress.last().at(1).toDouble(), 1.0);
    QCOMPARE(file_progress.size(), 2);  // the first frame, then the end

    // An open cancelled at its first frame: the live run goes on, under its own name.
    const int described_before = int(described.size());
    file_progress.clear();
    w.post(sim::OpenTrajectory{path.toStdString()});
    QVERIFY(wait_for([&] { return said(messages, "was cancelled; the run goes on as it was"); }));
    QCOMPARE(file_progress.last().at(1).toDouble(), 1.0);
    QCOMPARE(int(described.size()), described_before);
    const std::int64_t step_before = latest_step(w);
    w.post(sim::StepOnce{10});  // a playback of the file would not step
    QVERIFY(wait_for([&] { return latest_step(w) >= step_before + 10; }));

    // Not cancelled: the old request does not carry over.
    disconnect(cancel_at_first);
    w.post(sim::SaveRun{path.toStdString()});
    QVERIFY(wait_for([&] { return saved.size() == 3; }));
    QVERIFY2(saved.last().at(1).toString().isEmpty(), qPrintable(saved.last().at(1).toString()));
    QCOMPARE(saved.last().at(2).toBool(), false);
    QVERIFY(pillar::TrajectoryReader(path.toStdString()).frame_count() >= 7);
    QFile::remove(path);
  }

  void openingAForeignFileKeepsTheRun() {
    sim::SimWorker w;
    QSignalSpy messages(&w, &sim::SimWorker::message);
    w.start();
    w.post(sim::SetParams{small()});
    w.post(sim::OpenTrajectory{"/nonexistent/file.h5"});
    QVERIFY(wait_for([&] { return w.commands_applied() == 2; }));
    QVERIFY(wait_for([&] { return said(messages, "does not exist"); }));
    w.post(sim::StepOnce{10});
    QVERIFY(wait_for([&] { return latest_step(w) >= 10; }));  // the run goes on
  }

  // A restart keeps the run it replaced: SwapRuns brings it back paused where it was, and it
  // goes on exactly as if it had never been replaced; again, forward to the newer run (redo).
  void undoBringsBackTheRunARestartReplaced() {
    sim::SimWorker w;
    QSignalSpy undo(&w, &sim::SimWorker::undo_changed);
    QSignalSpy messages(&w, &sim::SimWorker::message);
    w.start();
    w.post(sim::SetParams{small()});
    w.post(sim::SwapRuns{});  // nothing replaced yet: refused, the run stays
    w.post(sim::StepOnce{300});
    QVERIFY(wait_for([&] { return latest_step(w) == 300; }));
    QVERIFY(undo.isEmpty());
    QVERIFY(wait_for([&] { return said(messages, "nothing to undo"); }));
    pillar::Params changed = small();
    changed.mu_grain = 0.05;
    w.post(sim::SetParams{changed});
    QVERIFY(wait_for([&] { return w.commands_applied() == 4 && latest_step(w) == 0; }));
    QCOMPARE(w.params().mu_grain, 0.05);
    QVERIFY(wait_for([&] { return !undo.isEmpty(); }));
    QVERIFY2(undo.last().at(0).toString().startsWith("Undo restart (back to N = 200, seed 1, at strain"),
             qPrintable(undo.last().at(0).toString()));
    w.set_playing(true);
    w.post(sim::SwapRuns{});
    QVERIFY(wait_for([&] { return w.commands_applied() == 5 && latest_step(w) == 300; }));
    QVERIFY(!w.playing());  // paused where it was left
    QCOMPARE(w.params().mu_grain, small().mu_grain);
    QVERIFY(undo.last().at(0).toString().startsWith("Redo restart (forward to N = 200"));
    w.post(sim::StepOnce{200});
    QVERIFY(wait_for([&] { return latest_step(w) == 500; }));
    const sim::Snapshot restored = w.snapshots().front();
    // The same 500 steps without the detour.
    sim::SimWorker straight;
    straight.start();
    straight.post(sim::SetParams{small()});
    straight.post(sim::StepOnce{300});
    straight.post(sim::StepOnce{200});
    QVERIFY(wait_for([&] { return latest_step(straight) == 500; }));
    const sim::Snapshot& direct = straight.snapshots().front();
    QCOMPARE(restored.strain, direct.strain);
    QCOMPARE(restored.stress_mgmu_per_D, direct.stress_mgmu_per_D);
    QVERIFY(restored.scene.xy == direct.scene.xy);
    // Redo: forward to the newer run, at its step 0 with its own parameters.
    w.post(sim::SwapRuns{});
    QVERIFY(wait_for([&] { return w.commands_applied() == 7 && latest_step(w) == 0; }));
    QCOMPARE(w.params().mu_grain, 0.05);
    QVERIFY(undo.last().at(0).toString().startsWith("Undo restart (back to N = 200"));
  }

  // A new packing can be cancelled: the run it would have replaced goes on, and the progress
  // bar is told that the packing is over.
  void cancelledPackingKeepsTheRun() {
    sim::SimWorker w;
    QSignalSpy progress(&w, &sim::SimWorker::packing_progress);
    QSignalSpy messages(&w, &sim::SimWorker::message);
    w.start();
    w.post(sim::SetParams{small()});
    w.post(sim::StepOnce{40});
    QVERIFY(wait_for([&] { return latest_step(w) == 40; }));
    pillar::Params big = small();
    // N = 64000: its first minimisation alone took 28 s to reach a cancel asked only between
    // minimisations; the cancel is asked inside them too (measured: 10 ms), so 10 s is ample.
    big.n_grains = 64000;
    progress.clear();
    w.post(sim::SetParams{big});
    QVERIFY(wait_for([&] { return !progress.isEmpty(); }));
    QTest::qWait(1000);  // well inside the first minimisation
    w.cancel_packing();
    QVERIFY2(wait_for([&] { return w.commands_applied() == 3; }, 10000), "the packing did not stop within 10 s of Cancel");
    QVERIFY(wait_for([&] { return said(messages, "the new packing was cancelled; the run goes on as it was"); }));
    QCOMPARE(progress.last().at(0).toDouble(), 1.0);
    QCOMPARE(w.params().n_grains, 200);
    w.post(sim::StepOnce{10});
    QVERIFY(wait_for([&] { return latest_step(w) == 50; }));  // the old run, where it was
  }

  // Closing the window stops the worker; in the middle of a large packing that is as prompt.
  void stopDuringAPackingIsPrompt() {
    sim::SimWorker w;
    QSignalSpy progress(&w, &sim::SimWorker::packing_progress);
    w.start();
    pillar::Params big = small();
    big.n_grains = 64000;
    w.post(sim::SetParams{big});
    QVERIFY(wait_for([&] { return !progress.isEmpty(); }));
    QTest::qWait(1000);
    w.request_stop();
    QVERIFY2(w.wait(10000), "the worker did not stop within 10 s during a packing");
  }

  // Play pauses by itself at the pause strain, on its very step, says so, and goes on past it
  // when played again.
  void playPausesAtThePauseStrain() {
    sim::SimWorker w;
    QSignalSpy messages(&w, &sim::SimWorker::message);
    QSignalSpy stopped(&w, &sim::SimWorker::playing_stopped);
    QSignalSpy reset(&w, &sim::SimWorker::run_reset);
    w.set_pause_strain(0.004);
    w.start();
    w.post(sim::SetParams{small()});
    QVERIFY(wait_for([&] { return w.commands_applied() == 1; }));
    w.set_playing(true);
    QVERIFY(wait_for([&] { return stopped.count() == 1; }));
    QVERIFY(!w.playing());
    QVERIFY(said(messages, "paused at strain 0.0040"));
    QTest::qWait(300);  // nothing runs on
    const std::int64_t at = latest_step(w);
    const pillar::Params p = w.params();
    // The very step of the run's own plan (H0 of the packing, v and dt of the run), not the end
    // of a slice of up to 2^20 steps.
    QCOMPARE(reset.count(), 1);
    const double h0_m = reset.first().at(1).toDouble() * p.diameter_large_m;
    QCOMPARE(at, pillar::RunPlan::steps_for_strain(p, h0_m, 0.004));
    QVERIFY(std::abs(w.snapshots().front().strain - 0.004) < 1e-5);
    w.set_playing(true);
    QVERIFY(wait_for([&] { return latest_step(w) > at + 1000; }));
    QCOMPARE(stopped.count(), 1);  // once per crossing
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

QTEST_MAIN(TstSimWorker)  // a QApplication: the movie export paints text
#include "tst_sim_worker.moc"
