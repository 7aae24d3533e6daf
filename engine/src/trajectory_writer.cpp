#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "file_lock.h"
#include "h5_file.h"
#include "h5_params.h"
#include "pillar/errors.h"
#include "pillar/trajectory.h"
#include "pillar/version.h"
#include "pillar/world.h"
#include "trajectory_layout.h"

namespace pillar {

using h5::Handle;

struct TrajectoryWriter::Impl {
  std::string path;
  // Held once single-writer mode starts (HDF5 has then let go of its own lock, so that readers
  // can open the file); declared before `file` so that it is released after the file is closed.
  std::optional<WriterLock> lock;
  Handle file;
  std::vector<Handle> elements;  // value datasets, in layout::kElements order
  Handle frame_step, frame_time, bar_top, bar_bottom, contact_count, contact_pairs, contact_shear,
      frame_scalars, frame_complete;
  std::vector<Handle> observables;  // value datasets, in layout::kObservables order
  Handle sample_step, sample_time;
  std::int64_t frames = 0;
  // Columns of the contact shear rows: 3 (u_x, u_y, signed length) in new files; an append to a
  // format 1 file keeps the file's columns (2 or 3).
  hsize_t shear_columns = 3;

  // Single-writer mode (h5::start_swmr_write) from the first frame or sample on: the settings
  // (attributes) are written before it, and a resume shrinks the unfinished rows before it.
  bool swmr_started = false;
  void start_swmr_once() {
    if (swmr_started) return;
    h5::flush(file);
    if (h5::start_swmr_write(file)) lock.emplace(path);
    swmr_started = true;
  }

  void open_all();
  void drop_unfinished();
};

namespace {
std::string element_path(const layout::Element& e) { return std::string(layout::kGrains) + "/" + e.name; }
std::string observable_path(const layout::Observable& o) { return std::string("/observables/") + o.name; }

void write_header(hid_t f, const World& world) {
  Handle h5md = h5::create_group(f, "/h5md");
  h5::write_attr(h5md.get(), "version", std::vector<std::int64_t>{1, 1});
  Handle author = h5::create_group(f, "/h5md/author");
  h5::write_attr(author.get(), "name", std::string("PillarLab user"));
  Handle creator = h5::create_group(f, "/h5md/creator");
  h5::write_attr(creator.get(), "name", std::string("PillarLab"));
  h5::write_attr(creator.get(), "version", std::string(version()));
  Handle box = h5::create_group(f, std::string(layout::kGrains) + "/box");
  h5::write_attr(box.get(), "dimension", std::int64_t(2));
  h5::write_attr(box.get(), "boundary", std::vector<std::string>{"none", "none"});
  Handle params = h5::create_group(f, "/parameters");
  write_params(params.get(), world.params());
  h5::write_attr(params.get(), "width0_m", world.width0_m());
  h5::write_attr(params.get(), "height0_m", world.height0_m());
  h5::write_attr(params.get(), "bar_bottom_y_m", world.bar_bottom_y_m());
  const WorldState s = world.state();
  h5::write_attr(params.get(), "bar_top_y0_m", s.bar_top_y0_m);
  h5::write_attr(params.get(), "program_version", std::string(version()));
  Handle ours = h5::create_group(f, "/pillarlab");
  h5::write_attr(ours.get(), "format", std::string(layout::kFormat));
  h5::write_attr(ours.get(), "format_version", std::int64_t(layout::kFormatVersion));
}

void create_datasets(hid_t f, hsize_t n) {
  // H5MD time series: one step and one time dataset, hard-linked into every element.
  const std::string first = element_path(layout::kElements[0]);
  Handle step = h5::create_rows(f, first + "/step", H5T_NATIVE_INT64, {}, 256, false);
  Handle time = h5::create_rows(f, first + "/time", H5T_NATIVE_DOUBLE, {}, 256, false);
  h5::write_attr(time.get(), "unit", std::string("s"));
  for (const auto& e : layout::kElements) {
    const std::string p = element_path(e);
    std::vector<hsize_t> shape{n};
    if (e.components == 2) shape.push_back(2);
    Handle v = h5::create_rows(f, p + "/value", e.integer ? H5T_NATIVE_INT32 : H5T_NATIVE_DOUBLE,
                               shape, 1, true);
    if (*e.unit) h5::write_attr(v.get(), "unit", std::string(e.unit));
    if (std::strcmp(e.name, "species") == 0)
      h5::write_attr(v.get(), "meaning", std::string("0 = large, 1 = small"));
    if (p != first) {
      H5Lcreate_hard(f, (first + "/step").c_str(), f, (p + "/step").c_str(), H5P_DEFAULT, H5P_DEFAULT);
      H5Lcreate_hard(f, (first + "/time").c_str(), f, (p + "/time").c_str(), H5P_DEFAULT, H5P_DEFAULT);
    }
  }
  for (const char* p : {layout::kBarShearTop, layout::kBarShearBottom}) {
    Handle d = h5::create_rows(f, p, H5T_NATIVE_DOUBLE, {n}, 1, true);
    h5::write_attr(d.get(), "unit", std::string("m"));
  }
  Handle cc = h5::create_rows(f, layout::kContactCount, H5T_NATIVE_INT64, {}, 256, false);
  h5::write_attr(cc.get(), "meaning", std::string("contact rows belonging to each frame, in order"));
  Handle cp = h5::create_rows(f, layout::kContactPairs, H5T_NATIVE_INT32, {2}, 512, true);
  h5::write_attr(cp.get(), "meaning", std::string("grain indices (i < j) of a contact with shear history"));
  Handle cs = h5::create_rows(f, layout::kContactShear, H5T_NATIVE_DOUBLE, {3}, 512, true);
  h5::write_attr(cs.get(), "unit", std::string("m"));
  h5::write_attr(cs.get(), "columns", std::vector<std::string>{"ut_x", "ut_y", "ut along t = z x n"});
  Handle fs = h5::create_rows(f, layout::kFrameScalars, H5T_NATIVE_DOUBLE, {2}, 256, false);
  h5::write_attr(fs.get(), "columns", std::vector<std::string>{"bar_work [J]", "bar_force [N]"});
  Handle fc = h5::create_rows(f, layout::kFrameComplete, H5T_NATIVE_INT64, {}, 256, false);
  h5::write_attr(fc.get(), "meaning", std::string("step of each complete frame; written last"));
  // Observables: their own step and time, shared by hard links.
  const std::string ofirst = observable_path(layout::kObservables[0]);
  Handle ostep = h5::create_rows(f, ofirst + "/step", H5T_NATIVE_INT64, {}, 1024, false);
  Handle otime = h5::create_rows(f, ofirst + "/time", H5T_NATIVE_DOUBLE, {}, 1024, false);
  h5::write_attr(otime.get(), "unit", std::string("s"));
  for (const auto& o : layout::kObservables) {
    const std::string p = observable_path(o);
    Handle v = h5::create_rows(f, p + "/value", H5T_NATIVE_DOUBLE, {}, 1024, false);
    if (*o.unit) h5::write_attr(v.get(), "unit", std::string(o.unit));
    if (p != ofirst) {
      H5Lcreate_hard(f, (ofirst + "/step").c_str(), f, (p + "/step").c_str(), H5P_DEFAULT, H5P_DEFAULT);
      H5Lcreate_hard(f, (ofirst + "/time").c_str(), f, (p + "/time").c_str(), H5P_DEFAULT, H5P_DEFAULT);
    }
  }
}
}  // namespace

void TrajectoryWriter::Impl::open_all() {
  const hid_t f = file.get();
  elements.clear();
  for (const auto& e : layout::kElements) elements.push_back(h5::open_dataset(f, element_path(e) + "/value"));
  const std::string first = element_path(layout::kElements[0]);
  frame_step = h5::open_dataset(f, first + "/step");
  frame_time = h5::open_dataset(f, first + "/time");
  bar_top = h5::open_dataset(f, layout::kBarShearTop);
  bar_bottom = h5::open_dataset(f, layout::kBarShearBottom);
  contact_count = h5::open_dataset(f, layout::kContactCount);
  contact_pairs = h5::open_dataset(f, layout::kContactPairs);
  contact_shear = h5::open_dataset(f, layout::kContactShear);
  const std::vector<hsize_t> shape = h5::row_shape(contact_shear.get());
  shear_columns = shape.empty() ? 1 : shape[0];
  frame_scalars = h5::open_dataset(f, layout::kFrameScalars);
  frame_complete = h5::open_dataset(f, layout::kFrameComplete);
  observables.clear();
  for (const auto& o : layout::kObservables) observables.push_back(h5::open_dataset(f, observable_path(o) + "/value"));
  const std::string ofirst = observable_path(layout::kObservables[0]);
  sample_step = h5::open_dataset(f, ofirst + "/step");
  sample_time = h5::open_dataset(f, ofirst + "/time");
  frames = std::int64_t(h5::row_count(frame_complete.get()));
}

void TrajectoryWriter::Impl::drop_unfinished() {
  const hsize_t t = hsize_t(frames);
  for (Handle* d : {&frame_step, &frame_time, &bar_top, &bar_bottom, &contact_count, &frame_scalars})
    h5::truncate_rows(d->get(), t);
  for (Handle& d : elements) h5::truncate_rows(d.get(), t);
  std::vector<std::int64_t> counts = h5::read_all<std::int64_t>(contact_count.get(), H5T_NATIVE_INT64);
  hsize_t rows = 0;
  for (std::int64_t c : counts) rows += hsize_t(c);
  h5::truncate_rows(contact_pairs.get(), rows);
  h5::truncate_rows(contact_shear.get(), rows);
  hsize_t samples = h5::row_count(sample_step.get());
  samples = std::min(samples, h5::row_count(sample_time.get()));
  for (Handle& d : observables) samples = std::min(samples, h5::row_count(d.get()));
  // Samples taken after the last complete frame belong to the unfinished part of the run.
  const auto marks = h5::read_all<std::int64_t>(frame_complete.get(), H5T_NATIVE_INT64);
  const std::int64_t last_step = marks.empty() ? -1 : marks.back();
  const auto steps = h5::read_all<std::int64_t>(sample_step.get(), H5T_NATIVE_INT64);
  while (samples > 0 && steps[samples - 1] > last_step) --samples;
  h5::truncate_rows(sample_step.get(), samples);
  h5::truncate_rows(sample_time.get(), samples);
  for (Handle& d : observables) h5::truncate_rows(d.get(), samples);
}

TrajectoryWriter::TrajectoryWriter() : impl_(std::make_unique<Impl>()) {}

TrajectoryWriter::TrajectoryWriter(const std::string& path, const World& world)
    : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  impl_->file = h5::open_file(path, h5::Mode::CreateLog);
  write_header(impl_->file.get(), world);
  create_datasets(impl_->file.get(), hsize_t(world.size()));
  impl_->open_all();
  h5::flush(impl_->file);
}

TrajectoryWriter TrajectoryWriter::append(const std::string& path) {
  { TrajectoryReader check(path); }  // validates that it is ours; closed before writing
  TrajectoryWriter w;
  w.impl_->path = path;
  w.impl_->file = h5::open_file(path, h5::Mode::ReadWrite);
  w.impl_->open_all();
  w.impl_->drop_unfinished();  // shrinking datasets: before single-writer mode, which only grows them
  h5::flush(w.impl_->file);
  return w;
}

TrajectoryWriter::TrajectoryWriter(TrajectoryWriter&&) noexcept = default;
TrajectoryWriter::~TrajectoryWriter() = default;

std::int64_t TrajectoryWriter::frame_count() const { return impl_->frames; }
const std::string& TrajectoryWriter::path() const { return impl_->path; }

void TrajectoryWriter::write_frame(const World& world) { write_frame(world.state()); }

void TrajectoryWriter::write_frame(const WorldState& s) {
  Impl& w = *impl_;
  w.start_swmr_once();
  const int n = int(s.x_m.size());
  std::vector<double> pair2(2 * size_t(n));
  auto interleave = [&](const std::vector<double>& a, const std::vector<double>& b) {
    for (int i = 0; i < n; ++i) {
      pair2[2 * i] = a[i];
      pair2[2 * i + 1] = b[i];
    }
    return pair2.data();
  };
  // Order matters for crash safety: everything else first, the completion marker last.
  const std::int64_t step = s.step;
  const double time = double(s.step) * s.params.dt_s;
  h5::append_rows(w.frame_step.get(), H5T_NATIVE_INT64, &step, 1);
  h5::append_rows(w.frame_time.get(), H5T_NATIVE_DOUBLE, &time, 1);
  h5::append_rows(w.elements[0].get(), H5T_NATIVE_DOUBLE, interleave(s.x_m, s.y_m), 1);
  h5::append_rows(w.elements[1].get(), H5T_NATIVE_DOUBLE, interleave(s.vx_m_per_s, s.vy_m_per_s), 1);
  h5::append_rows(w.elements[2].get(), H5T_NATIVE_DOUBLE, interleave(s.fx_N, s.fy_N), 1);
  h5::append_rows(w.elements[3].get(), H5T_NATIVE_DOUBLE, s.omega_rad_per_s.data(), 1);
  h5::append_rows(w.elements[4].get(), H5T_NATIVE_DOUBLE, s.torque_N_m.data(), 1);
  h5::append_rows(w.elements[5].get(), H5T_NATIVE_DOUBLE, s.radius_m.data(), 1);
  std::vector<std::int32_t> ints;
  for (Species v : s.species) ints.push_back(std::int32_t(v));
  h5::append_rows(w.elements[6].get(), H5T_NATIVE_INT32, ints.data(), 1);
  ints.assign(s.id.begin(), s.id.end());
  h5::append_rows(w.elements[7].get(), H5T_NATIVE_INT32, ints.data(), 1);
  h5::append_rows(w.bar_top.get(), H5T_NATIVE_DOUBLE, s.ut_top_m.data(), 1);
  h5::append_rows(w.bar_bottom.get(), H5T_NATIVE_DOUBLE, s.ut_bottom_m.data(), 1);
  std::vector<std::int32_t> pairs;
  std::vector<double> shear;
  for (const ContactRecord& c : s.contacts) {
    pairs.insert(pairs.end(), {c.i, c.j});
    shear.insert(shear.end(), {c.ut_x, c.ut_y});
    if (w.shear_columns == 3) shear.push_back(c.ut_signed_m);
  }
  const std::int64_t count = std::int64_t(s.contacts.size());
  h5::append_rows(w.contact_pairs.get(), H5T_NATIVE_INT32, pairs.data(), hsize_t(count));
  h5::append_rows(w.contact_shear.get(), H5T_NATIVE_DOUBLE, shear.data(), hsize_t(count));
  h5::append_rows(w.contact_count.get(), H5T_NATIVE_INT64, &count, 1);
  const double scalars[2] = {s.bar_work_J, s.bar_force_N};
  h5::append_rows(w.frame_scalars.get(), H5T_NATIVE_DOUBLE, scalars, 1);
  h5::flush(w.file);  // the frame's data is on disk before its marker
  h5::append_rows(w.frame_complete.get(), H5T_NATIVE_INT64, &step, 1);
  h5::flush(w.file);
  ++w.frames;
}

void TrajectoryWriter::set_setting(const std::string& key, std::int64_t value) {
  Handle g = h5::open_group(impl_->file.get(), "/pillarlab");
  h5::write_attr(g.get(), key, value);
  h5::flush(impl_->file);
}

void TrajectoryWriter::set_setting(const std::string& key, const std::string& value) {
  Handle g = h5::open_group(impl_->file.get(), "/pillarlab");
  h5::write_attr(g.get(), key, value);
  h5::flush(impl_->file);
}

void TrajectoryWriter::write_sample(const Observables& o) {
  Impl& w = *impl_;
  w.start_swmr_once();
  const double values[] = {o.strain, o.bar_top_y_m, o.bar_force_N, o.width_m, o.stress_N_per_m, o.bar_work_J};
  static_assert(std::size(values) == std::size(layout::kObservables));
  for (size_t k = 0; k < w.observables.size(); ++k)
    h5::append_rows(w.observables[k].get(), H5T_NATIVE_DOUBLE, &values[k], 1);
  h5::append_rows(w.sample_time.get(), H5T_NATIVE_DOUBLE, &o.time_s, 1);
  h5::append_rows(w.sample_step.get(), H5T_NATIVE_INT64, &o.step, 1);
  h5::flush(w.file);
}

}  // namespace pillar
