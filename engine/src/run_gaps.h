// The grains of a run of threaded steps (pooled_run.cpp) laid out with one free block of slots
// between each thread's grains and the next one's, and put back after the run.
//
// Why: the streams of a thread that cannot be turned inward (per_grain_order.h), such as the pair
// loop over i and the zeroing of each block's sums, end at the next thread's first grains, and
// the CPU's prefetchers read on into them. Those lines then move between the cores every step.
// At N = 1000 the later thread's grains just above the boundary cost several times what the
// others cost in the substrate lanes; a free block of slots there keeps the streams apart
// (`bench_threads` row `two_threads_no_gaps` against `two_threads` measures it). No thread owns
// a free block, and nothing reads or writes it during the run. The pair list gets a gap of its
// own before each thread's pairs (pairs of the free block, never computed).
//
// Only the indices move: every grain keeps its values, every pair its history and its order in
// the list, every block its pairs in the same order, so the sums and the trajectory are the same
// bits (tst_determinism::runGapsChangeNothing).
#pragma once
#include <array>
#include <vector>

#include "world_impl.h"

namespace pillar {

class RunGaps {
 public:
  // Lays out w's grains with a free block before each slice of `split` but the first. Returns
  // false, with nothing changed, if a pair would then reach beyond its block's spill.
  bool enter(World::Impl& w, const ThreadSplit& split);
  // Back to one grain per index; the blocked sum's ranges as they were before the run. The run's
  // largest overlaps (BlockedScratch::slice_overlap) are kept.
  void leave(World::Impl& w);
  bool active() const { return active_; }
  // Blocks inserted before the blocks of this slice: a slice's blocks start at first_block +
  // blocks_before(slice) in the gapped layout.
  int blocks_before(int slice) const { return active_ ? slice : 0; }

 private:
  // The slot of grain i (enter) and the grain of slot s (leave): each boundary passed adds one
  // block. There are at most a few threads, so a few compares beat a table lookup per index.
  int slot_of(int i) const;
  int grain_of(int s) const;
  template <class T>
  void spread(std::vector<T>& v, std::vector<T>& spare) const;
  template <class T>
  void gather(std::vector<T>& v, std::vector<T>& spare) const;
  void remap_indices(World::Impl& w, bool to_slots) const;
  void spread_pairs(World::Impl& w);
  void gather_pairs(World::Impl& w);
  static constexpr size_t kDoubleArrays = 22;
  static constexpr size_t kWritten = 10;  // the first arrays of double_arrays, which a run writes
  std::array<std::vector<double>*, kDoubleArrays> double_arrays(World::Impl& w) const;

  bool active_ = false;
  int grains_ = 0, block_ = 0;
  std::vector<int> first_grain_;  // each slice's first grain, from slice 1 on
  std::vector<int> first_slot_;   // the same in slots
  // The arrays' other storage: the gapped arrays during the run, the one-per-grain ones before
  // and after (swapped, so that no run allocates once the sizes settle).
  std::array<std::vector<double>, kDoubleArrays> spare_doubles_;
  std::vector<unsigned char> spare_at_rest_;
  // The pair list with kGapPairs pairs of the free block before each slice's pairs but the
  // first's (never computed: no thread owns the free block), so that one thread's stream over
  // its pairs does not run on into the next thread's; and where each slice's pairs start.
  static constexpr int kGapPairs = 64;  // 2 KB
  std::vector<Pair> spare_pairs_;
  std::vector<int> first_pair_;
  BlockedScratch saved_blocks_;  // the blocked sum's ranges in grain indices
};

}  // namespace pillar
