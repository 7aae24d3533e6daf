// The order in which a thread's per-grain stages (the substrate rule and kicks, the kick and
// drift) visit its grains [i0, i1): inward, the lower half upward and the upper half downward.
// Every grain is computed on its own, so the order changes no bit; it decides where the CPU's
// prefetchers read past the streams' ends. A stream running up to i1 reads on into the next
// thread's grains (or, for the last thread, the next array's start: the first thread's), and
// those lines then move between the cores while both write them (tail_room.h). Inward, both
// halves end at the middle of the thread's own grains.
#pragma once

namespace pillar {

// Where the upward half of [i0, i1) ends, on a multiple of 4 grains from i0 (the lanes' width).
inline int inward_middle(int i0, int i1) { return i0 + (i1 - i0) / 8 * 4; }

// run(a, b, descending) over [i0, i1) (i1 - i0 a multiple of 4) inward: the lower half up, then
// the upper half down.
template <class Run>
void run_inward(int i0, int i1, Run run) {
  const int middle = inward_middle(i0, i1);
  run(i0, middle, false);
  run(middle, i1, true);
}

}  // namespace pillar
