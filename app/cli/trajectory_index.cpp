#include "trajectory_index.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "pillar/errors.h"
#include "pillar/measure.h"

namespace cli {

TrajectoryIndex::TrajectoryIndex(const std::string& path)
    : path_(path), reader_(path), params_(reader_.params()), steps_(reader_.frame_steps()),
      frame_interval_(std::max<std::int64_t>(1, reader_.setting_int("frame_interval_steps", 1))),
      units_(params_) {
  if (steps_.empty()) throw pillar::FileError("'" + path + "' has no complete frame");
  const pillar::WorldState& first = frame(0);
  height0_m_ = first.height0_m;
  width0_m_ = first.width0_m;
}

const pillar::WorldState& TrajectoryIndex::frame(std::int64_t k) {
  auto it = cache_.find(k);
  if (it == cache_.end()) {
    if (cache_.size() > 64) cache_.clear();  // bounds memory on long files
    it = cache_.emplace(k, reader_.state(k)).first;
  }
  return it->second;
}

double TrajectoryIndex::strain_of(std::int64_t k) const {
  return double(steps_[k]) * params_.bar_velocity_m_per_s() * params_.dt_s / height0_m_;
}

std::int64_t TrajectoryIndex::frame_near(double strain) const {
  std::int64_t best = 0;
  for (std::int64_t k = 0; k < frame_count(); ++k)
    if (std::abs(strain_of(k) - strain) < std::abs(strain_of(best) - strain)) best = k;
  return best;
}

std::int64_t TrajectoryIndex::frames_apart(double tau, const std::string& what) const {
  const double needed_steps = pillar::measure::interval_s(params_, tau) / params_.dt_s;
  const std::int64_t m = std::llround(needed_steps / double(frame_interval_));
  if (m < 1) {
    const double every = needed_steps * params_.bar_velocity_m_per_s() * params_.dt_s / height0_m_;
    std::ostringstream s;
    s << what << " needs frames " << tau << " R/v_c apart (" << std::llround(needed_steps)
      << " steps), but '" << path_ << "' has a frame every " << frame_interval_
      << " steps; rerun with --every " << every << " or smaller";
    throw pillar::ParamError(s.str());
  }
  return m;
}

std::vector<std::pair<std::int64_t, std::int64_t>> TrajectoryIndex::pairs(std::int64_t m) const {
  std::vector<std::pair<std::int64_t, std::int64_t>> out;
  for (std::int64_t k = 0; k + m < frame_count(); ++k)
    if (steps_[k + m] - steps_[k] == m * frame_interval_) out.push_back({k, k + m});
  return out;
}

std::vector<std::int64_t> TrajectoryIndex::chosen_frames(const std::vector<double>& strains) const {
  std::vector<std::int64_t> out;
  if (!strains.empty()) {
    for (double e : strains) out.push_back(frame_near(e));
  } else {
    const double last = strain_of(frame_count() - 1);
    for (double e = 0.05; e <= last + 1e-9; e += 0.05) out.push_back(frame_near(e));
    out.push_back(frame_count() - 1);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

double parse_fraction(const std::string& text) {
  try {
    const size_t slash = text.find('/');
    if (slash != std::string::npos) return std::stod(text.substr(0, slash)) / std::stod(text.substr(slash + 1));
    size_t used = 0;
    const double v = std::stod(text, &used);
    if (used != text.size()) throw std::invalid_argument(text);
    return v;
  } catch (const std::exception&) {
    throw pillar::ParamError("'" + text + "' is not a number or a fraction like 2/15");
  }
}

std::vector<double> parse_list(const std::string& text) {
  std::vector<double> out;
  std::stringstream s(text);
  for (std::string item; std::getline(s, item, ',');) out.push_back(parse_fraction(item));
  return out;
}

}  // namespace cli
