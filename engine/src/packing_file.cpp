// Packing files, and the parameters block shared with trajectories.
#include <algorithm>

#include "h5_file.h"
#include "h5_params.h"
#include "pillar/errors.h"
#include "pillar/param_info.h"
#include "pillar/trajectory.h"
#include "pillar/version.h"
#include "pillar/world.h"

namespace pillar {

const char* version() { return PILLAR_VERSION; }

void write_params(hid_t group, const Params& p) {
  for (const ParamInfo& info : param_table()) h5::write_attr(group, info.key, info.get(p));
  h5::write_attr(group, "seed", std::int64_t(p.seed));  // exact, also above 2^53
  h5::write_attr(group, "lever_arm",
                 std::string(p.lever_arm == LeverArm::Radius ? "radius" : "half"));
  h5::write_attr(group, "units", std::string("SI: m, kg, s, N; see PillarLab README"));
}

Params read_params(hid_t group) {
  Params p;
  for (const ParamInfo& info : param_table())
    if (h5::has_attr(group, info.key)) info.set(p, h5::read_attr_double(group, info.key));
  if (h5::has_attr(group, "seed")) p.seed = std::uint64_t(h5::read_attr_int(group, "seed"));
  if (h5::has_attr(group, "lever_arm"))
    p.lever_arm = h5::read_attr_string(group, "lever_arm") == "radius" ? LeverArm::Radius
                                                                       : LeverArm::HalfDistance;
  return p;
}

void write_packing(const std::string& path, const Packing& pk) {
  h5::Handle f = h5::open_file(path, h5::Mode::Create);
  h5::Handle root = h5::create_group(f.get(), "/pillarlab");
  h5::write_attr(root.get(), "format", std::string("pillarlab-packing"));
  h5::write_attr(root.get(), "version", std::string(version()));
  h5::write_attr(root.get(), "n", std::int64_t(pk.n));
  h5::write_attr(root.get(), "seed", std::int64_t(pk.seed));
  h5::write_attr(root.get(), "width0_m", pk.width0_m);
  h5::write_attr(root.get(), "height0_m", pk.height0_m);
  h5::write_attr(root.get(), "bar_bottom_y_m", pk.bar_bottom_y_m);
  h5::write_attr(root.get(), "bar_top_y_m", pk.bar_top_y_m);
  h5::write_attr(root.get(), "area_fraction", pk.area_fraction);
  h5::write_attr(root.get(), "pressure_eps_per_D2", pk.pressure_eps_per_D2);
  auto put = [&](const char* name, const std::vector<double>& v) {
    h5::Handle d = h5::create_rows(root.get(), name, H5T_NATIVE_DOUBLE, {}, 4096, true);
    h5::append_rows(d.get(), H5T_NATIVE_DOUBLE, v.data(), v.size());
    h5::write_attr(d.get(), "unit", std::string("m"));
  };
  put("x", pk.x_m);
  put("y", pk.y_m);
  put("radius", pk.radius_m);
  std::vector<std::int32_t> sp;
  for (Species v : pk.species) sp.push_back(std::int32_t(v));
  h5::Handle d = h5::create_rows(root.get(), "species", H5T_NATIVE_INT32, {}, 4096, true);
  h5::append_rows(d.get(), H5T_NATIVE_INT32, sp.data(), sp.size());
  h5::write_attr(d.get(), "meaning", std::string("0 = large, 1 = small"));
}

Packing read_packing(const std::string& path) {
  Packing pk;
  {
    h5::Handle f = h5::open_file(path, h5::Mode::Read);
    if (!h5::exists(f.get(), "/pillarlab"))
      throw FileError("'" + path + "' is an HDF5 file but not a PillarLab packing or trajectory");
    h5::Handle root = h5::open_group(f.get(), "/pillarlab");
    const std::string format =
        h5::has_attr(root.get(), "format") ? h5::read_attr_string(root.get(), "format") : "";
    if (format == "pillarlab-packing") {
      pk.n = int(h5::read_attr_int(root.get(), "n"));
      pk.seed = std::uint64_t(h5::read_attr_int(root.get(), "seed"));
      pk.width0_m = h5::read_attr_double(root.get(), "width0_m");
      pk.height0_m = h5::read_attr_double(root.get(), "height0_m");
      pk.bar_bottom_y_m = h5::read_attr_double(root.get(), "bar_bottom_y_m");
      pk.bar_top_y_m = h5::read_attr_double(root.get(), "bar_top_y_m");
      pk.area_fraction = h5::read_attr_double(root.get(), "area_fraction");
      pk.pressure_eps_per_D2 = h5::read_attr_double(root.get(), "pressure_eps_per_D2");
      auto get = [&](const char* name) {
        h5::Handle d = h5::open_dataset(root.get(), name);
        return h5::read_all<double>(d.get(), H5T_NATIVE_DOUBLE);
      };
      pk.x_m = get("x");
      pk.y_m = get("y");
      pk.radius_m = get("radius");
      h5::Handle d = h5::open_dataset(root.get(), "species");
      for (std::int32_t s : h5::read_all<std::int32_t>(d.get(), H5T_NATIVE_INT32))
        pk.species.push_back(s == 0 ? Species::Large : Species::Small);
      if (int(pk.x_m.size()) != pk.n || pk.y_m.size() != pk.x_m.size() ||
          pk.radius_m.size() != pk.x_m.size() || pk.species.size() != pk.x_m.size())
        throw FileError("packing file '" + path + "' is damaged: its arrays disagree in length");
      return pk;
    }
    if (format != "pillarlab-trajectory")
      throw FileError("'" + path + "' is an HDF5 file but not a PillarLab packing or trajectory");
  }
  // A trajectory: its first frame, before any compression, is the packing.
  TrajectoryReader reader(path);
  if (reader.frame_count() == 0) throw FileError("trajectory '" + path + "' has no frames");
  return packing_from_state(reader.state(0));
}

}  // namespace pillar
