// What to draw, apart from how (OVITO's split): grain centres and radii in D, one scalar per grain,
// the bars and optional force-chain segments, plus the colour scale and the 2D camera.
#pragma once
#include <string>
#include <vector>

#include "colormap.h"

namespace render {

struct Scene {
  std::vector<float> xy;       // (N x 2) grain centres (D)
  std::vector<float> radius;   // (N) (D)
  std::vector<float> value;    // (N) the scalar on screen; NaN = no value
  float bar_top = 0, bar_bottom = 0;  // bar planes (D)
  float x_min = 0, x_max = 0;         // extent of the grains (D)
  std::vector<float> chains;   // (M x 5) a.x, a.y, b.x, b.y, half width (D)
  int size() const { return int(radius.size()); }
};

struct ColourScale {
  report::Colormap map = report::Colormap::Viridis;
  float lo = 0, hi = 1;
  bool log = false;
  std::string label;  // with the unit, e.g. "J2 [v_c / R]"
};

// Maps world (D) to pixels: centre of the view and pixels per D.
struct Camera2D {
  double centre_x = 0, centre_y = 0, px_per_D = 10;
  // Fits the pillar and its bars into w x h pixels, leaving `margin` of the smaller side free.
  void fit(const Scene& s, int w, int h, double margin = 0.06);
};

}  // namespace render
