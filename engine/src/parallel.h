// Loops on a ThreadPool whose results do not depend on how many threads there are. Element-wise
// loops split the range into one contiguous chunk per thread. Sums are cut into blocks of a size
// fixed by the data, never by the thread count; each block is summed in index order and the
// block results are added in block order. So 1 thread and 8 threads give the same bits.
#pragma once
#include <algorithm>
#include <array>
#include <cstddef>
#include <vector>

#include "thread_pool.h"

namespace pillar {

inline constexpr std::size_t kReductionBlock = 4096;

// body(begin, end) on disjoint chunks covering [0, n); ranges shorter than `serial_below` are
// not worth waking the workers for.
template <class Body>
void parallel_for(ThreadPool& pool, std::size_t n, Body body, std::size_t serial_below = 3 * kReductionBlock) {
  const std::size_t threads = std::size_t(pool.size());
  if (threads == 1 || n < serial_below) {
    body(std::size_t(0), n);
    return;
  }
  pool.run([&](int t) {
    const std::size_t begin = n * std::size_t(t) / threads, end = n * std::size_t(t + 1) / threads;
    body(begin, end);
  });
}

// Sums the K terms term(i, acc) adds into acc[0..K) over i in [0, n), in fixed blocks.
// `term` must be safe to call from any thread.
template <std::size_t K, class Term>
std::array<double, K> deterministic_sums(ThreadPool& pool, std::size_t n, Term term) {
  const std::size_t blocks = (n + kReductionBlock - 1) / kReductionBlock;
  thread_local std::vector<std::array<double, K>> partial;
  partial.assign(blocks, std::array<double, K>{});
  auto* out = partial.data();
  parallel_for(pool, blocks, [&](std::size_t b0, std::size_t b1) {
    for (std::size_t b = b0; b < b1; ++b) {
      const std::size_t end = std::min(n, (b + 1) * kReductionBlock);
      std::array<double, K> acc{};
      for (std::size_t i = b * kReductionBlock; i < end; ++i) term(i, acc);
      out[b] = acc;
    }
  }, 2);
  std::array<double, K> total{};
  for (std::size_t b = 0; b < blocks; ++b)
    for (std::size_t k = 0; k < K; ++k) total[k] += out[b][k];
  return total;
}

}  // namespace pillar
