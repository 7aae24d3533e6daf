#include "run_gaps.h"

#include <algorithm>

namespace pillar {

int RunGaps::slot_of(int i) const {
  int s = i;
  for (int f : first_grain_) s += (i >= f) ? block_ : 0;
  return s;
}

int RunGaps::grain_of(int s) const {
  int i = s;
  for (int f : first_slot_) i -= (s >= f) ? block_ : 0;
  return i;
}

// The arrays a run writes first, then those it only reads (the grains' constants, the external
// loads, the positions at the last rebuild: a run ends before any edit or rebuild).
std::array<std::vector<double>*, RunGaps::kDoubleArrays> RunGaps::double_arrays(World::Impl& w) const {
  GrainState& g = w.g;
  return {&g.x,          &g.y,           &g.vx,       &g.vy,       &g.omega,          &g.fx,
          &g.fy,         &g.torque,      &g.ut_top,   &g.ut_bottom, &g.ext_fx,        &g.ext_fy,
          &g.ext_torque, &g.radius,      &g.mass,     &g.inv_mass, &g.inv_inertia,    &g.friction_force,
          &g.friction_torque, &g.stick_omega, &w.x_ref, &w.y_ref};
}

// v (one entry per grain) into spare (one per slot, sized by enter; the free blocks zero), then
// swapped.
template <class T>
void RunGaps::spread(std::vector<T>& v, std::vector<T>& spare) const {
  int grain = 0, slot = 0;
  for (size_t t = 0; t <= first_grain_.size(); ++t) {
    const int end = t < first_grain_.size() ? first_grain_[t] : grains_;
    std::copy(v.begin() + grain, v.begin() + end, spare.begin() + slot);
    slot += end - grain;
    if (t < first_grain_.size()) {
      std::fill(spare.begin() + slot, spare.begin() + slot + block_, T{});
      slot += block_;
    }
    grain = end;
  }
  v.swap(spare);
}

// The inverse: v (one per slot) back into spare (one per grain, the storage it had), swapped.
template <class T>
void RunGaps::gather(std::vector<T>& v, std::vector<T>& spare) const {
  int grain = 0, slot = 0;
  for (size_t t = 0; t <= first_grain_.size(); ++t) {
    const int end = t < first_grain_.size() ? first_grain_[t] : grains_;
    std::copy(v.begin() + slot, v.begin() + slot + (end - grain), spare.begin() + grain);
    slot += end - grain + block_;
    grain = end;
  }
  v.swap(spare);
}

// Every grain index the run's stages read: the pairs' i and j, the bars' lists. The shift is
// monotonic, so the pair list stays sorted by i and the bars' lists ascending.
void RunGaps::remap_indices(World::Impl& w, bool to_slots) const {
  auto map = [&](int& k) { k = to_slots ? slot_of(k) : grain_of(k); };
  for (Pair& c : w.pairs.pairs()) {
    map(c.i);
    map(c.j);
  }
  for (int& k : w.near_top) map(k);
  for (int& k : w.near_bottom) map(k);
}

// The pairs into spare_pairs_ with the gaps (after remap_indices: slots), then swapped in.
void RunGaps::spread_pairs(World::Impl& w) {
  std::vector<Pair>& list = w.pairs.pairs();
  first_pair_.clear();
  size_t k = 0;
  spare_pairs_.clear();
  for (size_t t = 0; t < first_slot_.size(); ++t) {
    while (k < list.size() && list[k].i < first_slot_[t]) spare_pairs_.push_back(list[k++]);
    first_pair_.push_back(int(k));
    const int free_slot = first_slot_[t] - block_;  // the free block before slice t + 1
    spare_pairs_.insert(spare_pairs_.end(), kGapPairs, Pair{free_slot, free_slot, 0.0, 0.0, 0.0});
  }
  spare_pairs_.insert(spare_pairs_.end(), list.begin() + std::ptrdiff_t(k), list.end());
  list.swap(spare_pairs_);
}

// The inverse: the run's pairs without the gaps back into the list's own storage.
void RunGaps::gather_pairs(World::Impl& w) {
  std::vector<Pair>& gapped = w.pairs.pairs();
  size_t from = 0, to = 0;
  for (size_t t = 0; t <= first_pair_.size(); ++t) {
    const size_t end = t < first_pair_.size() ? size_t(first_pair_[t]) : spare_pairs_.size();
    std::copy(gapped.begin() + std::ptrdiff_t(from), gapped.begin() + std::ptrdiff_t(from + end - to),
              spare_pairs_.begin() + std::ptrdiff_t(to));
    from += end - to + kGapPairs;
    to = end;
  }
  gapped.swap(spare_pairs_);
}

bool RunGaps::enter(World::Impl& w, const ThreadSplit& split) {
  if (active_ || split.slices() < 2) return false;
  grains_ = w.g.size();
  block_ = w.force_block;
  first_grain_.clear();
  first_slot_.clear();
  for (int t = 1; t < split.slices(); ++t) {
    first_grain_.push_back(std::min(grains_, split.first_block(t) * block_));
    first_slot_.push_back(first_grain_.back() + t * block_);
  }
  const size_t slots = size_t(grains_) + first_grain_.size() * size_t(block_);

  // Everything that can fail first, before anything changes.
  const auto arrays = double_arrays(w);
  for (const std::vector<double>* a : arrays)
    if (int(a->size()) != grains_) return false;  // not one entry per grain (no rebuild yet)
  if (int(w.g.at_rest.size()) != grains_) return false;
  saved_blocks_ = w.blocked;
  for (size_t k = 0; k < arrays.size(); ++k) resize_with_tail_room(spare_doubles_[k], slots);
  resize_with_tail_room(spare_at_rest_, slots);
  reserve_with_tail_room(spare_pairs_, w.pairs.pairs().size() + first_slot_.size() * kGapPairs);

  for (size_t k = 0; k < arrays.size(); ++k) spread(*arrays[k], spare_doubles_[k]);
  spread(w.g.at_rest, spare_at_rest_);
  remap_indices(w, true);
  spread_pairs(w);
  active_ = true;
  // The blocks' pair ranges and spills in slots: a free block has no pairs and no spill, and a
  // pair across a boundary reaches one block further.
  w.blocks_valid = false;
  if (!w.blocked_order()) {
    leave(w);
    return false;
  }
  return true;
}

void RunGaps::leave(World::Impl& w) {
  if (!active_) return;
  // The arrays the run only read are as they were in their spares: swapped back, not copied.
  const auto arrays = double_arrays(w);
  for (size_t k = 0; k < arrays.size(); ++k) {
    if (k < kWritten) gather(*arrays[k], spare_doubles_[k]);
    else arrays[k]->swap(spare_doubles_[k]);
  }
  gather(w.g.at_rest, spare_at_rest_);
  gather_pairs(w);
  remap_indices(w, false);
  const SliceOverlaps run_overlaps = w.blocked.slice_overlap;
  w.blocked = saved_blocks_;
  w.blocked.slice_overlap = run_overlaps;
  w.blocks_valid = true;
  active_ = false;
}

}  // namespace pillar
