#include <cmath>
#include <algorithm>
#include <string>
#include <vector>

#include "h5_file.h"
#include "h5_params.h"
#include "pillar/errors.h"
#include "pillar/trajectory.h"
#include "trajectory_layout.h"

namespace pillar {

using h5::Handle;

struct TrajectoryReader::Impl {
  std::string path;
  Handle file;
  Params params;
  int n = 0;
  std::int64_t frames = 0;
  double width0 = 0, height0 = 0, bar_bottom = 0, bar_top0 = 0;
  std::string version;
  long format_version = layout::kOldestFormatVersion;
  std::vector<std::int64_t> contact_offset;  // (frames + 1) first contact row of each frame

  Handle dataset(const std::string& p) const { return h5::open_dataset(file.get(), p); }
  std::string element(const char* name) const { return std::string(layout::kGrains) + "/" + name; }
};

TrajectoryReader::TrajectoryReader(const std::string& path) : impl_(std::make_unique<Impl>()) {
  Impl& r = *impl_;
  r.path = path;
  r.file = h5::open_file(path, h5::Mode::Read);
  const hid_t f = r.file.get();
  auto not_ours = [&](const std::string& why) {
    return FileError("'" + path + "' is an HDF5 file but not a PillarLab trajectory (" + why +
                     "); pillarlab-cli run writes those");
  };
  if (!h5::exists(f, "/pillarlab")) throw not_ours("no /pillarlab group");
  {
    Handle ours = h5::open_group(f, "/pillarlab");
    if (!h5::has_attr(ours.get(), "format") ||
        h5::read_attr_string(ours.get(), "format") != layout::kFormat)
      throw not_ours(h5::has_attr(ours.get(), "format")
                         ? "format is '" + h5::read_attr_string(ours.get(), "format") + "'"
                         : "no format attribute");
    if (h5::has_attr(ours.get(), "format_version"))
      r.format_version = long(h5::read_attr_int(ours.get(), "format_version"));
    if (r.format_version < layout::kOldestFormatVersion || r.format_version > layout::kFormatVersion)
      throw FileError("'" + path + "' is a PillarLab trajectory of format version " +
                      std::to_string(r.format_version) + "; this PillarLab reads versions " +
                      std::to_string(layout::kOldestFormatVersion) + " to " +
                      std::to_string(layout::kFormatVersion) + " (a newer PillarLab wrote it)");
  }
  if (!h5::exists(f, "/h5md")) throw not_ours("no /h5md group");
  try {
    Handle params = h5::open_group(f, "/parameters");
    r.params = read_params(params.get());
    r.width0 = h5::read_attr_double(params.get(), "width0_m");
    r.height0 = h5::read_attr_double(params.get(), "height0_m");
    r.bar_bottom = h5::read_attr_double(params.get(), "bar_bottom_y_m");
    r.bar_top0 = h5::read_attr_double(params.get(), "bar_top_y0_m");
    r.version = h5::read_attr_string(params.get(), "program_version");
    Handle pos = r.dataset(r.element("position") + "/value");
    const auto shape = h5::row_shape(pos.get());
    if (shape.size() != 2 || shape[1] != 2) throw FileError("position has the wrong shape");
    r.n = int(shape[0]);
    // Frames: those with a completion marker and every per-frame dataset present.
    std::int64_t t = std::int64_t(h5::row_count(r.dataset(layout::kFrameComplete).get()));
    for (const auto& e : layout::kElements)
      t = std::min<std::int64_t>(t, h5::row_count(r.dataset(r.element(e.name) + "/value").get()));
    const Handle cc = r.dataset(layout::kContactCount);
    t = std::min<std::int64_t>(t, h5::row_count(cc.get()));
    r.frames = t;
    std::vector<std::int64_t> counts(t);
    if (t) h5::read_rows(cc.get(), H5T_NATIVE_INT64, counts.data(), 0, t);
    r.contact_offset.assign(1, 0);
    for (std::int64_t c : counts) r.contact_offset.push_back(r.contact_offset.back() + c);
  } catch (const FileError& e) {
    throw FileError("'" + path + "' is not a readable PillarLab trajectory: " + e.what());
  }
}

TrajectoryReader::~TrajectoryReader() = default;

const Params& TrajectoryReader::params() const { return impl_->params; }
int TrajectoryReader::grain_count() const { return impl_->n; }
std::int64_t TrajectoryReader::frame_count() const { return impl_->frames; }
std::string TrajectoryReader::program_version() const { return impl_->version; }
long TrajectoryReader::format_version() const { return impl_->format_version; }

std::vector<std::int64_t> TrajectoryReader::frame_steps() const {
  std::vector<std::int64_t> v(impl_->frames);
  if (!v.empty())
    h5::read_rows(impl_->dataset(layout::kFrameComplete).get(), H5T_NATIVE_INT64, v.data(), 0, v.size());
  return v;
}

std::vector<double> TrajectoryReader::frame_times_s() const {
  std::vector<double> v(impl_->frames);
  if (!v.empty())
    h5::read_rows(impl_->dataset(impl_->element("position") + "/time").get(), H5T_NATIVE_DOUBLE,
                  v.data(), 0, v.size());
  return v;
}

WorldState TrajectoryReader::state(std::int64_t frame) const {
  const Impl& r = *impl_;
  if (frame < 0 || frame >= r.frames)
    throw FileError("frame " + std::to_string(frame) + " asked for, but '" + r.path + "' has " +
                    std::to_string(r.frames) + " complete frames");
  const size_t n = size_t(r.n);
  WorldState s;
  s.params = r.params;
  s.width0_m = r.width0;
  s.height0_m = r.height0;
  s.bar_bottom_y_m = r.bar_bottom;
  s.bar_top_y0_m = r.bar_top0;
  h5::read_rows(r.dataset(layout::kFrameComplete).get(), H5T_NATIVE_INT64, &s.step, hsize_t(frame), 1);
  double scalars[2];
  h5::read_rows(r.dataset(layout::kFrameScalars).get(), H5T_NATIVE_DOUBLE, scalars, hsize_t(frame), 1);
  s.bar_work_J = scalars[0];
  s.bar_force_N = scalars[1];
  std::vector<double> pair2(2 * n);
  auto read2 = [&](const char* name, std::vector<double>& a, std::vector<double>& b) {
    h5::read_rows(r.dataset(r.element(name) + "/value").get(), H5T_NATIVE_DOUBLE, pair2.data(), hsize_t(frame), 1);
    a.resize(n);
    b.resize(n);
    for (size_t i = 0; i < n; ++i) {
      a[i] = pair2[2 * i];
      b[i] = pair2[2 * i + 1];
    }
  };
  auto read1 = [&](const std::string& p, std::vector<double>& a) {
    a.resize(n);
    h5::read_rows(r.dataset(p).get(), H5T_NATIVE_DOUBLE, a.data(), hsize_t(frame), 1);
  };
  read2("position", s.x_m, s.y_m);
  read2("velocity", s.vx_m_per_s, s.vy_m_per_s);
  read2("force", s.fx_N, s.fy_N);
  read1(r.element("angular_velocity") + "/value", s.omega_rad_per_s);
  read1(r.element("torque") + "/value", s.torque_N_m);
  read1(r.element("radius") + "/value", s.radius_m);
  read1(layout::kBarShearTop, s.ut_top_m);
  read1(layout::kBarShearBottom, s.ut_bottom_m);
  std::vector<std::int32_t> ints(n);
  h5::read_rows(r.dataset(r.element("species") + "/value").get(), H5T_NATIVE_INT32, ints.data(), hsize_t(frame), 1);
  for (std::int32_t v : ints) {
    if (v != 0 && v != 1) throw FileError("'" + r.path + "' has a species other than 0 or 1");
    s.species.push_back(v == 0 ? Species::Large : Species::Small);
  }
  h5::read_rows(r.dataset(r.element("id") + "/value").get(), H5T_NATIVE_INT32, ints.data(), hsize_t(frame), 1);
  s.id.assign(ints.begin(), ints.end());
  const std::int64_t first = r.contact_offset[frame], count = r.contact_offset[frame + 1] - first;
  std::vector<std::int32_t> pairs(2 * size_t(count));
  const h5::Handle shear_set = r.dataset(layout::kContactShear);
  const std::vector<hsize_t> shape = h5::row_shape(shear_set.get());
  const size_t columns = shape.size() == 1 ? size_t(shape[0]) : 0;
  if (!layout::shear_columns_allowed(r.format_version, columns))
    throw FileError("'" + r.path + "' has contact shear rows of " + std::to_string(columns) +
                    " columns, which format version " + std::to_string(r.format_version) +
                    " does not allow");
  std::vector<double> shear(columns * size_t(count));
  h5::read_rows(r.dataset(layout::kContactPairs).get(), H5T_NATIVE_INT32, pairs.data(), hsize_t(first), hsize_t(count));
  h5::read_rows(shear_set.get(), H5T_NATIVE_DOUBLE, shear.data(), hsize_t(first), hsize_t(count));
  for (std::int64_t k = 0; k < count; ++k) {
    const int i = pairs[2 * k], j = pairs[2 * k + 1];
    if (i < 0 || j <= i || j >= r.n) throw FileError("'" + r.path + "' has a contact with bad grain indices");
    const double* row = shear.data() + columns * size_t(k);
    // Two columns (format 1): the signed length is not stored, and a restart derives it.
    s.contacts.push_back({i, j, row[0], row[1], columns == 3 ? row[2] : NAN});
  }
  return s;
}

std::int64_t TrajectoryReader::setting_int(const std::string& key, std::int64_t fallback) const {
  Handle g = h5::open_group(impl_->file.get(), "/pillarlab");
  return h5::has_attr(g.get(), key) ? h5::read_attr_int(g.get(), key) : fallback;
}

std::string TrajectoryReader::setting_string(const std::string& key, const std::string& fallback) const {
  Handle g = h5::open_group(impl_->file.get(), "/pillarlab");
  return h5::has_attr(g.get(), key) ? h5::read_attr_string(g.get(), key) : fallback;
}

std::vector<Observables> TrajectoryReader::samples() const {
  const Impl& r = *impl_;
  const std::string first = std::string("/observables/") + layout::kObservables[0].name;
  const auto steps = h5::read_all<std::int64_t>(r.dataset(first + "/step").get(), H5T_NATIVE_INT64);
  const auto times = h5::read_all<double>(r.dataset(first + "/time").get(), H5T_NATIVE_DOUBLE);
  std::vector<std::vector<double>> values;
  size_t count = std::min(steps.size(), times.size());
  for (const auto& o : layout::kObservables) {
    values.push_back(h5::read_all<double>(
        r.dataset(std::string("/observables/") + o.name + "/value").get(), H5T_NATIVE_DOUBLE));
    count = std::min(count, values.back().size());
  }
  std::vector<Observables> out(count);
  for (size_t k = 0; k < count; ++k) {
    Observables& o = out[k];
    o.step = steps[k];
    o.time_s = times[k];
    o.strain = values[0][k];
    o.bar_top_y_m = values[1][k];
    o.bar_force_N = values[2][k];
    o.width_m = values[3][k];
    o.stress_N_per_m = values[4][k];
    o.bar_work_J = values[5][k];
  }
  return out;
}

}  // namespace pillar
