// bench_work_precision's cache of runs (tests/bench/protocol_result_file.h): a result reloads bit
// for bit, NaN bins included, and a file that is cut short or foreign reads as missing, so that
// the run is made again instead of a half result entering the table.
#include <QtTest>

#include <cstring>
#include <fstream>

#include "protocol_result_file.h"

namespace {
bench::ProtocolResult sample() {
  bench::ProtocolResult r;
  r.wall_s = 1070.8712345678901;
  r.stress_bins = {0.1, 1.0 / 3.0, NAN, 14.215000000000003};
  r.flow_stress = 14.333200000000001;
  r.mean_d2min_R2 = 6.8169782370707855e-05;
  r.boundary.left_over_W0 = {-0.5, -0.51234567890123456};
  r.boundary.right_over_W0 = {0.5, 0.49999999999999994};
  return r;
}
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0 || (std::isnan(a) && std::isnan(b)); }
bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (size_t k = 0; k < a.size(); ++k)
    if (!same_bits(a[k], b[k])) return false;
  return true;
}
}  // namespace

class TstProtocolResultFile : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;
  std::string file(const char* name) { return (dir_.path() + "/" + name).toStdString(); }

 private slots:
  void aResultReloadsBitForBit() {
    const bench::ProtocolResult r = sample();
    bench::save_result(r, file("run.txt"));
    bench::ProtocolResult back;
    QVERIFY(bench::load_result(file("run.txt"), &back));
    QVERIFY(back.stable);
    QVERIFY(same_bits(back.wall_s, r.wall_s));
    QVERIFY(same_bits(back.flow_stress, r.flow_stress));
    QVERIFY(same_bits(back.mean_d2min_R2, r.mean_d2min_R2));
    QVERIFY(same_bits(back.stress_bins, r.stress_bins));
    QVERIFY(std::isnan(back.stress_bins[2]));
    QVERIFY(same_bits(back.boundary.left_over_W0, r.boundary.left_over_W0));
    QVERIFY(same_bits(back.boundary.right_over_W0, r.boundary.right_over_W0));
  }

  void aStoppedRunKeepsItsMessage() {
    bench::ProtocolResult r;
    r.stable = false;
    r.failure = "blow-up at step 21: overlap 0.6 D";
    r.wall_s = 0.1;
    r.flow_stress = NAN;
    r.mean_d2min_R2 = NAN;
    bench::save_result(r, file("stopped.txt"));
    bench::ProtocolResult back;
    QVERIFY(bench::load_result(file("stopped.txt"), &back));
    QVERIFY(!back.stable);
    QCOMPARE(QString::fromStdString(back.failure), QString::fromStdString(r.failure));
    QVERIFY(std::isnan(back.flow_stress));
  }

  void aCutOrForeignFileReadsAsMissing() {
    bench::save_result(sample(), file("whole.txt"));
    std::ifstream in(file("whole.txt"));
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    bench::ProtocolResult back;
    for (size_t cut : {size_t(0), size_t(10), text.size() / 2, text.find("right_over_W0") + 18}) {
      std::ofstream(file("cut.txt")) << text.substr(0, cut);
      QVERIFY2(!bench::load_result(file("cut.txt"), &back), qPrintable(QString("cut at %1").arg(cut)));
    }
    std::ofstream(file("foreign.txt")) << "dt_s,speedup,wall_s\n1e-5,1,3\n";
    QVERIFY(!bench::load_result(file("foreign.txt"), &back));
    QVERIFY(!bench::load_result(file("missing.txt"), &back));
  }

  void theFileNameHoldsTheSetting() {
    const std::string a = bench::result_file_name("d", 1000, 0.2, 2e-5, 30, 1);
    QCOMPARE(QString::fromStdString(a), QString("d/n1000_strain0.2_dt2e-05_S30_draw1.txt"));
    QVERIFY(a != bench::result_file_name("d", 1000, 0.2, 2e-5, 30, 2));
    QVERIFY(a != bench::result_file_name("d", 1000, 0.1, 2e-5, 30, 1));
  }
};

QTEST_APPLESS_MAIN(TstProtocolResultFile)
#include "tst_protocol_result_file.moc"
