// The work-precision table behind the GUI's defaults and its error estimate.
#include <QtTest>

#include "work_precision_table.h"

namespace {
const char* kHeader =
    "dt_s,speedup,wall_s,wall_over_reference,stable,curve_err,curve_x_noise,flow_err,flow_x_noise,"
    "shape_err,shape_x_noise,d2min_err,d2min_x_noise,largest_err,largest_x_noise,kind\n";
QString sample() {
  return QString(kHeader) +
         "1e-05,1,100,1,1,0.01,1,0.01,1,0.01,1,0.01,1,0.01,1,replica\n"
         "2e-05,1,50,0.5,1,0.01,0.9,0.01,0.8,0.01,0.7,0.01,0.6,0.012,0.9,sweep\n"
         "1e-05,10,10,0.1,1,0.01,0.9,0.01,0.8,0.01,0.7,0.01,0.6,0.011,0.95,sweep\n"
         "4e-05,10,2,0.02,1,0.05,3,0.05,3,0.05,3,0.05,3,0.05,3,sweep\n"
         "0.00027,1000,0.01,0.0001,0,nan,nan,nan,nan,nan,nan,nan,nan,nan,nan,sweep\n";
}
}  // namespace

class TstWorkPrecisionTable : public QObject {
  Q_OBJECT
 private slots:
  void fastestWithinTheNoiseFloor() {
    const auto t = sim::WorkPrecisionTable::parse(sample());
    QCOMPARE(int(t.rows().size()), 5);
    const auto best = t.fastest_within_noise();
    QVERIFY(best.has_value());
    QCOMPARE(best->dt_s, 1e-5);  // not the faster 4e-5 (3x the floor) nor the unstable one
    QCOMPARE(best->speedup, 10.0);
  }

  void estimateNamesTheNearestMeasuredSetting() {
    const auto t = sim::WorkPrecisionTable::parse(sample());
    const auto exact = t.estimate(4e-5, 10);
    QVERIFY(exact && exact->exact && exact->row.largest_err == 0.05);
    const auto near = t.estimate(3.5e-5, 12);
    QVERIFY(near && !near->exact && near->row.dt_s == 4e-5);
    QVERIFY(t.describe(4e-5, 10).contains("5 %"));
    QVERIFY(t.describe(0.00027, 1000).contains("unstable"));
    QVERIFY(t.describe(1e-5, 1).contains("reference"));
  }

  void foreignTextGivesAnEmptyTable() {
    QVERIFY(sim::WorkPrecisionTable::parse("a,b,c\n1,2,3\n").empty());
    QVERIFY(sim::WorkPrecisionTable::parse(QString(kHeader) + "1e-05,1,bad\n").empty());
  }

  // With nothing within the noise floor the default falls back to the fastest within 2 %.
  void defaultFallsBackToTwoPercent() {
    const QString strict = QString(kHeader) +
                           "1e-05,1,100,1,1,0.001,1,0.001,1,0.001,1,0.001,1,0.001,1,replica\n"
                           "2e-05,1,50,0.5,1,0.01,9,0.01,9,0.01,9,0.01,9,0.015,9,sweep\n"
                           "1e-05,10,10,0.1,1,0.03,30,0.03,30,0.03,30,0.03,30,0.03,30,sweep\n";
    const auto t = sim::WorkPrecisionTable::parse(strict);
    QVERIFY(!t.fastest_within_noise());
    QString why;
    const auto d = t.default_setting(&why);
    QVERIFY(d && d->dt_s == 2e-5 && d->speedup == 1.0);
    QVERIFY(why.contains("2 %"));
  }

  // With nothing within the floor, the fastest setting within 2 x of it comes before a faster one
  // that is within 2 % but 2.5 x outside the floor, and before a slower one nearer the floor.
  void defaultPrefersNearTheNoiseFloor() {
    const QString near = QString(kHeader) +
                         "1e-05,1,100,1,1,0.04,1,0.04,1,0.04,1,0.04,1,0.04,1,replica\n"
                         "8e-05,100,3,0.03,1,0.05,1.27,0.01,0.5,0.01,0.5,0.01,0.5,0.05,1.27,sweep\n"
                         "4e-05,30,2,0.02,1,0.05,1.9,0.01,0.5,0.01,0.5,0.09,1.9,0.09,1.9,sweep\n"
                         "8e-05,1000,1,0.01,1,0.08,2.5,0.08,2.5,0.08,2.5,0.08,2.5,0.08,2.5,sweep\n"
                         "1e-05,1000,1.5,0.015,1,0.015,2.5,0.01,2.5,0.01,2.5,0.01,2.5,0.015,2.5,sweep\n";
    const auto t = sim::WorkPrecisionTable::parse(near);
    QVERIFY(!t.fastest_within_noise());
    QString why;
    const auto d = t.default_setting(&why);
    QVERIFY(d && d->dt_s == 4e-5 && d->speedup == 30.0);
    QVERIFY2(why.contains("2 x"), qPrintable(why));
  }

  // Format version 2 (the `draws` column, no version line): a cheap setting runs several times
  // and its errors are the worst draw's, and the estimate says so. Version 1 tables (no column)
  // read as one draw each.
  void drawsAreReadAndNamed() {
    const QString header = QString(kHeader).trimmed() + ",draws\n";
    const QString text = header + "1e-05,1,100,1,1,0.04,1,0.04,1,0.04,1,0.04,1,0.04,1,replica,1\n"
                                  "2e-05,30,2,0.02,1,0.03,0.8,0.01,0.5,0.01,0.5,0.01,0.5,0.03,0.8,sweep,3\n";
    const auto t = sim::WorkPrecisionTable::parse(text);
    QCOMPARE(int(t.rows().size()), 2);
    QCOMPARE(t.rows()[1].draws, 3);
    QCOMPARE(t.rows()[0].draws, 1);
    QVERIFY2(t.describe(2e-5, 30).contains("worst of 3 runs"), qPrintable(t.describe(2e-5, 30)));
    QVERIFY(!t.describe(1e-5, 1).contains("worst"));
    QCOMPARE(sim::WorkPrecisionTable::parse(sample()).rows()[1].draws, 1);
  }

  // Format version 3 (`draw_rule`) says how the draws made the errors: "mean" (the errors of
  // their mean statistics) or "worst"; a version 2 table is worst.
  void drawRuleIsReadAndNamed() {
    const QString header = QString(kHeader).trimmed() + ",draws,draw_rule\n";
    const QString text = header + "1e-05,1,100,1,1,0.04,1,0.04,1,0.04,1,0.04,1,0.04,1,replica,1,mean\n"
                                  "2e-05,30,2,0.02,1,0.03,0.8,0.01,0.5,0.01,0.5,0.01,0.5,0.03,0.8,sweep,3,mean\n"
                                  "4e-05,30,1,0.01,1,0.03,0.8,0.01,0.5,0.01,0.5,0.01,0.5,0.03,0.8,sweep,3,worst\n";
    const auto t = sim::WorkPrecisionTable::parse(text);
    QCOMPARE(int(t.rows().size()), 3);
    QVERIFY(t.rows()[1].errors_of_mean);
    QVERIFY(!t.rows()[2].errors_of_mean);
    QVERIFY2(t.describe(2e-5, 30).contains("the mean of 3 runs"), qPrintable(t.describe(2e-5, 30)));
    QVERIFY2(t.describe(4e-5, 30).contains("the worst of 3 runs"), qPrintable(t.describe(4e-5, 30)));
    const QString version2 = QString(kHeader).trimmed() + ",draws\n" +
                             "2e-05,30,2,0.02,1,0.03,0.8,0.01,0.5,0.01,0.5,0.01,0.5,0.03,0.8,sweep,3\n";
    QVERIFY(!sim::WorkPrecisionTable::parse(version2).rows()[0].errors_of_mean);
  }

  // The version line, as bench_work_precision writes it, decides how the table is read: a
  // version 3 table reads as it says, a version 2 line ignores a draw_rule column (version 2
  // rows are the worst draw), a line that lacks a column its version needs, and a newer
  // version, give no table.
  void theVersionLineDecides() {
    const QString header = QString(kHeader).trimmed() + ",draws,draw_rule\n";
    const QString rows = "1e-05,1,100,1,1,0.04,1,0.04,1,0.04,1,0.04,1,0.04,1,replica,1,mean\n"
                         "2e-05,30,2,0.02,1,0.03,0.8,0.01,0.5,0.01,0.5,0.01,0.5,0.03,0.8,sweep,3,mean\n";
    const auto v3 = sim::WorkPrecisionTable::parse("# pillarlab-work-precision format 3\n" + header + rows);
    QCOMPARE(int(v3.rows().size()), 2);
    QVERIFY(v3.rows()[1].errors_of_mean);
    QCOMPARE(v3.rows()[1].draws, 3);
    const auto v2 = sim::WorkPrecisionTable::parse("# pillarlab-work-precision format 2\n" + header + rows);
    QCOMPARE(int(v2.rows().size()), 2);
    QVERIFY(!v2.rows()[1].errors_of_mean);
    QCOMPARE(v2.rows()[1].draws, 3);
    const auto v1 = sim::WorkPrecisionTable::parse("# pillarlab-work-precision format 1\n" + header + rows);
    QCOMPARE(v1.rows()[1].draws, 1);
    const QString no_rule = QString(kHeader).trimmed() + ",draws\n" +
                            "2e-05,30,2,0.02,1,0.03,0.8,0.01,0.5,0.01,0.5,0.01,0.5,0.03,0.8,sweep,3\n";
    QVERIFY(sim::WorkPrecisionTable::parse("# pillarlab-work-precision format 3\n" + no_rule).empty());
    QVERIFY(sim::WorkPrecisionTable::parse("# pillarlab-work-precision format 4\n" + header + rows).empty());
    QVERIFY(sim::WorkPrecisionTable::parse("# pillarlab-work-precision format x\n" + header + rows).empty());
  }

  // The quasistatic warning gets the measured error only for a setting measured exactly.
  void measuredNoteOnlyForMeasuredSettings() {
    const auto t = sim::WorkPrecisionTable::parse(sample());
    QVERIFY2(t.measured_note(4e-5, 10).contains("5 % error"), qPrintable(t.measured_note(4e-5, 10)));
    QVERIFY(t.measured_note(4e-5, 10).contains("3 x the noise floor"));
    QVERIFY(t.measured_note(3.5e-5, 12).isEmpty());   // only near a measured one
    QVERIFY(t.measured_note(1e-5, 1).isEmpty());      // the reference
    QVERIFY(t.measured_note(0.00027, 1000).isEmpty());  // unstable
  }

  // The table built into the app is bench_work_precision's output and names a default.
  void theBuiltInTableHasADefault() {
    const auto& t = sim::WorkPrecisionTable::builtin();
    QVERIFY(!t.empty());
    QVERIFY(t.default_setting().has_value());
  }
};

QTEST_APPLESS_MAIN(TstWorkPrecisionTable)
#include "tst_work_precision_table.moc"
