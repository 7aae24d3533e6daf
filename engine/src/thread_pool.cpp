#include "thread_pool.h"

#include <map>
#include <memory>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define PILLAR_PAUSE() _mm_pause()
#else
#define PILLAR_PAUSE() std::this_thread::yield()
#endif

namespace pillar {

namespace {
// A waiting thread first spins (the next job of a step comes within microseconds), then yields
// (on a machine with more threads than cores the thread it waits for needs this core), then
// sleeps: an idle engine burns no CPU.
constexpr int kPauses = 2000, kYields = 2000;

inline void wait_a_little(int round) {
  if (round < kPauses) PILLAR_PAUSE();
  else std::this_thread::yield();
}
}  // namespace

ThreadPool::ThreadPool(int threads) {
  for (int t = 1; t < threads; ++t) workers_.emplace_back([this, t] { work(t); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(wake_mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (auto& w : workers_) w.join();
}

void ThreadPool::run(const std::function<void(int)>& job) {
  if (workers_.empty()) {
    job(0);
    return;
  }
  std::lock_guard<std::mutex> serial(run_mutex_);
  pending_.store(int(workers_.size()), std::memory_order_relaxed);
  job_ = &job;
  // A spinning worker sees the new generation with no lock taken: at N = 1000 a job holds a few
  // microseconds of work, and a lock handed between the cores costs about as much as the job
  // saves. The lock and the notification are only for workers that went to sleep; seq_cst
  // on both counters makes sure such a worker is either seen here or sees the new generation.
  generation_.fetch_add(1, std::memory_order_seq_cst);
  if (sleeping_.load(std::memory_order_seq_cst) > 0) {
    std::lock_guard<std::mutex> lock(wake_mutex_);
    wake_.notify_all();
  }
  job(0);
  for (int round = 0; pending_.load(std::memory_order_acquire) != 0; ++round) wait_a_little(round);
}

void ThreadPool::work(int t) {
  std::uint64_t seen = 0;
  while (true) {
    bool woke = false;
    for (int round = 0; round < kPauses + kYields; ++round) {
      if (stop_.load(std::memory_order_relaxed)) return;
      if (generation_.load(std::memory_order_acquire) != seen) {
        woke = true;
        break;
      }
      wait_a_little(round);
    }
    if (!woke) {
      std::unique_lock<std::mutex> lock(wake_mutex_);
      sleeping_.fetch_add(1, std::memory_order_seq_cst);
      wake_.wait(lock, [&] { return generation_.load(std::memory_order_seq_cst) != seen || stop_.load(); });
      sleeping_.fetch_sub(1, std::memory_order_relaxed);
      if (stop_) return;
    }
    seen = generation_.load(std::memory_order_acquire);
    (*job_)(t);
    pending_.fetch_sub(1, std::memory_order_release);
  }
}

void OrderedGate::arrive(int s, std::uint64_t round) {
  // Release: what this thread wrote before arriving is seen by every later thread that waits
  // for it (acquire below).
  passed_[s].round.store(round, std::memory_order_release);
}

void OrderedGate::wait_for_earlier(int s, std::uint64_t round) {
  for (int earlier = 0; earlier < s; ++earlier)
    for (int k = 0; passed_[earlier].round.load(std::memory_order_acquire) < round; ++k) wait_a_little(k);
}

void StepBarrier::arrive_and_wait(int s, int count, std::uint64_t round) {
  arrived_[s].round.store(round, std::memory_order_release);
  for (int other = 0; other < count; ++other)
    for (int k = 0; other != s && arrived_[other].round.load(std::memory_order_acquire) < round; ++k) wait_a_little(k);
}

ThreadPool& shared_pool(int threads) {
  static std::mutex m;
  static std::map<int, std::unique_ptr<ThreadPool>> pools;
  if (threads <= 0) threads = int(std::max(1u, std::thread::hardware_concurrency()));
  std::lock_guard<std::mutex> lock(m);
  auto& pool = pools[threads];
  if (!pool) pool = std::make_unique<ThreadPool>(threads);
  return *pool;
}

}  // namespace pillar
