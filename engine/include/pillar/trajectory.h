// HDF5 trajectories in the H5MD layout (docs/file-formats.md), plus the full state of
// every frame under /pillarlab so that `resume` continues bit for bit.
//
//   /h5md                         version [1,1]; author, creator (PillarLab, version)
//   /particles/grains/box         dimension 2, boundary [none, none]
//   /particles/grains/<element>/  step [T], time [T] (s), value [T][N](..) with a unit attribute:
//       position, velocity, force (N x 2); angular_velocity, torque, radius, species, id (N)
//   /observables/<name>/          step [S], time [S], value [S]: strain, bar_position, bar_force,
//                                 width, stress, bar_work (sampled more often than frames)
//   /parameters                   one attribute per parameter (SI), seed, geometry, version
//   /pillarlab                    format = "pillarlab-trajectory", format_version; shear history of bar contacts,
//                                 grain-grain contacts (pairs, shear displacement, count per frame)
//                                 and frame_complete [T], written last in every frame
//
// The file is flushed after every frame and sample, so an interrupted run leaves a readable file;
// a frame whose completion marker is missing is ignored by readers and dropped by `resume`.
#pragma once
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pillar/observables.h"
#include "pillar/packing.h"
#include "pillar/params.h"
#include "pillar/world_state.h"

namespace pillar {

class World;

class TrajectoryWriter {
 public:
  // Creates (or overwrites) `path` for a run that starts from `world`.
  TrajectoryWriter(const std::string& path, const World& world);
  // Opens an existing trajectory for appending; drops the rows of an unfinished frame.
  static TrajectoryWriter append(const std::string& path);
  TrajectoryWriter(TrajectoryWriter&&) noexcept;
  ~TrajectoryWriter();

  void write_frame(const World& world);
  void write_frame(const WorldState& state);  // a state kept earlier (the app's timeline)
  void write_sample(const Observables& o);
  // Run settings kept in /pillarlab (frame interval, CSV path, ...) for `resume`.
  void set_setting(const std::string& key, std::int64_t value);
  void set_setting(const std::string& key, const std::string& value);
  std::int64_t frame_count() const;
  const std::string& path() const;

 private:
  TrajectoryWriter();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// A trajectory written whole that replaces `path` only once it is complete (the app's Save of
// its timeline): written to `path` + ".partial", renamed over `path` by commit(). Without a
// commit (an exception, a full disk) the partial file is removed and `path` is as it was.
// A `path` that another program has open (a run writing it) is refused before anything is written.
class TrajectoryReplacement {
 public:
  TrajectoryReplacement(const std::string& path, const World& first);
  ~TrajectoryReplacement();
  TrajectoryWriter& writer() { return *writer_; }
  void commit();

 private:
  std::string path_, partial_;
  std::optional<TrajectoryWriter> writer_;
  bool committed_ = false;
};

class TrajectoryReader {
 public:
  // Opens and checks `path`; throws FileError if it is missing, not HDF5, damaged or not ours.
  explicit TrajectoryReader(const std::string& path);
  ~TrajectoryReader();

  const Params& params() const;
  int grain_count() const;
  std::int64_t frame_count() const;
  std::vector<std::int64_t> frame_steps() const;
  std::vector<double> frame_times_s() const;
  std::string program_version() const;
  // /pillarlab's format_version (docs/file-formats.md); files without one are version 1.
  long format_version() const;
  // The full state of frame k (0-based): what World needs to continue from it.
  WorldState state(std::int64_t frame) const;
  std::vector<Observables> samples() const;
  std::int64_t setting_int(const std::string& key, std::int64_t fallback) const;
  std::string setting_string(const std::string& key, const std::string& fallback) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Packing files (`pillarlab-cli pack`): the pillar before compression.
void write_packing(const std::string& path, const Packing& packing);
// Reads a packing file, or the first frame of a trajectory.
Packing read_packing(const std::string& path);

}  // namespace pillar
