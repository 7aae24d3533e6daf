// For each grain, the pairs it belongs to, in pair order: the per-grain sums of a threaded force
// loop then add the pair forces in one fixed order, whatever the number of threads, and in the
// same order as the serial loop that scatters them pair by pair.
#pragma once
#include <cstddef>
#include <vector>

namespace pillar {

struct Incidence {
  std::vector<int> start;    // (N + 1) grain g's entries are [start[g], start[g+1])
  std::vector<int> entries;  // 2k: the grain is pair k's i; 2k + 1: it is pair k's j

  // pair_ends(k, i, j) gives the two grains of pair k.
  template <class PairEnds>
  void build(int n, std::size_t pairs, PairEnds pair_ends) {
    start.assign(std::size_t(n) + 1, 0);
    for (std::size_t k = 0; k < pairs; ++k) {
      int i, j;
      pair_ends(k, i, j);
      ++start[i + 1];
      ++start[j + 1];
    }
    for (int g = 0; g < n; ++g) start[g + 1] += start[g];
    entries.resize(2 * pairs);
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (std::size_t k = 0; k < pairs; ++k) {  // k ascending: each grain's list is in pair order
      int i, j;
      pair_ends(k, i, j);
      entries[fill[i]++] = int(2 * k);
      entries[fill[j]++] = int(2 * k + 1);
    }
  }
};

}  // namespace pillar
