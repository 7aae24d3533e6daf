// ThreadSplit (engine/src/thread_split.h): the runs of blocks that the threads take move by
// the measured time until the threads finish together, and stay put when balancing is off.
#include <QtTest>

#include "thread_split.h"

namespace {
// Feeds `split` the times of one look (kSampleEvery * kLookEvery steps) of work whose cost per
// block is cost[b]; returns the slowest slice's time over the fastest's of the last sample.
double run_look(pillar::ThreadSplit& split, const std::vector<double>& cost) {
  double slowest = 0, fastest = 1e300;
  for (int k = 0; k < pillar::ThreadSplit::kSampleEvery * pillar::ThreadSplit::kLookEvery; ++k) {
    split.begin_step();
    std::vector<double> busy(size_t(split.slices()), 0.0);
    for (int s = 0; s < split.slices(); ++s)
      for (int b = split.first_block(s); b < split.end_block(s); ++b) busy[size_t(s)] += cost[size_t(b)];
    if (split.sampling())
      for (int s = 0; s < split.slices(); ++s) split.add_busy(s, busy[size_t(s)]);
    slowest = *std::max_element(busy.begin(), busy.end());
    fastest = *std::min_element(busy.begin(), busy.end());
    split.end_step();
  }
  return slowest / fastest;
}
}  // namespace

class TstThreadSplit : public QObject {
  Q_OBJECT
 private slots:
  void evenSplitFirst() {
    pillar::ThreadSplit split;
    split.prepare(16, 2);
    QCOMPARE(split.slices(), 2);
    QCOMPARE(split.first_block(0), 0);
    QCOMPARE(split.first_block(1), 8);
    QCOMPARE(split.end_block(1), 16);
    split.prepare(3, 8);  // never more slices than blocks
    QCOMPARE(split.slices(), 3);
  }

  // The top of a creeping pillar: the last half of the blocks costs three times as much per
  // block. The even split leaves one thread 3x slower; the moved split comes within a block.
  void runsFollowTheWork() {
    std::vector<double> cost(16, 1.0);
    for (int b = 8; b < 16; ++b) cost[size_t(b)] = 3.0;
    pillar::ThreadSplit split;
    split.prepare(16, 2);
    QCOMPARE(run_look(split, cost), 3.0);
    double ratio = 0;
    for (int look = 0; look < 6; ++look) ratio = run_look(split, cost);
    QVERIFY2(ratio <= 18.0 / 14.0 + 1e-12, qPrintable(QString::number(ratio)));  // one block of 3 off at most
    QVERIFY(split.first_block(1) > 8);
    // Four threads on the same work: every slice keeps one block at least and all come close.
    pillar::ThreadSplit four;
    four.prepare(16, 4);
    for (int look = 0; look < 8; ++look) ratio = run_look(four, cost);
    QVERIFY2(ratio < 1.6, qPrintable(QString::number(ratio)));
    for (int s = 0; s < 4; ++s) QVERIFY(four.end_block(s) > four.first_block(s));
  }

  void balancingOffKeepsTheEvenSplit() {
    std::vector<double> cost(16, 1.0);
    for (int b = 8; b < 16; ++b) cost[size_t(b)] = 3.0;
    pillar::ThreadSplit split;
    split.set_balancing(false);
    split.prepare(16, 2);
    for (int look = 0; look < 4; ++look) QCOMPARE(run_look(split, cost), 3.0);
    QCOMPARE(split.first_block(1), 8);
  }

  // Even work stays evenly split: a move needs a clear gain.
  void evenWorkDoesNotMove() {
    pillar::ThreadSplit split;
    split.prepare(16, 2);
    for (int look = 0; look < 4; ++look) run_look(split, std::vector<double>(16, 1.0));
    QCOMPARE(split.first_block(1), 8);
  }
};

QTEST_APPLESS_MAIN(TstThreadSplit)
#include "tst_thread_split.moc"
