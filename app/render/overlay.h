// The colour bar with its unit and the scale bar (5 D), painted over a rendered frame with
// QPainter, so that the window, figure export and headless frames show the same legend.
#pragma once
#include <QPainter>
#include <QString>

#include "scene.h"

namespace render {

// Paints into a w x h area; `px_per_D` from the camera; `caption` (e.g. the strain) top left.
void paint_overlay(QPainter& p, int w, int h, const ColourScale& colours, double px_per_D, const QString& caption);

}  // namespace render
