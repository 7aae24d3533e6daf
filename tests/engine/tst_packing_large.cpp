// Slow: the packing checks of model.md §2.7 for N = 4000.
#include <QtTest>

#include "packing_checks.h"
#include "pillar/packing.h"
#include "pillar/params.h"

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
  }
};

QTEST_APPLESS_MAIN(TstPackingLarge)
#include "tst_packing_large.moc"
