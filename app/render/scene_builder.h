// Builds a Scene from a frame and the field to colour by, in the study's units, computing only
// that field (expensive ones need the later frame of an interval).
#pragma once
#include <QString>
#include <QStringList>
#include <optional>

#include "pillar/world_state.h"
#include "scene.h"

namespace render {

enum class Field { Species, Speed, J2, D2min, Fn, Ft, Friction };

std::optional<Field> field_from_name(const QString& name);  // species, v, j2, d2min, fn, ft, friction
QStringList field_names();
bool field_needs_interval(Field f);  // J2 and D2min need a later frame
bool field_prefers_log(Field f);
bool field_needs_forces(Field f);    // Fn, Ft and friction need the shear history

// `later` is the frame one interval on (for J2, D2min and the mean speed); without it the speed
// is the instantaneous |v|. `chains`: also fill the force-chain segments.
Scene build_scene(const pillar::WorldState& frame, const pillar::WorldState* later, Field field, bool chains);
// Colour label with unit, and an automatic range (2nd to 98th percentile; log: at most 6 decades).
ColourScale auto_colours(const Scene& scene, Field field, report::Colormap map, bool log);

}  // namespace render
