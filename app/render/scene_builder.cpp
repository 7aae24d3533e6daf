#include "scene_builder.h"

#include <algorithm>
#include <cmath>

#include "pillar/measure.h"
#include "pillar/units.h"

namespace render {

std::optional<Field> field_from_name(const QString& name) {
  const QString n = name.toLower();
  if (n == "species") return Field::Species;
  if (n == "v" || n == "speed") return Field::Speed;
  if (n == "j2") return Field::J2;
  if (n == "d2min") return Field::D2min;
  if (n == "fn") return Field::Fn;
  if (n == "ft") return Field::Ft;
  if (n == "friction" || n == "f") return Field::Friction;
  return std::nullopt;
}

QStringList field_names() { return {"species", "v", "j2", "d2min", "fn", "ft", "friction"}; }
bool field_needs_interval(Field f) { return f == Field::J2 || f == Field::D2min; }
bool field_needs_forces(Field f) { return f == Field::Fn || f == Field::Ft || f == Field::Friction; }

bool field_prefers_log(Field f) { return f == Field::D2min; }

Scene build_scene(const pillar::WorldState& s, const pillar::WorldState* later, Field field, bool chains) {
  const pillar::Params& p = s.params;
  const double D = p.diameter_large_m, R = 0.5 * D;
  const pillar::StudyUnits units(p);
  const int n = int(s.x_m.size());
  Scene out;
  out.xy.resize(2 * size_t(n));
  out.radius.resize(n);
  out.value.assign(n, NAN);
  out.x_min = INFINITY;
  out.x_max = -INFINITY;
  for (int i = 0; i < n; ++i) {
    out.xy[2 * i] = float(s.x_m[i] / D);
    out.xy[2 * i + 1] = float(s.y_m[i] / D);
    out.radius[i] = float(s.radius_m[i] / D);
    out.x_min = std::min(out.x_min, float((s.x_m[i] - s.radius_m[i]) / D));
    out.x_max = std::max(out.x_max, float((s.x_m[i] + s.radius_m[i]) / D));
  }
  out.bar_top = float(pillar::measure::bar_top_y_m(s) / D);
  out.bar_bottom = float(s.bar_bottom_y_m / D);
  const bool need_forces = chains || field == Field::Fn || field == Field::Ft || field == Field::Friction;
  pillar::measure::GrainForces forces;
  if (need_forces) forces = pillar::measure::grain_forces(s);
  switch (field) {
    case Field::Species:
      for (int i = 0; i < n; ++i) out.value[i] = s.species[i] == pillar::Species::Large ? 1.0f : 0.0f;
      break;
    case Field::Speed:
      if (later) {
        const auto v = pillar::measure::mean_speed_m_per_s(s, *later);
        for (int i = 0; i < n; ++i) out.value[i] = float(v[i] / p.bar_velocity_m_per_s());
      } else {
        for (int i = 0; i < n; ++i)
          out.value[i] = float(std::hypot(s.vx_m_per_s[i], s.vy_m_per_s[i]) / p.bar_velocity_m_per_s());
      }
      break;
    case Field::J2:
    case Field::D2min:
      if (later) {
        const auto fit = pillar::measure::affine_fit(s, *later, 1.25 * D);
        const double time_unit = R / p.bar_velocity_m_per_s();
        for (int i = 0; i < n; ++i)
          out.value[i] = float(field == Field::J2 ? fit.j2_per_s[i] * time_unit : fit.d2min_m2[i] / (R * R));
      }
      break;
    case Field::Fn:
      for (int i = 0; i < n; ++i) out.value[i] = float(forces.fn_sum_N[i] / units.force_N);
      break;
    case Field::Ft:
      for (int i = 0; i < n; ++i) out.value[i] = float(forces.ft_sum_N[i] / units.force_N);
      break;
    case Field::Friction:
      for (int i = 0; i < n; ++i) {
        const double m = s.species[i] == pillar::Species::Large ? p.mass_large_kg : p.mass_small_kg;
        out.value[i] = float(forces.substrate_N[i] / (m * p.gravity_m_per_s2 * p.mu_substrate));
      }
      break;
  }
  if (chains && !forces.chains.empty()) {
    double fmax = 0;
    for (const auto& c : forces.chains) fmax = std::max(fmax, c.fn_N);
    for (const auto& c : forces.chains) {
      const float w = float(0.25 * c.fn_N / fmax);  // half width up to 0.25 D, proportional to F_n
      if (w < 0.01f) continue;
      out.chains.insert(out.chains.end(), {out.xy[2 * c.i], out.xy[2 * c.i + 1], out.xy[2 * c.j], out.xy[2 * c.j + 1], w});
    }
  }
  return out;
}

ColourScale auto_colours(const Scene& scene, Field field, report::Colormap map, bool log) {
  ColourScale c;
  c.map = map;
  c.log = log;
  static const char* labels[] = {"species (1 = large)", "|v| [v_c]", "J2 [v_c / R]", "D2min [R^2]",
                                 "F_n [m g mu]", "F_t [m g mu]", "substrate f [m_i g mu]"};
  c.label = labels[int(field)];
  std::vector<float> f;
  for (float v : scene.value)
    if (std::isfinite(v) && (!log || v > 0)) f.push_back(v);
  if (field == Field::Species || f.empty()) {
    c.lo = 0;
    c.hi = 1;
    return c;
  }
  std::sort(f.begin(), f.end());
  c.lo = f[size_t(0.02 * (f.size() - 1))];
  c.hi = f[size_t(0.98 * (f.size() - 1))];
  if (log) c.lo = std::max(c.lo, c.hi * 1e-6f);
  if (!(c.hi > c.lo)) c.hi = c.lo + (c.lo != 0 ? std::abs(c.lo) : 1.0f);
  return c;
}

}  // namespace render
