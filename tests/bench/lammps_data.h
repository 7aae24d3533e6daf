// A pillar state as a LAMMPS data file (atom_style sphere, 2D), for tests/bench/lammps/in.pillar.
// Densities give each grain its PillarLab mass under LAMMPS's sphere volume, so masses match;
// the bars are not atoms (the input script makes them walls) and their heights go into the
// header comment for the script to read.
#pragma once
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "pillar/measure.h"
#include "pillar/world_state.h"

namespace bench {

inline void write_lammps_data(const std::string& path, const pillar::WorldState& s) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write '" + path + "'");
  const size_t n = s.x_m.size();
  const double bar_top = pillar::measure::bar_top_y_m(s), bar_bottom = s.bar_bottom_y_m;
  double xlo = INFINITY, xhi = -INFINITY;
  for (size_t i = 0; i < n; ++i) {
    xlo = std::min(xlo, s.x_m[i] - s.radius_m[i]);
    xhi = std::max(xhi, s.x_m[i] + s.radius_m[i]);
  }
  const double margin = xhi - xlo;  // room to spread sideways
  std::fprintf(f, "PillarLab pillar, N = %zu, step %lld; bars at y = %.12g (bottom) and %.12g (top)\n\n", n,
               static_cast<long long>(s.step), bar_bottom, bar_top);
  std::fprintf(f, "%zu atoms\n2 atom types\n\n", n);
  std::fprintf(f, "%.12g %.12g xlo xhi\n%.12g %.12g ylo yhi\n-0.005 0.005 zlo zhi\n\n", xlo - margin, xhi + margin,
               bar_bottom - 0.01, bar_top + 0.01);
  std::fprintf(f, "Atoms # sphere\n\n");
  for (size_t i = 0; i < n; ++i) {
    const bool large = s.species[i] == pillar::Species::Large;
    const double m = large ? s.params.mass_large_kg : s.params.mass_small_kg, r = s.radius_m[i];
    const double density = m / (4.0 / 3.0 * M_PI * r * r * r);
    std::fprintf(f, "%zu %d %.12g %.12g %.12g %.12g 0\n", i + 1, large ? 1 : 2, 2 * r, density, s.x_m[i], s.y_m[i]);
  }
  std::fprintf(f, "\nVelocities\n\n");
  for (size_t i = 0; i < n; ++i)
    std::fprintf(f, "%zu %.12g %.12g 0 0 0 %.12g\n", i + 1, s.vx_m_per_s[i], s.vy_m_per_s[i], s.omega_rad_per_s[i]);
  std::fclose(f);
}

}  // namespace bench
