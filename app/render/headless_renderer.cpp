#include "headless_renderer.h"

#include <QPainter>
#include <stdexcept>

#include "overlay.h"

namespace render {

HeadlessRenderer::HeadlessRenderer(int width, int height) : context_(width, height) {
  std::string error;
  if (!renderer_.init(context_.gl(), &error)) throw std::runtime_error(error);
}

HeadlessRenderer::~HeadlessRenderer() {
  context_.make_current();
  renderer_.release();
}

QImage HeadlessRenderer::render(const Scene& scene, const ColourScale& colours, const QString& caption, bool chains,
                                const Camera2D* camera, bool overlay) {
  context_.make_current();
  Camera2D cam;
  if (camera) cam = *camera;
  else cam.fit(scene, context_.width(), context_.height(), 0.08);
  renderer_.upload(scene);
  renderer_.draw(cam, context_.width(), context_.height(), colours, chains);
  QImage image = context_.image();
  if (overlay) {
    QPainter p(&image);
    paint_overlay(p, image.width(), image.height(), colours, cam.px_per_D, caption);
  }
  return image;
}

}  // namespace render
