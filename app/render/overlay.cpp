#include "overlay.h"

#include <cmath>

namespace render {

void paint_overlay(QPainter& p, int w, int h, const ColourScale& colours, double px_per_D, const QString& caption) {
  p.save();
  p.setRenderHint(QPainter::Antialiasing, true);
  QFont font("DejaVu Sans");
  font.setPixelSize(std::max(11, h / 45));
  p.setFont(font);
  const int fs = font.pixelSize();
  // Colour bar at the right edge, 60 % of the height.
  const QRectF bar(w - 5.5 * fs, 0.2 * h, 1.2 * fs, 0.6 * h);
  const int steps = 128;
  p.setPen(Qt::NoPen);
  p.setRenderHint(QPainter::Antialiasing, false);  // no seams between the gradient's strips
  for (int k = 0; k < steps; ++k) {
    p.setBrush(report::colormap_color(colours.map, (k + 0.5) / steps));
    p.drawRect(QRectF(bar.left(), bar.bottom() - (k + 1) * bar.height() / steps, bar.width(), bar.height() / steps + 0.5));
  }
  p.setRenderHint(QPainter::Antialiasing, true);
  p.setBrush(Qt::NoBrush);
  p.setPen(QPen(Qt::black, 1));
  p.drawRect(bar);
  const double lo = colours.lo, hi = colours.hi > colours.lo ? colours.hi : colours.lo + 1;
  for (int k = 0; k <= 4; ++k) {
    const double t = k / 4.0;
    const double v = colours.log ? std::pow(10.0, std::log10(lo) + t * (std::log10(hi) - std::log10(lo))) : lo + t * (hi - lo);
    const double y = bar.bottom() - t * bar.height();
    p.drawLine(QPointF(bar.right(), y), QPointF(bar.right() + 0.3 * fs, y));
    p.drawText(QPointF(bar.right() + 0.45 * fs, y + 0.35 * fs), QString::number(v, 'g', 2));
  }
  p.save();
  p.translate(bar.left() - 0.5 * fs, bar.center().y());
  p.rotate(-90);
  const QString label = QString::fromStdString(colours.label) + (colours.log ? " (log)" : "");
  p.drawText(QRectF(-bar.height() / 2, -1.3 * fs, bar.height(), 1.3 * fs), Qt::AlignCenter, label);
  p.restore();
  // Scale bar of 5 D, bottom left.
  const double len = 5 * px_per_D;
  const QPointF a(1.5 * fs, h - 1.5 * fs);
  p.setPen(QPen(Qt::black, std::max(2.0, 0.15 * fs)));
  p.drawLine(a, a + QPointF(len, 0));
  p.drawText(QRectF(a.x(), a.y() - 1.6 * fs, std::max(len, 3.0 * fs), 1.4 * fs), Qt::AlignLeft | Qt::AlignBottom, "5 D");
  if (!caption.isEmpty()) {
    p.setPen(Qt::black);
    p.drawText(QRectF(fs, 0.5 * fs, w - 2 * fs, 1.5 * fs), Qt::AlignLeft | Qt::AlignVCenter, caption);
  }
  p.restore();
}

}  // namespace render
