// A small pool of worker threads for the tight loops of the engine and the packing generator.
// OpenMP's fork and join cost tens of microseconds per loop on this kind of VM, more than a whole
// packing iteration at N = 4000; these workers spin briefly between jobs and then sleep.
#pragma once
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace pillar {

class ThreadPool {
 public:
  explicit ThreadPool(int threads);  // total, the calling thread included
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int size() const { return int(workers_.size()) + 1; }
  // Runs job(t) for every t in [0, size()), t = 0 on the calling thread; returns when all are
  // done. Calls from several threads are served one after the other.
  void run(const std::function<void(int)>& job);

 private:
  void work(int t);

  std::vector<std::thread> workers_;
  std::mutex run_mutex_;   // one job at a time
  std::mutex wake_mutex_;  // with wake_, for workers that stopped spinning
  std::condition_variable wake_;
  std::atomic<std::uint64_t> generation_{0};
  std::atomic<int> pending_{0};
  std::atomic<int> sleeping_{0};  // workers waiting on wake_: only then does run() notify
  std::atomic<bool> stop_{false};
  const std::function<void(int)>* job_ = nullptr;
};

// A barrier for the threads of one pool job (the first `count` of them): each waits, spinning
// like the pool's workers, until all have arrived. Between two threads that is one hand-over
// of a cache line each way at once, where ending one pool job and starting the next is two in
// a row. reset() only while no thread is inside.
class SpinBarrier {
 public:
  void reset(int count) { count_ = count; }
  void arrive_and_wait();

 private:
  alignas(64) std::atomic<int> arrived_{0};
  alignas(64) std::atomic<std::uint64_t> generation_{0};
  int count_ = 1;
};

// The process's pool for a thread count (0 = all cores). Pools live until the program ends.
ThreadPool& shared_pool(int threads);

}  // namespace pillar
