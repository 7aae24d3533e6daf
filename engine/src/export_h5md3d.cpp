#include <cmath>

#include "h5_file.h"
#include "pillar/export.h"
#include "pillar/measure.h"
#include "pillar/version.h"

namespace pillar {

void export_h5md3d(const TrajectoryReader& in, const std::string& path,
                   const std::function<void(double)>& progress) {
  using h5::Handle;
  Handle f = h5::open_file(path, h5::Mode::Create);
  Handle h5md = h5::create_group(f.get(), "/h5md");
  h5::write_attr(h5md.get(), "version", std::vector<std::int64_t>{1, 1});
  Handle author = h5::create_group(f.get(), "/h5md/author");
  h5::write_attr(author.get(), "name", std::string("PillarLab user"));
  Handle creator = h5::create_group(f.get(), "/h5md/creator");
  h5::write_attr(creator.get(), "name", std::string("PillarLab (export h5md3d)"));
  h5::write_attr(creator.get(), "version", std::string(version()));
  Handle box = h5::create_group(f.get(), "/particles/grains/box");
  h5::write_attr(box.get(), "dimension", std::int64_t(3));
  h5::write_attr(box.get(), "boundary", std::vector<std::string>{"none", "none", "none"});
  const hsize_t n = hsize_t(in.grain_count());
  const char* names[] = {"position", "velocity", "force"};
  const char* units[] = {"m", "m s-1", "N"};
  std::vector<Handle> values;
  for (int e = 0; e < 3; ++e) {
    const std::string g = std::string("/particles/grains/") + names[e];
    values.push_back(h5::create_rows(f.get(), g + "/value", H5T_NATIVE_DOUBLE, {n, 3}, 1, true));
    h5::write_attr(values.back().get(), "unit", std::string(units[e]));
  }
  Handle step = h5::create_rows(f.get(), "/particles/grains/position/step", H5T_NATIVE_INT64, {}, 256, false);
  Handle time = h5::create_rows(f.get(), "/particles/grains/position/time", H5T_NATIVE_DOUBLE, {}, 256, false);
  h5::write_attr(time.get(), "unit", std::string("s"));
  for (const char* e : {"velocity", "force"}) {
    const std::string g = std::string("/particles/grains/") + e;
    H5Lcreate_hard(f.get(), "/particles/grains/position/step", f.get(), (g + "/step").c_str(), H5P_DEFAULT, H5P_DEFAULT);
    H5Lcreate_hard(f.get(), "/particles/grains/position/time", f.get(), (g + "/time").c_str(), H5P_DEFAULT, H5P_DEFAULT);
  }
  // Time-independent elements: species (0 large, 1 small) and radius from the first frame.
  const WorldState s0 = in.state(0);
  std::vector<std::int32_t> species;
  for (Species v : s0.species) species.push_back(std::int32_t(v));
  Handle sp = h5::create_rows(f.get(), "/particles/grains/species", H5T_NATIVE_INT32, {}, 4096, true);
  h5::append_rows(sp.get(), H5T_NATIVE_INT32, species.data(), n);
  Handle rad = h5::create_rows(f.get(), "/particles/grains/radius", H5T_NATIVE_DOUBLE, {}, 4096, true);
  h5::append_rows(rad.get(), H5T_NATIVE_DOUBLE, s0.radius_m.data(), n);
  h5::write_attr(rad.get(), "unit", std::string("m"));
  const auto times = in.frame_times_s();
  std::vector<double> v3(3 * n);
  for (std::int64_t k = 0; k < in.frame_count(); ++k) {
    const WorldState s = in.state(k);
    const std::vector<double>* comps[3][2] = {{&s.x_m, &s.y_m}, {&s.vx_m_per_s, &s.vy_m_per_s}, {&s.fx_N, &s.fy_N}};
    for (int e = 0; e < 3; ++e) {
      for (hsize_t i = 0; i < n; ++i) {
        v3[3 * i] = (*comps[e][0])[i];
        v3[3 * i + 1] = (*comps[e][1])[i];
        v3[3 * i + 2] = 0.0;
      }
      h5::append_rows(values[e].get(), H5T_NATIVE_DOUBLE, v3.data(), 1);
    }
    const std::int64_t st = s.step;
    h5::append_rows(step.get(), H5T_NATIVE_INT64, &st, 1);
    h5::append_rows(time.get(), H5T_NATIVE_DOUBLE, &times[k], 1);
    if (progress) progress(double(k + 1) / double(in.frame_count()));
  }
  h5::flush(f);
}

}  // namespace pillar
