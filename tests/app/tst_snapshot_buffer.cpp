// The triple-buffer hand-off under load: the writer never waits for the reader, the reader only
// ever sees whole snapshots in increasing order, and the newest one always arrives.
#include <QtTest>

#include <atomic>
#include <chrono>
#include <thread>

#include "snapshot_buffer.h"

namespace {
struct Payload {
  std::uint64_t sequence = 0;
  std::vector<std::uint64_t> data;  // every entry equals sequence: a torn read would show
};
}  // namespace

class TstSnapshotBuffer : public QObject {
  Q_OBJECT
 private slots:
  void newestWinsAndNothingTears() {
    sim::TripleBuffer<Payload> buffer;
    const std::uint64_t total = 200000;
    std::atomic<bool> done{false};
    std::thread writer([&] {
      for (std::uint64_t s = 1; s <= total; ++s) {
        Payload& p = buffer.back();
        p.sequence = s;
        p.data.assign(64, s);
        buffer.publish();
        if (s % 256 == 0) std::this_thread::yield();  // let the reader interleave on a busy machine
      }
      done = true;
    });
    std::uint64_t last = 0, taken = 0;
    while (!done || last < total) {
      if (!buffer.take()) continue;
      const Payload& p = buffer.front();
      QVERIFY2(p.sequence > last, "a snapshot went backwards or repeated");
      for (std::uint64_t v : p.data) QCOMPARE(v, p.sequence);
      last = p.sequence;
      ++taken;
    }
    writer.join();
    QCOMPARE(last, total);  // the newest one arrived
    QVERIFY(taken >= 2);  // it saw the stream, not only the end
  }

  // A reader that never reads does not stop the writer.
  void writerNeverBlocks() {
    sim::TripleBuffer<Payload> buffer;
    const auto t0 = std::chrono::steady_clock::now();
    for (int s = 1; s <= 1000000; ++s) {
      buffer.back().sequence = s;
      buffer.publish();
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    QVERIFY(seconds < 5.0);  // 1e6 publishes: no waiting on anyone (typically ~20 ms)
    QVERIFY(buffer.take());
    QCOMPARE(buffer.front().sequence, std::uint64_t(1000000));
    QVERIFY(!buffer.take());  // nothing newer
  }
};

QTEST_APPLESS_MAIN(TstSnapshotBuffer)
#include "tst_snapshot_buffer.moc"
