// The GL view: takes the newest snapshot (never waits), uploads it only when its sequence changed,
// draws it with the shared renderer and paints the overlay. Mouse: wheel zooms about the cursor,
// right or middle drag pans, double-click selects a grain for the inspector.
#pragma once
#include <QOpenGLWidget>
#include <optional>

#include "grain_renderer.h"
#include "snapshot.h"
#include "snapshot_buffer.h"

namespace ui {

struct DisplayOptions {
  report::Colormap colormap = report::Colormap::Viridis;
  bool log = false, chains = false, fixed_range = false;
  float lo = 0, hi = 1;
};

class ViewportWidget : public QOpenGLWidget {
  Q_OBJECT
 public:
  explicit ViewportWidget(sim::TripleBuffer<sim::Snapshot>& buffer, QWidget* parent = nullptr);
  ~ViewportWidget() override;
  void set_display(const DisplayOptions& d);
  const sim::Snapshot* current() const { return shown_ ? &buffer_.front() : nullptr; }
  void fit_view();
  void select_grain(int index);  // -1: none
  int selected() const { return selected_; }
  std::uint64_t frames_drawn() const { return frames_; }
  const render::ColourScale& colours() const { return colours_; }
  // The 2D layer (colour bar, scale bar, caption, inspector) in device pixels of the view.
  void paint_2d(QPainter& p, int width, int height);
  // Shown centred in the view while there is no pillar to draw (a first packing, one that
  // failed); empty: nothing. A missing OpenGL 3.3 is always said there.
  void set_placeholder(const QString& text);
  QString placeholder() const { return placeholder_; }
  // Why OpenGL 3.3 cannot draw here, once the view has been shown; empty when it can.
  QString gl_error() const { return gl_error_; }
  // The view as drawn plus its 2D layer, for figure export.
  QImage grab_with_overlay();
  // The same view rendered afresh at width x height (any resolution) by the headless renderer,
  // on its own thread (OSMesa never runs on the GUI thread), with the overlay.
  QImage render_at(int width, int height);

 signals:
  void grain_selected(int index);
  void frame_shown();  // a new snapshot reached the screen

 protected:
  void initializeGL() override;
  void paintGL() override;
  void wheelEvent(QWheelEvent* e) override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseDoubleClickEvent(QMouseEvent* e) override;
  void resizeEvent(QResizeEvent* e) override;

 private:
  QPointF to_world(QPointF pixel) const;
  QPointF to_pixel(double x, double y) const;
  void paint_inspector(QPainter& p);

  sim::TripleBuffer<sim::Snapshot>& buffer_;
  render::GlApi gl_;
  render::GrainRenderer renderer_;
  render::Camera2D camera_;
  render::ColourScale colours_;
  DisplayOptions display_;
  bool gl_ready_ = false, shown_ = false, need_fit_ = true;
  std::uint64_t uploaded_ = 0, frames_ = 0;
  int selected_ = -1;
  QPoint drag_from_;
  QString gl_error_;
  QString placeholder_;
  QWidget* overlay_ = nullptr;  // raster-painted child: QPainter never touches the GL surface
};

}  // namespace ui
