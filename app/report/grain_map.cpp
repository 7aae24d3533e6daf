#include "grain_map.h"

#include <QFont>
#include <QImage>
#include <QPainter>
#include <QPdfWriter>
#include <algorithm>
#include <cmath>

#include "pillar/measure.h"

namespace report {

namespace {

// The colour range: fixed, or the 2nd..98th percentile of finite (positive, for log) values.
std::pair<double, double> colour_range(const std::vector<double>& v, const MapStyle& s) {
  if (std::isfinite(s.lo) && std::isfinite(s.hi) && s.hi > s.lo) return {s.lo, s.hi};
  std::vector<double> f;
  for (double x : v)
    if (std::isfinite(x) && (!s.log_scale || x > 0)) f.push_back(x);
  if (f.empty()) return {0, 1};
  std::sort(f.begin(), f.end());
  double lo = f[size_t(0.02 * (f.size() - 1))], hi = f[size_t(0.98 * (f.size() - 1))];
  // Log maps span at most six decades: stuck grains (round-off values) would flatten the rest.
  if (s.log_scale) lo = std::max(lo, hi * 1e-6);
  if (!(hi > lo)) hi = lo + (lo != 0 ? std::abs(lo) : 1.0);
  return {lo, hi};
}

void draw(QPainter& p, const QRectF& page, const pillar::WorldState& s, const std::vector<double>& values,
          const MapStyle& style) {
  const auto [lo, hi] = colour_range(values, style);
  auto norm = [&, lo = lo, hi = hi](double v) -> double {
    if (!std::isfinite(v)) return NAN;
    if (style.log_scale) return v > 0 ? (std::log10(v) - std::log10(lo)) / (std::log10(hi) - std::log10(lo)) : 0.0;
    return (v - lo) / (hi - lo);
  };
  const double D = s.params.diameter_large_m;
  const double top = pillar::measure::bar_top_y_m(s), bottom = s.bar_bottom_y_m;
  double xmin = INFINITY, xmax = -INFINITY;
  for (size_t i = 0; i < s.x_m.size(); ++i) {
    xmin = std::min(xmin, s.x_m[i] - s.radius_m[i]);
    xmax = std::max(xmax, s.x_m[i] + s.radius_m[i]);
  }
  xmin -= D;
  xmax += D;
  const double ymin = bottom - 2 * D, ymax = top + 2 * D;
  // Layout: title band on top, colour bar at the right.
  const double pad = page.width() * 0.03, title_h = page.height() * 0.06, bar_w = page.width() * 0.22;
  const QRectF area(page.left() + pad, page.top() + title_h, page.width() - bar_w - 2 * pad, page.height() - title_h - pad);
  const double scale = std::min(area.width() / (xmax - xmin), area.height() / (ymax - ymin));
  const double ox = area.left() + 0.5 * (area.width() - scale * (xmax - xmin));
  const double oy = area.top() + 0.5 * (area.height() + scale * (ymax - ymin));
  auto X = [&](double x) { return ox + (x - xmin) * scale; };
  auto Y = [&](double y) { return oy - (y - ymin) * scale; };
  p.fillRect(page, Qt::white);
  p.setRenderHint(QPainter::Antialiasing, true);
  QFont font("DejaVu Sans");
  font.setPixelSize(std::max(10, int(page.height() * 0.025)));
  p.setFont(font);
  p.setPen(Qt::black);
  p.drawText(QRectF(page.left(), page.top(), page.width(), title_h), Qt::AlignCenter, style.title);
  // Bars.
  p.setPen(Qt::NoPen);
  p.setBrush(QColor(90, 90, 90));
  const double bar_h = std::max(2.0, 0.4 * D * scale);
  p.drawRect(QRectF(X(xmin), Y(top) - bar_h, X(xmax) - X(xmin), bar_h));
  p.drawRect(QRectF(X(xmin), Y(bottom), X(xmax) - X(xmin), bar_h));
  // Grains, with a thin dark rim so that neighbours stay distinguishable.
  p.setPen(QPen(QColor(40, 40, 40, 120), std::max(0.3, 0.03 * D * scale)));
  for (size_t i = 0; i < s.x_m.size(); ++i) {
    p.setBrush(colormap_color(style.colormap, norm(values[i])));
    const double r = s.radius_m[i] * scale;
    p.drawEllipse(QPointF(X(s.x_m[i]), Y(s.y_m[i])), r, r);
  }
  // Scale bar of 5 D under the pillar.
  p.setPen(QPen(Qt::black, std::max(1.0, 0.15 * D * scale)));
  const double sx = X(xmin + D), sy = Y(bottom - 1.2 * D);
  p.drawLine(QPointF(sx, sy), QPointF(sx + 5 * D * scale, sy));
  p.drawText(QRectF(sx, sy - font.pixelSize() * 1.6, 5 * D * scale, font.pixelSize() * 1.4), Qt::AlignCenter, "5 D");
  // Colour bar with five ticks.
  const QRectF cb(page.right() - bar_w + pad * 0.5, area.top() + area.height() * 0.1, bar_w * 0.22, area.height() * 0.8);
  const int steps = 128;
  p.setPen(Qt::NoPen);
  p.setRenderHint(QPainter::Antialiasing, false);  // no seams between the gradient's strips
  for (int k = 0; k < steps; ++k) {
    p.setBrush(colormap_color(style.colormap, (k + 0.5) / steps));
    p.drawRect(QRectF(cb.left(), cb.bottom() - (k + 1) * cb.height() / steps, cb.width(), cb.height() / steps + 0.5));
  }
  p.setRenderHint(QPainter::Antialiasing, true);
  p.setPen(QPen(Qt::black, 1));
  p.setBrush(Qt::NoBrush);
  p.drawRect(cb);
  for (int k = 0; k <= 4; ++k) {
    const double t = k / 4.0;
    const double v = style.log_scale ? std::pow(10.0, std::log10(lo) + t * (std::log10(hi) - std::log10(lo))) : lo + t * (hi - lo);
    const double y = cb.bottom() - t * cb.height();
    p.drawLine(QPointF(cb.right(), y), QPointF(cb.right() + 4, y));
    p.drawText(QPointF(cb.right() + 6, y + font.pixelSize() * 0.35), QString::number(v, 'g', 2));
  }
  p.save();
  p.translate(cb.left() - font.pixelSize() * 0.6, cb.center().y());
  p.rotate(-90);
  p.drawText(QRectF(-cb.height() / 2, -font.pixelSize() * 1.2, cb.height(), font.pixelSize() * 1.2), Qt::AlignCenter,
             style.unit + (style.log_scale ? " (log)" : ""));
  p.restore();
}

}  // namespace

bool save_grain_map(const pillar::WorldState& frame, const std::vector<double>& values, const MapStyle& style,
                    const QString& path, QString* error) {
  if (path.endsWith(".pdf", Qt::CaseInsensitive)) {
    QPdfWriter pdf(path);
    pdf.setPageSize(QPageSize(QSizeF(160, 180), QPageSize::Millimeter));
    pdf.setResolution(300);
    QPainter p;
    if (!p.begin(&pdf)) {
      if (error) *error = "cannot write " + path;
      return false;
    }
    draw(p, QRectF(0, 0, pdf.width(), pdf.height()), frame, values, style);
    return true;
  }
  QImage image(1600, 1800, QImage::Format_RGB32);
  QPainter p(&image);
  draw(p, QRectF(0, 0, image.width(), image.height()), frame, values, style);
  p.end();
  if (!image.save(path)) {
    if (error) *error = "cannot write " + path;
    return false;
  }
  return true;
}

}  // namespace report
