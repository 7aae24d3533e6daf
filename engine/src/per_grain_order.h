// The order in which a thread's per-grain stages (the substrate rule and kicks, the kick and
// drift) visit its grains [i0, i1): inward, the lower half upward and the upper half downward.
// Every grain is computed on its own, so the order changes no bit; it decides where the CPU's
// prefetchers read past the streams' ends. A stream running up to i1 reads on into the next
// thread's grains (or, for the last thread, the next array's start: the first thread's), and
// those lines then move between the cores while both write them (tail_room.h). Inward, both
// halves end at the middle of the thread's own grains.
#pragma once

namespace pillar {

// run(a, b, descending) over the grains of [i0, i1) that four-lane loops take (the first
// multiple of 4 of them), inward: the lower half up, then the upper half down, each half a
// multiple of 4. Returns where the lanes stopped; the last few grains are the caller's.
template <class Run>
int run_inward(int i0, int i1, Run run) {
  const int lanes_end = i0 + (i1 - i0) / 4 * 4, middle = i0 + (i1 - i0) / 8 * 4;
  run(i0, middle, false);
  run(middle, lanes_end, true);
  return lanes_end;
}

}  // namespace pillar
