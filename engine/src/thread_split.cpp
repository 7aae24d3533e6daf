#include "thread_split.h"

#include <cmath>

namespace pillar {

void ThreadSplit::end_step() {
  if (!sampling_) return;
  sampling_ = false;
  if (++sampled_ < kLookEvery) return;
  sampled_ = 0;
  const int slices = this->slices();
  // The measured time of each slice spread evenly over its blocks, summed along the blocks.
  std::vector<double> before(size_t(blocks_) + 1, 0.0);
  double slowest = 0;
  for (int s = 0; s < slices; ++s) {
    const double per_block = busy_[size_t(s)].seconds / double(end_block(s) - first_block(s));
    for (int b = first_block(s); b < end_block(s); ++b) before[size_t(b) + 1] = before[size_t(b)] + per_block;
    slowest = std::max(slowest, busy_[size_t(s)].seconds);
    busy_[size_t(s)].seconds = 0;
  }
  const double total = before[size_t(blocks_)];
  if (!(total > 0)) return;
  // Each inner boundary at the block edge nearest to its equal share, each slice one block at least.
  std::vector<int> next(first_);
  for (int s = 1; s < slices; ++s) {
    const double share = total * double(s) / double(slices);
    const int lowest = next[size_t(s) - 1] + 1, highest = blocks_ - (slices - s);
    int best = lowest;
    for (int b = lowest; b <= highest; ++b)
      if (std::abs(before[size_t(b)] - share) < std::abs(before[size_t(best)] - share)) best = b;
    next[size_t(s)] = best;
  }
  double slowest_next = 0;
  for (int s = 0; s < slices; ++s)
    slowest_next = std::max(slowest_next, before[size_t(next[size_t(s) + 1])] - before[size_t(next[size_t(s)])]);
  // Only a clear gain moves the runs: a move costs the caches of the grains that change cores.
  if (slowest_next < 0.95 * slowest) first_ = next;
}

}  // namespace pillar
