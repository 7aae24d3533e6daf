// Frames of a trajectory by strain and by interval, with a small cache: shared by analyze and
// report. Intervals are in the study's R/v_c (the same bar travel at any speed-up).
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "pillar/trajectory.h"
#include "pillar/units.h"

namespace cli {

class TrajectoryIndex {
 public:
  explicit TrajectoryIndex(const std::string& path);

  pillar::TrajectoryReader& reader() { return reader_; }
  const pillar::Params& params() const { return params_; }
  const pillar::StudyUnits& units() const { return units_; }
  std::int64_t frame_count() const { return std::int64_t(steps_.size()); }
  double height0_m() const { return height0_m_; }
  double width0_m() const { return width0_m_; }
  const std::string& path() const { return path_; }

  const pillar::WorldState& frame(std::int64_t k);
  double strain_of(std::int64_t k) const;
  std::int64_t frame_near(double strain) const;
  // Frames apart for the interval tau; throws ParamError saying which --every would serve.
  std::int64_t frames_apart(double tau_R_over_vc, const std::string& what) const;
  // Pairs (k, k + m) whose steps are exactly m frame intervals apart.
  std::vector<std::pair<std::int64_t, std::int64_t>> pairs(std::int64_t m) const;
  // Frames at every 0.05 of strain and the last one, or at the given strains.
  std::vector<std::int64_t> chosen_frames(const std::vector<double>& strains) const;

 private:
  std::string path_;
  pillar::TrajectoryReader reader_;
  pillar::Params params_;
  std::vector<std::int64_t> steps_;
  std::int64_t frame_interval_;
  double height0_m_ = 0, width0_m_ = 0;
  pillar::StudyUnits units_;
  std::map<std::int64_t, pillar::WorldState> cache_;
};

// "2/15" or "0.1333" as a number.
double parse_fraction(const std::string& text);
std::vector<double> parse_list(const std::string& text);

}  // namespace cli
