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

// The threads of one pool job pass in order: thread s goes on once threads 0 .. s-1 have passed
// too, and thread 0 never waits. For work where each thread needs only what the threads before
// it wrote (the blocked force sum's spills go to later grains only). open() only while no
// thread is inside, before each job.
class OrderedGate {
 public:
  static constexpr int kMaxThreads = 64;
  void open() { ++round_; }
  void pass(int s) {
    arrive(s, round_);
    wait_for_earlier(s, round_);
  }
  // pass() in two halves, for a thread with work between, in a job that passes the gate once
  // per step of a run (pooled_run.cpp): each thread counts the rounds itself, from round() + 1
  // on; skip_to() afterwards, outside any job.
  void arrive(int s, std::uint64_t round);
  void wait_for_earlier(int s, std::uint64_t round);
  std::uint64_t round() const { return round_; }
  void skip_to(std::uint64_t round) { round_ = round; }

 private:
  struct alignas(64) Passed {
    std::atomic<std::uint64_t> round{0};
  };
  Passed passed_[kMaxThreads];
  std::uint64_t round_ = 0;  // read by the job's threads after the pool hands them the job
};

// All threads 0 .. count-1 of a job meet once per round: each goes on once every other has
// arrived. For the run of steps in one pool job (pooled_run.cpp), where one meeting per step
// replaces the end of one job and the start of the next (two hand-overs, one after the other).
class StepBarrier {
 public:
  void arrive_and_wait(int s, int count, std::uint64_t round);

 private:
  struct alignas(64) Arrived {
    std::atomic<std::uint64_t> round{0};
  };
  Arrived arrived_[OrderedGate::kMaxThreads];
};

// The process's pool for a thread count (0 = all cores). Pools live until the program ends.
ThreadPool& shared_pool(int threads);

}  // namespace pillar
