// The clock's choice between one thread and the pool (engine/src/thread_choice.h), fed with
// made-up chunk costs: it measures both, keeps the cheaper, probes the other (less often while
// the probes keep losing), and follows the host when the pool's cost changes either way.
#include <QtTest>

#include "thread_choice.h"

namespace {
// Runs `chunks` chunks with fixed costs per step (s) and returns how many ran on the pool.
int pooled_chunks(pillar::ThreadChoice& choice, int chunks, double one_thread_s, double pool_s) {
  int pooled = 0;
  for (int c = 0; c < chunks; ++c) {
    const bool pool = choice.pool_next();
    pooled += pool;
    choice.record(pool, pool ? pool_s : one_thread_s);
  }
  return pooled;
}
constexpr int kFirst = pillar::ThreadChoice::kFirstProbeAfter;
constexpr int kLongest = pillar::ThreadChoice::kLongestProbeInterval;
}  // namespace

class TstThreadChoice : public QObject {
  Q_OBJECT
 private slots:
  void measuresBothBeforeChoosing() {
    pillar::ThreadChoice choice;
    QVERIFY(choice.pool_next());
    choice.record(true, 2e-5);
    QVERIFY(!choice.pool_next());
    choice.record(false, 1e-5);
    QCOMPARE(choice.pool_s(), 2e-5);
    QCOMPARE(choice.one_thread_s(), 1e-5);
  }

  // A free second vCPU: the pool, but for a probe of one thread after 16 chunks, then after 32,
  // 64, ... up to every 256: 2000 chunks hold 10 probes.
  void keepsTheFasterAndProbesLessAndLess() {
    pillar::ThreadChoice choice;
    const int chunks = 2000;
    const int pooled = pooled_chunks(choice, chunks, 2e-5, 1e-5);
    QVERIFY2(pooled >= chunks - 1 - 12 && pooled <= chunks - 1 - 8, qPrintable(QString::number(pooled)));
  }

  void followsTheHost() {
    pillar::ThreadChoice choice;
    pooled_chunks(choice, 300, 2e-5, 1.2e-5);  // the pool faster for a long time
    QVERIFY(choice.pool_s() < choice.one_thread_s());
    // The host takes the second vCPU back (the pool now 1.5x slower than one thread): the pool in
    // use is timed every chunk, so the next chunk already runs on one thread.
    QCOMPARE(pooled_chunks(choice, 1, 2e-5, 3e-5), 1);
    QVERIFY(choice.pool_s() > choice.one_thread_s());
    QCOMPARE(pooled_chunks(choice, kFirst - 1, 2e-5, 3e-5), 0);
    // While the pool stays slow, the probes thin out: 10 in 2000 chunks.
    const int probes = pooled_chunks(choice, 2000, 2e-5, 3e-5);
    QVERIFY2(probes >= 8 && probes <= 12, qPrintable(QString::number(probes)));
    // The vCPU comes back: a probe finds it within the longest interval, and the pool stays.
    int chunks_until_back = 0;
    while (choice.pool_s() > choice.one_thread_s() && chunks_until_back <= kLongest) {
      pooled_chunks(choice, 1, 2e-5, 1.2e-5);
      ++chunks_until_back;
    }
    QVERIFY2(chunks_until_back <= kLongest, qPrintable(QString::number(chunks_until_back)));
    QCOMPARE(pooled_chunks(choice, kFirst - 1, 2e-5, 1.2e-5), kFirst - 1);
  }

  // One disturbed chunk of the option in use does not flip the choice: it is smoothed.
  void oneSlowChunkDoesNotFlip() {
    pillar::ThreadChoice choice;
    pooled_chunks(choice, 2, 2e-5, 1e-5);
    QVERIFY(choice.pool_next());
    choice.record(true, 2.5e-5);  // one bad chunk on the pool: smoothed to 1.75e-5
    QVERIFY(choice.pool_s() < choice.one_thread_s());
    QVERIFY(choice.pool_next());
  }
};

QTEST_APPLESS_MAIN(TstThreadChoice)
#include "tst_thread_choice.moc"
