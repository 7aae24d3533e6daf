// The clock's choice of how chunks of steps run (engine/src/step_choice.h), fed with made-up
// chunk costs: it measures every option offered, keeps the cheapest, probes the others (less
// often while the probes keep losing), and follows the host when a cost changes either way.
#include <QtTest>

#include <array>
#include <cmath>

#include "step_choice.h"

namespace {
using pillar::StepChoice;
constexpr int kPool = StepChoice::kPool, kSleep = StepChoice::kSleep;
constexpr unsigned kThreadsOnly = (1u << 0) | (1u << kPool);  // no sleeping possible
constexpr unsigned kAll = 0xFu;
constexpr int kFirst = StepChoice::kFirstProbeAfter;
constexpr int kLongest = StepChoice::kLongestProbeInterval;

// Runs `chunks` chunks with fixed costs per step (s) of each option; returns how many chunks
// ran each option.
std::array<int, 4> run_chunks(StepChoice& choice, unsigned offered, int chunks, std::array<double, 4> cost_s) {
  std::array<int, 4> used{};
  for (int c = 0; c < chunks; ++c) {
    const int o = choice.next(offered);
    if (!((offered >> o) & 1u)) qFatal("option %d was not offered", o);
    ++used[o];
    choice.record(o, cost_s[o]);
  }
  return used;
}
int pooled_chunks(StepChoice& choice, int chunks, double one_thread_s, double pool_s) {
  return run_chunks(choice, kThreadsOnly, chunks, {one_thread_s, pool_s, 0, 0})[kPool];
}
}  // namespace

class TstStepChoice : public QObject {
  Q_OBJECT
 private slots:
  void measuresEveryOptionBeforeChoosing() {
    StepChoice choice;
    QCOMPARE(choice.next(kThreadsOnly), kPool);  // the fullest set first, as without the choice
    choice.record(kPool, 2e-5);
    QCOMPARE(choice.next(kThreadsOnly), 0);
    choice.record(0, 1e-5);
    QCOMPARE(choice.cost_s(kPool), 2e-5);
    QCOMPARE(choice.cost_s(0), 1e-5);
    QCOMPARE(choice.next(kThreadsOnly), 0);
  }

  // A free second vCPU: the pool, but for a probe of one thread after 16 chunks, then after 32,
  // 64, ... up to every 256: 2000 chunks hold 10 probes.
  void keepsTheFasterAndProbesLessAndLess() {
    StepChoice choice;
    const int chunks = 2000;
    const int pooled = pooled_chunks(choice, chunks, 2e-5, 1e-5);
    QVERIFY2(pooled >= chunks - 1 - 12 && pooled <= chunks - 1 - 8, qPrintable(QString::number(pooled)));
  }

  void followsTheHost() {
    StepChoice choice;
    pooled_chunks(choice, 300, 2e-5, 1.2e-5);  // the pool faster for a long time
    QVERIFY(choice.cost_s(kPool) < choice.cost_s(0));
    // The host takes the second vCPU back (the pool now 1.5x slower than one thread): the pool in
    // use is timed every chunk, so the next chunk already runs on one thread.
    QCOMPARE(pooled_chunks(choice, 1, 2e-5, 3e-5), 1);
    QVERIFY(choice.cost_s(kPool) > choice.cost_s(0));
    QCOMPARE(pooled_chunks(choice, kFirst - 1, 2e-5, 3e-5), 0);
    // While the pool stays slow, the probes thin out: 10 in 2000 chunks.
    const int probes = pooled_chunks(choice, 2000, 2e-5, 3e-5);
    QVERIFY2(probes >= 8 && probes <= 12, qPrintable(QString::number(probes)));
    // The vCPU comes back: a probe finds it within the longest interval, and the pool stays.
    int chunks_until_back = 0;
    while (choice.cost_s(kPool) > choice.cost_s(0) && chunks_until_back <= kLongest) {
      pooled_chunks(choice, 1, 2e-5, 1.2e-5);
      ++chunks_until_back;
    }
    QVERIFY2(chunks_until_back <= kLongest, qPrintable(QString::number(chunks_until_back)));
    QCOMPARE(pooled_chunks(choice, kFirst - 1, 2e-5, 1.2e-5), kFirst - 1);
  }

  // One disturbed chunk of the option in use does not flip the choice: it is smoothed.
  void oneSlowChunkDoesNotFlip() {
    StepChoice choice;
    pooled_chunks(choice, 2, 2e-5, 1e-5);
    QCOMPARE(choice.next(kThreadsOnly), kPool);
    choice.record(kPool, 2.5e-5);  // one bad chunk on the pool: smoothed to 1.75e-5
    QVERIFY(choice.cost_s(kPool) < choice.cost_s(0));
    QCOMPARE(choice.next(kThreadsOnly), kPool);
  }

  // Four options (threads x sleeping), as in the study's protocol at N = 1000 while half the
  // grains could sleep: the plain step on the pool is cheapest. Every option is measured once,
  // then the cheapest runs, and the probes visit the three others in turn, the stalest first.
  void picksTheCheapestOfFourAndProbesEachInTurn() {
    StepChoice choice;
    const std::array<double, 4> cost{1.2e-5, 0.7e-5, 1.8e-5, 1.6e-5};  // plain, pool, sleep, pool+sleep
    const auto first = run_chunks(choice, kAll, 4, cost);
    QCOMPARE(first, (std::array<int, 4>{1, 1, 1, 1}));
    const int chunks = 2000;
    const auto used = run_chunks(choice, kAll, chunks, cost);
    QVERIFY2(used[kPool] >= chunks - 12 && used[kPool] <= chunks - 8, qPrintable(QString::number(used[kPool])));
    for (int o : {0, kSleep, kPool | kSleep})  // 8 to 12 probes, shared out in turn
      QVERIFY2(used[o] >= 2 && used[o] <= 4, qPrintable(QString("option %1: %2").arg(o).arg(used[o])));
    // The pillar stops and most grains sleep: sleeping on the pool becomes cheapest, and the
    // probe that finds it (within the longest interval, three probes per option round) moves
    // the choice there.
    const std::array<double, 4> stopped{1.2e-5, 0.7e-5, 0.4e-5, 0.3e-5};
    int chunks_until_moved = 0;
    for (int o = -1; o != (kPool | kSleep) && chunks_until_moved <= 3 * (kLongest + kFirst); ++chunks_until_moved) {
      o = choice.next(kAll);
      choice.record(o, stopped[o]);
    }
    QVERIFY2(chunks_until_moved <= 3 * (kLongest + kFirst), qPrintable(QString::number(chunks_until_moved)));
    QCOMPARE(run_chunks(choice, kAll, kFirst - 1, stopped)[kPool | kSleep], kFirst - 1);
  }

  // The pool with and without sleeping at the same cost (too few grains sleep to skip any), the
  // two swapping places on a 1 % noise, one thread 1.5x slower: the ties do not restart the
  // probes, so one thread runs about as often as with one clear winner (10 probes in 2000
  // chunks, two thirds of them on one thread): 8 here, where restarting at every swap ran 34.
  void tiesDoNotBringTheProbesBack() {
    StepChoice choice;
    const int chunks = 2000;
    std::array<int, 4> used{};
    for (int c = 0; c < chunks; ++c) {
      const double jitter = 0.01 * std::sin(0.7 * c), other = 0.01 * std::cos(1.9 * c);
      const std::array<double, 4> cost{1.5e-5, 1e-5 * (1 + jitter), 1.6e-5, 1e-5 * (1 + other)};
      const int o = choice.next(kAll);
      ++used[o];
      choice.record(o, cost[o]);
    }
    const int one_thread = used[0] + used[kSleep];
    QVERIFY2(one_thread <= 12, qPrintable(QString::number(one_thread)));
    QVERIFY2(one_thread >= 4, qPrintable(QString::number(one_thread)));  // still probed
    // A clear gain still moves the choice at once and restarts the probes: one thread turns
    // cheapest (the host took the second vCPU) and runs within a chunk of the pool's next timing.
    int pooled_after = 0;
    for (int c = 0; c < 50; ++c) {
      const std::array<double, 4> cost{1.5e-5, 2.5e-5, 1.6e-5, 2.5e-5};
      const int o = choice.next(kAll);
      if (c >= 3 && (o & kPool)) ++pooled_after;
      choice.record(o, cost[o]);
    }
    QVERIFY2(pooled_after <= 4, qPrintable(QString::number(pooled_after)));
  }

  // Options that stop being offered (sleeping switched off by the user) are never chosen.
  void keepsToTheOptionsOffered() {
    StepChoice choice;
    run_chunks(choice, kAll, 50, {1.2e-5, 0.7e-5, 0.4e-5, 0.3e-5});
    const auto used = run_chunks(choice, kThreadsOnly, 500, {1.2e-5, 0.7e-5, 0.4e-5, 0.3e-5});
    QCOMPARE(used[kSleep] + used[kPool | kSleep], 0);
    QVERIFY(used[kPool] > 480);
  }
};

QTEST_APPLESS_MAIN(TstStepChoice)
#include "tst_step_choice.moc"
