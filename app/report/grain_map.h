// A grain map for papers: discs coloured by one scalar per grain, with the bars, a colour bar
// with its unit and a scale bar of 5 D, drawn with QPainter into PNG or PDF.
#pragma once
#include <QString>
#include <vector>

#include "colormap.h"
#include "pillar/world_state.h"

namespace report {

struct MapStyle {
  QString title;          // e.g. "J2 at strain 0.10"
  QString unit;           // colour bar label, e.g. "J2 [v_c / R]"
  Colormap colormap = Colormap::Viridis;
  bool log_scale = false;
  double lo = NAN, hi = NAN;  // colour range; NaN: from the 2nd and 98th percentiles
};

// Saves to `path` (.png or .pdf by its ending); values (N), NaN drawn as "no value" grey.
// Returns false with `error` set if the file cannot be written.
bool save_grain_map(const pillar::WorldState& frame, const std::vector<double>& values,
                    const MapStyle& style, const QString& path, QString* error = nullptr);

}  // namespace report
