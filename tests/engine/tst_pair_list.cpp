// PairList (engine/src/pair_list.h): a rebuild lists exactly the pairs within R_i + R_j + skin,
// in (i, j) order, whatever the cells hold, and carries the shear history of every pair that
// survives it.
#include <QtTest>

#include <random>

#include "pair_list.h"

namespace {
struct Grains {
  std::vector<double> x, y, radius;
};

// A jittered triangular lattice of bidisperse discs (diameters 1 and 1.4), 1.05 apart, in
// serpentine rows like a packing's, plus `cluster` discs heaped near one point (a crowded cell)
// and two far away (the grid then coarsens its cells).
Grains lattice(int rows, int columns, int cluster, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.08, 0.08);
  Grains g;
  for (int r = 0; r < rows; ++r)
    for (int k = 0; k < columns; ++k) {
      const int c = r % 2 ? columns - 1 - k : k;
      g.x.push_back(1.05 * c + (r % 2 ? 0.525 : 0.0) + jitter(rng));
      g.y.push_back(0.91 * r + jitter(rng));
      g.radius.push_back(rng() % 2 ? 0.5 : 0.7);
    }
  for (int k = 0; k < cluster; ++k) {
    g.x.push_back(3.0 + 0.01 * jitter(rng));
    g.y.push_back(-2.0 + 0.01 * jitter(rng));
    g.radius.push_back(0.5);
  }
  for (double far : {200.0, -150.0}) {
    g.x.push_back(far);
    g.y.push_back(far);
    g.radius.push_back(0.5);
  }
  return g;
}

// Every pair i < j within the cutoff, by brute force, in (i, j) order.
std::vector<std::pair<int, int>> all_pairs(const Grains& g, double skin) {
  std::vector<std::pair<int, int>> out;
  const int n = int(g.x.size());
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const double dx = g.x[i] - g.x[j], dy = g.y[i] - g.y[j], cut = g.radius[i] + g.radius[j] + skin;
      if (dx * dx + dy * dy < cut * cut) out.emplace_back(i, j);
    }
  return out;
}

std::vector<std::pair<int, int>> listed(const pillar::PairList& list) {
  std::vector<std::pair<int, int>> out;
  for (const pillar::Pair& p : list.pairs()) out.emplace_back(p.i, p.j);
  return out;
}
}  // namespace

class TstPairList : public QObject {
  Q_OBJECT
 private slots:
  void listsExactlyThePairsWithinTheCutoff() {
    for (double skin : {0.0, 0.1, 0.4}) {
      const Grains g = lattice(20, 30, 40, 7);
      pillar::PairList list;
      list.rebuild(g.x, g.y, g.radius, skin);
      const auto expected = all_pairs(g, skin);
      QVERIFY(expected.size() > 1000);  // the crowded cell alone holds 40 * 39 / 2 = 780 pairs
      QCOMPARE(listed(list), expected);
      for (const pillar::Pair& p : list.pairs()) QVERIFY(p.ut_x == 0.0 && p.ut_y == 0.0 && p.ut_signed == 0.0);
    }
  }

  void historySurvivesARebuild() {
    Grains g = lattice(16, 24, 10, 11);
    pillar::PairList list;
    list.rebuild(g.x, g.y, g.radius, 0.1);
    std::vector<pillar::Pair>& pairs = list.pairs();
    for (size_t k = 0; k < pairs.size(); k += 3) {  // a history on every third pair
      pairs[k].ut_x = 1e-3 * double(k + 1);
      pairs[k].ut_y = -2e-3 * double(k + 1);
      pairs[k].ut_signed = 3e-3 * double(k + 1);
    }
    const std::vector<pillar::Pair> before = pairs;
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> shift(-0.12, 0.12);  // some pairs leave, some come
    for (size_t i = 0; i < g.x.size(); ++i) {
      g.x[i] += shift(rng);
      g.y[i] += shift(rng);
    }
    list.rebuild(g.x, g.y, g.radius, 0.1);
    QCOMPARE(listed(list), all_pairs(g, 0.1));
    int kept = 0, fresh = 0;
    size_t b = 0;
    for (const pillar::Pair& p : list.pairs()) {
      while (b < before.size() && (before[b].i < p.i || (before[b].i == p.i && before[b].j < p.j))) ++b;
      if (b < before.size() && before[b].i == p.i && before[b].j == p.j) {
        QCOMPARE(p.ut_x, before[b].ut_x);
        QCOMPARE(p.ut_y, before[b].ut_y);
        QCOMPARE(p.ut_signed, before[b].ut_signed);
        kept += p.ut_x != 0.0;
      } else {
        QVERIFY(p.ut_x == 0.0 && p.ut_y == 0.0 && p.ut_signed == 0.0);
        ++fresh;
      }
    }
    QVERIFY(kept > 100);
    QVERIFY(fresh > 10);
  }
};

QTEST_APPLESS_MAIN(TstPairList)
#include "tst_pair_list.moc"
