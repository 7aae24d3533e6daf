// Room left unused after the end of an array that the threads of a step share.
//
// Each thread of a threaded step streams over its own part of every grain array, but the CPU's
// prefetchers run past the end of a stream: a stream ending at the last grain of an array reads
// on into whatever memory follows, which is usually the start of the next array, another
// thread's grains, and their lines then move between the cores while both write them (two
// threads each streaming its half of 16 arrays run 1.2-2x slower than one alone, and at the
// speed of one with 8 KB left free after each array and between the halves). The free room
// after each array (4 KB here, enough in the engine's measurements) stops that overrun; the
// per-grain stages stream each thread's part inward (per_grain_order.h) so that no stream ends
// at another thread's grains.
#pragma once
#include <cstddef>
#include <vector>

namespace pillar {

constexpr std::size_t kTailRoomBytes = 4096;

// Capacity for n entries and the room after them; the size is the caller's.
template <class T>
void reserve_with_tail_room(std::vector<T>& v, std::size_t n) {
  const std::size_t wanted = n + (kTailRoomBytes + sizeof(T) - 1) / sizeof(T);
  if (v.capacity() < wanted) v.reserve(wanted);
}

// resize(n) with the room after the entries.
template <class T>
void resize_with_tail_room(std::vector<T>& v, std::size_t n) {
  reserve_with_tail_room(v, n);
  v.resize(n);
}

}  // namespace pillar
