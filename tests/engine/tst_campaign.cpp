// pillarlab-cli campaign end to end: the campaign file's errors (file, line, key, what is
// allowed), the plan, a small campaign run on this machine, a rerun that does nothing, a
// campaign killed with SIGKILL and restarted that ends with the same bits as one never
// stopped, and a changed campaign file refused with its differences.
#include <QtTest>

#include <csignal>
#include <fstream>

#include "cli_runner.h"
#include "pillar/trajectory.h"

namespace {

const char* kSmall =
    "# four small runs\n"
    "name = small\n"
    "strain = 0.012\n"
    "every = 0.002\n"
    "speedup = 100\n"
    "n = 200\n"
    "vary seed = 1, 2\n"
    "vary mu-g = 0.1, 0.3\n";

void write(const QString& path, const QString& text) {
  QFile f(path);
  QVERIFY(f.open(QIODevice::WriteOnly | QIODevice::Truncate));
  f.write(text.toUtf8());
}

// Every run's last frame in folder `a` is the same bits as in folder `b`.
void expect_same_runs(const QString& a, const QString& b, const QStringList& runs) {
  for (const QString& run : runs) {
    pillar::TrajectoryReader ra((a + "/" + run + ".h5").toStdString()), rb((b + "/" + run + ".h5").toStdString());
    QCOMPARE(ra.frame_count(), rb.frame_count());
    QCOMPARE(ra.frame_steps(), rb.frame_steps());
    const pillar::WorldState sa = ra.state(ra.frame_count() - 1), sb = rb.state(rb.frame_count() - 1);
    QVERIFY2(sa.x_m == sb.x_m && sa.y_m == sb.y_m, qPrintable(run));
    QVERIFY(sa.vx_m_per_s == sb.vx_m_per_s && sa.omega_rad_per_s == sb.omega_rad_per_s);
    QCOMPARE(sa.contacts.size(), sb.contacts.size());
  }
}

const QStringList kRuns{"seed1_mu-g0.1", "seed1_mu-g0.3", "seed2_mu-g0.1", "seed2_mu-g0.3"};

}  // namespace

class TstCampaign : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;
  QString path(const QString& name) const { return dir_.path() + "/" + name; }

 private slots:
  void initTestCase() {
    QVERIFY2(!cli_path().isEmpty(), "PILLARLAB_CLI is not set (run through ctest)");
    write(path("small.campaign"), kSmall);
  }

  void badCampaignFilesAreExplained_data() {
    QTest::addColumn<QString>("text");
    QTest::addColumn<QString>("expected");
    QTest::newRow("unknown key") << "strain = 0.1\nfoo = 3\n" << "bad.campaign:2: unknown key 'foo'; allowed: name, strain";
    QTest::newRow("empty axis") << "strain = 0.1\nvary n =\n" << "bad.campaign:2: 'vary n' has no values";
    QTest::newRow("empty value in axis") << "strain = 0.1\nvary n = 1000,,2000\n" << "bad.campaign:2: 'vary n' has an empty value";
    QTest::newRow("out of range") << "strain = 0.1\nvary mu-g = 0.1, 5\n"
                                  << "bad.campaign:2: grain-grain friction mu_g (mu-g) = 5 is out of range; allowed: 0 to 2";
    QTest::newRow("not whole") << "strain = 0.1\nn = 1000.5\n" << "bad.campaign:2: number of grains N (n) must be a whole number, got '1000.5'";
    QTest::newRow("not a number") << "strain = 0.1\nkn = stiff\n" << "bad.campaign:2: kn expects a number, got 'stiff'";
    QTest::newRow("duplicate value") << "strain = 0.1\nvary seed = 1, 2, 1\n" << "bad.campaign:2: 'vary seed' lists 1 twice";
    QTest::newRow("duplicate runs") << "strain = 0.1\nvary seed = 1, 2\nwhen seed = 2: seed = 1\n"
                                    << "runs 'seed1' and 'seed2' are the same run";
    QTest::newRow("set twice") << "strain = 0.1\nstrain = 0.2\n" << "bad.campaign:2: 'strain' is set twice (line 1 and here)";
    QTest::newRow("no strain") << "n = 1000\n" << "bad.campaign: no 'strain = ...' line";
    QTest::newRow("when not an axis") << "strain = 0.1\nwhen kn = 1: every = 0.01\n" << "bad.campaign:2: 'when kn = ...': kn is not an axis";
    QTest::newRow("when matches nothing") << "strain = 0.1\nvary n = 1000\nwhen n = 2000: every = 0.01\n"
                                          << "bad.campaign:3: 'when n = 2000' matches no run";
    QTest::newRow("fastest and dt") << "strain = 0.1\naccuracy = fastest\ndt = 1e-5\n"
                                    << "bad.campaign:3: dt is chosen by 'accuracy = fastest'";
    QTest::newRow("unstable run") << "strain = 0.1\nvary dt = 1e-5, 9e-4\n" << "run 'dt0.0009'";
  }

  void badCampaignFilesAreExplained() {
    QFETCH(QString, text);
    QFETCH(QString, expected);
    write(path("bad.campaign"), text);
    for (const char* verb : {"plan", "run"}) {
      const CliResult r = run_cli({"campaign", verb, path("bad.campaign"), "--dir", path("bad_runs")});
      QVERIFY2(r.exit_code == 1, qPrintable(r.err));
      QVERIFY2(r.err.contains(expected), qPrintable(r.err));
      QVERIFY2(!QFileInfo::exists(path("bad_runs")), "a refused campaign made its folder");
    }
  }

  void planListsEveryRunWithItsCost() {
    const CliResult r = run_cli({"campaign", "plan", path("small.campaign"), "--jobs", "2"});
    QVERIFY2(r.exit_code == 0, qPrintable(r.err));
    for (const QString& run : kRuns) QVERIFY2(r.out.contains(run), qPrintable(r.out));
    QVERIFY2(r.out.contains("4 runs, 2 at a time"), qPrintable(r.out));
    QVERIFY2(r.out.contains("total:") && r.out.contains("wall with 2 at a time"), qPrintable(r.out));
    const CliResult fast = run_cli({"campaign", "plan", QString(PILLAR_CAMPAIGN_DIR) + "/size_series_fast.campaign"});
    QVERIFY2(fast.exit_code == 0, qPrintable(fast.err));
    QVERIFY2(fast.out.contains("accuracy = fastest: dt = 4e-05 s, bar speed-up S = 30"), qPrintable(fast.out));
    QVERIFY(fast.out.contains("n64000"));
  }

  void everyShippedCampaignParses() {
    for (const QString& file : QDir(PILLAR_CAMPAIGN_DIR).entryList({"*.campaign"})) {
      const CliResult r = run_cli({"campaign", "plan", QString(PILLAR_CAMPAIGN_DIR) + "/" + file});
      QVERIFY2(r.exit_code == 0, qPrintable(file + ": " + r.err));
    }
  }

  // The whole campaign, then again: nothing to do, and the files are as they were.
  void runThenRunAgainDoesNothing() {
    const CliResult r = run_cli({"campaign", "run", path("small.campaign"), "--dir", path("whole"), "--jobs", "2"});
    QVERIFY2(r.exit_code == 0, qPrintable(r.err));
    QVERIFY2(r.err.contains("4 of 4 runs done"), qPrintable(r.err));
    for (const QString& run : kRuns) {
      pillar::TrajectoryReader in((path("whole/") + run + ".h5").toStdString());
      QCOMPARE(in.frame_count(), std::int64_t(7));  // strain 0, 0.002, ..., 0.012
      QVERIFY(QFileInfo::exists(path("whole/") + run + ".csv"));
    }
    const QDateTime modified = QFileInfo(path("whole/seed1_mu-g0.1.h5")).lastModified();
    const CliResult again = run_cli({"campaign", "run", path("small.campaign"), "--dir", path("whole")});
    QVERIFY2(again.exit_code == 0, qPrintable(again.err));
    QVERIFY2(again.err.contains("4 done, 0 to run"), qPrintable(again.err));
    QCOMPARE(QFileInfo(path("whole/seed1_mu-g0.1.h5")).lastModified(), modified);
    const CliResult st = run_cli({"campaign", "status", path("small.campaign"), "--dir", path("whole")});
    QVERIFY2(st.exit_code == 0 && st.out.contains("4 done, 0 partial"), qPrintable(st.out));
  }

  // The report across the runs: its CSVs and figures; a second report measures nothing again
  // until a run's trajectory changes.
  void reportComparesTheRunsAndCachesTheirMeasurements() {
    const CliResult r = run_cli({"campaign", "report", path("small.campaign"), "--dir", path("whole")});
    QVERIFY2(r.exit_code == 0, qPrintable(r.err));
    QCOMPARE(r.err.count("measuring "), 4);
    for (const char* file : {"runs.csv", "flow_stress_fit.csv", "stress_strain_over_seeds.csv", "width_vs_strain.png",
                             "flow_stress_vs_W0.png", "stress_strain_over_seeds.png", "theta_vs_mu_g.png"})
      QVERIFY2(QFileInfo::exists(path("whole/report/") + file), file);
    QFile runs(path("whole/report/runs.csv"));
    QVERIFY(runs.open(QIODevice::ReadOnly));
    const QStringList rows = QString(runs.readAll()).trimmed().split('\n');
    QCOMPARE(rows.size(), 5);
    QVERIFY(rows[0].startsWith("run,n,seed,mu_g,"));
    QVERIFY2(rows[1].startsWith("seed1_mu-g0.1,200,1,0.1,"), qPrintable(rows[1]));
    // Two seeds per friction: two groups in the mean and spread over seeds.
    QFile groups(path("whole/report/stress_strain_over_seeds.csv"));
    QVERIFY(groups.open(QIODevice::ReadOnly));
    const QString g = groups.readAll();
    QCOMPARE(g.count("seed1_mu-g0.1,2,"), 201);
    QCOMPARE(g.count("seed1_mu-g0.3,2,"), 201);
    const CliResult cached = run_cli({"campaign", "report", path("small.campaign"), "--dir", path("whole")});
    QVERIFY2(cached.exit_code == 0 && !cached.err.contains("measuring "), qPrintable(cached.err));
    QFile::remove(path("whole/report/cache/seed2_mu-g0.3.txt"));
    const CliResult one = run_cli({"campaign", "report", path("small.campaign"), "--dir", path("whole")});
    QVERIFY2(one.err.count("measuring ") == 1 && one.err.contains("measuring seed2_mu-g0.3"), qPrintable(one.err));
  }

  // SIGKILL to the campaign mid-run (its runs die with it), then run again: the same bits.
  void aKilledCampaignFinishesWithTheSameBits() {
    QProcess p;
    p.start(cli_path(), {"campaign", "run", path("small.campaign"), "--dir", path("killed"), "--jobs", "1"});
    QVERIFY(p.waitForStarted());
    // Kill it once one run is done and another has frames written but is not finished.
    QElapsedTimer t;
    t.start();
    bool killed = false;
    while (t.elapsed() < 120000 && !killed) {
      QTest::qWait(20);
      int done = 0, partial = 0;
      for (const QString& run : kRuns) {
        const QString h5 = path("killed/") + run + ".h5";
        if (!QFileInfo::exists(h5)) continue;
        try {
          pillar::TrajectoryReader in(h5.toStdString());
          if (in.frame_count() == 7) ++done;
          else if (in.frame_count() >= 2) ++partial;
        } catch (...) {
        }
      }
      if (done >= 1 && partial >= 1) {
        ::kill(pid_t(p.processId()), SIGKILL);
        killed = true;
      }
      if (p.state() == QProcess::NotRunning) break;
    }
    p.waitForFinished();
    QVERIFY2(killed, "the campaign ended before it could be killed mid-run");
    QTest::qWait(200);  // its runs die with it (PR_SET_PDEATHSIG)
    const CliResult st = run_cli({"campaign", "status", path("small.campaign"), "--dir", path("killed")});
    QVERIFY2(st.exit_code == 1 && st.out.contains("partial"), qPrintable(st.out));
    const CliResult r = run_cli({"campaign", "run", path("small.campaign"), "--dir", path("killed"), "--jobs", "1"});
    QVERIFY2(r.exit_code == 0, qPrintable(r.err));
    expect_same_runs(path("killed"), path("whole"), kRuns);
  }

  // A campaign file changed after its runs started is refused with the differences; in another
  // folder it runs as a new campaign.
  void aChangedCampaignIsRefused() {
    write(path("changed.campaign"), QString(kSmall).replace("vary seed = 1, 2", "vary seed = 1, 3"));
    QFile::copy(path("whole/campaign.txt"), path("copy_campaign.txt"));
    const CliResult r = run_cli({"campaign", "run", path("changed.campaign"), "--dir", path("whole")});
    QCOMPARE(r.exit_code, 1);
    QVERIFY2(r.err.contains("has changed since its runs in"), qPrintable(r.err));
    QVERIFY2(r.err.contains("removed: run seed2_mu-g0.1") && r.err.contains("added: run seed3_mu-g0.3"), qPrintable(r.err));
    QVERIFY2(r.err.contains("--dir <folder>"), qPrintable(r.err));
    QVERIFY(!QFileInfo::exists(path("whole/seed3_mu-g0.1.h5")));
    write(path("stiffer.campaign"), QString(kSmall) + "kn = 20000\n");
    const CliResult changed = run_cli({"campaign", "plan", path("stiffer.campaign")});
    QVERIFY2(changed.exit_code == 0, qPrintable(changed.err));
    const CliResult refused = run_cli({"campaign", "run", path("stiffer.campaign"), "--dir", path("whole")});
    QVERIFY2(refused.err.contains("changed: run seed1_mu-g0.1: was"), qPrintable(refused.err));
  }
};

QTEST_APPLESS_MAIN(TstCampaign)
#include "tst_campaign.moc"
