#include "colormap.h"

#include <algorithm>
#include <cmath>

namespace report {

namespace {
struct Rgb {
  int r, g, b;
};
// Nine evenly spaced stops of each map.
constexpr Rgb kViridis[9] = {{68, 1, 84},    {72, 40, 120},  {62, 73, 137},  {49, 104, 142}, {38, 130, 142},
                             {31, 158, 137}, {53, 183, 121}, {110, 206, 88}, {253, 231, 37}};
constexpr Rgb kMagma[9] = {{0, 0, 4},       {28, 16, 68},    {79, 18, 123},   {129, 37, 129}, {181, 54, 122},
                           {229, 80, 100},  {251, 135, 97},  {254, 194, 135}, {252, 253, 191}};
}  // namespace

Colormap colormap_from_name(const QString& name) {
  if (name == "magma") return Colormap::Magma;
  if (name == "gray" || name == "grey") return Colormap::Gray;
  return Colormap::Viridis;
}

QStringList colormap_names() { return {"viridis", "magma", "gray"}; }

QColor colormap_color(Colormap map, double t) {
  if (!std::isfinite(t)) return QColor(215, 215, 215);
  t = std::clamp(t, 0.0, 1.0);
  if (map == Colormap::Gray) {
    const int v = int(std::lround(20 + 215 * t));
    return QColor(v, v, v);
  }
  const Rgb* stops = map == Colormap::Magma ? kMagma : kViridis;
  const double x = t * 8;
  const int k = std::min(7, int(x));
  const double f = x - k;
  const Rgb a = stops[k], b = stops[k + 1];
  return QColor(int(std::lround(a.r + f * (b.r - a.r))), int(std::lround(a.g + f * (b.g - a.g))),
                int(std::lround(a.b + f * (b.b - a.b))));
}

}  // namespace report
