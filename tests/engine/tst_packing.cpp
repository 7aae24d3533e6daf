// The jammed packing (docs/model.md §2): the checks of §2.7 for N = 1000, and reproducibility.
#include <QtTest>

#include "packing_checks.h"
#include "pillar/errors.h"
#include "pillar/packing.h"
#include "pillar/params.h"

class TstPacking : public QObject {
  Q_OBJECT
 private slots:
  void packingOf1000() {
    pillar::PackingOptions opt;
    opt.n = 1000;
    opt.seed = 1;
    const double D = pillar::Params{}.diameter_large_m;
    QElapsedTimer t;
    t.start();
    const pillar::Packing pk = pillar::generate_packing(opt, D);
    qInfo("N = 1000: phi %.5f, p %.3g eps/D^2, %d minimisations, %.1f s", pk.area_fraction,
          pk.pressure_eps_per_D2, pk.minimisations, t.elapsed() / 1000.0);
    check_packing(pk, D);
  }

  // The search decides on loosely minimised states (packing_generate.cpp); the end condition's
  // other half, that the state 1e-5 below the packing's box is jammed, holds at the study's 1e-12,
  // and certifying it leaves the packing as it was.
  void jammedNeighbourCertified() {
    pillar::PackingOptions opt;
    opt.n = 1000;
    opt.seed = 1;
    const double D = pillar::Params{}.diameter_large_m;
    const pillar::Packing plain = pillar::generate_packing(opt, D);
    QVERIFY(!plain.jammed_neighbour_certified);
    QVERIFY(plain.jammed_neighbour_pressure_eps_per_D2 > opt.pressure_target);
    opt.certify_jammed_neighbour = true;
    const pillar::Packing pk = pillar::generate_packing(opt, D);
    qInfo("N = 1000: jammed neighbour p %.3g eps/D^2 at the study's tolerance (%.3g at the search's)",
          pk.jammed_neighbour_pressure_eps_per_D2, plain.jammed_neighbour_pressure_eps_per_D2);
    QVERIFY(pk.jammed_neighbour_certified);
    QVERIFY(pk.jammed_neighbour_pressure_eps_per_D2 > opt.pressure_target);
    QVERIFY(pk.x_m == plain.x_m);
    QVERIFY(pk.y_m == plain.y_m);
    QCOMPARE(pk.pressure_eps_per_D2, plain.pressure_eps_per_D2);
  }

  void reproducibleFromNAndSeed() {
    pillar::PackingOptions opt;
    opt.n = 150;
    opt.seed = 42;
    const pillar::Packing a = pillar::generate_packing(opt, 1.0);
    const pillar::Packing b = pillar::generate_packing(opt, 1.0);
    QVERIFY(a.x_m == b.x_m);
    QVERIFY(a.y_m == b.y_m);
    QVERIFY(a.species == b.species);
    opt.seed = 43;
    const pillar::Packing c = pillar::generate_packing(opt, 1.0);
    QVERIFY(a.x_m != c.x_m);
  }

  void progressIsReported() {
    pillar::PackingOptions opt;
    opt.n = 100;
    double last = -1;
    int calls = 0;
    pillar::generate_packing(opt, 1.0, [&](double f, const std::string&) {
      QVERIFY(f >= 0 && f <= 1);
      last = f;
      ++calls;
    });
    QVERIFY(calls > 2);
    QCOMPARE(last, 1.0);
  }

  // The cancel question is asked inside a minimisation, not only between them (where the
  // progress comes): the first minimisation alone runs thousands of FIRE iterations.
  void cancelStopsInsideAMinimisation() {
    pillar::PackingOptions opt;
    opt.n = 1000;
    int reports = 0, asks = 0, reports_when_cancelled = -1;
    auto count_reports = [&](double, const std::string&) { ++reports; };
    auto cancel_at_fifth_ask = [&] {
      if (++asks < 5) return false;
      reports_when_cancelled = reports;
      return true;
    };
    QVERIFY_THROWS_EXCEPTION(pillar::Cancelled, pillar::generate_packing(opt, 1.0, count_reports, cancel_at_fifth_ask));
    QCOMPARE(asks, 5);
    QCOMPARE(reports_when_cancelled, 1);  // only "minimising the random start" so far
  }

  void anUnusedCancelChangesNothing() {
    pillar::PackingOptions opt;
    opt.n = 100;
    int asks = 0;
    const pillar::Packing plain = pillar::generate_packing(opt, 1.0);
    const pillar::Packing asked = pillar::generate_packing(opt, 1.0, {}, [&] { return ++asks < 0; });
    QVERIFY(asks > 0);
    QVERIFY(plain.x_m == asked.x_m);
    QVERIFY(plain.y_m == asked.y_m);
  }
};

QTEST_APPLESS_MAIN(TstPacking)
#include "tst_packing.moc"
