// The jammed packing (model.md §2): the checks of §2.7 for N = 1000, and reproducibility.
#include <QtTest>

#include "packing_checks.h"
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
};

QTEST_APPLESS_MAIN(TstPacking)
#include "tst_packing.moc"
