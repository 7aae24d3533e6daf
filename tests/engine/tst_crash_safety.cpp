// Slow: a run killed with SIGKILL at random moments leaves a file that opens, whose complete
// frames are intact, and that `resume` finishes.
#include <QtTest>

#include <csignal>

#include "cli_runner.h"
#include "pillar/random.h"
#include "pillar/trajectory.h"

class TstCrashSafety : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;
  QString path(const QString& name) const { return dir_.path() + "/" + name; }

 private slots:
  void killedRunsStayReadable() {
    CliResult r = run_cli({"pack", "--n", "400", "--seed", "3", "--out", path("pack.h5"), "--quiet"});
    QVERIFY2(r.exit_code == 0, qPrintable(r.err));
    pillar::Random rng(11);
    int killed_mid_run = 0;
    for (int trial = 0; trial < 12; ++trial) {
      const QString out = path(QString("k%1.h5").arg(trial));
      QProcess p;
      p.start(cli_path(), {"run", "--packing", path("pack.h5"), "--strain", "0.01", "--every", "0.00005",
                           "--speedup", "5", "--quiet", "--out", out});  // ~4 s: most kills land mid-run
      QVERIFY(p.waitForStarted());
      QTest::qWait(300 + int(rng.uniform() * 2500));
      const bool killed = p.state() == QProcess::Running;
      if (killed) ::kill(pid_t(p.processId()), SIGKILL);
      p.waitForFinished(60000);
      // On a loaded machine a kill can land before the run has made its file (it loads the
      // packing first): then there is nothing to read, and nothing was lost.
      if (killed && !QFile::exists(out)) continue;
      if (killed) ++killed_mid_run;
      std::int64_t frames = 0;
      try {
        pillar::TrajectoryReader in(out.toStdString());
        frames = in.frame_count();
        for (std::int64_t k = 0; k < frames; ++k) in.state(k);
      } catch (const std::exception& e) {
        QFAIL(qPrintable(QString("trial %1: killed file unreadable: %2").arg(trial).arg(e.what())));
      }
      if (frames == 0) continue;  // killed before the first frame: nothing to resume
      CliResult res = run_cli({"resume", out, "--strain", "0.012", "--quiet"});
      QVERIFY2(res.exit_code == 0, qPrintable(res.err));
      QVERIFY(pillar::TrajectoryReader(out.toStdString()).frame_count() > frames);
    }
    qInfo("%d of 12 runs were killed while running, after making their file", killed_mid_run);
    QVERIFY(killed_mid_run >= 6);
  }
};

QTEST_GUILESS_MAIN(TstCrashSafety)
#include "tst_crash_safety.moc"
