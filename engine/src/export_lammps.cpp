#include <cmath>
#include <cstdio>

#include "pillar/errors.h"
#include "pillar/export.h"
#include "pillar/measure.h"

namespace pillar {

void export_lammps_dump(const TrajectoryReader& in, const std::string& path, int affine_frames,
                        const std::function<void(double)>& progress) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw FileError("cannot write '" + path + "'");
  const std::int64_t frames = in.frame_count();
  const double cutoff = 1.25 * in.params().diameter_large_m;
  for (std::int64_t k = 0; k < frames; ++k) {
    const WorldState s = in.state(k);
    const auto forces = measure::grain_forces(s);
    measure::AffineFit fit;
    const bool has_fit = affine_frames > 0 && k + affine_frames < frames;
    if (has_fit) fit = measure::affine_fit(s, in.state(k + affine_frames), cutoff);
    const size_t n = s.x_m.size();
    double xlo = INFINITY, xhi = -INFINITY, ylo = s.bar_bottom_y_m, yhi = measure::bar_top_y_m(s);
    for (size_t i = 0; i < n; ++i) {
      xlo = std::min(xlo, s.x_m[i] - s.radius_m[i]);
      xhi = std::max(xhi, s.x_m[i] + s.radius_m[i]);
    }
    std::fprintf(f, "ITEM: TIMESTEP\n%lld\nITEM: NUMBER OF ATOMS\n%zu\n", static_cast<long long>(s.step), n);
    std::fprintf(f, "ITEM: BOX BOUNDS ff ff pp\n%.9g %.9g\n%.9g %.9g\n-0.5 0.5\n", xlo, xhi, ylo, yhi);
    std::fprintf(f, "ITEM: ATOMS id type x y vx vy radius omega fn d2min j2\n");
    for (size_t i = 0; i < n; ++i) {
      std::fprintf(f, "%d %d %.9g %.9g %.6g %.6g %.6g %.6g %.6g", s.id[i] + 1,
                   s.species[i] == Species::Large ? 1 : 2, s.x_m[i], s.y_m[i], s.vx_m_per_s[i],
                   s.vy_m_per_s[i], s.radius_m[i], s.omega_rad_per_s[i], forces.fn_sum_N[i]);
      if (has_fit && std::isfinite(fit.d2min_m2[i])) std::fprintf(f, " %.6g %.6g\n", fit.d2min_m2[i], fit.j2_per_s[i]);
      else std::fprintf(f, " 0 0\n");  // LAMMPS dumps have no empty fields: 0 where undefined
    }
    if (progress) progress(double(k + 1) / double(frames));
  }
  if (std::fclose(f) != 0) throw FileError("cannot finish '" + path + "' (disk full?)");
}

}  // namespace pillar
