// Slow: the packing checks of docs/model.md §2.7 for N = 4000, and the engine's memory on that pillar.
#include <QtTest>

#include "packing_checks.h"
#include "pillar/packing.h"
#include "pillar/params.h"
#include "pillar/world.h"

class TstPackingLarge : public QObject {
  Q_OBJECT
 private slots:
  void packingOf4000() {
    pillar::PackingOptions opt;
    opt.n = 4000;
    opt.seed = 2;
    const double D = pillar::Params{}.diameter_large_m;
    QElapsedTimer t;
    t.start();
    const pillar::Packing pk = pillar::generate_packing(opt, D);
    qInfo("N = 4000: phi %.5f, %d minimisations, %.1f s", pk.area_fraction, pk.minimisations,
          t.elapsed() / 1000.0);
    check_packing(pk, D);
    // The engine's memory target: under 1 KB per grain once the pair list is built and the
    // bar is loading the pillar (the count covers every array of the world, see memory_bytes).
    pillar::Params p;
    p.n_grains = opt.n;
    p.bar_speedup = 1000;
    pillar::World world(p, pk);
    world.advance(2000);
    const double per_grain = double(world.memory_bytes()) / opt.n;
    qInfo("N = 4000: the engine holds %.0f bytes per grain", per_grain);
    QVERIFY2(per_grain < 1024, qPrintable(QString::number(per_grain)));
    // At least the grains' own arrays (17 doubles each) and a pair list: the count is not empty.
    QVERIFY2(per_grain > 17 * 8 + 2 * 32, qPrintable(QString::number(per_grain)));
  }
};

QTEST_APPLESS_MAIN(TstPackingLarge)
#include "tst_packing_large.moc"
