// Names of the trajectory's datasets, shared by writer and reader (see pillar/trajectory.h).
#pragma once
#include <hdf5.h>

namespace pillar::layout {

inline constexpr const char* kFormat = "pillarlab-trajectory";
// /pillarlab's format_version (docs/file-formats.md): 1 has contact shear rows of 2 columns
// (u_x, u_y) or 3 (with the signed length u_s), told apart by their shape; 2 has 3, always.
inline constexpr long kFormatVersion = 2;
inline constexpr long kOldestFormatVersion = 1;
// Whether a file of `version` may have contact shear rows of `columns` columns.
inline constexpr bool shear_columns_allowed(long version, unsigned long long columns) {
  return version == 1 ? (columns == 2 || columns == 3) : columns == 3;
}
inline constexpr const char* kGrains = "/particles/grains";
inline constexpr const char* kFrameComplete = "/pillarlab/frame_complete";
inline constexpr const char* kContactCount = "/pillarlab/contacts/count";
inline constexpr const char* kContactPairs = "/pillarlab/contacts/pairs";
inline constexpr const char* kContactShear = "/pillarlab/contacts/shear_displacement";
inline constexpr const char* kFrameScalars = "/pillarlab/frame_scalars";  // [T][2]: bar work, F_bar

// A per-grain element of /particles/grains: name, components per grain (1 or 2), unit.
struct Element {
  const char* name;
  int components;
  const char* unit;
  bool integer;
};
inline constexpr Element kElements[] = {
    {"position", 2, "m", false},         {"velocity", 2, "m s-1", false},
    {"force", 2, "N", false},            {"angular_velocity", 1, "rad s-1", false},
    {"torque", 1, "N m", false},         {"radius", 1, "m", false},
    {"species", 1, "", true},            {"id", 1, "", true},
};
// Per-grain state outside H5MD's vocabulary.
inline constexpr const char* kBarShearTop = "/pillarlab/bar_shear_displacement/top";
inline constexpr const char* kBarShearBottom = "/pillarlab/bar_shear_displacement/bottom";

struct Observable {
  const char* name;
  const char* unit;
};
inline constexpr Observable kObservables[] = {
    {"strain", ""},      {"bar_position", "m"}, {"bar_force", "N"},
    {"width", "m"},      {"stress", "N m-1"},   {"bar_work", "J"},
};

}  // namespace pillar::layout
