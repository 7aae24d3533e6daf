// Publication plots with QCustomPlot: lines and point clouds on linear or log axes, written as
// PNG (1600 x 1200), PDF and SVG (vector) side by side. Needs a QApplication (offscreen is fine).
#pragma once
#include <QColor>
#include <QString>
#include <QStringList>
#include <vector>

class QCustomPlot;

namespace report {

// Writes a plot as SVG (vector) at the given size in points; false if the file cannot be written.
bool save_svg(QCustomPlot& plot, const QString& file, int width, int height);

struct Series {
  enum Style { Line, Points, Curve };  // Curve: parametric (x not monotonic)
  Series(QString name_ = {}, std::vector<double> x_ = {}, std::vector<double> y_ = {}, Style style_ = Line,
         QColor colour_ = {}, double width_ = 2.0)
      : name(std::move(name_)), x(std::move(x_)), y(std::move(y_)), style(style_), colour(colour_), width(width_) {}
  QString name;  // legend entry; empty: not in the legend
  std::vector<double> x, y;
  Style style;
  QColor colour;  // invalid: from the palette
  double width;   // line width or point size
};

struct PlotSpec {
  PlotSpec(QString title_, QString x_label_, QString y_label_, bool log_x_ = false, bool log_y_ = false)
      : title(std::move(title_)), x_label(std::move(x_label_)), y_label(std::move(y_label_)), log_x(log_x_), log_y(log_y_) {}
  QString title, x_label, y_label;
  bool log_x, log_y;
  bool equal_aspect = false;  // same scale on both axes (pillar boundaries)
  Qt::Alignment legend_corner = Qt::AlignTop | Qt::AlignRight;  // where the data leave room
  int legend_columns = 1;     // more: entries fill rows of this many, for a long legend in a low corner
  bool legend_below = false;  // under the axes instead of in a corner: for data that leave no corner free
  std::vector<Series> series;
  QStringList notes;          // lines of text in the upper left corner
};

// Writes <base>.png and <base>.pdf; returns false with `error` set on failure.
bool save_plot(const PlotSpec& spec, const QString& base, QString* error = nullptr);

// A colour-blind-safe palette (Okabe-Ito), for series k.
QColor palette(int k);

}  // namespace report
