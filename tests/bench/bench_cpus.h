// Pinning for the benchmark programs that compare the vCPUs (bench_threads, bench_host): on this
// shared VM the two need not be equally fast, nor independent of each other.
#pragma once
#include <pthread.h>
#include <sched.h>

#include <vector>

namespace bench {

// Runs f with the calling thread pinned to `cpu` (-1: not pinned), then restores its CPUs.
template <class F>
void on_cpu(int cpu, F f) {
  if (cpu < 0) {
    f();
    return;
  }
  cpu_set_t before, only;
  pthread_getaffinity_np(pthread_self(), sizeof before, &before);
  CPU_ZERO(&only);
  CPU_SET(cpu, &only);
  pthread_setaffinity_np(pthread_self(), sizeof only, &only);
  f();
  pthread_setaffinity_np(pthread_self(), sizeof before, &before);
}

// The CPUs this process may run on, in order.
inline std::vector<int> allowed_cpus() {
  cpu_set_t set;
  std::vector<int> cpus;
  if (sched_getaffinity(0, sizeof set, &set) != 0) return cpus;
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &set)) cpus.push_back(c);
  return cpus;
}

}  // namespace bench
