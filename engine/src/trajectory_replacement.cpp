#include <filesystem>
#include <system_error>

#include "file_lock.h"
#include "pillar/errors.h"
#include "pillar/trajectory.h"

namespace pillar {

TrajectoryReplacement::TrajectoryReplacement(const std::string& path, const World& first)
    : path_(path), partial_(path + ".partial") {
  refuse_if_open_elsewhere(path_);  // renaming over a live run's file would orphan what it writes
  writer_.emplace(partial_, first);
}

TrajectoryReplacement::~TrajectoryReplacement() {
  if (committed_) return;
  writer_.reset();
  std::error_code ignored;
  std::filesystem::remove(partial_, ignored);
}

void TrajectoryReplacement::commit() {
  writer_.reset();  // closed (and flushed) before it takes the name
  std::error_code ec;
  std::filesystem::rename(partial_, path_, ec);  // atomic within one folder
  if (ec) {
    std::filesystem::remove(partial_, ec);
    throw FileError("cannot put the saved trajectory at '" + path_ + "' (" + ec.message() + "); it is as it was");
  }
  committed_ = true;
}

}  // namespace pillar
