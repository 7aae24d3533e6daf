// Commands from the GUI to the engine thread, applied between steps. Short-locked queue; play and
// stop are atomic flags (docs/architecture.md, "The desktop app's threads").
#pragma once
#include <deque>
#include <mutex>
#include <optional>
#include <string>
#include <variant>

#include "pillar/params.h"
#include "scene_builder.h"

namespace sim {

struct SetParams {
  pillar::Params params;  // restarts the run; a new packing if N or the seed changed
};
struct Reset {};
struct StepOnce {
  int steps = 1;
};
struct SetField {
  render::Field field;
  bool chains = false;
};
struct SetInspector {
  int grain = -1;  // the selected grain, or -1: its contacts and the earlier positions are sent
};
struct ShowFrame {
  int index = -1;  // a recorded frame of the timeline; -1: the live run
};
struct SaveRun {
  std::string path;  // writes the timeline as an HDF5 trajectory (resumable with the CLI)
};
struct OpenTrajectory {
  std::string path;   // plays a saved trajectory back instead of simulating
  bool play = false;  // start walking its frames at once (else it opens paused on frame 0)
};
struct ExportMovie {
  std::string path;  // MP4 of the timeline in the current field, rendered offscreen (OSMesa)
  int width = 1280, height = 720, fps = 25;
};
struct ComputeCrossover {};  // the crossover cloud and fit from the timeline
// Undo of the last restart (SetParams, Reset) or open: back to the run it replaced, paused where
// it was; again, forward to the newer one (redo).
struct SwapRuns {};
using Command = std::variant<SetParams, Reset, StepOnce, SetField, SetInspector, ShowFrame, SaveRun, OpenTrajectory,
                             ExportMovie, ComputeCrossover, SwapRuns>;

class CommandQueue {
 public:
  void push(Command c) {
    std::lock_guard<std::mutex> lock(mutex_);
    queue_.push_back(std::move(c));
  }
  std::optional<Command> pop() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (queue_.empty()) return std::nullopt;
    Command c = std::move(queue_.front());
    queue_.pop_front();
    return c;
  }
  size_t size() {
    std::lock_guard<std::mutex> lock(mutex_);
    return queue_.size();
  }

 private:
  std::mutex mutex_;
  std::deque<Command> queue_;
};

}  // namespace sim
