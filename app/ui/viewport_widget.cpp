#include "viewport_widget.h"

#include <QMouseEvent>
#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <QPainter>
#include <QWheelEvent>
#include <cmath>
#include <cstdio>

#include <thread>

#include "affine_local.h"
#include "headless_renderer.h"
#include "overlay.h"

namespace ui {

namespace {
// A transparent child over the GL view, painted with the raster engine. (QPainter on the GL
// surface shares the context with the renderer and garbled its glyph cache.)
class OverlayLayer : public QWidget {
 public:
  explicit OverlayLayer(ViewportWidget* view) : QWidget(view), view_(view) {
    setAttribute(Qt::WA_TransparentForMouseEvents);
    setAttribute(Qt::WA_NoSystemBackground);
  }

 protected:
  void paintEvent(QPaintEvent*) override {
    QPainter p(this);
    const double r = devicePixelRatioF();
    p.scale(1.0 / r, 1.0 / r);
    view_->paint_2d(p, int(width() * r), int(height() * r));
  }

 private:
  ViewportWidget* view_;
};
}  // namespace

ViewportWidget::ViewportWidget(sim::TripleBuffer<sim::Snapshot>& buffer, QWidget* parent)
    : QOpenGLWidget(parent), buffer_(buffer) {
  setMinimumSize(320, 240);
  setFocusPolicy(Qt::StrongFocus);
  overlay_ = new OverlayLayer(this);
}

void ViewportWidget::resizeEvent(QResizeEvent* e) {
  QOpenGLWidget::resizeEvent(e);
  overlay_->setGeometry(rect());
}

void ViewportWidget::set_placeholder(const QString& text) {
  placeholder_ = text;
  overlay_->update();
}

void ViewportWidget::paint_2d(QPainter& p, int w, int h) {
  const sim::Snapshot* s = current();
  const QString missing_gl = gl_error_.isEmpty() ? QString() : "OpenGL 3.3 is not available, so the grains cannot be drawn:\n" + gl_error_ + "\n(the headless mode renders without it: pillarlab --headless)";
  if (!s || !missing_gl.isEmpty()) {
    const QString text = missing_gl.isEmpty() ? placeholder_ : missing_gl;
    if (text.isEmpty()) return;
    if (!missing_gl.isEmpty()) p.fillRect(0, 0, w, h, Qt::white);  // the GL surface was never cleared
    QFont font = p.font();
    font.setPixelSize(std::max(12, h / 40));
    p.setFont(font);
    p.setPen(QColor(70, 70, 70));
    p.drawText(QRect(w / 10, 0, w * 8 / 10, h), Qt::AlignCenter | Qt::TextWordWrap, text);
    return;
  }
  const QString caption = QString("strain %1   step %2").arg(s->strain, 0, 'f', 4).arg(s->step);
  render::paint_overlay(p, w, h, colours_, camera_.px_per_D, caption);
  paint_inspector(p);
}

QImage ViewportWidget::render_at(int width, int height) {
  const sim::Snapshot* s = current();
  if (!s) return {};
  // The same part of the pillar as on screen, scaled to the new size.
  render::Camera2D cam = camera_;
  const double r = devicePixelRatioF();
  cam.px_per_D *= std::min(width / (this->width() * r), height / (this->height() * r));
  const render::Scene scene = s->scene;
  const render::ColourScale colours = colours_;
  const bool chains = display_.chains;
  const QString caption = QString("strain %1   step %2").arg(s->strain, 0, 'f', 4).arg(s->step);
  QImage image;
  std::string error;
  std::thread worker([&] {
    try {
      render::HeadlessRenderer renderer(width, height);
      image = renderer.render(scene, colours, caption, chains, &cam, true);
    } catch (const std::exception& e) {
      error = e.what();
    }
  });
  worker.join();
  return image;
}

QImage ViewportWidget::grab_with_overlay() {
  QImage image = grabFramebuffer().convertToFormat(QImage::Format_RGB32);
  QPainter p(&image);
  paint_2d(p, image.width(), image.height());
  return image;
}

ViewportWidget::~ViewportWidget() {
  if (gl_ready_) {
    makeCurrent();
    renderer_.release();
    doneCurrent();
  }
}

void ViewportWidget::set_display(const DisplayOptions& d) {
  display_ = d;
  update();
}

void ViewportWidget::fit_view() {
  need_fit_ = true;
  update();
}

void ViewportWidget::select_grain(int index) {
  selected_ = index;
  update();
  emit grain_selected(index);
}

void ViewportWidget::initializeGL() {
  QOpenGLContext* ctx = context();
  const QSurfaceFormat got = ctx->format();
  std::string error;
  if (got.majorVersion() * 10 + got.minorVersion() < 33) {  // said plainly, before a shader fails obscurely
    const auto* renderer = reinterpret_cast<const char*>(ctx->functions()->glGetString(GL_RENDERER));
    error = QString("the display offers OpenGL %1.%2 (%3)")
                .arg(got.majorVersion())
                .arg(got.minorVersion())
                .arg(renderer ? renderer : "unknown renderer")
                .toStdString();
  } else {
    gl_ready_ = gl_.load([ctx](const char* name) { return reinterpret_cast<void*>(ctx->getProcAddress(name)); }, &error) &&
                renderer_.init(gl_, &error);
  }
  if (gl_ready_) return;
  gl_error_ = QString::fromStdString(error).trimmed();
  std::fprintf(stderr, "pillarlab: OpenGL 3.3 is not available: %s\n", qPrintable(gl_error_));
}

void ViewportWidget::paintGL() {
  const int w = int(width() * devicePixelRatioF()), h = int(height() * devicePixelRatioF());
  if (!gl_ready_) {
    overlay_->setToolTip("OpenGL 3.3 is not available: " + gl_error_);
    overlay_->update();  // says so in the view as well
    return;
  }
  if (buffer_.take()) {
    shown_ = true;
    emit frame_shown();
  }
  if (!shown_) {
    gl_.ClearColor(1, 1, 1, 1);
    gl_.Clear(GL_COLOR_BUFFER_BIT);
    return;
  }
  const sim::Snapshot& s = buffer_.front();
  if (s.sequence != uploaded_) {
    renderer_.upload(s.scene);
    uploaded_ = s.sequence;
  }
  if (need_fit_) {
    camera_.fit(s.scene, w, h, 0.06);
    need_fit_ = false;
  }
  colours_ = render::auto_colours(s.scene, s.field, display_.colormap, display_.log);
  if (display_.fixed_range && display_.hi > display_.lo) {
    colours_.lo = display_.lo;
    colours_.hi = display_.hi;
  }
  renderer_.draw(camera_, w, h, colours_, display_.chains);
  ++frames_;
  overlay_->update();
}

QPointF ViewportWidget::to_world(QPointF pixel) const {
  const double r = devicePixelRatioF();
  const double w = width() * r, h = height() * r;
  return {camera_.centre_x + (pixel.x() * r - 0.5 * w) / camera_.px_per_D,
          camera_.centre_y - (pixel.y() * r - 0.5 * h) / camera_.px_per_D};
}

QPointF ViewportWidget::to_pixel(double x, double y) const {  // device pixels
  const double r = devicePixelRatioF();
  const double w = width() * r, h = height() * r;
  return {0.5 * w + (x - camera_.centre_x) * camera_.px_per_D, 0.5 * h - (y - camera_.centre_y) * camera_.px_per_D};
}

void ViewportWidget::wheelEvent(QWheelEvent* e) {
  const QPointF before = to_world(e->position());
  const double factor = std::pow(1.0015, e->angleDelta().y());
  camera_.px_per_D = std::clamp(camera_.px_per_D * factor, 0.2, 2000.0);
  const QPointF after = to_world(e->position());
  camera_.centre_x += before.x() - after.x();  // keep the point under the cursor in place
  camera_.centre_y += before.y() - after.y();
  update();
}


void ViewportWidget::mousePressEvent(QMouseEvent* e) { drag_from_ = e->pos(); }

void ViewportWidget::mouseMoveEvent(QMouseEvent* e) {
  if (e->buttons() & (Qt::RightButton | Qt::MiddleButton)) {
    const QPoint d = e->pos() - drag_from_;
    const double r = devicePixelRatioF();
    camera_.centre_x -= d.x() * r / camera_.px_per_D;
    camera_.centre_y += d.y() * r / camera_.px_per_D;
    drag_from_ = e->pos();
    update();
  }
}

void ViewportWidget::mouseDoubleClickEvent(QMouseEvent* e) {
  const sim::Snapshot* s = current();
  if (!s) return;
  const QPointF w = to_world(e->position());
  int best = -1;
  double best_d2 = INFINITY;
  for (int i = 0; i < s->scene.size(); ++i) {
    const double dx = s->scene.xy[2 * i] - w.x(), dy = s->scene.xy[2 * i + 1] - w.y();
    const double d2 = dx * dx + dy * dy;
    if (d2 < best_d2 && d2 <= double(s->scene.radius[i]) * s->scene.radius[i]) {
      best = i;
      best_d2 = d2;
    }
  }
  select_grain(best);
}

// The selected grain, its neighbours within R_c = 1.25 D (rings) and the affine deformation of
// the neighbourhood over the last interval: the circle of radius R_c mapped by J, with the strain
// exaggerated tenfold so that it can be seen (the study's picture of what D2min measures).
void ViewportWidget::paint_inspector(QPainter& p) {
  const sim::Snapshot* s = current();
  if (!s || selected_ < 0 || selected_ >= s->scene.size()) return;
  const LocalFit fit = local_affine_fit(*s, selected_);
  p.setRenderHint(QPainter::Antialiasing, true);
  p.setBrush(Qt::NoBrush);
  for (const QPen& pen : {QPen(QColor(0, 0, 0), 3.5), QPen(QColor(255, 255, 255), 1.5)}) {  // visible on any colour
    p.setPen(pen);
    for (int j : fit.neighbours) {
      const QPointF c = to_pixel(s->scene.xy[2 * j], s->scene.xy[2 * j + 1]);
      const double r = s->scene.radius[j] * camera_.px_per_D;
      p.drawEllipse(c, r, r);
    }
  }
  const double xi = s->scene.xy[2 * selected_], yi = s->scene.xy[2 * selected_ + 1];
  const QPointF ci = to_pixel(xi, yi);
  p.setPen(QPen(QColor(220, 30, 30), 3));
  p.drawEllipse(ci, s->scene.radius[selected_] * camera_.px_per_D, s->scene.radius[selected_] * camera_.px_per_D);
  p.setPen(QPen(QColor(255, 255, 255, 200), 1.5, Qt::DashLine));
  p.drawEllipse(ci, 1.25 * camera_.px_per_D, 1.25 * camera_.px_per_D);
  if (fit.valid) {
    const double k = 10;  // exaggeration of J - I
    QPolygonF ellipse;
    for (int a = 0; a <= 72; ++a) {
      const double t = a * 2 * M_PI / 72, dx = 1.25 * std::cos(t), dy = 1.25 * std::sin(t);
      const double ex = dx + k * ((fit.J[0] - 1) * dx + fit.J[1] * dy);
      const double ey = dy + k * (fit.J[2] * dx + (fit.J[3] - 1) * dy);
      ellipse << to_pixel(xi + ex, yi + ey);
    }
    p.setPen(QPen(QColor(255, 140, 0), 2.5));
    p.drawPolyline(ellipse);
  }
}

}  // namespace ui
