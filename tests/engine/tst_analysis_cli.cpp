// A short real run (N = 1000, a few frames) through analyze, export and report, end to end.
#include <QCryptographicHash>
#include <QFile>
#include <QImage>
#include <QtTest>

#include "pillar/trajectory.h"

#include <hdf5.h>

#include <fstream>
#include <set>

#include "cli_runner.h"

namespace {
QByteArray file_hash(const QString& path) {
  QFile f(path);
  f.open(QIODevice::ReadOnly);
  return QCryptographicHash::hash(f.readAll(), QCryptographicHash::Sha256);
}
int csv_rows(const QString& path) {
  std::ifstream in(path.toStdString());
  std::string line;
  int rows = -1;  // the header
  while (std::getline(in, line)) ++rows;
  return rows;
}
}  // namespace

class TstAnalysisCli : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;
  QString path(const QString& name) const { return dir_.path() + "/" + name; }

 private slots:
  void initTestCase() {
    // Frames every 0.0015 strain: (2/15) R/v_c of bar travel is 0.0017 strain at N = 1000.
    CliResult r = run_cli({"run", "--n", "1000", "--seed", "1", "--strain", "0.03", "--every", "0.0015",
                           "--speedup", "100", "--quiet", "--out", path("run.h5")});
    QVERIFY2(r.exit_code == 0, qPrintable(r.err));
  }

  void analyzeWritesEveryTableAndLeavesTheTrajectory() {
    const QByteArray before = file_hash(path("run.h5"));
    CliResult r = run_cli({"analyze", path("run.h5"), "--strains", "0.015,0.03"});
    QVERIFY2(r.exit_code == 0, qPrintable(r.err));
    QCOMPARE(file_hash(path("run.h5")), before);  // never altered
    const QString t = path("run.analysis/");
    QVERIFY(csv_rows(t + "stress_strain.csv") > 100);
    QVERIFY(csv_rows(t + "kappa.csv") > 10);
    QCOMPARE(csv_rows(t + "affine_e0.0150.csv"), 1000);
    QCOMPARE(csv_rows(t + "forces_e0.0300.csv"), 1000);
    QVERIFY(csv_rows(t + "gr.csv") > 100);
    QVERIFY(csv_rows(t + "boundary_e0.0300.csv") > 30);
    QCOMPARE(csv_rows(t + "pressure_e0.0300.csv"), 20);
    QVERIFY(csv_rows(t + "shear_lines.csv") > 5);
    QCOMPARE(csv_rows(t + "crossover_fit.csv"), 1);
    std::ifstream header((t + "stress_strain.csv").toStdString());
    std::string line;
    std::getline(header, line);
    QVERIFY2(line.find("stress_mgmu_per_D [m g mu / D]") != std::string::npos, line.c_str());
    // The HDF5 sidecar opens and carries units.
    hid_t f = H5Fopen(path("run.analysis.h5").toUtf8().constData(), H5F_ACC_RDONLY, H5P_DEFAULT);
    QVERIFY(f >= 0);
    QVERIFY(H5Aexists_by_name(f, "/stress_strain/stress_mgmu_per_D", "unit", H5P_DEFAULT) > 0);
    H5Fclose(f);
  }

  void tooShortAnIntervalSaysWhichOutputWouldServe() {
    CliResult r = run_cli({"analyze", path("run.h5"), "--measure", "velocity", "--velocity-dt", "0.01"});
    QCOMPARE(r.exit_code, 1);
    QVERIFY2(r.err.contains("rerun with --every"), qPrintable(r.err));
  }

  void exportForOvitoAndMdanalysis() {
    CliResult r = run_cli({"export", path("run.h5"), "--format", "lammps-dump", "--quiet"});
    QVERIFY2(r.exit_code == 0, qPrintable(r.err));
    std::ifstream dump(path("run.dump").toStdString());
    std::string line;
    int frames = 0, atoms_header = 0;
    while (std::getline(dump, line)) {
      if (line == "ITEM: TIMESTEP") ++frames;
      if (line.rfind("ITEM: ATOMS", 0) == 0) {
        ++atoms_header;
        QVERIFY(line.rfind("ITEM: ATOMS id type x y vx vy radius", 0) == 0);
        QVERIFY(line.find(" z ") == std::string::npos);
      }
    }
    // One dump frame per trajectory frame: 0, 0.0015, ..., 0.03, and the last step if the bar's
    // whole-step travel does not land on a frame.
    const int stored = int(pillar::TrajectoryReader(path("run.h5").toStdString()).frame_count());
    QVERIFY(stored == 21 || stored == 22);
    QCOMPARE(frames, stored);
    QCOMPARE(atoms_header, frames);
    r = run_cli({"export", path("run.h5"), "--format", "h5md3d", "--quiet"});
    QVERIFY2(r.exit_code == 0, qPrintable(r.err));
    hid_t f = H5Fopen(path("run.3d.h5").toUtf8().constData(), H5F_ACC_RDONLY, H5P_DEFAULT);
    hid_t d = H5Dopen2(f, "/particles/grains/position/value", H5P_DEFAULT);
    hid_t s = H5Dget_space(d);
    hsize_t dims[3];
    QCOMPARE(H5Sget_simple_extent_ndims(s), 3);
    H5Sget_simple_extent_dims(s, dims, nullptr);
    QCOMPARE(dims[0], hsize_t(stored));
    QCOMPARE(dims[2], hsize_t(3));
    std::vector<double> v(dims[0] * dims[1] * 3);
    H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    for (size_t i = 2; i < v.size(); i += 3) QCOMPARE(v[i], 0.0);
    H5Sclose(s);
    H5Dclose(d);
    H5Fclose(f);
  }

  void reportDrawsEveryFigure() {
    CliResult r = run_cli({"report", path("run.h5"), "--strains", "0.015", "--out", path("report")});
    QVERIFY2(r.exit_code == 0, qPrintable(r.err));
    for (const char* name : {"stress_strain", "kappa", "flow_stress_vs_W0", "boundaries", "gr",
                             "pressure_profile", "crossover", "map_Fn_e0.0150", "map_v_e0.0150",
                             "map_J2_e0.0150", "map_D2min_e0.0150"}) {
      const QString png = path("report/") + name + ".png", pdf = path("report/") + name + ".pdf";
      QVERIFY2(QFile(pdf).size() > 1000, qPrintable(pdf));
      if (!QString(name).startsWith("map_")) {  // the plots also as SVG (grain maps: PNG, PDF)
        QFile svg(path("report/") + name + ".svg");
        QVERIFY2(svg.open(QIODevice::ReadOnly) && svg.size() > 1000, qPrintable(svg.fileName()));
        QVERIFY(svg.readAll().contains("<svg"));
      }
      QImage image(png);
      QVERIFY2(!image.isNull(), qPrintable(png));
      std::set<QRgb> colours;  // not blank: a real figure has many colours
      for (int y = 0; y < image.height(); y += 7)
        for (int x = 0; x < image.width(); x += 7) colours.insert(image.pixel(x, y));
      QVERIFY2(colours.size() > 20, qPrintable(QString("%1: %2 colours").arg(name).arg(colours.size())));
    }
  }
};

QTEST_GUILESS_MAIN(TstAnalysisCli)
#include "tst_analysis_cli.moc"
