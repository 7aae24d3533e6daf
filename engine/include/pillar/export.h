// Exports of a trajectory for other tools.
#pragma once
#include <functional>
#include <string>

#include "pillar/trajectory.h"

namespace pillar {

// LAMMPS dump text that OVITO opens as a 2D system: "ITEM: ATOMS id type x y vx vy radius ..."
// with no z column, plus per-grain columns: omega, fn (sum of grain-grain normal forces, N), and
// d2min (m^2) and j2 (1/s) of the affine fit from each frame to the one `affine_frames` later
// (empty where there is none). type 1 = large, 2 = small. Positions in m (SI).
void export_lammps_dump(const TrajectoryReader& in, const std::string& path, int affine_frames,
                        const std::function<void(double)>& progress = {});

// A copy in H5MD with 3D vectors (z = 0) and a 3D box, for readers that accept only 3D
// (MDAnalysis): position, velocity, force, species, radius.
void export_h5md3d(const TrajectoryReader& in, const std::string& path,
                   const std::function<void(double)>& progress = {});

}  // namespace pillar
