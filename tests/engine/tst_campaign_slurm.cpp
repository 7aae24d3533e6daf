// pillarlab-cli campaign submit on a real one-node Slurm cluster (tests/slurm/cluster.sh starts
// Debian's slurmctld, slurmd and munged for this test and stops them after it): a campaign
// submitted with sbatch gives the same bits as `campaign run`; a task preempted (scontrol
// requeue), one cancelled (scancel) and submitted again, and one signalled before its time limit
// (SIGUSR1, after which it requeues itself) each finish with the uninterrupted run's bits.
#include <QtTest>

#include "cli_runner.h"
#include "pillar/trajectory.h"

namespace {

void write(const QString& path, const QString& text) {
  QFile f(path);
  QVERIFY(f.open(QIODevice::WriteOnly | QIODevice::Truncate));
  f.write(text.toUtf8());
}

QString run_tool(const QString& program, const QStringList& args, int* exit_code = nullptr) {
  QProcess p;
  p.setProcessChannelMode(QProcess::MergedChannels);
  p.start(program, args);
  p.waitForFinished(120000);
  if (exit_code) *exit_code = p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1;
  return QString::fromLocal8Bit(p.readAll()).trimmed();
}

// Every frame of the uninterrupted run `ref` is in `got` with the same bits (an interrupted run
// may hold one more frame, where it stopped), and both end at the same step with the same state.
void expect_same_run(const QString& ref, const QString& got) {
  pillar::TrajectoryReader a(ref.toStdString()), b(got.toStdString());
  const std::vector<std::int64_t> sa = a.frame_steps(), sb = b.frame_steps();
  QCOMPARE(sa.back(), sb.back());
  for (size_t k = 0; k < sa.size(); ++k) {
    const auto at = std::find(sb.begin(), sb.end(), sa[k]);
    QVERIFY2(at != sb.end(), qPrintable(got + ": no frame at step " + QString::number(sa[k])));
    const pillar::WorldState x = a.state(std::int64_t(k)), y = b.state(std::int64_t(at - sb.begin()));
    QVERIFY2(x.x_m == y.x_m && x.y_m == y.y_m && x.vx_m_per_s == y.vx_m_per_s && x.omega_rad_per_s == y.omega_rad_per_s,
             qPrintable(got + ": frame at step " + QString::number(sa[k]) + " differs"));
  }
}

// Waits until `campaign collect` says every run is complete.
bool wait_complete(const QString& campaign, const QString& dir, int seconds) {
  QElapsedTimer t;
  t.start();
  while (t.elapsed() < seconds * 1000) {
    if (run_cli({"campaign", "collect", campaign, "--dir", dir}).exit_code == 0) return true;
    QTest::qWait(500);
  }
  return false;
}

int frames(const QString& h5) {
  try {
    return int(pillar::TrajectoryReader(h5.toStdString()).frame_count());
  } catch (...) {
    return 0;
  }
}

}  // namespace

class TstCampaignSlurm : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;
  QString path(const QString& name) const { return dir_.path() + "/" + name; }
  QString cluster_script() const { return QString(PILLAR_SOURCE_DIR) + "/tests/slurm/cluster.sh"; }

 private slots:
  void initTestCase() {
    QVERIFY2(!cli_path().isEmpty(), "PILLARLAB_CLI is not set (run through ctest)");
    int code = 0;
    const QString said = run_tool(cluster_script(), {"start", path("slurm")}, &code);
    if (code == 77) QSKIP(qPrintable(said));
    QVERIFY2(code == 0, qPrintable(said));
    qputenv("SLURM_CONF", (path("slurm") + "/slurm.conf").toUtf8());
    qInfo("%s", qPrintable(said));
  }

  void cleanupTestCase() { run_tool(cluster_script(), {"stop", path("slurm")}); }

  void submittedCampaignGivesTheLocalBits() {
    write(path("small.campaign"),
          "name = small\nstrain = 0.012\nevery = 0.002\nspeedup = 100\nn = 200\nvary seed = 1, 2\nvary mu-g = 0.1, 0.3\n");
    const CliResult local = run_cli({"campaign", "run", path("small.campaign"), "--dir", path("local")});
    QVERIFY2(local.exit_code == 0, qPrintable(local.err));
    const CliResult sub = run_cli({"campaign", "submit", path("small.campaign"), "--slurm", "--dir", path("slurm_small"),
                                   "--max-running", "2"});
    QVERIFY2(sub.exit_code == 0, qPrintable(sub.err));
    QVERIFY2(sub.err.contains("submitted 4 of 4 runs as Slurm job"), qPrintable(sub.err));
    QFile script(path("slurm_small/campaign.sbatch"));
    QVERIFY(script.open(QIODevice::ReadOnly));
    QVERIFY(QString(script.readAll()).contains("#SBATCH --array=0,1,2,3%2"));
    QVERIFY2(wait_complete(path("small.campaign"), path("slurm_small"), 180), "the Slurm campaign did not complete");
    for (const char* run : {"seed1_mu-g0.1", "seed1_mu-g0.3", "seed2_mu-g0.1", "seed2_mu-g0.3"})
      expect_same_run(path("local/") + run + ".h5", path("slurm_small/") + run + ".h5");
    const CliResult again = run_cli({"campaign", "submit", path("small.campaign"), "--slurm", "--dir", path("slurm_small")});
    QVERIFY2(again.exit_code == 0 && again.err.contains("nothing to submit"), qPrintable(again.err));
  }

  void interruptedTasksFinishWithTheSameBits() {
    // Three runs at the study's bar speed, a few seconds each: long enough to interrupt.
    write(path("slow.campaign"), "name = slow\nstrain = 0.02\nevery = 0.002\nn = 200\nvary seed = 1, 2, 3\n");
    const CliResult local = run_cli({"campaign", "run", path("slow.campaign"), "--dir", path("slow_local")});
    QVERIFY2(local.exit_code == 0, qPrintable(local.err));
    const CliResult sub = run_cli({"campaign", "submit", path("slow.campaign"), "--slurm", "--dir", path("slow_slurm"),
                                   "--time", "10:00"});
    QVERIFY2(sub.exit_code == 0, qPrintable(sub.err));
    const QString job = sub.out.trimmed();
    QFile script(path("slow_slurm/campaign.sbatch"));
    QVERIFY(script.open(QIODevice::ReadOnly));
    QVERIFY(QString(script.readAll()).contains("#SBATCH --signal=B:USR1@60"));
    // Two tasks run at once on the two CPUs: wait until both have frames, then interrupt them.
    QElapsedTimer t;
    t.start();
    while (t.elapsed() < 120000 && (frames(path("slow_slurm/seed1.h5")) < 3 || frames(path("slow_slurm/seed2.h5")) < 3))
      QTest::qWait(100);
    QVERIFY2(frames(path("slow_slurm/seed1.h5")) < 11 && frames(path("slow_slurm/seed2.h5")) < 11, "finished too soon");
    int code = 0;
    // Task 0: the signal before the time limit; it writes a last frame and requeues itself.
    QString said = run_tool("scancel", {"--signal=USR1", "--batch", job + "_0"}, &code);
    QVERIFY2(code == 0, qPrintable(said));
    // Task 1: cancelled; submitted again below, it resumes from its last frame.
    said = run_tool("scancel", {job + "_1"}, &code);
    QVERIFY2(code == 0, qPrintable(said));
    // Task 2, once it runs: preempted (requeued by the cluster).
    while (t.elapsed() < 150000 && frames(path("slow_slurm/seed3.h5")) < 3) QTest::qWait(100);
    QVERIFY2(frames(path("slow_slurm/seed3.h5")) < 11, "run 3 finished too soon");
    said = run_tool("scontrol", {"requeue", job + "_2"}, &code);
    QVERIFY2(code == 0, qPrintable(said));
    // Once task 1 has left the queue, submit again: only run 2 (index 1) is neither done nor queued.
    while (t.elapsed() < 180000 && run_tool("squeue", {"-h", "-r", "-j", job}).contains(job + "_1 "))
      QTest::qWait(200);
    QTest::qWait(500);
    const CliResult again = run_cli({"campaign", "submit", path("slow.campaign"), "--slurm", "--dir", path("slow_slurm")});
    QVERIFY2(again.exit_code == 0, qPrintable(again.err));
    QVERIFY2(again.err.contains("submitted 1 of 3 runs"), qPrintable(again.err));
    QVERIFY2(wait_complete(path("slow.campaign"), path("slow_slurm"), 240), "the interrupted campaign did not complete");
    for (const char* run : {"seed1", "seed2", "seed3"})
      expect_same_run(path("slow_local/") + run + ".h5", path("slow_slurm/") + run + ".h5");
    QFile out0(path("slow_slurm/slurm-" + job + "_0.out"));
    QVERIFY(out0.open(QIODevice::ReadOnly));
    const QString log0 = out0.readAll();
    QVERIFY2(log0.contains("stopped before the time limit at its last frame; requeued"), qPrintable(log0));
    QVERIFY2(log0.contains("resumed from its last frame"), qPrintable(log0));
  }
};

QTEST_APPLESS_MAIN(TstCampaignSlurm)
#include "tst_campaign_slurm.moc"
