// Triple buffer: the engine writes into its own slot and swaps it into the middle with one atomic
// exchange; the GUI swaps the middle out when it is fresh. Nobody waits and the newest frame
// wins (docs/architecture.md, "The desktop app's threads"). T must be default-constructible; slots are reused, so arrays
// keep their capacity.
#pragma once
#include <atomic>

namespace sim {

template <class T>
class TripleBuffer {
 public:
  // Engine side: the slot to fill, then publish() it.
  T& back() { return slots_[back_]; }
  void publish() { back_ = middle_.exchange(back_ | kFresh) & kIndex; }
  // GUI side: true if a newer frame than the last one taken was published; front() holds it.
  bool take() {
    if (!(middle_.load(std::memory_order_relaxed) & kFresh)) return false;
    front_ = middle_.exchange(front_) & kIndex;
    return true;
  }
  const T& front() const { return slots_[front_]; }

 private:
  static constexpr int kFresh = 4, kIndex = 3;
  T slots_[3];
  int back_ = 0, front_ = 1;
  std::atomic<int> middle_{2};
};

}  // namespace sim
