// A movie rendered while `run` simulates: one picture per trajectory frame, through the headless
// renderer (OSMesa) and FFmpeg. Fields that need an interval (J2, D2min) are refused here: render
// them afterwards from the trajectory with `pillarlab-cli render`.
#pragma once
#include <memory>
#include <string>

#include "pillar/world.h"

namespace render {
class HeadlessRenderer;
class Mp4Writer;
}  // namespace render

namespace cli {

class RunMovie {
 public:
  RunMovie(const std::string& path, const std::string& field, int fps);
  ~RunMovie();
  void add(const pillar::World& world);

 private:
  std::unique_ptr<render::HeadlessRenderer> renderer_;
  std::unique_ptr<render::Mp4Writer> movie_;
  int field_;
  bool camera_set_ = false;
  double camera_[3] = {0, 0, 1};
};

}  // namespace cli
