// pillarlab-cli end to end: run, resume equivalence, Ctrl-C, bad input, --help.
#include <QtTest>

#include <csignal>
#include <fstream>

#include "cli_runner.h"
#include "mp4_frames.h"
#include "pillar/errors.h"
#include "pillar/trajectory.h"

namespace {
void expect_same_last_frame(const std::string& a, const std::string& b) {
  pillar::TrajectoryReader ra(a), rb(b);
  const pillar::WorldState sa = ra.state(ra.frame_count() - 1), sb = rb.state(rb.frame_count() - 1);
  QCOMPARE(sa.step, sb.step);
  QVERIFY(sa.x_m == sb.x_m);
  QVERIFY(sa.vx_m_per_s == sb.vx_m_per_s);
  QVERIFY(sa.omega_rad_per_s == sb.omega_rad_per_s);
  QCOMPARE(sa.contacts.size(), sb.contacts.size());
}
}  // namespace

class TstCli : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;
  QString path(const char* name) const { return dir_.path() + "/" + name; }
  const QStringList small_run{"run", "--n", "200", "--seed", "1", "--every", "0.001", "--speedup", "100", "--quiet"};

 private slots:
  void initTestCase() {
    QVERIFY2(!cli_path().isEmpty(), "PILLARLAB_CLI is not set (run through ctest)");
    CliResult r = run_cli({"pack", "--n", "200", "--seed", "1", "--out", path("pack.h5"), "--quiet"});
    QVERIFY2(r.exit_code == 0, qPrintable(r.err));
  }

  void runWritesTrajectoryAndTable() {
    CliResult r = run_cli(QStringList(small_run) << "--strain" << "0.004" << "--packing" << path("pack.h5")
                                                 << "--out" << path("a.h5"));
    QVERIFY2(r.exit_code == 0, qPrintable(r.err));
    pillar::TrajectoryReader in(path("a.h5").toStdString());
    QCOMPARE(in.frame_count(), std::int64_t(5));  // strain 0, 0.001, ..., 0.004
    std::ifstream csv(path("a.csv").toStdString());
    std::string header, line;
    std::getline(csv, header);
    QVERIFY(header.find("stress_mgmu_per_D") != std::string::npos);
    int rows = 0;
    while (std::getline(csv, line)) ++rows;
    QCOMPARE(size_t(rows), in.samples().size());
    QVERIFY(rows >= 40);
    QVERIFY(in.samples().back().bar_force_N > 0);
  }

  void resumeEqualsUninterrupted() {
    CliResult r = run_cli(QStringList(small_run) << "--strain" << "0.0025" << "--packing" << path("pack.h5")
                                                 << "--out" << path("b.h5"));
    QVERIFY2(r.exit_code == 0, qPrintable(r.err));
    r = run_cli({"resume", path("b.h5"), "--strain", "0.004", "--quiet"});
    QVERIFY2(r.exit_code == 0, qPrintable(r.err));
    expect_same_last_frame(path("a.h5").toStdString(), path("b.h5").toStdString());
    // The resumed table holds the same rows as the uninterrupted one where both have them.
    auto samples_a = pillar::TrajectoryReader(path("a.h5").toStdString()).samples();
    auto samples_b = pillar::TrajectoryReader(path("b.h5").toStdString()).samples();
    for (const auto& sb : samples_b)
      for (const auto& sa : samples_a)
        if (sa.step == sb.step) QCOMPARE(sa.stress_N_per_m, sb.stress_N_per_m);
  }

  void interruptLeavesResumableFile() {
    const QStringList args = {"run", "--n", "200", "--seed", "1", "--packing", path("pack.h5"), "--every",
                              "0.0005", "--speedup", "1", "--strain", "0.008", "--quiet"};
    CliResult ref = run_cli(QStringList(args) << "--out" << path("ref.h5"));
    QVERIFY2(ref.exit_code == 0, qPrintable(ref.err));
    QProcess p;
    p.start(cli_path(), QStringList(args) << "--out" << path("int.h5"));
    QVERIFY(p.waitForStarted());
    QTest::qWait(1500);
    QVERIFY2(p.state() == QProcess::Running, "the run finished before it could be interrupted");
    ::kill(pid_t(p.processId()), SIGINT);
    QVERIFY(p.waitForFinished(60000));
    QCOMPARE(p.exitCode(), 130);
    QVERIFY(QString(p.readAllStandardError()).contains("resume"));
    QVERIFY(pillar::TrajectoryReader(path("int.h5").toStdString()).frame_count() >= 1);
    CliResult r = run_cli({"resume", path("int.h5"), "--strain", "0.008", "--quiet"});
    QVERIFY2(r.exit_code == 0, qPrintable(r.err));
    expect_same_last_frame(path("ref.h5").toStdString(), path("int.h5").toStdString());
  }

  // Ctrl-C (or kill) during a movie: the frames so far are a movie that plays, and it says so.
  void interruptedRenderKeepsAPlayableMovie() {
    CliResult r = run_cli(QStringList(small_run) << "--packing" << path("pack.h5") << "--strain" << "0.05"
                                                 << "--every" << "0.0005" << "--out" << path("movie_src.h5"));
    QVERIFY2(r.exit_code == 0, qPrintable(r.err));
    const int frames = pillar::TrajectoryReader(path("movie_src.h5").toStdString()).frame_count();
    const QStringList render{"render", path("movie_src.h5"), "--field", "species", "--quiet"};
    CliResult whole = run_cli(QStringList(render) << "--width" << "320" << "--height" << "240" << "--movie" << path("whole.mp4"));
    QVERIFY2(whole.exit_code == 0, qPrintable(whole.err));
    QCOMPARE(mp4_video_frames(path("whole.mp4")), frames);  // the reader counts what was written

    QProcess p;
    p.start(cli_path(), QStringList(render) << "--movie" << path("cut.mp4") << "--frames" << path("cut_frames"));
    QVERIFY(p.waitForStarted());
    QVERIFY(QTest::qWaitFor([&] { return QDir(path("cut_frames")).entryList({"*.png"}).size() >= 3; }, 120000));
    QVERIFY2(p.state() == QProcess::Running, "the render finished before it could be interrupted");
    ::kill(pid_t(p.processId()), SIGINT);
    QVERIFY(p.waitForFinished(60000));
    QCOMPARE(p.exitCode(), 130);
    const QString said = p.readAllStandardError();
    const QRegularExpressionMatch m = QRegularExpression("interrupted after (\\d+) of (\\d+) frames; the movie").match(said);
    QVERIFY2(m.hasMatch(), qPrintable(said));
    const int kept = m.captured(1).toInt();
    QVERIFY(kept >= 3 && kept < frames);
    QCOMPARE(m.captured(2).toInt(), frames);
    QCOMPARE(mp4_video_frames(path("cut.mp4")), kept);
  }

  // A run writing its trajectory in one process, and a second writer in another: `resume` and
  // `run --overwrite` on it are refused with the reason while `analyze` reads it, and the run
  // ends with every frame it meant to write.
  void aLiveTrajectoryHasOneWriter() {
    const QStringList args = {"run", "--n", "200", "--seed", "1", "--packing", path("pack.h5"), "--every",
                              "0.0025", "--speedup", "1", "--strain", "0.02", "--quiet", "--out", path("live.h5")};
    QProcess live;
    live.start(cli_path(), args);
    QVERIFY(live.waitForStarted());
    QVERIFY(QTest::qWaitFor([&] {
      try {
        return pillar::TrajectoryReader(path("live.h5").toStdString()).frame_count() >= 1;
      } catch (const pillar::FileError&) {
        return false;  // not created yet
      }
    }, 120000));
    QVERIFY2(live.state() == QProcess::Running, "the run ended before a second writer could try");
    const CliResult resume = run_cli({"resume", path("live.h5"), "--strain", "0.01", "--quiet"});
    const CliResult replace = run_cli(QStringList(small_run) << "--out" << path("live.h5") << "--overwrite");
    const CliResult read = run_cli({"analyze", path("live.h5"), "--measure", "stress"});
    QVERIFY2(live.state() == QProcess::Running, "the run ended while the others tried: they proved nothing");
    QVERIFY(live.waitForFinished(600000));
    QCOMPARE(live.exitCode(), 0);
    for (const CliResult& r : {resume, replace}) {
      QCOMPARE(r.exit_code, 1);
      QVERIFY2(r.err.contains("is open in another program") && r.err.contains("nothing was changed"), qPrintable(r.err));
    }
    QVERIFY2(read.exit_code == 0, qPrintable(read.err));
    QCOMPARE(pillar::TrajectoryReader(path("live.h5").toStdString()).frame_count(), std::int64_t(9));  // 0.02 / 0.0025 + 1
  }

  void badInputIsExplained_data() {
    QTest::addColumn<QStringList>("args");
    QTest::addColumn<int>("code");
    QTest::addColumn<QString>("says");
    QTest::newRow("k_n too small") << QStringList{"run", "--kn", "1"} << 1 << "allowed";
    QTest::newRow("dt unstable") << QStringList{"run", "--dt", "0.0009"} << 1 << "stability limit";
    QTest::newRow("unknown option") << QStringList{"run", "--frobnicate", "1"} << 2 << "unknown option";
    QTest::newRow("not a number") << QStringList{"run", "--mu-g", "lots"} << 2 << "expects a number";
    QTest::newRow("missing value") << QStringList{"run", "--n"} << 2 << "needs a value";
    QTest::newRow("resume missing") << QStringList{"resume", "/nonexistent/x.h5", "--strain", "0.1"} << 1 << "does not exist";
    QTest::newRow("unknown command") << QStringList{"fly"} << 2 << "unknown command";
    QTest::newRow("bad lever arm") << QStringList{"run", "--lever-arm", "long"} << 2 << "lever-arm";
    QTest::newRow("fractional samples per frame")
        << QStringList{"run", "--samples-per-frame", "2.5"} << 2 << "--samples-per-frame must be a whole number from 1 to 10000, got '2.5'";
    QTest::newRow("fractional fps") << QStringList{"render", "x.h5", "--movie", "x.mp4", "--fps", "12.5"} << 2
                                    << "--fps must be a whole number from 1 to 120, got '12.5'";
    QTest::newRow("tiny movie") << QStringList{"render", "x.h5", "--movie", "x.mp4", "--width", "10"} << 2
                                << "--width must be a whole number from 64 to 8192, got '10'";
    QTest::newRow("unknown field named") << QStringList{"render", "x.h5", "--movie", "x.mp4", "--field", "heat"} << 2
                                         << "unknown --field 'heat'; one of: species, v";
  }
  void badInputIsExplained() {
    QFETCH(QStringList, args);
    QFETCH(int, code);
    QFETCH(QString, says);
    CliResult r = run_cli(args, 60000);
    QCOMPARE(r.exit_code, code);
    QVERIFY2(r.err.contains(says), qPrintable(r.err));
  }

  // A trajectory, its table or a packing that exists is kept unless --overwrite says otherwise.
  void existingFilesAreKept() {
    const auto write = [](const QString& file, const QByteArray& text) {
      QFile f(file);
      QVERIFY(f.open(QIODevice::WriteOnly));
      f.write(text);
    };
    const auto contents = [](const QString& file) {
      QFile f(file);
      return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
    };
    const QStringList run = QStringList(small_run) << "--strain" << "0.001" << "--packing" << path("pack.h5");
    write(path("keep.h5"), "a day of work");
    CliResult r = run_cli(QStringList(run) << "--out" << path("keep.h5"));
    QCOMPARE(r.exit_code, 2);
    QVERIFY2(r.err.contains("exists") && r.err.contains("--overwrite") && r.err.contains("resume"), qPrintable(r.err));
    QCOMPARE(contents(path("keep.h5")), QByteArray("a day of work"));
    write(path("keep.csv"), "a table");
    r = run_cli(QStringList(run) << "--out" << path("new.h5") << "--csv" << path("keep.csv"));
    QCOMPARE(r.exit_code, 2);
    QVERIFY2(r.err.contains("--csv"), qPrintable(r.err));
    QVERIFY(!QFile::exists(path("new.h5")));  // refused before anything was written
    QCOMPARE(contents(path("keep.csv")), QByteArray("a table"));
    r = run_cli({"pack", "--n", "200", "--seed", "1", "--out", path("keep.h5"), "--quiet"});
    QCOMPARE(r.exit_code, 2);
    QCOMPARE(contents(path("keep.h5")), QByteArray("a day of work"));
    // Asked: replaced by a trajectory that opens, and its table.
    r = run_cli(QStringList(run) << "--out" << path("keep.h5") << "--overwrite");
    QVERIFY2(r.exit_code == 0, qPrintable(r.err));
    QVERIFY(pillar::TrajectoryReader(path("keep.h5").toStdString()).frame_count() >= 1);
    QVERIFY(contents(path("keep.csv")).startsWith("step,time_s,strain,"));
  }

  // An output on an input, or on another output, is refused before anything is written, also
  // through a symbolic link, and the input keeps every byte.
  void anOutputNeverLandsOnAnInput() {
    const QString traj = path("a.h5"), link = path("a_link.h5");
    QFile::link(traj, link);
    auto bytes = [](const QString& f) {
      QFile file(f);
      return file.open(QIODevice::ReadOnly) ? file.readAll() : QByteArray();
    };
    const QByteArray before = bytes(traj), packing = bytes(path("pack.h5"));
    QVERIFY(!before.isEmpty());
    const QList<QPair<QStringList, QString>> cases{
        {{"export", traj, "--format", "lammps-dump", "--out", traj}, "--out '" + traj + "' is the trajectory"},
        {{"export", traj, "--format", "h5md3d", "--out", link}, "is the trajectory '" + traj + "' itself"},
        {{"render", traj, "--movie", traj, "--quiet"}, "--movie '" + traj + "' is the trajectory"},
        {{"render", link, "--frames", traj, "--quiet"}, "--frames '" + traj + "' is the trajectory"},
        {{"resume", traj, "--strain", "0.01", "--csv", link, "--quiet"}, "--csv '" + link + "' is the trajectory"},
        {QStringList(small_run) << "--strain" << "0.002" << "--out" << path("g.h5") << "--csv" << path("g.h5"),
         "--csv '" + path("g.h5") + "' and --out '" + path("g.h5") + "' are the same file"},
        {QStringList(small_run) << "--strain" << "0.002" << "--packing" << path("pack.h5") << "--out" << path("pack.h5")
                                << "--overwrite",
         "--out '" + path("pack.h5") + "' is the packing"},
    };
    for (const auto& [args, expected] : cases) {
      const CliResult r = run_cli(args);
      QVERIFY2(r.exit_code == 2, qPrintable(args.join(' ') + ": " + r.err));
      QVERIFY2(r.err.contains(expected), qPrintable(r.err));
    }
    QCOMPARE(bytes(traj), before);
    QCOMPARE(bytes(path("pack.h5")), packing);
    QVERIFY(!QFileInfo::exists(path("g.h5")));
  }

  void foreignPackingIsRefused() {
    std::ofstream(path("junk.h5").toStdString()) << "junk";
    CliResult r = run_cli({"run", "--packing", path("junk.h5"), "--out", path("x.h5")});
    QCOMPARE(r.exit_code, 1);
    QVERIFY2(r.err.contains("not an HDF5 file"), qPrintable(r.err));
  }

  // pack --certify: the same packing, and the summary says the jammed neighbour was certified.
  void packCertifiesTheJammedNeighbour() {
    CliResult r = run_cli({"pack", "--n", "200", "--seed", "1", "--certify", "--out", path("pack_c.h5")});
    QVERIFY2(r.exit_code == 0, qPrintable(r.err));
    QVERIFY2((r.out + r.err).contains("certified at the study's tolerance"), qPrintable(r.out + r.err));
    const pillar::Packing plain = pillar::read_packing(path("pack.h5").toStdString());
    const pillar::Packing certified = pillar::read_packing(path("pack_c.h5").toStdString());
    QVERIFY(plain.x_m == certified.x_m);
    QVERIFY(plain.y_m == certified.y_m);
  }

  void helpForEveryCommand() {
    for (const char* c : {"run", "resume", "pack"}) {
      CliResult r = run_cli({c, "--help"});
      QCOMPARE(r.exit_code, 0);
      QVERIFY(r.out.contains("usage: pillarlab-cli"));
    }
    QVERIFY(run_cli({"run", "--help"}).out.contains("--kn"));
  }
};

QTEST_GUILESS_MAIN(TstCli)
#include "tst_cli.moc"
