#include "plot_figure.h"

#include <QFileInfo>
#include <QSvgGenerator>

#include <qcustomplot.h>

#include <cmath>

namespace report {

bool save_svg(QCustomPlot& plot, const QString& file, int width, int height) {
  QSvgGenerator svg;
  svg.setFileName(file);
  svg.setSize(QSize(width, height));
  svg.setViewBox(QRect(0, 0, width, height));
  svg.setTitle(plot.windowTitle());
  QCPPainter painter;
  if (!painter.begin(&svg)) return false;
  plot.toPainter(&painter, width, height);
  return painter.end() && QFileInfo(file).size() > 0;
}


namespace {

// A tick label: plain digits from 0.001 to 9999, else m·10^k with a superscript exponent.
QString tick_label(double v) {
  if (v >= 1e-3 && v < 1e4) return QString::number(v, 'g', 6);
  const int k = int(std::floor(std::log10(v) + 1e-9));
  const double m = v / std::pow(10.0, k);
  static const QString digits[] = {"⁰", "¹", "²", "³", "⁴", "⁵", "⁶", "⁷", "⁸", "⁹"};
  QString exponent = k < 0 ? "⁻" : "";
  for (QChar c : QString::number(std::abs(k))) exponent += digits[c.digitValue()];
  return (std::abs(m - 1) < 1e-9 ? QString() : QString::number(m, 'g', 3) + "·") + "10" + exponent;
}

// A log axis over less than three decades gets ticks at 1, 2 and 5 times each power of ten:
// QCustomPlot's log ticker labels only some of them there (0.1 to 0.4 on a range from 0.013,
// none below 0.1).
void label_short_log_axis(QCPAxis* axis) {
  const QCPRange r = axis->range();
  if (r.lower <= 0 || std::log10(r.upper / r.lower) >= 3) return;
  QSharedPointer<QCPAxisTickerText> ticker(new QCPAxisTickerText);
  for (int k = int(std::floor(std::log10(r.lower))); k <= int(std::ceil(std::log10(r.upper))); ++k)
    for (double m : {1.0, 2.0, 5.0}) {
      const double v = m * std::pow(10.0, k);
      if (v >= r.lower && v <= r.upper) ticker->addTick(v, tick_label(v));
    }
  ticker->setSubTickCount(0);
  axis->setTicker(ticker);
}

}  // namespace

QColor palette(int k) {
  static const QColor colours[] = {QColor(0, 114, 178), QColor(213, 94, 0), QColor(0, 158, 115),
                                   QColor(204, 121, 167), QColor(230, 159, 0), QColor(86, 180, 233),
                                   QColor(0, 0, 0), QColor(240, 228, 66)};
  return colours[k % 8];
}

bool save_plot(const PlotSpec& spec, const QString& base, QString* error) {
  QCustomPlot plot;
  plot.resize(800, 600);
  QFont font("DejaVu Sans", 11);
  plot.setFont(font);
  for (QCPAxis* axis : {plot.xAxis, plot.yAxis}) {
    axis->setLabelFont(font);
    axis->setTickLabelFont(QFont("DejaVu Sans", 10));
  }
  plot.xAxis->setLabel(spec.x_label);
  plot.yAxis->setLabel(spec.y_label);
  if (!spec.title.isEmpty()) {
    plot.plotLayout()->insertRow(0);
    plot.plotLayout()->addElement(0, 0, new QCPTextElement(&plot, spec.title, QFont("DejaVu Sans", 13, QFont::Bold)));
  }
  auto log_axis = [](QCPAxis* axis) {
    axis->setScaleType(QCPAxis::stLogarithmic);
    axis->setTicker(QSharedPointer<QCPAxisTickerLog>(new QCPAxisTickerLog));
    // 'g' with three digits: 0.05, 0.25, 10, 1·10³. (One-digit mantissas ("eb", 0) printed two
    // ticks of a short range, 0.25 and 0.3, both as 3·10⁻¹.)
    axis->setNumberFormat("gb");
    axis->setNumberPrecision(3);
  };
  if (spec.log_x) log_axis(plot.xAxis);
  if (spec.log_y) log_axis(plot.yAxis);
  bool legend = false;
  int k = 0;
  for (const Series& s : spec.series) {
    QVector<double> x, y;
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      if ((spec.log_x && s.x[i] <= 0) || (spec.log_y && s.y[i] <= 0)) continue;
      x.push_back(s.x[i]);
      y.push_back(s.y[i]);
    }
    const QColor colour = s.colour.isValid() ? s.colour : palette(k);
    QCPAbstractPlottable* item = nullptr;
    if (s.style == Series::Curve) {
      auto* curve = new QCPCurve(plot.xAxis, plot.yAxis);
      curve->setData(x, y);
      curve->setPen(QPen(colour, s.width));
      item = curve;
    } else {
      QCPGraph* g = plot.addGraph();
      g->setData(x, y, true);
      if (s.style == Series::Points) {
        g->setLineStyle(QCPGraph::lsNone);
        g->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssDisc, colour, s.width));
      } else {
        g->setPen(QPen(colour, s.width));
      }
      item = g;
    }
    item->setName(s.name);
    if (s.name.isEmpty()) item->removeFromLegend();
    else legend = true;
    ++k;
  }
  plot.legend->setVisible(legend);
  if (spec.legend_below && legend) {  // a row of its own under the axis rect, as small as it can be
    plot.axisRect()->insetLayout()->take(plot.legend);
    const int row = plot.plotLayout()->rowCount();
    plot.plotLayout()->addElement(row, 0, plot.legend);
    plot.plotLayout()->setRowStretchFactor(row, 0.001);
  } else if (spec.equal_aspect) {  // outlines run along the sides: keep the legend out of their way
    plot.axisRect()->insetLayout()->setInsetAlignment(0, Qt::AlignBottom | Qt::AlignHCenter);
  } else {
    plot.axisRect()->insetLayout()->setInsetAlignment(0, spec.legend_corner);
  }
  plot.legend->setFont(QFont("DejaVu Sans", 10));
  if (spec.legend_columns > 1) {
    plot.legend->setFillOrder(QCPLayoutGrid::foColumnsFirst, false);
    plot.legend->setWrap(spec.legend_columns);
    plot.legend->setFillOrder(QCPLayoutGrid::foColumnsFirst, true);  // lays the entries out again
  }
  plot.rescaleAxes();
  for (QCPAxis* axis : {plot.xAxis, plot.yAxis}) {  // a little air around the data
    const QCPRange r = axis->range();
    if (axis->scaleType() == QCPAxis::stLogarithmic) {
      axis->setRange(r.lower / 1.5, r.upper * 1.5);
      label_short_log_axis(axis);
    } else {
      axis->setRange(r.lower - 0.04 * r.size(), r.upper + 0.04 * r.size());
    }
  }
  if (spec.equal_aspect) {
    plot.replot();  // lays the axis rect out at the final size first
    plot.xAxis->setScaleRatio(plot.yAxis, 1.0);
  }
  if (!spec.notes.isEmpty()) {
    auto* text = new QCPItemText(&plot);
    text->setPositionAlignment(Qt::AlignTop | Qt::AlignLeft);
    text->position->setType(QCPItemPosition::ptAxisRectRatio);
    text->position->setCoords(0.03, 0.04);
    text->setText(spec.notes.join("\n"));
    text->setFont(QFont("DejaVu Sans", 10));
    text->setTextAlignment(Qt::AlignLeft);
  }
  plot.replot();
  const bool png = plot.savePng(base + ".png", 800, 600, 2.0);
  const bool pdf = plot.savePdf(base + ".pdf", 800, 600);
  const bool svg = save_svg(plot, base + ".svg", 800, 600);
  if (!png || !pdf || !svg) {
    if (error) *error = "cannot write " + base + ".png/.pdf/.svg";
    return false;
  }
  return true;
}

}  // namespace report
