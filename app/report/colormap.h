// Perceptual colormaps as piecewise-linear tables of published stops (matplotlib's viridis and
// magma at nine evenly spaced stops), plus grayscale for print.
#pragma once
#include <QColor>
#include <QString>
#include <QStringList>

namespace report {

enum class Colormap { Viridis, Magma, Gray };

Colormap colormap_from_name(const QString& name);  // "viridis", "magma", "gray"
QStringList colormap_names();
// t in [0, 1] (clamped); NaN gives a neutral light grey ("no value").
QColor colormap_color(Colormap map, double t);

}  // namespace report
